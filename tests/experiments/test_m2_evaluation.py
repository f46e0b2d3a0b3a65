"""M2's held-out table: its agents and the 3D baselines on the same episodes."""

import pytest

from biped.experiments.m2_evaluation import m2_held_out
from biped.experiments.run import run_learning
from biped.tasks.twrl_config import task_defaults


def test_m2_agents_and_baselines_walk_the_same_held_out_episodes(tmp_path):
    config = task_defaults("m2").replace(max_trials=1, success_walk_s=2.0)
    run_learning(config, 0, tmp_path / "seed-000")
    result = m2_held_out(
        [tmp_path / "seed-000"], {"success_walk_s": 1.5}, episodes=2,
        baselines=("raibert", "constant:0.35:0.04"),
    )  # fmt: skip
    assert result["config"]["success_walk_s"] == 1.5 and result["episodes"] == 2
    [agent] = result["agents"]
    assert 0.0 <= agent["success_rate"] <= 1.0 and agent["mean_roll_rms_rad"] > 0.0
    # Raibert's rule walks the first 1.5 s (no push yet); feet 0.35 m ahead and 0.04 m out fall
    # within about 1 s (docs/learning.md).
    assert result["baselines"]["raibert"]["success_rate"] == 1.0
    assert result["baselines"]["constant:0.35:0.04"]["success_rate"] == 0.0
    assert result["best_baseline"] == "raibert"
    alone = m2_held_out([tmp_path / "seed-000"], {"success_walk_s": 1.5}, 2, baselines=())
    assert alone["baselines"] == {} and alone["best_baseline"] is None
    assert alone["agents"] == result["agents"]  # the same episodes, walked again
    other = task_defaults("m2").replace(max_trials=1, success_walk_s=2.0, alpha=0.4)
    run_learning(other, 0, tmp_path / "seed-001")
    with pytest.raises(ValueError, match="one config"):
        m2_held_out([tmp_path / "seed-000", tmp_path / "seed-001"], episodes=1)


def test_the_command_walks_the_baselines_it_is_given(tmp_path, capsys):
    from biped.experiments.files import read_json
    from biped.experiments.m2_evaluation import main

    config = task_defaults("m2").replace(max_trials=1, success_walk_s=2.0)
    run_learning(config, 0, tmp_path / "seed-000")
    argv = [str(tmp_path), "--episodes", "1", "--success-s", "1.0", "--seed", "1000"]
    assert main([*argv, "--baselines", "raibert,constant:0.35:0.04"]) == 0
    held_out = read_json(tmp_path / "held-out.json")
    assert list(held_out["baselines"]) == ["raibert", "constant:0.35:0.04"]
    assert held_out["seed"] == 1000 and held_out["config"]["success_walk_s"] == 1.0
    assert held_out["batch"] == 1
    # In lockstep on the batch simulator: the same episodes, the same outcomes.
    assert main([*argv, "--episodes", "2", "--batch", "2", "--baselines", "raibert"]) == 0
    batched = read_json(tmp_path / "held-out.json")
    assert batched["batch"] == 2 and batched["baselines"]["raibert"]["success_rate"] == 1.0
    with pytest.raises(SystemExit):  # a usage error, as m2_pushes' (one parsing for both)
        main([*argv, "--baselines", "raibert", "--no-baselines"])
    assert "--baselines and --no-baselines exclude each other" in capsys.readouterr().err
