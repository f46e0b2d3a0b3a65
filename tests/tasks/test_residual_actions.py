"""A residual action set (``action_base = "raibert"``): each action a correction added to the
``raibert`` preset's end position at the touchdown; the zero correction is that preset itself,
in a walk and touchdown by touchdown; learning with it is deterministic and resumes exactly."""

from dataclasses import replace

import numpy as np
import pytest

from biped.control.placement import RaibertPlacement, TouchdownState
from biped.control.presets import PLACEMENT_INTEGRAL_GAIN_M_PER_MPS, placement_policy
from biped.experiments.checkpoint import load_checkpoint
from biped.experiments.run import run_learning
from biped.experiments.state_use import greedy_end_positions, placement_slope
from biped.tasks.actions import ConstantAction
from biped.tasks.evaluate import baseline_policy, evaluate
from biped.tasks.frozen import FrozenPolicy
from biped.tasks.twrl import WalkingTask, action_set, new_learner
from biped.tasks.twrl_config import TWRLConfig

#: Random slopes without the ankle control, the slope known, Raibert's reach, the speed reward
#: (its Q moves at every step); 10 s walks, 3 in a row (seed 3: 3 trials, measured).
RESIDUAL = TWRLConfig(
    ankle_control=False,
    terrain="random-slopes:0.1",
    terrain_knowledge="local-slope",
    end_range_m=(-0.05, 0.25, 0.04),
    action_base="raibert",
    correction_range_m=(-0.08, 0.08, 0.02),
    reward="speed",
    speed_error_weight_per_mps=0.1,
    initial_value=-0.3,
    success_walk_s=10.0,
    success_trials=3,
    max_trials=5,
)


def _states() -> list[TouchdownState]:
    """A walk's touchdowns by hand: the first (no step yet), then steps fast and slow."""
    speeds = (0.4, 0.9, 1.3, 0.2, 0.7, -0.05, 1.1)
    means = (0.4, 0.8, 1.2, 0.3, 0.6, 0.1, 1.0)
    return [
        TouchdownState(0.3 * i, v, 0.8, 0.05, 0.0 if i == 0 else 0.3, 0.3, 0.5,
                       step_mean_speed_mps=m)
        for i, (v, m) in enumerate(zip(speeds, means, strict=True))
    ]  # fmt: skip


def _by_hand(states: list[TouchdownState], correction_m: float) -> list[float]:
    """Raibert's preset by its formula, x = v T/2 + k (v - v_d) + k_i sum(v_step - v_d) + c,
    clipped to -0.05..0.25 m (T = 0.2 s, k = 0.3 s, k_i = 0.05 m per m/s, the sum kept within
    +-5 m/s and not counting the first touchdown)."""
    total, out = 0.0, []
    for i, s in enumerate(states):
        if i > 0:
            total = min(max(total + s.step_mean_speed_mps - s.desired_speed_mps, -5.0), 5.0)
        v, vd = s.hip_speed_mps, s.desired_speed_mps
        x = v * 0.2 / 2.0 + 0.3 * (v - vd) + 0.05 * total + correction_m
        out.append(min(max(x, -0.05), 0.25))
    return out


def test_the_zero_correction_is_raiberts_preset_touchdown_by_touchdown():
    actions = action_set(RESIDUAL)
    assert actions.value_m(4) == 0.0 and actions.n_actions == 9
    states = _states()
    zero, raibert = ConstantAction(actions, 4), baseline_policy("raibert", RESIDUAL)
    plus = ConstantAction(actions, 5)
    for policy in (zero, raibert, plus):
        policy.reset()
    got = [zero.choose(s).end_ahead_of_hip_m for s in states]
    want = [raibert.choose(s).end_ahead_of_hip_m for s in states]
    assert got == want  # bit for bit: the same rule
    assert np.allclose(got, _by_hand(states, 0.0), rtol=0.0, atol=1e-12)
    assert np.allclose([plus.choose(s).end_ahead_of_hip_m for s in states],
                       _by_hand(states, 0.02), rtol=0.0, atol=1e-12)  # fmt: skip
    # Clipped to the reach: 1.3 m/s asks for 0.37 m plus the sum, the reach is 0.25 m.
    assert got[2] == 0.25
    # A new walk forgets the summed error.
    zero.reset()
    assert zero.choose(states[0]).end_ahead_of_hip_m == got[0]


def _walk(episode) -> tuple:
    return episode.walk_s, episode.failure, episode.steps, episode.distance_m


def test_the_zero_correction_walks_as_the_raibert_baseline():
    config = RESIDUAL.replace(success_walk_s=6.0)
    task = WalkingTask(config)
    zero = task.run_episode(ConstantAction(task.actions, 4), np.random.default_rng(3))
    rule = replace(placement_policy("raibert"), swing_time_s=0.35)
    raibert = task.run_episode(rule, np.random.default_rng(3))
    assert _walk(zero) == _walk(raibert) and raibert.steps > 5
    # And so does a frozen agent that has learned nothing (all Q tied: the middle action).
    frozen = FrozenPolicy(new_learner(config), task.actions, ground_slope=True)
    assert _walk(task.run_episode(frozen, np.random.default_rng(3))) == _walk(raibert)
    # biped evaluate's constant (action:I) of a residual set is the same correction.
    a = evaluate(config, "action:4", episodes=2, seed=0, batch=1)
    b = evaluate(config, "raibert", episodes=2, seed=0, batch=1)
    assert a["walk_s_per_episode"] == b["walk_s_per_episode"]


def _reruns_and_resumes_exactly(config: TWRLConfig, run_dir):
    """Learn 3 trials twice, and once cut after 2 and resumed in ``run_dir``: the same records
    each time. Returns the resumed run's checkpoint."""
    first = run_learning(config, 3)
    again = run_learning(config, 3)
    cut = run_learning(config, 3, run_dir, stop_after_trials=2)
    assert cut["interrupted"] and cut["trials"] == 2
    resumed = run_learning(config, 3, run_dir)
    for key in ("trials", "walk_s_per_trial", "failures", "q_updates", "greedy_slope_s",
                "greedy_correction_slope_s"):  # fmt: skip
        assert again[key] == first[key]
        assert resumed[key] == first[key]
    saved = load_checkpoint(run_dir / "checkpoint.npz")
    assert saved.config == config
    return saved


def test_a_residual_run_is_deterministic_and_resumes_exactly(tmp_path):
    saved = _reruns_and_resumes_exactly(RESIDUAL, tmp_path / "run")
    # The greedy end position's slope is the correction's plus Raibert's rule's, where the
    # reach does not clip (T/2 + k = 0.4 s): checked on the visited states below the clip.
    learner, actions = saved.progress.learner, action_set(RESIDUAL)
    states = saved.progress.visited_states()
    low = states[states[:, 0] * 0.4 - 0.15 + 0.08 < 0.25]
    low = low[low[:, 0] * 0.4 - 0.15 - 0.08 > -0.05]
    assert len(low) > 10
    total = placement_slope(learner.values, actions, low, 0.5).slope_s
    part = placement_slope(learner.values, actions, low, correction_only=True).slope_s
    assert total == pytest.approx(part + 0.4, abs=1e-9)
    ends = greedy_end_positions(learner.values, actions, low, 0.5)
    corrections = greedy_end_positions(learner.values, actions, low, correction_only=True)
    assert np.allclose(ends - corrections, 0.4 * low[:, 0] - 0.15, atol=1e-12)


@pytest.mark.parametrize(
    ("changes", "field"),
    [({"action_base": "capture"}, "action_base"),
     ({"action_base": "raibert", "learn": "swing-time"}, "action_base"),
     ({"action_base": "raibert", "robot": "m2", "learn": "both"}, "action_base"),
     ({"action_base": "raibert", "robot": "m2", "learn_planes": "frontal"}, "action_base"),
     ({"action_base": "raibert", "correction_range_m": (0.1, -0.1, 0.02)}, "correction_range_m"),
     ({"action_base": "raibert", "correction_range_m": (-0.1, 0.1, 0.0)}, "correction_range_m"),
     ({"action_base": "raibert", "correction_range_m": (-0.1, 0.1)}, "correction_range_m"),
     ({"action_base": "raibert", "end_range_m": (0.2, 0.2, 0.04)}, "end_range_m")],
)  # fmt: skip
def test_bad_action_base_settings_are_refused_by_name(changes, field):
    with pytest.raises(ValueError, match=field):
        TWRLConfig(**changes)


def test_a_residual_action_needs_its_touchdown_and_the_default_record_is_unchanged():
    with pytest.raises(ValueError, match="touchdown state"):
        action_set(RESIDUAL).swing(4)
    assert "action_base" not in TWRLConfig().to_dict()
    assert "correction_range_m" not in TWRLConfig().to_dict()
    assert TWRLConfig.from_dict(RESIDUAL.to_dict()) == RESIDUAL
    assert action_set(TWRLConfig()).swing(3, _states()[1]) == action_set(TWRLConfig()).swing(3)
    base = action_set(RESIDUAL).new_base()
    assert isinstance(base, RaibertPlacement) and base.max_end_m == 0.25
    assert base.integral_gain_m_per_mps == PLACEMENT_INTEGRAL_GAIN_M_PER_MPS


def test_the_command_line_evaluates_a_constant_correction_and_refuses_bad_ones(capsys, tmp_path):
    import json

    from biped.cli import main, parse_grid_range

    args = ["evaluate", "--policy", "action:1", "spring-flamingo", "--action-base", "raibert",
            "--correction-range=-0.02:0.02:0.02", "--episodes", "1", "--success-s", "2",
            "--batch", "1", "--json"]  # fmt: skip
    assert main(args) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["config"]["action_base"] == "raibert"
    assert report["config"]["correction_range_m"] == [-0.02, 0.02, 0.02]
    with pytest.raises(SystemExit):
        main(["evaluate", "--policy", "raibert", "spring-flamingo", "--action-base", "capture"])
    with pytest.raises(ValueError, match="--correction-range must be LOW:HIGH:STEP"):
        parse_grid_range("0.02", "--correction-range")


#: ``RESIDUAL`` learning the swing time too: 9 corrections x 3 swing times centred on the
#: preset's 0.35 s (correction major; the middle action, 13, is the zero correction at 0.35 s).
RESIDUAL_BOTH = RESIDUAL.replace(learn="both", swing_time_range_s=(0.31, 0.39, 0.04))


def test_learning_the_swing_time_too_keeps_the_preset_at_the_middle_action():
    actions = action_set(RESIDUAL_BOTH)
    assert actions.n_actions == 27 and actions.swing_times_s == (0.31, 0.35, 0.39)
    states = _states()
    middle = ConstantAction(actions, 13)
    raibert = baseline_policy("raibert", RESIDUAL_BOTH)
    for policy in (middle, raibert):
        policy.reset()
    got = [middle.choose(s) for s in states]
    assert got == [raibert.choose(s) for s in states]  # end and swing time, bit for bit
    # Action i_end * 3 + i_time: the correction of i_end at the swing time of i_time, the
    # base's rule the same whatever the swing time.
    for action, correction, swing_s in ((12, 0.0, 0.31), (14, 0.0, 0.39), (17, 0.02, 0.39)):
        policy = ConstantAction(actions, action)
        swings = [policy.choose(s) for s in states]
        assert [s.swing_time_s for s in swings] == [swing_s] * len(states)
        assert np.allclose([s.end_ahead_of_hip_m for s in swings],
                           _by_hand(states, correction), rtol=0.0, atol=1e-12)  # fmt: skip
    # A walk: a frozen agent that learned nothing (every Q tied) is the Raibert baseline.
    config = RESIDUAL_BOTH.replace(success_walk_s=6.0)
    task = WalkingTask(config)
    rule = replace(placement_policy("raibert"), swing_time_s=0.35)
    want = _walk(task.run_episode(rule, np.random.default_rng(3)))
    frozen = FrozenPolicy(new_learner(config), task.actions, ground_slope=True)
    assert _walk(task.run_episode(frozen, np.random.default_rng(3))) == want
    # A longer swing is another walk.
    longer = _walk(task.run_episode(ConstantAction(task.actions, 14), np.random.default_rng(3)))
    assert longer != want


def test_a_residual_run_learning_both_is_deterministic_and_resumes_exactly(tmp_path):
    _reruns_and_resumes_exactly(RESIDUAL_BOTH, tmp_path / "run")
    assert TWRLConfig.from_dict(RESIDUAL_BOTH.to_dict()) == RESIDUAL_BOTH


#: ``RESIDUAL`` with the correction added to the preset's end position already clipped to its
#: reach (-0.05..0.25 m), the sum clipped to -0.05..0.29 m.
CLIPPED = RESIDUAL.replace(action_base="raibert-clipped", end_range_m=(-0.05, 0.29, 0.04))


def test_a_correction_of_the_clipped_preset_moves_the_foot_at_every_speed():
    actions = action_set(CLIPPED)
    states = _states()
    zero, raibert = ConstantAction(actions, 4), baseline_policy("raibert", CLIPPED)
    for policy in (zero, raibert):
        policy.reset()
    assert [zero.choose(s) for s in states] == [raibert.choose(s) for s in states]
    # By hand: the preset's end position (clipped to its reach), plus the correction, clipped
    # to -0.05..0.29 m. At 1.3 m/s (states[2]) the preset is at its reach 0.25 m: the
    # corrections -0.02 and +0.02 give 0.23 and 0.27 m, where the base "raibert" gives 0.25 m
    # for both.
    preset = _by_hand(states, 0.0)
    assert preset[2] == 0.25
    for action, correction in ((3, -0.02), (5, 0.02), (8, 0.08), (0, -0.08)):
        policy = ConstantAction(actions, action)
        got = [policy.choose(s).end_ahead_of_hip_m for s in states]
        want = [min(max(x + correction, -0.05), 0.29) for x in preset]
        assert np.allclose(got, want, rtol=0.0, atol=1e-12)
    old = action_set(RESIDUAL)
    for action in (3, 5):
        policy = ConstantAction(old, action)
        assert [policy.choose(s).end_ahead_of_hip_m for s in states[:3]][2] == 0.25
    # The stateless end position (state_use's) is the clipped rule plus the correction.
    assert actions.end_m(3, 1.3, 0.5) == pytest.approx(0.23, abs=1e-12)
    assert actions.end_m(8, 1.3, 0.5) == 0.29
    assert old.end_m(3, 1.3, 0.5) == 0.25
    # A walk of the zero correction is the Raibert baseline's; a frozen agent that learned
    # nothing too; a 3D robot is refused the base by name.
    config = CLIPPED.replace(success_walk_s=6.0)
    task = WalkingTask(config)
    rule = replace(placement_policy("raibert"), swing_time_s=0.35)
    want = _walk(task.run_episode(rule, np.random.default_rng(3)))
    zero_walk = task.run_episode(ConstantAction(task.actions, 4), np.random.default_rng(3))
    assert _walk(zero_walk) == want
    frozen = FrozenPolicy(new_learner(config), task.actions, ground_slope=True)
    assert _walk(task.run_episode(frozen, np.random.default_rng(3))) == want
    with pytest.raises(ValueError, match="action_base"):
        TWRLConfig(robot="m2", action_base="raibert-clipped")


def test_the_base_reads_the_command_as_the_presets_rule_does():
    """With speed commands the base's v_d is the command: at a known state, Raibert's rule
    v T_st / 2 + k (v - v_d) (T_st = 0.2 s, k = 0.3 s) with each command; and in a walk whose
    command jumps, every touchdown's v_d is the command then in force, and the zero correction
    is the raibert preset (also fed the command) touchdown by touchdown, its summed error too."""
    from biped.tasks.conditions import SpeedCommand, TrialConditions

    config = RESIDUAL.replace(
        ankle_control=True, terrain="flat", terrain_knowledge="none",
        speed_command_mps=(0.3, 0.9), success_walk_s=12.0, initial_value=-1.0,
    )  # fmt: skip
    actions = action_set(config)
    assert actions.base_end_m(0.6, 0.3) == pytest.approx(0.06 + 0.09, abs=1e-12)
    assert actions.base_end_m(0.6, 0.9) == pytest.approx(0.06 - 0.09, abs=1e-12)
    assert actions.end_m(5, 0.6, 0.9) == pytest.approx(-0.03 + 0.02, abs=1e-12)
    task = WalkingTask(config)
    commands = (SpeedCommand(0.0, 0.3), SpeedCommand(4.0, 0.9), SpeedCommand(8.0, 0.3))
    conditions = TrialConditions(task.start(np.random.default_rng(0)), task.sim.terrain, (),
                                 commands)  # fmt: skip

    class Recording:
        def __init__(self, inner):
            self.inner, self.states, self.ends = inner, [], []

        def reset(self):
            self.inner.reset()

        def choose(self, state):
            swing = self.inner.choose(state)
            self.states.append(state)
            self.ends.append(swing.end_ahead_of_hip_m)
            return swing

    zero = Recording(ConstantAction(actions, 4))
    raibert = Recording(baseline_policy("raibert", config))
    walks = [task.run_episode(p, np.random.default_rng(0), conditions) for p in (zero, raibert)]
    assert walks[0].walk_s == walks[1].walk_s == 12.0
    assert zero.ends == raibert.ends and zero.states == raibert.states
    in_force = [0.3 if s.t_s < 4.0 or s.t_s >= 8.0 else 0.9 for s in zero.states]
    assert [s.desired_speed_mps for s in zero.states] == in_force
    assert {0.3, 0.9} <= set(in_force[1:]) and in_force[-1] == 0.3
    # The end positions by hand from the states, the summed error carried across the jumps.
    assert np.allclose(zero.ends, _by_hand(zero.states, 0.0), rtol=0.0, atol=1e-12)
    plus = Recording(ConstantAction(actions, 5))
    plus.reset()
    for state in zero.states:
        plus.choose(state)
    assert np.allclose(plus.ends, _by_hand(zero.states, 0.02), rtol=0.0, atol=1e-12)
