"""Where M2's sole may land on stairs: no corner near a riser.

M2's foot (0.203 m, 0.051 m behind the ankle and 0.152 m ahead) against its 0.19 m step puts
about one foot in three across a 0.3 m tread's edge. Measured on 3 cm stairs up (the tick
before these laws): the toe stopped at a riser's face at 6 of 15 touchdowns, and a foot landed
across an edge on its toe corners alone at 6 (its heel 2-2.5 cm above the lower tread). With
the map (``terrain_knowledge`` ``"next-step"``) M2's tick moves the swing's end into the
interval :func:`foothold_window_m` gives: no corner of the sole within a margin of a riser (a
segment of the profile steeper than :data:`~biped.control.terrain_sense.MAX_KNOWN_SLOPE_RAD`),
a riser under the sole's middle allowed (:func:`riser_between`: the sole then lands pitched to
the chord from tread to tread). On ground without risers (:func:`has_risers`) nothing changes.

The laws are ``@numba.njit`` functions on the terrain's knots, called compiled by M2's kernel
and as plain Python (:data:`python`) by its readable twin. (From session s21's attempt,
``foothold_window_m`` and ``riser_between`` unchanged.)
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numba
import numpy as np

# The compiled laws take the threshold as a constant when they compile (Numba freezes globals);
# a change of terrain_sense.MAX_KNOWN_SLOPE_RAD recompiles them since the cache is keyed by every
# kernel module's source (biped.numba_cache), not by this file's alone as Numba's own.
from biped.control.terrain_sense import RISER_RISE_PER_RUN


def has_risers(ground: np.ndarray) -> bool:
    """Whether the (2, n) knots ``ground`` have a riser: a segment steeper than
    :data:`~biped.control.terrain_sense.MAX_KNOWN_SLOPE_RAD`."""
    dx = np.diff(ground[0])
    dz = np.abs(np.diff(ground[1]))
    return bool(np.any(dz > RISER_RISE_PER_RUN * dx))


@numba.njit(cache=True, inline="always")
def _first_segment(xk: np.ndarray, x_m: float) -> int:
    """Where a forward scan of the knots ``xk`` from ``x_m`` starts: the segment holding
    ``x_m``, 0 before the profile (``n - 1``, no segment, beyond its last knot)."""
    i = np.searchsorted(xk, x_m, side="right") - 1
    return i if i > 0 else 0


@numba.njit(cache=True, inline="always")
def _riser_rise_m(xk: np.ndarray, zk: np.ndarray, i: int) -> float:
    """Segment ``i``'s rise (m, < 0 down) if it is a riser, steeper than
    :data:`~biped.control.terrain_sense.MAX_KNOWN_SLOPE_RAD`; else 0."""
    dz = zk[i + 1] - zk[i]
    return dz if abs(dz) > RISER_RISE_PER_RUN * (xk[i + 1] - xk[i]) else 0.0


@numba.njit(cache=True)
def riser_between(ground: np.ndarray, x0_m: float, x1_m: float) -> bool:
    """Whether a riser (a segment of the profile steeper than
    :data:`~biped.control.terrain_sense.MAX_KNOWN_SLOPE_RAD`) reaches into ``[x0_m, x1_m]``."""
    xk = ground[0]
    zk = ground[1]
    n = xk.shape[0]
    i = _first_segment(xk, x0_m)
    while i < n - 1 and xk[i] < x1_m:
        if xk[i + 1] > x0_m and _riser_rise_m(xk, zk, i) != 0.0:
            return True
        i += 1
    return False


@numba.njit(cache=True)
def foothold_window_m(
    ground: np.ndarray,
    ankle_x_m: float,
    heel_behind_ankle_m: float,
    toe_ahead_of_ankle_m: float,
    margin_m: float,
    straddle: bool,
) -> tuple[float, float]:
    """The interval of ankle positions (m) nearest to ``ankle_x_m`` where the sole keeps clear
    of the risers within 1 m (``-inf`` or ``inf`` where no riser bounds it: on ground without
    risers the whole line, whatever ``ankle_x_m``).

    Clear is: no riser within ``margin_m`` of the heel or of the toe (``straddle``: a riser
    may pass under the sole between them, the level sole landing on one tread's edge and
    settling across it), or none under the sole from ``margin_m`` behind the heel to
    ``margin_m`` ahead of the toe (the sole whole on one tread). ``ankle_x_m`` itself, if
    clear, lies in the interval; otherwise it is the nearer of the two clear intervals that
    bound the forbidden stretch it lies in."""
    xk = ground[0]
    zk = ground[1]
    n = xk.shape[0]
    hb = heel_behind_ankle_m
    ta = toe_ahead_of_ankle_m
    m = margin_m
    lows = np.empty(2 * n)
    highs = np.empty(2 * n)
    k = 0
    i = _first_segment(xk, ankle_x_m - 1.0)
    while i < n - 1 and xk[i] < ankle_x_m + 1.0:
        if _riser_rise_m(xk, zk, i) != 0.0:
            xs = xk[i]
            xe = xk[i + 1]
            if straddle:
                lows[k] = xs - m + hb  # the heel near the riser
                highs[k] = xe + m + hb
                lows[k + 1] = xs - m - ta  # the toe near the riser
                highs[k + 1] = xe + m - ta
                k += 2
            else:
                lows[k] = xs - m - ta
                highs[k] = xe + m + hb
                k += 1
        i += 1
    # Sort the forbidden intervals by their start (few: insertion sort) and merge them.
    for a in range(1, k):
        lo = lows[a]
        hi = highs[a]
        b = a - 1
        while b >= 0 and lows[b] > lo:
            lows[b + 1] = lows[b]
            highs[b + 1] = highs[b]
            b -= 1
        lows[b + 1] = lo
        highs[b + 1] = hi
    merged = 0
    for a in range(k):
        if merged > 0 and lows[a] <= highs[merged - 1]:
            if highs[a] > highs[merged - 1]:
                highs[merged - 1] = highs[a]
        else:
            lows[merged] = lows[a]
            highs[merged] = highs[a]
            merged += 1
    # The clear interval about ankle_x_m, or the nearer one about the forbidden stretch.
    x = ankle_x_m
    for a in range(merged):
        if lows[a] <= x <= highs[a]:
            x = lows[a] if x - lows[a] <= highs[a] - x else highs[a]
            break
    low = -math.inf
    high = math.inf
    for a in range(merged):
        if highs[a] <= x and highs[a] > low:
            low = highs[a]
        if lows[a] >= x and lows[a] < high:
            high = lows[a]
    return low, high


@numba.njit(cache=True)
def toe_riser_cap_m(
    ground: np.ndarray,
    toe_x_m: float,
    toe_z_m: float,
    land_toe_x_m: float,
    clearance_m: float,
    gap_m: float,
) -> float:
    """The furthest world x (m) a swing may aim its toe at, the toe at world (``toe_x_m``,
    ``toe_z_m``) and to land at ``land_toe_x_m``: ``gap_m`` short of the face of the first
    rising riser (a segment steeper than
    :data:`~biped.control.terrain_sense.MAX_KNOWN_SLOPE_RAD`, its face short of the landing)
    that the toe is not past (or is in the face of) and not ``clearance_m`` above the top
    of; ``inf`` if there is none: the toe rises over a riser's top edge before it reaches
    the riser."""
    xk = ground[0]
    zk = ground[1]
    n = xk.shape[0]
    i = _first_segment(xk, toe_x_m)
    while i < n - 1 and xk[i] < land_toe_x_m:
        if _riser_rise_m(xk, zk, i) > 0.0 and xk[i + 1] > toe_x_m:
            if toe_z_m < zk[i + 1] + clearance_m:
                return xk[i] - gap_m
        i += 1
    return math.inf


@numba.njit(cache=True)
def heel_riser_floor_m(
    ground: np.ndarray,
    heel_x_m: float,
    land_heel_x_m: float,
    clearance_m: float,
    gap_m: float,
) -> float:
    """The lowest world height (m) a swing may aim its heel at, the heel at world x
    ``heel_x_m`` and to land at ``land_heel_x_m``: ``clearance_m`` above the top of the last
    rising riser (a segment steeper than
    :data:`~biped.control.terrain_sense.MAX_KNOWN_SLOPE_RAD`, its top short of the landing)
    whose top edge the heel is not ``gap_m`` past; ``-inf`` if there is none: the heel comes
    down past a riser's top edge, not onto it or behind it."""
    xk = ground[0]
    zk = ground[1]
    n = xk.shape[0]
    floor = -math.inf
    i = _first_segment(xk, heel_x_m - gap_m)
    while i < n - 1 and xk[i] < land_heel_x_m:
        if _riser_rise_m(xk, zk, i) > 0.0 and heel_x_m < xk[i + 1] + gap_m:
            if xk[i + 1] <= land_heel_x_m and zk[i + 1] + clearance_m > floor:
                floor = zk[i + 1] + clearance_m
        i += 1
    return floor


#: The laws as plain Python (each one's ``py_func``), for the readable Python tick.
python = SimpleNamespace(
    foothold_window_m=foothold_window_m.py_func,
    heel_riser_floor_m=heel_riser_floor_m.py_func,
    riser_between=riser_between.py_func,
    toe_riser_cap_m=toe_riser_cap_m.py_func,
)

__all__ = [
    "foothold_window_m",
    "has_risers",
    "heel_riser_floor_m",
    "python",
    "riser_between",
    "toe_riser_cap_m",
]
