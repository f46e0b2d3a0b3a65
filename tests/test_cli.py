"""The biped command: its outputs and its errors, through main() as a user calls it."""

import json

import numpy as np
import pytest

from biped.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_info_json_reports_mass_and_sizes(capsys):
    code, out, _ = run(capsys, "info", "spring-flamingo", "--json")
    info = json.loads(out)
    assert code == 0
    assert info["total_mass_kg"] == pytest.approx(14.22, abs=0.01)
    assert (info["nq"], info["nv"]) == (9, 9)
    assert set(info["contact_points"]) == {"left_heel", "left_toe", "right_heel", "right_toe"}


def test_param_changes_the_robot(capsys):
    _, out, _ = run(capsys, "info", "spring-flamingo", "--json", "--param", "thigh_mass_kg=0.9")
    info = json.loads(out)
    assert info["total_mass_kg"] == pytest.approx(14.2248 + 2 * (0.9 - 0.4598), abs=1e-6)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["info", "m2", "--param", "thigh_mass_kg=-1"], "thigh_mass_kg must be in [0.001, 100] kg"),
        (["info", "m2", "--param", "wing_span_m=1"], "no parameter 'wing_span_m'"),
        (["info", "m2", "--param", "thigh_mass_kg=heavy"], "is not a number"),
        (["info", "m2", "--param", "thigh_mass_kg"], "NAME=VALUE"),
        (["simulate", "m2", "--duration", "-1"], "--duration"),
    ],
)
def test_bad_values_give_one_clear_line(capsys, argv, message):
    with pytest.raises(SystemExit) as info:
        main(argv)
    err = capsys.readouterr().err
    assert info.value.code == 2
    assert message in err
    assert "Traceback" not in err


def test_unknown_robot_is_refused(capsys):
    with pytest.raises(SystemExit) as info:
        main(["info", "atlas"])
    assert info.value.code == 2
    assert "invalid choice: 'atlas'" in capsys.readouterr().err


@pytest.mark.parametrize("fmt", ["urdf", "mjcf"])
def test_export_writes_a_loadable_file(capsys, tmp_path, fmt):
    import pinocchio as pin

    path = tmp_path / f"robot.{fmt}"
    code, out, _ = run(capsys, "export", "spring-flamingo", "--format", fmt, "--output", str(path))
    assert code == 0 and path.exists()
    model = (
        pin.buildModelFromUrdf(str(path)) if fmt == "urdf" else pin.buildModelFromMJCF(str(path))
    )
    assert model.nv == 9
    assert sum(i.mass for i in model.inertias) == pytest.approx(14.2248, abs=1e-9)


def test_simulate_stands_then_collapses(capsys):
    code, out, _ = run(capsys, "simulate", "spring-flamingo", "--json")
    report = json.loads(out)
    assert code == 0
    assert report["sim_s"] == pytest.approx(2.0)
    # Standing under the posture hold: within a few mm of the straight-leg height...
    assert report["hip_height_end_of_hold_m"] == pytest.approx(0.88, abs=0.005)
    # ...and limp afterwards it falls.
    assert report["hip_height_end_m"] < 0.6


def test_walk_reports_a_walk(capsys):
    code, out, _ = run(
        capsys, "walk", "spring-flamingo", "--controller", "raibert", "--speed", "0.5",
        "--duration", "4", "--json",
    )  # fmt: skip
    report = json.loads(out)
    assert code == 0
    assert not report["fell"] and report["walked_s"] == pytest.approx(4.0)
    assert report["steps"] >= 4 and report["mean_speed_mps"] > 0.2


def test_walk_with_terrain_knowledge_reports_it(capsys):
    code, out, _ = run(
        capsys, "walk", "spring-flamingo", "--controller", "raibert", "--terrain", "slope:0.1",
        "--controller-terrain-knowledge", "local-slope", "--duration", "3", "--json",
    )  # fmt: skip
    report = json.loads(out)
    assert code == 0 and report["controller_terrain_knowledge"] == "local-slope"
    assert not report["fell"] and report["distance_m"] > 1.0  # onto the slope, from x = 1 m


def test_walk_m2_with_terrain_knowledge_reports_it(capsys):
    code, out, _ = run(
        capsys, "walk", "m2", "--controller", "raibert", "--terrain", "stairs:-0.03:0.3",
        "--controller-terrain-knowledge", "next-step", "--duration", "2", "--json",
    )  # fmt: skip
    report = json.loads(out)
    assert code == 0 and not report["fell"]
    assert report["controller_terrain_knowledge"] == "next-step"


def test_walk_refuses_a_planar_controller_for_a_3d_robot(capsys):
    with pytest.raises(SystemExit) as info:
        main(["walk", "m2", "--controller", "double-support"])
    assert info.value.code == 2
    assert "planar" in capsys.readouterr().err


def test_walk_m2_reports_the_frontal_measures(capsys):
    code, out, _ = run(
        capsys, "walk", "m2", "--controller", "raibert", "--duration", "0.6", "--json"
    )
    report = json.loads(out)
    assert code == 0 and report["controller"] == "raibert"
    for key in ("lateral_drift_m", "heading_change_rad", "roll_rms_rad", "pitch_rms_rad"):
        assert np.isfinite(report[key])
    assert report["walked_s"] == pytest.approx(0.6)
    assert report["lateral_drift_m"] == pytest.approx(abs(report["lateral_drift_m"]))


def test_check_vmc_reports_the_transform_error(capsys):
    code, out, _ = run(capsys, "check-vmc", "--configurations", "50", "--json")
    report = json.loads(out)
    assert report["configurations"] == 50
    assert report["jacobian_max_abs_error"] <= 1e-10


@pytest.mark.parametrize("robot", ["spring-flamingo", "m2"])
def test_animate_writes_a_gif(capsys, tmp_path, robot):
    from PIL import Image

    path = tmp_path / "walk.gif"
    code, out, _ = run(capsys, "animate", "--robot", robot, "--duration", "0.6", "-o", str(path))
    assert code == 0
    with Image.open(path) as gif:
        assert gif.n_frames >= 10


def test_animate_refuses_an_unknown_format(capsys, tmp_path):
    with pytest.raises(SystemExit) as info:
        main(["animate", "--robot", "spring-flamingo", "-o", str(tmp_path / "a.avi")])
    assert info.value.code == 2
    assert ".gif or .mp4" in capsys.readouterr().err


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    """A run directory of three trials (learning from zero knowledge, not yet walking)."""
    out = tmp_path_factory.mktemp("run")
    assert main(["learn", "spring-flamingo", "--max-trials", "3", "--out", str(out), "--json"]) == 0
    return out


def test_plot_draws_curves_value_map_and_a_trials_gait(capsys, short_run, tmp_path):
    from PIL import Image

    code, out, _ = run(capsys, "plot", str(short_run), "--trial", "2", "--out", str(tmp_path))
    assert code == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == [
        "learning_curves.png", "trial_002_sticks.png", "trial_002_time_series.png",
        "value_map.png",
    ]  # fmt: skip
    for name in names:
        with Image.open(tmp_path / name) as image:
            assert min(image.size) > 200
    with Image.open(tmp_path / "value_map.png") as image:  # the value, the map, the visited states
        assert image.size[0] > 3 * image.size[1]


def test_animate_a_runs_trial(capsys, short_run, tmp_path):
    from PIL import Image

    path = tmp_path / "trial.gif"
    code, _, _ = run(capsys, "animate", str(short_run), "--trial", "1", "-o", str(path))
    assert code == 0
    with Image.open(path) as gif:
        assert gif.n_frames >= 5


@pytest.fixture(scope="module")
def m2_run(tmp_path_factory):
    """An M2 run directory of one trial, both planes learned (two agents)."""
    out = tmp_path_factory.mktemp("m2run")
    assert main(["learn", "m2", "--max-trials", "1", "--out", str(out), "--json"]) == 0
    return out


def test_plot_draws_an_m2_runs_curves_both_agents_maps_and_its_3d_gait(capsys, m2_run, tmp_path):
    from PIL import Image

    code, out, _ = run(capsys, "plot", str(m2_run), "--out", str(tmp_path))
    assert code == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == [
        "learning_curves.png", "trial_001_lateral.png", "trial_001_sticks.png",
        "trial_001_time_series.png", "value_map.png", "value_map_frontal.png",
    ]  # fmt: skip
    assert out.count("wrote ") == len(names)
    for name in names:
        with Image.open(tmp_path / name) as image:
            assert min(image.size) > 200
    with Image.open(tmp_path / "trial_001_sticks.png") as image:  # side and back views
        assert image.size[0] > 2 * image.size[1]


def test_plot_says_a_joint_agent_has_no_value_map(capsys, tmp_path):
    run_dir = tmp_path / "run"
    argv = ["learn", "m2", "--learn-planes", "joint", "--max-trials", "1", "--out", str(run_dir)]
    assert main([*argv, "--json"]) == 0
    capsys.readouterr()
    code, _, err = run(capsys, "plot", str(run_dir), "--no-gait", "--out", str(tmp_path / "f"))
    assert code == 0
    assert sorted(p.name for p in (tmp_path / "f").iterdir()) == ["learning_curves.png"]
    assert "no value map of the joint agent: its state has 5 dimensions" in err


def test_animate_an_m2_runs_trial(capsys, m2_run, tmp_path):
    from PIL import Image

    path = tmp_path / "trial.gif"
    code, out, _ = run(capsys, "animate", str(m2_run), "--duration", "0.5", "-o", str(path))
    assert code == 0
    assert "wrote" in out
    with Image.open(path) as gif:
        assert gif.n_frames >= 10


@pytest.mark.parametrize(
    "argv, message",
    [
        (["plot", "/nonexistent/run"], "is not a directory"),
        (["animate", "-o", "a.gif"], "either a run directory or --robot"),
    ],
)
def test_plot_and_animate_errors(capsys, argv, message):
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    assert message in capsys.readouterr().err


def test_learn_from_a_config_file_with_an_override(capsys, tmp_path):
    config = tmp_path / "run.toml"
    config.write_text('approximator = "table"\nmax_trials = 50\nseed = 4\n')
    argv = ["learn", "--config", str(config), "--max-trials", "2", "--out", str(tmp_path / "r")]
    code, out, _ = run(capsys, *argv, "--json", "--quiet")
    report = json.loads(out)
    assert code == 0
    assert report["config"]["approximator"] == "table"  # from the file
    assert report["trials"] == 2  # the option overrides the file
    assert report["seed"] == 4
    saved = json.loads((tmp_path / "r" / "config.json").read_text())
    assert saved["config"] == report["config"]  # the resolved config is saved with the run


@pytest.mark.parametrize(
    "text, message",
    [
        ('approximatr = "table"\n', "unknown key 'approximatr'"),
        ("max_trials = 0\n", "max_trials"),
    ],
)
def test_learn_refuses_a_bad_config_file(capsys, tmp_path, text, message):
    config = tmp_path / "bad.toml"
    config.write_text(text)
    with pytest.raises(SystemExit) as info:
        main(["learn", "--config", str(config)])
    err = capsys.readouterr().err
    assert info.value.code == 2 and message in err and "Traceback" not in err


def test_resume_takes_no_other_settings(capsys, short_run):
    with pytest.raises(SystemExit) as info:
        main(["learn", "--resume", str(short_run), "--seed", "3"])
    assert info.value.code == 2
    assert "--resume DIR continues a run as it was" in capsys.readouterr().err


def test_walk_replays_a_learned_agent(capsys, short_run):
    code, out, _ = run(
        capsys, "walk", "spring-flamingo", "--controller", "learned", "--agent", str(short_run),
        "--duration", "1", "--json",
    )  # fmt: skip
    report = json.loads(out)
    assert code == 0 and report["controller"] == "learned" and report["walked_s"] > 0


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--controller", "learned"], "needs --agent PATH"),
        (["--controller", "learned", "--agent", "/no/such/run"], "no such checkpoint"),
        (["--controller", "raibert", "--agent", "x"], "--agent goes with --controller learned"),
    ],
)
def test_walk_agent_errors(capsys, argv, message):
    with pytest.raises(SystemExit) as info:
        main(["walk", "spring-flamingo", *argv])
    assert info.value.code == 2
    assert message in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv, code, message",
    [
        (["walk", "spring-flamingo", "--speed", "50"], 2, "--speed must be in (0, 2]"),
        (["walk", "spring-flamingo", "--speed", "nan"], 2, "--speed must be in"),
        (["export", "m2", "--format", "urdf", "-o", "/no/such/dir/m2.urdf"], 1, "No such file"),
    ],
)
def test_bad_values_and_unwritable_paths_exit_cleanly(capsys, argv, code, message):
    with pytest.raises(SystemExit) as info:
        main(argv)
    err = capsys.readouterr().err
    assert info.value.code == code and message in err and "Traceback" not in err


def test_animate_writes_an_mp4_where_ffmpeg_exists(capsys, tmp_path):
    import shutil
    import subprocess

    if shutil.which("ffmpeg") is None:
        pytest.skip("ffmpeg is not installed")
    path = tmp_path / "walk.mp4"
    code, _, _ = run(capsys, "animate", "--robot", "spring-flamingo", "--duration", "0.6",
                     "-o", str(path))  # fmt: skip
    assert code == 0
    probe = subprocess.run(
        ["ffprobe", "-v", "error", "-count_frames", "-show_entries", "stream=nb_read_frames",
         "-of", "csv=p=0", str(path)],
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    assert int(probe.stdout.strip()) >= 10


def test_evaluate_a_run_under_its_own_config_or_an_override(capsys, short_run):
    code, out, _ = run(capsys, "evaluate", str(short_run), "--episodes", "3", "--success-s", "2",
                       "--json")  # fmt: skip
    report = json.loads(out)
    assert code == 0 and report["policy"] == "frozen greedy agent"
    assert report["episodes"] == 3 and report["distinct_episodes"] == 1  # the fixed start
    assert report["config"]["success_walk_s"] == 2.0 and not report["config"]["random_start"]
    assert set(report) >= {"success_rate", "walk_s_per_episode", "mean_speed_mps", "failures"}
    code, out, _ = run(capsys, "evaluate", str(short_run), "--episodes", "2", "--success-s", "1",
                       "--random-start", "--workers", "1", "--json")  # fmt: skip
    report = json.loads(out)
    assert report["config"]["random_start"] and report["distinct_episodes"] == 2


def test_evaluate_a_baseline(capsys):
    code, out, _ = run(capsys, "evaluate", "--policy", "constant:0.11", "spring-flamingo",
                       "--no-ankle-control", "--episodes", "1", "--success-s", "1")  # fmt: skip
    assert code == 0 and "constant:0.11: 1 of 1 episodes walked 1 s" in out
    code, out, _ = run(capsys, "evaluate", "--policy", "raibert", "spring-flamingo", "--terrain",
                       "random-slopes:0.05", "--episodes", "2", "--success-s", "3", "--workers",
                       "1", "--json")  # fmt: skip
    report = json.loads(out)
    assert report["config"]["terrain"] == "random-slopes:0.05" and report["distinct_episodes"] == 2
    code, out, _ = run(capsys, "evaluate", "--policy", "raibert", "spring-flamingo", "--pushes",
                       "5", "--speed-command", "0.4:0.6", "--episodes", "1", "--success-s", "2",
                       "--json")  # fmt: skip
    report = json.loads(out)
    assert report["config"]["pushes_max_ns"] == 5.0
    assert report["config"]["speed_command_mps"] == [0.4, 0.6]


@pytest.mark.parametrize("robot", ["spring-flamingo", "m2"])
def test_evaluate_batched_walks_each_episode_as_unbatched(capsys, robot):
    """``--batch 3`` (episodes in lockstep on the batch simulator) and ``--batch 1`` (one at a
    time, the single simulator) give every episode the same success and walk time."""
    reports = []
    for batch in ("1", "3"):
        code, out, _ = run(capsys, "evaluate", "--policy", "raibert", robot, "--random-start",
                           "--episodes", "4", "--success-s", "1.5", "--workers", "1", "--batch",
                           batch, "--json")  # fmt: skip
        assert code == 0
        reports.append(json.loads(out))
    unbatched, batched = reports
    assert (unbatched["batch"], batched["batch"]) == (1, 3)
    assert batched["distinct_episodes"] == 4
    for key in ("walk_s_per_episode", "failure_per_episode", "success_rate"):
        assert batched[key] == unbatched[key]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["spring-flamingo"], "give --policy POLICY ROBOT"),
        (["--policy", "raibert", "spring-flamingo", "--batch", "0"], "--batch must be"),
        (["/no/such/run"], "not a run directory"),
        (["--policy", "raibert", "/no/such/run"], "--policy walks a ROBOT"),
        (["--policy", "ribert", "spring-flamingo"], "policy must be one of"),
        (["--policy", "constant:x", "spring-flamingo"], "END_M in [-1, 1]"),
        (["--policy", "raibert", "spring-flamingo", "--episodes", "0"], "episodes must be"),
        (["--policy", "raibert", "spring-flamingo", "--seed", "-1"], "seed must be"),
        (["--policy", "raibert", "spring-flamingo", "--success-s", "0"], "--success-s"),
        (["--policy", "raibert", "spring-flamingo", "--workers", "0"], "--workers must be"),
        (["--policy", "action:0", "m2", "--episodes", "1"], "for a 3D robot"),
        (["--policy", "raibert", "spring-flamingo", "--terrain", "hills"], "terrain"),
        (["--policy", "raibert", "spring-flamingo", "--pushes", "-1"], "pushes_max_ns"),
        (["--policy", "raibert", "spring-flamingo", "--speed-command", "fast"], "--speed-command"),
    ],
)
def test_evaluate_errors(capsys, argv, message):
    with pytest.raises(SystemExit) as info:
        main(["evaluate", *argv])
    err = capsys.readouterr().err
    assert info.value.code == 2 and message in err and "Traceback" not in err


def _wait_until_mapped(pid: int, library: str, timeout_s: float = 120.0) -> None:
    """Wait until process ``pid`` has loaded the shared library ``library`` (Linux: /proc)."""
    import time
    from pathlib import Path

    maps = Path(f"/proc/{pid}/maps")
    if not maps.exists():  # not Linux: the imports take seconds, and this is inside them
        time.sleep(0.3)
        return
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            if library in maps.read_text():
                return
        except (OSError, ProcessLookupError):
            return  # the process has ended: the assertions say how
        time.sleep(0.005)


@pytest.mark.parametrize("after_s", [0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.3])
def test_ctrl_c_during_start_up_is_a_clean_interruption(after_s):
    """SIGINT while the heavy modules load (Pinocchio, Numba): exit 130, no traceback.

    ``python -m biped`` is what the ``biped`` script runs (``biped.__main__``). The signal lands
    ``after_s`` after Pinocchio's library is loaded, so at different moments of the imports and of
    Numba loading (or compiling) its kernels: an interrupt raised inside native code there used to
    be swallowed (the command ran on, status 0), abort the process (double free) or end it by
    SIGINT (status -2) after the clean message.
    """
    import signal
    import subprocess
    import sys
    import time

    proc = subprocess.Popen(
        [sys.executable, "-m", "biped", "simulate", "m2", "--duration", "300"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    _wait_until_mapped(proc.pid, "pinocchio")
    time.sleep(after_s)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "Exception ignored" not in err
    assert "biped: interrupted" in err


def test_interrupt_handler_stops_at_once_only_inside_native_loading():
    """Frames of Numba, llvmlite or an import mark native loading; the package's own do not."""
    import sys

    from biped.interruption import loading_native_code, on_interrupt

    here = sys._getframe()
    assert not loading_native_code(here)
    with pytest.raises(KeyboardInterrupt):
        on_interrupt(2, here)
    namespace: dict = {}
    source = "import sys\ndef inner():\n    return sys._getframe()\n"
    for name in ("/site-packages/numba/core/dispatcher.py", "<frozen importlib._bootstrap>",
                 "C:\\venv\\Lib\\site-packages\\llvmlite\\binding\\ffi.py"):  # fmt: skip
        exec(compile(source, name, "exec"), namespace)
        assert loading_native_code(namespace["inner"]())


def test_an_interrupt_inside_native_loading_is_raised_once_the_loading_ends(monkeypatch):
    """A Ctrl-C while a kernel loads waits for the loading, then raises in the caller's code."""
    import signal
    import time

    from biped import interruption

    monkeypatch.setattr(interruption, "DEFER_LIMIT_S", 60.0)  # never the at-once exit, here
    source = (
        "import os, signal, time\n"
        "def load():\n"
        "    os.kill(os.getpid(), signal.SIGINT)\n"
        "    for _ in range(20):\n"
        "        time.sleep(0.005)\n"
        "    return 'loaded'\n"
    )
    namespace: dict = {}
    exec(compile(source, "/site-packages/numba/core/caching_like.py", "exec"), namespace)
    previous = signal.signal(signal.SIGINT, interruption.on_interrupt)
    loaded = []
    try:
        with pytest.raises(KeyboardInterrupt):
            loaded.append(namespace["load"]())
            for _ in range(1000):  # the deferred interrupt lands here, within milliseconds
                time.sleep(0.005)
    finally:
        signal.signal(signal.SIGINT, previous)
    assert loaded == ["loaded"]


def test_walk_replays_an_agent_on_the_robot_it_learned_on(capsys, tmp_path):
    """The run's robot parameters come with its agent; other ones given are walked, with a note."""
    out = tmp_path / "heavy"
    argv = ["learn", "spring-flamingo", "--param", "thigh_mass_kg=0.9", "--max-trials", "1",
            "--out", str(out), "--quiet"]  # fmt: skip
    assert main(argv) == 0
    capsys.readouterr()
    walk = ["walk", "spring-flamingo", "--controller", "learned", "--agent", str(out),
            "--duration", "0.5", "--json"]  # fmt: skip
    code, _, err = run(capsys, *walk)
    assert code == 0 and "walking the agent's robot: thigh_mass_kg=0.9" in err
    code, _, err = run(capsys, *walk, "--param", "thigh_mass_kg=0.5")
    assert code == 0 and "the agent learned on spring-flamingo with thigh_mass_kg=0.9" in err


def test_a_param_given_overrides_the_config_files_by_name(capsys, tmp_path):
    config = tmp_path / "run.toml"
    config.write_text('robot_params = ["thigh_mass_kg=0.9", "shin_mass_kg=0.4"]\nmax_trials = 1\n')
    argv = ["learn", "spring-flamingo", "--config", str(config), "--param", "thigh_mass_kg=0.7",
            "--out", str(tmp_path / "r"), "--json", "--quiet"]  # fmt: skip
    code, out, _ = run(capsys, *argv)
    assert code == 0
    assert json.loads(out)["config"]["robot_params"] == ["shin_mass_kg=0.4", "thigh_mass_kg=0.7"]


def test_learn_reports_trials_that_diverged_as_divergences(capsys, tmp_path, foot_guard_lifted):
    """A robot whose simulation blows up: every trial is a divergence, and the report says so."""
    argv = ["learn", "spring-flamingo", "--param", "foot_mass_kg=0.001",
            "--param", "foot_inertia_kgm2=1e-7", "--max-trials", "2",
            "--out", str(tmp_path / "r"), "--json"]  # fmt: skip
    code, out, err = run(capsys, *argv)
    report = json.loads(out)
    assert code == 0 and report["diverged_trials"] == [1, 2]
    assert "2 of them ended in a simulation divergence" in err
    trials = (tmp_path / "r" / "trials.csv").read_text()
    assert trials.count("simulation diverged") == 2 and "blow-up" in trials


def test_evaluate_reports_episodes_that_diverged(capsys, foot_guard_lifted):
    code, out, _ = run(capsys, "evaluate", "--policy", "raibert", "spring-flamingo",
                       "--param", "foot_mass_kg=0.001", "--param", "foot_inertia_kgm2=1e-7",
                       "--episodes", "2", "--success-s", "1", "--workers", "1")  # fmt: skip
    assert code == 0 and "2 episode(s) ended in a simulation divergence" in out


def test_evaluate_overrides_a_runs_parameter_by_name(capsys, tmp_path):
    out = tmp_path / "heavy"
    assert main(["learn", "spring-flamingo", "--param", "thigh_mass_kg=0.9", "--max-trials", "1",
                 "--out", str(out), "--quiet"]) == 0  # fmt: skip
    capsys.readouterr()
    code, text, _ = run(capsys, "evaluate", str(out), "--param", "thigh_mass_kg=0.7",
                        "--episodes", "1", "--success-s", "1", "--json")  # fmt: skip
    assert code == 0 and json.loads(text)["config"]["robot_params"] == ["thigh_mass_kg=0.7"]
