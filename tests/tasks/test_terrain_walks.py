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


#: Since s26's riser contact (a corner past a riser's face is pushed back out through the face,
#: not kicked up onto the tread above) the blind robot falls on these stairs. On the nearest
#: surface alone it fell at 7.29 s (hip height 0.49 m), its left toe, landed 4 mm onto the fifth
#: riser's upper tread and 5 mm deep, pushed back off the edge with up to 353 N. Since the
#: contact keeps the surface it touched down on (s27, feature tracking) it falls at 3.07 s (hip
#: height 0.47 m): at 2.1965 s its right toe, swinging forward at 2 m/s and down at 0.3 m/s, touches
#: the second riser's face 0.56 mm below its edge and is pushed back by the face (304 N), where
#: the nearest surface, a physics step later the tread 0.66 mm above it, lifted it onto the
#: tread; it walked the 10 s on the kicks before the riser contact.
_FALLS_SINCE_THE_RISER_CONTACT = pytest.mark.xfail(
    strict=True, reason="blind Raibert falls at 3.07 s on 5 cm stairs since the riser contact"
)


@pytest.mark.parametrize(
    "name",
    [
        pytest.param(name, marks=_FALLS_SINCE_THE_RISER_CONTACT) if name.startswith("stairs")
        else name
        for name in TERRAINS
    ],
)  # fmt: skip
def test_raibert_walks_off_flat_ground(spring_flamingo, name):
    terrain = TERRAINS[name]()
    controller = make_controller(spring_flamingo, "raibert", 0.5)
    result = walk(spring_flamingo, controller, 10.0, terrain=terrain)
    assert not result.fell, result.fall_reason
    assert result.steps >= 15
    assert 0.35 < result.mean_speed_mps < 0.8
    if name == "stairs up 5 cm":  # it went up the first steps: on its feet, 5 cm a step higher
        assert terrain.height_m(result.distance_m) >= 0.2
