"""The terrain laws of Turkey Walking's tick (biped.control.terrain_sense), against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from biped.control import terrain_sense as sense
from biped.dynamics.terrain import flat, slope, steps

HEEL_M, TOE_M, SOLE_M = 0.0575, 0.1725, 0.04


def _knots(terrain):
    return sense.ground_knots(terrain)


def test_on_a_constant_slope_every_view_of_the_ground_is_the_slope_itself():
    angle = -0.15
    ground = _knots(slope(angle))
    t = math.tan(angle)
    for x in (0.3, 1.7, 4.2):
        h, grade = sense.smooth_ground(ground, x, 0.3)
        assert h == pytest.approx(t * x, abs=1e-12)
        assert grade == pytest.approx(angle, abs=1e-12)
        under, tilt = sense.sole_chord(ground, x, HEEL_M, TOE_M)
        assert under == pytest.approx(t * x, abs=1e-12) and tilt == pytest.approx(angle)
        assert sense.known_slope_rad(ground, x) == pytest.approx(angle, abs=1e-12)
        assert sense.ground_mean_m(ground, x - 0.2, x + 0.5) == pytest.approx(t * (x + 0.15))


def test_a_staircase_seen_over_a_tread_is_the_ramp_of_its_mean_slope():
    rise, tread = 0.05, 0.3
    ground = _knots(steps(rise, tread, 20, start_m=1.0, riser_run_m=1e-6))
    for x in (2.0, 2.07, 2.15, 2.29):  # anywhere along a tread
        _, grade = sense.smooth_ground(ground, x, tread)
        assert grade == pytest.approx(math.atan2(rise, tread), abs=1e-5)
    # A riser is no slope a sole stands on; a tread is level.
    assert sense.known_slope_rad(ground, 1.3 + 5e-7) == 0.0
    assert sense.known_slope_rad(ground, 1.45) == 0.0
    # A sole across an edge lands on the line from its heel's tread to its toe's.
    under, tilt = sense.sole_chord(ground, 1.25, HEEL_M, TOE_M)  # heel at 1.1925, toe at 1.4225
    assert tilt == pytest.approx(math.atan2(rise, HEEL_M + TOE_M), abs=1e-4)
    assert under == pytest.approx(rise + rise * HEEL_M / (HEEL_M + TOE_M), abs=1e-4)


def test_the_swing_floor_clears_the_highest_ground_under_and_ahead_of_the_sole():
    ground = _knots(steps(0.05, 0.3, 5, start_m=1.0))
    lift = 0.02
    # Level ground under the sole and ahead: the sole `lift` above it.
    assert sense.swing_floor_m(ground, 0.5, HEEL_M, TOE_M, SOLE_M, 0.0, lift) == pytest.approx(
        SOLE_M + lift
    )
    # A riser 0.05 m ahead of the toe (within the look-ahead): the floor is the upper tread's.
    x = 1.0 - TOE_M - 0.05
    assert sense.swing_floor_m(ground, x, HEEL_M, TOE_M, SOLE_M, 0.0, lift) == pytest.approx(
        0.05 + SOLE_M + lift
    )
    # Beyond the look-ahead the riser does not count.
    x = 1.0 - TOE_M - sense.SWING_LOOKAHEAD_M - 0.01
    assert sense.swing_floor_m(ground, x, HEEL_M, TOE_M, SOLE_M, 0.0, lift) == pytest.approx(
        SOLE_M + lift
    )
    # A sole tilted with a slope rides the slope at `lift`.
    down = _knots(slope(-0.15))
    x = 3.0
    floor = sense.swing_floor_m(down, x, HEEL_M, TOE_M, SOLE_M, -0.15, lift)
    assert floor == pytest.approx(math.tan(-0.15) * x + SOLE_M + lift)


def test_the_sole_frame_turns_the_force_without_changing_its_size():
    fn, ft = sense.slope_frame_forces(120.0, -18.0, -0.15)
    assert math.hypot(fn, ft) == pytest.approx(math.hypot(120.0, -18.0))
    # A purely vertical force on a downhill sole pushes it down the slope's normal and back.
    fn, ft = sense.slope_frame_forces(100.0, 0.0, -0.15)
    assert fn == pytest.approx(100.0 * math.cos(0.15)) and ft == pytest.approx(
        -100 * math.sin(0.15)
    )


def test_the_hip_on_a_slope_is_held_lower_by_the_reach_it_needs_and_measured_from_under_it():
    # Uphill, the hip 0.2 m ahead of the stance ankle: the ground under it is 0.2 tan(s) higher.
    assert sense.hip_above_ground_m(0.85, 0.2, 0.1) == pytest.approx(0.85 - 0.2 * math.tan(0.1))
    assert (
        sense.slope_crouch_m(-0.15, 0.25)
        == sense.slope_crouch_m(0.15, 0.25)
        == pytest.approx(0.25 * math.tan(0.15))
    )


def test_downhill_the_foot_reaches_further_by_the_grade_and_not_at_all_level_or_uphill():
    for grade in (-0.3, -0.15, -0.02):
        expected = sense.DOWNHILL_REACH_M * math.tan(-grade)
        assert sense.downhill_reach_m(grade) == pytest.approx(expected, rel=1e-15)
    assert sense.downhill_reach_m(0.0) == 0.0
    assert sense.downhill_reach_m(0.2) == 0.0


def test_the_landing_end_puts_the_sole_on_the_ground_below_the_hip_wherever_the_hip_is():
    # The ankle target, added to the hip's world height, is the ground under the landing
    # plus the ankle's height above its sole, less the reach below the sole.
    for ground_m, hip_m in ((-0.05, 0.85), (0.3, 1.1), (0.3, 1.2)):
        end = sense.landing_end_m(ground_m, SOLE_M, 0.01, hip_m)
        assert hip_m + end == pytest.approx(ground_m + SOLE_M - 0.01, abs=1e-15)
    # A hip 5 cm higher ends the swing 5 cm further below it: the foot is not left in the air.
    assert sense.landing_end_m(0.0, SOLE_M, 0.01, 0.95) - sense.landing_end_m(
        0.0, SOLE_M, 0.01, 0.9
    ) == pytest.approx(-0.05, abs=1e-15)


@pytest.mark.parametrize(
    "terrain", [flat(), slope(0.12, start_m=1.0), steps(-0.05, 0.3, 8, start_m=1.0)]
)
def test_each_law_compiled_is_its_python_source(terrain):
    """One text, run twice: the kernels' compiled laws and the readable ticks' plain Python."""
    ground = _knots(terrain)
    rng = np.random.default_rng(3)
    for x in rng.uniform(-1.0, 4.0, 40):
        for name, args in (
            ("known_slope_rad", (ground, x)),
            ("smooth_ground", (ground, x, 0.3)),
            ("sole_chord", (ground, x, HEEL_M, TOE_M)),
            ("ground_mean_m", (ground, x - 0.1, x + 0.25)),
            ("swing_floor_m", (ground, x, HEEL_M, TOE_M, SOLE_M, 0.05, 0.03)),
            ("downhill_reach_m", (0.3 * math.sin(x),)),
            ("landing_end_m", (0.1 * x, SOLE_M, 0.01, 0.9 + 0.05 * x)),
        ):
            assert getattr(sense, name)(*args) == getattr(sense.python, name)(*args)


def test_bad_knowledge_is_refused():
    with pytest.raises(ValueError, match="terrain_knowledge must be one of none, local-slope"):
        sense.knowledge_code("everything")
