"""The learner's terrain knowledge "next-riser": the first riser ahead of the landed ankle, its
rise and its distance, two last state components, checked against the staircase's own
geometry (risers at start + k tread), not against the knot scan that computes them."""

import numpy as np
import pytest

from biped.dynamics import steps
from biped.dynamics.terrain import slope
from biped.tasks.observation import Observation
from biped.tasks.twrl import (
    WalkingTask,
    known_ground_rad,
    known_riser,
    new_learner,
    new_progress,
    next_riser,
    state_box,
)
from biped.tasks.twrl_config import NEXT_RISER_HORIZON_M, TWRLConfig

RISE_M, TREAD_M, START_M = 0.06, 0.37, 1.0


def expected_riser(rise_m: float, x_m: float, n_steps: int = 10) -> tuple[float, float]:
    """The staircase's first riser starting strictly ahead of ``x_m``, from its definition."""
    for k in range(n_steps):
        start = START_M + k * TREAD_M
        if start > x_m:
            if start - x_m > NEXT_RISER_HORIZON_M:
                break
            return rise_m, start - x_m
    return 0.0, NEXT_RISER_HORIZON_M


@pytest.mark.parametrize("rise_m", [RISE_M, -RISE_M])
def test_next_riser_is_the_staircase_s_next_riser(rise_m):
    stairs = steps(rise_m, TREAD_M, 10, start_m=START_M)
    rng = np.random.default_rng(3)
    xs = np.concatenate([[0.0, 0.45, 0.55, 0.999], rng.uniform(0.0, START_M + 11 * TREAD_M, 60)])
    for x in xs:
        rise, ahead = next_riser(stairs, float(x))
        want_rise, want_ahead = expected_riser(rise_m, float(x))
        assert rise == pytest.approx(want_rise, abs=1e-12)
        assert ahead == pytest.approx(want_ahead, abs=1e-12)


def test_a_slope_has_no_riser_and_other_knowledge_none():
    ramp = slope(0.15, start_m=1.0)
    assert next_riser(ramp, 0.9) == (0.0, NEXT_RISER_HORIZON_M)
    stairs = steps(RISE_M, TREAD_M, 10, start_m=START_M)
    for knowledge in ("none", "local-slope", "next-step"):
        assert known_riser(TWRLConfig(terrain_knowledge=knowledge), stairs) is None
    assert known_ground_rad(TWRLConfig(terrain_knowledge="next-riser"), stairs) is None


def test_the_state_box_and_the_refusal_for_a_3d_robot():
    config = TWRLConfig(terrain_knowledge="next-riser")
    lower, upper = state_box(config)
    assert lower[3:] == [-0.1, 0.0] and upper[3:] == [0.1, NEXT_RISER_HORIZON_M]
    assert new_learner(config).approximator.dim == 5
    with pytest.raises(ValueError, match="terrain_knowledge.*planar"):
        TWRLConfig(robot="m2", terrain_knowledge="next-riser")


class Recording:
    """A placement that records every touchdown state with the hip's x of that tick."""

    def __init__(self, inner, task):
        self.inner, self.task, self.seen = inner, task, []

    def choose(self, state):
        self.seen.append((state, float(self.task.sim.sensors.q[0])))
        return self.inner.choose(state)

    def __getattr__(self, name):
        return getattr(self.inner, name)


def _on_stairs_knowing_the_riser(**more) -> TWRLConfig:
    """6 s on the test's staircase, the learner knowing the next riser, the tick the next step."""
    return TWRLConfig(
        terrain=f"stairs:{RISE_M}:{TREAD_M}",
        terrain_knowledge="next-riser",
        controller_terrain_knowledge="next-step",
        success_walk_s=6.0,
        **more,
    )


def test_the_touchdowns_carry_the_riser_ahead_of_the_landed_ankle():
    config = _on_stairs_knowing_the_riser()
    task = WalkingTask(config)
    progress = new_progress(config, 0)
    policy = Recording(task.frozen_policy(progress.learners), task)
    episode = task.run_episode(policy, np.random.default_rng(0))
    on_stairs = 0
    # The synthetic touchdowns of the construction and the reset at t = 0, then the walk's own.
    walked = [(state, x) for state, x in policy.seen if state.t_s > 0.0]
    assert len(walked) == len(policy.seen) - 2
    for state, hip_x in walked:
        ankle = hip_x + state.landed_ankle_ahead_of_hip_m
        want_rise, want_ahead = expected_riser(RISE_M, ankle)
        assert state.next_rise_m == pytest.approx(want_rise, abs=1e-9)
        assert state.next_riser_ahead_m == pytest.approx(want_ahead, abs=1e-9)
        on_stairs += want_rise != 0.0
    assert episode.steps >= 8 and on_stairs >= 4
    # The learner's state ends with the two numbers.
    state = policy.seen[-1][0]
    vector = Observation.from_touchdown(state, next_riser=True).vector()
    assert vector.shape == (5,)
    assert tuple(vector[3:]) == (state.next_rise_m, state.next_riser_ahead_m)


def test_a_learning_trial_sees_the_risers():
    config = _on_stairs_knowing_the_riser(max_trials=1)
    task, progress = WalkingTask(config), new_progress(config, 0)
    task.run_trial(progress)
    # The first is the controller's synthetic touchdown at its construction (no ground read).
    seen = progress.visited_states()[1:, -2:]
    assert seen.shape[0] >= 5
    # Flat before the stairs (no riser within 0.5 m, or the first one), then one a tread ahead.
    assert np.all(np.isin(seen[:, 0], [0.0, RISE_M]))
    assert np.all((seen[:, 1] > 0.0) & (seen[:, 1] <= NEXT_RISER_HORIZON_M))
    assert np.all(seen[seen[:, 0] == 0.0, 1] == NEXT_RISER_HORIZON_M)
    assert np.sum(seen[:, 0] == RISE_M) >= 4
