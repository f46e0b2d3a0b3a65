"""Where M2's sole may land on stairs (biped.control.footholds), against a brute-force count."""

from __future__ import annotations

import math

import numpy as np
import pytest

from biped.control import footholds
from biped.control.footholds import (
    foothold_window_m,
    has_risers,
    heel_riser_floor_m,
    riser_between,
    toe_riser_cap_m,
)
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


def test_a_toe_is_kept_behind_a_riser_until_above_its_top():
    """toe_riser_cap_m by hand: 3 cm / 0.3 m stairs, the first riser's face at 1.000-1.002 m
    (top 0.03 m), the next at 1.3 m (top 0.06 m); clearance 1 cm, gap 1 cm."""
    ground = np.ascontiguousarray(parse_terrain_spec("stairs:0.03:0.3").make().knots)
    x, z = ground
    first = int(np.nonzero(np.diff(z) > 0.01)[0][0])
    assert (x[first], x[first + 1], z[first + 1]) == (1.0, 1.002, 0.03)

    def caps(toe_x, toe_z, land_toe_x, ground=ground):
        return [
            law(ground, toe_x, toe_z, land_toe_x, 0.01, 0.01)
            for law in (toe_riser_cap_m, footholds.python.toe_riser_cap_m)
        ]

    assert caps(0.975, 0.005, 1.2) == [pytest.approx(0.99)] * 2  # low, behind: 1 cm short
    assert caps(0.975, 0.039, 1.2) == [pytest.approx(0.99)] * 2  # 9 mm above the top: held
    assert caps(0.975, 0.041, 1.2) == [math.inf] * 2  # 1.1 cm above the top: free
    assert caps(0.975, 0.005, 0.99) == [math.inf] * 2  # landing short of the face
    assert caps(1.001, 0.02, 1.2) == [pytest.approx(0.99)] * 2  # in the face: back out of it
    assert caps(1.01, 0.02, 1.2) == [math.inf] * 2  # past the face: nothing ahead to land past
    assert caps(1.01, 0.02, 1.4) == [pytest.approx(1.29)] * 2  # the next riser, 6 cm up
    assert caps(1.25, 0.075, 1.4) == [math.inf] * 2  # above it
    down = np.ascontiguousarray(parse_terrain_spec("stairs:-0.03:0.3").make().knots)
    assert caps(0.975, -0.01, 1.5, down) == [math.inf] * 2  # a riser down is no obstacle


def test_a_heel_is_held_above_a_risers_top_until_past_its_edge():
    """heel_riser_floor_m by hand: 3 cm / 0.3 m stairs, the first riser's face at 1.000-1.002
    m (top 0.03 m), the next at 1.3 m (top 0.06 m); clearance 1 cm, gap 1 cm."""
    ground = np.ascontiguousarray(parse_terrain_spec("stairs:0.03:0.3").make().knots)

    def floors(heel_x, land_heel_x, ground=ground):
        return [
            law(ground, heel_x, land_heel_x, 0.01, 0.01)
            for law in (heel_riser_floor_m, footholds.python.heel_riser_floor_m)
        ]

    assert floors(0.8, 1.03) == [pytest.approx(0.04)] * 2  # behind the riser: 1 cm above its top
    assert floors(1.0, 1.03) == [pytest.approx(0.04)] * 2  # over its face
    assert floors(1.011, 1.03) == [pytest.approx(0.04)] * 2  # 9 mm past the edge: held
    assert floors(1.013, 1.03) == [-math.inf] * 2  # 1.1 cm past: free to come down
    assert floors(0.8, 0.95) == [-math.inf] * 2  # landing short of the riser
    assert floors(0.8, 1.35) == [pytest.approx(0.07)] * 2  # two risers ahead: the higher
    assert floors(1.1, 1.35) == [pytest.approx(0.07)] * 2  # the next riser, 6 cm up
    down = np.ascontiguousarray(parse_terrain_spec("stairs:-0.03:0.3").make().knots)
    assert floors(0.8, 1.03, down) == [-math.inf] * 2  # a riser down is no obstacle
