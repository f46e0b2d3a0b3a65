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
