"""``--engine ours|mujoco``: the same commands (walk, learn, evaluate, animate) on either
physics engine, and the config's ``engine`` key."""

import json

import pytest

from biped.cli import ENGINE_CHOICES, main
from biped.dynamics.mujoco_engine import ENGINES, MujocoSimulator
from biped.experiments.replay import run_config
from biped.tasks.twrl import WalkingTask, new_progress

pytest.importorskip("mujoco")


def _walk_json(capsys, *argv: str) -> dict:
    code = main(["walk", "spring-flamingo", "--controller", "raibert", "--speed", "0.4",
                 "--duration", "3", "--json", *argv])  # fmt: skip
    assert code == 0
    return json.loads(capsys.readouterr().out)


def test_walk_on_mujoco_reports_its_engine_and_walks_like_ours(capsys):
    ours = _walk_json(capsys)
    theirs = _walk_json(capsys, "--engine", "mujoco")
    assert ours["engine"] == "ours" and theirs["engine"] == "mujoco"
    assert not theirs["fell"] and theirs["walked_s"] == pytest.approx(3.0)
    assert abs(theirs["mean_speed_mps"] - ours["mean_speed_mps"]) < 0.05
    assert "mean_speed_last_half_mps" in theirs


def test_walk_refuses_an_engine_it_does_not_have(capsys):
    with pytest.raises(SystemExit) as info:
        main(["walk", "spring-flamingo", "--engine", "bullet"])
    err = capsys.readouterr().err
    assert info.value.code == 2 and "Traceback" not in err
    assert "--engine" in err


def test_the_parsers_engines_are_the_engines():
    assert ENGINE_CHOICES == ENGINES


def test_learn_on_mujoco_records_the_engine_and_walks_its_trials_there(capsys, tmp_path):
    out = tmp_path / "run"
    code = main(["learn", "spring-flamingo", "--engine", "mujoco", "--max-trials", "1",
                 "--out", str(out), "--quiet", "--json"])  # fmt: skip
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    config, seed = run_config(out)
    assert report["config"]["engine"] == config.engine == "mujoco"
    # The trial is the one a task on MuJoCo walks, not the one on ours.
    task = WalkingTask(config)
    assert isinstance(task.sim, MujocoSimulator)
    walked = {}
    for engine in ENGINES:
        progress = new_progress(config.replace(engine=engine), seed)
        walked[engine] = WalkingTask(config.replace(engine=engine)).run_trial(progress).walk_s
    assert report["walk_s_per_trial"] == [walked["mujoco"]]
    assert walked["mujoco"] != walked["ours"]
    # Evaluated on the other engine: the run's config with the engine replaced.
    code = main(["evaluate", str(out), "--engine", "ours", "--episodes", "1", "--success-s", "1",
                 "--workers", "1", "--json"])  # fmt: skip
    assert code == 0
    evaluation = json.loads(capsys.readouterr().out)
    assert evaluation["config"]["engine"] == "ours"
    assert evaluation["config"] == config.replace(engine="ours", success_walk_s=1.0).to_dict()


def test_animate_on_mujoco(capsys, tmp_path):
    from PIL import Image

    path = tmp_path / "walk.gif"
    code = main(["animate", "--robot", "spring-flamingo", "--engine", "mujoco", "--duration",
                 "0.6", "-o", str(path)])  # fmt: skip
    assert code == 0
    with Image.open(path) as gif:
        assert gif.n_frames >= 10
    with pytest.raises(SystemExit) as info:
        main(["animate", str(tmp_path), "--engine", "mujoco", "-o", str(path)])
    assert info.value.code == 2
    assert "--engine goes with --robot" in capsys.readouterr().err
