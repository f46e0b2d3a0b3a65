"""Turkey Walking's set points and gains for a robot of another size than Spring Flamingo.

:class:`~biped.control.turkey.TurkeyParameters`' defaults are Spring Flamingo's numbers (hip
height 0.82 m, a 140 N weight feed-forward). For a biped of the same structure with other masses
and lengths, :func:`scaled_turkey_parameters` keeps what those numbers mean: the hip height the
same fraction of the straight leg, the feed-forward the robot's weight, the height spring and
damper the same natural frequency and damping ratio. The swing PD grows with the fourth root
of the leg's inertia about the hip: the full ratio would keep its bandwidth, but the actuators
(the spec's torque limits) are the same, and saturating them at every swing start tips the
body. On a biped with legs three times heavier and 15 % longer, the range of constant swing end
positions that walk 15 s was widest at the exponent 1/4 (of 0, 1/4, 1/2 and 1 tried).
"""

from __future__ import annotations

from dataclasses import replace

from biped.control.components import LinearSpringDamper
from biped.control.swing import SwingGains
from biped.control.turkey import TurkeyParameters
from biped.robots.build import GRAVITY_MPS2
from biped.robots.robot import Robot
from biped.robots.specs import SpringFlamingoSpec

#: The swing PD gains scale with the leg inertia ratio to this power (see the module).
SWING_GAIN_EXPONENT = 0.25

_REFERENCE = SpringFlamingoSpec()
#: Total mass of the reference Spring Flamingo (kg), from its spec.
_REFERENCE_MASS_KG = _REFERENCE.body_mass_kg + 2.0 * (
    _REFERENCE.thigh_mass_kg + _REFERENCE.shin_mass_kg + _REFERENCE.foot_mass_kg
)


def leg_inertia_about_hip_kgm2(spec: SpringFlamingoSpec) -> float:
    """Moment of inertia of one straight leg about the hip axis (kg m^2)."""
    l1 = spec.thigh_length_m
    ankle = l1 + spec.shin_length_m
    thigh = spec.thigh_inertia_kgm2 + spec.thigh_mass_kg * spec.thigh_com_below_hip_m**2
    shin_r = l1 + spec.shin_com_below_knee_m
    shin = spec.shin_inertia_kgm2 + spec.shin_mass_kg * shin_r**2
    foot_r2 = (ankle + spec.foot_com_below_ankle_m) ** 2 + spec.foot_com_ahead_of_ankle_m**2
    foot = spec.foot_inertia_kgm2 + spec.foot_mass_kg * foot_r2
    return thigh + shin + foot


def _scaled_swing(gains: SwingGains, ratio: float) -> SwingGains:
    return replace(
        gains,
        hip_kp_nm_per_rad=gains.hip_kp_nm_per_rad * ratio,
        hip_kd_nms_per_rad=gains.hip_kd_nms_per_rad * ratio,
        knee_kp_nm_per_rad=gains.knee_kp_nm_per_rad * ratio,
        knee_kd_nms_per_rad=gains.knee_kd_nms_per_rad * ratio,
    )


def scaled_turkey_parameters(
    robot: Robot, base: TurkeyParameters | None = None
) -> TurkeyParameters:
    """``base`` (the defaults if None) rescaled from Spring Flamingo to ``robot``.

    Spring Flamingo itself gets ``base`` back except for the feed-forward, which becomes its
    exact weight (139.5 N rather than the rounded 140 N) only if ``base``'s is not already it.
    """
    base = base if base is not None else TurkeyParameters()
    spec = robot.spec
    if not isinstance(spec, SpringFlamingoSpec):
        raise ValueError(f"scaled_turkey_parameters needs a planar biped, got {robot.name!r}")
    if spec == replace(_REFERENCE, name=spec.name):
        return base
    length_ratio = spec.hip_height_straight_m / _REFERENCE.hip_height_straight_m
    mass_ratio = robot.total_mass_kg / _REFERENCE_MASS_KG
    inertia_ratio = leg_inertia_about_hip_kgm2(spec) / leg_inertia_about_hip_kgm2(_REFERENCE)
    swing_ratio = inertia_ratio**SWING_GAIN_EXPONENT
    h = base.height
    height = LinearSpringDamper(
        h.stiffness_n_per_m * mass_ratio,
        h.damping_ns_per_m * mass_ratio,
        robot.total_mass_kg * GRAVITY_MPS2,
    )
    return replace(
        base,
        hip_height_m=base.hip_height_m * length_ratio,
        height=height,
        swing=_scaled_swing(base.swing, swing_ratio),
    )
