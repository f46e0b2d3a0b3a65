"""The baselines beside every learner: constants, constant dropping, Raibert, capture point."""

from __future__ import annotations

import math

import numpy as np
import pytest

from biped.experiments.baselines import constant_dropping
from biped.experiments.files import read_json
from biped.experiments.protocols import run_protocol
from biped.tasks.twrl_config import TWRLConfig

#: Fixed start without the ankle control, 2 s to succeed: some constants walk, most do not.
SHORT = TWRLConfig(ankle_control=False, success_walk_s=2.0, max_trials=11)


def test_constant_dropping_tries_the_seeds_order_and_stops_at_the_first_that_walks():
    run = constant_dropping(SHORT, 4)
    assert run["order"] == np.random.default_rng(4).permutation(11).tolist()
    assert run["success"] and run["walk_s_per_trial"][-1] == 2.0
    assert all(w < 2.0 for w in run["walk_s_per_trial"][:-1])
    assert run["final_action"] == run["order"][run["trials_to_success"] - 1]


def test_constant_dropping_with_three_in_a_row_keeps_a_constant_until_it_fails():
    """With ``success_trials`` 3 a constant is held, trial after trial, until it fails or has
    walked three in a row; with 1 it is the seed's rule, the same run as before."""
    one = constant_dropping(SHORT, 4)
    three = constant_dropping(SHORT.replace(success_trials=3), 4)
    assert three["order"] == one["order"]
    # From the fixed start every trial of one constant is the same walk: the first constant
    # that walks walks three in a row, after the same failures.
    walks = one["walk_s_per_trial"]
    assert three["walk_s_per_trial"] == walks + [2.0, 2.0]
    assert three["final_action"] == one["final_action"]
    assert three["trials_to_success"] == one["trials_to_success"] + 2


def test_a_protocol_summary_holds_held_out_agents_and_baselines_that_agree(tmp_path):
    summary = run_protocol("ankle", tmp_path, [0, 1], max_workers=1, base=SHORT, episodes=2)
    variant = summary["variants"][1]  # no ankle control
    assert variant["label"] == "no ankle control"
    held, base = variant["held_out"], variant["baselines"]
    assert len(held["success_rate"]) == 2 and held["distinct_episodes"] == 1  # the fixed start
    walking = {c["action"] for c in base["constants"] if c["success_rate"] == 1.0}
    assert base["constants_walking_every_episode"] == len(walking) >= 1
    assert base["best_constant"]["success_rate"] == 1.0
    # From the fixed start, constant dropping's trial with a constant is that constant's
    # held-out episode: it stops at the first constant of its order that the sweep says walks.
    for seed, trials in zip([0, 1], base["constant_dropping"]["trials_to_success"], strict=True):
        order = np.random.default_rng(seed).permutation(11).tolist()
        assert trials == 1 + next(i for i, a in enumerate(order) if a in walking)
    stats = base["constant_dropping"]["statistics"]
    assert stats["successes"] == 2 and not math.isinf(stats["trials_max"])
    assert set(base["raibert"]) >= {"success_rate", "mean_walk_s", "failures"}
    assert read_json(tmp_path / "ankle" / "summary.json") == summary
    # The evaluations are cached: a second protocol over the same variant reuses them.
    cached = len(list((tmp_path / "evaluations").iterdir()))
    again = run_protocol("ankle", tmp_path, [0, 1], max_workers=1, base=SHORT, episodes=2)
    assert len(list((tmp_path / "evaluations").iterdir())) == cached
    for before, after in zip(summary["variants"], again["variants"], strict=True):
        assert (before["held_out"], before["baselines"]) == (after["held_out"], after["baselines"])


def test_m2s_constant_dropping_holds_constants_in_both_planes_as_the_baselines_do():
    """M2's constants are the 9 x 7 pairs (sagittal end, lateral end); with no pushes every
    trial from the fixed start is that pair's held-out episode (``constant:END_M:OUT_M``)."""
    from biped.tasks.evaluate import evaluate
    from biped.tasks.twrl import action_set, frontal_action_set
    from biped.tasks.twrl_config import task_defaults

    config = task_defaults("m2").replace(
        success_walk_s=3.0, max_trials=10, lateral_pushes_max_ns=0.0
    )
    run = constant_dropping(config, 1)
    ends = [s.end_ahead_of_hip_m for s in map(action_set(config).swing, range(9))]
    outs = frontal_action_set(config).outward_m
    assert run["n_constants"] == len(ends) * len(outs) == 63
    assert run["order"] == np.random.default_rng(1).permutation(63).tolist()
    assert run["success"] and run["walk_s_per_trial"][-1] == 3.0
    tried = run["order"][: run["trials"]]
    for action, walk_s in zip(tried, run["walk_s_per_trial"], strict=True):
        i_end, i_out = divmod(action, len(outs))
        held = evaluate(config, f"constant:{ends[i_end]}:{outs[i_out]}", episodes=1)
        assert held["walk_s_per_episode"] == [walk_s]
    i_end, i_out = divmod(run["final_action"], len(outs))
    assert run["final_constant"] == {"end_ahead_of_hip_m": ends[i_end], "outward_m": outs[i_out]}
    assert run["trials_to_success"] >= 2  # seed 1's first constant falls: something dropped


def test_a_batched_evaluation_is_its_own_cache_entry_and_walks_the_same_fixed_start():
    """``batch`` > 1 keys its evaluations apart (the batch simulator's round-off may change a
    walk) and leaves the keys of batch 1 as they were; from the fixed start, 2 s, the batched
    held-out walks are the unbatched ones."""
    from biped.experiments.baselines import _cache_dict, _key, baseline_job, run_job

    config = SHORT.replace(random_start=True)
    one = baseline_job(config, "raibert", 3, 0, None)
    batched = baseline_job(config, "raibert", 3, 0, None, batch=3)
    assert one[2] == _key("evaluate", _cache_dict(config, learning=False), "raibert", 3, 0)
    assert batched[2] != one[2] and batched[-1] == 3 and len(batched) == len(one) + 1
    a, b = run_job(one), run_job(batched)
    assert a["successes"] == b["successes"] and a["distinct_episodes"] == 3
    np.testing.assert_allclose(a["walk_s_per_episode"], b["walk_s_per_episode"], atol=1e-9)


def test_m2s_constant_dropping_with_bases_holds_corrections_of_the_rules():
    """M2's actions as corrections of the rules: the constants are the 9 x 7 pairs of
    corrections, held as learning holds them; with no pushes every trial is the gym env's walk
    holding the same corrections at every step, and the zero pair walks the ``m2-reference``
    preset to the bit (as ends, the pair 0 m ahead, 0 m outward would cross the feet)."""
    pytest.importorskip("gymnasium")
    from biped.control.presets import placement_policy_3d
    from biped.experiments.baselines import _constants
    from biped.tasks.gym_env import FootPlacementEnv
    from biped.tasks.twrl import WalkingTask, action_set, frontal_action_set
    from biped.tasks.twrl_config import task_defaults

    config = task_defaults("m2").replace(
        success_walk_s=3.0, max_trials=4, lateral_pushes_max_ns=0.0, action_base="raibert",
        lateral_action_base="m2-reference",
    )  # fmt: skip
    run = constant_dropping(config, 1)
    xs, ys = action_set(config).end_positions_m, frontal_action_set(config).outward_m
    assert run["n_constants"] == len(xs) * len(ys) == 63
    env = FootPlacementEnv(config)
    for action, walk_s in zip(run["order"], run["walk_s_per_trial"], strict=False):
        i, j = divmod(action, len(ys))
        env.reset(seed=0)
        terminated = truncated = False
        while not (terminated or truncated):
            *_, terminated, truncated, info = env.step(np.array([xs[i], ys[j]]))
        assert info["walk_s"] == walk_s
    if run["final_constant"] is not None:
        i, j = divmod(run["final_action"], len(ys))
        assert run["final_constant"] == {"correction_ahead_m": xs[i], "correction_outward_m": ys[j]}
    task = WalkingTask(config)
    zero = _constants(task)[xs.index(0.0) * len(ys) + ys.index(0.0)][0]
    task.run_episode(zero, np.random.default_rng(0))
    q_zero = task.sim.sensors.q.copy()
    task.run_episode(placement_policy_3d("m2-reference"), np.random.default_rng(0))
    assert np.array_equal(q_zero, task.sim.sensors.q)
