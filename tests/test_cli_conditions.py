"""The biped command's trial conditions: --terrain (and --pushes, --push, --speed-command)."""

import json

import pytest

from biped.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_walk_on_random_slopes_reports_its_terrain_and_is_seeded(capsys):
    argv = ["walk", "spring-flamingo", "--controller", "raibert", "--duration", "3", "--json"]
    reports = []
    for seed in ("1", "1", "2"):
        code, out, _ = run(capsys, *argv, "--terrain", "random-slopes:0.1", "--seed", seed)
        assert code == 0
        reports.append(json.loads(out))
    assert reports[0]["terrain"] == "random-slopes:0.1"
    assert reports[0]["distance_m"] == reports[1]["distance_m"]
    assert reports[0]["distance_m"] != reports[2]["distance_m"]


def test_walk_reports_its_pushes_and_a_push_changes_the_walk(capsys):
    argv = ["walk", "spring-flamingo", "--controller", "raibert", "--duration", "3", "--json"]
    _, plain, _ = run(capsys, *argv)
    code, out, _ = run(capsys, *argv, "--push", "2:-6", "--push", "1.5:4")
    report = json.loads(out)
    assert code == 0
    assert [p["t_s"] for p in report["pushes"]] == [1.5, 2.0]
    assert report["pushes"][1] == {"t_s": 2.0, "impulse_x_ns": -6.0, "impulse_y_ns": 0.0}
    assert report["distance_m"] != json.loads(plain)["distance_m"]
    assert report["mean_speed_last_half_mps"] != report["mean_speed_mps"]


def test_learn_takes_a_terrain_and_pushes_into_its_config(capsys, tmp_path):
    config = tmp_path / "short.toml"
    config.write_text("success_walk_s = 2.0\nmax_trials = 1\npush_interval_s = [0.5, 1.0]\n")
    code, out, _ = run(
        capsys, "learn", "spring-flamingo", "--config", str(config), "--pushes", "5",
        "--terrain", "stairs:0.02:0.5", "--speed-command", "0.4:0.8", "--reward", "speed",
        "--out", str(tmp_path / "r"), "--json", "--quiet",
    )  # fmt: skip
    assert code == 0
    saved = json.loads(out)["config"]
    assert saved["terrain"] == "stairs:0.02:0.5"
    assert saved["speed_command_mps"] == [0.4, 0.8] and saved["reward"] == "speed"
    assert saved["pushes_max_ns"] == 5.0 and saved["push_interval_s"] == [0.5, 1.0]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["walk", "spring-flamingo", "--push", "1"], "--push must be T_S:IMPULSE_X_NS"),
        (["walk", "spring-flamingo", "--push", "1:2:3"], "IMPULSE_Y_NS needs a 3D robot"),
        (["learn", "spring-flamingo", "--pushes", "-2"], "TWRLConfig.pushes_max_ns must be in"),
        (["learn", "spring-flamingo", "--speed-command", "0.3"], "must be LOW:HIGH"),
        (["learn", "spring-flamingo", "--speed-command", "a:b"], "must be LOW:HIGH"),
        (["learn", "spring-flamingo", "--speed-command", "0.9:0.3"], "speed_command_mps must be"),
        (["walk", "spring-flamingo", "--terrain", "hill"], "--terrain must be one of flat"),
        (["walk", "spring-flamingo", "--terrain", "slope:0.1", "--seed", "-1"], "--seed must be"),
        (["learn", "spring-flamingo", "--terrain", "slope:2"], "TWRLConfig.terrain 'slope:2'"),
        (["animate", "--robot", "spring-flamingo", "-o", "a.gif", "--terrain", "x"], "--terrain"),
        (["animate", "somerun", "-o", "a.gif", "--terrain", "flat"], "--terrain goes with --robot"),
    ],
)
def test_bad_conditions_are_refused(capsys, argv, message):
    with pytest.raises(SystemExit) as info:
        main(argv)
    err = capsys.readouterr().err
    assert info.value.code == 2 and message in err and "Traceback" not in err


def test_animate_draws_the_terrain_it_walked_on(capsys, tmp_path, monkeypatch):
    import biped.viz.animate

    seen = {}

    def fake_animate(robot, t, q, path, title="", terrain=None):
        seen.update(terrain=terrain, x_end=q[-1, 0])
        return path

    monkeypatch.setattr(biped.viz.animate, "animate", fake_animate)
    code, _, _ = run(
        capsys, "animate", "--robot", "spring-flamingo", "--terrain", "stairs:0.05:0.4",
        "--duration", "0.3", "-o", str(tmp_path / "a.gif"),
    )  # fmt: skip
    assert code == 0
    assert seen["terrain"].height_m(1.0 + 0.4 * 3.5) == pytest.approx(0.2)
