"""The Numba contact law and terrain against their plain-NumPy twins, and terrain validation."""

import math

import numpy as np
import pytest

from biped.dynamics import GroundContact, Terrain, flat, random_slopes, slope, steps
from biped.dynamics.contact import contact_force
from biped.dynamics.terrain import (
    parse_terrain_spec,
    random_course,
    terrain_depth_normal,
    terrain_height_normal,
)

from .twins import closest_points, contact_twin, depth_normal_twin, terrain_twin

#: The anchor and contact flag of a point at touchdown (no contact history): the anchor is
#: not read.
TOUCHDOWN = (0.0, 0.0, 0)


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
        depth = -p[2] * nz  # under ground of height 0 with this normal
        flag1, d1, *rest = contact_force(*p, *vel, depth, nx, nz, params, *anchor, in_contact)
        f1, a1 = np.array(rest[:3]), np.array(rest[3:])
        f2, a2, flag2, d2 = contact_twin(p, vel, depth, nx, nz, params, anchor, in_contact)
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


def _riser_face(rise_m: float):
    """Stairs from x = 1 m with a riser of 2 mm run: (terrain, the riser's bottom knot, its unit
    direction from its bottom to its top, its outward unit normal), the normal by hand: that
    direction turned a quarter turn anticlockwise (-x for a step up, +x for a step down)."""
    terrain = steps(rise_m, 0.3, 3, start_m=1.0)
    bottom = np.array([1.0, 0.0])
    edge = np.array([0.002, rise_m])
    along = edge / np.linalg.norm(edge)
    outward = np.array([-along[1], along[0]])
    return terrain, bottom, along, outward


@pytest.mark.parametrize("rise_m", [0.05, -0.05])
def test_a_point_past_a_risers_face_is_pushed_out_through_the_face(rise_m):
    """1 cm inside the step's block, 4 cm under the upper tread: depth 1 cm to the face, normal
    the face's (-x going up, +x going down), not the height field's 4 cm straight up."""
    terrain, bottom, along, outward = _riser_face(rise_m)
    upper = max(rise_m, 0.0)
    face = bottom + along * (upper - 0.04 - bottom[1]) / along[1]  # on the face, 4 cm down
    point = face - 0.01 * outward
    h, _, nz_field = terrain_height_normal(terrain.x_m, terrain.z_m, point[0])
    assert (h - point[1]) * nz_field == pytest.approx(0.04, abs=1e-3)  # what the height field said
    depth, nx, nz = terrain_depth_normal(terrain.x_m, terrain.z_m, *point, *TOUCHDOWN)
    assert depth == pytest.approx(0.01, abs=1e-12)
    np.testing.assert_allclose([nx, nz], outward, atol=1e-12)
    assert nx * np.sign(rise_m) < -0.999
    # The law then pushes it out through the face with k_n times 1 cm and barely lifts it.
    params = GroundContact().as_array()
    _, _, fx, _, fz, *_ = contact_force(
        point[0], 0.0, point[1], 0.0, 0.0, 0.0, depth, nx, nz, params, 0.0, 0.0, 0.0, 0
    )
    assert math.hypot(fx, fz) == pytest.approx(params[0] * 0.01)
    assert abs(fz) < 0.05 * abs(fx)


def test_at_a_risers_foot_the_nearer_surface_pushes():
    terrain, bottom, along, outward = _riser_face(0.05)
    x, z = terrain.x_m, terrain.z_m
    # 0.5 mm before the face, 3 mm under the lower tread: the tread (3 mm) is nearer than the
    # riser's foot (3.04 mm), straight up.
    assert terrain_depth_normal(x, z, 0.9995, -0.003, *TOUCHDOWN) == (0.003, 0.0, 1.0)
    # Just past the face, 4 mm up it: the face, 1.3 mm away, not the lower tread's end (4.3 mm).
    point = np.array([1.0015, 0.004])
    depth, nx, nz = terrain_depth_normal(x, z, *point, *TOUCHDOWN)
    assert depth == pytest.approx(abs((point - bottom) @ outward), abs=1e-15)
    np.testing.assert_allclose([nx, nz], outward, atol=1e-12)
    # Below both, past the corner: the corner itself, and the direction to it.
    point = np.array([1.0005, -0.002])
    depth, nx, nz = terrain_depth_normal(x, z, *point, *TOUCHDOWN)
    assert depth == pytest.approx(np.linalg.norm(bottom - point), abs=1e-15)
    np.testing.assert_allclose([nx, nz], (bottom - point) / depth, atol=1e-12)


@pytest.mark.parametrize("rise_m", [0.05, -0.05])
def test_a_toe_standing_on_a_tread_near_its_edge_is_held_up_by_the_tread(rise_m):
    """Feature tracking: a point that touched down on the upper tread 4 mm from its edge and is
    pressed 5 mm deep (Spring Flamingo's blind toe on 5 cm stairs) is nearer the riser's face
    (4 mm) than the tread (5 mm). In contact, its anchor on the tread, it is pushed straight up
    by the 5 mm, along the tread's normal; without contact history (at touchdown) the nearest
    surface, the face, as before."""
    terrain, bottom, along, outward = _riser_face(rise_m)
    x, z = terrain.x_m, terrain.z_m
    edge = bottom + along * abs(rise_m) / along[1] if rise_m > 0 else bottom
    back = 1.0 if rise_m > 0 else -1.0  # from the edge onto the upper tread
    px, pz = edge[0] + back * 0.004, edge[1] - 0.005
    anchor = (px, edge[1])  # where it touched down, straight above on the tread
    depth, nx, nz = terrain_depth_normal(x, z, px, pz, *anchor, 1)
    assert depth == pytest.approx(0.005, abs=1e-15) and (nx, nz) == (0.0, 1.0)
    depth, nx, nz = terrain_depth_normal(x, z, px, pz, *TOUCHDOWN)
    assert depth == pytest.approx(abs((np.array([px, pz]) - bottom) @ outward), abs=1e-15)
    assert depth < 0.0045  # nearer than the tread (5 mm): the face pushes at touchdown
    np.testing.assert_allclose([nx, nz], outward, atol=1e-12)
    # The law then holds it up with k_n times 5 mm and no sideways push.
    params = GroundContact().as_array()
    flag, _, fx, _, fz, *_ = contact_force(
        px, 0.0, pz, 0.0, 0.0, 0.0, 0.005, 0.0, 1.0, params, anchor[0], 0.0, anchor[1], 1
    )
    assert flag == 1 and fz == pytest.approx(params[0] * 0.005) and fx == 0.0


@pytest.mark.parametrize("rise_m", [0.05, -0.05])
def test_a_point_that_came_in_through_a_face_is_pushed_out_through_it(rise_m):
    """Anchored on the face (it touched down there), 5 mm in and 1 mm under the upper tread:
    pushed back out through the face by 5 mm, not up through the tread by 1 mm as the nearest
    surface (and the height field) would; without contact history, the tread."""
    terrain, bottom, along, outward = _riser_face(rise_m)
    x, z = terrain.x_m, terrain.z_m
    upper = max(rise_m, 0.0)
    face = bottom + along * (upper - 0.001 - bottom[1]) / along[1]  # on the face, 1 mm down
    anchor = bottom + along * (upper - 0.02 - bottom[1]) / along[1]  # it came in 2 cm down
    point = face - 0.005 * outward
    depth, nx, nz = terrain_depth_normal(x, z, *point, *anchor, 1)
    assert depth == pytest.approx(0.005, abs=1e-12)
    np.testing.assert_allclose([nx, nz], outward, atol=1e-12)
    depth, nx, nz = terrain_depth_normal(x, z, *point, *TOUCHDOWN)
    assert depth == pytest.approx(upper - point[1], abs=1e-15) and (nx, nz) == (0.0, 1.0)
    assert depth < 0.0013  # 1.2 mm: the tread is nearer than the face


def test_a_point_that_slid_off_its_surface_gets_the_nearest_one():
    """Anchored on the lower tread short of a riser's foot and slid past it, under the upper
    tread: its foot on the lower tread lies beyond the tread's end, so it gets the nearest
    surface (the face), as at touchdown."""
    terrain, bottom, along, outward = _riser_face(0.05)
    x, z = terrain.x_m, terrain.z_m
    point = (1.003, 0.01)
    got = terrain_depth_normal(x, z, *point, 0.99, 0.0, 1)
    assert got == terrain_depth_normal(x, z, *point, *TOUCHDOWN)
    assert got[0] == pytest.approx(abs((np.array(point) - bottom) @ outward), abs=1e-15)


def test_away_from_risers_the_depth_is_the_height_fields_bit_for_bit():
    """Flat, slopes and random slopes have no riser: exactly ``(h - z) n_z`` and the segment's
    normal, whatever the contact history, so every flat and slope result stands. So on stairs
    far from a riser, at touchdown and anchored on the tread above the point."""
    rng = np.random.default_rng(5)
    terrains = [
        flat(0.1),
        slope(0.3, start_m=1.0),
        slope(-0.5),
        random_slopes(rng, 0.5, length_m=30.0),
        parse_terrain_spec("random-slopes:0.5").make(rng),
    ]
    for terrain in terrains:
        x = rng.uniform(terrain.x_m[0] - 2.0, min(terrain.x_m[-1], 40.0) + 2.0, 3000)
        for px in x:
            h, nx, nz = terrain_height_normal(terrain.x_m, terrain.z_m, px)
            pz = h + rng.uniform(-0.2, 0.05)
            ax = px + rng.uniform(-0.05, 0.05)
            history = (ax, terrain.height_m(ax) + rng.uniform(-0.01, 0.01), int(rng.integers(2)))
            got = terrain_depth_normal(terrain.x_m, terrain.z_m, px, pz, *history)
            assert got == ((h - pz) * nz, nx, nz)
    stairs = steps(0.05, 0.3, 10)
    risers = stairs.x_m[1:-2:2]
    x = rng.uniform(0.0, 4.0, 3000)
    z = rng.uniform(-0.02, 0.6, 3000)
    h, nx, nz = np.array([terrain_height_normal(stairs.x_m, stairs.z_m, px) for px in x]).T
    far = np.abs(x[:, None] - risers[None, :]).min(axis=1) > np.abs(h - z) + 0.003
    assert far.sum() > 1000
    for px, pz, hi, nxi, nzi in zip(x[far], z[far], h[far], nx[far], nz[far], strict=True):
        for history in (TOUCHDOWN, (px, hi, 1)):
            got = terrain_depth_normal(stairs.x_m, stairs.z_m, px, pz, *history)
            assert got == ((hi - pz) * nzi, nxi, nzi)


def _contact_history(rng, terrain, px):
    """A random (anchor x, anchor z, in contact): at touchdown; anchored on the surface near
    the point (its tread, or a riser's face when that lies under the anchor); or on the face of
    the riser nearest the point."""
    kind = rng.integers(3)
    if kind == 0:
        return 0.0, 0.0, 0
    if kind == 1:
        ax = px + rng.uniform(-0.01, 0.01)
        return ax, terrain.height_m(ax), 1
    x, z = terrain.x_m, terrain.z_m
    risers = np.flatnonzero(np.abs(np.diff(z)) > np.diff(x))
    k = risers[np.argmin(np.abs(x[risers] - px))]
    u = rng.uniform(0.0, 1.0)
    return x[k] + u * (x[k + 1] - x[k]), z[k] + u * (z[k + 1] - z[k]), 1


def _distance_to_profile(terrain, px, pz):
    """The distance from (px, pz) to the nearest point of the profile: the nearest of each
    segment's closest points (the end segments extended), the twin's."""
    _, qx, qz = closest_points(terrain.x_m, terrain.z_m, px, pz)
    return float(np.min(np.hypot(qx, qz)))


def test_depth_and_normal_match_a_brute_force_twin_on_stairs_and_courses():
    """Every point of stairs and mixed courses, with random contact histories, against the twin
    that searches every segment of the profile for the anchor's and the point's nearest; at
    touchdown the depth never exceeds the vertical gap, and a tracked surface's depth is never
    below the distance to the nearest point of the profile."""
    rng = np.random.default_rng(6)
    terrains = [
        steps(0.05, 0.3, 8),
        steps(-0.1, 0.25, 8),
        random_course(rng, (0.02, 0.1), (0.2, 0.4), max_angle_rad=0.3, length_m=15.0),
    ]
    riser_hits = tracked = 0
    for terrain in terrains:
        for _ in range(4000):
            px = rng.uniform(0.0, min(terrain.x_m[-1], 16.0))
            h = terrain.height_m(px)
            pz = h + rng.uniform(-0.1, 0.01)
            history = _contact_history(rng, terrain, px)
            got = terrain_depth_normal(terrain.x_m, terrain.z_m, px, pz, *history)
            twin = depth_normal_twin(terrain.x_m, terrain.z_m, px, pz, *history)
            np.testing.assert_allclose(got, twin, atol=1e-12)
            if got[0] > 0.0:
                nearest = terrain_depth_normal(terrain.x_m, terrain.z_m, px, pz, *TOUCHDOWN)
                assert nearest[0] <= (h - pz) + 1e-12
                if got != nearest:  # a tracked surface: a true distance to the profile
                    assert got[0] >= _distance_to_profile(terrain, px, pz) - 1e-12
                assert got[1] ** 2 + got[2] ** 2 == pytest.approx(1.0)
                riser_hits += abs(got[1]) > 0.9
                tracked += got[0] > nearest[0] + 1e-6
    assert riser_hits > 300  # the face's law was exercised
    assert tracked > 300  # and the tracked surface's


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
