"""The Numba tick of 3D Turkey Walking against its readable Python twin.

A walk is run in closed loop under the Python tick (``fast=False``) and its sensor readings are
recorded; the kernel (``fast=True``) is then fed the same readings and must give the same
torques, wrench, centres of pressure, gait states and touchdowns on every tick.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from biped.control import turkey3d_kernel as kernel
from biped.control.lateral_placement import (
    FixedLateral,
    FollowingPlacement,
    InstantaneousCapturePoint,
    M2ReferenceLateral,
    RaibertLateral,
)
from biped.control.placement import RaibertPlacement, SwingParameters, TouchdownState
from biped.control.presets import make_controller_3d
from biped.dynamics import Simulator
from biped.robots import make_robot
from biped.tasks.walking import START_SPEED_3D_MPS
from biped.tasks.walking3d import start_state_3d

#: Torques, wrench and centre of pressure may differ by this much (N m, N, m).
TOLERANCE = 1e-12


@pytest.fixture(scope="module")
def m2():
    return make_robot("m2")


class _FollowingCapturePoint(InstantaneousCapturePoint):
    """The capture point as a policy the kernel does not know: asked from Python each tick."""


def _record(robot, controller, duration_s: float, terrain=None) -> list[tuple]:
    """Sensor readings of a closed-loop walk under ``controller`` (until it falls)."""
    sim = Simulator(robot, terrain=terrain)
    sensors = sim.reset(*start_state_3d(robot, START_SPEED_3D_MPS))
    controller.reset(0.0)
    readings = []
    for i in range(int(round(duration_s / sim.control_period_s))):
        t = i * sim.control_period_s
        readings.append((t, sensors.q.copy(), sensors.v.copy(), sensors.point_force_n.copy()))
        sensors = sim.step(controller.control(t, sensors.q, sensors.v, sensors.point_force_n))
        if sensors.q[2] < 0.6:
            break
    return readings


def _replay_both(slow, fast, readings) -> int:
    """Feed both ticks the readings; assert they agree on every tick; the ticks compared."""
    slow.reset(0.0)
    fast.reset(0.0)
    for t, q, v, f in readings:
        tau_slow = slow.control(t, q, v, f).copy()
        tau_fast = fast.control(t, q, v, f)
        assert fast.leg_state == slow.leg_state, t
        np.testing.assert_allclose(tau_fast, tau_slow, rtol=0.0, atol=TOLERANCE, err_msg=str(t))
        np.testing.assert_allclose(fast.wrench, slow.wrench, rtol=0.0, atol=TOLERANCE)
        np.testing.assert_allclose(fast.cop_m, slow.cop_m, rtol=0.0, atol=TOLERANCE)
    assert fast.steps == slow.steps
    assert fast.touchdowns == slow.touchdowns
    assert fast.swing_params == slow.swing_params
    return len(readings)


@pytest.mark.parametrize(
    ("name", "duration_s", "min_steps"),
    [("capture-point", 3.0, 6), ("raibert", 2.0, 3), ("m2-reference", 2.0, 3)],
)
def test_kernel_tick_equals_the_python_tick_over_a_walk(m2, name, duration_s, min_steps):
    """Every preset's walk: the kernel equals the Python tick on each of its ticks."""
    slow = make_controller_3d(m2, name, 0.5)
    slow.fast = False
    readings = _record(m2, slow, duration_s)
    fast = make_controller_3d(m2, name, 0.5)
    assert fast.fast
    assert _replay_both(slow, fast, readings) > 1500
    assert fast.steps >= min_steps  # the walk stepped: both gait transitions were exercised


@pytest.mark.parametrize(
    ("spec", "knowledge"),
    [("slope:-0.1", "local-slope"), ("stairs:0.03:0.3", "next-step")],
)
def test_kernel_tick_equals_the_python_tick_knowing_the_terrain(m2, spec, knowledge):
    """With terrain knowledge (the height above the ground under the body, the swing's end on
    the known ground and its floor) too, onto the terrain from x = 1 m."""
    from biped.dynamics.terrain import parse_terrain_spec

    ground = parse_terrain_spec(spec).make()
    slow = make_controller_3d(m2, "raibert", 0.5)
    slow.fast = False
    slow.set_terrain(ground, knowledge)
    readings = _record(m2, slow, 4.0, terrain=ground)
    assert readings[-1][1][0] > 1.4  # onto the terrain
    fast = make_controller_3d(m2, "raibert", 0.5)
    fast.set_terrain(ground, knowledge)
    assert _replay_both(slow, fast, readings) > 3500


def test_a_policy_the_kernel_does_not_know_is_asked_from_python_each_tick(m2):
    """A per-tick policy other than InstantaneousCapturePoint itself runs in Python between
    the kernel's two halves, and the tick still equals the Python tick."""
    policy = _FollowingCapturePoint(swing_time_s=0.35)
    slow = make_controller_3d(m2, "capture-point", 0.5)
    slow.placement = policy
    slow.fast = False
    readings = _record(m2, slow, 1.5)
    fast = make_controller_3d(m2, "capture-point", 0.5)
    fast.placement = _FollowingCapturePoint(swing_time_s=0.35)
    assert fast._python_update is not None
    _replay_both(slow, fast, readings)
    assert fast.steps >= 2


def _random_state(rng: np.random.Generator) -> TouchdownState:
    left = rng.random() < 0.5
    side = 1.0 if left else -1.0
    return TouchdownState(
        t_s=1.0,
        hip_speed_mps=rng.uniform(-0.5, 1.5),
        hip_height_m=rng.uniform(0.0, 1.0),
        landed_ankle_ahead_of_hip_m=rng.uniform(-0.3, 0.3),
        step_length_m=0.2,
        last_stance_time_s=0.3,
        desired_speed_mps=rng.uniform(0.0, 1.0),
        hip_lateral_speed_mps=rng.uniform(-0.6, 0.6),
        landed_ankle_left_of_hip_m=-side * rng.uniform(-0.05, 0.25),
        swing_hip_left_of_hip_m=side * 0.092 * rng.uniform(0.9, 1.0),
        lateral_offset_m=rng.uniform(-1.0, 1.0),
    )


def test_kernel_capture_point_equals_the_policy(m2):
    """:func:`capture_point_update` equals InstantaneousCapturePoint.update bit for bit, with
    the walking line and the stance-foot separation in play and without."""
    rng = np.random.default_rng(7)
    controller = make_controller_3d(m2, "capture-point", 0.5)
    rules = [
        InstantaneousCapturePoint(),
        InstantaneousCapturePoint(min_separation_m=0.12, line_time_constant_s=3.0),
        InstantaneousCapturePoint(stance_time_s=0.4, gain_s=0.3, min_outward_m=-1.0),
    ]
    clipped = separated = 0
    for rule in rules:
        controller.placement = rule
        for _ in range(300):
            state = _random_state(rng)
            controller.set_desired_speed(state.desired_speed_mps)
            expected = rule.update(state)
            p = controller._P[0]
            x, y = kernel.capture_point_update(
                p,
                state.hip_speed_mps,
                state.hip_height_m,
                state.hip_lateral_speed_mps,
                state.landed_ankle_left_of_hip_m,
                state.swing_hip_left_of_hip_m,
                state.lateral_offset_m,
                0.0,
            )
            assert (x, y) == (expected.end_ahead_of_hip_m, expected.end_left_of_hip_m)
            clipped += expected.end_ahead_of_hip_m in (rule.min_end_m, rule.max_end_m)
            side = math.copysign(1.0, state.swing_hip_left_of_hip_m)
            gap = side * (expected.end_left_of_hip_m - state.landed_ankle_left_of_hip_m)
            separated += rule.min_separation_m > 0.0 and gap == pytest.approx(rule.min_separation_m)
    assert clipped > 10 and separated > 10  # the branches were taken


def test_new_parameters_reach_the_kernel(m2):
    """Assigning params (here the desired speed) repacks the kernel's record."""
    controller = make_controller_3d(m2, "capture-point", 0.5)
    controller.set_desired_speed(0.7)
    assert controller._P[0]["desired_speed_mps"] == 0.7
    controller.params = replace(controller.params, hip_height_m=0.9)
    assert controller._P[0]["hip_height_m"] == 0.9


def test_an_assigned_swing_reaches_the_kernel(m2):
    """A swing assigned from outside after a touchdown (a learner's action) is the one the
    next leg to leave support takes, in either tick."""
    slow = make_controller_3d(m2, "fixed", 0.5)
    slow.fast = False
    readings = _record(m2, slow, 1.5)
    fast = make_controller_3d(m2, "fixed", 0.5)
    slow.reset(0.0)
    fast.reset(0.0)
    swing = SwingParameters(0.22, 0.3, -0.15)
    assigned = False
    for t, q, v, f in readings:
        np.testing.assert_allclose(
            fast.control(t, q, v, f), slow.control(t, q, v, f), rtol=0.0, atol=TOLERANCE
        )
        if slow.steps == 1 and not assigned:
            slow.swing_params = fast.swing_params = swing
            assigned = True
        if assigned and swing in slow.swing_of_leg:
            break
    assert fast.swing_of_leg == slow.swing_of_leg
    assert swing in fast.swing_of_leg


def test_kernel_following_placement_equals_the_policy(m2):
    """:func:`following_update` equals FollowingPlacement.update (Raibert's sagittal rule with
    a summed step error, each lateral rule the kernel knows) bit for bit."""
    rng = np.random.default_rng(8)
    controller = make_controller_3d(m2, "raibert", 0.5)
    laterals = [
        FixedLateral(extra_width_m=0.02),
        RaibertLateral(gain_s=0.25, use_step_mean_speed=False),
        M2ReferenceLateral(stance_offset_gain_rad_per_m=1.0),
        M2ReferenceLateral(leg_length_m=0.85, min_outward_m=0.06),
    ]
    clipped = 0
    for lateral in laterals:
        for stance_time_s in (0.4, 0.0):
            raibert = RaibertPlacement(
                gain_s=0.15, stance_time_s=stance_time_s, integral_gain_m_per_mps=0.1
            )
            raibert.integral.total = 0.3
            policy = FollowingPlacement(raibert, lateral)
            controller.placement = policy
            assert controller._P[0]["following"] and controller._python_update is None
            for _ in range(200):
                state = _random_state(rng)
                controller.set_desired_speed(state.desired_speed_mps)
                expected = policy.update(state)
                x, y = kernel.following_update(
                    controller._P[0],
                    state.hip_speed_mps,
                    state.hip_height_m,
                    state.hip_lateral_speed_mps,
                    state.landed_ankle_left_of_hip_m,
                    state.swing_hip_left_of_hip_m,
                    state.last_stance_time_s,
                    raibert.integral.gain * raibert.integral.total,
                )
                assert (x, y) == (expected.end_ahead_of_hip_m, expected.end_left_of_hip_m)
                clipped += expected.end_ahead_of_hip_m in (raibert.min_end_m, raibert.max_end_m)
    assert clipped > 10  # the sagittal clip was taken
    # A lateral rule the kernel does not know: asked from Python.
    controller.placement = FollowingPlacement(RaibertPlacement(0.15, 0.4), RaibertLateral())
    assert not controller._P[0]["following"] and controller._python_update is not None


def test_the_leg_inertia_fed_forward_is_the_mass_matrix_block_times_the_targets_acceleration(m2):
    """On stairs the swing adds M a: M the leg's block of Pinocchio's mass matrix (symmetric,
    positive definite, the hip pitch carrying the whole leg), a the second difference of
    targets a tick apart; the hip yaw left out, each acceleration bounded."""
    from biped.control.turkey3d import leg_joint_inertia

    M = leg_joint_inertia(m2, "left")
    np.testing.assert_allclose(M, M.T, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(M) > 0.0)
    # The hip pitch moves the thigh, shin and foot (6.4 kg, about 0.4 m below): over 1 kg m^2;
    # the knee only the shin and foot.
    assert M[2, 2] > 1.0 and 0.1 < M[3, 3] < 0.5 * M[2, 2]
    dt = 1e-3
    accel = np.array([3.0, 5.0, -20.0, 12.0, 40.0, -7.0])  # rad/s^2, within the bound
    q0 = np.array([0.1, -0.02, -0.3, 0.6, -0.3, 0.01])
    rate = np.array([0.5, 0.1, -2.0, 3.0, 1.0, 0.2])
    ik = np.array([q0 + rate * k * dt + 0.5 * accel * (k * dt) ** 2 for k in range(3)])
    out = np.zeros(6)
    kernel.inertia_feedforward(M, ik, dt, 0.7, out)
    a = accel.copy()
    a[0] = 0.0
    expected = 0.7 * (M @ a)
    expected[0] = 0.0
    np.testing.assert_allclose(out, expected, rtol=1e-6, atol=1e-6)
    # A kink of the targets (one tick's jump in rate) is bounded.
    ik[2, 2] += 0.01
    out[:] = 0.0
    kernel.inertia_feedforward(M, ik, dt, 1.0, out)
    a[2] = kernel.FEEDFORWARD_MAX_ACCEL_RADPS2
    np.testing.assert_allclose(out[1:], (M @ a)[1:], rtol=1e-6, atol=1e-6)
