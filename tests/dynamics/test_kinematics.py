"""The Numba kinematics of the fast path against Pinocchio's own frame kinematics."""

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
    forward_kinematics(q, tree.joints.ravel(), tree.placements.ravel(), poses.ravel(), np.zeros(18))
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
