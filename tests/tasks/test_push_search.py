"""Pushes mid-walk: both robots survive 5 N s; the search pushes harder until the robot falls."""

from __future__ import annotations

import json

import pytest

from biped.cli import main
from biped.control.presets import make_controller, make_controller_3d
from biped.robots import make_robot
from biped.tasks.conditions import Push
from biped.tasks.push_search import directions_of, push_search
from biped.tasks.walking import walk


@pytest.fixture(scope="module")
def m2():
    return make_robot("m2")


@pytest.fixture(scope="module")
def spring_flamingo():
    return make_robot("spring-flamingo")


@pytest.mark.parametrize(
    ("impulse_x_ns", "impulse_y_ns"), [(5.0, 0.0), (-5.0, 0.0), (0.0, 5.0), (0.0, -5.0)]
)
def test_m2_walks_20_s_after_a_5_n_s_push_each_way(m2, impulse_x_ns, impulse_y_ns):
    controller = make_controller_3d(m2, "capture-point", 0.5)
    result = walk(m2, controller, 20.0, pushes=[Push(5.0, impulse_x_ns, impulse_y_ns)])
    assert not result.fell, result.fall_reason
    assert result.frontal["lateral_drift_m"] < 0.5


@pytest.mark.parametrize("impulse_x_ns", [5.0, -5.0])
def test_spring_flamingo_walks_on_after_a_5_n_s_push(spring_flamingo, impulse_x_ns):
    controller = make_controller(spring_flamingo, "double-support", 0.5)
    result = walk(spring_flamingo, controller, 10.0, pushes=[Push(5.0, impulse_x_ns)])
    assert not result.fell, result.fall_reason


def test_the_search_stops_at_the_first_fall_and_reports_the_push_before_it(spring_flamingo):
    seen = []
    out = push_search(
        spring_flamingo, "double-support", 0.5, "backward", 8.0, start_ns=15.0, on_trial=seen.append
    )
    trials = out["trials"]
    assert [t["impulse_ns"] for t in trials] == [15.0 + i for i in range(len(trials))]
    assert [t["fell"] for t in trials] == [False] * (len(trials) - 1) + [True]
    assert all(t["walked_s"] == 8.0 for t in trials[:-1]) and trials[-1]["walked_s"] > 5.0
    assert out["fell_at_ns"] == trials[-1]["impulse_ns"]
    assert out["largest_survived_ns"] == out["fell_at_ns"] - 1.0
    assert [t["impulse_ns"] for t in seen] == [t["impulse_ns"] for t in trials]


def test_a_planar_robot_is_pushed_forward_and_backward_only(spring_flamingo, m2):
    assert directions_of(spring_flamingo, "all") == ("forward", "backward")
    assert directions_of(m2, "all") == ("forward", "backward", "left", "right")
    with pytest.raises(ValueError, match="direction must be one of forward, backward or all"):
        directions_of(spring_flamingo, "left")
    with pytest.raises(ValueError, match="duration_s must be longer"):
        push_search(spring_flamingo, "double-support", 0.5, "forward", 5.0)


@pytest.mark.slow
def test_walk_push_search_prints_the_largest_push_per_direction(capsys):
    code = main(["walk", "spring-flamingo", "--push-search", "backward", "--duration", "6",
                 "--speed", "0.5", "--json"])  # fmt: skip
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    largest = report["largest_survived_ns"]["backward"]
    assert largest >= 5.0
    assert report["fell_at_ns"]["backward"] == largest + 1.0
    assert len(report["trials"]["backward"]) == largest - 5.0 + 2


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--push-search", "left"], "--push-search must be one of forward, backward or all"),
        (["--push-search", "forward", "--push", "1:2"], "drop --push"),
        (["--push-search", "forward", "--duration", "4"], "--duration must be longer"),
    ],
)
def test_walk_push_search_refuses_what_it_cannot_do(argv, message, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["walk", "spring-flamingo", *argv])
    assert exc.value.code != 0
    assert message in capsys.readouterr().err


def test_a_policys_search_finds_a_push_it_survives_and_one_0_6_n_s_larger_it_does_not():
    """The reference M2 rule in M2's learning task: the largest sideways push survived is
    walked through again, and the next, 0.6 N s (a tenth of the first) larger, fails it
    sideways after the push."""
    from dataclasses import replace

    import numpy as np

    from biped.tasks.evaluate import baseline_policy
    from biped.tasks.push_search import policy_push_search
    from biped.tasks.twrl import WalkingTask
    from biped.tasks.twrl_config import task_defaults

    config = task_defaults("m2")
    out = policy_push_search(config, "m2-reference", "right", start_ns=6.0, step_ns=0.6)
    largest, fell_at = out["largest_survived_ns"], out["fell_at_ns"]
    assert largest is not None and fell_at == pytest.approx(largest + 0.6)
    trials = out["trials"]
    assert all(t["walked_s"] == 10.0 and not t["fell"] for t in trials[:-1])
    assert trials[-1]["fell"] and trials[-1]["walked_s"] > 5.0  # after the push at 5 s
    assert "lateral" in trials[-1]["fall_reason"] or "roll" in trials[-1]["fall_reason"]
    # The same walk built by hand: the task's fixed start, no drawn pushes, the one push.
    task = WalkingTask(
        config.replace(success_walk_s=10.0, lateral_pushes_max_ns=0.0, random_start=False)
    )
    rng = np.random.default_rng(0)
    pushless = task.conditions(rng)
    for impulse, fell in ((largest, False), (fell_at, True)):
        pushed = replace(pushless, pushes=(Push(5.0, 0.0, -impulse),))
        episode = task.run_episode(baseline_policy("m2-reference", config), rng, pushed)
        assert (episode.failure is not None) == fell
    with pytest.raises(ValueError, match="direction must be one of"):
        policy_push_search(config, "m2-reference", "up")


def test_the_search_runs_on_mujoco(spring_flamingo):
    """``engine="mujoco"``: the trials walk on MuJoCo (here one: the largest push, 50 N s
    backward, fells the robot in either engine, within a second of the push)."""
    pytest.importorskip("mujoco")
    runs = {
        engine: push_search(spring_flamingo, "raibert", 0.5, "backward", 6.5, start_ns=50.0,
                            engine=engine)  # fmt: skip
        for engine in ("ours", "mujoco")
    }
    for out in runs.values():
        (trial,) = out["trials"]
        assert trial["fell"] and 5.0 < trial["walked_s"] < 6.0
        assert out["largest_survived_ns"] is None and out["fell_at_ns"] == 50.0
    with pytest.raises(ValueError, match="engine must be one of"):
        push_search(spring_flamingo, "raibert", 0.5, "backward", 6.5, engine="bullet")
