"""The speed-command bar's measurement: agents and baselines walking at each command held."""

from __future__ import annotations

import pytest

from biped.experiments.checkpoint import load_checkpoint
from biped.experiments.run import run_learning
from biped.experiments.speed_tracking import TOLERANCE_MPS, speed_tracking
from biped.experiments.state_use import partial_placement_slope
from biped.tasks.twrl import action_set
from biped.tasks.twrl_config import TWRLConfig

#: Speed commands from 0.3..0.9 m/s, 10 s to succeed: a run that learns in a few trials.
SHORT = TWRLConfig(speed_command_mps=(0.3, 0.9), reward="speed", success_walk_s=10.0)


def test_each_agent_and_baseline_walks_at_each_command_and_raibert_follows_it(tmp_path):
    run = tmp_path / "seed-000"
    summary = run_learning(SHORT.replace(max_trials=30), 0, run)
    result = speed_tracking(SHORT, [run], commands_mps=(0.3, 0.9))
    assert result["commands_mps"] == [0.3, 0.9] and result["tolerance_mps"] == TOLERANCE_MPS
    slow, fast = result["by_command"]["0.3"], result["by_command"]["0.9"]
    for command, row in result["by_command"].items():
        (agent,) = row["agents"]
        assert row["median_speed_mps"] == agent["mean_speed_mps"]
        close = abs(agent["mean_speed_mps"] - float(command)) <= TOLERANCE_MPS
        assert row["within"] == int(close and agent["success_rate"] == 1.0)
    # The ankle control tracks the set point it is given: faster at 0.9 than at 0.3 m/s.
    assert fast["raibert"]["mean_speed_mps"] > slow["raibert"]["mean_speed_mps"] + 0.1
    assert summary["trials"] >= 1
    # The command is in the state: the run records the partial slope at a fixed command too.
    progress = load_checkpoint(run / "checkpoint.npz").progress
    partial = partial_placement_slope(progress.learner.values, action_set(SHORT),
                                      progress.visited_states())  # fmt: skip
    assert summary["greedy_partial_slope_s"] == partial.slope_s
    assert summary["greedy_slope_s"] is not None
    # The agents alone: the same walk, no baselines.
    alone = speed_tracking(SHORT, [run], commands_mps=(0.3,), baselines=False)["by_command"]
    assert alone["0.3"]["agents"] == slow["agents"] and "raibert" not in alone["0.3"]
    with pytest.raises(ValueError, match="speed_command_mps"):
        speed_tracking(SHORT, [run], commands_mps=(1.5,))


def test_the_constants_of_the_action_set_walk_beside_the_agents(tmp_path):
    """Every action held every step is a baseline too; a constant that walks further ahead of
    the hip walks slower (the ankle control tracks the same set point from each)."""
    run = tmp_path / "seed-000"
    run_learning(SHORT.replace(max_trials=30), 0, run)
    row = speed_tracking(SHORT, [run], commands_mps=(0.6,))["by_command"]["0.6"]
    ends = [c["end_m"] for c in row["constants"]]
    assert ends == pytest.approx([-0.05 + 0.04 * i for i in range(11)])
    walked = [c for c in row["constants"] if c["success_rate"] == 1.0]
    assert len(walked) >= 2
    speeds = [c["mean_speed_mps"] for c in walked]
    assert speeds == sorted(speeds, reverse=True)
