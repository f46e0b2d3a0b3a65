"""The baselines beside every learner: constants, constant dropping, Raibert, capture point."""

from __future__ import annotations

import math

import numpy as np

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
