"""The learning task's controller knows the trial's ground as its config says
(``controller_terrain_knowledge``): the same walk as without, unless the tick is told."""

import numpy as np
import pytest

from biped.cli import CONTROLLER_KNOWLEDGE_CHOICES
from biped.control.terrain_sense import TERRAIN_KNOWLEDGE
from biped.tasks.evaluate import baseline_policy
from biped.tasks.twrl import WalkingTask
from biped.tasks.twrl_config import TWRLConfig


def test_the_command_lines_choices_are_the_controllers():
    assert CONTROLLER_KNOWLEDGE_CHOICES == TERRAIN_KNOWLEDGE


def test_an_unknown_knowledge_is_refused_with_the_choices():
    with pytest.raises(ValueError, match="controller_terrain_knowledge must be one of none, "
                       "local-slope, next-step"):  # fmt: skip
        TWRLConfig(controller_terrain_knowledge="map")


def test_a_constant_placement_climbs_stairs_in_the_task_only_when_the_tick_knows_the_next_step():
    """5 cm stairs of 0.3 m treads, 30 s, the swing end held 0.19 m ahead of the hip: blind,
    the robot stops on the stairs within 20 s (measured 5.2 s); knowing where the swing lands
    (the trial's own ground), it walks them, one tread a step (measured: every constant from
    0.1 to 0.25 m walks the 30 s knowing, 0.07 m runs away to 1.3 m/s)."""
    config = TWRLConfig(terrain="stairs:0.05:0.3", success_walk_s=30.0)
    walks = {}
    for knowledge in ("none", "next-step"):
        known = config.replace(controller_terrain_knowledge=knowledge)
        episode = WalkingTask(known).run_episode(
            baseline_policy("constant:0.19", known), np.random.default_rng(0)
        )
        walks[knowledge] = episode
    assert walks["none"].failure is not None and walks["none"].walk_s < 20.0
    assert walks["next-step"].failure is None
    assert walks["next-step"].distance_m > 15.0
