"""The learner's terrain knowledge "next-step": the grade of the ground from the landed ankle to
a step ahead, a last state component, where "local-slope" sees a stair's tread as level."""

import math

import numpy as np
import pytest

from biped.dynamics import steps
from biped.tasks.twrl import (
    NEXT_STEP_AHEAD_M,
    WalkingTask,
    known_ground_rad,
    new_learner,
    new_progress,
)
from biped.tasks.twrl_config import TWRLConfig

STAIRS = steps(0.05, 0.3, 10, start_m=1.0)


@pytest.mark.parametrize("x_m", [0.8, 1.1, 1.25, 2.05])
def test_next_step_is_the_rise_of_the_next_step_over_its_run(x_m):
    grade = known_ground_rad(TWRLConfig(terrain_knowledge="next-step"), STAIRS)
    expected = math.atan2(STAIRS.height_m(x_m + NEXT_STEP_AHEAD_M) - STAIRS.height_m(x_m), 0.3)
    assert grade(x_m) == pytest.approx(expected, abs=1e-15)
    # Treads 0.3 m long, as long as the look-ahead: one riser ahead of every point on them.
    assert grade(x_m) == pytest.approx(math.atan2(0.05, 0.3), abs=1e-12)
    local = known_ground_rad(TWRLConfig(terrain_knowledge="local-slope"), STAIRS)
    assert local(x_m) == 0.0
    assert known_ground_rad(TWRLConfig(), STAIRS) is None


def test_the_learner_sees_the_stairs_ahead_at_its_touchdowns():
    config = TWRLConfig(
        terrain="stairs:0.04:0.3", terrain_knowledge="next-step", success_walk_s=5.0, max_trials=2
    )
    assert new_learner(config).approximator.dim == 4
    task, progress = WalkingTask(config), new_progress(config, 0)
    task.run_trial(progress)
    seen = progress.visited_states()[:, -1]
    step = math.atan2(0.04, 0.3)
    assert seen.size >= 5
    # Flat before the stairs, then a riser within every step ahead (within the 2 mm risers'
    # run, a little less).
    assert np.all((np.abs(seen) < 1e-12) | (np.abs(seen - step) < 0.01 * step))
    assert np.sum(np.abs(seen - step) < 0.01 * step) >= 2
