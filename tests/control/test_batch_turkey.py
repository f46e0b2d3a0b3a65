"""The batched Turkey Walking tick: each slot's torques bit for bit those of its controller
alone."""

from __future__ import annotations

import numpy as np
import pytest

from biped.control.batch_turkey import BatchTurkeyWalking
from biped.control.presets import make_controller, make_controller_3d
from biped.dynamics.simulator import Simulator
from biped.tasks.evaluate import baseline_policy_3d
from biped.tasks.twrl_config import task_defaults
from biped.tasks.walking import start_state
from biped.tasks.walking3d import start_state_3d

PERIOD_S = 1e-3


def _planar_slots(robot):
    """Three Spring Flamingo walks: a controller each, its own start speed."""
    names = ("raibert", "capture-point", "double-support")
    speeds = (0.5, 0.4, 0.6)
    return [
        (make_controller(robot, name, speed), start_state(robot, 0.3 + 0.05 * k))
        for k, (name, speed) in enumerate(zip(names, speeds, strict=True))
    ]


def _spatial_slots(robot):
    """Four M2 walks: the kernel's own policies, and one whose ``update`` Python runs."""
    slots = []
    for k, name in enumerate(("raibert", "capture-point", "m2-reference")):
        slots.append((make_controller_3d(robot, name, 0.3), start_state_3d(robot, 0.25 + 0.03 * k)))
    controller = make_controller_3d(robot, "fixed", 0.3)
    controller.placement = baseline_policy_3d("lateral:0.12", task_defaults("m2"))
    slots.append((controller, start_state_3d(robot, 0.3)))
    return slots


def _alone(robot, controller, start, n_ticks, reset_at):
    """The torques of ``controller`` ticked alone on its own simulator; at tick ``reset_at``
    the walk starts again from ``start`` (simulator and controller reset)."""
    sim = Simulator(robot, terrain=controller.terrain, control_period_s=PERIOD_S)
    sensors = sim.reset(*start)
    controller.reset(0.0)
    taus = []
    tick0 = 0
    for tick in range(n_ticks):
        if tick == reset_at:
            sensors = sim.reset(*start)
            controller.reset(0.0)
            tick0 = tick
        t = (tick - tick0) * PERIOD_S
        tau = controller.control(t, sensors.q, sensors.v, sensors.point_force_n)
        taus.append(tau.copy())
        sensors = sim.step(tau)
    return np.array(taus), sensors.q.copy()


def _batched(robot, slots, n_ticks, reset_slot, reset_at):
    """The same walks, every slot's tick in one batched call; slot ``reset_slot`` starts again
    at tick ``reset_at``."""
    batch = BatchTurkeyWalking(robot, len(slots) + 1)  # one slot stays empty
    sims = []
    for i, (controller, start) in enumerate(slots):
        sim = Simulator(robot, terrain=controller.terrain, control_period_s=PERIOD_S)
        sim.reset(*start)
        controller.reset(0.0)
        batch.attach(i, controller)
        sims.append(sim)
    n = len(slots) + 1
    q = np.zeros((n, robot.nq))
    v = np.zeros((n, robot.nv))
    force = np.zeros((n, len(robot.contact_points), 3))
    t = np.zeros(n)
    tick0 = np.zeros(n, dtype=np.int64)
    taus = []
    for tick in range(n_ticks):
        if tick == reset_at:
            controller, start = slots[reset_slot]
            sims[reset_slot].reset(*start)
            controller.reset(0.0)
            tick0[reset_slot] = tick
        for i, sim in enumerate(sims):
            s = sim.sensors
            q[i], v[i], force[i] = s.q, s.v, s.point_force_n
        t[:] = (tick - tick0) * PERIOD_S
        tau = batch.control(t, q, v, force)
        taus.append(tau[: len(slots)].copy())
        for i, sim in enumerate(sims):
            sim.step(tau[i])
    return np.array(taus).transpose(1, 0, 2), [sim.sensors.q.copy() for sim in sims]


@pytest.mark.parametrize("kind", ["spring-flamingo", "m2"])
def test_batched_ticks_equal_single_ticks_bit_for_bit(kind, spring_flamingo, m2):
    """Each robot of a batch gets, tick for tick over 2 s of closed loop (touchdowns, policy
    decisions, one slot restarted mid-walk), exactly the torques it gets ticked alone."""
    robot = spring_flamingo if kind == "spring-flamingo" else m2
    make = _planar_slots if robot.planar else _spatial_slots
    n_ticks, reset_slot, reset_at = 2000, 1, 1200
    taus, q_end = _batched(robot, make(robot), n_ticks, reset_slot, reset_at)
    for i, (controller, start) in enumerate(make(robot)):
        at = reset_at if i == reset_slot else -1
        alone, q_alone = _alone(robot, controller, start, n_ticks, at)
        assert np.array_equal(taus[i], alone), f"slot {i}"
        assert np.array_equal(q_end[i], q_alone), f"slot {i}"
        # The walks stepped: the policy was asked in the batch (since the restart, once).
        assert controller.steps >= (1 if i == reset_slot else 3)


@pytest.mark.parametrize("kind", ["spring-flamingo", "m2"])
def test_batched_ticks_knowing_their_terrains_equal_single_ticks(kind, spring_flamingo, m2):
    """Slots on different terrains, each controller knowing its own (a slope, stairs, flat
    ground; one told its terrain after it was attached): each slot's torques bit for bit its
    controller's alone."""
    from biped.dynamics.terrain import slope, steps

    robot = spring_flamingo if kind == "spring-flamingo" else m2

    def make():
        slots = _planar_slots(robot)[:2] if robot.planar else _spatial_slots(robot)[:2]
        slots[0][0].set_terrain(slope(-0.12, start_m=0.3), "local-slope")
        slots[1][0].set_terrain(steps(0.03, 0.3, 10, start_m=0.4), "next-step")
        return slots

    n_ticks = 2000
    taus, _ = _batched(robot, make(), n_ticks, 0, -1)
    for i, (controller, start) in enumerate(make()):
        alone, _ = _alone(robot, controller, start, n_ticks, -1)
        assert np.array_equal(taus[i], alone), f"slot {i}"
    # Told after attaching: the batch reads the new terrain.
    batch = BatchTurkeyWalking(robot, 1)
    controller = make()[1][0]
    batch.attach(0, make_controller(robot, "raibert", 0.5) if robot.planar else controller)
    held = batch.controllers[0]
    held.set_terrain(steps(-0.03, 0.3, 10), "next-step")
    assert batch._grounds[0] is held.ground_knots
    batch.detach(0)
    assert held.on_ground_change is None


def test_detached_controller_keeps_its_state(spring_flamingo):
    """A controller taken out of its slot ticks on from where the batch left it."""
    robot = spring_flamingo
    controller = make_controller(robot, "raibert", 0.5)
    batch = BatchTurkeyWalking(robot, 2)
    batch.attach(1, controller)
    q, v = start_state(robot)
    state = controller.kernel_arrays()[2].copy()
    batch.detach(1)
    assert batch.controllers[1] is None
    assert np.array_equal(controller.kernel_arrays()[2], state)
    assert not np.shares_memory(controller.kernel_arrays()[2], batch._st)
    sim = Simulator(robot, control_period_s=PERIOD_S)
    s = sim.reset(q, v)
    tau = controller.control(0.0, s.q, s.v, s.point_force_n)
    assert np.all(np.isfinite(tau))


def test_bad_slots_and_controllers_raise(spring_flamingo, m2):
    batch = BatchTurkeyWalking(spring_flamingo, 2)
    with pytest.raises(ValueError, match="slot"):
        batch.attach(2, make_controller(spring_flamingo, "raibert", 0.5))
    with pytest.raises(ValueError, match="TurkeyWalking"):
        batch.attach(0, make_controller_3d(m2, "raibert", 0.3))
    with pytest.raises(ValueError, match="n_slots"):
        BatchTurkeyWalking(spring_flamingo, 0)
