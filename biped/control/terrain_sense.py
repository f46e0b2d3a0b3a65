"""What a Turkey Walking controller knows of the ground, and the laws that use it.

The controller's option ``terrain_knowledge`` (:data:`TERRAIN_KNOWLEDGE`) says how much of the
terrain's profile (:class:`biped.dynamics.terrain.Terrain`) the tick may read:

- ``"none"`` (the default): nothing. Heights are measured from the stance sole, the swing ends
  at the standing sole height below the hip, the foot lands level. Flat-ground walking is this.
- ``"local-slope"``: the slope under each foot (:func:`known_slope_rad`, at the ankle, clipped
  to :data:`MAX_KNOWN_SLOPE_RAD`), nothing of where the ground is. The height spring measures
  the hip above the ground under the hip, extrapolated along the stance foot's slope
  (:func:`hip_above_ground_m`); the swing ends on that slope (:func:`slope_rise_m`) with the
  sole pitched to it; the stance ankle's centre-of-pressure interval is taken in the slope's
  frame (:func:`slope_frame_forces`).
- ``"next-step"``: the profile itself, as a map with the robot on it: what ``local-slope``
  knows, and the ground where the swing foot will land (the highest point under the sole there,
  :func:`ground_max_m`) and under its way; the swing ends on that ground with the sole pitched
  to its slope, and keeps the sole above the highest ground under and ahead of it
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
#: How far ahead of the toe the swing's floor looks for a rise (m): the foot starts to lift
#: before its toe reaches a riser.
SWING_LOOKAHEAD_M = 0.08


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
    """The slope of the ground at ``x_m`` (rad, positive uphill), clipped to
    +-:data:`MAX_KNOWN_SLOPE_RAD`."""
    _, nx, nz = terrain_height_normal(ground[0], ground[1], x_m)
    s = math.atan2(-nx, nz)
    limit = 0.5  # MAX_KNOWN_SLOPE_RAD
    return -limit if s < -limit else limit if s > limit else s


@numba.njit(cache=True)
def ground_height_m(ground: np.ndarray, x_m: float) -> float:
    """The ground's height at ``x_m`` (m)."""
    return terrain_height_normal(ground[0], ground[1], x_m)[0]


@numba.njit(cache=True)
def ground_max_m(ground: np.ndarray, x0_m: float, x1_m: float) -> float:
    """The highest ground over ``[x0_m, x1_m]`` (m): the ends and every knot between (the
    profile is linear between knots)."""
    xk = ground[0]
    zk = ground[1]
    h = terrain_height_normal(xk, zk, x0_m)[0]
    h1 = terrain_height_normal(xk, zk, x1_m)[0]
    if h1 > h:
        h = h1
    n = xk.shape[0]
    lo = 0
    hi = n
    while lo < hi:  # the first knot beyond x0
        mid = (lo + hi) // 2
        if xk[mid] <= x0_m:
            lo = mid + 1
        else:
            hi = mid
    i = lo
    while i < n and xk[i] < x1_m:
        if zk[i] > h:
            h = zk[i]
        i += 1
    return h


@numba.njit(cache=True)
def hip_above_ground_m(hip_above_sole_m: float, hip_ahead_of_ankle_m: float, slope: float) -> float:
    """The hip above the ground under it (m), seen from a stance foot on a slope: the hip's
    height above the sole less the ground's rise, ``tan(slope)`` times the hip's lead over the
    ankle (the ground under the hip is higher uphill)."""
    return hip_above_sole_m - math.tan(slope) * hip_ahead_of_ankle_m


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
    lift_m: float,
) -> float:
    """The lowest the swing ankle may go (world height, m): ``lift_m`` above the highest ground
    under its sole and :data:`SWING_LOOKAHEAD_M` ahead of the toe, plus the ankle's height
    above its sole."""
    top = ground_max_m(
        ground, ankle_x_m - heel_behind_ankle_m, ankle_x_m + toe_ahead_of_ankle_m + 0.08
    )
    return top + ankle_above_sole_m + lift_m


#: The laws as plain Python (each one's ``py_func``), for the readable Python ticks.
python = SimpleNamespace(
    known_slope_rad=known_slope_rad.py_func,
    ground_height_m=ground_height_m.py_func,
    ground_max_m=ground_max_m.py_func,
    hip_above_ground_m=hip_above_ground_m.py_func,
    slope_rise_m=slope_rise_m.py_func,
    slope_frame_forces=slope_frame_forces.py_func,
    swing_floor_m=swing_floor_m.py_func,
)

__all__ = [
    "MAX_KNOWN_SLOPE_RAD",
    "SWING_LOOKAHEAD_M",
    "TERRAIN_KNOWLEDGE",
    "ground_height_m",
    "ground_knots",
    "ground_max_m",
    "hip_above_ground_m",
    "knowledge_code",
    "known_slope_rad",
    "python",
    "slope_frame_forces",
    "slope_rise_m",
    "swing_floor_m",
]
