"""Terrain: a height field z = h(x) with its normal, piecewise linear along the walking direction.

One representation serves every terrain the package walks on: a list of knots (x_i, z_i) joined by
straight segments, extended beyond the first and last knot by the end segments' slopes. Flat
ground, a constant slope, random slopes and stairs are all knot lists. Stairs get risers of a
small finite run (``riser_run_m``), whose steep normal pushes a toe that hits a riser backwards.

The height does not depend on y; the normal lies in the x-z plane.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba
import numpy as np


@dataclass(frozen=True)
class Terrain:
    """A piecewise-linear height profile z = h(x).

    Attributes
    ----------
    x_m : numpy.ndarray
        Shape (n,), strictly increasing knot positions (m), n >= 2.
    z_m : numpy.ndarray
        Shape (n,), knot heights (m).
    name : str
        What it is, for reports.
    """

    x_m: np.ndarray
    z_m: np.ndarray
    name: str = field(default="profile")

    def __post_init__(self) -> None:
        x = np.ascontiguousarray(self.x_m, dtype=float)
        z = np.ascontiguousarray(self.z_m, dtype=float)
        if x.ndim != 1 or x.shape != z.shape or x.size < 2:
            raise ValueError(
                f"Terrain.x_m and z_m must be 1-D of equal length >= 2, got {x.shape} and {z.shape}"
            )
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(z))):
            raise ValueError("Terrain.x_m and z_m must be finite")
        if np.any(np.diff(x) <= 0.0):
            raise ValueError("Terrain.x_m must be strictly increasing")
        object.__setattr__(self, "x_m", x)
        object.__setattr__(self, "z_m", z)

    @property
    def knots(self) -> np.ndarray:
        """Shape (2, n): the knots' x (row 0) and z (row 1), the layout the kernels take (m)."""
        return np.vstack([self.x_m, self.z_m])

    def height_m(self, x_m: float) -> float:
        """Terrain height at ``x_m`` (m)."""
        return terrain_height_normal(self.x_m, self.z_m, float(x_m))[0]

    def normal(self, x_m: float) -> np.ndarray:
        """Unit outward normal at ``x_m``, shape (3,)."""
        _, nx, nz = terrain_height_normal(self.x_m, self.z_m, float(x_m))
        return np.array([nx, 0.0, nz])


def flat(height_m: float = 0.0) -> Terrain:
    """Level ground at ``height_m``."""
    return Terrain(np.array([0.0, 1.0]), np.array([height_m, height_m]), name="flat")


def slope(angle_rad: float, height_m: float = 0.0) -> Terrain:
    """A constant slope, rising in +x for a positive angle, passing through (0, height_m)."""
    if not math.isfinite(angle_rad) or abs(angle_rad) >= math.pi / 2:
        raise ValueError(f"slope angle_rad must be in (-pi/2, pi/2), got {angle_rad!r}")
    return Terrain(
        np.array([0.0, 1.0]), np.array([height_m, height_m + math.tan(angle_rad)]), name="slope"
    )


def random_slopes(
    rng: np.random.Generator,
    max_angle_rad: float,
    segment_length_m: float = 1.0,
    length_m: float = 200.0,
    flat_start_m: float = 2.0,
) -> Terrain:
    """Flat for ``flat_start_m``, then segments of random slope in [-max, max]."""
    if not 0.0 <= max_angle_rad < math.pi / 2:
        raise ValueError(f"max_angle_rad must be in [0, pi/2), got {max_angle_rad!r}")
    if segment_length_m <= 0.0 or length_m <= flat_start_m:
        raise ValueError("segment_length_m must be positive and length_m > flat_start_m")
    n = int(math.ceil((length_m - flat_start_m) / segment_length_m))
    angles = rng.uniform(-max_angle_rad, max_angle_rad, size=n)
    x = np.concatenate(
        [[-1.0, flat_start_m], flat_start_m + segment_length_m * np.arange(1, n + 1)]
    )
    z = np.concatenate([[0.0, 0.0], np.cumsum(segment_length_m * np.tan(angles))])
    return Terrain(np.append(x, x[-1] + 1.0), np.append(z, z[-1]), name="random-slopes")


def steps(
    rise_m: float,
    run_m: float,
    n_steps: int,
    start_m: float = 1.0,
    riser_run_m: float = 0.002,
) -> Terrain:
    """A staircase: flat until ``start_m``, then ``n_steps`` steps up (negative rise: down)."""
    if run_m <= riser_run_m or riser_run_m <= 0.0 or n_steps < 1:
        raise ValueError("steps need run_m > riser_run_m > 0 and n_steps >= 1")
    x = [start_m - 1.0]
    z = [0.0]
    for i in range(n_steps):
        x0 = start_m + i * run_m
        x += [x0, x0 + riser_run_m]
        z += [i * rise_m, (i + 1) * rise_m]
    x.append(start_m + n_steps * run_m)
    z.append(n_steps * rise_m)
    x.append(x[-1] + 1.0)
    z.append(z[-1])
    return Terrain(np.array(x), np.array(z), name="steps")


@numba.njit(cache=True, inline="always")
def terrain_height_normal(x_knots: np.ndarray, z_knots: np.ndarray, x: float):
    """Height and unit normal (nx, nz) of the profile at ``x``.

    The segment is found by bisection; beyond the ends the end segments extend.
    """
    n = x_knots.shape[0]
    lo = 0
    hi = n - 1
    if x <= x_knots[0]:
        hi = 1
    elif x >= x_knots[n - 1]:
        lo = n - 2
    else:
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if x_knots[mid] <= x:
                lo = mid
            else:
                hi = mid
    lo = min(lo, n - 2)
    hi = lo + 1
    dzdx = (z_knots[hi] - z_knots[lo]) / (x_knots[hi] - x_knots[lo])
    h = z_knots[lo] + dzdx * (x - x_knots[lo])
    inv = 1.0 / math.sqrt(1.0 + dzdx * dzdx)
    return h, -dzdx * inv, inv
