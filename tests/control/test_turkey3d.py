"""3D Turkey Walking: the double-support split, the single-support tick, and its placements."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from biped.control.gait import LegState
from biped.control.lateral_placement import (
    CapturePointLateral,
    FixedLateral,
    FollowingPlacement,
    InstantaneousCapturePoint,
    M2ReferenceLateral,
    PendulumCapturePoint,
    RaibertLateral,
    SpatialPlacement,
)
from biped.control.placement import FixedPlacement, RaibertPlacement, TouchdownState
from biped.control.presets import make_controller_3d
from biped.control.spatial_leg import SpatialLeg
from biped.control.turkey3d import (
    COMPENSATED_SWING_JOINTS,
    LEG_JOINTS,
    Turkey3DParameters,
    TurkeyWalking3D,
    split_wrench_spatial,
)
from biped.robots import make_robot
from biped.robots.build import GRAVITY_MPS2
from biped.tasks.walking import walk
from biped.tasks.walking3d import start_state_3d


@pytest.fixture(scope="module")
def robot():
    return make_robot("m2")


def test_split_shares_sum_to_the_wrench_and_meet_the_ankle_targets():
    rng = np.random.default_rng(0)
    for _ in range(50):
        C_l, C_r = rng.normal(size=(2, 6)), rng.normal(size=(2, 6))
        W = rng.normal(scale=50.0, size=6)
        tau_l, tau_r = rng.normal(size=2), rng.normal(size=2)
        W_l = split_wrench_spatial(C_l, C_r, W, 0.3, tau_l, tau_r, 1e-9)
        W_r = W - W_l
        # Four ankle targets, six free components: met exactly as the tie-break vanishes.
        np.testing.assert_allclose(C_l @ W_l, tau_l, atol=1e-5)
        np.testing.assert_allclose(C_r @ W_r, tau_r, atol=1e-5)
        # A heavy tie-break keeps the weighted split.
        W_l = split_wrench_spatial(C_l, C_r, W, 0.3, tau_l, tau_r, 1e9)
        np.testing.assert_allclose(W_l, 0.3 * W, atol=1e-5)


def _forces(robot, left_n: float, right_n: float) -> np.ndarray:
    f = np.zeros((len(robot.contact_points), 3))
    for side, load in (("left", left_n), ("right", right_n)):
        for i in robot.contact_points_of(side):
            f[i, 2] = 0.25 * load
    return f


def test_single_support_stance_leg_makes_the_wrench_and_the_ankles_their_local_torques(robot):
    q, v = start_state_3d(robot, speed_mps=0.7, sway_mps=0.1)
    v[4] = 0.2  # some pitch rate, and roll and yaw rates
    v[3] = -0.1
    v[5] = 0.05
    params = Turkey3DParameters(
        desired_speed_mps=0.5, yaw_friction_m=1.0, yaw_friction_coefficient=0.0
    )
    c = TurkeyWalking3D(robot, params)
    c.reset(0.0, first_swing="right")
    tau = c.control(0.05, q, v, _forces(robot, 240.0, 0.0)).copy()
    assert c.leg_state == [LegState.SUPPORT, LegState.SWING]
    names = robot.actuated_joints
    right = [names.index(f"right_{j}") for j in ("hip_yaw", "hip_roll", "hip_pitch")]
    rows = SpatialLeg(robot, "left").relative_jacobian(q).T
    stance = tau[[names.index(f"left_{j}") for j in LEG_JOINTS]]
    # The stance leg's torques put W on the body, plus the swing hip's moment to cancel; the
    # swing hip joint j turns about a_j, the last three entries of -J_rel[:, j].
    swing_axes = -SpatialLeg(robot, "right").relative_jacobian(q)[3:6].T
    swing_moment = sum(tau[right[j]] * swing_axes[j] for j in COMPENSATED_SWING_JOINTS)
    wrench = np.linalg.solve(rows, stance)
    expected = c.wrench.copy()
    expected[3:] += swing_moment
    ankle_pitch, ankle_roll = stance[4], stance[5]
    # The stance hip yaw may be bounded by friction; here it is not.
    assert abs(stance[0]) < c.params.yaw_friction_m * 240.0
    np.testing.assert_allclose(wrench, expected, atol=1e-9)
    # Ankles: B_a (v - v_d) in pitch (v 0.7 > 0.5: press the toe), -B_y v_y in roll (the
    # start sways left at 0.1 m/s: press the sole's right edge).
    assert ankle_pitch == pytest.approx(c.params.ankle_pitch_gain_nms_per_m * 0.2, abs=1e-9)
    assert ankle_roll == pytest.approx(-c.params.ankle_roll_gain_nms_per_m * 0.1, abs=1e-9)
    # Soles on z = 0 at the start's set-point height: the height spring gives the weight.
    assert c.wrench[2] == pytest.approx(c.params.height.feedforward_n, abs=1e-6)


def _periodic_touchdown(b_m: float, z0_m: float, stance_s: float) -> TouchdownState:
    """The left foot lands on the frontal pendulum's periodic orbit of half width b."""
    w = math.sqrt(GRAVITY_MPS2 / z0_m)
    return TouchdownState(
        t_s=1.0,
        hip_speed_mps=0.5,
        hip_height_m=z0_m,
        landed_ankle_ahead_of_hip_m=0.0,
        step_length_m=0.2,
        last_stance_time_s=stance_s,
        desired_speed_mps=0.5,
        hip_lateral_speed_mps=b_m * w * math.tanh(0.5 * w * stance_s),
        landed_ankle_left_of_hip_m=b_m,
        swing_hip_left_of_hip_m=-0.092,
    )


def test_lateral_capture_point_keeps_the_periodic_gait():
    """On the periodic orbit the rule returns the orbit's next foot: -b from the body."""
    for b, T in ((0.092, 0.4), (0.12, 0.3), (0.08, 0.5)):
        state = _periodic_touchdown(b, 0.9, T)
        rule = CapturePointLateral(stance_time_s=T, half_width_m=b)
        assert rule.end_left_of_hip_m(state) == pytest.approx(-b, abs=1e-12)


def test_lateral_rules_move_the_foot_where_the_body_goes():
    state = _periodic_touchdown(0.092, 0.9, 0.4)
    assert FixedLateral().end_left_of_hip_m(state) == -0.092
    from dataclasses import replace

    drifting = replace(state, step_mean_lateral_speed_mps=-0.1)
    assert RaibertLateral(gain_s=0.3).end_left_of_hip_m(drifting) == pytest.approx(-0.122)
    rule = M2ReferenceLateral(leg_length_m=0.85)
    moving = replace(state, hip_lateral_speed_mps=-0.2, landed_ankle_left_of_hip_m=0.1)
    # The right leg swings (side -1); the body is 0.1 - 0.0445 m right of the left inner heel.
    angle = -(-0.047 + 2.0 * (0.1 - 0.0445)) + 0.359 * -0.2
    expected = -0.092 + 0.85 * math.sin(angle)
    assert rule.end_left_of_hip_m(moving) == pytest.approx(expected, abs=1e-12)
    # Further from the stance foot, the foot goes further out.
    further = replace(moving, landed_ankle_left_of_hip_m=0.15)
    assert rule.end_left_of_hip_m(further) < rule.end_left_of_hip_m(moving) - 0.05
    # A foot is never placed across the body: the band keeps it outward.
    wild = replace(drifting, step_mean_lateral_speed_mps=2.0)
    assert RaibertLateral(gain_s=0.3).end_left_of_hip_m(wild) == pytest.approx(-0.03)


def test_pendulum_capture_point_keeps_the_periodic_sagittal_gait():
    """The sagittal orbit of speed v at touchdown: the foot at half the step, v/w tanh(wT/2)."""
    z0, T, v = 0.9, 0.4, 0.5
    w = math.sqrt(GRAVITY_MPS2 / z0)
    half_step = v / w * math.tanh(0.5 * w * T)
    state = TouchdownState(
        t_s=1.0,
        hip_speed_mps=v,
        hip_height_m=z0,
        landed_ankle_ahead_of_hip_m=half_step,
        step_length_m=2.0 * half_step,
        last_stance_time_s=T,
        desired_speed_mps=v,
    )
    swing = PendulumCapturePoint(stance_time_s=T).choose(state)
    assert swing.end_ahead_of_hip_m == pytest.approx(half_step, abs=1e-12)


def test_instantaneous_capture_point_lands_the_periodic_gait_at_the_end_of_a_stance():
    """At the end of a stance on both planes' periodic orbits (body midway between the feet,
    moving towards the swing side at b w tanh(w T / 2), forward at v_d), the rule asks for the
    orbit's next foot: half a step ahead, b outward."""
    z0, T, v, b = 0.9, 0.3, 0.5, 0.14
    w = math.sqrt(GRAVITY_MPS2 / z0)
    state = TouchdownState(
        t_s=1.0,
        hip_speed_mps=v,
        hip_height_m=z0,
        landed_ankle_ahead_of_hip_m=-0.1,
        step_length_m=0.2,
        last_stance_time_s=T,
        desired_speed_mps=v,
        hip_lateral_speed_mps=-b * w * math.tanh(0.5 * w * T),
        landed_ankle_left_of_hip_m=b,
        swing_hip_left_of_hip_m=-0.092,
    )
    swing = InstantaneousCapturePoint(stance_time_s=T, half_width_m=b).update(state)
    assert swing.end_ahead_of_hip_m == pytest.approx(v / w * math.tanh(0.5 * w * T), abs=1e-12)
    assert swing.end_left_of_hip_m == pytest.approx(-b, abs=1e-12)


def test_a_policy_with_update_is_asked_again_during_the_swing(robot):
    """The swing leg's end follows InstantaneousCapturePoint.update tick by tick."""
    c = make_controller_3d(robot, "capture-point", 0.5)
    q, v = start_state_3d(robot, speed_mps=0.5)
    c.reset(0.0, first_swing="right")
    c.control(0.0, q, v, _forces(robot, 240.0, 0.0))
    first = c.swing_of_leg[1]
    v[0] = 0.9
    for k in range(1, 60):  # the velocity filter follows within 50 ms
        c.control(k * 1e-3, q, v, _forces(robot, 240.0, 0.0))
    assert c.swing_of_leg[1].end_ahead_of_hip_m > first.end_ahead_of_hip_m + 0.05


def test_spatial_placement_combines_the_planes():
    policy = SpatialPlacement(FixedPlacement(0.2, 0.3), FixedLateral(0.01))
    swing = policy.choose(_periodic_touchdown(0.092, 0.9, 0.4))
    assert (swing.end_ahead_of_hip_m, swing.swing_time_s) == (0.2, 0.3)
    assert swing.end_left_of_hip_m == pytest.approx(-0.102)


@pytest.mark.parametrize("name", ["raibert", "capture-point"])
def test_centre_of_pressure_stays_on_the_sole_on_every_tick(robot, name):
    """The ankle torques of every stance foot demand a centre of pressure on its sole.

    (Within the sole, not always within its margin: the bound keeps zero ankle torque allowed,
    and with a large horizontal ground force zero torque itself moves the centre of pressure.)
    """
    c = make_controller_3d(robot, name, 0.5)
    spec = robot.spec
    seen = []
    control = c.control

    def checked(t_s, q, v, f):
        tau = control(t_s, q, v, f)
        for leg in (0, 1):
            x, y = c.cop_m[leg]
            if not math.isnan(x):
                seen.append((x, y))
        return tau

    c.control = checked
    walk(robot, c, 1.5)
    cop = np.array(seen)
    assert len(cop) > 500
    assert cop[:, 0].min() >= -spec.heel_behind_ankle_m
    assert cop[:, 0].max() <= spec.toe_ahead_of_ankle_m
    assert np.abs(cop[:, 1]).max() <= 0.5 * spec.foot_width_m


@pytest.mark.parametrize("loaded", ["flat", "toe"])
def test_stance_yaw_torque_is_bounded_by_the_friction_torque_about_the_centre_of_pressure(
    robot, loaded
):
    """Four corners loaded equally hold ``mu N`` times the half diagonal about the centre; the
    two toe corners alone hold ``mu N`` times the half width (the friction of the points)."""
    spec = robot.spec
    q, v = start_state_3d(robot, speed_mps=0.5, sway_mps=0.0)
    v[5] = -3.0  # a fast yaw: the yaw spring-damper asks far more than friction holds
    mu = 0.4
    c = TurkeyWalking3D(robot, Turkey3DParameters(yaw_friction_coefficient=mu))
    c.reset(0.0, first_swing="right")
    load = 240.0
    f = np.zeros((len(robot.contact_points), 3))
    points = [i for i in robot.contact_points_of("left")]
    if loaded == "toe":
        points = [i for i in points if "front" in robot.contact_points[i].name]
    for i in points:
        f[i, 2] = load / len(points)
    tau = c.control(0.05, q, v, f)
    yaw = tau[robot.actuated_joints.index("left_hip_yaw")]
    half_length = 0.5 * (spec.toe_ahead_of_ankle_m + spec.heel_behind_ankle_m)
    half_width = 0.5 * spec.foot_width_m
    arm = math.hypot(half_length, half_width) if loaded == "flat" else half_width
    assert abs(yaw) == pytest.approx(mu * load * arm, rel=1e-12)


def _icp_state(vy_mps: float, stance_left_m: float, offset_m: float = 0.0) -> TouchdownState:
    """A right swing next (the left foot ``stance_left_m`` left of the body origin)."""
    return TouchdownState(
        t_s=1.0,
        hip_speed_mps=0.5,
        hip_height_m=0.9,
        landed_ankle_ahead_of_hip_m=-0.1,
        step_length_m=0.2,
        last_stance_time_s=0.3,
        desired_speed_mps=0.5,
        hip_lateral_speed_mps=vy_mps,
        landed_ankle_left_of_hip_m=stance_left_m,
        swing_hip_left_of_hip_m=-0.092,
        lateral_offset_m=offset_m,
    )


def test_instantaneous_capture_point_keeps_the_swing_foot_outward_of_the_stance_foot():
    """A fast sway towards the stance side puts the capture point across the stance foot; the
    swing foot lands no closer than ``min_separation_m`` on its own side instead."""
    rule = InstantaneousCapturePoint(min_outward_m=-1.0, min_separation_m=0.12)
    # Swaying left at 1 m/s over a stance foot 0.05 m to the left: the capture point (about
    # 0.30 m left) is across the stance foot.
    swing = rule.update(_icp_state(1.0, 0.05))
    assert swing.end_left_of_hip_m == pytest.approx(0.05 - 0.12, abs=1e-12)
    # Without the sway the capture point is well outward, and the bound does nothing.
    free = rule.update(_icp_state(0.0, 0.05))
    unbounded = InstantaneousCapturePoint(min_outward_m=-1.0).update(_icp_state(0.0, 0.05))
    assert free.end_left_of_hip_m == pytest.approx(unbounded.end_left_of_hip_m, abs=1e-12)
    assert free.end_left_of_hip_m < 0.05 - 0.12


def test_instantaneous_capture_point_steers_back_to_the_walking_line():
    """Off the line by d, the lateral capture point is taken of v_y + d / tau (at most the
    bound): the foot lands ``(d / tau) / w`` further out on the side of the offset, outward of
    the body's capture point, and the pendulum falls back towards the line."""
    w = math.sqrt(GRAVITY_MPS2 / 0.9)
    tau = 5.0
    on_line = InstantaneousCapturePoint(line_time_constant_s=tau).update(_icp_state(0.0, 0.1))
    left = InstantaneousCapturePoint(line_time_constant_s=tau).update(_icp_state(0.0, 0.1, 0.2))
    far = InstantaneousCapturePoint(line_time_constant_s=tau).update(_icp_state(0.0, 0.1, 5.0))
    # 0.2 m left of the line: a lateral speed command of -0.04 m/s moves the foot left.
    assert left.end_left_of_hip_m - on_line.end_left_of_hip_m == pytest.approx(
        0.2 / tau / w, abs=1e-12
    )
    # Far off the line the command is bounded by max_line_speed_mps (0.1 m/s).
    assert far.end_left_of_hip_m - on_line.end_left_of_hip_m == pytest.approx(0.1 / w, abs=1e-12)


def _foot_forces(robot, loads_n: dict[str, tuple[float, float]]) -> np.ndarray:
    """Point forces with (heel, toe) loads per foot, each shared by its two corners."""
    f = np.zeros((len(robot.contact_points), 3))
    for side, (heel_n, toe_n) in loads_n.items():
        for i in robot.contact_points_of(side):
            back = "back" in robot.contact_points[i].name
            f[i, 2] = 0.5 * (heel_n if back else toe_n)
    return f


@pytest.mark.parametrize("fast", [True, False])
def test_a_leg_that_lands_and_leaves_again_swings_on_its_own_side(robot, fast):
    """The right foot lands (the decision is then for the left leg's swing), carries little,
    and trails as the body passes: it leaves support again before the left has. Its new swing
    is decided for the right side, not the left leg's (the kernel's tick and the Python's)."""
    policy = SpatialPlacement(FixedPlacement(0.1, 0.35), FixedLateral())
    c = TurkeyWalking3D(robot, placement=policy, fast=fast)
    q, v = start_state_3d(robot, speed_mps=0.5, sway_mps=0.0)
    q[robot.joint_q_index("right_hip_pitch")] += 0.1  # the right ankle behind the hip
    c.reset(0.0, first_swing="right")
    dt = 1e-3
    air = _foot_forces(robot, {"left": (120.0, 120.0), "right": (0.0, 0.0)})
    landed = _foot_forces(robot, {"left": (120.0, 120.0), "right": (0.0, 50.0)})
    k = 0
    while c.leg_state[1] != LegState.SUPPORT:
        c.control(k * dt, q, v, air if k * dt < 0.25 else landed)
        k += 1
        assert k < 400, "the right foot never landed"
    assert c.steps == 1
    assert c.swing_params.end_left_of_hip_m > 0.0  # decided for the left leg
    while c.leg_state[1] == LegState.SUPPORT:
        c.control(k * dt, q, v, landed)
        k += 1
        assert k < 800, "the right leg never left support"
    assert c.leg_state[0] == LegState.SUPPORT
    assert c.steps == 1  # no new step: the left never swung
    assert len(c.touchdowns) == 1
    half = robot.spec.hip_spacing_half_m
    assert c.swing_of_leg[1].end_left_of_hip_m == pytest.approx(-half)
    assert c.swing_params.end_left_of_hip_m == pytest.approx(-half)


def _lipm_step_ratio(gain_s: float, w: float, stance_s: float) -> float:
    """A speed error's ratio over one stance of the linear inverted pendulum whose foot lands
    ``gain_s`` times the speed ahead of the body, integrated numerically (RK4)."""
    ratios = []
    for dv in (0.0, 1e-3):
        v0 = 0.4 + dv
        xi, v = -gain_s * v0, v0  # the body behind its new foot
        n = 4000
        h = stance_s / n
        for _ in range(n):
            k1x, k1v = v, w * w * xi
            k2x, k2v = v + 0.5 * h * k1v, w * w * (xi + 0.5 * h * k1x)
            k3x, k3v = v + 0.5 * h * k2v, w * w * (xi + 0.5 * h * k2x)
            k4x, k4v = v + h * k3v, w * w * (xi + h * k3x)
            xi += h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x)
            v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)
        ratios.append(v)
    return (ratios[1] - ratios[0]) / 1e-3


def test_the_3d_raibert_gains_sit_inside_the_pendulums_stable_band():
    """A foot at ``K v`` from the body changes a speed error by ``cosh(wT) - K w sinh(wT)``
    per step (the band the presets' gains are chosen in): checked against the integrated
    pendulum, and the presets' ``T/2 + k`` and ``k_y`` inside it."""
    from biped.control.presets import (
        RAIBERT_GAIN_3D_S,
        RAIBERT_LATERAL_GAIN_3D_S,
        STANCE_TIME_3D_S,
    )
    from biped.tasks.walking3d import START_HIP_HEIGHT_3D_M

    w = math.sqrt(GRAVITY_MPS2 / START_HIP_HEIGHT_3D_M)
    T = STANCE_TIME_3D_S
    c, s = math.cosh(w * T), math.sinh(w * T)
    for K in (0.1, 0.35, 0.6):
        assert _lipm_step_ratio(K, w, T) == pytest.approx(c - K * w * s, abs=1e-6)
    low, high = (c - 1.0) / (w * s), (c + 1.0) / (w * s)
    assert (low, high) == pytest.approx((0.176, 0.533), abs=1e-3)
    for K in (T / 2.0 + RAIBERT_GAIN_3D_S, RAIBERT_LATERAL_GAIN_3D_S):
        assert low < K < high
    # The sagittal gain is the dead-beat one: a speed error is gone after one step.
    assert abs(_lipm_step_ratio(T / 2.0 + RAIBERT_GAIN_3D_S, w, T)) < 0.05


def test_raibert_lateral_on_the_current_speed_keeps_the_periodic_gait():
    """Read at the landing, ``y_hip + k_y v_y`` is the periodic gait of half width
    ``b = y_hip / (1 - k_y w tanh(w T / 2))``: its next foot is ``-b``."""
    z0, T, k_y, y_hip = 0.9, 0.4, 0.25, 0.092
    w = math.sqrt(GRAVITY_MPS2 / z0)
    b = y_hip / (1.0 - k_y * w * math.tanh(0.5 * w * T))
    # The right leg lands next: the body is moving right, towards it.
    state = replace(
        _periodic_touchdown(b, z0, T), hip_lateral_speed_mps=-b * w * math.tanh(0.5 * w * T)
    )
    rule = RaibertLateral(gain_s=k_y, use_step_mean_speed=False)
    assert rule.end_left_of_hip_m(state) == pytest.approx(-b, abs=1e-12)
    # The step-mean variant reads the drift instead (none here).
    assert RaibertLateral(gain_s=k_y).end_left_of_hip_m(state) == pytest.approx(-y_hip)


def test_following_placement_holds_the_summed_error_during_the_swing():
    """Raibert's foot follows the speed now; the summed step error changes only at touchdowns."""
    raibert = RaibertPlacement(gain_s=0.15, stance_time_s=0.4, integral_gain_m_per_mps=0.05)
    policy = FollowingPlacement(raibert, RaibertLateral(gain_s=0.25, use_step_mean_speed=False))
    touchdown = replace(
        _periodic_touchdown(0.12, 0.9, 0.4), hip_speed_mps=0.6, step_mean_speed_mps=0.7
    )
    first = policy.choose(touchdown)
    summed = 0.05 * (0.7 - 0.5)
    assert first.end_ahead_of_hip_m == pytest.approx(0.6 * 0.2 + 0.15 * 0.1 + summed)
    later = replace(touchdown, hip_speed_mps=0.8, hip_lateral_speed_mps=-0.3)
    for _ in range(3):  # asked again and again: the summed error stays
        swing = policy.update(later)
    assert swing.end_ahead_of_hip_m == pytest.approx(0.8 * 0.2 + 0.15 * 0.3 + summed)
    assert swing.end_left_of_hip_m == pytest.approx(-0.092 - 0.25 * 0.3)
    assert raibert.integral.total == pytest.approx(0.2)


def test_instantaneous_capture_point_sums_step_errors_only_at_decisions():
    """With ``integral_gain_m_per_mps`` the foot moves by the summed step errors, added at each
    decision (a step taken) and held while the swing follows the body."""
    state = replace(_periodic_touchdown(0.12, 0.9, 0.4), step_mean_speed_mps=0.7)
    plain = InstantaneousCapturePoint().update(state).end_ahead_of_hip_m
    policy = InstantaneousCapturePoint(integral_gain_m_per_mps=0.05)
    assert policy.choose(state).end_ahead_of_hip_m == pytest.approx(plain + 0.05 * 0.2)
    for _ in range(3):
        assert policy.update(state).end_ahead_of_hip_m == pytest.approx(plain + 0.05 * 0.2)
    # A decision without a step (a leg re-deciding its swing) adds nothing.
    policy.choose(replace(state, step_length_m=0.0))
    assert policy.integral.total == pytest.approx(0.2)
    policy.reset()
    assert policy.update(state).end_ahead_of_hip_m == pytest.approx(plain)
