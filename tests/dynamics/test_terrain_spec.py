"""Terrain specs: the text of --terrain and of a config's terrain, and the ground each builds."""

import math

import numpy as np
import pytest

from biped.dynamics import Simulator, parse_terrain_spec
from biped.dynamics.terrain import SPEC_LENGTH_M, TerrainSpec


@pytest.mark.parametrize(
    ("text", "spec"),
    [
        ("flat", TerrainSpec()),
        ("slope:0.1", TerrainSpec("slope", angle_rad=0.1)),
        (" slope:-0.05 ", TerrainSpec("slope", angle_rad=-0.05)),
        ("random-slopes:0.10", TerrainSpec("random-slopes", angle_rad=0.1)),
        ("stairs:0.05:0.6", TerrainSpec("stairs", rise_m=0.05, tread_m=0.6)),
        ("stairs:-0.04:0.5", TerrainSpec("stairs", rise_m=-0.04, tread_m=0.5)),
        ("stairs:0.03..0.08:0.3", TerrainSpec("stairs", 0.0, 0.03, 0.3, 0.08)),
        ("stairs:-0.08..-0.03:0.25..0.4", TerrainSpec("stairs", 0.0, -0.08, 0.25, -0.03, 0.4)),
        ("random-stairs:0.05:0.3", TerrainSpec("random-stairs", rise_m=0.05, tread_m=0.3)),
        ("mixed:0.15:0.03..0.08:0.25..0.4", TerrainSpec("mixed", 0.15, 0.03, 0.25, 0.08, 0.4)),
    ],
)
def test_specs_parse_and_their_text_reads_back(text, spec):
    parsed = parse_terrain_spec(text)
    assert parsed == spec
    assert parse_terrain_spec(parsed.text) == parsed


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("hill", "terrain must be one of flat, slope:RAD"),
        ("slope", "terrain must be one of"),
        ("stairs:0.1", "terrain must be one of"),
        ("flat:1", "terrain must be one of"),
        ("slope:steep", "must be numbers"),
        ("slope:nan", "must be finite"),
        ("slope:0.6", r"RAD must be in \[-0.5, 0.5\]"),
        ("random-slopes:-0.1", r"MAX_RAD must be in \[0, 0.5\]"),
        ("stairs:0.4:0.6", r"RISE_M must be in \[-0.3, 0.3\]"),
        ("stairs:0.05:0.01", "TREAD_M must be at least 0.05"),
        ("stairs:0.08..0.03:0.3", "RISE_M's range LO..HI must have LO <= HI"),
        ("stairs:0.03..0.4:0.3", r"RISE_M must be in \[-0.3, 0.3\]"),
        ("stairs:0.05:0.01..0.3", "TREAD_M must be at least 0.05"),
        ("stairs:0.01..0.02..0.03:0.3", "RISE_M must be a number or a range LO..HI"),
        ("stairs:low..high:0.3", "RISE_M must be a number or a range LO..HI of numbers"),
        ("random-stairs:-0.05:0.3", r"rise's magnitude; flights go up and down\) must be in"),
        ("random-stairs:0.05", "terrain must be one of"),
        ("mixed:0.1..0.2:0.05:0.3", r"MAX_RAD must be one number in \[0, 0.5\]"),
        ("mixed:0.6:0.05:0.3", r"MAX_RAD must be one number in \[0, 0.5\]"),
    ],
)
def test_bad_specs_are_refused_with_the_allowed_forms(text, match):
    with pytest.raises(ValueError, match=match):
        parse_terrain_spec(text)
    with pytest.raises(ValueError, match="--terrain"):
        parse_terrain_spec(text, "--terrain")


def test_every_spec_is_flat_where_trials_start_and_runs_far_enough():
    rng = np.random.default_rng(0)
    texts = (
        "flat", "slope:0.2", "random-slopes:0.1", "stairs:0.05:0.6", "stairs:-0.05:0.3",
        "stairs:-0.08..-0.03:0.25..0.4", "random-stairs:0.08:0.25", "mixed:0.3:0.08:0.25",
    )  # fmt: skip
    for text in texts:
        spec = parse_terrain_spec(text)
        terrain = spec.make(rng)
        for x in np.linspace(-0.9, 0.99, 20):
            assert terrain.height_m(x) == 0.0
            assert terrain.normal(x)[2] == 1.0
        if spec.kind not in ("flat", "slope"):  # the others extend their end segments
            assert terrain.x_m[-1] >= SPEC_LENGTH_M


def test_a_slope_rises_at_its_angle_after_one_metre():
    terrain = parse_terrain_spec("slope:0.1").make()
    assert terrain.height_m(11.0) == pytest.approx(10.0 * math.tan(0.1), rel=1e-12)
    np.testing.assert_allclose(terrain.normal(5.0), [-math.sin(0.1), 0.0, math.cos(0.1)])


def test_stairs_climb_one_rise_per_tread():
    terrain = parse_terrain_spec("stairs:-0.05:0.6").make()
    # The first riser is at x = 1 m; each tread is 0.6 m long.
    assert terrain.height_m(1.3) == pytest.approx(-0.05)
    assert terrain.height_m(1.0 + 10 * 0.6 + 0.3) == pytest.approx(-0.55)


def test_random_slopes_are_drawn_from_the_generator():
    spec = parse_terrain_spec("random-slopes:0.1")
    assert spec.random and not parse_terrain_spec("slope:0.1").random
    rng = np.random.default_rng(4)
    first, second = spec.make(rng), spec.make(rng)
    again = spec.make(np.random.default_rng(4))
    assert np.array_equal(first.z_m, again.z_m)
    assert not np.array_equal(first.z_m, second.z_m)
    angles = np.arctan(np.diff(first.z_m) / np.diff(first.x_m))
    assert np.abs(angles).max() <= 0.1 + 1e-12
    with pytest.raises(ValueError, match="needs a numpy.random.Generator"):
        spec.make(None)


def _flights(terrain):
    """The (rise, tread) of every step of a course: a riser is a knot pair 2 mm apart."""
    x, z = terrain.x_m, terrain.z_m
    risers = np.flatnonzero(np.isclose(np.diff(x), 0.002))
    rises = z[risers + 1] - z[risers]
    treads = x[risers + 2] - x[risers]  # riser and tread of one step, up to the next knot
    return rises, treads


def test_drawn_stairs_draw_one_rise_and_one_tread_per_course_in_their_ranges():
    spec = parse_terrain_spec("stairs:0.03..0.08:0.25..0.4")
    assert spec.random
    rng = np.random.default_rng(2)
    courses = [spec.make(rng) for _ in range(20)]
    for terrain in courses:
        rises, treads = _flights(terrain)
        # Every step of one course alike (the last tread runs to the course's end).
        np.testing.assert_allclose(rises, rises[0], rtol=1e-9)
        np.testing.assert_allclose(treads[:-1], treads[0], rtol=1e-9)
        assert 0.03 <= rises[0] <= 0.08 and 0.25 <= treads[0] <= 0.4
    first_rises = [_flights(t)[0][0] for t in courses]
    assert len(set(first_rises)) == 20  # a new staircase every course
    again = spec.make(np.random.default_rng(2))
    assert np.array_equal(again.z_m, courses[0].z_m)


def test_random_stairs_go_up_and_down_in_flights_with_landings():
    spec = parse_terrain_spec("random-stairs:0.03..0.08:0.25..0.4")
    terrain = spec.make(np.random.default_rng(5))
    rises, treads = _flights(terrain)
    assert np.all((np.abs(rises) >= 0.03 - 1e-12) & (np.abs(rises) <= 0.08 + 1e-12))
    assert (rises > 0).any() and (rises < 0).any()
    # Within a flight the rise and tread are one draw; flights have 3 to 8 steps.
    changes = np.flatnonzero(np.abs(np.diff(rises)) > 1e-12) + 1
    lengths = np.diff(np.concatenate([[0], changes, [rises.size]]))
    assert lengths[:-1].min() >= 3 and lengths.max() <= 8 * 2  # two flights may draw alike
    # Every step is level except its riser: the treads of a course are flat.
    slopes = np.diff(terrain.z_m) / np.diff(terrain.x_m)
    level = ~np.isclose(np.diff(terrain.x_m), 0.002)
    assert np.all(slopes[level] == 0.0)


def test_mixed_courses_hold_stairs_and_random_slopes_within_their_bounds():
    spec = parse_terrain_spec("mixed:0.15:0.05:0.3")
    terrain = spec.make(np.random.default_rng(1))
    dx, dz = np.diff(terrain.x_m), np.diff(terrain.z_m)
    risers = np.isclose(dx, 0.002)
    np.testing.assert_allclose(np.abs(dz[risers]), 0.05, rtol=1e-9)
    angles = np.arctan(dz[~risers] / dx[~risers])
    assert np.abs(angles).max() <= 0.15 + 1e-12
    assert (np.abs(angles) > 0.01).sum() > 20  # random slopes, not only treads
    assert risers.sum() > 20
    with pytest.raises(ValueError, match="needs a numpy.random.Generator"):
        spec.make(None)


def test_set_terrain_equals_a_simulator_built_on_it(spring_flamingo):
    """A simulator moved to another ground runs bit for bit as one made on it."""
    ground = parse_terrain_spec("random-slopes:0.3").make(np.random.default_rng(1))
    moved = Simulator(spring_flamingo)
    moved.set_terrain(ground)
    built = Simulator(spring_flamingo, terrain=ground)
    q = spring_flamingo.neutral_configuration()
    q[0] = 5.0  # on the slopes
    q[1] = ground.height_m(5.0) + 1.0
    zero = np.zeros(len(spring_flamingo.actuated_joints))
    for sim in (moved, built):
        sim.reset(q)
        for _ in range(800):  # falls 1 m onto the slope, limp
            sim.step(zero)
    assert moved.point_in_contact.any()
    assert np.array_equal(moved.q, built.q) and np.array_equal(moved.v, built.v)
    with pytest.raises(ValueError, match="terrain must be a Terrain"):
        moved.set_terrain("flat")
