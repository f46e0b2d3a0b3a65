"""Trial conditions: pushes drawn from the run's generator, parsed from the command line, and
felt by the walking robot."""

import numpy as np
import pytest

from biped.control.presets import make_controller
from biped.tasks.conditions import PUSH_DURATION_S, Push, draw_pushes, parse_push
from biped.tasks.twrl import WalkingTask
from biped.tasks.twrl_config import TWRLConfig
from biped.tasks.walking import walk


def test_pushes_are_drawn_through_the_walk_both_ways():
    pushes = draw_pushes(np.random.default_rng(1), 10.0, (2.0, 6.0), 100.0)
    times = np.array([p.start_s for p in pushes])
    impulses = np.array([p.impulse_x_ns for p in pushes])
    gaps = np.diff(np.concatenate([[0.0], times]))
    assert 2.0 <= gaps.min() and gaps.max() <= 6.0
    assert times[-1] + PUSH_DURATION_S <= 100.0 < times[-1] + 6.0 + PUSH_DURATION_S
    assert np.abs(impulses).max() <= 10.0
    assert (impulses > 0).any() and (impulses < 0).any()
    assert all(p.impulse_y_ns == 0.0 for p in pushes)
    again = draw_pushes(np.random.default_rng(1), 10.0, (2.0, 6.0), 100.0)
    assert again == pushes


def test_no_pushes_draw_nothing():
    rng = np.random.default_rng(0)
    before = rng.bit_generator.state
    assert draw_pushes(rng, 0.0, (2.0, 6.0), 100.0) == ()
    assert rng.bit_generator.state == before


def test_a_trial_schedules_its_pushes_on_the_trunk():
    task = WalkingTask(TWRLConfig(pushes_max_ns=10.0))
    conditions = task.conditions(np.random.default_rng(3))
    assert len(conditions.pushes) >= 100.0 / 6.0 - 1
    task.begin(conditions)
    scheduled = task.sim.external_forces
    assert len(scheduled) == len(conditions.pushes)
    for push, force in zip(conditions.pushes, scheduled, strict=True):
        assert force.body == "body"
        assert force.impulse_ns[0] == pytest.approx(push.impulse_x_ns, rel=1e-12)
        assert force.duration_s == pytest.approx(PUSH_DURATION_S)
        assert abs(force.start_s - push.start_s) <= task.sim.dt_s / 2


@pytest.mark.parametrize(
    ("text", "push"),
    [("2:8", Push(2.0, 8.0)), ("0.5:-3:1.5", Push(0.5, -3.0, 1.5))],
)
def test_push_texts_parse(text, push):
    assert parse_push(text) == push


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("2", "must be T_S:IMPULSE_X_NS"),
        ("2:1:1:1", "must be T_S:IMPULSE_X_NS"),
        ("a:1", "must be numbers"),
        ("-1:5", "start_s must be a time >= 0"),
        ("1:60", r"impulse_x_ns must be in \[-50, 50\]"),
        ("1:1:nan", "impulse_y_ns must be in"),
    ],
)
def test_bad_push_texts_are_refused(text, match):
    with pytest.raises(ValueError, match=match):
        parse_push(text)


def test_a_forward_push_speeds_the_walking_robot_up(spring_flamingo):
    """8 N s on a 14.2 kg robot: the hip, 0.1 s after the push ends, goes faster than unpushed
    by a good part of the 0.56 m/s a free body would gain."""
    speeds = []
    for pushes in ((), (Push(2.0, 8.0),)):
        controller = make_controller(spring_flamingo, "raibert", 0.5)
        result = walk(spring_flamingo, controller, 2.2, record=True, pushes=pushes)
        assert not result.fell
        speeds.append(result.mean_speed_between(2.1, 2.2))
    gained = speeds[1] - speeds[0]
    assert 0.25 < gained < 8.0 / spring_flamingo.total_mass_kg + 0.05
