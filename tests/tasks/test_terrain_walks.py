"""Turkey Walking needs no map: it walks slopes and climbs stairs on its legs' geometry alone."""

import numpy as np
import pytest

from biped.control.presets import make_controller
from biped.dynamics import random_slopes, slope, steps
from biped.tasks.walking import walk

TERRAINS = {
    "up 0.1 rad": lambda: slope(0.1),
    "down 0.1 rad": lambda: slope(-0.1),
    "random slopes 0.1 rad": lambda: random_slopes(np.random.default_rng(1), 0.1),
    "stairs up 5 cm": lambda: steps(0.05, 0.6, 30, start_m=1.0),
}


@pytest.mark.parametrize("name", TERRAINS)
def test_raibert_walks_off_flat_ground(spring_flamingo, name):
    terrain = TERRAINS[name]()
    controller = make_controller(spring_flamingo, "raibert", 0.5)
    result = walk(spring_flamingo, controller, 10.0, terrain=terrain)
    assert not result.fell, result.fall_reason
    assert result.steps >= 15
    assert 0.35 < result.mean_speed_mps < 0.8
    if name == "stairs up 5 cm":  # it went up the first steps: on its feet, 5 cm a step higher
        assert terrain.height_m(result.distance_m) >= 0.2
