"""Held-out evaluation: disjoint streams, determinism, the learning task's checks, baselines."""

from __future__ import annotations

import numpy as np
import pytest

from biped.control.placement import FixedPlacement
from biped.control.turkey import TurkeyWalking
from biped.tasks.evaluate import EVALUATION_STREAM, baseline_policy, episode_generator, evaluate
from biped.tasks.frozen import FrozenPolicy, frozen_action
from biped.tasks.twrl import Progress, WalkingTask, new_learner
from biped.tasks.twrl_config import TWRLConfig
from biped.tasks.walking import walk

#: Random starts fast enough that every posture takes its first step (the slowest starts of
#: some postures fall back before any touchdown, whatever the placement).
QUICK = TWRLConfig(random_start=True, random_speed_range_mps=(0.4, 0.6), success_walk_s=3.0)


def _first_draws(rng: np.random.Generator) -> tuple[int, ...]:
    return tuple(int(x) for x in rng.integers(0, 2**63, size=4))


def test_evaluation_streams_are_disjoint_from_every_learning_stream():
    learning = {_first_draws(np.random.default_rng(s)) for s in range(200)}
    evaluation = {_first_draws(episode_generator(s, e)) for s in range(20) for e in range(50)}
    assert len(evaluation) == 20 * 50  # every episode its own stream
    assert not learning & evaluation
    # Learning seeds a generator from SeedSequence(seed), whose spawn key is empty; evaluation
    # from the same entropy with the spawn key (EVALUATION_STREAM, episode).
    sequence = episode_generator(3, 4).bit_generator.seed_seq
    assert (sequence.entropy, sequence.spawn_key) == (3, (EVALUATION_STREAM, 4))
    assert np.random.default_rng(3).bit_generator.seed_seq.spawn_key == ()
    with pytest.raises(ValueError, match="seed"):
        episode_generator(-1, 0)


def test_an_evaluation_is_bit_identical_twice_and_for_any_number_of_workers():
    config = QUICK.replace(approximator="grbf")
    learner = new_learner(config)
    learner.update([0.4, 0.1, 0.2], 5, -1.0, None, True)  # a learner with a few opinions
    learner.update([0.5, 0.0, 0.3], 4, -1.0, None, True)
    serial = evaluate(config, learner, episodes=4, seed=7, workers=1)
    again = evaluate(config, learner, episodes=4, seed=7, workers=1)
    parallel = evaluate(config, learner, episodes=4, seed=7, workers=2)
    assert serial == again == parallel
    assert serial["distinct_episodes"] == 4
    assert len({(r["posture"], r["start_speed_mps"]) for r in serial["rows"]}) == 4
    other = evaluate(config, learner, episodes=4, seed=8, workers=1)
    assert other["rows"][0]["start_speed_mps"] != serial["rows"][0]["start_speed_mps"]


def test_each_episode_draws_its_own_random_terrain_from_its_own_stream():
    config = TWRLConfig(terrain="random-slopes:0.05", success_walk_s=4.0)
    serial = evaluate(config, "raibert", episodes=3, seed=1, workers=1)
    assert serial == evaluate(config, "raibert", episodes=3, seed=1, workers=2)
    assert serial["distinct_episodes"] == 3  # the fixed start, on three terrains
    assert len({r["distance_m"] for r in serial["rows"]}) == 3
    pushed = evaluate(TWRLConfig(pushes_max_ns=5.0, success_walk_s=3.0), "raibert", episodes=2)
    assert pushed["distinct_episodes"] == 2  # each episode draws its own pushes


def test_episodes_that_draw_nothing_are_one_walk_counted_n_times():
    fixed = TWRLConfig(success_walk_s=2.0)
    result = evaluate(fixed, "raibert", episodes=5)
    assert result["distinct_episodes"] == 1
    assert result["walk_s_per_episode"] == [2.0] * 5 and result["success_rate"] == 1.0


def _one_action_learner(config: TWRLConfig, action: int):
    """A table learner whose every action but ``action`` is worth -1 in every cell."""
    learner = new_learner(config)
    lower, upper = np.array(config.state_lower), np.array(config.state_upper)
    for corner in np.ndindex(*config.table_cells):
        centre = lower + (np.array(corner) + 0.5) / np.array(config.table_cells) * (upper - lower)
        for a in range(learner.n_actions):
            if a != action:
                learner.update(centre, a, -1.0, None, True)
    return learner


def test_a_frozen_agent_walks_the_learning_trial_and_fails_by_its_checks(spring_flamingo):
    """Constant 0.15 m without the ankle control walks 5 s by walk()'s fall check alone, but its
    speed leaves the learning window (-0.1, 1.3) m/s: learning, the frozen agent and the
    constant all end there, at the same tick."""
    config = TWRLConfig(approximator="table", alpha=1.0, ankle_control=False, success_walk_s=5.0)
    learner = _one_action_learner(config, 5)
    task = WalkingTask(config)
    assert task.actions.swing(5).end_ahead_of_hip_m == 0.15
    frozen = evaluate(config, learner, episodes=1)["rows"][0]
    constant = evaluate(config, "action:5", episodes=1)["rows"][0]
    trial = task.run_trial(Progress(learner, np.random.default_rng(0)))
    assert frozen == constant
    assert (trial.walk_s, trial.failure, trial.steps) == (
        frozen["walk_s"],
        frozen["failure"],
        frozen["steps"],
    )
    assert trial.distance_m == frozen["distance_m"]
    assert frozen["failure"] == "speed" and frozen["walk_s"] < 5.0
    plain = walk(spring_flamingo, TurkeyWalking(spring_flamingo, task.params,
                                                FixedPlacement(0.15, 0.35)), 5.0)  # fmt: skip
    assert not plain.fell and plain.walked_s == 5.0


def test_the_evaluation_applies_the_configs_failure_thresholds():
    learner = new_learner(QUICK)
    stalls = evaluate(QUICK.replace(max_step_interval_s=0.1), learner, episodes=2)
    assert stalls["failures"]["stall"] == 2 and stalls["success_rate"] == 0.0
    falls = evaluate(QUICK.replace(min_hip_height_m=0.9), learner, episodes=2)
    assert falls["failures"]["fall"] == 2 and max(falls["walk_s_per_episode"]) < 0.02


def test_the_speed_window_is_the_configs_alone_and_batched():
    """A window whose top the fixed start's walk (0.4 m/s, set point 0.5) crosses ends every
    episode as a speed failure, one at a time and on the batch simulator; the seed's does not."""
    pushed = TWRLConfig(pushes_max_ns=1.0, success_walk_s=3.0)
    for batch in (1, 2):
        seed_window = evaluate(pushed, "raibert", episodes=2, batch=batch)
        assert seed_window["success_rate"] == 1.0
        tight = evaluate(pushed.replace(speed_window_mps=(-0.1, 0.42)), "raibert", episodes=2,
                         batch=batch)  # fmt: skip
        assert tight["failures"]["speed"] == 2 and max(tight["walk_s_per_episode"]) < 3.0
    assert "speed_window_mps" not in pushed.to_dict()
    wide = pushed.replace(speed_window_mps=(-1.0, 2.0))
    assert TWRLConfig.from_dict(wide.to_dict()) == wide


def test_the_frozen_tie_break_is_the_middle_of_the_action_set():
    assert frozen_action(np.zeros(11)) == 5
    assert frozen_action(np.zeros(4)) == 1  # indices 1 and 2 equally near 1.5: the lower
    q = np.zeros(11)
    q[3:8] = -0.5
    assert frozen_action(q) == 2  # of 0..2 and 8..10, 2 and 8 are equally near 5
    assert frozen_action(np.r_[-1.0, -0.2, -1.0]) == 1
    with pytest.raises(ValueError, match="finite"):
        frozen_action(np.array([0.0, np.nan]))
    # A zero-knowledge agent, frozen, holds the middle action: the middle constant.
    config = TWRLConfig(success_walk_s=2.0)
    assert evaluate(config, new_learner(config), 1) == evaluate(config, "action:5", 1)
    with pytest.raises(ValueError, match="actions"):
        FrozenPolicy(new_learner(config), WalkingTask(config.replace(learn="both")).actions)


def test_a_constant_far_behind_the_hip_never_walks():
    result = evaluate(QUICK, "constant:-0.3", episodes=3)
    assert result["success_rate"] == 0.0 and result["successes"] == 0
    assert sum(result["failures"].values()) == 3 and max(result["walk_s_per_episode"]) < 3.0


def test_raibert_with_the_ankle_control_walks_every_episode():
    result = evaluate(QUICK, "raibert", episodes=3)
    assert result["success_rate"] == 1.0, result["rows"]
    assert result["walk_s_per_episode"] == [3.0] * 3
    assert 0.3 < result["mean_speed_mps"] < 0.8


@pytest.mark.parametrize(
    "name, message",
    [
        ("raibert2", "policy must be one of"),
        ("constant:far", "END_M in"),
        ("constant:2", "END_M in"),
        ("action:11", r"I in 0\.\.10"),
        ("action:-1", r"I in 0\.\.10"),
    ],
)
def test_bad_policies_are_refused_by_name(name, message):
    with pytest.raises(ValueError, match=message):
        baseline_policy(name, TWRLConfig())


@pytest.mark.parametrize(
    "kwargs, message",
    [({"episodes": 0}, "episodes"), ({"workers": 0}, "workers"), ({"seed": -2}, "seed")],
)
def test_bad_evaluation_settings_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        evaluate(QUICK, "raibert", **kwargs)


def test_the_speed_error_is_the_walks_own_step_speeds_against_the_command_in_force():
    # A short walk whose command changes within it (0.3..0.9 m/s, every 1-2 s).
    config = TWRLConfig(
        speed_command_mps=(0.3, 0.9), speed_command_interval_s=(1.0, 2.0), success_walk_s=6.0
    )
    result = evaluate(config, "raibert", episodes=1, seed=0)
    # The same episode walked again, its hip recorded at every control tick by the simulator.
    task = WalkingTask(config)
    period = task.sim.control_period_s
    hip, drawn, touchdowns = {}, [], []
    reset, step, begin = task.sim.reset, task.sim.step, task.begin

    def record_reset(q, v):
        sensors = reset(q, v)
        hip[0] = float(sensors.q[0]), float(sensors.v[0])
        return sensors

    def record_step(tau):
        sensors = step(tau)
        hip[len(hip)] = float(sensors.q[0]), float(sensors.v[0])
        return sensors

    def record_begin(conditions):
        drawn.append(conditions)
        return begin(conditions)

    class Recording:
        """Raibert's rule, the tick of each of its decisions noted."""

        def __init__(self, inner) -> None:
            self.inner = inner

        def __getattr__(self, name: str):
            return getattr(self.inner, name)

        def choose(self, state):
            touchdowns.append(int(round(state.t_s / period)))
            return self.inner.choose(state)

    task.sim.reset, task.sim.step, task.begin = record_reset, record_step, record_begin
    policy = Recording(baseline_policy("raibert", config))
    episode = task.run_episode(policy, episode_generator(0, 0))
    assert episode.failure is None
    assert episode.steps == result["speed_error_steps"] == result["rows"][0]["steps"]
    commands = [(int(round(c.t_s / period)), c.speed_mps) for c in drawn[0].speed_commands]
    assert len({v for t, v in commands if t < len(hip)}) >= 3  # it changes within the walk
    ticks = [t for t in touchdowns if t > 0]  # the choices at t = 0 are the start's
    errors = []
    for i, tick in enumerate(ticks):
        if i == 0:
            v_step = hip[tick][1]  # the first touchdown has no step before it: its hip speed
        else:
            v_step = (hip[tick][0] - hip[ticks[i - 1]][0]) / ((tick - ticks[i - 1]) * period)
        in_force = [v for t, v in commands if t <= tick][-1]
        errors.append(abs(v_step - in_force))
    assert len(errors) == episode.steps > 10
    assert result["mean_speed_error_mps"] == pytest.approx(np.mean(errors), rel=1e-9)
    assert 0.0 < result["mean_speed_error_mps"] < 0.3


def test_without_a_speed_command_there_is_no_speed_error():
    result = evaluate(TWRLConfig(success_walk_s=2.0), "raibert", episodes=2)
    assert result["mean_speed_error_mps"] is None and result["speed_error_steps"] == 0
    assert "speed_error_sum_mps" not in result["rows"][0]


def test_the_speed_error_is_the_same_walked_in_lockstep():
    config = TWRLConfig(
        speed_command_mps=(0.3, 0.9), speed_command_interval_s=(1.0, 2.0), success_walk_s=4.0
    )
    alone = evaluate(config, "raibert", episodes=2, seed=1)
    batched = evaluate(config, "raibert", episodes=2, seed=1, batch=2)
    assert alone["speed_error_steps"] == batched["speed_error_steps"] > 10
    assert batched["mean_speed_error_mps"] == pytest.approx(alone["mean_speed_error_mps"], rel=1e-6)
