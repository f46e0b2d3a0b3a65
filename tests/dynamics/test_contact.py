"""The Numba contact law and terrain against their plain-NumPy twins, and terrain validation."""

import math

import numpy as np
import pytest

from biped.dynamics import GroundContact, Terrain, flat, random_slopes, slope, steps
from biped.dynamics.contact import contact_force
from biped.dynamics.terrain import terrain_height_normal

from .twins import contact_twin, terrain_twin


def test_contact_law_matches_twin_sticking_and_slipping():
    rng = np.random.default_rng(3)
    params = GroundContact().as_array()
    slipped = stuck = 0
    for _ in range(2000):
        angle = rng.uniform(-0.5, 0.5)
        nx, nz = -math.sin(angle), math.cos(angle)
        p = rng.normal(size=3) * 0.1
        p[2] = rng.uniform(-0.005, 0.002)
        vel = rng.normal(size=3)
        anchor = p + rng.normal(size=3) * 0.002
        in_contact = int(rng.integers(0, 2))
        flag1, d1, *rest = contact_force(*p, *vel, 0.0, nx, nz, params, *anchor, in_contact)
        f1, a1 = np.array(rest[:3]), np.array(rest[3:])
        f2, a2, flag2, d2 = contact_twin(p, vel, 0.0, nx, nz, params, anchor, in_contact)
        assert flag1 == flag2
        np.testing.assert_allclose(f1, f2, atol=1e-9)
        np.testing.assert_allclose(d1, d2, atol=1e-15)
        if flag1:
            np.testing.assert_allclose(a1, a2, atol=1e-12)
            fn = f1 @ np.array([nx, 0, nz])
            ft = np.linalg.norm(f1 - fn * np.array([nx, 0, nz]))
            assert fn >= 0.0  # the ground never pulls
            assert ft <= params[4] * fn + 1e-9  # inside the friction cone
            slipped += ft > params[4] * fn - 1e-9 and fn > 0
            stuck += ft < params[4] * fn - 1e-6
    assert slipped > 50 and stuck > 50  # both regimes were exercised


def test_terrain_matches_twin():
    rng = np.random.default_rng(4)
    terrains = [flat(0.1), slope(0.2), random_slopes(rng, 0.1, length_m=20.0), steps(0.1, 0.3, 5)]
    for terrain in terrains:
        for x in rng.uniform(terrain.x_m[0] - 2, terrain.x_m[-1] + 2, 500):
            got = terrain_height_normal(terrain.x_m, terrain.z_m, x)
            np.testing.assert_allclose(got, terrain_twin(terrain.x_m, terrain.z_m, x), atol=1e-12)


def test_terrain_shapes():
    assert slope(0.1).height_m(2.0) == pytest.approx(2.0 * math.tan(0.1))
    np.testing.assert_allclose(slope(0.1).normal(5.0), [-math.sin(0.1), 0.0, math.cos(0.1)])
    stairs = steps(rise_m=0.1, run_m=0.3, n_steps=3, start_m=1.0)
    assert stairs.height_m(0.5) == 0.0
    assert stairs.height_m(1.15) == pytest.approx(0.1)
    assert stairs.height_m(10.0) == pytest.approx(0.3)
    assert abs(stairs.normal(1.001)[0]) > 0.99  # a riser pushes back horizontally


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"normal_stiffness_n_per_m": -1.0}, "normal_stiffness"),
        ({"friction_coefficient": float("nan")}, "friction_coefficient"),
        ({"normal_damping_ns_per_m": -5.0}, "normal_damping"),
    ],
)
def test_bad_ground_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        GroundContact(**kwargs)


def test_bad_terrain():
    with pytest.raises(ValueError, match="increasing"):
        Terrain(np.array([0.0, 0.0]), np.array([0.0, 1.0]))
    with pytest.raises(ValueError, match="finite"):
        Terrain(np.array([0.0, 1.0]), np.array([0.0, np.nan]))
    with pytest.raises(ValueError, match="angle"):
        slope(2.0)
