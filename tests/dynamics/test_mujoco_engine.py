"""MuJoCo as a second engine: the same walk where the contact models agree, and where they do not.

With MuJoCo's contact off and our ground law applied as forces (``ground="ours"``) only the
rigid-body model, the integrator and the adapter differ from our simulator: the trajectories of a
5 s walk with a push must agree to 1e-6. With MuJoCo's own contact (parameters derived from our
ground, ``mujoco_contact_parameters``) the standing forces and the walking speed must agree with
ours within what the derivation allows.
"""

import numpy as np
import pytest

from biped.control.presets import make_controller, make_controller_3d
from biped.dynamics import GroundContact, Simulator, slope
from biped.dynamics.contact import foot_mass_per_point_kg
from biped.dynamics.engine import PhysicsEngine
from biped.dynamics.mujoco_engine import MujocoSimulator, make_simulator
from biped.tasks.conditions import Push
from biped.tasks.walking import start_state, walk

pytest.importorskip("mujoco")


def _trajectory(robot, sim, duration_s: float, push: Push | None = None):
    controller = make_controller(robot, "raibert", 0.4)
    controller.reset(0.0)
    q0, v0 = start_state(robot)
    sensors = sim.reset(q0, v0)
    if push is not None:
        push.apply(sim)
    qs, forces = [], []
    for k in range(int(round(duration_s / sim.control_period_s))):
        tau = controller.control(k * sim.control_period_s, sensors.q, sensors.v,
                                 sensors.point_force_n)  # fmt: skip
        sensors = sim.step(tau)
        qs.append(sensors.q.copy())
        forces.append(sensors.point_force_n.copy())
    return np.array(qs), np.array(forces), controller.steps


def test_both_ground_modes_implement_the_interface(spring_flamingo):
    for ground in ("mujoco", "ours"):
        assert isinstance(MujocoSimulator(spring_flamingo, ground=ground), PhysicsEngine)


def test_with_our_ground_law_the_trajectories_agree_to_1e_6_over_5_s(spring_flamingo):
    """Same rigid bodies, same semi-implicit Euler, same ground law: only round-off differs."""
    push = Push(1.0, 4.0)
    q_ours, f_ours, steps = _trajectory(spring_flamingo, Simulator(spring_flamingo), 5.0, push)
    mj = MujocoSimulator(spring_flamingo, ground="ours")
    q_mj, f_mj, steps_mj = _trajectory(spring_flamingo, mj, 5.0, push)
    assert steps >= 8 and steps_mj == steps  # it walked, step for step the same
    assert np.max(np.abs(q_ours - q_mj)) < 1e-6
    assert np.max(np.abs(f_ours - f_mj)) < 1e-6  # N, read back in the world frame


def test_mujocos_contact_carries_the_standing_robot_as_our_ground_does(spring_flamingo):
    """1 mm into the ground at rest: each point's normal force is k_n * 1 mm = 30 N in ours; the
    derived MuJoCo contact gives it up to the terms of relative size d = 0.001 the derivation
    leaves out (< 2 %)."""
    q0, v0 = start_state(spring_flamingo)
    q0[1] -= 0.001
    ours = Simulator(spring_flamingo).reset(q0, np.zeros_like(v0)).point_force_n.copy()
    theirs = MujocoSimulator(spring_flamingo).reset(q0, np.zeros_like(v0)).point_force_n
    np.testing.assert_allclose(ours[:, 2], 30.0, rtol=1e-9)
    np.testing.assert_allclose(theirs[:, 2], ours[:, 2], rtol=0.02)
    assert np.all(np.abs(theirs[:, 0]) < 0.05 * theirs[:, 2])  # inside the cone, near normal


def test_a_stiffer_ground_gives_proportionally_more_force(spring_flamingo):
    q0, _ = start_state(spring_flamingo)
    q0[1] -= 0.001
    v0 = np.zeros(spring_flamingo.nv)
    soft = MujocoSimulator(spring_flamingo).reset(q0, v0).point_force_n[:, 2].sum()
    stiff = GroundContact(normal_stiffness_n_per_m=6.0e4)
    hard = MujocoSimulator(spring_flamingo, contact=stiff).reset(q0, v0).point_force_n[:, 2].sum()
    assert hard == pytest.approx(2.0 * soft, rel=0.05)


def test_a_loaded_foot_neither_chatters_nor_creeps_on_mujocos_contact(spring_flamingo):
    """The frictional rows' own damping (``solreffriction``, B dt = 1): a loaded stance foot's
    friction changes smoothly from one physics step to the next and the foot stays put (creep
    ``F R_f / B`` of about 0.2 mm/s). With the normal's damping on them (B dt = 7 at impratio
    100) it flipped between +mu f_n and -mu f_n every step and the walks drifted from ours."""
    sim = MujocoSimulator(spring_flamingo)
    controller = make_controller(spring_flamingo, "capture-point", 0.4)
    controller.reset(0.0)
    q0, v0 = start_state(spring_flamingo)
    sensors = sim.reset(q0, v0)
    fx, fz, x = [], [], []
    for k in range(300):  # 0.3 s: the left foot carries the robot from the first tick on
        tau = controller.control(k * sim.control_period_s, sensors.q, sensors.v,
                                 sensors.point_force_n)  # fmt: skip
        for _ in range(sim.steps_per_control):
            sensors = sim.step(tau, n_steps=1)
            fx.append(sensors.point_force_n[0, 0])  # the left heel
            fz.append(sensors.point_force_n[0, 2])
            x.append(sensors.point_position_m[0, 0])
    fx, fz, x = np.array(fx[100:]), np.array(fz[100:]), np.array(x[100:])  # after the landing
    assert np.all(fz > 50.0)  # loaded throughout
    assert np.max(np.abs(np.diff(fx))) < 0.01 * np.min(fz)  # N per 0.5 ms step: no chatter
    assert np.all(np.abs(fx) < 0.5 * GroundContact().friction_coefficient * fz)  # inside the cone
    creep_mps = abs(x[-1] - x[0]) / (len(x) * sim.dt_s)
    assert creep_mps < 1e-3


_SLOW_WALKS = [
    pytest.param(robot, name, speed, 100.0, marks=pytest.mark.slow)
    for robot, names in (
        ("spring-flamingo", ("raibert", "capture-point", "double-support")),
        ("m2", ("capture-point", "raibert", "m2-reference")),
    )
    for name in names
    for speed in (0.4, 0.7)
]


@pytest.mark.parametrize(
    "robot_name, name, speed, duration_s",
    [("spring-flamingo", "raibert", 0.4, 20.0), ("m2", "capture-point", 0.4, 3.0), *_SLOW_WALKS],
)
def test_presets_walk_on_mujoco_at_our_engines_speed(
    spring_flamingo, m2, robot_name, name, speed, duration_s
):
    """The bar of issue 13: 100 s on MuJoCo's contact within 0.05 m/s of our engine's speed
    (measured: docs/simulation.md's tables, within 0.003 m/s on Spring Flamingo)."""
    robot = spring_flamingo if robot_name == "spring-flamingo" else m2
    make = make_controller if robot.planar else make_controller_3d
    results = {}
    for engine in ("ours", "mujoco"):
        sim = make_simulator(engine, robot)
        results[engine] = walk(robot, make(robot, name, speed), duration_s, simulator=sim)
    assert not results["mujoco"].fell and results["mujoco"].walked_s == duration_s
    for speed in ("mean_speed_mps", "mean_speed_last_half_mps"):
        ours, theirs = getattr(results["ours"], speed), getattr(results["mujoco"], speed)
        assert abs(theirs - ours) < 0.05, (speed, ours, theirs)


def test_bad_engines_grounds_and_terrains_are_refused(spring_flamingo):
    with pytest.raises(ValueError, match="ground must be one of"):
        MujocoSimulator(spring_flamingo, ground="ice")
    with pytest.raises(ValueError, match="terrain must be a Terrain"):
        MujocoSimulator(spring_flamingo, terrain="slope:0.05")
    with pytest.raises(ValueError, match="engine must be one of"):
        make_simulator("bullet", spring_flamingo)
    sim = MujocoSimulator(spring_flamingo)
    with pytest.raises(ValueError, match="tau_nm must have shape"):
        sim.step(np.zeros(2))
    with pytest.raises(ValueError, match="tau_nm must be finite"):
        sim.step(np.full(6, np.nan))
    with pytest.raises(ValueError, match="body must be one of"):
        sim.apply_push("tail", (1.0, 0.0, 0.0), 0.0)


def test_our_ground_law_on_mujoco_walks_a_slope_like_ours(spring_flamingo):
    """ground='ours' takes any terrain: 2 s on a 3 degree slope agree with ours."""
    terrain = slope(np.radians(3.0))
    q_ours, _, _ = _trajectory(spring_flamingo, Simulator(spring_flamingo, terrain=terrain), 2.0)
    mj = MujocoSimulator(spring_flamingo, terrain=terrain, ground="ours")
    q_mj, _, _ = _trajectory(spring_flamingo, mj, 2.0)
    assert np.max(np.abs(q_ours - q_mj)) < 1e-6


def _underdamped_ground(robot, damping_ratio: float) -> GroundContact:
    """Our ground at ``damping_ratio`` against the foot's mass per contact point (the definition
    of :meth:`GroundContact.damping_ratio`; 0.1733 kg on Spring Flamingo, where the default
    150 N s/m is 1.04): 0.2 is b = 28.8 N s/m."""
    return GroundContact().with_damping_ratio(damping_ratio, foot_mass_per_point_kg(robot))


def _walk_on_underdamped_ground(robot, engine, duration_s):
    sim = make_simulator(engine, robot, contact=_underdamped_ground(robot, 0.2))
    return walk(robot, make_controller(robot, "raibert", 0.5), duration_s, simulator=sim)


@pytest.mark.slow
@pytest.mark.parametrize("engine", ["ours", "mujoco"])
def test_raibert_walks_100_s_on_underdamped_ground(spring_flamingo, engine):
    """Damping ratio 0.2 (b = 28.8 N s/m): 0.5169 m/s on ours, 0.5167 on MuJoCo (measured)."""
    result = _walk_on_underdamped_ground(spring_flamingo, engine, 100.0)
    assert not result.fell and result.walked_s == 100.0
    assert abs(result.mean_speed_mps - 0.5) < 0.05


def test_raibert_walks_on_underdamped_ground_quick(spring_flamingo):
    """The slow test's first 10 s on our engine."""
    result = _walk_on_underdamped_ground(spring_flamingo, "ours", 10.0)
    assert not result.fell and result.walked_s == 10.0
