"""The illusion: standing on a virtual spring, the robot moves like a mass on that spring."""

from __future__ import annotations

import math

import pytest

from biped.robots import make_robot
from biped.tasks.vmc_check import ILLUSION_PAIRS, check_vmc, fit_second_order, height_step_response


@pytest.mark.parametrize(("k", "b"), ILLUSION_PAIRS)
def test_virtual_spring_illusion(k, b):
    robot = make_robot("spring-flamingo")
    m = robot.total_mass_kg
    t, z = height_step_response(robot, k, b, step_m=0.01, duration_s=2.0)
    assert abs(z[-1] - z[0] - 0.01) < 0.002  # it settles on the new set point
    wn, zeta = fit_second_order(t, z)
    wn_predicted = math.sqrt(k / m)
    zeta_predicted = b / (2.0 * math.sqrt(k * m))
    assert abs(wn - wn_predicted) <= 0.1 * wn_predicted
    assert abs(zeta - zeta_predicted) <= 0.1 * zeta_predicted


def test_check_vmc_reports_the_figures():
    report = check_vmc(n_configurations=1000, seed=0)
    assert report["configurations"] == 1000
    assert report["jacobian_max_abs_error"] <= 1e-10
    assert len(report["illusion"]) >= 2
    for pair in report["illusion"]:
        assert pair["natural_frequency_relative_error"] <= 0.1
        assert pair["damping_ratio_relative_error"] <= 0.1
