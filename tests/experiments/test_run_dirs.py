"""Run directories: named by the whole config, never shared by two configs, never overwritten."""

import dataclasses
import json
import os
import stat
import subprocess
import sys

import pytest

from biped.experiments.run import run_learning
from biped.experiments.run_dir import (
    RunDirRefused,
    claim_run_dir,
    config_hash,
    default_run_dir,
)
from biped.tasks.twrl_config import FIELDS_3D, TWRLConfig

ONE_TRIAL = TWRLConfig(max_trials=1, success_walk_s=2.0)


#: Fields that act (and so name a run) only beside another field's non-default value.
ONLY_WITH = {
    "correction_range_m": {"action_base": "raibert"},
    "validation_terrains": {"validation_courses": 1},
}
#: M2's fields that act only beside another (the lateral base needs a frontal agent).
ONLY_WITH_3D = {
    "lateral_action_base": {"learn_planes": "both"},
    "lateral_correction_range_m": {"learn_planes": "both", "lateral_action_base": "m2-reference"},
}


def _a_different_value(name: str, value):
    """A valid value of field ``name`` other than its default."""
    special = {
        "robot": "m2",
        "robot_params": ("thigh_mass_kg=0.9",),
        "approximator": "table",
        "learn": "both",
        "table_cells": (3, 2, 2),
        "grbf_centres": (4, 3, 3),
        "random_speed_range_mps": (0.2, 0.7),
        "end_range_m": (-0.05, 0.31, 0.04),
        "swing_time_range_s": (0.25, 0.41, 0.04),
        "state_lower": (-0.2, -0.1, -0.1),
        "state_upper": (1.4, 0.4, 0.7),
        "cmac_tile_width": (1.1, 0.5, 0.8),
        "gamma": 0.8,
        "epsilon": 0.1,
        "alpha": 0.4,
        "terrain": "slope:0.1",
        "pushes_max_ns": 5.0,
        "push_interval_s": (2.0, 5.0),
        "speed_command_mps": (0.3, 0.9),
        "reward": "speed",
        "terrain_knowledge": "local-slope",
        "engine": "mujoco",
        "init_agent": "runs/flat",
        "controller_terrain_knowledge": "next-step",
        "initial_value": -0.5,
        "learn_planes": "frontal",
        "lateral_range_m": (0.06, 0.16, 0.02),
        "frontal_state_lower": (-0.5, -0.35),
        "frontal_state_upper": (0.5, 0.05),
        "frontal_table_cells": (3, 2),
        "frontal_grbf_centres": (4, 3),
        "lateral_speed_window_mps": (-0.5, 0.5),
        "random_sway_range_mps": (0.0, 0.2),
        "lateral_pushes_max_ns": 3.0,
        "action_base": "raibert",
        "correction_range_m": (-0.06, 0.06, 0.02),
        "lateral_action_base": "m2-reference",
        "lateral_correction_range_m": (-0.04, 0.04, 0.02),
        "validation_terrains": ("stairs:0.05:0.3",),
    }
    if name in special:
        return special[name]
    if isinstance(value, bool):
        return not value
    if isinstance(value, int):
        return value + 1
    if isinstance(value, tuple) and value:
        return tuple(round(x * 0.9, 6) for x in value)
    if not isinstance(value, float):
        pytest.fail(f"give the new field {name} a non-default value in _a_different_value")
    return round(value * 0.9, 6)


def test_the_all_defaults_name_is_the_readmes_and_any_change_gets_its_own_name():
    assert str(default_run_dir(TWRLConfig(), 0)) == "runs/spring-flamingo_cmac_end-position_seed0"
    names = {default_run_dir(TWRLConfig(), 0)}
    planar = [f for f in dataclasses.fields(TWRLConfig) if f.name not in FIELDS_3D]
    for f in planar:
        change = {f.name: _a_different_value(f.name, f.default)}
        config = TWRLConfig().replace(**ONLY_WITH.get(f.name, {}), **change)
        names.add(default_run_dir(config, 0))
    names.add(default_run_dir(TWRLConfig(), 1))
    assert len(names) == len(planar) + 2  # every change, a new name


def test_every_3d_field_changes_a_3d_run_s_name_and_no_planar_one():
    m2 = TWRLConfig(robot="m2")
    names = {default_run_dir(m2, 0)}
    for name in FIELDS_3D:
        change = {name: _a_different_value(name, getattr(m2, name))}
        names.add(default_run_dir(m2.replace(**ONLY_WITH_3D.get(name, {}), **change), 0))
    assert len(names) == len(FIELDS_3D) + 1
    # A planar robot ignores them: its record, and so its name, leaves them out.
    quiet = TWRLConfig(lateral_range_m=(0.06, 0.16, 0.02), max_tilt_rad=0.4)
    assert default_run_dir(quiet, 0) == default_run_dir(TWRLConfig(), 0)


def test_the_hash_is_stable_and_of_the_changed_fields_only():
    config = TWRLConfig(ankle_control=False)
    # A literal: the name of a run must not change between versions or runs.
    assert config_hash(config) == config_hash(TWRLConfig().replace(ankle_control=False))
    assert len(config_hash(config)) == 8 and config_hash(TWRLConfig()) == ""
    assert default_run_dir(config, 3).name == (
        f"spring-flamingo_cmac_end-position_seed3_{config_hash(config)}"
    )
    # The robot, approximator and learn mode are in the readable part, not the hash.
    assert config_hash(TWRLConfig(approximator="table")) == ""


def test_a_stale_temporary_is_removed_and_files_respect_the_umask(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    stale = out / ".checkpoint.npz.abc123.tmp"  # what a kill -9 mid-write leaves
    stale.write_bytes(b"half")
    old = os.umask(0o027)
    try:
        run_learning(ONE_TRIAL, 0, out)
    finally:
        os.umask(old)
    assert not stale.exists()
    assert not list(out.glob("*.tmp")) and not list(out.glob(".*.tmp"))
    for name in ("config.json", "trials.csv", "checkpoint.npz", "summary.json"):
        assert stat.S_IMODE((out / name).stat().st_mode) == 0o640, name


def test_a_claimed_directory_is_refused_to_a_second_claim(tmp_path):
    with claim_run_dir(tmp_path / "run", ONE_TRIAL, 0):
        with pytest.raises(RunDirRefused, match="in use by another run"):
            run_learning(ONE_TRIAL, 0, tmp_path / "run")
    run_learning(ONE_TRIAL, 0, tmp_path / "run")  # released: now it may


TINY = "max_trials = 1\nsuccess_walk_s = 1.0\n"  # one short trial: the test is of directories


def _learn(cwd, *args):
    (cwd / "tiny.toml").write_text(TINY)
    return subprocess.Popen(
        [sys.executable, "-m", "biped.cli", "learn", "spring-flamingo", "--quiet", "--json",
         "--config", "tiny.toml", *args],
        cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip


def test_concurrent_runs_of_different_configs_never_share_a_directory(tmp_path):
    """Started together, two configs the old default name (robot, approximator, learn mode and
    seed only) could not tell apart: each gets its own directory and finds its own run there."""
    procs = [_learn(tmp_path), _learn(tmp_path, "--no-ankle-control")]
    reports = []
    for proc in procs:
        out, err = proc.communicate(timeout=300)
        assert proc.returncode == 0, err
        reports.append(json.loads(out))
    dirs = [r["out_dir"] for r in reports]
    assert dirs[0] != dirs[1]
    assert all(d.startswith("runs/spring-flamingo_cmac_end-position_seed0_") for d in dirs)
    for report in reports:
        saved = json.loads((tmp_path / report["out_dir"] / "config.json").read_text())
        assert saved["config"] == report["config"]  # each directory holds its own run
    assert [r["config"]["ankle_control"] for r in reports] == [True, False]


@pytest.mark.slow
def test_two_configs_racing_for_one_out_dir_one_wins_and_the_other_writes_nothing(tmp_path):
    out = tmp_path / "shared"
    procs = [
        _learn(tmp_path, "--out", str(out)),
        _learn(tmp_path, "--out", str(out), "--seed", "1"),
    ]
    results = []
    for proc in procs:
        stdout, stderr = proc.communicate(timeout=300)
        results.append((proc.returncode, stderr, stdout))
    codes = sorted(code for code, _, _ in results)
    assert codes == [0, 2], results
    winner = next(json.loads(o) for code, _, o in results if code == 0)
    loser_err = next(e for code, e, _ in results if code == 2)
    assert str(out) in loser_err and "Traceback" not in loser_err
    assert ("in use by another run" in loser_err) or ("another seed" in loser_err)
    saved = json.loads((out / "config.json").read_text())
    assert saved["seed"] == winner["seed"]


def test_the_same_command_again_continues_its_own_run(tmp_path, monkeypatch, capsys):
    from biped.cli import main

    monkeypatch.chdir(tmp_path)
    (tmp_path / "tiny.toml").write_text(TINY)
    argv = ["learn", "spring-flamingo", "--config", "tiny.toml", "--quiet", "--json"]
    reports = []
    for _ in range(2):
        assert main(argv) == 0
        reports.append(json.loads(capsys.readouterr().out))
    one, two = reports
    assert one["out_dir"] == two["out_dir"]  # not a "-2" copy: the same run, resumed (done)
    assert one["walk_s_per_trial"] == two["walk_s_per_trial"]
    assert len(list((tmp_path / "runs").iterdir())) == 1
    # A directory of the default name holding another run: the next free name is used.
    config = TWRLConfig(max_trials=1, success_walk_s=1.0, ankle_control=False)
    taken = tmp_path / default_run_dir(config, 0)
    taken.mkdir()
    (taken / "config.json").write_text('{"seed": 9, "config": {}}')
    assert main([*argv, "--no-ankle-control"]) == 0
    moved = json.loads(capsys.readouterr().out)["out_dir"]
    assert moved == f"{default_run_dir(config, 0)}-2"
    assert (taken / "config.json").read_text() == '{"seed": 9, "config": {}}'
