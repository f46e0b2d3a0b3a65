"""Trial conditions: pushes drawn from the run's generator, parsed from the command line, and
felt by the walking robot."""

import numpy as np
import pytest

from biped.control.placement import FixedPlacement, TouchdownState
from biped.control.presets import make_controller
from biped.tasks.conditions import (
    PUSH_DURATION_S,
    Push,
    draw_pushes,
    draw_speed_commands,
    parse_push,
)
from biped.tasks.learned import LearnedPlacement
from biped.tasks.observation import FAILURE_KINDS, Observation, reward
from biped.tasks.twrl import WalkingTask, new_learner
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


# -- speed commands ------------------------------------------------------------------------


class _Recording:
    """A fixed swing that remembers the command of every touchdown it sees."""

    def __init__(self) -> None:
        self.seen: list[tuple[float, float]] = []

    def choose(self, state):
        self.seen.append((state.t_s, state.desired_speed_mps))
        return FixedPlacement(0.12, 0.35).choose(state)


def test_speed_commands_are_drawn_through_the_walk():
    commands = draw_speed_commands(np.random.default_rng(2), (0.3, 0.9), (20.0, 40.0), 100.0)
    times = np.array([c.t_s for c in commands])
    speeds = np.array([c.speed_mps for c in commands])
    assert times[0] == 0.0 and np.all(np.diff(times) >= 20.0) and np.all(np.diff(times) <= 40.0)
    assert times[-1] < 100.0 and len(commands) >= 3
    assert np.all((0.3 <= speeds) & (speeds <= 0.9))
    rng = np.random.default_rng(0)
    before = rng.bit_generator.state
    assert draw_speed_commands(rng, (), (20.0, 40.0), 100.0) == ()
    assert rng.bit_generator.state == before


def test_a_trial_follows_its_speed_commands():
    """The controller's set point is each command from its time on, and a touchdown reports it."""
    config = TWRLConfig(
        success_walk_s=6.0, speed_command_mps=(0.3, 0.9), speed_command_interval_s=(3.0, 3.0)
    )
    task = WalkingTask(config)
    rng = np.random.default_rng(5)
    policy = _Recording()
    planned = task.conditions(np.random.default_rng(5)).speed_commands
    assert [c.t_s for c in planned] == [0.0, 3.0]
    episode = task.run_episode(policy, rng)
    assert episode.failure is None
    for t_s, command in policy.seen[1:]:  # the first decision is the start's
        expected = planned[1].speed_mps if t_s >= 3.0 else planned[0].speed_mps
        assert command == expected
    assert any(t < 3.0 for t, _ in policy.seen[1:]) and any(t > 3.0 for t, _ in policy.seen)


def test_the_learner_sees_the_command_as_a_fourth_state_component():
    config = TWRLConfig(speed_command_mps=(0.4, 0.8))
    learner = new_learner(config)
    assert learner.approximator.dim == 4
    np.testing.assert_allclose(learner.approximator.lower[3], 0.4)
    np.testing.assert_allclose(learner.approximator.upper[3], 0.8)
    for kind in ("table", "grbf"):
        assert new_learner(config.replace(approximator=kind)).approximator.dim == 4
    assert new_learner(TWRLConfig()).approximator.dim == 3
    single = new_learner(TWRLConfig(speed_command_mps=(0.6, 0.6))).approximator
    np.testing.assert_allclose([single.lower[3], single.upper[3]], [0.55, 0.65])


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"speed_command_mps": (0.9, 0.3)}, "speed_command_mps must be"),
        ({"speed_command_mps": (0.0, 0.3)}, "speed_command_mps must be"),
        ({"speed_command_mps": (0.3, 1.3)}, "speed_command_mps must be"),
        ({"speed_command_mps": (0.3,)}, r"speed_command_mps must be \[\] \(none\)"),
        ({"speed_command_interval_s": (0.0, 1.0)}, "speed_command_interval_s must be"),
        ({"reward": "distance"}, "reward must be one of seed, speed"),
        ({"speed_error_weight_per_mps": -1.0}, "speed_error_weight_per_mps must be >= 0"),
    ],
)
def test_bad_speed_command_settings_are_refused(changes, match):
    with pytest.raises(ValueError, match=match):
        TWRLConfig(**changes)


def test_the_speed_reward_adds_a_named_term_and_the_seed_reward_is_unchanged():
    r, terms = reward(None)
    assert (r, set(terms)) == (0.0, set(FAILURE_KINDS))
    r, terms = reward("fall")
    assert r == -1.0 and terms["fall"] == -1.0 and "speed_error" not in terms
    r, terms = reward(None, -0.2, 0.5)
    assert terms["speed_error"] == pytest.approx(-0.1) and r == sum(terms.values())
    r, terms = reward("speed", 0.3, 1.0)
    assert r == pytest.approx(-1.3) and r == sum(terms.values())
    with pytest.raises(ValueError, match="speed_error_weight_per_mps must be >= 0"):
        reward(None, 0.1, -1.0)


def test_the_learner_is_rewarded_by_the_step_s_mean_speed_error(spring_flamingo):
    """A touchdown after a step at 0.7 m/s mean, 0.5 m/s commanded, costs 0.2 w."""
    config = TWRLConfig(speed_command_mps=(0.3, 0.9), reward="speed")
    learner = new_learner(config)
    actions = WalkingTask(config).actions
    state = TouchdownState(
        t_s=1.0, hip_speed_mps=0.6, hip_height_m=0.8, landed_ankle_ahead_of_hip_m=0.1,
        step_length_m=0.3, last_stance_time_s=0.4, desired_speed_mps=0.5,
        com_ahead_of_hip_m=0.0, step_mean_speed_mps=0.7,
    )  # fmt: skip
    seed = LearnedPlacement(learner, actions, np.random.default_rng(0), speed_command=True)
    assert seed.step_reward(state)[0] == 0.0
    speed = LearnedPlacement(
        learner, actions, np.random.default_rng(0), speed_command=True,
        speed_error_weight_per_mps=2.0,
    )  # fmt: skip
    r, terms = speed.step_reward(state)
    assert r == pytest.approx(-0.4) and terms["speed_error"] == pytest.approx(-0.4)
    assert Observation.from_touchdown(state, True).vector().tolist() == [0.6, 0.1, 0.3, 0.5]
    assert Observation.from_touchdown(state).vector().shape == (3,)


def test_the_mean_speed_of_the_last_half_is_distance_over_time(spring_flamingo):
    controller = make_controller(spring_flamingo, "raibert", 0.3)
    result = walk(spring_flamingo, controller, 4.0, record=True)
    x = result.record.q[:, 0]
    # The record's rows are the states before each tick; the last is one tick before the end.
    expected = (x[-1] - x[2000]) / (result.record.t_s[-1] - result.record.t_s[2000])
    assert result.mean_speed_last_half_mps == pytest.approx(expected, abs=2e-3)
    assert result.mean_speed_last_half_mps != result.mean_speed_mps
