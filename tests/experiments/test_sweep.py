"""Sweeps: the spec file, tasks that resume, retries, and the serial path the protocols take."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from biped import cli
from biped.experiments.executors import TaskCounts, run_tasks
from biped.experiments.files import read_json, write_json
from biped.experiments.run import run_learning
from biped.experiments.sweep import SweepProgress, SweepTask, run_sweep, run_sweep_task
from biped.experiments.sweep_spec import protocol_spec, read_sweep_spec, spec_from_mapping

from .sweep_helpers import SHORT, run_files, without_wall_times


def _spec_file(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "gains.toml"
    path.write_text(text)
    return path


def test_a_grid_is_every_combination_in_the_files_order_over_the_base(tmp_path):
    (tmp_path / "base.toml").write_text("max_trials = 7\nseed = 3\n")
    spec = read_sweep_spec(
        _spec_file(
            tmp_path,
            'base = "base.toml"\nseeds = [2, 5]\nepisodes = 0\n'
            "[grid]\nankle_gain_nms_per_m = [20.0, 40.0]\nfixed_end_m = [-0.1, 0.1]\n",
        )
    )
    assert spec.name == "gains" and spec.seeds == (2, 5) and spec.episodes is None
    labels = [label for label, _, _ in spec.variants]
    assert labels == [
        "ankle_gain_nms_per_m=20.0, fixed_end_m=-0.1",
        "ankle_gain_nms_per_m=20.0, fixed_end_m=0.1",
        "ankle_gain_nms_per_m=40.0, fixed_end_m=-0.1",
        "ankle_gain_nms_per_m=40.0, fixed_end_m=0.1",
    ]
    folders = [folder for _, folder, _ in spec.variants]
    assert len(set(folders)) == 4  # -0.1 and 0.1 kept apart
    configs = [c for _, _, c in spec.variants]
    assert all(c.max_trials == 7 for c in configs)
    assert [(c.ankle_gain_nms_per_m, c.fixed_end_m) for c in configs] == [
        (20.0, -0.1), (20.0, 0.1), (40.0, -0.1), (40.0, 0.1),
    ]  # fmt: skip


def test_a_protocol_sweep_has_the_protocols_variants_and_directory():
    spec = spec_from_mapping({"protocol": "ankle", "seeds": 3, "base": {"max_trials": 9}})
    assert spec.name == "ankle" and spec.seeds == (0, 1, 2) and spec.episodes == 20
    assert [(label, folder) for label, folder, _ in spec.variants] == [
        ("ankle control", "ankle-control"),
        ("no ankle control", "no-ankle-control"),
    ]
    assert [c.ankle_control for _, _, c in spec.variants] == [True, False]
    assert all(c.max_trials == 9 for _, _, c in spec.variants)


@pytest.mark.parametrize(
    ("data", "names"),
    [
        ({"protocol": "ankle", "seed": 1}, "'seed'"),
        ({"grid": {"alpha": [0.5]}, "protocol": "ankle"}, "exactly one of 'protocol'"),
        ({}, "exactly one of 'protocol'"),
        ({"protocol": "stairs"}, "protocol must be one of ankle"),
        ({"grid": {"alphas": [0.5]}}, "grid.alphas is not a config key"),
        ({"grid": {"alpha": 0.5}}, "grid.alpha must be a non-empty list"),
        ({"grid": {"approximator": ["cmac", "tree"]}}, "approximator"),
        ({"grid": {"alpha": [0.5]}, "seeds": 0}, "seeds"),
        ({"grid": {"alpha": [0.5]}, "seeds": [1, 1]}, "seeds must be distinct"),
        ({"grid": {"alpha": [0.5]}, "seeds": [-1]}, "every seed"),
        ({"grid": {"alpha": [0.5]}, "episodes": -2}, "episodes"),
        ({"grid": {"alpha": [0.5]}, "name": "My Sweep"}, "name must be a directory name"),
        ({"grid": {"alpha": [0.5]}, "base": {"seed": 2}}, "base.seed"),
        ({"grid": {"alpha": [0.5]}, "base": {"max_trial": 2}}, "'max_trial'"),
    ],
)
def test_a_bad_sweep_file_is_refused_naming_the_key(data, names):
    with pytest.raises(ValueError, match="sweep.toml") as info:
        spec_from_mapping(data, source="sweep.toml")
    assert names in str(info.value)


def test_a_missing_or_broken_sweep_file_is_refused(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        read_sweep_spec(tmp_path / "none.toml")
    with pytest.raises(ValueError, match="not valid TOML"):
        read_sweep_spec(_spec_file(tmp_path, "grid = [\n"))
    with pytest.raises(ValueError, match="base: config file .* does not exist"):
        read_sweep_spec(_spec_file(tmp_path, 'base = "nowhere.toml"\n[grid]\nalpha = [0.5]\n'))


def test_the_serial_sweep_writes_the_protocols_summaries_and_resumes_without_redoing(
    tmp_path, ankle_reference
):
    """The sweep's tasks against run_protocol, the path the results page was made by."""
    reference, reference_root = ankle_reference
    spec = protocol_spec("ankle", [0, 1], episodes=2, base=SHORT)
    out = tmp_path / "sweep"
    # An interrupted sweep: one run cut short after 2 trials, one finished (marked, to see that
    # it is skipped, not run again), the others not started.
    cut = out / "ankle" / "ankle-control" / "seed-000"  # 3 trials in all
    assert run_learning(SHORT.replace(ankle_control=True), 0, cut, stop_after_trials=2)[
        "interrupted"
    ]
    done = out / "ankle" / "no-ankle-control" / "seed-000"
    finished = run_learning(SHORT.replace(ankle_control=False), 0, done)
    write_json(done / "summary.json", {**finished, "marker": "finished before"})
    outcome = run_sweep([spec], out, workers=1)
    assert not outcome.errors and outcome.counts.done == outcome.counts.total
    assert without_wall_times(read_json(out / "ankle" / "summary.json")) == without_wall_times(
        reference
    )
    files = run_files(out)
    assert files["ankle/no-ankle-control/seed-000"][0].pop("marker") == "finished before"
    assert files == run_files(reference_root)
    # Run again, it computes nothing: every run is finished and every evaluation cached.
    task = SweepTask(
        "learn",
        SHORT.replace(ankle_control=False).to_dict(),
        0,
        str(done),
        episodes=2,
        cache=str(out / "evaluations"),
    )
    assert run_sweep_task(task)["computed"] is False
    cached = sorted(p.name for p in (out / "evaluations").iterdir())
    assert run_sweep([spec], out, workers=1).summaries == outcome.summaries
    assert sorted(p.name for p in (out / "evaluations").iterdir()) == cached


def test_a_finished_run_of_another_config_is_not_taken_for_this_one(tmp_path):
    run = tmp_path / "run"
    run_learning(SHORT.replace(max_trials=1), 0, run)
    task = SweepTask("learn", SHORT.to_dict(), 0, str(run))
    with pytest.raises(ValueError, match="another config or seed"):
        run_sweep_task(task)


def _dies_the_first_time(marker: str) -> str:
    """A task whose process dies (as a killed worker) on its first attempt."""
    path = Path(marker)
    if not path.exists():
        path.write_text("died once")
        os._exit(1)
    return path.name


def _always_raises(marker: str) -> str:
    with Path(marker).open("a") as f:
        f.write("x")
    raise RuntimeError("this task always fails")


def _refuses_its_input(marker: str) -> str:
    with Path(marker).open("a") as f:
        f.write("x")
    raise ValueError("unknown config key 'gama'")


def test_the_process_pool_reruns_the_tasks_of_a_worker_that_died(tmp_path):
    tasks = [(f"t{i}", str(tmp_path / f"m{i}")) for i in range(3)]
    seen = []
    outcome = run_tasks(
        _dies_the_first_time, tasks, workers=2, backend="pool",
        on_progress=lambda counts, key, result: seen.append(key),
    )  # fmt: skip
    assert outcome.results == {f"t{i}": f"m{i}" for i in range(3)} and not outcome.errors
    assert {"t0", "t1", "t2"} <= set(seen)


@pytest.mark.parametrize("backend", ["serial", "pool"])
def test_a_task_that_keeps_failing_is_tried_retries_plus_one_times_then_reported(tmp_path, backend):
    marker = tmp_path / "attempts"
    outcome = run_tasks(
        _always_raises, [("bad", str(marker))], workers=2, retries=2, backend=backend
    )
    assert outcome.results == {} and "always fails" in outcome.errors["bad"]
    assert marker.read_text() == "xxx"


@pytest.mark.parametrize("backend", ["serial", "pool"])
def test_a_task_whose_input_is_refused_is_reported_after_one_attempt(tmp_path, backend):
    marker = tmp_path / "attempts"
    outcome = run_tasks(
        _refuses_its_input, [("bad", str(marker))], workers=2, retries=2, backend=backend
    )
    assert outcome.errors == {"bad": "ValueError: unknown config key 'gama'"}
    assert marker.read_text() == "x"


def test_the_progress_line_counts_tasks_and_estimates_the_time_left():
    progress = SweepProgress(quiet=True)
    counts = TaskCounts(total=10, done=3, running=2, failed=1, retried=1)
    assert progress.line(counts).startswith(
        "sweep: 3/10 tasks done, 2 running, 1 failed (1 retried); "
    )
    assert progress.line(counts).endswith("time left unknown yet")
    progress(counts, "a", {"computed": True})
    assert "left" in progress.line(counts) and "about" in progress.line(counts)
    assert progress.line(TaskCounts(total=2, done=2)).endswith("none left")


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["sweep"], "give a SPEC.toml sweep file or --protocol NAME"),
        (["sweep", "x.toml", "--protocol", "ankle"], "not both or neither"),
        (["sweep", "--protocol", "stairs"], "protocol must be one of ankle"),
        (["sweep", "--protocol", "ankle", "--seeds", "0"], "--seeds must be between 1"),
        (["sweep", "--protocol", "ankle", "--workers", "2", "--scheduler", "tcp://h:1"], "goes"),
        (["sweep", "--protocol", "ankle", "--workers", "0"], "--workers must be"),
        (["report", "no-such-dir"], "not a directory of runs"),
    ],
)
def test_the_sweep_command_refuses_bad_input_in_one_line(argv, message, capsys, tmp_path):
    with pytest.raises(SystemExit) as info:
        cli.main([*argv, "--out", str(tmp_path)] if argv[0] == "sweep" else argv)
    err = capsys.readouterr().err
    assert info.value.code == 2 and message in err and "Traceback" not in err


def test_the_sweep_command_runs_a_grid_file_and_the_report_reads_a_protocol(tmp_path, capsys):
    spec = _spec_file(
        tmp_path,
        'name = "ankle"\nseeds = 2\nepisodes = 0\n[base]\nsuccess_walk_s = 2.0\nmax_trials = 3\n'
        "[grid]\nankle_control = [false]\n",
    )
    out = tmp_path / "runs"
    assert cli.main(["sweep", str(spec), "--workers", "1", "--out", str(out), "--quiet"]) == 0
    summary = read_json(out / "ankle" / "summary.json")
    assert [v["label"] for v in summary["variants"]] == ["ankle_control=false"]
    assert summary["variants"][0]["statistics"]["runs"] == 2
    for seed in (0, 1):
        run = out / "ankle" / summary["variants"][0]["dir"] / f"seed-{seed:03d}"
        assert read_json(run / "summary.json")["seed"] == seed
    assert "ankle / ankle_control=false: " in capsys.readouterr().out
    assert cli.main(["report", str(out), "--docs", str(tmp_path / "docs")]) == 0
    page = (tmp_path / "docs" / "results.md").read_text()
    assert "| ankle_control=false | 2 |" in page and "biped sweep --protocol" in page


def test_the_example_sweep_files_read():
    examples = sorted((Path(__file__).parents[2] / "examples" / "sweeps").glob("*.toml"))
    assert len(examples) >= 2
    specs = {path.stem: read_sweep_spec(path) for path in examples}
    gains = specs["ankle_gain"]
    assert gains.name == "ankle-gain" and len(gains.variants) == 6 and len(gains.seeds) == 10
    assert {c.cmac_tilings for _, _, c in gains.variants} == {4, 8}
    assert all(c.ankle_control and c.approximator == "cmac" for _, _, c in gains.variants)
    start = specs["random_start"]
    assert start.name == "random-start" and len(start.seeds) == 30
    assert [c.max_trials for _, _, c in start.variants] == [150]
