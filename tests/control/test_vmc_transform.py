"""The VMC transform: the hand-derived planar leg against Pinocchio, and J^T F against statics."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from biped.control.planar_leg import (
    horizontal_force_for_ankle_torque,
    stance_jacobian,
    stance_torques,
    two_link_ik,
)
from biped.control.vmc import FrameVMC
from biped.robots import make_robot


@pytest.fixture(scope="module")
def flamingo():
    return make_robot("spring-flamingo")


@pytest.fixture(scope="module")
def m2():
    return make_robot("m2")


def _random_planar_q(robot, rng):
    q = robot.neutral_configuration()
    q[0] = rng.uniform(-2.0, 2.0)
    q[1] = rng.uniform(0.3, 1.2)
    q[2:] = rng.uniform(-np.pi, np.pi, robot.nq - 2)
    return q


@pytest.mark.parametrize("side", ["left", "right"])
def test_closed_form_jacobian_equals_pinocchio(flamingo, side):
    spec = flamingo.spec
    vmc = FrameVMC(flamingo, "body", f"{side}_foot")
    cols = [flamingo.joint_v_index(f"{side}_{j}") for j in ("ankle", "knee", "hip")]
    rng = np.random.default_rng(0)
    worst = 0.0
    for _ in range(1000):
        q = _random_planar_q(flamingo, rng)
        i = flamingo.joint_q_index(f"{side}_hip")
        J_closed = stance_jacobian(q[2], q[i], q[i + 1], spec.thigh_length_m, spec.shin_length_m)
        J_pin = vmc.relative_jacobian(q)
        worst = max(worst, np.abs(J_pin[:, cols] - J_closed).max())
        # The wrench is internal: the base columns vanish, and so does the other leg.
        others = [c for c in range(flamingo.nv) if c not in cols]
        assert np.abs(J_pin[:, others]).max() <= 1e-12
    assert worst <= 1e-10


def _external_pair(model, data, q, frame_a, frame_b, force, moment):
    """Wrench (force, moment about A's origin) on frame A's joint and its reaction on B's joint."""
    pin.framesForwardKinematics(model, data, q)
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    p_a = data.oMf[frame_a].translation
    world = pin.Force(force, moment + np.cross(p_a, force))
    for frame, sign in ((frame_a, 1.0), (frame_b, -1.0)):
        joint = model.frames[frame].parentJoint
        fext[joint] = fext[joint] + data.oMi[joint].actInv(pin.Force(sign * world.vector))
    return fext


def test_jt_f_holds_a_static_pose_planar(flamingo):
    """J^T F is what the joints apply; rnea with F as an external load needs exactly -J^T F."""
    model = flamingo.model.copy()
    model.gravity = pin.Motion.Zero()
    data = model.createData()
    vmc = FrameVMC(flamingo, "body", "left_foot")
    spec = flamingo.spec
    rng = np.random.default_rng(1)
    zero = np.zeros(model.nv)
    for _ in range(50):
        q = _random_planar_q(flamingo, rng)
        fx, fz, my = rng.uniform(-200.0, 200.0, 3)
        fext = _external_pair(
            model,
            data,
            q,
            vmc.frame_a,
            vmc.frame_b,
            np.array([fx, 0.0, fz]),
            np.array([0.0, my, 0.0]),
        )
        hold = pin.rnea(model, data, q, zero, zero, fext)
        tau = vmc.torques(q, [fx, fz, my])
        assert np.abs(hold + tau).max() <= 1e-9
        assert np.abs(hold[:3]).max() <= 1e-9  # no base force: the wrench is internal
        i = flamingo.joint_q_index("left_hip")
        closed = stance_torques(
            q[2], q[i], q[i + 1], spec.thigh_length_m, spec.shin_length_m, fx, fz, my
        )
        legs = [flamingo.joint_v_index(f"left_{j}") for j in ("ankle", "knee", "hip")]
        np.testing.assert_allclose(closed, tau[legs], atol=1e-9)


def test_jt_f_holds_a_static_pose_3d(m2):
    model = m2.model.copy()
    model.gravity = pin.Motion.Zero()
    data = model.createData()
    vmc = FrameVMC(m2, "body", "left_foot")
    rng = np.random.default_rng(2)
    zero = np.zeros(model.nv)
    for _ in range(50):
        q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
        q[3:7] = pin.Quaternion(pin.exp3(rng.uniform(-1.0, 1.0, 3))).coeffs()
        q[7:] = rng.uniform(-1.5, 1.5, model.nq - 7)
        wrench = rng.uniform(-100.0, 100.0, 6)
        fext = _external_pair(model, data, q, vmc.frame_a, vmc.frame_b, wrench[:3], wrench[3:])
        hold = pin.rnea(model, data, q, zero, zero, fext)
        tau = vmc.torques(q, wrench)
        assert np.abs(hold + tau).max() <= 1e-9
        assert np.abs(tau[:6]).max() <= 1e-9


def test_ankle_row_inverts(flamingo):
    spec = flamingo.spec
    rng = np.random.default_rng(3)
    for _ in range(100):
        p, h = rng.uniform(-0.5, 0.5, 2)
        k = rng.uniform(0.1, 1.5)
        fz, my, tau_a = rng.uniform(-150.0, 150.0, 3)
        fx = horizontal_force_for_ankle_torque(
            p, h, k, spec.thigh_length_m, spec.shin_length_m, fz, my, tau_a
        )
        ankle, _, _ = stance_torques(p, h, k, spec.thigh_length_m, spec.shin_length_m, fx, fz, my)
        assert abs(ankle - tau_a) <= 1e-9


def test_two_link_ik_reaches_the_point_with_the_foot_level(flamingo):
    spec = flamingo.spec
    vmc = FrameVMC(flamingo, "body", "left_foot")
    data = flamingo.model.createData()
    rng = np.random.default_rng(4)
    for _ in range(100):
        r = rng.uniform(0.3, 0.83)
        angle = rng.uniform(-0.8, 0.8)
        x, z = r * np.sin(angle), -r * np.cos(angle)
        q = flamingo.neutral_configuration()
        q[2] = rng.uniform(-0.4, 0.4)
        i = flamingo.joint_q_index("left_hip")
        q[i : i + 3] = two_link_ik(x, z, q[2], spec.thigh_length_m, spec.shin_length_m)
        assert q[i + 1] >= 0.0
        pin.framesForwardKinematics(flamingo.model, data, q)
        rel = data.oMf[vmc.frame_b].translation - data.oMf[vmc.frame_a].translation
        np.testing.assert_allclose(rel[[0, 2]], [x, z], atol=1e-12)
        np.testing.assert_allclose(data.oMf[vmc.frame_b].rotation, np.eye(3), atol=1e-12)
