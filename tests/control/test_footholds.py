"""Where M2's sole may land on stairs (biped.control.footholds), against a brute-force count."""

from __future__ import annotations

import math

import numpy as np

from biped.control import footholds
from biped.control.footholds import foothold_window_m, has_risers, riser_between
from biped.control.terrain_sense import MAX_KNOWN_SLOPE_RAD, ground_knots, known_slope_rad
from biped.dynamics.terrain import parse_terrain_spec

HEEL_M = 0.051  # M2's sole behind and ahead of the ankle
TOE_M = 0.1524


def _risers(ground: np.ndarray) -> list[tuple[float, float]]:
    """The x-intervals of the segments steeper than 0.5 rad."""
    x, z = ground
    return [
        (x[i], x[i + 1])
        for i in range(len(x) - 1)
        if abs(z[i + 1] - z[i]) > math.tan(0.5) * (x[i + 1] - x[i])
    ]


def test_risers_are_found_on_stairs_only():
    assert has_risers(parse_terrain_spec("stairs:0.03:0.3").make().knots)
    assert has_risers(parse_terrain_spec("stairs:-0.05:0.25").make().knots)
    assert not has_risers(parse_terrain_spec("slope:0.1").make().knots)
    assert not has_risers(
        parse_terrain_spec("random-slopes:0.1").make(np.random.default_rng(0)).knots
    )
    assert not has_risers(ground_knots(None))


def test_a_landing_moved_into_its_window_keeps_every_corner_off_the_risers():
    ground = np.ascontiguousarray(parse_terrain_spec("stairs:0.03:0.3").make().knots)
    risers = _risers(ground)
    margin = 0.03
    moved = 0
    for wish in np.linspace(1.2, 3.2, 401):
        low, high = foothold_window_m(ground, wish, HEEL_M, TOE_M, margin, True)
        assert low <= high
        land = min(max(wish, low), high)
        heel, toe = land - HEEL_M, land + TOE_M
        for r0, r1 in risers:  # neither the heel nor the toe within the margin of a riser
            for corner in (heel, toe):
                assert not (r0 - margin + 1e-9 < corner < r1 + margin - 1e-9), (wish, land, r0)
        clear = all(
            not (r0 - margin < c < r1 + margin)
            for r0, r1 in risers
            for c in (wish - HEEL_M, wish + TOE_M)
        )
        if clear:
            assert land == wish  # a clear landing is not moved
        else:
            moved += 1
            # The nearest clear place: a corner's band is 2 margins and the riser wide.
            assert abs(land - wish) <= margin + (risers[0][1] - risers[0][0]) + 1e-9
        # A riser under the sole's middle is what the sole then pitches to.
        assert riser_between(ground, heel, toe) == any(heel < r1 and r0 < toe for r0, r1 in risers)
    # Two bands of 2 x 3 cm (the heel's and the toe's) in each 0.3 m tread: two fifths moved.
    assert 0.35 < moved / 401 < 0.45


def test_a_riser_is_steeper_than_the_controllers_known_slope():
    """The laws' riser is the segment steeper than terrain_sense.MAX_KNOWN_SLOPE_RAD, compiled
    and in Python: a change of the constant moves them all (with the Numba caches deleted)."""
    for off_rad, riser in ((-1e-6, False), (1e-6, True)):
        grade_rad = MAX_KNOWN_SLOPE_RAD + off_rad
        for sign in (1.0, -1.0):  # up and down
            rise = sign * 0.1 * math.tan(grade_rad)
            ground = np.array([[0.0, 1.0, 1.1, 2.0], [0.0, 0.0, rise, rise]])
            assert has_risers(ground) == riser
            # A riser is no slope a sole stands on: the known slope is level there.
            assert (known_slope_rad(ground, 1.05) == 0.0) == riser
            for between, window in (
                (riser_between, foothold_window_m),
                (footholds.python.riser_between, footholds.python.foothold_window_m),
            ):
                assert between(ground, 0.9, 1.2) == riser
                # Without a riser the window is the whole line; a riser bounds it.
                window_m = window(ground, 1.05, HEEL_M, TOE_M, 0.03, False)
                assert (window_m != (-math.inf, math.inf)) == riser
