"""The 3D leg's fast kernels against Pinocchio: the stance transform, statics, kinematics."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from biped.control.spatial_leg import SpatialLeg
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
        leg = SpatialLeg(robot, side)
        q[leg.q_index] = rng.uniform(JOINT_RANGES_RAD[:, 0], JOINT_RANGES_RAD[:, 1])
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
        reference = vmc.torques(q, wrench)
        worst_tau = max(
            worst_tau, np.abs(leg.stance_torques(q, wrench) - reference[leg.v_index]).max()
        )
        J = vmc.relative_jacobian(q)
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
