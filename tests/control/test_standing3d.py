"""Standing M2 under VMC comes back from roll disturbances with its feet holding by friction.

Each foot's hip yaw torque is bounded by what its contact points hold about the vertical
(``mu sum_i N_i |r_i - r_cop|``), the excess shared to the other foot, and each ankle is asked for
its foot's share (by load) of the pitch moment the ankles carry. Before, displaced 0.03 rad in
roll along its roll mode, or started with 0.5 rad/s of roll rate, the lighter foot tipped onto an
edge, spun about the vertical and the simulation blew up within 0.6 s.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from biped.control.standing3d import Standing3D, share_yaw_within_friction
from biped.control.standing_modes import FeetFixedBody, dominant_mode, standing_modes
from biped.dynamics.simulator import Simulator
from biped.robots import make_robot
from biped.tasks.vmc_check3d import controller_gains, standing_controller
from biped.tasks.walking3d import body_angles, start_state_3d

#: Back upright: from this time after the release on, |roll| stays below UPRIGHT_RAD.
UPRIGHT_AFTER_S = 1.0
UPRIGHT_RAD = 2e-3
#: Neither sole turns about the vertical by more than this (rad) at any time.
SOLE_YAW_SLIP_RAD = 0.05


@pytest.fixture(scope="module")
def settled():
    """M2 standing 1.5 s on Standing3D: the robot, the controller, the settled state."""
    m2 = make_robot("m2")
    controller = standing_controller(m2)
    sim = Simulator(m2)
    q, v = start_state_3d(m2, 0.0, sway_mps=0.0)
    sensors = sim.reset(q, v)
    period = sim.control_period_s
    for tick in range(int(round(1.5 / period))):
        sensors = sim.step(
            controller.control(tick * period, sensors.q, sensors.v, sensors.point_force_n)
        )
    return m2, controller, sensors.q.copy()


def _sole_yaws_rad(robot, data, q) -> np.ndarray:
    pin.framesForwardKinematics(robot.model, data, q)
    out = []
    for side in ("left", "right"):
        rotation = data.oMf[robot.frame_id(f"{side}_sole")].rotation
        out.append(math.atan2(rotation[1, 0], rotation[0, 0]))
    return np.array(out)


def _release(settled, roll_rad: float, roll_rate_radps: float, duration_s: float = 1.5):
    """Start along the roll mode (its sideways and yaw parts too), feet where they settled.

    Returns (t_s, roll_rad, worst sole yaw change rad (2,)); the simulator raises if it
    diverges.
    """
    robot, controller, q_settled = settled
    body = FeetFixedBody(robot, q_settled)
    mode = dominant_mode(body, standing_modes(body, *controller_gains(controller)), "roll")
    shape = mode.shape / mode.shape[3]
    if roll_rad != 0.0:
        x0 = (shape * roll_rad).real
        xdot = (mode.eigenvalue * shape * roll_rad).real
    else:
        # The mode's velocity when it passes through zero roll at roll_rate_radps.
        rate_shape = shape * roll_rate_radps / (1j * mode.eigenvalue.imag)
        x0 = np.zeros(6)
        xdot = (mode.eigenvalue * rate_shape).real
    q0 = body.configuration(x0)
    v0 = body.velocity_map(q0) @ xdot
    sim = Simulator(robot)
    sensors = sim.reset(q0, v0)
    period = sim.control_period_s
    data = robot.model.createData()
    yaw0 = _sole_yaws_rad(robot, data, q0)
    standing_roll = body_angles(q_settled)[0]
    n = int(round(duration_s / period))
    roll = np.zeros(n)
    slip = np.zeros(2)
    for tick in range(n):
        roll[tick] = body_angles(sensors.q)[0] - standing_roll
        slip = np.maximum(slip, np.abs(_sole_yaws_rad(robot, data, sensors.q) - yaw0))
        tau = controller.control(tick * period, sensors.q, sensors.v, sensors.point_force_n)
        assert np.all(np.isfinite(tau))
        sensors = sim.step(tau)
    return np.arange(n) * period, roll, slip, x0, xdot


@pytest.mark.parametrize(("roll_rad", "roll_rate_radps"), [(0.03, 0.0), (0.05, 0.0), (0.0, 0.5)])
def test_standing_m2_recovers_from_a_roll_disturbance_without_a_foot_spinning(
    settled, roll_rad, roll_rate_radps
):
    """Measured (0.03 rad / 0.05 rad / 0.5 rad/s): |roll| below 2e-3 rad for good from 0.35 /
    0.53 / 0.65 s, below 2e-4 after 1 s; the soles turn at most 0.006 / 0.042 / 0.008 rad (at
    0.05 rad the left foot carries 2 N for 60 ms, and turns while it does). Before the bounds
    the first two blew up at 0.6 s and 0.12 s, the third at 0.18 s."""
    t_s, roll, slip, x0, xdot = _release(settled, roll_rad, roll_rate_radps)
    # The start is what was asked for: the roll displacement, or the roll rate at roll 0.
    assert x0[3] == pytest.approx(roll_rad, abs=1e-12)
    if roll_rad == 0.0:
        assert xdot[3] == pytest.approx(roll_rate_radps, rel=1e-12)
    assert np.abs(roll[t_s >= UPRIGHT_AFTER_S]).max() < UPRIGHT_RAD
    assert slip.max() < SOLE_YAW_SLIP_RAD


def _yaw_torques(row_l, row_r, wrench, wrench_left):
    return float(row_l @ wrench_left), float(row_r @ (wrench - wrench_left))


def test_the_yaw_beyond_a_foots_friction_goes_to_the_other_foot():
    rng = np.random.default_rng(3)
    row_l = rng.normal(size=6)
    row_r = rng.normal(size=6)
    row_l[5], row_r[5] = 1.0, 0.8
    wrench = rng.normal(size=6) * 10.0
    wrench_left = 0.5 * wrench
    tau_l, tau_r = _yaw_torques(row_l, row_r, wrench, wrench_left)
    total = tau_l + tau_r / 0.8  # what moving M_z between the legs conserves (a = 1, b = 0.8)
    # Within both caps: untouched.
    same = share_yaw_within_friction(row_l, row_r, wrench, wrench_left, 1e3, 1e3)
    np.testing.assert_array_equal(same, wrench_left)
    # The left foot holds a tenth of its demand, the right foot everything: the left ends at
    # its cap, on the side of its demand, the right takes the rest; only M_z moved.
    cap_l = 0.1 * abs(tau_l)
    moved = share_yaw_within_friction(row_l, row_r, wrench, wrench_left, cap_l, 1e3)
    new_l, new_r = _yaw_torques(row_l, row_r, wrench, moved)
    assert new_l == pytest.approx(math.copysign(cap_l, tau_l), rel=1e-12)
    assert new_l + new_r / 0.8 == pytest.approx(total, rel=1e-12)
    np.testing.assert_array_equal(moved[:5], wrench_left[:5])
    # Neither foot can hold its part: both end beyond their caps on the side of the need,
    # where the controller's clip holds them.
    caps = 0.1 * abs(total), 0.1 * abs(total)
    both = share_yaw_within_friction(row_l, row_r, wrench, wrench_left, *caps)
    new_l, new_r = _yaw_torques(row_l, row_r, wrench, both)
    assert abs(new_l) >= caps[0] and math.copysign(1.0, new_l) == math.copysign(1.0, total)
    assert abs(new_r) >= caps[1] and math.copysign(1.0, new_r) == math.copysign(1.0, total)


def test_a_friction_coefficient_out_of_range_is_refused():
    m2 = make_robot("m2")
    ctrl = standing_controller(m2)
    with pytest.raises(ValueError, match="yaw_friction_coefficient"):
        Standing3D(
            m2,
            ctrl.height,
            ctrl.horizontal,
            ctrl.roll,
            ctrl.pitch,
            ctrl.yaw,
            yaw_friction_coefficient=0.0,
        )
