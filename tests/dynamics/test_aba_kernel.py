"""The Numba ABA against Pinocchio's: the same accelerations to round-off, on both robots."""

import numpy as np
import pinocchio as pin
import pytest

from biped.dynamics.aba_kernel import (
    PLANAR,
    SPATIAL,
    aba,
    dynamics_constants,
    planar_aba,
    planar_constants,
    planar_scratch_size,
    scratch_size,
    tree_constants,
)
from biped.dynamics.kinematics import TreeArrays


def _random_state(robot, rng: np.random.Generator):
    model = robot.model
    if robot.planar:
        q = rng.uniform(-1.5, 1.5, size=model.nq)
    else:
        q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
    return q, rng.normal(size=model.nv) * 2.0, rng.normal(size=model.nv) * 20.0


@pytest.mark.parametrize("gravity", [True, False])
def test_numba_aba_equals_pinocchio_aba(robot, gravity):
    """50 seeded states (any posture, speeds of 2 rad/s, torques of 20 N m): every acceleration
    within 1e-10 relative of pin.aba's (accelerations reach 1e4 on the light feet)."""
    model = robot.model.copy()
    if not gravity:
        model.gravity = pin.Motion.Zero()
    data = model.createData()
    tree = TreeArrays.from_model(model)
    joints, placements = tree.joints.ravel(), tree.placements.ravel()
    dyn = dynamics_constants(model)
    scratch = np.full(scratch_size(model.njoints), np.nan)  # nothing read before it is written
    ddq = np.zeros(model.nv)
    rng = np.random.default_rng(11)
    for _ in range(50):
        q, v, tau = _random_state(robot, rng)
        aba(q, v, tau, joints, placements, dyn, scratch, ddq)
        expected = pin.aba(model, data, q, v, tau)
        assert np.all(np.abs(ddq - expected) <= 1e-10 * np.maximum(1.0, np.abs(expected)))


def test_at_rest_without_torque_the_robot_falls_at_g(robot):
    """No velocity, no torque, the joints free: the base accelerates down at g, nothing else
    moves relative to it (an independent check, not against Pinocchio)."""
    model = robot.model
    tree = TreeArrays.from_model(model)
    ddq = np.zeros(model.nv)
    q = pin.neutral(model)
    aba(q, np.zeros(model.nv), np.zeros(model.nv), tree.joints.ravel(),
        tree.placements.ravel(), dynamics_constants(model),
        np.zeros(scratch_size(model.njoints)), ddq)  # fmt: skip
    expected = np.zeros(model.nv)
    if robot.planar:
        expected[1] = -9.81  # the prismatic z of the base
    else:
        expected[2] = -9.81  # the free flyer's linear z (base frame = world at neutral)
    assert np.allclose(ddq, expected, atol=1e-9)


def test_a_free_flyer_below_the_root_is_refused():
    model = pin.Model()
    root = model.addJoint(0, pin.JointModelRY(), pin.SE3.Identity(), "hinge")
    model.appendBodyToJoint(root, pin.Inertia.Random(), pin.SE3.Identity())
    flyer = model.addJoint(root, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "flyer")
    model.appendBodyToJoint(flyer, pin.Inertia.Random(), pin.SE3.Identity())
    with pytest.raises(ValueError, match="free flyer must be the root"):
        dynamics_constants(model)


@pytest.mark.parametrize("gravity", [True, False])
def test_planar_aba_equals_pinocchio_aba(spring_flamingo, gravity):
    """The planar ABA (3-vectors, 3x3 inertias) on Spring Flamingo, whose legs sit 0.12 m to
    the sides: every acceleration within 1e-10 relative of pin.aba's at 50 seeded states."""
    model = spring_flamingo.model.copy()
    if not gravity:
        model.gravity = pin.Motion.Zero()
    data = model.createData()
    joints = TreeArrays.from_model(model).joints.ravel()
    dyn = planar_constants(model)
    scratch = np.full(planar_scratch_size(model.njoints), np.nan)
    ddq = np.zeros(model.nv)
    rng = np.random.default_rng(12)
    for _ in range(50):
        q, v, tau = _random_state(spring_flamingo, rng)
        planar_aba(q, v, tau, joints, dyn, scratch, ddq)
        expected = pin.aba(model, data, q, v, tau)
        assert np.all(np.abs(ddq - expected) <= 1e-10 * np.maximum(1.0, np.abs(expected)))


def test_the_tree_picks_the_planar_algorithm_only_for_a_planar_tree(spring_flamingo, m2):
    assert tree_constants(spring_flamingo.model)[0] == PLANAR
    assert tree_constants(m2.model)[0] == SPATIAL
    with pytest.raises(ValueError, match="not planar"):
        planar_constants(m2.model)
    tilted = spring_flamingo.model.copy()
    tilted.gravity = pin.Motion(np.array([0.0, 1.0, -9.81]), np.zeros(3))
    with pytest.raises(ValueError, match="gravity"):
        planar_constants(tilted)
