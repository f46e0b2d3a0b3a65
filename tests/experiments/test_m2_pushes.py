"""M2's lateral push searches and constant dropping, written beside a variant's runs."""

import pytest

from biped.experiments.files import read_json
from biped.experiments.m2_pushes import m2_pushes, placements_chosen
from biped.experiments.run import run_learning
from biped.tasks.twrl_config import task_defaults


@pytest.fixture(scope="module")
def one_run(tmp_path_factory):
    root = tmp_path_factory.mktemp("m2-variant")
    config = task_defaults("m2").replace(max_trials=1, success_walk_s=2.0)
    run_learning(config, 0, root / "seed-000")
    return root


def test_a_push_too_large_for_every_policy_is_survived_by_none(one_run):
    """40 N s sideways (1.6 m/s to M2) fells the agent and the baseline at the first trial of
    each direction: nothing is survived either way."""
    out = m2_pushes([one_run / "seed-000"], ("m2-reference",), start_ns=40.0)
    [agent] = out["agents"]
    assert agent.pop("run_dir") == str(one_run / "seed-000")
    choices = agent.pop("choices")  # (end ahead, end outward) of every touchdown decision
    assert agent.pop("placements_chosen") == len({tuple(c) for c in choices}) >= 1
    assert all(-0.04 - 1e-9 <= x <= 0.2 + 1e-9 and 0.04 - 1e-9 <= y <= 0.16 + 1e-9
               for x, y in choices)  # fmt: skip
    for result in (agent, out["baselines"]["m2-reference"]):
        assert result == {"left_ns": None, "right_ns": None, "largest_lateral_push_ns": None}
    assert out["start_ns"] == 40.0 and out["config"]["robot"] == "m2"
    with pytest.raises(ValueError, match="run directories or a config"):
        m2_pushes([], ("m2-reference",))


def test_placements_chosen_counts_the_learned_planes_only():
    choices = [[0.05, 0.08], [0.05, 0.1], [0.08, 0.1]]
    assert placements_chosen(choices, "both") == placements_chosen(choices, "joint") == 3
    assert placements_chosen(choices, "sagittal") == 2  # the lateral rule's part not counted
    assert placements_chosen(choices, "frontal") == 2
    assert placements_chosen([[0.05, 0.08]] * 4, "both") == 1  # a constant


def test_constant_dropping_runs_the_seeds_of_the_variants_runs(one_run):
    from biped.experiments.m2_dropping import main

    assert main([str(one_run)]) == 0
    out = read_json(one_run / "constant-dropping.json")
    [run] = out["runs"]
    assert run["seed"] == 0 and run["n_constants"] == 63
    assert out["config"]["success_walk_s"] == 2.0 and out["config"]["max_trials"] == 1
    # One trial allowed: it succeeded at trial 1 or failed.
    assert run["trials_to_success"] in (1, None) and len(run["walk_s_per_trial"]) == 1
    assert out["statistics"]["runs"] == 1
    assert out["statistics"]["successes"] == (run["trials_to_success"] == 1)


def test_the_push_command_refuses_both_baseline_options(one_run, capsys):
    from biped.experiments.m2_pushes import main

    with pytest.raises(SystemExit):  # a usage error, as m2_evaluation's (one parsing for both)
        main([str(one_run), "--baselines", "raibert", "--no-baselines"])
    assert "--baselines and --no-baselines exclude each other" in capsys.readouterr().err


@pytest.mark.parametrize("command", ["m2_pushes", "m2_dropping"])
def test_a_directory_without_runs_is_a_usage_error(tmp_path, capsys, command):
    import importlib

    main = importlib.import_module(f"biped.experiments.{command}").main
    with pytest.raises(SystemExit):
        main([str(tmp_path)])
    assert f"no seed-NNN/checkpoint.npz under {tmp_path}" in capsys.readouterr().err
