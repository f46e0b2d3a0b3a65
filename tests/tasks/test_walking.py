"""Closed-loop walking: Turkey Walking and the foot-placement baselines on flat ground."""

from __future__ import annotations

import numpy as np
import pytest

from biped.control.gait import LegState
from biped.control.presets import make_controller
from biped.robots import make_robot
from biped.tasks.walking import run_walk_command, start_state, walk


@pytest.fixture(scope="module")
def robot():
    return make_robot("spring-flamingo")


def _walks(robot, name, speed, duration_s, **kwargs):
    result = walk(robot, make_controller(robot, name, speed), duration_s, **kwargs)
    assert not result.fell, (
        f"{name} at {speed} m/s fell at {result.walked_s:.2f} s: {result.fall_reason}"
    )
    assert result.walked_s == pytest.approx(duration_s)
    return result


@pytest.mark.parametrize("speed", [0.3, 0.5, 0.7])
def test_turkey_walking_double_support_quick(robot, speed):
    result = _walks(robot, "double-support", speed, 15.0, record=True, record_every=10)
    assert abs(result.mean_speed_between(7.5, 15.0) - speed) <= 0.1
    assert result.steps >= 15


@pytest.mark.slow
@pytest.mark.parametrize("speed", [0.3, 0.5, 0.7])
def test_turkey_walking_double_support_100_s(robot, speed):
    _walks(robot, "double-support", speed, 100.0)


@pytest.mark.parametrize("name", ["raibert", "capture-point"])
@pytest.mark.parametrize("speed", [0.4, 0.7, 1.0])
def test_foot_placement_quick(robot, name, speed):
    result = _walks(robot, name, speed, 10.0, record=True, record_every=10)
    # Ten seconds is too short for the summed speed error to settle; it must be on its way.
    assert abs(result.mean_speed_between(5.0, 10.0) - speed) <= 0.25


@pytest.mark.slow
@pytest.mark.parametrize("name", ["raibert", "capture-point"])
@pytest.mark.parametrize("speed", [0.4, 0.7, 1.0])
def test_foot_placement_100_s_reaches_the_speed(robot, name, speed):
    result = _walks(robot, name, speed, 100.0, record=True, record_every=10)
    assert abs(result.mean_speed_between(50.0, 100.0) - speed) <= 0.1


def test_time_step_convergence(robot):
    """Distance walked in 20 s changes by less than 2% when the physics step is halved."""
    distances = []
    for dt in (5e-4, 2.5e-4):
        result = _walks(robot, "double-support", 0.5, 20.0, dt_s=dt)
        distances.append(result.distance_m)
    assert abs(distances[1] - distances[0]) <= 0.02 * abs(distances[1])


def test_centre_of_pressure_stays_on_the_stance_foot(robot):
    """In single support under the ankle control the stance foot never tips: heel and toe both
    bear load, so the centre of pressure is strictly between them."""
    result = _walks(robot, "raibert", 0.7, 10.0, record=True)
    rec = result.record
    checked = 0
    for leg in (0, 1):
        other = 1 - leg
        single = (rec.leg_state[:, leg] == LegState.SUPPORT) & (
            (rec.leg_state[:, other] == LegState.SWING)
            | (rec.leg_state[:, other] == LegState.LANDING)
        )
        # Skip the first 20 ms after each touchdown, while the landing foot settles flat.
        settled = single & (rec.t_s > 0.5)
        starts = np.flatnonzero(np.diff(single.astype(int)) == 1) + 1
        for s in starts:
            settled[s : s + 20] = False
        heel = rec.heel_force_n[settled, leg]
        toe = rec.toe_force_n[settled, leg]
        assert np.all(heel > 0.0) and np.all(toe > 0.0)
        checked += int(settled.sum())
    assert checked > 3000


def test_wrench_parts_sum_to_the_wrench_every_tick(robot):
    from biped.dynamics import Simulator

    controller = make_controller(robot, "double-support", 0.5)
    sim = Simulator(robot)
    q, v = start_state(robot)
    sensors = sim.reset(q, v)
    controller.reset(0.0)
    for tick in range(3000):
        tau = controller.control(tick * 1e-3, sensors.q, sensors.v, sensors.point_force_n)
        np.testing.assert_allclose(
            controller.wrench_parts.sum(axis=0), controller.wrench, atol=1e-9
        )
        sensors = sim.step(tau)


def test_two_walks_are_identical(robot):
    a = walk(robot, make_controller(robot, "capture-point", 0.7), 3.0, record=True)
    b = walk(robot, make_controller(robot, "capture-point", 0.7), 3.0, record=True)
    np.testing.assert_array_equal(a.record.q, b.record.q)


def test_no_torque_falls(robot):
    class Limp:
        leg_state = [0, 0]
        steps = 0

        def reset(self, t_s=0.0):
            pass

        def control(self, t_s, q, v, point_force_n):
            return np.zeros(6)

    result = walk(robot, Limp(), 5.0)
    assert result.fell and result.walked_s < 2.0 and result.fall_reason


def test_run_walk_command(robot, tmp_path):
    out = run_walk_command(robot, "fixed", 0.5, 2.0, plot_dir=str(tmp_path))
    for key in ("walked_s", "fell", "mean_speed_mps", "steps"):
        assert key in out
    assert out["walked_s"] == pytest.approx(2.0) and not out["fell"]
    assert len(out["figures"]) == 2 and all((tmp_path / p).exists() for p in out["figures"])
    with pytest.raises(ValueError, match="controller must be one of"):
        run_walk_command(robot, "nope", 0.5, 1.0, None)
