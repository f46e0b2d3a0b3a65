"""A reach-cap action set (``action_base = "raibert-capped"``): each action the most the
``raibert`` preset's end position may be ahead of the hip; the cap 0.25 m is the preset itself,
touchdown by touchdown and in a walk; a smaller cap moves the foot back only where the preset
reaches past it; learning with it is deterministic and resumes exactly."""

from dataclasses import replace

import numpy as np
import pytest

from biped.control.placement import TouchdownState
from biped.control.presets import placement_policy
from biped.experiments.baselines import baseline_summary
from biped.experiments.init_agent import start_progress
from biped.experiments.report import _swing_label
from biped.tasks.actions import ActionSet, ConstantAction, make_action_set
from biped.tasks.evaluate import baseline_policy, evaluate
from biped.tasks.frozen import FrozenPolicy
from biped.tasks.twrl import WalkingTask, action_set, new_learner
from biped.tasks.twrl_config import TWRLConfig
from tests.tasks.test_residual_actions import (
    RESIDUAL,
    _by_hand,
    _reruns_and_resumes_exactly,
    _states,
    _walk,
)

#: ``RESIDUAL``'s task with the actions reach caps 0.19..0.31 m every 0.02 m (the middle one,
#: 0.25 m, the preset's own reach).
CAPPED = RESIDUAL.replace(action_base="raibert-capped", end_range_m=(0.19, 0.31, 0.02))


def test_the_cap_of_the_presets_reach_is_the_preset_and_a_cap_clips_it():
    actions = action_set(CAPPED)
    assert actions.end_positions_m == (0.19, 0.21, 0.23, 0.25, 0.27, 0.29, 0.31)
    assert actions.n_actions == 7 and actions.value_m(3) == 0.25
    states = _states()
    preset, raibert = ConstantAction(actions, 3), baseline_policy("raibert", CAPPED)
    for policy in (preset, raibert):
        policy.reset()
    got = [preset.choose(s) for s in states]
    assert got == [raibert.choose(s) for s in states]  # end and swing time, bit for bit
    # By hand: Raibert's rule plus the summed error (the preset's formula without its clip to
    # -0.05..0.25 m) clipped to -0.05 m .. the cap. At 1.3 m/s (states[2]) the rule and the
    # summed error ask for more than 0.31 m: each cap is the end position there; at 0.4 m/s
    # (states[0], 0.01 m) no cap acts; at -0.05 m/s (states[5]) the low reach does.
    preset_ends = _by_hand(states, 0.0)
    assert preset_ends[2] == 0.25 and preset_ends[5] == -0.05
    for action, cap in enumerate(actions.end_positions_m):
        policy = ConstantAction(actions, action)
        ends = [policy.choose(s).end_ahead_of_hip_m for s in states]
        total, want = 0.0, []
        for i, s in enumerate(states):
            if i > 0:
                total = min(max(total + s.step_mean_speed_mps - s.desired_speed_mps, -5), 5)
            v = s.hip_speed_mps
            want.append(min(max(v * 0.1 + 0.3 * (v - 0.5) + 0.05 * total, -0.05), cap))
        assert np.allclose(ends, want, rtol=0.0, atol=1e-12)
        assert ends[2] == cap and ends[5] == -0.05
        assert ends[0] == pytest.approx(0.4 * 0.1 + 0.3 * (0.4 - 0.5), abs=1e-12)
    # The stateless end position (state_use's): the rule alone, clipped to -0.05 m .. the cap.
    assert actions.end_m(2, 1.3, 0.5) == 0.23 and actions.end_m(6, 1.3, 0.5) == 0.31
    assert actions.end_m(0, 0.4, 0.5) == pytest.approx(0.01, abs=1e-12)
    assert actions.base_end_m(1.3, 0.5) == 0.25


def test_the_presets_cap_walks_as_the_raibert_baseline_and_a_smaller_cap_does_not():
    config = CAPPED.replace(success_walk_s=6.0)
    task = WalkingTask(config)
    rule = replace(placement_policy("raibert"), swing_time_s=0.35)
    want = _walk(task.run_episode(rule, np.random.default_rng(3)))
    assert _walk(task.run_episode(ConstantAction(task.actions, 3),
                                  np.random.default_rng(3))) == want  # fmt: skip
    # A frozen agent that learned nothing (every Q tied: the middle action, 0.25 m) too.
    frozen = FrozenPolicy(new_learner(config), task.actions, ground_slope=True)
    assert _walk(task.run_episode(frozen, np.random.default_rng(3))) == want
    # The smallest cap is another walk; biped evaluate's action:I is the cap held.
    low = _walk(task.run_episode(ConstantAction(task.actions, 0), np.random.default_rng(3)))
    assert low != want
    a = evaluate(config, "action:3", episodes=1, seed=0, batch=1)
    b = evaluate(config, "raibert", episodes=1, seed=0, batch=1)
    assert a["walk_s_per_episode"] == b["walk_s_per_episode"]


def test_a_capped_run_is_deterministic_and_resumes_exactly(tmp_path, monkeypatch):
    _reruns_and_resumes_exactly(CAPPED, tmp_path / "run")
    # biped plot's value map is of the caps, labelled so, its visited states' fit the cap's.
    import biped.experiments.plots as plots

    drawn = {}

    def record(*a, **k):
        drawn.update(names=a[3], ends=a[4], **k)
        return a[5]

    monkeypatch.setattr(plots, "plot_value_map", record)
    plots.plot_agent_value_maps(tmp_path / "run", tmp_path)
    assert drawn["action_label"] == "reach cap on Raibert's end position (m)"
    # The fourth state is the slope the learner knows, named so (it was the command's label).
    assert drawn["names"][3] == "ground slope under the landed foot (rad)"
    assert len(drawn["names"]) == 4
    assert tuple(drawn["ends"]) == action_set(CAPPED).end_positions_m
    assert all(0.19 <= g <= 0.31 for g in drawn["visited"][1])
    assert TWRLConfig.from_dict(CAPPED.to_dict()) == CAPPED
    record = CAPPED.to_dict()
    assert record["action_base"] == "raibert-capped" and "correction_range_m" not in record
    # An agent of caps is not an agent of corrections on the same grid, nor of the old base.
    for other in (CAPPED.replace(action_base="raibert-clipped"),
                  CAPPED.replace(action_base="raibert", end_range_m=(-0.05, 0.25, 0.04))):
        with pytest.raises(ValueError, match="TWRLConfig.action_base 'raibert-capped'"):
            start_progress(other.replace(init_agent=str(tmp_path / "run")), 0)  # fmt: skip


def test_a_capped_constant_is_named_by_its_cap():
    row = {"success_rate": 0.5, "mean_walk_s": 1.0, "mean_speed_mps": 0.5}
    named = {"action:2": row, "raibert": row, "capture-point": row}
    summary = baseline_summary(CAPPED, named, [])
    (constant,) = summary["constants"]
    assert constant["cap_m"] == 0.23 and "correction_m" not in constant
    assert _swing_label(constant, "end-position") == "Raibert-capped, cap 0.23 m"


@pytest.mark.parametrize(
    ("changes", "field"),
    [({"end_range_m": (-0.05, 0.25, 0.02)}, "end_range_m"),
     ({"end_range_m": (0.25, 0.25, 0.02)}, "end_range_m"),
     ({"end_range_m": (0.29, 0.19, 0.02)}, "end_range_m"),
     ({"correction_range_m": (-0.04, 0.04, 0.02)}, "correction_range_m"),
     ({"robot": "m2"}, "action_base"),
     ({"learn": "swing-time"}, "action_base")],
)  # fmt: skip
def test_bad_capped_settings_are_refused_by_name(changes, field):
    with pytest.raises(ValueError, match=field):
        TWRLConfig(**{**CAPPED.to_dict(), **changes})


def test_a_cap_not_above_the_low_reach_is_refused():
    with pytest.raises(ValueError, match="above the preset's low reach"):
        ActionSet((-0.05, 0.25), (0.35,), "raibert-capped", (-0.05, 0.25))
    with pytest.raises(ValueError, match="end_range_m"):
        make_action_set("end-position", (-0.1, 0.25, 0.05), (0.25, 0.45, 0.04), 0.12, 0.35,
                        "raibert-capped")  # fmt: skip
    actions = action_set(CAPPED)
    state = TouchdownState(0.0, 1.0, 0.8, 0.05, 0.3, 0.3, 0.5, step_mean_speed_mps=0.9)
    with pytest.raises(ValueError, match="reach cap must be above"):
        actions.swing_for(-0.06, 0.35, state, actions.new_base())
    with pytest.raises(ValueError, match="touchdown state"):
        actions.swing(3)


def test_the_gym_env_honours_the_caps_on_learnings_path():
    """The env's action a cap (continuous, within the grid's 0.19..0.31 m): 0.25 m at every
    step walks ``biped evaluate --policy raibert``'s episode 0 of evaluation seed 0, touchdown
    for touchdown; a random cap per step walks what ``ActionSet.swing`` makes of them."""
    pytest.importorskip("gymnasium")
    from biped.tasks.evaluate import episode_generator
    from biped.tasks.gym_env import FootPlacementEnv
    from tests.tasks.test_gym_action_bases import _Recorder, _Scripted
    from tests.tasks.test_gym_action_bases import _walk as _env_walk

    config = CAPPED.replace(reward="seed", terrain_knowledge="none")
    env = FootPlacementEnv(config)
    assert (env.action_space.low[0], env.action_space.high[0]) == (0.19, 0.31)
    task = WalkingTask(config)
    env.np_random = episode_generator(0, 0)
    env.reset()
    info = _env_walk(env, [0.25] * 100)
    raibert = _Recorder(baseline_policy("raibert", config))
    episode = task.run_episode(raibert, episode_generator(0, 0))
    assert env._controller.touchdowns == raibert.states[1:] and episode.steps > 10
    assert info["walk_s"] == evaluate(config, "raibert", episodes=1, seed=0,
                                      batch=1)["walk_s_per_episode"][0]  # fmt: skip
    indices = np.random.default_rng(2).integers(0, task.actions.n_actions, size=100)
    env.reset(seed=1)
    info = _env_walk(env, [task.actions.value_m(i) for i in indices])
    script = _Scripted(task.actions, indices)
    episode = task.run_episode(script, np.random.default_rng(1))
    assert env._controller.touchdowns == script.states[1:]
    assert (info["walk_s"], info["steps"]) == (episode.walk_s, episode.steps)


def test_the_capped_study_is_residual_slopes_with_the_caps_alone():
    from biped.experiments.protocols import protocol_variants
    from biped.experiments.report import SLOPE_STUDIES, TITLES

    study = dict(protocol_variants("capped-slopes"))
    capped = study["Raibert with a learned reach cap, speed reward, 5 validation courses, 4 needed"]
    ((_, residual),) = protocol_variants("residual-slopes")
    assert capped == residual.replace(action_base="raibert-capped", end_range_m=(0.19, 0.31, 0.02))
    # Session s26, learning longer: N trials in a row that walk 100 s before the same validation.
    for n in (3, 5, 10):
        label = f"Raibert with a learned reach cap, speed reward, {n} in a row, 4 of 5"
        assert study[label] == capped.replace(success_trials=n)
    # Session s27: the same with uniformly random actions on 5 % of steps.
    label = "Raibert with a learned reach cap, speed reward, 10 in a row, 4 of 5, epsilon 0.05"
    assert study[label] == capped.replace(success_trials=10, epsilon=0.05)
    # Session s27: the same with credit over more steps.
    label = "Raibert with a learned reach cap, speed reward, 10 in a row, 4 of 5, trace decay 0.9"
    assert capped.trace_decay == 0.5
    assert study[label] == capped.replace(success_trials=10, trace_decay=0.9)
    # Session s28: that credit with the validation after 5 in a row.
    label = "Raibert with a learned reach cap, speed reward, 5 in a row, 4 of 5, trace decay 0.9"
    assert study[label] == capped.replace(success_trials=5, trace_decay=0.9)
    # Session s28: and with 8 of 10 validation courses.
    label = "Raibert with a learned reach cap, speed reward, 5 in a row, 8 of 10, trace decay 0.9"
    assert (capped.validation_courses, capped.validation_min_success) == (5, 0.8)
    assert study[label] == capped.replace(success_trials=5, trace_decay=0.9, validation_courses=10)
    assert len(study) == 8
    caps = action_set(capped).end_positions_m
    assert caps[3] == 0.25 and caps[2] == 0.23
    assert "capped-slopes" in SLOPE_STUDIES and "capped-slopes" in TITLES


def test_the_report_names_a_capped_variants_own_slope_the_caps():
    from biped.experiments.report import _correction_slopes, _slope_met

    capped = {"config": CAPPED.to_dict(), "greedy_correction_slope_s": [0.03, -0.01]}
    clipped = {**capped, "config": {**CAPPED.to_dict(), "action_base": "raibert-clipped"}}
    what, slopes = _correction_slopes([0, 1], capped)
    assert "clipped to the greedy cap" in what and slopes.startswith("; the cap alone: 1 of 2")
    assert _slope_met(True, capped) == "yes by Raibert's term; the cap alone: no"
    assert _slope_met(True, clipped) == "yes by Raibert's term; the correction alone: no"
    assert _correction_slopes([0, 1], clipped)[1].startswith("; the correction alone")
