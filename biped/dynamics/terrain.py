"""Terrain: a height field z = h(x) with its normal, piecewise linear along the walking direction.

One representation serves every terrain the package walks on: a list of knots (x_i, z_i) joined by
straight segments, extended beyond the first and last knot by the end segments' slopes. Flat
ground, a constant slope, random slopes and stairs are all knot lists. Stairs get risers of a
small finite run (``riser_run_m``), whose steep normal pushes a toe that hits a riser backwards.

The height does not depend on y; the normal lies in the x-z plane.

A :class:`TerrainSpec` is a terrain as the command line and the configs name it
(:func:`parse_terrain_spec`): ``flat``, ``slope:RAD``, ``random-slopes:MAX_RAD`` or
``stairs:RISE_M:TREAD_M``. Every one is flat near the start (x = 0), where trials begin with both
feet on z = 0: a slope starts at x = 1 m, random slopes at 2 m, stairs at 1 m, each running
:data:`SPEC_LENGTH_M` metres. :meth:`TerrainSpec.make` builds the terrain; random slopes draw
their angles from the generator it is given, so a seeded run draws the same ground again.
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

    def slope_rad(self, x_m: float) -> float:
        """Slope of the profile at ``x_m`` (rad, positive where it rises in +x)."""
        _, nx, nz = terrain_height_normal(self.x_m, self.z_m, float(x_m))
        return math.atan2(-nx, nz)

    def normal(self, x_m: float) -> np.ndarray:
        """Unit outward normal at ``x_m``, shape (3,)."""
        _, nx, nz = terrain_height_normal(self.x_m, self.z_m, float(x_m))
        return np.array([nx, 0.0, nz])


def flat(height_m: float = 0.0) -> Terrain:
    """Level ground at ``height_m``."""
    return Terrain(np.array([0.0, 1.0]), np.array([height_m, height_m]), name="flat")


def slope(angle_rad: float, height_m: float = 0.0, start_m: float | None = None) -> Terrain:
    """A constant slope, rising in +x for a positive angle, passing through (0, height_m).

    With ``start_m``, flat at ``height_m`` until x = ``start_m``, the slope after it.
    """
    if not math.isfinite(angle_rad) or abs(angle_rad) >= math.pi / 2:
        raise ValueError(f"slope angle_rad must be in (-pi/2, pi/2), got {angle_rad!r}")
    if start_m is None:
        return Terrain(
            np.array([0.0, 1.0]),
            np.array([height_m, height_m + math.tan(angle_rad)]),
            name="slope",
        )
    return Terrain(
        np.array([start_m - 1.0, start_m, start_m + 1.0]),
        np.array([height_m, height_m, height_m + math.tan(angle_rad)]),
        name="slope",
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


#: How far a terrain of a :class:`TerrainSpec` runs beyond its flat start (m): more than a
#: 100 s walk at the fastest speed a trial allows (1.3 m/s).
SPEC_LENGTH_M = 200.0
#: Where a spec's slope and stairs begin (m); random slopes begin at 2 m (:func:`random_slopes`).
SPEC_START_M = 1.0
#: The forms of a terrain spec.
TERRAIN_SPEC_FORMS = ("flat", "slope:RAD", "random-slopes:MAX_RAD", "stairs:RISE_M:TREAD_M")


@dataclass(frozen=True)
class TerrainSpec:
    """A terrain by name and numbers, as ``--terrain`` and a config's ``terrain`` give it.

    Attributes
    ----------
    kind : str
        "flat", "slope", "random-slopes" or "stairs".
    angle_rad : float
        The slope's angle (rad, positive uphill), or the largest random slope's.
    rise_m, tread_m : float
        A stair's rise (m, negative: steps down) and tread (m).
    """

    kind: str = "flat"
    angle_rad: float = 0.0
    rise_m: float = 0.0
    tread_m: float = 0.0

    @property
    def random(self) -> bool:
        """Whether :meth:`make` draws from its generator (a new ground every time)."""
        return self.kind == "random-slopes"

    @property
    def text(self) -> str:
        """The spec's canonical text, what :func:`parse_terrain_spec` reads back."""
        if self.kind == "slope":
            return f"slope:{self.angle_rad!r}"
        if self.kind == "random-slopes":
            return f"random-slopes:{self.angle_rad!r}"
        if self.kind == "stairs":
            return f"stairs:{self.rise_m!r}:{self.tread_m!r}"
        return "flat"

    def make(self, rng: np.random.Generator | None = None) -> Terrain:
        """The terrain; random slopes draw their angles from ``rng`` (required for them)."""
        if self.kind == "slope":
            return slope(self.angle_rad, start_m=SPEC_START_M)
        if self.kind == "random-slopes":
            if rng is None:
                raise ValueError(
                    "random-slopes terrain needs a numpy.random.Generator to draw from"
                )
            return random_slopes(rng, self.angle_rad, length_m=SPEC_LENGTH_M)
        if self.kind == "stairs":
            n_steps = int(math.ceil(SPEC_LENGTH_M / self.tread_m))
            return steps(self.rise_m, self.tread_m, n_steps, start_m=SPEC_START_M)
        return flat()


#: The steepest slope a spec may name (rad): beyond it no foot holds with the default friction.
MAX_SPEC_ANGLE_RAD = 0.5
#: The tallest stair a spec may name, up or down (m).
MAX_SPEC_RISE_M = 0.3
#: The narrowest tread a spec may name (m): a foot is 0.23 m long.
MIN_SPEC_TREAD_M = 0.05


def parse_terrain_spec(text: str, name: str = "terrain") -> TerrainSpec:
    """The :class:`TerrainSpec` of ``text``: one of :data:`TERRAIN_SPEC_FORMS`.

    ``slope:RAD`` takes |RAD| <= 0.5 (positive uphill); ``random-slopes:MAX_RAD`` 0 <= MAX_RAD <=
    0.5; ``stairs:RISE_M:TREAD_M`` |RISE_M| <= 0.3 (negative: steps down) and TREAD_M >= 0.05.

    Raises
    ------
    ValueError
        Naming ``name``, the forms and the allowed ranges, for anything else.
    """
    forms = ", ".join(TERRAIN_SPEC_FORMS)
    if not isinstance(text, str):
        raise ValueError(f"{name} must be a string, one of {forms}; got {text!r}")
    kind, *numbers = text.strip().split(":")
    arity = {"flat": 0, "slope": 1, "random-slopes": 1, "stairs": 2}
    if kind not in arity or len(numbers) != arity[kind]:
        raise ValueError(f"{name} must be one of {forms}; got {text!r}")
    try:
        values = [float(x) for x in numbers]
    except ValueError:
        raise ValueError(f"{name} {text!r}: the numbers of {kind} must be numbers") from None
    if not all(math.isfinite(x) for x in values):
        raise ValueError(f"{name} {text!r}: the numbers of {kind} must be finite")
    if kind == "slope":
        if abs(values[0]) > MAX_SPEC_ANGLE_RAD:
            raise ValueError(f"{name} {text!r}: RAD must be in [-0.5, 0.5] rad")
        return TerrainSpec("slope", angle_rad=values[0])
    if kind == "random-slopes":
        if not 0.0 <= values[0] <= MAX_SPEC_ANGLE_RAD:
            raise ValueError(f"{name} {text!r}: MAX_RAD must be in [0, 0.5] rad")
        return TerrainSpec("random-slopes", angle_rad=values[0])
    if kind == "stairs":
        rise, tread = values
        if abs(rise) > MAX_SPEC_RISE_M:
            raise ValueError(f"{name} {text!r}: RISE_M must be in [-0.3, 0.3] m")
        if tread < MIN_SPEC_TREAD_M:
            raise ValueError(f"{name} {text!r}: TREAD_M must be at least 0.05 m")
        return TerrainSpec("stairs", rise_m=rise, tread_m=tread)
    return TerrainSpec()
