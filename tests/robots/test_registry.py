"""Robots by name, and parameter overrides given as text."""

import pytest

from biped.robots import M2Spec, SpringFlamingoSpec, get_spec, make_robot, parse_params, robot_names


def test_both_robots_are_registered():
    assert robot_names() == ("spring-flamingo", "m2")
    assert isinstance(get_spec("spring-flamingo"), SpringFlamingoSpec)
    assert get_spec("m2", thigh_length_m=0.5).thigh_length_m == 0.5


def test_unknown_robot_name_is_refused_by_name():
    with pytest.raises(ValueError, match="'atlas'.*spring-flamingo"):
        get_spec("atlas")
    with pytest.raises(ValueError, match="'atlas'"):
        make_robot("atlas")


def test_make_robot_applies_params():
    robot = make_robot("spring-flamingo", ["thigh_mass_kg=0.9", " shin_length_m = 0.5 "])
    assert robot.spec.thigh_mass_kg == 0.9
    assert robot.spec.shin_length_m == 0.5
    assert robot.total_mass_kg == pytest.approx(14.2248 + 2 * (0.9 - 0.4598))
    assert robot.neutral_configuration()[1] == pytest.approx(0.42 + 0.5 + 0.04)


def test_make_robot_applies_an_inertia_triple():
    robot = make_robot("m2", ["foot_inertia_kgm2=0.001,0.002,0.0025"])
    assert robot.spec.foot_inertia_kgm2 == (0.001, 0.002, 0.0025)


def test_parse_params_types_values():
    changes = parse_params(M2Spec(), ["body_mass_kg=13", "body_inertia_kgm2=0.2, 0.2, 0.3"])
    assert changes == {"body_mass_kg": 13.0, "body_inertia_kgm2": (0.2, 0.2, 0.3)}


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("thigh_mass_kg", "NAME=VALUE"),
        ("=0.5", "NAME=VALUE"),
        ("thigh_mas_kg=0.5", "'thigh_mas_kg'"),
        ("name=other", "'name'"),
        ("thigh_mass_kg=heavy", "thigh_mass_kg: 'heavy' is not a number"),
        ("thigh_mass_kg=", "thigh_mass_kg"),
        ("body_inertia_kgm2=0.2,0.2", "body_inertia_kgm2.*three comma-separated numbers"),
        ("body_inertia_kgm2=0.2,x,0.3", "body_inertia_kgm2.*three comma-separated numbers"),
    ],
)
def test_parse_params_errors_name_the_problem(text, match):
    with pytest.raises(ValueError, match=match):
        parse_params(M2Spec(), [text])


def test_a_parsed_but_invalid_value_is_refused_by_the_spec():
    with pytest.raises(ValueError, match="thigh_mass_kg"):
        make_robot("m2", ["thigh_mass_kg=-1"])
    with pytest.raises(ValueError, match="shin_length_m"):
        make_robot("spring-flamingo", ["shin_length_m=nan"])


def test_merged_parameters_override_by_name_and_refuse_a_name_twice():
    from biped.robots.registry import merge_params

    assert merge_params(["a_m=1", "b_kg=2"], ["a_m = 3"]) == ("b_kg=2", "a_m = 3")
    with pytest.raises(ValueError, match="b_kg is given twice"):
        merge_params([], ["b_kg=1", "b_kg=2"])
