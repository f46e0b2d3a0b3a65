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
    ],
)
def test_bad_specs_are_refused_with_the_allowed_forms(text, match):
    with pytest.raises(ValueError, match=match):
        parse_terrain_spec(text)
    with pytest.raises(ValueError, match="--terrain"):
        parse_terrain_spec(text, "--terrain")


def test_every_spec_is_flat_where_trials_start_and_runs_far_enough():
    rng = np.random.default_rng(0)
    for text in ("flat", "slope:0.2", "random-slopes:0.1", "stairs:0.05:0.6", "stairs:-0.05:0.3"):
        spec = parse_terrain_spec(text)
        terrain = spec.make(rng)
        for x in np.linspace(-0.9, 0.99, 20):
            assert terrain.height_m(x) == 0.0
            assert terrain.normal(x)[2] == 1.0
        if spec.kind in ("random-slopes", "stairs"):  # the others extend their end segments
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
