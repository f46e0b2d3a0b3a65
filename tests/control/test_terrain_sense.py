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
    # Looking no further ahead (a swing to a foothold at a tread's far end, over it): the
    # next riser 0.05 m ahead of the toe leaves the floor on the sole's own tread.
    x = 1.0 - TOE_M - 0.05
    assert sense.tread_lookahead_m(x, x) == 0.0
    assert sense.tread_lookahead_m(x + 0.03, x) == pytest.approx(0.03)
    assert sense.tread_lookahead_m(x + 0.5, x) == sense.SWING_LOOKAHEAD_M
    assert sense.tread_lookahead_m(x - 0.1, x) == 0.0
    floor = sense.swing_floor_ahead_m(ground, x, HEEL_M, TOE_M, SOLE_M, 0.0, lift, 0.0)
    assert floor == pytest.approx(SOLE_M + lift)
    ahead = sense.swing_floor_ahead_m(ground, x, HEEL_M, TOE_M, SOLE_M, 0.0, lift, 0.08)
    assert ahead == sense.swing_floor_m(ground, x, HEEL_M, TOE_M, SOLE_M, 0.0, lift)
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


def _on_one_tread(ground, ankle_x_m: float) -> bool:
    """Whether a sole with its ankle at ``ankle_x_m`` lies on level ground all along."""
    xs = np.linspace(ankle_x_m - HEEL_M, ankle_x_m + TOE_M, 200)
    heights = [float(np.interp(x, ground[0], ground[1])) for x in xs]
    return max(heights) - min(heights) < 1e-12


def test_on_stairs_the_footholds_put_the_whole_sole_on_one_tread_nearest_the_wish():
    rise, tread, run = -0.05, 0.3, 0.002
    ground = _knots(steps(rise, tread, 10, start_m=1.0, riser_run_m=run))
    pad = 0.02
    # On the tread from 1.3 + run to 1.6 the ankle may stand from 1.3 + run + heel to
    # 1.6 - toe: these, pad inside, are the footholds either side of an edge.
    lo, hi = 1.3 + run + HEEL_M, 1.6 - TOE_M
    for wish in (1.55, 1.6, 1.62, lo - 0.001):  # the sole across the edge at 1.6 or 1.3
        behind, ahead, stairs = sense.tread_footholds(ground, wish, HEEL_M, TOE_M, pad, 0.45)
        assert stairs
        assert behind <= wish <= ahead
        assert _on_one_tread(ground, behind) and _on_one_tread(ground, ahead)
    behind, ahead, _ = sense.tread_footholds(ground, 1.6, HEEL_M, TOE_M, pad, 0.45)
    assert behind == pytest.approx(hi - pad) and ahead == pytest.approx(1.6 + run + HEEL_M + pad)
    # A wish that fits is kept, within pad of the tread's usable ends.
    x = 0.5 * (lo + hi)
    assert sense.tread_footholds(ground, x, HEEL_M, TOE_M, pad, 0.45) == (x, x, True)
    behind, ahead, _ = sense.tread_footholds(ground, lo + 0.005, HEEL_M, TOE_M, pad, 0.45)
    assert behind == ahead == pytest.approx(lo + pad)
    # One tread a step: no further than the tread after the stance foot's.
    assert sense.next_tread_foothold(ground, 1.4, HEEL_M, TOE_M, pad) == pytest.approx(
        1.9 - TOE_M - pad
    )
    # The stance tread is the one under the ankle: a stance foot whose toe has rolled 1 mm
    # past the riser ahead (into its interval) still steps to the next tread, not beyond.
    rolled = 1.6 - TOE_M + 0.001
    assert sense.next_tread_foothold(ground, rolled, HEEL_M, TOE_M, pad) == pytest.approx(
        1.9 - TOE_M - pad
    )
    # No riser near: no staircase, the wish unchanged; slopes have none.
    assert sense.tread_footholds(ground, 5.0, HEEL_M, TOE_M, pad, 0.45) == (5.0, 5.0, False)
    down = _knots(slope(-0.15, start_m=1.0))
    assert sense.tread_footholds(down, 2.0, HEEL_M, TOE_M, pad, 0.45) == (2.0, 2.0, False)
    kept = sense.tread_step(down, 2.0, 0.6, 0.0, 0.35, 0.2, -0.25, 2.1, HEEL_M, TOE_M)
    assert kept == (2.0 + 0.6 * 0.35 + 0.2, 0.35, False)


def test_on_stairs_the_swing_is_timed_for_the_pendulum_to_bring_the_hip_to_the_wish():
    ground = _knots(steps(0.05, 0.3, 10, start_m=1.0))
    stance, hip, speed, end = 1.40, 1.30, 0.5, 0.18
    foot, swing_s, stairs = sense.tread_step(
        ground, hip, speed, 0.0, 0.35, end, -0.25, stance, HEEL_M, TOE_M
    )
    assert stairs and _on_one_tread(ground, foot)
    # The foothold nearest the wish on the next tread (wished 1.655 m, 1.6 the edge).
    assert foot == pytest.approx(1.6 + 0.002 + HEEL_M + sense.TREAD_PAD_M)
    # As the swing ends the linear inverted pendulum on the stance ankle has carried the hip
    # to `end` behind the foothold.
    w = sense.TREAD_PENDULUM_RATE_PER_S
    x0 = hip - stance
    x_end = x0 * math.cosh(w * swing_s) + speed / w * math.sinh(w * swing_s)
    assert sense.TREAD_MIN_SWING_S < swing_s < sense.TREAD_MAX_SWING_S
    assert stance + x_end + end == pytest.approx(foot, abs=1e-9)
    # Faster, the hip gets there sooner: a shorter swing.
    fast = sense.tread_step(ground, hip, 0.52, 0.0, 0.35, end, -0.25, stance, HEEL_M, TOE_M)
    assert fast[0] == foot and fast[1] < swing_s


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
            ("swing_floor_ahead_m", (ground, x, HEEL_M, TOE_M, SOLE_M, 0.05, 0.03, 0.04)),
            ("tread_lookahead_m", (x + 0.05 * math.sin(7.0 * x), x)),
            ("downhill_reach_m", (0.3 * math.sin(x),)),
            ("landing_end_m", (0.1 * x, SOLE_M, 0.01, 0.9 + 0.05 * x)),
            ("tread_footholds", (ground, x, HEEL_M, TOE_M, 0.02, 0.45)),
            ("next_tread_foothold", (ground, x, HEEL_M, TOE_M, 0.02)),
            ("tread_step", (ground, x, 0.55, 0.001, 0.35, 0.2, -0.25, x + 0.05, HEEL_M, TOE_M)),
        ):
            assert getattr(sense, name)(*args) == getattr(sense.python, name)(*args)


def test_bad_knowledge_is_refused():
    with pytest.raises(ValueError, match="terrain_knowledge must be one of none, local-slope"):
        sense.knowledge_code("everything")
