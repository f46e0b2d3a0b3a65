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
    if (
        not isinstance(value, tuple)
        or len(value) != 3
        or not all(is_number(x) for x in value)
    ):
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
        _validate_except(self, {"name", "leg_lateral_offset_m"})
        _check_finite(self, "leg_lateral_offset_m")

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


def _validate_except(spec: object, skip: set[str]) -> None:
    """Validate every field not in ``skip`` by the convention its name and type carry."""
    for f in fields(spec):  # type: ignore[arg-type]
        if f.name in skip:
            continue
        name = f.name
        # Dispatch on the declared kind (the default), not on the value given: a scalar given
        # for an inertia triple must fail here, not pass as a "positive number".
        if isinstance(f.default, tuple):
            _check_inertia(spec, name)
        elif name.endswith(("_kg", "_kgm2", "_length_m", "_nm", "_width_m")):
            _check_positive(spec, name)
        elif name.endswith(("_per_rad", "_lag_s")):
            _check_non_negative(spec, name)
        elif name.endswith("_m"):
            # Offsets and distances: physical distances here are all positive (directions are fixed
            # by the builder), so zero or negative is a typo.
            _check_positive(spec, name)
        else:
            _check_finite(spec, name)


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
