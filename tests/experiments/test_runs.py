"""Learning runs on disk: one seed reproduces a run, a resumed run ends as an uninterrupted one,
the worker count changes nothing, and the quick variant of the seed's protocol does learn."""

import csv
import json

import numpy as np
import pytest

from biped.cli import main
from biped.experiments.checkpoint import load_checkpoint
from biped.experiments.learn_command import learned_controller, run_learn_command
from biped.experiments.run import run_learning
from biped.experiments.seeds import run_seeds
from biped.tasks.twrl_config import TWRLConfig
from biped.tasks.walking import walk

#: A short run: few trials, a 5 s criterion.
SHORT = TWRLConfig(success_walk_s=5.0, max_trials=6)


def _records(out):
    with open(out / "trials.csv") as file:
        return list(csv.DictReader(file))


def test_one_seed_reproduces_a_run_bit_for_bit(tmp_path):
    a = run_learning(SHORT, 7, tmp_path / "a")
    b = run_learning(SHORT, 7, tmp_path / "b")
    assert a["walk_s_per_trial"] == b["walk_s_per_trial"]
    assert _records(tmp_path / "a") == _records(tmp_path / "b")
    wa = load_checkpoint(tmp_path / "a" / "checkpoint.npz").progress.learner.approximator.weights
    wb = load_checkpoint(tmp_path / "b" / "checkpoint.npz").progress.learner.approximator.weights
    assert np.array_equal(wa, wb)
    c = run_learning(SHORT, 8)
    assert c["walk_s_per_trial"] != a["walk_s_per_trial"]


def test_a_resumed_run_ends_exactly_as_an_uninterrupted_one(tmp_path):
    config = SHORT.replace(random_start=True)
    whole = run_learning(config, 3, tmp_path / "whole")
    part = run_learning(config, 3, tmp_path / "resumed", stop_after_trials=2)
    assert part["interrupted"] and part["trials"] == 2
    assert not (tmp_path / "resumed" / "summary.json").exists()
    rest = run_learning(config, 3, tmp_path / "resumed")
    assert rest["walk_s_per_trial"] == whole["walk_s_per_trial"]
    assert _records(tmp_path / "resumed") == _records(tmp_path / "whole")
    one = load_checkpoint(tmp_path / "whole" / "checkpoint.npz")
    two = load_checkpoint(tmp_path / "resumed" / "checkpoint.npz")
    assert np.array_equal(
        one.progress.learner.approximator.weights, two.progress.learner.approximator.weights
    )
    assert one.progress.rng.bit_generator.state == two.progress.rng.bit_generator.state
    summary = json.loads((tmp_path / "resumed" / "summary.json").read_text())
    assert summary["walk_s_per_trial"] == whole["walk_s_per_trial"]
    config_file = json.loads((tmp_path / "resumed" / "config.json").read_text())
    assert TWRLConfig.from_dict(config_file["config"]) == config


def test_a_checkpoint_of_another_config_is_refused(tmp_path):
    run_learning(SHORT, 1, tmp_path, stop_after_trials=1)
    with pytest.raises(ValueError, match=r"a run of another config \(alpha differ"):
        run_learning(SHORT.replace(alpha=0.3), 1, tmp_path)
    with pytest.raises(ValueError, match=r"a run of another seed \(1\)"):
        run_learning(SHORT, 2, tmp_path)


def test_the_number_of_workers_changes_nothing(tmp_path):
    config = SHORT.replace(max_trials=3)
    serial = run_seeds(config, [0, 1, 2], tmp_path / "serial", max_workers=1)
    parallel = run_seeds(config, [0, 1, 2], tmp_path / "parallel", max_workers=2)
    assert [s["walk_s_per_trial"] for s in serial] == [s["walk_s_per_trial"] for s in parallel]
    assert (tmp_path / "parallel" / "seed-002" / "checkpoint.npz").exists()
    with pytest.raises(ValueError, match="max_workers"):
        run_seeds(config, [0], max_workers=0)


def test_learning_succeeds_from_zero_knowledge_and_the_agent_replays(tmp_path, spring_flamingo):
    """The seed's criterion, 100 s of walking without failure, from the fixed start, seed 0."""
    config = TWRLConfig(max_trials=30)
    summary = run_learning(config, 0, tmp_path)
    assert summary["success"], summary["walk_s_per_trial"]
    assert summary["walk_s_per_trial"][-1] == 100.0
    assert max(summary["walk_s_per_trial"][:-1]) < 100.0
    controller = learned_controller(spring_flamingo, tmp_path / "checkpoint.npz", 0.5)
    result = walk(spring_flamingo, controller, 20.0)
    assert not result.fell, result.fall_reason
    assert result.steps > 20


def test_learn_command_reports_and_refuses_bad_values(tmp_path, capsys):
    report = run_learn_command("spring-flamingo", max_trials=1, seed=2)
    assert set(report) >= {"success", "trials_to_success", "walk_s_per_trial", "sim_s", "wall_s"}
    assert len(report["walk_s_per_trial"]) == 1
    with pytest.raises(ValueError, match="seed"):
        run_learn_command("spring-flamingo", seed=-1)
    assert (
        main(["learn", "spring-flamingo", "--max-trials", "1", "--json", "--out", str(tmp_path)])
        == 0
    )
    printed = json.loads(capsys.readouterr().out)
    assert printed["trials"] == 1 and (tmp_path / "checkpoint.npz").exists()
    with pytest.raises(SystemExit) as exit_info:
        main(["learn", "spring-flamingo", "--max-trials", "0"])
    assert exit_info.value.code == 2
    assert "--max-trials must be at least 1, got 0" in capsys.readouterr().err


def test_learn_takes_the_trace_decay_from_the_command_line(tmp_path, capsys):
    argv = ["learn", "spring-flamingo", "--trace-decay", "0.7", "--max-trials", "2", "--quiet"]
    assert main([*argv, "--json", "--out", str(tmp_path)]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["config"]["trace_decay"] == 0.7
    saved = load_checkpoint(tmp_path / "checkpoint.npz")
    assert saved.progress.learner.config.trace_decay == 0.7
    assert saved.progress.learner.config.max_value == 0.0
    with pytest.raises(SystemExit) as exit_info:
        main(["learn", "spring-flamingo", "--trace-decay", "1.5"])
    assert exit_info.value.code == 2
    assert "trace_decay" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["learn", "--help"])
    assert "--trace-decay" in capsys.readouterr().out


def test_with_three_successes_in_a_row_learning_goes_on_past_the_first():
    """``success_trials`` 3: the run is the seed's up to its first success (one generator, the
    same draws), then learns on until three trials in a row walk; 1 stops at the first."""
    from biped.experiments.run import run_learning
    from biped.tasks.twrl_config import TWRLConfig

    short = TWRLConfig(
        ankle_control=False, terrain="random-slopes:0.1", success_walk_s=4.0, max_trials=40
    )
    # Seed 3 walks 4 s at its second trial, then fails on the next courses.
    first = run_learning(short, 3)
    three = run_learning(short.replace(success_trials=3), 3)
    assert first["success"] and three["success"]
    n = first["trials"]
    assert three["walk_s_per_trial"][:n] == first["walk_s_per_trial"]
    walked = "".join("o" if f == "" else "x" for f in three["failures"])
    assert walked.endswith("xooo") and "ooo" not in walked[:-1]
    assert walked.count("x") > walked[:n].count("x") + 3  # it failed, and learned, after
    assert three["trials_to_success"] == three["trials"] and three["q_updates"] > first["q_updates"]
