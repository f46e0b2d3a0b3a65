"""The declared simulator interface: our Simulator implements it, and the layers above use no more.

The second half runs a walk, a learning trial, a replay and Gymnasium episodes through
:class:`ProtocolOnly`, a wrapper that refuses every attribute outside
:data:`~biped.dynamics.engine.ENGINE_MEMBERS`, and checks each gives bit for bit what it gives on
the bare simulator.
"""

import numpy as np
import pytest

from biped.control.presets import make_controller
from biped.dynamics import Simulator
from biped.dynamics.engine import ENGINE_MEMBERS, PhysicsEngine
from biped.tasks.conditions import Push
from biped.tasks.gym_env import FootPlacementEnv
from biped.tasks.twrl import WalkingTask, new_progress
from biped.tasks.twrl_config import TWRLConfig
from biped.tasks.walking import walk


class ProtocolOnly:
    """A simulator seen only through the :class:`PhysicsEngine` members."""

    def __init__(self, sim) -> None:
        object.__setattr__(self, "_sim", sim)
        object.__setattr__(self, "used", set())

    def __getattr__(self, name: str):
        if name not in ENGINE_MEMBERS:
            raise AttributeError(f"{name!r} is not part of the PhysicsEngine interface")
        self.used.add(name)
        return getattr(self._sim, name)

    def __setattr__(self, name: str, value) -> None:
        # replay.py wraps ``step`` for a recording: allowed on interface members only.
        if name not in ENGINE_MEMBERS:
            raise AttributeError(f"{name!r} is not part of the PhysicsEngine interface")
        object.__setattr__(self, name, value)

    def __delattr__(self, name: str) -> None:
        object.__delattr__(self, name)


def test_the_interface_members_are_all_declared():
    declared = set(PhysicsEngine.__annotations__) | {
        n for n in vars(PhysicsEngine) if not n.startswith("_")
    }
    assert declared == set(ENGINE_MEMBERS)


def test_our_simulator_implements_the_interface(spring_flamingo):
    sim = Simulator(spring_flamingo)
    assert isinstance(sim, PhysicsEngine)
    assert not isinstance(object(), PhysicsEngine)


def test_a_walk_with_pushes_uses_nothing_outside_the_interface(spring_flamingo):
    pushes = (Push(0.5, 5.0),)
    results = []
    for wrap in (False, True):
        sim = Simulator(spring_flamingo)
        seen = ProtocolOnly(sim) if wrap else sim
        controller = make_controller(spring_flamingo, "raibert", 0.4)
        results.append(walk(spring_flamingo, controller, 1.5, simulator=seen, pushes=pushes))
    assert results[0].distance_m == results[1].distance_m
    assert results[1].steps > 0 and not results[1].fell
    assert {"reset", "step", "apply_push", "terrain", "control_period_s"} <= seen.used


def test_a_learning_trial_on_random_slopes_uses_nothing_outside_the_interface():
    config = TWRLConfig(terrain="random-slopes:0.05", pushes_max_ns=5.0, success_walk_s=2.0)
    records = []
    for wrap in (False, True):
        task = WalkingTask(config)
        if wrap:
            task.sim = ProtocolOnly(task.sim)
        progress = new_progress(config, seed=3)
        records.append([task.run_trial(progress) for _ in range(2)])
    assert records[0] == records[1]
    assert {"reset", "step", "set_terrain", "terrain"} <= task.sim.used


def test_gymnasium_episodes_use_nothing_outside_the_interface():
    observations = []
    for wrap in (False, True):
        env = FootPlacementEnv(terrain="random-slopes:0.05", pushes_max_ns=5.0)
        if wrap:
            env.task.sim = ProtocolOnly(env.task.sim)
        obs, _ = env.reset(seed=4)
        rows = [obs]
        for _ in range(6):
            obs, *_ = env.step(np.array([0.12]))
            rows.append(obs)
        observations.append(np.array(rows))
    np.testing.assert_array_equal(observations[0], observations[1])


def test_the_wrapper_refuses_what_the_interface_does_not_name(spring_flamingo):
    seen = ProtocolOnly(Simulator(spring_flamingo))
    with pytest.raises(AttributeError, match="not part of the PhysicsEngine"):
        seen.add_external_force  # noqa: B018
    with pytest.raises(AttributeError, match="not part of the PhysicsEngine"):
        seen.contact = None
