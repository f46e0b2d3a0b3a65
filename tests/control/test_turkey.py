"""Turkey Walking's tick, on hand-made sensor values: the wrench, its parts and J^T F."""

from __future__ import annotations

import numpy as np
import pytest

from biped.control.gait import LegState
from biped.control.placement import SwingParameters
from biped.control.planar_leg import stance_jacobian
from biped.control.turkey import WRENCH_PART_NAMES, TurkeyParameters, TurkeyWalking
from biped.robots import make_robot
from biped.tasks.walking import start_state


@pytest.fixture(scope="module")
def robot():
    return make_robot("spring-flamingo")


def _leg_wrench(robot, q, tau, side):
    """The body wrench one leg's (hip, knee, ankle) torques make: F = J^-T tau."""
    spec = robot.spec
    i = robot.joint_q_index(f"{side}_hip")
    J = stance_jacobian(q[2], q[i], q[i + 1], spec.thigh_length_m, spec.shin_length_m)
    names = robot.actuated_joints
    t = [tau[names.index(f"{side}_{j}")] for j in ("ankle", "knee", "hip")]
    return np.linalg.solve(J.T, t)


def _forces(robot, left_n, right_n):
    f = np.zeros((len(robot.contact_points), 3))
    for side, load in (("left", left_n), ("right", right_n)):
        heel, toe = robot.contact_points_of(side)
        f[heel, 2] = 0.6 * load
        f[toe, 2] = 0.4 * load
    return f


@pytest.mark.parametrize("fast", [False, True])
def test_double_support_shares_sum_to_the_wrench(robot, fast):
    q, v = start_state(robot, speed_mps=0.3)
    i = robot.joint_q_index("left_hip")
    q[i : i + 3] += [-0.2, 0.1, 0.1]  # legs apart
    q[i + 3 : i + 6] += [0.2, 0.05, -0.25]
    q[1] -= 0.01
    v[1] = 0.05
    v[2] = -0.1
    c = TurkeyWalking(robot, TurkeyParameters(desired_speed_mps=0.5), fast=fast)
    c.leg_state = [LegState.SUPPORT, LegState.SUPPORT]
    tau = c.control(0.01, q, v, _forces(robot, 70.0, 70.0)).copy()
    np.testing.assert_allclose(c.wrench_parts.sum(axis=0), c.wrench, atol=1e-12)
    total = _leg_wrench(robot, q, tau, "left") + _leg_wrench(robot, q, tau, "right")
    np.testing.assert_allclose(total, c.wrench, atol=1e-9)
    assert c.wrench_parts[WRENCH_PART_NAMES.index("speed_damper"), 0] == pytest.approx(
        100.0 * (0.5 - 0.3)
    )
    assert c.wrench_parts[WRENCH_PART_NAMES.index("weight_feedforward"), 1] == 140.0


@pytest.mark.parametrize("fast", [False, True])
def test_on_known_stairs_a_lightly_loaded_support_foot_still_takes_part_in_the_wrench(robot, fast):
    """A foot in SUPPORT carrying 3 N (just landed on the higher tread): on flat ground it is
    below ``support_load_n`` and holds still, the other leg alone makes the wrench; on stairs
    known with next-step it is above ``stair_support_load_n`` and both legs make it."""
    from biped.dynamics.terrain import parse_terrain_spec

    q, v = start_state(robot, speed_mps=0.3)
    i = robot.joint_q_index("left_hip")
    q[i : i + 3] += [-0.2, 0.1, 0.1]  # legs apart
    q[i + 3 : i + 6] += [0.2, 0.05, -0.25]
    params = TurkeyParameters(desired_speed_mps=0.5)
    assert params.stair_support_load_n < 3.0 < params.support_load_n
    forces = _forces(robot, 3.0, 150.0)
    for terrain, both in ((None, False), ("slope:0.1", False), ("stairs:0.05:0.3", True)):
        c = TurkeyWalking(robot, params, fast=fast)
        if terrain is not None:
            c.set_terrain(parse_terrain_spec(terrain).make(), "next-step")
        c.leg_state = [LegState.SUPPORT, LegState.SUPPORT]
        tau = c.control(0.01, q, v, forces).copy()
        right = _leg_wrench(robot, q, tau, "right")
        if both:
            total = _leg_wrench(robot, q, tau, "left") + right
            np.testing.assert_allclose(total, c.wrench, atol=1e-9)
        else:  # single support on the right leg: its wrench is the body's
            np.testing.assert_allclose(right, c.wrench, atol=1e-9)


@pytest.mark.parametrize("fast", [False, True])
def test_single_support_stance_leg_makes_the_wrench_and_the_ankle_its_local_torque(robot, fast):
    q, v = start_state(robot, speed_mps=0.7)
    c = TurkeyWalking(robot, TurkeyParameters(desired_speed_mps=0.5), fast=fast)
    c.reset(0.0, first_swing="right")
    forces = _forces(robot, 140.0, 0.0)
    tau = c.control(0.05, q, v, forces).copy()
    assert c.leg_state == [LegState.SUPPORT, LegState.SWING]
    np.testing.assert_allclose(c.wrench_parts.sum(axis=0), c.wrench, atol=1e-12)
    names = robot.actuated_joints
    ankle = tau[names.index("left_ankle")]
    assert ankle == pytest.approx(c.ankle.torque_nm(0.7, 0.5, 140.0))
    # The stance hip also carries the swing hip's reaction, so the body feels M_y alone.
    swing_hip = tau[names.index("right_hip")]
    stance = tau.copy()
    stance[names.index("left_hip")] += swing_hip
    np.testing.assert_allclose(_leg_wrench(robot, q, stance, "left"), c.wrench, atol=1e-9)


@pytest.mark.parametrize(
    ("name", "speed", "pitch_feedforward_nm"),
    [("double-support", 0.5, 0.0), ("capture-point", 0.9, 0.0), ("raibert", 0.6, 1.3)],
)
def test_numba_tick_is_the_python_tick(robot, name, speed, pitch_feedforward_nm):
    """The one-call kernel and the readable Python methods give the same torques, bit for bit,
    tick after tick of a closed-loop walk (the Python twin drives the simulator); with a pitch
    feed-forward too, which the two must add in the same order."""
    from biped.control.components import RotationalSpringDamper
    from biped.control.presets import make_controller
    from biped.dynamics import Simulator

    params = TurkeyParameters(pitch=RotationalSpringDamper(70.0, 12.0, pitch_feedforward_nm))

    sim = Simulator(robot)
    q, v = start_state(robot)
    sensors = sim.reset(q, v)
    python = make_controller(robot, name, speed, params)
    python.fast = False
    python.reset(0.0)
    fast = make_controller(robot, name, speed, params)
    fast.reset(0.0)
    for tick in range(4000):
        t = tick * 1e-3
        tau = python.control(t, sensors.q, sensors.v, sensors.point_force_n).copy()
        np.testing.assert_array_equal(
            fast.control(t, sensors.q, sensors.v, sensors.point_force_n), tau
        )
        assert fast.leg_state == python.leg_state
        if tick % 700 == 0:  # an outside choice of the next swing reaches both
            swing = SwingParameters(0.10 + 0.01 * (tick % 3), 0.33)
            python.swing_params = fast.swing_params = swing
        sensors = sim.step(tau)
    np.testing.assert_array_equal(fast.wrench_parts, python.wrench_parts)
    assert fast.steps == python.steps >= 8


@pytest.mark.parametrize(
    ("terrain", "knowledge"),
    [
        ("slope:-0.15", "local-slope"),
        ("slope:0.15", "next-step"),
        ("stairs:0.05:0.3", "next-step"),
        ("stairs:-0.05:0.3", "next-step"),
        ("stairs:0.08:0.27", "next-step"),
        ("stairs:0.0463:0.3852", "next-step"),  # the sole held above a riser's top going up
    ],
)
def test_numba_tick_is_the_python_tick_knowing_the_terrain(robot, terrain, knowledge):
    """With terrain knowledge too (the slope-frame sole bound, the height above the ground,
    the swing's end and floor, the pitched sole), kernel and Python agree bit for bit over a
    closed-loop walk onto the terrain."""
    from biped.control.presets import make_controller
    from biped.dynamics import Simulator
    from biped.dynamics.terrain import parse_terrain_spec

    ground = parse_terrain_spec(terrain).make()
    sim = Simulator(robot, terrain=ground)
    q, v = start_state(robot)
    sensors = sim.reset(q, v)
    python = make_controller(robot, "raibert", 0.6)
    python.fast = False
    fast = make_controller(robot, "raibert", 0.6)
    for c in (python, fast):
        c.set_terrain(ground, knowledge)
        c.reset(0.0)
    for tick in range(4000):
        t = tick * 1e-3
        tau = python.control(t, sensors.q, sensors.v, sensors.point_force_n).copy()
        np.testing.assert_array_equal(
            fast.control(t, sensors.q, sensors.v, sensors.point_force_n), tau
        )
        assert fast.leg_state == python.leg_state
        sensors = sim.step(tau)
    assert float(sensors.q[0]) > 1.5  # onto the terrain, which starts at x = 1 m
    assert fast.steps == python.steps >= 6
    assert [td.ground_slope_rad for td in fast.touchdowns] == [
        td.ground_slope_rad for td in python.touchdowns
    ]


def test_terrain_knowledge_without_a_terrain_is_refused(robot):
    with pytest.raises(ValueError, match="terrain_knowledge 'next-step' needs the terrain"):
        TurkeyWalking(robot, terrain_knowledge="next-step")
    with pytest.raises(ValueError, match="terrain_knowledge must be one of none, local-slope"):
        TurkeyWalking(robot, terrain_knowledge="stairs")
