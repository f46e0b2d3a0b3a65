"""The 3D leg's fast kernels against Pinocchio: the stance transform, statics, kinematics."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from biped.control.spatial_leg import (
    LEG_JOINTS,
    LegPairSensing,
    SpatialLeg,
    base_rpy,
    single_support_into,
    swing_ik_into,
    swing_ik_rotation_into,
)
from biped.control.vmc import FrameVMC
from biped.robots import build_robot, make_robot, vary
from biped.robots.specs import M2Spec

#: Joint ranges sampled per leg (rad), body to foot: wide, but a leg, not a contortion.
JOINT_RANGES_RAD = np.array(
    [[-1.0, 1.0], [-0.8, 0.8], [-1.6, 1.6], [0.0, 2.6], [-1.2, 1.2], [-0.8, 0.8]]
)
EPS = np.finfo(float).eps


@pytest.fixture(scope="module")
def m2():
    return make_robot("m2")


def random_configuration(robot, rng: np.random.Generator) -> np.ndarray:
    """A random base pose (uniform rotation) and random joint angles in range, both legs."""
    q = robot.neutral_configuration()
    q[:3] = rng.uniform([-2.0, -2.0, 0.3], [2.0, 2.0, 1.2])
    quaternion = rng.normal(size=4)
    q[3:7] = quaternion / np.linalg.norm(quaternion)
    for side in ("left", "right"):
        index = [robot.joint_q_index(f"{side}_{joint}") for joint in LEG_JOINTS]
        q[index] = rng.uniform(JOINT_RANGES_RAD[:, 0], JOINT_RANGES_RAD[:, 1])
    return q


def test_leg_layout(m2):
    leg = SpatialLeg(m2, "right")
    assert leg.joint_names == (
        "right_hip_yaw",
        "right_hip_roll",
        "right_hip_pitch",
        "right_knee",
        "right_ankle_pitch",
        "right_ankle_roll",
    )
    for name, iq, iv in zip(leg.joint_names, leg.q_index, leg.v_index, strict=True):
        assert m2.joint_q_index(name) == iq
        assert m2.joint_v_index(name) == iv
    assert leg.foot_frame == "right_foot"


@pytest.mark.parametrize("side", ["left", "right"])
def test_stance_transform_equals_frame_vmc(m2, side):
    """J_rel and J_rel^T W equal the Pinocchio transform to 1e-10 at 1000 configurations."""
    leg = SpatialLeg(m2, side)
    vmc = FrameVMC(m2, "body", leg.foot_frame)
    rng = np.random.default_rng(10 if side == "left" else 11)
    worst_tau = worst_jacobian = 0.0
    for _ in range(1000):
        q = random_configuration(m2, rng)
        wrench = rng.uniform(-300.0, 300.0, 6)
        J = vmc.relative_jacobian(q)
        reference = J.T @ wrench  # FrameVMC.torques(q, wrench), without a second Jacobian
        worst_tau = max(
            worst_tau, np.abs(leg.stance_torques(q, wrench) - reference[leg.v_index]).max()
        )
        worst_jacobian = max(
            worst_jacobian, np.abs(leg.relative_jacobian(q) - J[:, leg.v_index]).max()
        )
        # The other leg and the base take no part: the wrench is internal to this leg.
        others = np.setdiff1d(np.arange(m2.nv), leg.v_index)
        assert np.abs(J[:, others]).max() <= 1e-12
    assert worst_tau <= 1e-10
    assert worst_jacobian <= 1e-10


def test_geometry_comes_from_the_model():
    """Another robot of M2's structure (longer legs, wider hips, lower pitch axis) still agrees."""
    robot = build_robot(
        vary(
            M2Spec(),
            thigh_length_m=0.51,
            shin_length_m=0.47,
            hip_spacing_half_m=0.13,
            hip_pitch_below_roll_m=0.04,
            ankle_roll_below_pitch_m=0.03,
        )
    )
    rng = np.random.default_rng(12)
    for side in ("left", "right"):
        leg = SpatialLeg(robot, side)
        vmc = FrameVMC(robot, "body", leg.foot_frame)
        for _ in range(50):
            q = random_configuration(robot, rng)
            wrench = rng.uniform(-300.0, 300.0, 6)
            np.testing.assert_allclose(
                leg.stance_torques(q, wrench), vmc.torques(q, wrench)[leg.v_index], atol=1e-10
            )


def _body_in_fixed_foot(model, data, q, body, foot, foot_in_world) -> pin.SE3:
    """The body's pose when the foot is held at ``foot_in_world``: oMfoot(q0) footMbody(q)."""
    pin.framesForwardKinematics(model, data, q)
    return foot_in_world * data.oMf[foot].actInv(data.oMf[body])


def test_jt_w_equals_virtual_work_of_forward_kinematics(m2):
    """tau_j is the work W does per unit of joint j's motion with the foot held still.

    Independent of any Jacobian: central finite differences of Pinocchio's forward kinematics.
    The body's displacement (origin velocity, rotation vector) is taken in world axes, so
    ``tau_j = F . dp/dq_j + M . dtheta/dq_j``.
    """
    model, data = m2.model, m2.model.createData()
    body, step = m2.frame_id("body"), EPS ** (1.0 / 3.0)
    rng = np.random.default_rng(13)
    for side in ("left", "right"):
        leg = SpatialLeg(m2, side)
        foot = m2.frame_id(leg.foot_frame)
        for _ in range(40):
            q = random_configuration(m2, rng)
            wrench = rng.uniform(-300.0, 300.0, 6)
            pin.framesForwardKinematics(model, data, q)
            foot_in_world = data.oMf[foot].copy()
            work = np.empty(6)
            for k, iq in enumerate(leg.q_index):
                plus, minus = q.copy(), q.copy()
                plus[iq] += step
                minus[iq] -= step
                b_plus = _body_in_fixed_foot(model, data, plus, body, foot, foot_in_world)
                b_minus = _body_in_fixed_foot(model, data, minus, body, foot, foot_in_world)
                velocity = (b_plus.translation - b_minus.translation) / (2.0 * step)
                rate = pin.log3(b_plus.rotation @ b_minus.rotation.T) / (2.0 * step)
                work[k] = wrench[:3] @ velocity + wrench[3:] @ rate
            scale = np.abs(wrench).max()
            np.testing.assert_allclose(
                leg.stance_torques(q, wrench), work, rtol=0.0, atol=np.sqrt(EPS) * scale
            )


def test_jt_w_holds_the_wrench_in_static_equilibrium(m2):
    """rnea, no gravity, W on the body and -W on the foot: the legs' joints must supply -J^T W.

    The torques the joints apply, ``J^T W``, exactly cancel what the external pair asks of them;
    the base needs no force (the pair is internal), and the other leg carries nothing.
    """
    model = m2.model.copy()
    model.gravity = pin.Motion.Zero()
    data = model.createData()
    body = m2.frame_id("body")
    zero = np.zeros(model.nv)
    rng = np.random.default_rng(14)
    for side in ("left", "right"):
        leg = SpatialLeg(m2, side)
        foot = m2.frame_id(leg.foot_frame)
        for _ in range(100):
            q = random_configuration(m2, rng)
            wrench = rng.uniform(-300.0, 300.0, 6)
            pin.framesForwardKinematics(model, data, q)
            # The wrench as a spatial force at the world origin, then into each joint's frame.
            origin = pin.Force(
                wrench[:3], wrench[3:] + np.cross(data.oMf[body].translation, wrench[:3])
            )
            fext = [pin.Force.Zero() for _ in range(model.njoints)]
            for frame, sign in ((body, 1.0), (foot, -1.0)):
                joint = model.frames[frame].parentJoint
                fext[joint] = fext[joint] + data.oMi[joint].actInv(pin.Force(sign * origin.vector))
            hold = pin.rnea(model, data, q, zero, zero, fext)
            scale = np.sqrt(EPS) * np.abs(wrench).max()
            np.testing.assert_allclose(
                leg.stance_torques(q, wrench), -hold[leg.v_index], rtol=0.0, atol=scale
            )
            assert np.abs(np.delete(hold, leg.v_index)).max() <= scale


@pytest.mark.parametrize("side", ["left", "right"])
def test_ankle_in_hip_equals_pinocchio(m2, side):
    leg = SpatialLeg(m2, side)
    data = m2.model.createData()
    hip, foot = m2.frame_id(f"{side}_hip_yaw"), m2.frame_id(leg.foot_frame)
    rng = np.random.default_rng(15)
    for _ in range(200):
        q = random_configuration(m2, rng)
        pin.framesForwardKinematics(m2.model, data, q)
        expected = data.oMf[foot].translation - data.oMf[hip].translation
        np.testing.assert_allclose(leg.ankle_in_hip(q), expected, rtol=0.0, atol=1e-12)


def test_neutral_standing_leg_by_hand(m2):
    """Straight legs, base upright: the ankle hangs a leg length below the hip; a vertical
    force whose line runs through the hip point loads no joint (every axis meets that line or
    is parallel to it); a pitch moment loads the pitch joints alone."""
    spec = m2.spec
    q = m2.neutral_configuration()
    leg = SpatialLeg(m2, "left")
    length = (
        spec.hip_pitch_below_roll_m
        + spec.thigh_length_m
        + spec.shin_length_m
        + spec.ankle_roll_below_pitch_m
    )
    np.testing.assert_allclose(leg.ankle_in_hip(q), [0.0, 0.0, -length], atol=1e-15)
    # A vertical force through the hip point: the roll axes pass through the line of action.
    tau = leg.stance_torques(q, [0.0, 0.0, 100.0, 100.0 * spec.hip_spacing_half_m, 0.0, 0.0])
    np.testing.assert_allclose(tau, np.zeros(6), atol=1e-12)
    # A pitch moment alone loads the three pitch joints with -M_y, as on the planar leg.
    tau = leg.stance_torques(q, [0.0, 0.0, 0.0, 0.0, 7.0, 0.0])
    np.testing.assert_allclose(tau, [0.0, 0.0, -7.0, -7.0, -7.0, 0.0], atol=1e-12)


def test_bad_construction(m2):
    with pytest.raises(ValueError, match="side"):
        SpatialLeg(m2, "middle")
    with pytest.raises(ValueError, match="planar"):
        SpatialLeg(make_robot("spring-flamingo"), "left")


def _pose(robot, leg, body_rpy_rad, angles) -> np.ndarray:
    q = robot.neutral_configuration()
    q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(*body_rpy_rad)).coeffs()
    q[leg.q_index] = angles
    return q


@pytest.mark.parametrize("side", ["left", "right"])
def test_swing_ik_reaches_the_target_with_the_sole_level(m2, side):
    """Pinocchio's forward kinematics of the IK's angles: the ankle on the target (1e-12), the
    sole frame's z axis along world +z, the hip yaw as asked, the knee bent the natural way."""
    leg = SpatialLeg(m2, side)
    data = m2.model.createData()
    hip, foot, sole = (m2.frame_id(f) for f in (f"{side}_hip_yaw", leg.foot_frame, leg.sole_frame))
    rng = np.random.default_rng(16)
    reached = 0
    for _ in range(500):
        target = rng.uniform([-0.4, -0.3, -0.88], [0.4, 0.3, -0.4])
        rpy = rng.uniform([-0.4, -0.4, -np.pi], [0.4, 0.4, np.pi])
        yaw = rng.uniform(-0.6, 0.6)
        try:
            angles = leg.swing_ik(target, rpy, yaw, strict=True)
        except ValueError:
            continue
        reached += 1
        pin.framesForwardKinematics(m2.model, data, _pose(m2, leg, rpy, angles))
        ankle = data.oMf[foot].translation - data.oMf[hip].translation
        np.testing.assert_allclose(ankle, target, rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(data.oMf[sole].rotation[:, 2], [0, 0, 1], rtol=0, atol=1e-12)
        assert angles[0] == yaw
        assert 0.0 <= angles[3] <= np.pi
    assert reached >= 400  # the box lies mostly inside the workspace: the test tested


def test_swing_ik_inverts_ankle_in_hip(m2):
    """From a pose with the sole level, IK of the measured ankle gives back the leg's angles."""
    rng = np.random.default_rng(17)
    data = m2.model.createData()
    for side in ("left", "right"):
        leg = SpatialLeg(m2, side)
        sole = m2.frame_id(leg.sole_frame)
        for _ in range(300):
            angles = rng.uniform(
                [-1.0, -0.5, -1.0, 0.05, -1.0, -0.5], [1.0, 0.5, 1.0, 2.0, 1.0, 0.5]
            )
            # Turn the body so that the sole is level: R_body = Rz(psi) R_sole_in_body^T.
            pin.framesForwardKinematics(m2.model, data, _pose(m2, leg, np.zeros(3), angles))
            sole_in_body = data.oMf[sole].rotation
            body = pin.rpy.rpyToMatrix(0.0, 0.0, rng.uniform(-np.pi, np.pi)) @ sole_in_body.T
            rpy = pin.rpy.matrixToRpy(body)
            q = _pose(m2, leg, rpy, angles)
            if leg.ankle_in_hip(q) @ body[:, 2] > -0.05:
                continue  # the ankle above the hip: the other branch of the hip roll
            np.testing.assert_allclose(
                leg.swing_ik(leg.ankle_in_hip(q), rpy, angles[0], strict=True),
                angles,
                rtol=0.0,
                atol=1e-9,
            )


def test_swing_ik_out_of_reach(m2):
    """strict raises, naming the field; otherwise the leg points at the target, knee straight."""
    leg = SpatialLeg(m2, "left")
    data = m2.model.createData()
    target, rpy = np.array([0.3, 0.2, -1.0]), np.array([0.1, -0.2, 0.3])
    with pytest.raises(ValueError, match="ankle_target_m"):
        leg.swing_ik(target, rpy, 0.2, strict=True)
    angles = leg.swing_ik(target, rpy, 0.2)
    assert angles[3] == 0.0
    pin.framesForwardKinematics(m2.model, data, _pose(m2, leg, rpy, angles))
    hip, ankle = (
        data.oMf[m2.frame_id(f"left_{j}")].translation for j in ("hip_pitch", "ankle_pitch")
    )
    gap = target - (
        data.oMf[m2.frame_id(leg.foot_frame)].translation
        - data.oMf[m2.frame_id("left_hip_yaw")].translation
    )
    # The ankle link is placed as for the target, so the gap runs along the straight leg.
    np.testing.assert_allclose(np.cross(gap, ankle - hip), np.zeros(3), atol=1e-12)
    assert gap @ (ankle - hip) > 0.0
    np.testing.assert_allclose(
        data.oMf[m2.frame_id("left_sole")].rotation[:, 2], [0, 0, 1], atol=1e-12
    )
    with pytest.raises(ValueError, match="body_rpy_rad"):
        leg.swing_ik(target, [0.0, np.nan, 0.0])
    with pytest.raises(ValueError, match="ankle_target_m"):
        leg.swing_ik([0.0, 0.0], rpy)


def _ankle_torques_for_pressure(robot, leg, q, cop_m, force_n):
    """rnea, no gravity: the ankle (pitch, roll) torques that hold the ground's force ``force_n``
    (foot axes) acting at ``cop_m`` (foot frame): an independent statics of the foot."""
    model = robot.model.copy()
    model.gravity = pin.Motion.Zero()
    data = model.createData()
    joint = model.frames[robot.frame_id(leg.foot_frame)].parentJoint
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    fext[joint] = pin.Force(force_n, np.cross(cop_m, force_n))
    zero = np.zeros(model.nv)
    hold = pin.rnea(model, data, q, zero, zero, fext)
    return hold[leg.v_index[4]], hold[leg.v_index[5]]


def test_cop_bounds_are_the_sole_corners(m2):
    """A normal force on a corner of the sole (the robot's contact points) needs the extreme
    ankle torques: the bounds are those of the corners, shrunk by the margin."""
    rng = np.random.default_rng(18)
    leg = SpatialLeg(m2, "right")
    q = random_configuration(m2, rng)
    q[leg.q_index[5]] = 0.0
    fn = 180.0
    for margin in (0.0, 0.01):
        bounds = leg.ankle_torque_bounds(fn, margin)
        for i in m2.contact_points_of("right"):
            corner = m2.contact_points[i].local_position_m.copy()
            corner[:2] -= margin * np.sign(corner[:2])
            pitch, roll = _ankle_torques_for_pressure(m2, leg, q, corner, np.array([0, 0, fn]))
            front = corner[0] > 0.0
            left = corner[1] > 0.0
            assert pitch == pytest.approx(bounds.pitch_high_nm if front else bounds.pitch_low_nm)
            assert roll == pytest.approx(bounds.roll_low_nm if left else bounds.roll_high_nm)
    assert leg.ankle_torque_bounds(-5.0, 0.01) == leg.ankle_torque_bounds(0.0, 0.0)
    assert leg.ankle_torque_bounds(0.0, 0.0).pitch_high_nm == 0.0


def test_cop_bounds_keep_the_pressure_on_the_sole(m2):
    """Torques inside the bounds never need the pressure off the (margined) sole; with the
    ankle roll at 0 the bounds are exact: inside them exactly when the pressure is inside."""
    rng = np.random.default_rng(19)
    leg = SpatialLeg(m2, "left")
    sole, margin = leg.sole, 0.01
    outside_seen = inside_seen = 0
    for k in range(300):
        q = random_configuration(m2, rng)
        roll = 0.0 if k % 2 else rng.uniform(-0.5, 0.5)
        q[leg.q_index[5]] = roll
        fn = rng.uniform(20.0, 300.0)
        fx, fy = rng.uniform(-0.7, 0.7, 2) * fn / np.sqrt(2.0)
        x = rng.uniform(-1.5 * sole.heel_behind_ankle_m, 1.2 * sole.toe_ahead_of_ankle_m)
        y = rng.uniform(-1.5, 1.5) * sole.half_width_m
        cop = np.array([x, y, -sole.sole_below_ankle_m])
        pitch, tau_roll = _ankle_torques_for_pressure(m2, leg, q, cop, np.array([fx, fy, fn]))
        b = leg.ankle_torque_bounds(fn, margin, fx, fy, roll)
        allowed = (b.pitch_low_nm - 1e-9 <= pitch <= b.pitch_high_nm + 1e-9) and (
            b.roll_low_nm - 1e-9 <= tau_roll <= b.roll_high_nm + 1e-9
        )
        on_sole = (
            -sole.heel_behind_ankle_m + margin <= x <= sole.toe_ahead_of_ankle_m - margin
            and abs(y) <= sole.half_width_m - margin
        )
        if allowed:
            assert on_sole
        if roll == 0.0:
            assert allowed == on_sole
        inside_seen += on_sole
        outside_seen += not on_sole
    assert inside_seen > 50 and outside_seen > 50


def test_cop_bounds_refuse_a_margin_wider_than_the_sole(m2):
    leg = SpatialLeg(m2, "left")
    with pytest.raises(ValueError, match="margin_m"):
        leg.ankle_torque_bounds(100.0, leg.sole.half_width_m)
    with pytest.raises(ValueError, match="normal_force_n"):
        leg.ankle_torque_bounds(np.inf, 0.01)


def test_cop_bounds_corners_land_on_the_sole_with_the_ankle_rolled(m2):
    """Rolled ankle, sideways and fore-aft ground force: at each corner of the torque box the
    pressure (solved from rnea's statics, affine in the pressure point) is on the margined sole,
    and the box touches the sole's front and back edges: it is the largest such box."""
    rng = np.random.default_rng(20)
    leg = SpatialLeg(m2, "left")
    sole, margin, depth = leg.sole, 0.01, leg.sole.sole_below_ankle_m
    for _ in range(40):
        q = random_configuration(m2, rng)
        roll = rng.uniform(-0.5, 0.5)
        q[leg.q_index[5]] = roll
        fn = rng.uniform(20.0, 300.0)
        force = np.array([*(rng.uniform(-0.5, 0.5, 2) * fn), fn])
        b = leg.ankle_torque_bounds(fn, margin, force[0], force[1], roll)

        def torques(x, y, q=q, force=force):
            cop = np.array([x, y, -depth])
            return np.array(_ankle_torques_for_pressure(m2, leg, q, cop, force))

        t0 = torques(0.0, 0.0)
        A = np.column_stack([torques(1.0, 0.0) - t0, torques(0.0, 1.0) - t0])
        xs = []
        for pitch in (b.pitch_low_nm, b.pitch_high_nm):
            for tau_roll in (b.roll_low_nm, b.roll_high_nm):
                x, y = np.linalg.solve(A, np.array([pitch, tau_roll]) - t0)
                assert -sole.heel_behind_ankle_m + margin - 1e-9 <= x
                assert x <= sole.toe_ahead_of_ankle_m - margin + 1e-9
                assert abs(y) <= sole.half_width_m - margin + 1e-9
                xs.append(x)
        assert min(xs) == pytest.approx(-sole.heel_behind_ankle_m + margin, abs=1e-9)
        assert max(xs) == pytest.approx(sole.toe_ahead_of_ankle_m - margin, abs=1e-9)


def test_sensing_both_legs_in_one_call_equals_pinocchio(m2):
    """Every field of :func:`sense_into` against Pinocchio's frames, velocities and FrameVMC."""
    sensing = LegPairSensing(m2)
    model, data = m2.model, m2.model.createData()
    body_frame = m2.frame_id("body")
    vmcs = [FrameVMC(m2, "body", leg.foot_frame) for leg in sensing.legs]
    rng = np.random.default_rng(21)
    world = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    for _ in range(100):
        q = random_configuration(m2, rng)
        # Keep the pitch inside (-pi/2, pi/2), where roll-pitch-yaw is unique.
        rpy = rng.uniform([-np.pi, -1.4, -np.pi], [np.pi, 1.4, np.pi])
        q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(*rpy)).coeffs()
        v = rng.normal(size=m2.nv)
        forces = rng.uniform(-50.0, 200.0, (len(m2.contact_points), 3))
        body, legs, rows = sensing.sense(q, v, forces)
        pin.forwardKinematics(model, data, q, v)
        pin.updateFramePlacements(model, data)
        np.testing.assert_allclose(
            [body["roll_rad"][0], body["pitch_rad"][0], body["yaw_rad"][0]], rpy, atol=1e-9
        )
        heading = pin.rpy.rpyToMatrix(0.0, 0.0, rpy[2]).T
        twist = pin.getFrameVelocity(model, data, body_frame, world)
        speeds = heading @ twist.linear
        rates = heading @ twist.angular
        for name, value in zip(
            ("forward_speed_mps", "lateral_speed_mps", "vertical_speed_mps"), speeds, strict=True
        ):
            assert body[name][0] == pytest.approx(value, abs=1e-12)
        for name, value in zip(
            ("roll_rate_radps", "pitch_rate_radps", "yaw_rate_radps"), rates, strict=True
        ):
            assert body[name][0] == pytest.approx(value, abs=1e-12)
        origin = data.oMf[body_frame].translation
        for k, (leg, side) in enumerate(zip(sensing.legs, ("left", "right"), strict=True)):
            s = legs[k]
            foot = data.oMf[m2.frame_id(leg.foot_frame)]
            hip = data.oMf[m2.frame_id(f"{side}_hip_yaw")].translation
            from_body = heading @ (foot.translation - origin)
            from_hip = heading @ (foot.translation - hip)
            np.testing.assert_allclose(
                [s["ankle_ahead_of_body_m"], s["ankle_left_of_body_m"], s["ankle_above_body_m"]],
                from_body,
                atol=1e-12,
            )
            np.testing.assert_allclose(
                [s["ankle_ahead_of_hip_m"], s["ankle_left_of_hip_m"], s["ankle_above_hip_m"]],
                from_hip,
                atol=1e-12,
            )
            pitch_axis = data.oMf[m2.frame_id(f"{side}_ankle_pitch")].translation
            np.testing.assert_allclose(
                [
                    s["pitch_axis_ahead_of_body_m"],
                    s["pitch_axis_left_of_body_m"],
                    s["pitch_axis_above_body_m"],
                ],
                heading @ (pitch_axis - origin),
                atol=1e-12,
            )
            sole = data.oMf[m2.frame_id(leg.sole_frame)].translation
            assert s["body_above_sole_m"] == pytest.approx(origin[2] - sole[2], abs=1e-12)
            points = list(m2.contact_points_of(side))
            # The toe: the middle of the sole's two front corners.
            fronts = [i for i in points if "front" in m2.contact_points[i].name]
            toe = np.mean([data.oMf[m2.contact_points[i].frame_id].translation for i in fronts], 0)
            np.testing.assert_allclose(
                [s["toe_ahead_of_body_m"], s["toe_left_of_body_m"], s["toe_above_body_m"]],
                heading @ (toe - origin),
                atol=1e-12,
            )
            heels = [i for i in points if "back" in m2.contact_points[i].name]
            total = forces[points].sum(axis=0)
            assert s["foot_load_n"] == pytest.approx(total[2], abs=1e-9)
            assert s["heel_load_n"] == pytest.approx(forces[heels, 2].sum(), abs=1e-9)
            np.testing.assert_allclose(
                [s["ground_force_x_n"], s["ground_force_y_n"], s["ground_force_normal_n"]],
                foot.rotation.T @ total,
                atol=1e-9,
            )
            assert s["ankle_roll_rad"] == q[leg.q_index[5]]
            np.testing.assert_allclose(
                rows[k], vmcs[k].relative_jacobian(q)[:, leg.v_index].T, atol=1e-10
            )


def test_single_support_solves_the_ankle_rows(m2):
    """F_x, F_y chosen so that the ankles carry the wanted torques; the rest of W unchanged,
    and the leg's torques are J_rel^T of the completed wrench."""
    leg = SpatialLeg(m2, "left")
    rng = np.random.default_rng(22)
    tau = np.empty(6)
    for _ in range(200):
        q = random_configuration(m2, rng)
        rows = leg.relative_jacobian(q).T.copy()
        wrench = rng.uniform(-200.0, 200.0, 6)
        commanded = wrench.copy()
        pitch, roll = rng.uniform(-20.0, 20.0, 2)
        det = single_support_into(rows, wrench, pitch, roll, tau)
        if abs(det) < 1e-3:
            continue  # the leg stretched along the horizontal: no horizontal force does it
        np.testing.assert_array_equal(wrench[2:], commanded[2:])
        np.testing.assert_allclose(tau, leg.stance_torques(q, wrench), atol=1e-9)
        assert tau[4] == pytest.approx(pitch, abs=1e-9)
        assert tau[5] == pytest.approx(roll, abs=1e-9)


@pytest.mark.parametrize("side", ["left", "right"])
def test_swing_ik_of_a_rotation_reaches_the_pitch_axis_target_with_the_sole_level(m2, side):
    """The rotation-matrix entry with ``pitch_axis``: Pinocchio puts the ankle pitch joint's
    origin on the target (1e-12) and the sole level; without ``pitch_axis`` it is swing_ik."""
    leg = SpatialLeg(m2, side)
    data = m2.model.createData()
    hip, pitch_joint, sole = (
        m2.frame_id(f) for f in (f"{side}_hip_yaw", f"{side}_ankle_pitch", leg.sole_frame)
    )
    rng = np.random.default_rng(23)
    out, reference = np.empty(6), np.empty(6)
    for _ in range(300):
        target = rng.uniform([-0.3, -0.2, -0.8], [0.3, 0.2, -0.5])
        rpy = rng.uniform([-0.4, -0.4, -np.pi], [0.4, 0.4, np.pi])
        yaw = rng.uniform(-0.6, 0.6)
        rotation = pin.rpy.rpyToMatrix(*rpy)
        swing_ik_rotation_into(target, rotation, yaw, leg.geometry, leg.lengths_m, True, out)
        pin.framesForwardKinematics(m2.model, data, _pose(m2, leg, rpy, out))
        reached = data.oMf[pitch_joint].translation - data.oMf[hip].translation
        np.testing.assert_allclose(reached, target, rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(data.oMf[sole].rotation[:, 2], [0, 0, 1], rtol=0, atol=1e-12)
        swing_ik_rotation_into(target, rotation, yaw, leg.geometry, leg.lengths_m, False, out)
        swing_ik_into(target, rpy, yaw, leg.geometry, leg.lengths_m, reference)
        np.testing.assert_allclose(out, reference, rtol=0.0, atol=1e-12)


def test_base_rpy_inverts_the_rotation(m2):
    rng = np.random.default_rng(24)
    q = m2.neutral_configuration()
    for _ in range(100):
        rpy = rng.uniform([-3.0, -1.5, -3.0], [3.0, 1.5, 3.0])
        q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(*rpy)).coeffs()
        np.testing.assert_allclose(base_rpy(q, 3), rpy, rtol=0.0, atol=1e-12)
