"""The Numba kinematics of the fast path against Pinocchio's own frame kinematics."""

import math

import numpy as np
import pinocchio as pin
import pytest

from biped.dynamics.kinematics import (
    TreeArrays,
    add_point_force,
    forward_kinematics,
    integrate,
    point_velocity,
)


def random_state(robot, rng):
    m = robot.model
    q = robot.neutral_configuration()
    if robot.planar:
        q[:] = rng.uniform(-1.5, 1.5, m.nq)
    else:
        q[:3] = rng.uniform(-1, 1, 3)
        quat = rng.normal(size=4)
        q[3:7] = quat / np.linalg.norm(quat)
        q[7:] = rng.uniform(-1.5, 1.5, m.nq - 7)
    return q, rng.normal(size=m.nv) * 2.0


def numba_points(robot, q, v):
    """Joint world poses from the Numba forward kinematics, as rotations and origins."""
    tree = TreeArrays.from_model(robot.model)
    poses = np.zeros((robot.model.njoints, 12))
    forward_kinematics(q, tree.joints.ravel(), tree.placements.ravel(), poses.ravel())
    return tree, poses, poses[:, :9].reshape(-1, 3, 3), poses[:, 9:]


@pytest.mark.parametrize("seed", range(5))
def test_contact_points_match_pinocchio(robot, seed):
    rng = np.random.default_rng(seed)
    m = robot.model
    d = m.createData()
    q, v = random_state(robot, rng)
    tree, poses, oR, op = numba_points(robot, q, v)
    pin.forwardKinematics(m, d, q, v)
    pin.updateFramePlacements(m, d)
    for j in range(1, m.njoints):
        np.testing.assert_allclose(oR[j], d.oMi[j].rotation, atol=1e-12)
        np.testing.assert_allclose(op[j], d.oMi[j].translation, atol=1e-12)
    for c in robot.contact_points:
        p = op[c.joint_id] + oR[c.joint_id] @ c.local_position_m
        vel = np.array(point_velocity(c.joint_id, *p, v, tree.joints.ravel(), poses.ravel()))
        expected_v = pin.getFrameVelocity(m, d, c.frame_id, pin.LOCAL_WORLD_ALIGNED).linear
        assert np.abs(p - d.oMf[c.frame_id].translation).max() <= 1e-10
        assert np.abs(vel - expected_v).max() <= 1e-10


@pytest.mark.parametrize("seed", range(5))
def test_point_force_is_jacobian_transpose(robot, seed):
    rng = np.random.default_rng(100 + seed)
    m = robot.model
    d = m.createData()
    q, v = random_state(robot, rng)
    tree, poses, oR, op = numba_points(robot, q, v)
    pin.computeJointJacobians(m, d, q)
    pin.updateFramePlacements(m, d)
    for c in robot.contact_points:
        f = rng.normal(size=3) * 50.0
        p = op[c.joint_id] + oR[c.joint_id] @ c.local_position_m
        tau = np.zeros(m.nv)
        add_point_force(c.joint_id, *p, *f, tree.joints.ravel(), poses.ravel(), tau)
        J = pin.getFrameJacobian(m, d, c.frame_id, pin.LOCAL_WORLD_ALIGNED)[:3]
        assert np.abs(tau - J.T @ f).max() <= 1e-10


@pytest.mark.parametrize("seed", range(5))
def test_integrate_matches_pinocchio(robot, seed):
    rng = np.random.default_rng(200 + seed)
    q, v = random_state(robot, rng)
    tree = TreeArrays.from_model(robot.model)
    for dt in (1e-4, 0.3):  # the small-angle series and the closed form of exp on SE(3)
        mine = q.copy()
        integrate(mine, v, dt, tree.joints.ravel())
        np.testing.assert_allclose(mine, pin.integrate(robot.model, q, v * dt), atol=1e-12)


def test_unsupported_joint_is_refused():
    model = pin.Model()
    model.addJoint(0, pin.JointModelSpherical(), pin.SE3.Identity(), "ball")
    with pytest.raises(ValueError, match="ball"):
        TreeArrays.from_model(model)


def loop_forward_kinematics(q, joints, placements):
    """The joint poses by plain loops over r, c, k (the order the kernel's sums keep), in Python."""
    nj = len(joints)
    poses = np.zeros((nj, 12))
    poses[0, [0, 4, 8]] = 1.0
    for j in range(1, nj):
        code, parent, iq, _ = joints[j]
        R, t = poses[parent, :9].reshape(3, 3), poses[parent, 9:]
        P, p = placements[j, :9].reshape(3, 3), placements[j, 9:]
        before = np.zeros((3, 3))
        origin = np.zeros(3)
        for r in range(3):
            acc = t[r]
            for c in range(3):
                acc += R[r, c] * p[c]
                s = 0.0
                for k in range(3):
                    s += R[r, k] * P[k, c]
                before[r, c] = s
            origin[r] = acc
        if code >= 4:  # prismatic
            for r in range(3):
                origin[r] = origin[r] + before[r, code - 4] * q[iq]
            poses[j, :9], poses[j, 9:] = before.ravel(), origin
            continue
        if code == 0:  # free flyer
            for r in range(3):
                moved = before[r, 0] * q[iq] + before[r, 1] * q[iq + 1]
                origin[r] += moved + before[r, 2] * q[iq + 2]
            x, y, z, w = q[iq + 3 : iq + 7]
            motion = np.array(
                [
                    [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
                ]
            )
        else:
            c, s = math.cos(q[iq]), math.sin(q[iq])
            motion = np.zeros((3, 3))
            a, b = [(1, 2), (2, 0), (0, 1)][code - 1]  # the plane the rotation turns
            motion[code - 1, code - 1] = 1.0
            motion[a, a], motion[a, b], motion[b, a], motion[b, b] = c, -s, s, c
        for r in range(3):
            for c2 in range(3):
                s = 0.0
                for k in range(3):
                    s += before[r, k] * motion[k, c2]
                poses[j, 3 * r + c2] = s
        poses[j, 9:] = origin
    return poses


@pytest.mark.parametrize("seed", range(3))
def test_forward_kinematics_equals_the_loop_order_bit_for_bit(robot, seed):
    """Register arithmetic in the kernel, loops here: the same sums in the same order, so the
    same bits, signed zeros included (some coordinates exactly 0.0 or -0.0)."""
    rng = np.random.default_rng(300 + seed)
    tree = TreeArrays.from_model(robot.model)
    for i in range(40):
        q, _ = random_state(robot, rng)
        q[rng.integers(7 if not robot.planar else 0, robot.nq, 2)] = 0.0 if i % 2 else -0.0
        poses = np.zeros((robot.model.njoints, 12))
        forward_kinematics(q, tree.joints.ravel(), tree.placements.ravel(), poses.ravel())
        expected = loop_forward_kinematics(q, tree.joints, tree.placements)
        assert poses.tobytes() == expected.tobytes()
