"""What the robot knows of the terrain: nothing (the default) or the slope under the landed foot,
an explicit option of the controller and of the learner's state."""

import math

import numpy as np
import pytest

from biped.control.placement import FixedPlacement, TouchdownState
from biped.dynamics.terrain import parse_terrain_spec, random_slopes
from biped.tasks.frozen import FrozenPolicy, frozen_action
from biped.tasks.observation import Observation
from biped.tasks.twrl import WalkingTask, action_set, learn, new_learner, new_progress
from biped.tasks.twrl_config import SLOPE_STATE_MAX_RAD, TWRLConfig


class _Recording:
    """A fixed swing that remembers every touchdown state it sees."""

    def __init__(self) -> None:
        self.seen: list[TouchdownState] = []

    def choose(self, state: TouchdownState):
        self.seen.append(state)
        return FixedPlacement(0.12, 0.35).choose(state)


def test_the_slope_of_a_profile_is_its_angle():
    up = parse_terrain_spec("slope:0.1").make()
    assert up.slope_rad(0.5) == 0.0  # flat to x = 1 m
    assert math.isclose(up.slope_rad(3.0), 0.1, rel_tol=1e-12)
    down = parse_terrain_spec("slope:-0.2").make()
    assert math.isclose(down.slope_rad(5.0), -0.2, rel_tol=1e-12)
    ground = random_slopes(np.random.default_rng(3), 0.1)
    for x in (2.5, 7.25, 40.5):  # inside a 1 m segment: rise over run of its knots
        i = int(np.searchsorted(ground.x_m, x)) - 1
        rise = ground.z_m[i + 1] - ground.z_m[i]
        run = ground.x_m[i + 1] - ground.x_m[i]
        assert math.isclose(ground.slope_rad(x), math.atan2(rise, run), rel_tol=1e-12)


def _walk_on_slope(knowledge: str) -> _Recording:
    config = TWRLConfig(terrain="slope:0.1", success_walk_s=8.0, terrain_knowledge=knowledge)
    policy = _Recording()
    episode = WalkingTask(config).run_episode(policy, np.random.default_rng(0))
    assert episode.failure is None
    return policy


def test_a_robot_that_knows_the_slope_is_told_it_at_every_touchdown_and_walks_the_same():
    """Up a 0.1 rad slope that starts at x = 1 m: the landed feet before it report 0, those on it
    0.1; the knowledge changes what a touchdown reports, not how the controller walks."""
    knowing, blind = _walk_on_slope("local-slope"), _walk_on_slope("none")
    slopes = [td.ground_slope_rad for td in knowing.seen[1:]]  # the first is the start's
    assert slopes[0] == 0.0 and slopes[-1] == pytest.approx(0.1, rel=1e-12)
    assert set(np.round(slopes, 12)) == {0.0, 0.1}
    assert slopes == sorted(slopes)  # once on the slope, on it
    assert sum(s > 0 for s in slopes) >= 5 and sum(s == 0.0 for s in slopes) >= 1
    assert all(td.ground_slope_rad == 0.0 for td in blind.seen)
    for a, b in zip(knowing.seen, blind.seen, strict=True):
        assert (a.t_s, a.hip_speed_mps, a.step_length_m) == (
            b.t_s,
            b.hip_speed_mps,
            b.step_length_m,
        )


def test_the_slope_is_the_last_state_component_after_the_command():
    td = TouchdownState(0.0, 0.5, 0.82, 0.1, 0.3, 0.4, 0.6, ground_slope_rad=-0.07)
    np.testing.assert_array_equal(Observation.from_touchdown(td).vector(), [0.5, 0.1, 0.3])
    np.testing.assert_array_equal(
        Observation.from_touchdown(td, ground_slope=True).vector(), [0.5, 0.1, 0.3, -0.07]
    )
    np.testing.assert_array_equal(
        Observation.from_touchdown(td, True, True).vector(), [0.5, 0.1, 0.3, 0.6, -0.07]
    )


@pytest.mark.parametrize("kind", ["cmac", "table", "grbf"])
def test_the_learner_s_box_holds_the_slope(kind):
    config = TWRLConfig(approximator=kind, terrain_knowledge="local-slope")
    q = new_learner(config).approximator
    assert q.dim == 4
    box = [-SLOPE_STATE_MAX_RAD, SLOPE_STATE_MAX_RAD]
    np.testing.assert_allclose([q.lower[3], q.upper[3]], box)
    both = new_learner(config.replace(speed_command_mps=(0.3, 0.9))).approximator
    assert both.dim == 5
    np.testing.assert_allclose([both.lower[3], both.upper[3]], [0.3, 0.9])
    assert new_learner(TWRLConfig(approximator=kind)).approximator.dim == 3


def test_a_frozen_agent_is_told_what_its_state_holds():
    config = TWRLConfig(terrain_knowledge="local-slope")
    learner, actions = new_learner(config), action_set(config)
    policy = FrozenPolicy(learner, actions, ground_slope=True)
    assert (policy.speed_command, policy.ground_slope) == (False, True)
    with pytest.raises(ValueError, match="the learner's states have 4 components"):
        FrozenPolicy(learner, actions, speed_command=False)
    commands = new_learner(config.replace(speed_command_mps=(0.3, 0.9)))
    assert FrozenPolicy(commands, actions, ground_slope=True).speed_command


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"terrain_knowledge": "stairs"}, "terrain_knowledge must be one of none, local-slope"),
        ({"slope_tile_width_rad": 0.0}, "slope_tile_width_rad must be a positive number"),
        (
            {"terrain_knowledge": "local-slope", "slope_tile_width_rad": 1e-12},
            "cmac_tile_width",
        ),
    ],
)
def test_bad_terrain_knowledge_settings_are_refused(changes, match):
    with pytest.raises(ValueError, match=match):
        TWRLConfig(**changes)


def _learn_slopes(seed: int, **changes) -> tuple:
    """Learn random slopes of up to 0.1 rad without the ankle control, knowing the slope under
    the landed foot (the study ``terrain-knowledge-slopes``'s winning variant)."""
    config = TWRLConfig(
        ankle_control=False,
        terrain="random-slopes:0.1",
        terrain_knowledge="local-slope",
        end_range_m=(0.15, 0.31, 0.02),
        **changes,
    )
    return config, learn(WalkingTask(config), new_progress(config, seed))


def _mean_greedy_end_m(config: TWRLConfig, progress, states: np.ndarray) -> float:
    actions = action_set(config)
    return float(np.mean([
        actions.swing(frozen_action(progress.learner.values(s))).end_ahead_of_hip_m
        for s in states
    ]))  # fmt: skip


def test_knowing_the_slope_the_learner_walks_random_slopes_and_brakes_downhill():
    """Quick variant (20 s of walking, seed 0): it learns within 20 trials, and its frozen
    greedy foot goes further ahead, braking, where the foot landed going downhill than uphill."""
    config, progress = _learn_slopes(0, success_walk_s=20.0, max_trials=20)
    assert progress.succeeded
    states = progress.visited_states()
    down = states[states[:, 3] < -0.03]
    up = states[states[:, 3] > 0.03]
    assert len(down) >= 5 and len(up) >= 5
    assert _mean_greedy_end_m(config, progress, down) > _mean_greedy_end_m(config, progress, up)


@pytest.mark.slow
def test_knowing_the_slope_learning_succeeds_on_nine_of_ten_seeds():
    """The issue's bar: random slopes of up to 0.1 rad without the ankle control, 100 s within
    200 trials on at least 9 of 10 seeds."""
    succeeded = [_learn_slopes(seed)[1].succeeded for seed in range(10)]
    assert sum(succeeded) >= 9, succeeded
