"""M2 walks under 3D Turkey Walking with Raibert's rule, the capture point and the reference M2
rule: 20 s at 0.5 m/s in the default suite, 100 s at three speeds slow; halving the physics
step barely moves it.

The measures are the issue's: no fall, the body within 1 m of its walking line, the heading
within 0.3 rad of the start's, and the commanded speed kept over the second half.
"""

from __future__ import annotations

import pytest

from biped.control.presets import make_controller_3d
from biped.robots import make_robot
from biped.tasks.walking import walk


@pytest.fixture(scope="module")
def m2():
    return make_robot("m2")


def _walk(robot, controller_name: str, speed_mps: float, duration_s: float):
    controller = make_controller_3d(robot, controller_name, speed_mps)
    return walk(robot, controller, duration_s), controller


def _check(result, controller, speed_mps: float, duration_s: float) -> None:
    assert not result.fell, result.fall_reason
    assert result.walked_s == pytest.approx(duration_s)
    frontal = result.frontal
    assert frontal["lateral_drift_m"] < 1.0
    assert abs(frontal["heading_change_rad"]) < 0.3
    # The commanded speed is kept over the second half (the start is at 0.3 m/s).
    assert result.mean_speed_last_half_mps == pytest.approx(speed_mps, abs=0.1)
    # A walking gait, not a shuffle: a step every 0.3 to 0.6 s (swing 0.35 s, support >= 0.2 s).
    assert duration_s / 0.6 < controller.steps < duration_s / 0.3


@pytest.mark.parametrize("controller_name", ["raibert", "capture-point"])
def test_m2_walks_20_s_at_half_a_metre_per_second(m2, controller_name):
    result, controller = _walk(m2, controller_name, 0.5, 20.0)
    _check(result, controller, 0.5, 20.0)
    # Over 20 s the heading and the line are held much tighter than the 100 s bounds.
    assert result.frontal["lateral_drift_m"] < 0.3
    assert abs(result.frontal["heading_change_rad"]) < 0.15


@pytest.mark.slow
@pytest.mark.parametrize("speed_mps", [0.3, 0.5, 0.7])
@pytest.mark.parametrize("controller_name", ["raibert", "capture-point", "m2-reference"])
def test_m2_walks_100_s(m2, controller_name, speed_mps):
    result, controller = _walk(m2, controller_name, speed_mps, 100.0)
    _check(result, controller, speed_mps, 100.0)


def _distance(robot, duration_s: float, dt_s: float) -> float:
    controller = make_controller_3d(robot, "capture-point", 0.5)
    result = walk(robot, controller, duration_s, dt_s=dt_s)
    assert not result.fell, result.fall_reason
    return result.distance_m


def test_halving_the_time_step_changes_the_distance_walked_in_20_s_by_less_than_2_percent(m2):
    """The default walk (``biped walk m2``: capture point, 0.5 m/s, 20 s) at 0.5 and 0.25 ms."""
    coarse, fine = _distance(m2, 20.0, 5e-4), _distance(m2, 20.0, 2.5e-4)
    assert abs(coarse - fine) <= 0.02 * abs(fine)  # 11.404 m against 11.382 m
