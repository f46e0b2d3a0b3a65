"""Parameter specifications of the two robots, as frozen, validated dataclasses.

The values are those of ``shared/design/ROBOTS.md`` (IHMC's open-source simulation models of
Spring Flamingo and M2). Values that the reference gives no figure for (torque limits) are ours and
say so in their field documentation. Any field can be varied with :func:`dataclasses.replace` or
:func:`vary`, so a biped of the same structure with other masses and lengths is one line away::

    heavy = vary(SpringFlamingoSpec(), thigh_mass_kg=1.38, shin_mass_kg=0.92)
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, fields

from biped.validation import is_number

Vec3 = tuple[float, float, float]

#: How far a trunk's mass may lie from its centre of mass (m), for the inertia check.
BODY_EXTENT_M = 1.0
#: The same for M2's gimbal and ankle link, joints' housings of a few centimetres (m).
SMALL_LINK_EXTENT_M = 0.1


def _check_positive(spec: object, name: str) -> None:
    value = getattr(spec, name)
    if not is_number(value) or value <= 0.0:
        raise ValueError(
            f"{type(spec).__name__}.{name} must be a positive finite number, got {value!r}"
        )


def _check_non_negative(spec: object, name: str) -> None:
    value = getattr(spec, name)
    if not is_number(value) or value < 0.0:
        raise ValueError(
            f"{type(spec).__name__}.{name} must be a non-negative finite number, got {value!r}"
        )


def _check_finite(spec: object, name: str) -> None:
    value = getattr(spec, name)
    if not is_number(value):
        raise ValueError(f"{type(spec).__name__}.{name} must be a finite number, got {value!r}")


def _check_inertia(spec: object, name: str) -> None:
    """Principal moments must be positive and satisfy the triangle inequality."""
    value = getattr(spec, name)
    if not isinstance(value, tuple) or len(value) != 3 or not all(is_number(x) for x in value):
        raise ValueError(
            f"{type(spec).__name__}.{name} must be a tuple of three finite numbers, got {value!r}"
        )
    ixx, iyy, izz = value
    if min(value) <= 0.0:
        raise ValueError(f"{type(spec).__name__}.{name} must be positive, got {value!r}")
    # A rigid body's principal moments obey I_a + I_b >= I_c (small slack for rounding).
    slack = 1e-12 * max(value)
    if ixx + iyy < izz - slack or iyy + izz < ixx - slack or izz + ixx < iyy - slack:
        raise ValueError(
            f"{type(spec).__name__}.{name} = {value!r} violates the triangle inequality "
            "I_a + I_b >= I_c: no rigid body has these principal moments"
        )


@dataclass(frozen=True)
class SpringFlamingoSpec:
    """Spring Flamingo: a planar biped of 7 links (body, and per leg thigh, shin, foot).

    The model moves in the x-z plane. The base is prismatic x, prismatic z and revolute pitch
    about y, located at the hip axis. Inertias are about the y axis through each link's centre of
    mass; the two off-plane moments do not enter planar dynamics and are set equal to it.

    Physical ranges (a value outside raises ``ValueError`` naming the field and the range):

    - masses: the body 0.5 to 500 kg, every other link 1 g to 100 kg;
    - ``thigh_length_m``, ``shin_length_m``: 0.05 to 2 m;
    - centres of mass inside their links: ``0 < thigh_com_below_hip_m <= thigh_length_m``,
      ``0 < shin_com_below_knee_m <= shin_length_m``, ``foot_com_ahead_of_ankle_m <=
      toe_ahead_of_ankle_m``, ``foot_com_below_ankle_m <= sole_below_ankle_m``;
      ``body_com_above_hip_m`` in (0, 1] m;
    - foot offsets (heel, toe, sole, the foot's centre of mass): (0, 0.5] m;
      ``leg_lateral_offset_m``: -1 to 1 m;
    - inertias positive and fitting their link: the radius of gyration sqrt(I / m) between
      1/1000 of the link's extent and the extent, which is the thigh's or the shin's length, the
      foot's length (heel to toe), and 1 m for the body;
    - torque limits (0, 10^4] N m; knee stop stiffness 0 to 10^6 N m/rad, damping 0 to 10^4
      N m s/rad.
    """

    name: str = "spring-flamingo"
    body_mass_kg: float = 12.0
    body_inertia_kgm2: float = 0.10
    body_com_above_hip_m: float = 0.20
    thigh_mass_kg: float = 0.4598
    thigh_inertia_kgm2: float = 0.01256
    thigh_com_below_hip_m: float = 0.3029
    thigh_length_m: float = 0.42
    shin_mass_kg: float = 0.306
    shin_inertia_kgm2: float = 0.00952
    shin_com_below_knee_m: float = 0.1818
    shin_length_m: float = 0.42
    foot_mass_kg: float = 0.3466
    foot_inertia_kgm2: float = 0.0015
    foot_com_ahead_of_ankle_m: float = 0.0458
    foot_com_below_ankle_m: float = 0.0309
    heel_behind_ankle_m: float = 0.0575
    toe_ahead_of_ankle_m: float = 0.1725
    sole_below_ankle_m: float = 0.04
    #: Lateral offset of each leg (+ left, - right); for drawing only, it has no planar effect.
    leg_lateral_offset_m: float = 0.12
    #: Actuator torque limits (ours: the reference gives none).
    hip_torque_limit_nm: float = 60.0
    knee_torque_limit_nm: float = 60.0
    ankle_torque_limit_nm: float = 30.0
    #: One-sided soft stop that keeps the knee from hyperextending (knee angle >= 0).
    knee_stop_stiffness_nm_per_rad: float = 1000.0
    knee_stop_damping_nms_per_rad: float = 40.0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(
                f"SpringFlamingoSpec.name must be a non-empty string, got {self.name!r}"
            )
        _validate_except(self, {"name"})
        _check_links(
            self,
            {
                "body": (BODY_EXTENT_M, "the body's extent"),
                "thigh": (self.thigh_length_m, "thigh_length_m"),
                "shin": (self.shin_length_m, "shin_length_m"),
                "foot": (self.foot_length_m, "foot_length_m"),
            },
        )

    @property
    def hip_height_straight_m(self) -> float:
        """Hip height with straight legs and flat feet on the ground (m)."""
        return self.thigh_length_m + self.shin_length_m + self.sole_below_ankle_m

    @property
    def neutral_base_height_m(self) -> float:
        """Base height in the neutral configuration: straight legs, soles on z = 0 (m)."""
        return self.hip_height_straight_m

    @property
    def foot_length_m(self) -> float:
        """Heel-to-toe length of the sole (m)."""
        return self.heel_behind_ankle_m + self.toe_ahead_of_ankle_m


@dataclass(frozen=True)
class M2Spec:
    """M2: a 3D biped of 25 kg with 12 actuated joints (6 per leg).

    Per leg, from body to foot: hip yaw (z), hip roll (x), hip pitch (y), knee (y), ankle pitch
    (y), ankle roll (x). The free-flyer base is located at the middle of the hip line. Inertias are
    principal moments (xx, yy, zz) about each link's centre of mass.

    Physical ranges (a value outside raises ``ValueError`` naming the field and the range):

    - masses: the body 0.5 to 500 kg, every other link 1 g to 100 kg;
    - ``thigh_length_m``, ``shin_length_m``: 0.05 to 2 m;
    - centres of mass inside their links: ``0 < thigh_com_below_hip_m <= thigh_length_m``,
      ``0 < thigh_com_lateral_m <= thigh_length_m / 4``, ``0 < shin_com_below_knee_m <=
      shin_length_m``, ``foot_com_ahead_of_ankle_m <= toe_ahead_of_ankle_m``,
      ``foot_com_below_ankle_m <= sole_below_ankle_m``; ``body_com_above_hip_m`` in (0, 1] m;
    - the other offsets (hip spacing, gimbal and ankle link offsets, foot dimensions):
      (0, 0.5] m;
    - inertias: three positive principal moments that obey the triangle inequality
      I_a + I_b >= I_c, each fitting its link: the radius of gyration sqrt(I / m) between 1/1000
      of the link's extent and the extent, which is the thigh's or the shin's length, the foot's
      length, 1 m for the body and 0.1 m for the gimbal and the ankle link;
    - torque limits (0, 10^4] N m; knee stop stiffness 0 to 10^6 N m/rad, damping 0 to 10^4
      N m s/rad.
    """

    name: str = "m2"
    body_mass_kg: float = 12.1011
    body_inertia_kgm2: Vec3 = (0.2299, 0.2299, 0.2057)
    body_com_above_hip_m: float = 0.16
    hip_spacing_half_m: float = 0.092
    gimbal_mass_kg: float = 0.325575
    gimbal_inertia_kgm2: Vec3 = (0.000529, 0.000529, 0.000529)
    hip_pitch_below_roll_m: float = 0.0254
    thigh_mass_kg: float = 2.735745
    thigh_inertia_kgm2: Vec3 = (0.0443252, 0.0443252, 0.00355784)
    thigh_com_below_hip_m: float = 0.216
    thigh_com_lateral_m: float = 0.0064
    thigh_length_m: float = 0.432
    shin_mass_kg: float = 2.69484
    shin_inertia_kgm2: Vec3 = (0.054163, 0.054163, 0.003457)
    shin_com_below_knee_m: float = 0.181
    shin_length_m: float = 0.432
    ankle_link_mass_kg: float = 0.250041
    ankle_link_inertia_kgm2: Vec3 = (0.00026, 0.00026, 0.00026)
    ankle_roll_below_pitch_m: float = 0.0254
    foot_mass_kg: float = 0.414988
    foot_inertia_kgm2: Vec3 = (0.00036326, 0.00152067, 0.00170404)
    foot_com_ahead_of_ankle_m: float = 0.0507
    foot_com_below_ankle_m: float = 0.0255
    #: The sole lies this far below the ankle roll axis.
    sole_below_ankle_m: float = 0.051
    toe_ahead_of_ankle_m: float = 0.1524
    heel_behind_ankle_m: float = 0.051
    foot_width_m: float = 0.0889
    #: Actuator torque limits (ours: the reference gives none).
    hip_yaw_torque_limit_nm: float = 50.0
    hip_roll_torque_limit_nm: float = 80.0
    hip_pitch_torque_limit_nm: float = 100.0
    knee_torque_limit_nm: float = 100.0
    ankle_pitch_torque_limit_nm: float = 40.0
    ankle_roll_torque_limit_nm: float = 30.0
    #: Soft stops keep the knee within [0, pi].
    knee_stop_stiffness_nm_per_rad: float = 5000.0
    knee_stop_damping_nms_per_rad: float = 400.0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"M2Spec.name must be a non-empty string, got {self.name!r}")
        _validate_except(self, {"name"})
        _check_within(self, "thigh_com_lateral_m", "thigh_length_m", 0.25)
        _check_links(
            self,
            {
                "body": (BODY_EXTENT_M, "the body's extent"),
                "gimbal": (SMALL_LINK_EXTENT_M, "a small link's extent"),
                "thigh": (self.thigh_length_m, "thigh_length_m"),
                "shin": (self.shin_length_m, "shin_length_m"),
                "ankle_link": (SMALL_LINK_EXTENT_M, "a small link's extent"),
                "foot": (self.foot_length_m, "foot_length_m"),
            },
        )

    @property
    def hip_height_straight_m(self) -> float:
        """Height of the base (hip yaw/roll axes) with straight legs and flat feet (m)."""
        return (
            self.hip_pitch_below_roll_m
            + self.thigh_length_m
            + self.shin_length_m
            + self.ankle_roll_below_pitch_m
            + self.sole_below_ankle_m
        )

    @property
    def neutral_base_height_m(self) -> float:
        """Base height in the neutral configuration: straight legs, soles on z = 0 (m)."""
        return self.hip_height_straight_m

    @property
    def foot_length_m(self) -> float:
        """Heel-to-toe length of the sole (m)."""
        return self.heel_behind_ankle_m + self.toe_ahead_of_ankle_m


RobotSpec = SpringFlamingoSpec | M2Spec


#: Allowed ranges (low, high) of the fields, by name or by the end of the name, first match wins.
#: They bound bipeds of the two robots' kind (a person's size or smaller), not the two robots:
#: a value outside is a typo or a unit slip (mm for m, g for kg), which the simulator would
#: otherwise turn into a stiff, diverging or meaningless model. ``None`` as low means "> 0".
_RANGES: tuple[tuple[str, float | None, float, str], ...] = (
    ("body_mass_kg", 0.5, 500.0, "kg"),
    ("_mass_kg", 1e-3, 100.0, "kg"),
    ("_length_m", 0.05, 2.0, "m"),
    ("body_com_above_hip_m", None, 1.0, "m"),
    ("_com_below_hip_m", None, 2.0, "m"),
    ("_com_below_knee_m", None, 2.0, "m"),
    ("leg_lateral_offset_m", -1.0, 1.0, "m"),
    ("_m", None, 0.5, "m"),
    ("_torque_limit_nm", None, 1e4, "N m"),
    ("_stiffness_nm_per_rad", 0.0, 1e6, "N m/rad"),
    ("_damping_nms_per_rad", 0.0, 1e4, "N m s/rad"),
    ("_lag_s", 0.0, 1.0, "s"),
)

#: A rigid link's radius of gyration sqrt(I / m) lies between this fraction of its extent and
#: the extent itself (no mass farther from the centre of mass than the link reaches).
_MIN_GYRATION_FRACTION = 1e-3


def _range_of(name: str) -> tuple[float | None, float, str]:
    for key, low, high, unit in _RANGES:
        if name == key or (key.startswith("_") and name.endswith(key)):
            return low, high, unit
    raise AssertionError(f"no range for {name}")  # every numeric field has one


def _check_range(spec: object, name: str) -> None:
    low, high, unit = _range_of(name)
    value = getattr(spec, name)
    if low is None:
        _check_positive(spec, name)
        ok, text = value <= high, f"(0, {high:g}] {unit}"
    else:
        _check_finite(spec, name)
        ok, text = low <= value <= high, f"[{low:g}, {high:g}] {unit}"
    if not ok:
        raise ValueError(f"{type(spec).__name__}.{name} must be in {text}, got {value!r}")


def _check_within(spec: object, name: str, limit_name: str, fraction: float = 1.0) -> None:
    """``name`` (a centre of mass offset) at most ``fraction`` of ``limit_name`` (its link)."""
    value, limit = getattr(spec, name), getattr(spec, limit_name)
    if value > fraction * limit:
        share = "" if fraction == 1.0 else f"{fraction:g} of "
        raise ValueError(
            f"{type(spec).__name__}.{name} = {value!r} m puts the centre of mass outside its "
            f"link: it must be at most {share}{limit_name} = {limit!r} m"
        )


def _check_gyration(spec: object, link: str, extent_m: float, extent_name: str) -> None:
    """The link's inertia fits its mass and size: r/1000 <= sqrt(I / m) <= r, r its extent."""
    mass = getattr(spec, f"{link}_mass_kg")
    inertia = getattr(spec, f"{link}_inertia_kgm2")
    moments = inertia if isinstance(inertia, tuple) else (inertia,)
    low = mass * (_MIN_GYRATION_FRACTION * extent_m) ** 2
    high = mass * extent_m**2
    for moment in moments:
        if not low <= moment <= high:
            raise ValueError(
                f"{type(spec).__name__}.{link}_inertia_kgm2 = {inertia!r} does not fit a link of "
                f"{link}_mass_kg = {mass!r} kg reaching {extent_name} = {extent_m:.4g} m from its "
                f"centre of mass: each moment must be in [{low:.3g}, {high:.3g}] kg m^2 "
                f"(m r^2 / 10^6 to m r^2)"
            )


def _validate_except(spec: object, skip: set[str]) -> None:
    """Validate every field not in ``skip``: its kind (by name and type), then its range."""
    for f in fields(spec):  # type: ignore[arg-type]
        if f.name in skip:
            continue
        # Dispatch on the declared kind (the default), not on the value given: a scalar given
        # for an inertia triple must fail here, not pass as a "positive number".
        if isinstance(f.default, tuple):
            _check_inertia(spec, f.name)
        elif f.name.endswith("_kgm2"):
            _check_positive(spec, f.name)
        else:
            _check_range(spec, f.name)


def _check_links(spec: RobotSpec, extents_m: dict[str, tuple[float, str]]) -> None:
    """Centres of mass inside their links, inertias that fit each link's mass and extent."""
    _check_within(spec, "thigh_com_below_hip_m", "thigh_length_m")
    _check_within(spec, "shin_com_below_knee_m", "shin_length_m")
    _check_within(spec, "foot_com_ahead_of_ankle_m", "toe_ahead_of_ankle_m")
    _check_within(spec, "foot_com_below_ankle_m", "sole_below_ankle_m")
    for link, (extent_m, extent_name) in extents_m.items():
        _check_gyration(spec, link, extent_m, extent_name)


def vary(spec: RobotSpec, **changes: float) -> RobotSpec:
    """Return a copy of ``spec`` with the named fields changed (validated).

    Raises
    ------
    ValueError
        If a name is not a field of the spec, or a value is not valid.
    """
    names = {f.name for f in fields(spec)}
    unknown = sorted(set(changes) - names)
    if unknown:
        raise ValueError(
            f"{type(spec).__name__} has no parameter {', '.join(map(repr, unknown))}; "
            f"known parameters: {', '.join(sorted(names - {'name'}))}"
        )
    return dataclasses.replace(spec, **changes)
