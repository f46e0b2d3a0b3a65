"""Terrain: a height field z = h(x) with its normal, piecewise linear along the walking direction.

One representation serves every terrain the package walks on: a list of knots (x_i, z_i) joined by
straight segments, extended beyond the first and last knot by the end segments' slopes. Flat
ground, a constant slope, random slopes and stairs are all knot lists. Stairs get risers of a
small finite run (``riser_run_m``, 2 mm): near-vertical faces.

The ground is the region under the profile. The contact law's depth and normal
(:func:`terrain_depth_normal`) are the height field's, ``(h(x) - z) n_z`` along the normal of the
segment under the point, except near a riser, where a point in contact keeps the surface its
contact anchor lies on (the one it touched down on) while it stays within that surface's extent,
and otherwise gets the nearest point of the profile: a toe or heel corner that has slid past a
riser's face is pushed back out through the face (horizontally), by its distance to the face, not
up through the tread above it, and a toe standing on a tread near its edge is held up by the
tread, not pushed off the edge through the face.

The height does not depend on y; the normal lies in the x-z plane.

A :class:`TerrainSpec` is a terrain as the command line and the configs name it
(:func:`parse_terrain_spec`): ``flat``, ``slope:RAD``, ``random-slopes:MAX_RAD``,
``stairs:RISE_M:TREAD_M``, ``random-stairs:RISE_M:TREAD_M`` or ``mixed:MAX_RAD:RISE_M:TREAD_M``,
where a stair's RISE_M and TREAD_M may each be a range ``LO..HI`` drawn anew for every course.
Every one is flat near the start (x = 0), where trials begin with both feet on z = 0: a slope
starts at x = 1 m, random slopes and the random courses at 2 m, stairs at 1 m, each running
:data:`SPEC_LENGTH_M` metres. :meth:`TerrainSpec.make` builds the terrain; random slopes, stairs
of a drawn rise or tread and the random courses draw from the generator it is given, so a
seeded run draws the same ground again.

A random course (:func:`random_course`) is flights of stairs, up or down, with a flat landing
after each (``random-stairs``), or flights and stretches of random slope in a random order
(``mixed``).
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


#: A flight of a random course has this many steps, drawn uniformly (inclusive).
FLIGHT_STEPS = (3, 8)
#: A stretch of random slope of a mixed course has this many 1 m segments, drawn (inclusive).
SLOPE_SEGMENTS = (2, 5)
#: The flat landing after every flight and stretch of a random course (m).
LANDING_M = 1.0


def random_course(
    rng: np.random.Generator,
    rise_m: tuple[float, float],
    tread_m: tuple[float, float],
    max_angle_rad: float | None = None,
    length_m: float = 200.0,
    flat_start_m: float = 2.0,
    riser_run_m: float = 0.002,
) -> Terrain:
    """A random course: flat for ``flat_start_m``, then sections until ``length_m``.

    Each section is a flight of stairs or, when ``max_angle_rad`` is given, with probability
    1/2 a stretch of random slope; a flat landing of :data:`LANDING_M` follows it. A flight has
    :data:`FLIGHT_STEPS` steps, goes up or down with probability 1/2, and draws one rise
    magnitude uniform in ``rise_m`` (m, 0 <= low <= high) and one tread uniform in ``tread_m``
    (m) for all its steps; a stretch has :data:`SLOPE_SEGMENTS` segments of 1 m, each of a slope
    uniform in [-max_angle_rad, max_angle_rad]. Draws come from ``rng`` in that order.
    """
    if not 0.0 <= rise_m[0] <= rise_m[1]:
        raise ValueError(f"rise_m must be (low, high) with 0 <= low <= high, got {rise_m!r}")
    if not riser_run_m < tread_m[0] <= tread_m[1]:
        raise ValueError(f"tread_m must be (low, high) with {riser_run_m} < low <= high")
    if max_angle_rad is not None and not 0.0 <= max_angle_rad < math.pi / 2:
        raise ValueError(f"max_angle_rad must be in [0, pi/2), got {max_angle_rad!r}")
    x, z = [-1.0, flat_start_m], [0.0, 0.0]
    while x[-1] < length_m:
        if max_angle_rad is not None and rng.random() < 0.5:
            n = int(rng.integers(SLOPE_SEGMENTS[0], SLOPE_SEGMENTS[1] + 1))
            for angle in rng.uniform(-max_angle_rad, max_angle_rad, size=n):
                x.append(x[-1] + 1.0)
                z.append(z[-1] + math.tan(angle))
        else:
            n = int(rng.integers(FLIGHT_STEPS[0], FLIGHT_STEPS[1] + 1))
            sign = 1.0 if rng.random() < 0.5 else -1.0
            rise = sign * float(rng.uniform(rise_m[0], rise_m[1]))
            tread = float(rng.uniform(tread_m[0], tread_m[1]))
            for _ in range(n):
                x += [x[-1] + riser_run_m, x[-1] + tread]
                z += [z[-1] + rise, z[-1] + rise]
        x.append(x[-1] + LANDING_M)
        z.append(z[-1])
    x.append(x[-1] + 1.0)
    z.append(z[-1])
    return Terrain(np.array(x), np.array(z), name="course")


@numba.njit(cache=True, inline="always")
def _segment_index(x_knots: np.ndarray, x: float) -> int:
    """The index ``i`` of the segment [x_i, x_i+1] that holds ``x``, by bisection; beyond the
    ends the end segments (0 and n - 2)."""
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
    return min(lo, n - 2)


@numba.njit(cache=True, inline="always")
def terrain_height_normal(x_knots: np.ndarray, z_knots: np.ndarray, x: float):
    """Height and unit normal (nx, nz) of the profile at ``x``.

    The segment is found by bisection; beyond the ends the end segments extend.
    """
    lo = _segment_index(x_knots, x)
    hi = lo + 1
    dzdx = (z_knots[hi] - z_knots[lo]) / (x_knots[hi] - x_knots[lo])
    h = z_knots[lo] + dzdx * (x - x_knots[lo])
    inv = 1.0 / math.sqrt(1.0 + dzdx * dzdx)
    return h, -dzdx * inv, inv


#: A segment of the profile steeper than this (rad) is a riser for the contact law
#: (:func:`terrain_depth_normal`): near one, the depth is the distance to the profile, not the
#: height field's. 45 deg: above every slope a spec may name (0.5 rad, 28.6 deg), below a riser
#: of 2 mm run and any rise over 2 mm. (The controller's own riser threshold,
#: ``biped.control.terrain_sense.MAX_KNOWN_SLOPE_RAD``, is 0.5 rad; both split the same terrains.)
RISER_MIN_SLOPE_RAD = math.pi / 4
_RISER_MIN_DZDX = math.tan(RISER_MIN_SLOPE_RAD)


@numba.njit(cache=True, inline="always")
def _is_riser(x_knots: np.ndarray, z_knots: np.ndarray, k: int) -> bool:
    """Whether segment ``k`` is steeper than :data:`RISER_MIN_SLOPE_RAD`."""
    return abs(z_knots[k + 1] - z_knots[k]) > _RISER_MIN_DZDX * (x_knots[k + 1] - x_knots[k])


@numba.njit(cache=True, inline="always")
def _segments_within(x_knots: np.ndarray, lo: int, x: float, reach: float):
    """The first and last segment overlapping [x - reach, x + reach], from ``lo``, the one
    holding ``x`` (the end segments extend beyond the last knots)."""
    n = x_knots.shape[0]
    first = lo
    while first > 0 and x_knots[first] >= x - reach:
        first -= 1
    last = lo
    while last < n - 2 and x_knots[last + 1] <= x + reach:
        last += 1
    return first, last


@numba.njit(cache=True, inline="always")
def _nearest_point(
    x_knots: np.ndarray, z_knots: np.ndarray, px: float, pz: float, first: int, last: int
):
    """The segment among ``first..last`` with the point of the profile nearest (px, pz), and
    the offset (dx, dz) from (px, pz) to that point and its square length; the first of equals."""
    n = x_knots.shape[0]
    best = math.inf
    bk = first
    bx = 0.0
    bz = 0.0
    for k in range(first, last + 1):
        x0 = x_knots[k]
        z0 = z_knots[k]
        ex = x_knots[k + 1] - x0
        ez = z_knots[k + 1] - z0
        t = ((px - x0) * ex + (pz - z0) * ez) / (ex * ex + ez * ez)
        if t < 0.0 and k > 0:
            t = 0.0
        elif t > 1.0 and k < n - 2:
            t = 1.0
        dx = x0 + t * ex - px
        dz = z0 + t * ez - pz
        d2 = dx * dx + dz * dz
        if d2 < best:
            best = d2
            bk = k
            bx = dx
            bz = dz
    return bk, bx, bz, best


@numba.njit(cache=True, inline="always")
def terrain_depth_normal(
    x_knots: np.ndarray,
    z_knots: np.ndarray,
    px: float,
    pz: float,
    ax: float,
    az: float,
    in_contact: int,
):
    """Penetration depth of the point (px, pz) into the ground and the unit normal (nx, nz)
    along which the ground pushes it out: the contact law's geometry.

    ``(ax, az)`` is the point's contact anchor and ``in_contact`` its contact flag (1 if it was
    on the ground at the previous step), as :func:`~biped.dynamics.contact.contact_force` keeps
    them; read only near a riser. The anchor lies on the surface the point touched down on
    (:func:`~biped.dynamics.contact.contact_force` puts it at touchdown where the point met the
    surface and drags it along that surface when the point slips).

    First the height field's answer: ``depth = (h(px) - pz) n_z`` with the normal of the
    segment under the point, the distance to that segment's line. A point above the profile
    (depth <= 0) gets it and nothing more is computed, as cheap as :func:`terrain_height_normal`.

    A point in the ground is at most the vertical gap ``g = h(px) - pz`` from the surface, so
    its nearest surface point lies on a segment overlapping [px - g, px + g]. The point is near a
    riser if one of those segments is a riser (steeper than :data:`RISER_MIN_SLOPE_RAD`), or if
    it is in contact and the segment under its anchor is one (it came in through a riser's face).
    Near a riser:

    - the **tracked surface** (feature tracking): in contact, the segment nearest the anchor is
      the surface the point came in through. If the point's perpendicular foot on it lies within
      the segment (the end segments extend beyond the last knots), the depth is the distance to
      that segment's line and the normal is the segment's (exactly the height field's answer
      when it is the segment under the point);
    - otherwise (at touchdown, or the point slid off its surface's extent: round a concave
      corner, back off an edge), the depth is the distance to the nearest point of the segments
      within ``g`` (each one's closest point, clamped to its ends) and the normal points from the
      point to it. At touchdown the point is a fraction of a millimetre deep, so the nearest
      surface is the one it came in through.

    So a foot corner that came in through a riser's face is pushed back out through the face by
    its distance to it, not up by its 3-8 cm under the upper tread, and a toe that landed on a
    tread within its depth of the tread's edge is held up by the tread, not pushed sideways off
    the edge through the face (the artifact of nearest-surface penalty contact at a convex edge:
    a point ``d`` deep within ``d`` of an edge is nearer the face).

    Otherwise (no riser near) the height field's answer is returned unchanged, bit for bit, so
    flat ground, slopes and random slopes keep their results. That is right there: within one
    segment the height field's depth is the exact distance to the surface (to the segment's
    line); within ``g`` of a gentle knot of angle change ``a`` (rad) it differs from the distance
    to the nearest surface point by at most of order ``depth * a``: sub-micrometre at the
    contact's usual millimetre depths and the 0.1-0.5 rad knots of slopes.

    Returns
    -------
    (depth, nx, nz)
        Depth (m, > 0 in the ground, <= 0 in the air) and unit normal.
    """
    n = x_knots.shape[0]
    lo = _segment_index(x_knots, px)
    hi = lo + 1
    dzdx = (z_knots[hi] - z_knots[lo]) / (x_knots[hi] - x_knots[lo])
    h = z_knots[lo] + dzdx * (px - x_knots[lo])
    inv = 1.0 / math.sqrt(1.0 + dzdx * dzdx)
    nx = -dzdx * inv
    nz = inv
    depth = (h - pz) * nz
    if depth <= 0.0:
        return depth, nx, nz
    gap = h - pz
    first, last = _segments_within(x_knots, lo, px, gap)
    steep = False
    for k in range(first, last + 1):
        if _is_riser(x_knots, z_knots, k):
            steep = True
            break
    anchored = -1
    if in_contact != 0:
        anchored = _segment_index(x_knots, ax)
        if not steep:
            if not _is_riser(x_knots, z_knots, anchored):
                return depth, nx, nz
    elif not steep:
        return depth, nx, nz
    if anchored >= 0:
        # The tracked surface: the segment nearest the anchor, which lies within the anchor's
        # vertical gap to the profile of it.
        adz = (z_knots[anchored + 1] - z_knots[anchored]) / (
            x_knots[anchored + 1] - x_knots[anchored]
        )
        agap = abs(z_knots[anchored] + adz * (ax - x_knots[anchored]) - az)
        afirst, alast = _segments_within(x_knots, anchored, ax, agap)
        k = _nearest_point(x_knots, z_knots, ax, az, afirst, alast)[0]
        x0 = x_knots[k]
        z0 = z_knots[k]
        ex = x_knots[k + 1] - x0
        ez = z_knots[k + 1] - z0
        t = ((px - x0) * ex + (pz - z0) * ez) / (ex * ex + ez * ez)
        if (t >= 0.0 or k == 0) and (t <= 1.0 or k == n - 2):
            if k == lo:
                return depth, nx, nz
            length = math.sqrt(ex * ex + ez * ez)
            tracked = ((px - x0) * ez - (pz - z0) * ex) / length
            if tracked > 0.0:
                return tracked, -ez / length, ex / length
    _, bx, bz, best = _nearest_point(x_knots, z_knots, px, pz, first, last)
    distance = math.sqrt(best)
    if not distance > 0.0:  # on the surface to round-off: the height field's answer
        return depth, nx, nz
    return distance, bx / distance, bz / distance


#: How far a terrain of a :class:`TerrainSpec` runs beyond its flat start (m): more than a
#: 100 s walk at the fastest speed a trial allows (1.3 m/s).
SPEC_LENGTH_M = 200.0
#: Where a spec's slope and stairs begin (m); random slopes and the random courses begin at 2 m
#: (:func:`random_slopes`, :func:`random_course`).
SPEC_START_M = 1.0
#: The forms of a terrain spec (a stair's RISE_M and TREAD_M may each be a range LO..HI).
TERRAIN_SPEC_FORMS = (
    "flat",
    "slope:RAD",
    "random-slopes:MAX_RAD",
    "stairs:RISE_M:TREAD_M",
    "random-stairs:RISE_M:TREAD_M",
    "mixed:MAX_RAD:RISE_M:TREAD_M",
)
#: The spec kinds whose every course is drawn from a generator.
RANDOM_KINDS = ("random-slopes", "random-stairs", "mixed")


def _number_or_range(low: float, high: float | None) -> str:
    """A spec's number, or its range ``LO..HI``."""
    return f"{low!r}" if high is None else f"{low!r}..{high!r}"


@dataclass(frozen=True)
class TerrainSpec:
    """A terrain by name and numbers, as ``--terrain`` and a config's ``terrain`` give it.

    Attributes
    ----------
    kind : str
        "flat", "slope", "random-slopes", "stairs", "random-stairs" or "mixed".
    angle_rad : float
        The slope's angle (rad, positive uphill), or the largest random slope's.
    rise_m, tread_m : float
        A stair's rise (m; for "stairs" negative steps down, for the random courses the rise's
        magnitude) and tread (m), or the low ends of their ranges.
    rise_high_m, tread_high_m : float or None
        The high ends of the ranges the rise and the tread are drawn from, uniformly, for every
        course; None: fixed at ``rise_m`` and ``tread_m``.
    """

    kind: str = "flat"
    angle_rad: float = 0.0
    rise_m: float = 0.0
    tread_m: float = 0.0
    rise_high_m: float | None = None
    tread_high_m: float | None = None

    @property
    def random(self) -> bool:
        """Whether :meth:`make` draws from its generator (a new ground every time)."""
        drawn = self.rise_high_m is not None or self.tread_high_m is not None
        return self.kind in RANDOM_KINDS or (self.kind == "stairs" and drawn)

    @property
    def rise_range_m(self) -> tuple[float, float]:
        """(low, high) of the rise (m)."""
        return (self.rise_m, self.rise_m if self.rise_high_m is None else self.rise_high_m)

    @property
    def tread_range_m(self) -> tuple[float, float]:
        """(low, high) of the tread (m)."""
        return (self.tread_m, self.tread_m if self.tread_high_m is None else self.tread_high_m)

    @property
    def text(self) -> str:
        """The spec's canonical text, what :func:`parse_terrain_spec` reads back."""
        stairs = (
            f"{_number_or_range(self.rise_m, self.rise_high_m)}:"
            f"{_number_or_range(self.tread_m, self.tread_high_m)}"
        )
        if self.kind == "slope":
            return f"slope:{self.angle_rad!r}"
        if self.kind == "random-slopes":
            return f"random-slopes:{self.angle_rad!r}"
        if self.kind in ("stairs", "random-stairs"):
            return f"{self.kind}:{stairs}"
        if self.kind == "mixed":
            return f"mixed:{self.angle_rad!r}:{stairs}"
        return "flat"

    def make(self, rng: np.random.Generator | None = None) -> Terrain:
        """The terrain; a random one draws from ``rng`` (required for it)."""
        if self.random and rng is None:
            raise ValueError(
                f"{self.kind} terrain {self.text!r} needs a numpy.random.Generator to draw from"
            )
        if self.kind == "slope":
            return slope(self.angle_rad, start_m=SPEC_START_M)
        if self.kind == "random-slopes":
            return random_slopes(rng, self.angle_rad, length_m=SPEC_LENGTH_M)
        if self.kind == "stairs":
            rise, tread = self.rise_m, self.tread_m
            if self.random:
                rise = float(rng.uniform(*self.rise_range_m))
                tread = float(rng.uniform(*self.tread_range_m))
            n_steps = int(math.ceil(SPEC_LENGTH_M / tread))
            return steps(rise, tread, n_steps, start_m=SPEC_START_M)
        if self.kind in ("random-stairs", "mixed"):
            angle = self.angle_rad if self.kind == "mixed" else None
            course = random_course(
                rng, self.rise_range_m, self.tread_range_m, angle, length_m=SPEC_LENGTH_M
            )
            return Terrain(course.x_m, course.z_m, name=self.kind)
        return flat()


#: The steepest slope a spec may name (rad): beyond it no foot holds with the default friction.
MAX_SPEC_ANGLE_RAD = 0.5
#: The tallest stair a spec may name, up or down (m).
MAX_SPEC_RISE_M = 0.3
#: The narrowest tread a spec may name (m): a foot is 0.23 m long.
MIN_SPEC_TREAD_M = 0.05


def _parse_range(
    text: str, name: str, spec: str, field_name: str
) -> tuple[float, float | None]:
    """``X`` as (X, None), ``LO..HI`` as (LO, HI) with LO <= HI; finite numbers."""
    parts = text.split("..")
    if len(parts) > 2:
        raise ValueError(f"{name} {spec!r}: {field_name} must be a number or a range LO..HI")
    try:
        values = [float(x) for x in parts]
    except ValueError:
        raise ValueError(
            f"{name} {spec!r}: {field_name} must be a number or a range LO..HI of numbers"
        ) from None
    if not all(math.isfinite(x) for x in values):
        raise ValueError(f"{name} {spec!r}: {field_name} must be finite")
    if len(values) == 1:
        return values[0], None
    if values[0] > values[1]:
        raise ValueError(f"{name} {spec!r}: {field_name}'s range LO..HI must have LO <= HI")
    return values[0], values[1]


def parse_terrain_spec(text: str, name: str = "terrain") -> TerrainSpec:
    """The :class:`TerrainSpec` of ``text``: one of :data:`TERRAIN_SPEC_FORMS`.

    ``slope:RAD`` takes |RAD| <= 0.5 (positive uphill); ``random-slopes:MAX_RAD`` 0 <= MAX_RAD <=
    0.5; ``stairs:RISE_M:TREAD_M`` |RISE_M| <= 0.3 (negative: steps down) and TREAD_M >= 0.05.
    In ``random-stairs:RISE_M:TREAD_M`` (flights up and down) and
    ``mixed:MAX_RAD:RISE_M:TREAD_M`` (flights and random slopes up to MAX_RAD) RISE_M is the
    rise's magnitude, 0 <= RISE_M <= 0.3. A stair's RISE_M and TREAD_M may each be a range
    ``LO..HI`` (LO <= HI, both in the allowed range): every course draws its value uniformly in
    it (for ``stairs``, one rise and one tread for the whole staircase; for the random courses,
    one per flight).

    Raises
    ------
    ValueError
        Naming ``name``, the forms and the allowed ranges, for anything else.
    """
    forms = ", ".join(TERRAIN_SPEC_FORMS)
    if not isinstance(text, str):
        raise ValueError(f"{name} must be a string, one of {forms}; got {text!r}")
    kind, *numbers = text.strip().split(":")
    arity = {
        "flat": 0, "slope": 1, "random-slopes": 1, "stairs": 2, "random-stairs": 2, "mixed": 3,
    }  # fmt: skip
    if kind not in arity or len(numbers) != arity[kind]:
        raise ValueError(f"{name} must be one of {forms}; got {text!r}")
    if kind in ("stairs", "random-stairs", "mixed"):
        return _parse_stairs(kind, numbers, text, name)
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
    return TerrainSpec()


def _parse_stairs(kind: str, numbers: list[str], text: str, name: str) -> TerrainSpec:
    """The spec of ``stairs``, ``random-stairs`` or ``mixed`` (see :func:`parse_terrain_spec`)."""
    angle = 0.0
    if kind == "mixed":
        low, high = _parse_range(numbers[0], name, text, "MAX_RAD")
        if high is not None or not 0.0 <= low <= MAX_SPEC_ANGLE_RAD:
            raise ValueError(f"{name} {text!r}: MAX_RAD must be one number in [0, 0.5] rad")
        angle = low
    rise, rise_high = _parse_range(numbers[-2], name, text, "RISE_M")
    tread, tread_high = _parse_range(numbers[-1], name, text, "TREAD_M")
    rises = [rise] + ([] if rise_high is None else [rise_high])
    if kind == "stairs":
        if not all(abs(r) <= MAX_SPEC_RISE_M for r in rises):
            raise ValueError(f"{name} {text!r}: RISE_M must be in [-0.3, 0.3] m")
    elif not all(0.0 <= r <= MAX_SPEC_RISE_M for r in rises):
        raise ValueError(
            f"{name} {text!r}: RISE_M (the rise's magnitude; flights go up and down) must be "
            "in [0, 0.3] m"
        )
    if tread < MIN_SPEC_TREAD_M:
        raise ValueError(f"{name} {text!r}: TREAD_M must be at least 0.05 m")
    return TerrainSpec(kind, angle, rise, tread, rise_high, tread_high)
