"""External forces on a body: the impulse-momentum theorem, the window, and the twin."""

import numpy as np
import pinocchio as pin
import pytest

from biped.dynamics import Simulator
from biped.robots import GRAVITY_MPS2

from .twins import PinocchioStep

GRAVITY = np.array([0.0, 0.0, -GRAVITY_MPS2])


def airborne(robot, seed=3, speed=0.3, **options):
    """A simulator with ``robot`` 10 m above the ground, its joints moving at random."""
    sim = Simulator(robot, **options)
    q = robot.neutral_configuration()
    q[1 if robot.planar else 2] = 10.0
    v = np.random.default_rng(seed).normal(size=robot.nv) * speed
    sim.reset(q, v)
    return sim


def push_vector(robot):
    return np.array([7.0, 0.0 if robot.planar else -4.0, 3.0])


def test_momentum_rate_is_the_force_on_exactly_the_window(robot):
    """Newton-Euler at every physics step: d(linear momentum)/dt = F + m g, d(angular momentum
    about the CoM)/dt = (p - c) x F while the window is open, gravity alone outside it. A planar
    robot's joints to the world react in y and about x and z: it obeys the x, z and pitch rows."""
    dt = 5e-4
    sim = airborne(robot, dt_s=dt, control_period_s=dt)
    force = push_vector(robot) / 0.02
    point_body = np.array([0.03, 0.0, 0.1])  # off the CoM: the push also twists the trunk
    push = sim.add_external_force("body", force, 0.0105, 0.02, point_m=point_body)
    assert (push.start_step, push.end_step) == (21, 61)
    data = sim.model.createData()
    zero = np.zeros(len(robot.actuated_joints))
    frame = sim.model.getFrameId("body", pin.BODY)
    mass = robot.total_mass_kg
    linear_rows, angular_rows = ([0, 2], [1]) if robot.planar else ([0, 1, 2], [0, 1, 2])
    on_steps = 0
    for k in range(100):
        q, v = sim.q, sim.v
        sim.step(zero)
        a = sim.data.ddq  # the acceleration that took state k to state k + 1
        pin.computeCentroidalMomentumTimeVariation(sim.model, data, q, v, a)
        pin.updateFramePlacements(sim.model, data)
        com = data.com[0]
        acting = push.start_step <= k < push.end_step
        on_steps += acting
        f = force if acting else np.zeros(3)
        p = data.oMf[frame].act(point_body)
        scale = mass * GRAVITY_MPS2 + np.linalg.norm(force)
        linear, angular = mass * GRAVITY + f, np.cross(p - com, f)
        np.testing.assert_allclose(
            data.dhg.linear[linear_rows], linear[linear_rows], atol=1e-9 * scale
        )
        np.testing.assert_allclose(
            data.dhg.angular[angular_rows], angular[angular_rows], atol=1e-9 * scale
        )
    assert on_steps == 40


def momentum_error(robot, dt):
    sim = airborne(robot, dt_s=dt, control_period_s=1e-3)
    impulse = push_vector(robot)
    p0 = sim.linear_momentum_ns()
    sim.apply_push("body", impulse, 0.0, 0.1)  # starts now: the immediate path
    sim.apply_push("left_shin", -0.5 * impulse, 0.15, 0.05)
    zero = np.zeros(len(robot.actuated_joints))
    for _ in range(300):
        sim.step(zero)
    expected = p0 + 0.5 * impulse + robot.total_mass_kg * GRAVITY * sim.t_s
    return np.linalg.norm(sim.linear_momentum_ns() - expected), np.linalg.norm(impulse)


def test_impulse_changes_momentum_by_the_impulse(robot):
    """Over 0.3 s in the air: change of momentum = impulses + m g t, to the integrator's O(dt)
    (semi-implicit Euler: the error halves with the step)."""
    coarse, impulse = momentum_error(robot, 5e-4)
    fine, _ = momentum_error(robot, 2.5e-4)
    assert coarse < 1e-2 * impulse
    assert 1.6 < coarse / fine < 3.0


def test_fast_path_with_a_push_equals_pinocchio_aba_with_fext(robot):
    """The kernel's J^T f of a push against ``pin.aba``'s spatial external forces, in contact."""
    rng = np.random.default_rng(5)
    sim = Simulator(robot, control_period_s=1e-3)
    twin = PinocchioStep(sim)
    q = robot.neutral_configuration()
    q[1 if robot.planar else 2] -= 0.002
    v = rng.normal(size=robot.nv) * 0.05
    sim.reset(q, v)
    push = sim.apply_push("body", push_vector(robot), 0.0125, 0.05, point_m=(0.02, 0.01, 0.2))
    nv = robot.nv
    k = 0
    for _ in range(100):
        tau = rng.normal(size=len(robot.actuated_joints)) * 5.0
        full = np.zeros(nv)
        full[robot.actuated_v_index] = tau
        for _ in range(sim.steps_per_control):
            acting = push.start_step <= k < push.end_step
            external = [(push.joint_id, push.point_in_joint_m, push.force_n)] if acting else []
            q, v = twin.step(q, v, full, external)
            k += 1
        sim.step(tau)
        assert np.abs(sim.q - q).max() < 1e-9
        assert np.abs(sim.v - v).max() < 1e-7
    assert twin.flags.sum() > 0
    assert sim.external_forces == ()  # it ended


def test_a_reset_drops_scheduled_forces(spring_flamingo):
    sim = airborne(spring_flamingo)
    sim.apply_push("body", (5.0, 0.0, 0.0), 0.5)
    assert len(sim.external_forces) == 1
    sim.reset(sim.q, sim.v)
    assert sim.external_forces == ()


def test_a_push_of_zero_leaves_the_run_bit_identical(spring_flamingo):
    zero = np.zeros(len(spring_flamingo.actuated_joints))
    runs = []
    for push in (False, True):
        sim = airborne(spring_flamingo)
        if push:
            sim.apply_push("body", (0.0, 0.0, 0.0), 0.0105)
        for _ in range(200):
            sim.step(zero)
        runs.append((sim.q, sim.v))
    assert np.array_equal(runs[0][0], runs[1][0]) and np.array_equal(runs[0][1], runs[1][1])


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"body": "head"}, "body must be one of"),
        ({"force_n": (1.0, 2.0, 0.0)}, r"force_n\[1\] must be 0"),
        ({"force_n": (1.0, np.nan, 0.0)}, "force_n must be 3 finite"),
        ({"force_n": (1.0, 0.0)}, "force_n must be 3 finite"),
        ({"start_s": -0.01}, "before now"),
        ({"start_s": float("inf")}, "start_s must be a finite"),
        ({"duration_s": 0.0}, "whole number"),
        ({"duration_s": 0.01025}, "whole number"),
        ({"point_m": (0.0, 0.0)}, "point_m must be 3 finite"),
    ],
)
def test_bad_external_forces_are_refused(spring_flamingo, kwargs, match):
    sim = airborne(spring_flamingo)
    args = {"body": "body", "force_n": (1.0, 0.0, 0.0), "start_s": 0.0, "duration_s": 0.01}
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        sim.add_external_force(**args)


def test_too_many_overlapping_forces_are_refused(spring_flamingo):
    sim = airborne(spring_flamingo)
    for _ in range(4):
        sim.add_external_force("body", (1.0, 0.0, 0.0), 0.1, 0.1)
    sim.add_external_force("body", (1.0, 0.0, 0.0), 0.2, 0.1)  # after the others: fine
    with pytest.raises(ValueError, match="at most 4 external forces"):
        sim.add_external_force("body", (1.0, 0.0, 0.0), 0.15, 0.1)
