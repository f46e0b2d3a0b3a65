"""Parameter specs: defaults, validation that names the field, and variation."""

import dataclasses
import math

import pytest

from biped.robots import M2Spec, SpringFlamingoSpec, vary


def test_defaults_are_those_of_robots_md():
    sf, m2 = SpringFlamingoSpec(), M2Spec()
    assert sf.hip_height_straight_m == pytest.approx(0.88)
    assert sf.foot_length_m == pytest.approx(0.23)
    assert m2.foot_length_m == pytest.approx(0.1524 + 0.051)
    assert m2.hip_height_straight_m == pytest.approx(0.0254 + 0.432 + 0.432 + 0.0254 + 0.051)


@pytest.mark.parametrize(
    ("spec_type", "field", "value"),
    [
        (SpringFlamingoSpec, "thigh_mass_kg", -0.4),
        (SpringFlamingoSpec, "body_mass_kg", 0.0),
        (SpringFlamingoSpec, "shin_length_m", 0.0),
        (SpringFlamingoSpec, "thigh_length_m", -0.42),
        (SpringFlamingoSpec, "shin_mass_kg", math.nan),
        (SpringFlamingoSpec, "foot_inertia_kgm2", math.inf),
        (SpringFlamingoSpec, "leg_lateral_offset_m", math.nan),
        (SpringFlamingoSpec, "knee_stop_damping_nms_per_rad", -1.0),
        (SpringFlamingoSpec, "hip_torque_limit_nm", 0.0),
        (SpringFlamingoSpec, "thigh_mass_kg", True),
        (SpringFlamingoSpec, "thigh_mass_kg", "0.5"),
        (M2Spec, "foot_width_m", 0.0),
        (M2Spec, "shin_mass_kg", math.nan),
        (M2Spec, "body_inertia_kgm2", (0.1, 0.1, -0.1)),
        (M2Spec, "body_inertia_kgm2", (0.1, 0.1)),
        (M2Spec, "body_inertia_kgm2", (0.1, math.nan, 0.1)),
        (M2Spec, "body_inertia_kgm2", 0.1),
        (M2Spec, "body_inertia_kgm2", [0.1, 0.1, 0.1]),
    ],
)
def test_bad_value_raises_naming_the_field(spec_type, field, value):
    with pytest.raises(ValueError, match=field):
        spec_type(**{field: value})


def test_inertia_violating_the_triangle_inequality_is_refused():
    with pytest.raises(ValueError, match="thigh_inertia_kgm2.*triangle"):
        M2Spec(thigh_inertia_kgm2=(0.01, 0.01, 0.05))
    M2Spec(thigh_inertia_kgm2=(0.01, 0.02, 0.03))  # the boundary case: a flat plate


def test_empty_name_is_refused():
    with pytest.raises(ValueError, match="name"):
        SpringFlamingoSpec(name="")


def test_vary_returns_a_validated_copy():
    base = SpringFlamingoSpec()
    heavy = vary(base, thigh_mass_kg=1.38, shin_mass_kg=0.92)
    assert (heavy.thigh_mass_kg, heavy.shin_mass_kg) == (1.38, 0.92)
    assert base.thigh_mass_kg == 0.4598
    with pytest.raises(ValueError, match="thigh_mass_kg"):
        vary(base, thigh_mass_kg=-1.0)


def test_vary_refuses_an_unknown_parameter_by_name():
    with pytest.raises(ValueError, match="'thigh_mas_kg'"):
        vary(M2Spec(), thigh_mas_kg=1.0)


def test_specs_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        SpringFlamingoSpec().body_mass_kg = 3.0  # type: ignore[misc]


HEAVY_LEGS = {  # the generality protocol's biped (examples/configs/generality_heavy_legs.toml)
    "thigh_mass_kg": 1.3794,
    "shin_mass_kg": 0.918,
    "foot_mass_kg": 1.0398,
    "thigh_length_m": 0.483,
    "shin_length_m": 0.483,
}


def test_the_two_robots_and_the_heavy_legged_biped_are_within_the_physical_ranges():
    SpringFlamingoSpec(), M2Spec(), SpringFlamingoSpec(**HEAVY_LEGS)
    M2Spec(thigh_mass_kg=3.5, foot_inertia_kgm2=(0.001, 0.002, 0.0025))  # the export test's


@pytest.mark.parametrize(
    ("spec_type", "changes", "message"),
    [
        (SpringFlamingoSpec, {"thigh_length_m": 1e6}, r"thigh_length_m must be in \[0.05, 2\] m"),
        (SpringFlamingoSpec, {"shin_length_m": 0.01}, "shin_length_m"),
        (SpringFlamingoSpec, {"body_mass_kg": 1e-9}, r"body_mass_kg must be in \[0.5, 500\] kg"),
        (SpringFlamingoSpec, {"foot_mass_kg": 1e4}, "foot_mass_kg"),
        (SpringFlamingoSpec, {"thigh_com_below_hip_m": 0.43}, "thigh_com_below_hip_m.*outside"),
        (SpringFlamingoSpec, {"shin_com_below_knee_m": 1.9}, "shin_com_below_knee_m.*outside"),
        (SpringFlamingoSpec, {"foot_com_below_ankle_m": 0.05}, "foot_com_below_ankle_m"),
        (SpringFlamingoSpec, {"body_com_above_hip_m": 3.0}, "body_com_above_hip_m"),
        (SpringFlamingoSpec, {"toe_ahead_of_ankle_m": 2.0}, "toe_ahead_of_ankle_m"),
        # A 0.46 kg, 0.42 m thigh holds at most m L^2 = 0.081 kg m^2 about its centre of mass.
        (SpringFlamingoSpec, {"thigh_inertia_kgm2": 0.09}, "thigh_inertia_kgm2 .* does not fit"),
        (SpringFlamingoSpec, {"thigh_inertia_kgm2": 1e-9}, "thigh_inertia_kgm2"),
        (SpringFlamingoSpec, {"hip_torque_limit_nm": 1e5}, "hip_torque_limit_nm"),
        (SpringFlamingoSpec, {"knee_stop_stiffness_nm_per_rad": 1e7}, "knee_stop_stiffness"),
        (M2Spec, {"thigh_com_lateral_m": 0.2}, "thigh_com_lateral_m"),
        (M2Spec, {"gimbal_inertia_kgm2": (1.0, 1.0, 1.0)}, "gimbal_inertia_kgm2"),
        (M2Spec, {"hip_spacing_half_m": 5.0}, "hip_spacing_half_m"),
    ],
)
def test_parameters_outside_the_physical_ranges_are_refused(spec_type, changes, message):
    with pytest.raises(ValueError, match=message):
        spec_type(**changes)


def test_the_inertia_bound_is_the_links_mass_times_its_extent_squared():
    m, length = SpringFlamingoSpec().thigh_mass_kg, SpringFlamingoSpec().thigh_length_m
    SpringFlamingoSpec(thigh_inertia_kgm2=m * length**2)  # all mass at the far end: the limit
    with pytest.raises(ValueError, match="thigh_inertia_kgm2"):
        SpringFlamingoSpec(thigh_inertia_kgm2=m * length**2 * (1 + 1e-9))
