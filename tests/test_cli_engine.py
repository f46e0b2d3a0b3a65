"""``biped walk --engine ours|mujoco``: the same command on either physics engine."""

import json

import pytest

from biped.cli import main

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


@pytest.mark.parametrize(
    "argv", [["--terrain", "slope:0.05"], ["--push-search", "forward"], ["--engine", "bullet"]]
)
def test_walk_on_mujoco_refuses_what_it_cannot_do_yet(capsys, argv):
    engine = [] if "--engine" in argv else ["--engine", "mujoco"]
    with pytest.raises(SystemExit) as info:
        main(["walk", "spring-flamingo", *engine, *argv])
    err = capsys.readouterr().err
    assert info.value.code == 2 and "Traceback" not in err
    assert "--engine" in err
