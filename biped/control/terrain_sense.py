"""What a Turkey Walking controller knows of the ground, and the laws that use it.

The controller's option ``terrain_knowledge`` (:data:`TERRAIN_KNOWLEDGE`) says how much of the
terrain's profile (:class:`biped.dynamics.terrain.Terrain`) the tick may read:

- ``"none"`` (the default): nothing. Heights are measured from the stance sole, the swing ends
  at the standing sole height below the hip, the foot lands level. Flat-ground walking is this.
- ``"local-slope"``: the slope under each foot (:func:`known_slope_rad` at the ankle; a stair's
  riser, steeper than :data:`MAX_KNOWN_SLOPE_RAD`, counts as level), nothing of where the ground
  is. The height spring measures the hip above the ground under the hip, extrapolated along the
  stance foot's slope (:func:`hip_above_ground_m`), holds it ``|tan s|`` times a run lower
  (:func:`slope_crouch_m`: the legs' reach on the slope's lower side) and damps its speed
  against the slope's, ``v tan s``; the swing ends on that slope (:func:`slope_rise_m`) with the
  sole pitched to it; the stance ankle's centre-of-pressure interval is taken in the sole's
  frame (:func:`slope_frame_forces`).
- ``"next-step"``: the profile itself, as a map with the robot on it. The ground under the hip
  is the map's smoothed over a step (:func:`smooth_ground`: a staircase becomes the ramp of
  its mean slope), which the height spring follows as ``"local-slope"`` follows the slope; the
  swing ends on the line a sole lands on where the foot will land (:func:`sole_chord`, through
  the ground under its heel and its toe: on a tread, or across a stair's edge), pitched to it,
  and keeps the sole above the ground all along it and ahead of its toe by the clearance bump
  (:func:`swing_floor_m`), so that it clears a riser and reaches down a step.

Every law here is one ``@numba.njit`` function on the terrain's knots (the (2, n) array of
:attr:`~biped.dynamics.terrain.Terrain.knots`), called compiled by both robots' kernels and as
plain Python (:data:`python`) by their readable twins, like :mod:`biped.control.turkey_laws`.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numba
import numpy as np

from biped.dynamics.terrain import Terrain, terrain_height_normal

#: What the controller may know of the ground, in increasing order (the kernels' code is the
#: index: 0 none, 1 local-slope, 2 next-step).
TERRAIN_KNOWLEDGE = ("none", "local-slope", "next-step")
#: The largest slope the controller takes from the ground (rad): a stair's riser is a
#: near-vertical segment of the profile, whose slope no sole stands on.
MAX_KNOWN_SLOPE_RAD = 0.5
#: A segment of the profile rising or falling more than this (m per m of run,
#: ``tan(MAX_KNOWN_SLOPE_RAD)``) is a riser: the laws here and in :mod:`biped.control.footholds`.
RISER_RISE_PER_RUN = math.tan(MAX_KNOWN_SLOPE_RAD)
#: How far ahead of the toe the swing's floor looks for a rise (m): the foot starts to lift
#: before its toe reaches a riser.
SWING_LOOKAHEAD_M = 0.08
#: How much further ahead of the hip ``next-step`` puts a swing foot going downhill (m per unit
#: of the grade's ``-tan``, :func:`downhill_reach_m`): the steps brake what the descent adds.
DOWNHILL_REACH_M = 0.2
#: The width over which ``next-step`` smooths the ground under the hip (m, about a step and a
#: tread; :func:`smooth_ground`).
GROUND_WINDOW_M = 0.3
#: On stairs (``next-step``, :func:`tread_step`) a sole lands this far inside a tread's ends
#: at least (m).
TREAD_PAD_M = 0.02
#: The shortest and the longest swing :func:`tread_step` times to land on a tread (s); and
#: the fastest the ankle is asked to travel relative to the hip (m/s), which may lengthen
#: the shortest.
TREAD_MIN_SWING_S = 0.3
TREAD_MAX_SWING_S = 0.6
TREAD_SWING_SPEED_MPS = 1.2
#: On stairs the swing's horizontal profile runs in this part of its time, so that the foot
#: is over its foothold before it comes down (:mod:`biped.control.turkey`).
TREAD_X_LEAD = 0.8
#: The rate of the linear inverted pendulum by which :func:`tread_step` predicts the hip
#: (1/s, ``sqrt(g / 0.8 m)``).
TREAD_PENDULUM_RATE_PER_S = 3.5
#: What a second of swing time changed from the placement's costs :func:`tread_step`, in
#: metres of landing away from the placement's wish (m/s).
TREAD_TIME_COST_MPS = 0.1


def knowledge_code(terrain_knowledge: str, name: str = "terrain_knowledge") -> int:
    """The kernels' code (index in :data:`TERRAIN_KNOWLEDGE`) of ``terrain_knowledge``.

    Raises
    ------
    ValueError
        Naming ``name`` and the allowed values, for anything else.
    """
    if terrain_knowledge not in TERRAIN_KNOWLEDGE:
        raise ValueError(
            f"{name} must be one of {', '.join(TERRAIN_KNOWLEDGE)}, got {terrain_knowledge!r}"
        )
    return TERRAIN_KNOWLEDGE.index(terrain_knowledge)


def ground_knots(terrain: Terrain | None) -> np.ndarray:
    """The (2, n) knots the kernels read: ``terrain``'s, or level ground at z = 0."""
    if terrain is None:
        return np.array([[0.0, 1.0], [0.0, 0.0]])
    return np.ascontiguousarray(terrain.knots)


@numba.njit(cache=True)
def known_slope_rad(ground: np.ndarray, x_m: float) -> float:
    """The slope of the ground at ``x_m`` (rad, positive uphill) that a sole stands on: a
    segment steeper than :data:`MAX_KNOWN_SLOPE_RAD` is a stair's riser, between two treads,
    and counts as level."""
    _, nx, nz = terrain_height_normal(ground[0], ground[1], x_m)
    s = math.atan2(-nx, nz)
    limit = MAX_KNOWN_SLOPE_RAD
    return 0.0 if s < -limit or s > limit else s


@numba.njit(cache=True)
def ground_mean_m(ground: np.ndarray, x0_m: float, x1_m: float) -> float:
    """The ground's mean height over ``[x0_m, x1_m]`` (m, ``x0_m < x1_m``): the profile's
    integral, trapezoid by trapezoid between its knots, over the width."""
    xk = ground[0]
    zk = ground[1]
    n = xk.shape[0]
    i = np.searchsorted(xk, x0_m, side="right")  # the first knot beyond x0
    x = x0_m
    h = terrain_height_normal(xk, zk, x0_m)[0]
    area = 0.0
    while i < n and xk[i] < x1_m:
        area += 0.5 * (h + zk[i]) * (xk[i] - x)
        x = xk[i]
        h = zk[i]
        i += 1
    h1 = terrain_height_normal(xk, zk, x1_m)[0]
    area += 0.5 * (h + h1) * (x1_m - x)
    return area / (x1_m - x0_m)


@numba.njit(cache=True)
def smooth_ground(ground: np.ndarray, x_m: float, width_m: float) -> tuple[float, float]:
    """The ground at ``x_m`` seen over a step: its mean height over ``width_m`` about
    ``x_m`` (m), and the slope (rad) of that mean between ``x_m - width_m / 2`` and ``x_m +
    width_m / 2``. A constant slope's own height and slope; on stairs whose tread is
    ``width_m``, the ramp through the middles of the treads' edges."""
    w = 0.5 * width_m
    middle = ground_mean_m(ground, x_m - w, x_m + w)
    behind = ground_mean_m(ground, x_m - 2.0 * w, x_m)
    ahead = ground_mean_m(ground, x_m, x_m + 2.0 * w)
    return middle, math.atan2(ahead - behind, width_m)


@numba.njit(cache=True)
def sole_chord(
    ground: np.ndarray, ankle_x_m: float, heel_behind_ankle_m: float, toe_ahead_of_ankle_m: float
) -> tuple[float, float]:
    """The line a sole lands on with its ankle at ``ankle_x_m``: through the ground under the
    heel and under the toe (the points the foot touches the ground with). Returns its height
    under the ankle (m) and its slope (rad): the ground's own on a slope, on a stair's edge the
    tilt of a foot with its heel on the lower tread and its toe on the upper."""
    xk = ground[0]
    zk = ground[1]
    run = heel_behind_ankle_m + toe_ahead_of_ankle_m
    h_heel = terrain_height_normal(xk, zk, ankle_x_m - heel_behind_ankle_m)[0]
    h_toe = terrain_height_normal(xk, zk, ankle_x_m + toe_ahead_of_ankle_m)[0]
    return h_heel + (h_toe - h_heel) * heel_behind_ankle_m / run, math.atan2(h_toe - h_heel, run)


@numba.njit(cache=True)
def downhill_reach_m(grade_rad: float) -> float:
    """How much further ahead of the hip a swing foot lands on a grade (rad, negative
    downhill) than Turkey Walking's placement asks (m): :data:`DOWNHILL_REACH_M` times
    ``-tan(grade_rad)`` downhill, 0 level and uphill. Each step down turns height into speed;
    a foot further ahead brakes it on the step, where the stance ankle alone cannot (its torque
    is bounded by the sole)."""
    down = -math.tan(grade_rad)
    return 0.2 * down if down > 0.0 else 0.0  # DOWNHILL_REACH_M


@numba.njit(cache=True)
def _next_forbidden(
    xk: np.ndarray, zk: np.ndarray, i: int, heel_m: float, toe_m: float
) -> tuple[float, float, int]:
    """From segment ``i`` on, the next interval of ankle positions a sole may not take (m):
    the risers' (segments steeper than :data:`MAX_KNOWN_SLOPE_RAD`) ``(r0 - toe, r1 + heel)``,
    overlapping ones merged; and the segment to go on from. ``(inf, inf, n)`` if none."""
    n = xk.shape[0]
    steep = RISER_RISE_PER_RUN
    lo = math.inf
    hi = math.inf
    while i < n - 1:
        x0 = xk[i]
        x1 = xk[i + 1]
        if abs(zk[i + 1] - zk[i]) > steep * (x1 - x0):
            if lo == math.inf:
                lo = x0 - toe_m
                hi = x1 + heel_m
            elif x0 - toe_m < hi:
                hi = x1 + heel_m
            else:
                break
        elif lo < math.inf and xk[i + 1] - toe_m >= hi:
            # Past the interval's end with no riser overlapping it.
            break
        i += 1
    return lo, hi, i


@numba.njit(cache=True)
def _in_gap(x_m: float, lo_m: float, hi_m: float, pad_m: float) -> float:
    """``x_m`` clamped ``pad_m`` inside the gap ``(lo_m, hi_m)`` (its middle if narrower)."""
    if hi_m - lo_m < 2.0 * pad_m:
        return 0.5 * (lo_m + hi_m)
    if x_m < lo_m + pad_m:
        return lo_m + pad_m
    if x_m > hi_m - pad_m:
        return hi_m - pad_m
    return x_m


@numba.njit(cache=True)
def tread_footholds(
    ground: np.ndarray,
    ankle_x_m: float,
    heel_behind_ankle_m: float,
    toe_ahead_of_ankle_m: float,
    pad_m: float,
    search_m: float,
) -> tuple[float, float, bool]:
    """Where a sole lies wholly on one tread, near an ankle wanted at world ``ankle_x_m``.

    A riser is a segment of the profile steeper than :data:`MAX_KNOWN_SLOPE_RAD`; the sole
    (``heel_behind_ankle_m`` behind the ankle to ``toe_ahead_of_ankle_m`` ahead) must not
    overlap one. The ankle positions it may take are the gaps between the risers' forbidden
    intervals (a riser ``[r0, r1]`` forbids ``(r0 - toe, r1 + heel)``); in a gap the foothold
    is kept ``pad_m`` inside its ends (in a gap narrower than ``2 pad_m``, its middle).

    Returns
    -------
    behind, ahead, stairs : float, float, bool
        The nearest footholds at or behind and at or ahead of ``ankle_x_m``: both the one of
        the gap ``ankle_x_m`` lies in (clamped ``pad_m`` inside it), or the ends of the
        forbidden interval it lies in, each clamped into its gap. ``stairs`` is False when no
        riser's interval comes within ``search_m`` of ``ankle_x_m``: the ground is no
        staircase there, and both are ``ankle_x_m``.
    """
    xk = ground[0]
    zk = ground[1]
    heel = heel_behind_ankle_m
    toe = toe_ahead_of_ankle_m
    i = np.searchsorted(xk, ankle_x_m - search_m - heel, side="right") - 1
    if i < 0:
        i = 0
    prev_hi = -math.inf
    lo, hi, i = _next_forbidden(xk, zk, i, heel, toe)
    while hi <= ankle_x_m:
        prev_hi = hi
        lo, hi, i = _next_forbidden(xk, zk, i, heel, toe)
    near = prev_hi > ankle_x_m - search_m or lo < ankle_x_m + search_m
    if not near:
        return ankle_x_m, ankle_x_m, False
    if ankle_x_m <= lo:
        a = _in_gap(ankle_x_m, prev_hi, lo, pad_m)
        return a, a, True
    next_lo = _next_forbidden(xk, zk, i, heel, toe)[0]
    return _in_gap(lo, prev_hi, lo, pad_m), _in_gap(hi, hi, next_lo, pad_m), True


@numba.njit(cache=True)
def next_tread_foothold(
    ground: np.ndarray,
    stance_x_m: float,
    heel_behind_ankle_m: float,
    toe_ahead_of_ankle_m: float,
    pad_m: float,
) -> float:
    """The furthest foothold on the tread after the one a stance ankle at world
    ``stance_x_m`` stands on (m; :func:`tread_footholds`' gaps, ``pad_m`` inside): one tread
    a step. Inf if no riser lies ahead."""
    xk = ground[0]
    zk = ground[1]
    heel = heel_behind_ankle_m
    toe = toe_ahead_of_ankle_m
    i = np.searchsorted(xk, stance_x_m - heel, side="right") - 1
    if i < 0:
        i = 0
    lo, hi, i = _next_forbidden(xk, zk, i, heel, toe)
    # The stance tread is the one under the ankle: a riser counts as behind it once the riser
    # starts at or behind the ankle (``lo + toe``), not once the stance toe nears it (a foot
    # rolled 1 mm into the riser's interval would otherwise skip a tread).
    while lo + toe <= stance_x_m:
        lo, hi, i = _next_forbidden(xk, zk, i, heel, toe)
    if lo == math.inf:
        return math.inf
    end = _next_forbidden(xk, zk, i, heel, toe)[0]
    return _in_gap(end, hi, end, pad_m)


@numba.njit(cache=True)
def tread_step(
    ground: np.ndarray,
    hip_x_m: float,
    hip_speed_mps: float,
    since_s: float,
    swing_time_s: float,
    end_ahead_of_hip_m: float,
    start_ahead_of_hip_m: float,
    stance_x_m: float,
    heel_behind_ankle_m: float,
    toe_ahead_of_ankle_m: float,
) -> tuple[float, float, bool]:
    """A swing's foothold on stairs and its time, chosen as the swing starts (``since_s`` into
    it): the foot wholly on a tread, and landing when the hip is where the placement wanted it.

    The placement asked for the ankle ``end_ahead_of_hip_m`` ahead of the hip as the swing ends
    at ``swing_time_s``, the hip carried on at ``hip_speed_mps``: at world ``want``. On stairs
    (:func:`tread_footholds`) the foot goes to the foothold behind or ahead of it that lies on
    a tread, :data:`TREAD_PAD_M` from its ends, and the swing ends when the hip, at its speed,
    is ``end_ahead_of_hip_m`` behind that foothold (a foothold further ahead, a longer swing):
    the speed is controlled by when the foot lands, not where. The swing's time is held
    between :data:`TREAD_MIN_SWING_S` and :data:`TREAD_MAX_SWING_S`; of the two footholds the
    one whose landing is nearer the placement's wish wins, a changed swing time counting
    :data:`TREAD_TIME_COST_MPS` m per second.

    Returns
    -------
    foot_x, swing_time, stairs : float, float, bool
        The foothold (world ankle x, m), the swing's time (s) and whether the ground is a
        staircase there (False: ``want`` and ``swing_time_s`` unchanged).
    """
    left = swing_time_s - since_s
    left = left if left > 0.0 else 0.0
    want = hip_x_m + hip_speed_mps * left + end_ahead_of_hip_m
    pad = 0.02  # TREAD_PAD_M
    behind, ahead, stairs = tread_footholds(
        ground, want, heel_behind_ankle_m, toe_ahead_of_ankle_m, pad, 0.45
    )
    if not stairs:
        return want, swing_time_s, False
    low = 0.3  # TREAD_MIN_SWING_S
    high = 0.6  # TREAD_MAX_SWING_S
    if low < since_s:
        low = since_s
    if high < low:
        high = low
    # No further than the tread after the stance foot's.
    limit = next_tread_foothold(ground, stance_x_m, heel_behind_ankle_m, toe_ahead_of_ankle_m, pad)
    best_x = limit
    best_t = low
    best_cost = math.inf
    # The hip as a linear inverted pendulum on the stance ankle.
    w = 3.5  # TREAD_PENDULUM_RATE_PER_S
    x0 = hip_x_m - stance_x_m
    a = 0.5 * (x0 + hip_speed_mps / w)
    b = 0.5 * (x0 - hip_speed_mps / w)
    for k in range(3):
        x = behind if k == 0 else ahead if k == 1 else limit
        if x > limit + 1e-9 or x < stance_x_m + 0.05:  # forward, one tread a step
            continue
        t = swing_time_s
        target = x - end_ahead_of_hip_m - stance_x_m
        if target <= x0:
            t = since_s
        elif a > 0.0:
            u = (target + math.sqrt(target * target - 4.0 * a * b)) / (2.0 * a)
            t = since_s + math.log(u) / w
        t = low if t < low else high if t > high else t
        for _ in range(3):
            # No faster than the swing can carry the foot there relative to the hip.
            u = math.exp(w * (t - since_s))
            need = abs(x - (stance_x_m + a * u + b / u) - start_ahead_of_hip_m) / 1.2
            if need <= t:  # TREAD_SWING_SPEED_MPS
                break
            t = need if need < high else high
        u = math.exp(w * (t - since_s))
        miss = x - (stance_x_m + a * u + b / u + end_ahead_of_hip_m)
        cost = abs(miss) + 0.1 * abs(t - swing_time_s)  # TREAD_TIME_COST_MPS
        if cost < best_cost:
            best_cost = cost
            best_x = x
            best_t = t
    return best_x, best_t, True


@numba.njit(cache=True)
def landing_end_m(
    landing_height_m: float,
    ankle_above_sole_m: float,
    end_below_sole_m: float,
    hip_height_at_end_m: float,
) -> float:
    """Where the swing's ankle trajectory ends above the hip (m, negative), given in the world:
    the ankle its height above the sole over the ground it lands on (``landing_height_m``,
    the sole's line there, :func:`sole_chord`), ``end_below_sole_m`` lower so that the foot
    reaches for it, below the hip's height ``hip_height_at_end_m`` (world, m) as the swing
    ends. Unlike the blind end (the set point's height below the hip), it does not lean on the
    hip being where the height spring wants it: a hip still high above a lower tread, or low
    before a higher one, does not leave the foot in the air or push it into the riser."""
    return landing_height_m + ankle_above_sole_m - end_below_sole_m - hip_height_at_end_m


@numba.njit(cache=True)
def hip_above_ground_m(hip_above_sole_m: float, hip_ahead_of_ankle_m: float, slope: float) -> float:
    """The hip above the ground under it (m), seen from a stance foot on a slope: the hip's
    height above the sole less the ground's rise, ``tan(slope)`` times the hip's lead over the
    ankle (the ground under the hip is higher uphill)."""
    return hip_above_sole_m - math.tan(slope) * hip_ahead_of_ankle_m


@numba.njit(cache=True)
def slope_crouch_m(slope: float, run_m: float) -> float:
    """How much lower the hip is held on ``slope`` (rad) than on level ground (m):
    ``|tan(slope)| run_m``, so that a foot ``run_m`` from the hip on the lower side of the slope
    is as far below the hip as on level ground (the legs' reach, downhill ahead and uphill
    behind)."""
    return abs(math.tan(slope)) * run_m


@numba.njit(cache=True)
def slope_rise_m(slope: float, run_m: float) -> float:
    """How much the ground rises over ``run_m`` (m) along ``slope`` (rad)."""
    return math.tan(slope) * run_m


@numba.njit(cache=True)
def slope_frame_forces(normal_force_n: float, horizontal_force_n: float, slope: float):
    """The ground's force on a foot, given in the world (vertical ``normal_force_n``,
    horizontal ``horizontal_force_n``, N), in the frame of a sole lying on ``slope`` (rad):
    (along its normal, along it forward), the forces the sole's centre-of-pressure interval
    (:func:`biped.control.ankle.sole_interval_nm`) balances."""
    c = math.cos(slope)
    s = math.sin(slope)
    return normal_force_n * c - horizontal_force_n * s, horizontal_force_n * c + normal_force_n * s


@numba.njit(cache=True)
def swing_floor_m(
    ground: np.ndarray,
    ankle_x_m: float,
    heel_behind_ankle_m: float,
    toe_ahead_of_ankle_m: float,
    ankle_above_sole_m: float,
    sole_slope: float,
    lift_m: float,
) -> float:
    """The lowest the swing ankle may go (world height, m): a sole tilted by ``sole_slope``
    (rad) ``lift_m`` above the ground all along it and :data:`SWING_LOOKAHEAD_M` ahead of its
    toe (the profile and the sole are straight between knots: the ends and the knots between
    decide), plus the ankle's height above its sole (:func:`swing_floor_ahead_m`)."""
    return swing_floor_ahead_m(
        ground,
        ankle_x_m,
        heel_behind_ankle_m,
        toe_ahead_of_ankle_m,
        ankle_above_sole_m,
        sole_slope,
        lift_m,
        SWING_LOOKAHEAD_M,
    )


@numba.njit(cache=True)
def tread_lookahead_m(foot_x_m: float, ankle_x_m: float) -> float:
    """How far ahead of its toe a swing to a tread foothold at world ``foot_x_m`` looks for a
    rise, its ankle at world ``ankle_x_m`` (m): :data:`SWING_LOOKAHEAD_M`, but no further than
    the toe will land. A foot over its foothold at a tread's far end does not see the next
    riser, whose floor would hold it hovering above its own tread until the swing ends."""
    ahead = foot_x_m - ankle_x_m
    if ahead < 0.0:
        return 0.0
    return SWING_LOOKAHEAD_M if ahead > SWING_LOOKAHEAD_M else ahead


@numba.njit(cache=True)
def swing_floor_ahead_m(
    ground: np.ndarray,
    ankle_x_m: float,
    heel_behind_ankle_m: float,
    toe_ahead_of_ankle_m: float,
    ankle_above_sole_m: float,
    sole_slope: float,
    lift_m: float,
    lookahead_m: float,
) -> float:
    """:func:`swing_floor_m` looking ``lookahead_m`` ahead of the toe (m)."""
    xk = ground[0]
    zk = ground[1]
    t = math.tan(sole_slope)
    x0 = ankle_x_m - heel_behind_ankle_m
    x1 = ankle_x_m + toe_ahead_of_ankle_m + lookahead_m
    top = terrain_height_normal(xk, zk, x0)[0] - t * (x0 - ankle_x_m)
    end = terrain_height_normal(xk, zk, x1)[0] - t * (x1 - ankle_x_m)
    if end > top:
        top = end
    n = xk.shape[0]
    i = np.searchsorted(xk, x0, side="right")  # the first knot beyond x0
    while i < n and xk[i] < x1:
        h = zk[i] - t * (xk[i] - ankle_x_m)
        if h > top:
            top = h
        i += 1
    return top + ankle_above_sole_m + lift_m


@numba.njit(cache=True)
def ground_view(
    ground: np.ndarray,
    knowledge: int,
    ankle_x_m: float,
    hip_x_m: float,
    hip_above_sole_m: float,
    heel_behind_ankle_m: float,
    toe_ahead_of_ankle_m: float,
    crouch_run_m: float,
    smooth_height_m: float,
    smooth_slope: float,
) -> tuple[float, float, float, float]:
    """What a stance foot at world ``ankle_x_m`` tells the height spring of a hip at world
    ``hip_x_m``, ``hip_above_sole_m`` above the sole, under the terrain knowledge's code
    ``knowledge``: (the slope under the foot, the hip above the ground under it (m), the slope
    the spring follows, the crouch (m)). Without knowledge (0, ``hip_above_sole_m``, 0, 0); with
    ``"local-slope"`` (1) the ground extrapolated along the foot's slope
    (:func:`hip_above_ground_m`); with ``"next-step"`` (2) the map smoothed over a step,
    ``smooth_height_m`` and ``smooth_slope`` (:func:`smooth_ground` at the hip)."""
    if knowledge == 0:
        return 0.0, hip_above_sole_m, 0.0, 0.0
    slope = known_slope_rad(ground, ankle_x_m)
    if knowledge == 1:
        above = hip_above_ground_m(hip_above_sole_m, hip_x_m - ankle_x_m, slope)
        return slope, above, slope, slope_crouch_m(slope, crouch_run_m)
    under = sole_chord(ground, ankle_x_m, heel_behind_ankle_m, toe_ahead_of_ankle_m)[0]
    above = hip_above_sole_m + under - smooth_height_m
    return slope, above, smooth_slope, slope_crouch_m(smooth_slope, crouch_run_m)


#: The laws as plain Python (each one's ``py_func``), for the readable Python ticks.
python = SimpleNamespace(
    known_slope_rad=known_slope_rad.py_func,
    hip_above_ground_m=hip_above_ground_m.py_func,
    ground_mean_m=ground_mean_m.py_func,
    downhill_reach_m=downhill_reach_m.py_func,
    ground_view=ground_view.py_func,
    landing_end_m=landing_end_m.py_func,
    smooth_ground=smooth_ground.py_func,
    slope_crouch_m=slope_crouch_m.py_func,
    sole_chord=sole_chord.py_func,
    slope_rise_m=slope_rise_m.py_func,
    slope_frame_forces=slope_frame_forces.py_func,
    swing_floor_m=swing_floor_m.py_func,
    swing_floor_ahead_m=swing_floor_ahead_m.py_func,
    tread_lookahead_m=tread_lookahead_m.py_func,
    tread_footholds=tread_footholds.py_func,
    tread_step=tread_step.py_func,
    next_tread_foothold=next_tread_foothold.py_func,
)

__all__ = [
    "MAX_KNOWN_SLOPE_RAD",
    "RISER_RISE_PER_RUN",
    "GROUND_WINDOW_M",
    "SWING_LOOKAHEAD_M",
    "TERRAIN_KNOWLEDGE",
    "DOWNHILL_REACH_M",
    "downhill_reach_m",
    "landing_end_m",
    "ground_knots",
    "hip_above_ground_m",
    "knowledge_code",
    "known_slope_rad",
    "python",
    "ground_mean_m",
    "ground_view",
    "smooth_ground",
    "slope_crouch_m",
    "sole_chord",
    "slope_frame_forces",
    "slope_rise_m",
    "swing_floor_m",
    "swing_floor_ahead_m",
    "tread_lookahead_m",
    "tread_footholds",
    "tread_step",
    "next_tread_foothold",
    "TREAD_PAD_M",
    "TREAD_MIN_SWING_S",
    "TREAD_MAX_SWING_S",
    "TREAD_TIME_COST_MPS",
    "TREAD_SWING_SPEED_MPS",
    "TREAD_X_LEAD",
    "TREAD_PENDULUM_RATE_PER_S",
]
