"""The Gymnasium envs with residual actions (``action_base``, ``lateral_action_base``): the
agent's action is a correction of the base rule, turned into the swing on learning's own path.

A zero correction at every step walks the base preset itself (``biped evaluate --policy
raibert``'s walk on Spring Flamingo, the ``m2-reference`` preset's on M2), touchdown for
touchdown to the bit; a correction per step walks as the same corrections do through learning's
path (:meth:`ActionSet.swing`, M2's :func:`plane_placement`); the vector env is the single env;
what the env cannot honour it refuses by name."""

from dataclasses import fields

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

from biped.control.placement import SwingParameters, TouchdownState  # noqa: E402
from biped.control.presets import placement_policy_3d  # noqa: E402
from biped.tasks.evaluate import baseline_policy, episode_generator, evaluate  # noqa: E402
from biped.tasks.frontal import swing_side  # noqa: E402
from biped.tasks.gym_env import (  # noqa: E402
    HONOURED_FIELDS,
    LEARNER_FIELDS,
    REFUSED_FIELDS,
    FootPlacementEnv,
)
from biped.tasks.gym_vector_env import FootPlacementVectorEnv  # noqa: E402
from biped.tasks.planes import plane_placement  # noqa: E402
from biped.tasks.twrl import WalkingTask  # noqa: E402
from biped.tasks.twrl_config import TASK_DEFAULTS_3D, TWRLConfig  # noqa: E402
from tests.tasks.test_gym_vector_env import _vector_equals_sync  # noqa: E402

#: Spring Flamingo on random slopes without the ankle control, its actions corrections of the
#: ``raibert`` preset (its reach -0.05..0.25 m), 10 s walks.
PLANAR = TWRLConfig(
    ankle_control=False,
    terrain="random-slopes:0.15",
    end_range_m=(-0.05, 0.25, 0.04),
    action_base="raibert",
    correction_range_m=(-0.08, 0.08, 0.02),
    success_walk_s=10.0,
)
#: M2's task with both planes' actions corrections of the rules, the tick knowing the next step.
M2 = TWRLConfig(
    robot="m2",
    **{
        **TASK_DEFAULTS_3D,
        "terrain": "random-slopes:0.1",
        "controller_terrain_knowledge": "next-step",
        "action_base": "raibert",
        "lateral_action_base": "m2-reference",
        "success_walk_s": 4.0,
    },
)


class _Recorder:
    """A placement that records the states it is asked at since its walk's reset."""

    def __init__(self, policy) -> None:
        self.policy = policy
        self.states: list[TouchdownState] = []

    def reset(self) -> None:
        reset = getattr(self.policy, "reset", None)
        if reset is not None:
            reset()
        self.states = []

    def choose(self, state: TouchdownState) -> SwingParameters:
        self.states.append(state)
        return self.policy.choose(state)


class _Scripted:
    """Learning's path for a planar agent that takes action ``indices[k]`` at its k-th decision
    of a walk: ``ActionSet.swing`` with the walk's own base, as ``LearnedPlacement`` does."""

    def __init__(self, actions, indices) -> None:
        self.actions, self.indices = actions, indices
        self.base = actions.new_base()
        self.states: list[TouchdownState] = []

    def reset(self) -> None:
        self.base.reset()
        self.states = []

    def choose(self, state: TouchdownState) -> SwingParameters:
        self.states.append(state)
        return self.actions.swing(self.indices[len(self.states) - 1], state, self.base)


def _walk(env: FootPlacementEnv, actions) -> dict:
    """Step ``actions[k]`` at the k-th step to the episode's end (a reset already done)."""
    for a in actions:
        *_, terminated, truncated, info = env.step(np.atleast_1d(a))
        if terminated or truncated:
            return info
    raise AssertionError("the episode outlasted its actions")


def test_a_zero_correction_walks_biped_evaluate_raibert_touchdown_for_touchdown():
    """Episodes 0 and 1 of evaluation seed 0: the env's touchdowns are those the ``raibert``
    baseline meets in ``biped evaluate``'s walk, bit for bit, and its walk times evaluate's
    (10 s; 7.677 s, a speed failure)."""
    env = FootPlacementEnv(PLANAR)
    task = WalkingTask(PLANAR)
    walks = []
    for i in range(2):
        env.np_random = episode_generator(0, i)  # biped evaluate's episode i
        env.reset()
        walks.append(_walk(env, [0.0] * 100)["walk_s"])
        raibert = _Recorder(baseline_policy("raibert", PLANAR))
        episode = task.run_episode(raibert, episode_generator(0, i))
        assert env._controller.touchdowns == raibert.states[1:]  # after the start's decision
        assert episode.steps == env._controller.steps > 10
    assert walks == evaluate(PLANAR, "raibert", episodes=2, seed=0, batch=1)["walk_s_per_episode"]


def test_a_correction_per_step_walks_as_learnings_action_path():
    """A random correction of the grid at each step: the env walks what ``ActionSet.swing``
    makes of the same actions with the walk's own base (one walk ends on a speed failure, at the
    same time); the walk is not the zero correction's."""
    env = FootPlacementEnv(PLANAR)
    task = WalkingTask(PLANAR)
    actions = task.actions
    rng = np.random.default_rng(2)
    ends = []
    for seed in (1, 2, 3):
        indices = rng.integers(0, actions.n_actions, size=100)
        env.reset(seed=seed)
        info = _walk(env, [actions.value_m(i) for i in indices])
        script = _Scripted(actions, indices)
        episode = task.run_episode(script, np.random.default_rng(seed))
        assert env._controller.touchdowns == script.states[1:]
        assert (info["walk_s"], info["steps"]) == (episode.walk_s, episode.steps)
        assert info["failure"] == (episode.failure.reason if episode.failure else "")
        ends.append(info["failure"])
        env.reset(seed=seed)
        _walk(env, [0.0] * 100)
        assert env._controller.touchdowns[:5] != script.states[1:6]
    assert any(ends)  # one walk failed


def test_m2_zero_corrections_walk_the_reference_preset_bit_for_bit():
    """M2, both planes corrections of the rules: zero corrections at every step walk the
    ``m2-reference`` preset's walk (the tick knowing the next step, as learning's) to the bit;
    without that knowledge the preset walks otherwise."""
    env = FootPlacementEnv(M2)
    assert env.action_space.low.tolist() == [-0.08, -0.06]  # the two correction ranges
    task = WalkingTask(M2)
    env.reset(seed=4)
    info = _walk(env, [np.zeros(2)] * 100)
    episode = task.run_episode(placement_policy_3d("m2-reference"), np.random.default_rng(4))
    assert info["walk_s"] == episode.walk_s == 4.0 and info["steps"] == episode.steps > 5
    assert env._controller.touchdowns == task.controller_3d.touchdowns
    assert np.array_equal(env.task.sim.sensors.q, task.sim.sensors.q)
    blind = WalkingTask(M2.replace(controller_terrain_knowledge="none"))
    blind.run_episode(placement_policy_3d("m2-reference"), np.random.default_rng(4))
    assert not np.array_equal(blind.sim.sensors.q, task.sim.sensors.q)


class _ScriptedPart:
    """One plane's agent on learning's path (:func:`plane_placement`) whose decision after
    touchdown k of its walk is ``script[k]`` (held at a decision without a step)."""

    def __init__(self, controller, script, sagittal: bool) -> None:
        self.controller, self.script, self.sagittal = controller, script, sagittal

    def choose(self, state: TouchdownState) -> SwingParameters:
        x_m, out_m = self.script[len(self.controller.touchdowns)]
        if self.sagittal:
            return SwingParameters(float(x_m), M2.fixed_swing_time_s)
        return SwingParameters(0.0, M2.fixed_swing_time_s, swing_side(state) * float(out_m))


@pytest.mark.parametrize(
    "bases", [("raibert", "m2-reference"), ("raibert", "none"), ("none", "m2-reference")]
)
def test_m2_corrections_per_step_walk_as_the_plane_placement_of_learning(bases):
    """Random actions at each step (a correction in a plane with a base, the lateral end
    outward or the end ahead of the hip in one without): the env walks what learning's plane
    placement makes of the same decisions, touchdown for touchdown to the bit."""
    config = M2.replace(action_base=bases[0], lateral_action_base=bases[1])
    env = FootPlacementEnv(config)
    task = WalkingTask(config)
    space = env.action_space
    rng = np.random.default_rng(0)
    middle = (space.low + space.high) / 2.0
    script = [middle + 0.5 * (rng.uniform(space.low, space.high) - middle) for _ in range(100)]
    env.reset(seed=4)
    info = _walk(env, script)
    parts = [_ScriptedPart(task.controller_3d, script, plane) for plane in (True, False)]
    policy = plane_placement("both", parts, action_base=bases[0], lateral_action_base=bases[1])
    episode = task.run_episode(policy, np.random.default_rng(4))
    assert (info["walk_s"], info["steps"]) == (episode.walk_s, episode.steps)
    assert info["steps"] > 3
    assert env._controller.touchdowns == task.controller_3d.touchdowns
    assert np.array_equal(env.task.sim.sensors.q, task.sim.sensors.q)


@pytest.mark.parametrize(("config", "steps", "seed"), [(PLANAR, 10, 3), (M2, 8, 4)])
def test_the_vector_env_with_bases_is_the_single_env_bit_for_bit(config, steps, seed):
    """Two envs of corrections on single simulators, random actions, 2 s episodes: everything
    equals SyncVectorEnv's of single envs to the last bit, through ends and autoresets."""
    config = config.replace(success_walk_s=2.0)
    vector = FootPlacementVectorEnv(2, config, physics="stack")
    sync = gymnasium.vector.SyncVectorEnv([lambda: FootPlacementEnv(config) for _ in range(2)])
    got = _vector_equals_sync(vector, sync, seed, steps)
    assert any(s[2].any() or s[3].any() for s in got[1:])  # episodes ended, and were reset


@pytest.mark.parametrize(
    ("changes", "field"),
    [
        ({"robot": "m2", "learn_planes": "sagittal"}, "learn_planes"),
        ({"robot": "m2", "learn_planes": "frontal"}, "learn_planes"),
        ({"robot": "m2", "learn_planes": "sagittal", "action_base": "raibert"}, "learn_planes"),
        ({"reward": "speed"}, "TWRLConfig.reward"),
        ({"speed_command_mps": (0.3, 0.7)}, "TWRLConfig.speed_command_mps"),
        ({"terrain_knowledge": "next-step"}, "TWRLConfig.terrain_knowledge"),
    ],
)
def test_what_the_env_cannot_honour_is_refused_by_name(changes, field):
    with pytest.raises(ValueError, match=field):
        FootPlacementEnv(**changes)
    with pytest.raises(ValueError, match=field):
        FootPlacementVectorEnv(2, **changes)


def test_the_ticks_terrain_knowledge_reaches_the_planar_env():
    """``controller_terrain_knowledge`` "next-step" on random slopes, a fixed end position: the
    env's touchdowns are learning's walk's (whose tick knows the ground), not the blind tick's."""
    from biped.control.placement import FixedPlacement

    config = TWRLConfig(
        terrain="random-slopes:0.1", controller_terrain_knowledge="next-step", success_walk_s=5.0
    )
    env = FootPlacementEnv(config)
    env.reset(seed=1)
    _walk(env, [0.12] * 100)
    walks = []
    for knowledge in ("next-step", "none"):
        fixed = _Recorder(FixedPlacement(0.12, config.fixed_swing_time_s))
        task = WalkingTask(config.replace(controller_terrain_knowledge=knowledge))
        task.run_episode(fixed, np.random.default_rng(1))
        walks.append(fixed.states[1:])
    assert env._controller.touchdowns == walks[0] and len(walks[0]) > 5
    assert walks[1] != walks[0]


def test_every_config_field_is_honoured_refused_or_the_learners():
    """Each TWRLConfig field is in exactly one of the env's three lists (a new field must be
    placed in one)."""
    listed = HONOURED_FIELDS + REFUSED_FIELDS + LEARNER_FIELDS
    assert sorted(listed) == sorted(f.name for f in fields(TWRLConfig))
