"""The MuJoCo adapter's Numba kernels against plain-Python twins and MuJoCo's own read-back."""

import math

import numpy as np
import pytest

from biped.dynamics.mujoco_engine import MujocoSimulator
from biped.dynamics.mujoco_kernel import (
    STATE_BLEW_UP,
    STATE_NOT_FINITE,
    STATE_OK,
    contact_point_forces,
    foot_events,
    ground_depths,
    soft_stop_forces,
    state_status,
)
from biped.dynamics.terrain import random_slopes, steps
from biped.tasks.walking import start_state

from .twins import depth_normal_twin

mujoco = pytest.importorskip("mujoco")


def test_contact_forces_are_mujocos_own_read_back(spring_flamingo):
    """Standing, then a few steps: the kernel's world forces are mj_contactForce's, turned by
    the contact frames, summed per sphere (the plain-Python twin)."""
    sim = MujocoSimulator(spring_flamingo)
    q, v = start_state(spring_flamingo)
    sim.reset(q, v)
    for _ in range(30):
        sim.step(np.zeros(6))
    m, d = sim.mj_model, sim.mj_data
    assert d.ncon >= 2
    twin = np.zeros_like(sim._forces)
    local = np.zeros(6)
    for c in range(d.ncon):
        contact = d.contact[c]
        mujoco.mj_contactForce(m, d, c, local)
        world = contact.frame.reshape(3, 3).T @ local[:3]
        for geom, sign in ((contact.geom2, 1.0), (contact.geom1, -1.0)):
            point = sim._geom_point[geom]
            if point >= 0:
                twin[point] += sign * world
    forces = np.zeros_like(twin)
    in_contact = np.zeros(len(twin), dtype=np.int64)
    contact_point_forces(d.contact.geom, d.contact.efc_address, d.contact.frame, d.efc_force,
                         sim._geom_point, forces, in_contact)  # fmt: skip
    np.testing.assert_allclose(forces, twin, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(in_contact != 0, np.any(twin != 0.0, axis=1))
    assert forces[:, 2].sum() > 0.0  # the ground pushes up


def test_soft_stops_push_back_beyond_the_limits_and_never_pull():
    rng = np.random.default_rng(1)
    index = np.array([[0, 0], [2, 1]], dtype=np.int64)
    params = np.array([[-0.5, 0.5, 100.0, 2.0], [0.0, 2.0, 50.0, 1.0]])
    for _ in range(200):
        qpos, qvel = rng.uniform(-3, 3, size=3), rng.uniform(-20, 20, size=2)
        qfrc = rng.normal(size=2)  # overwritten
        soft_stop_forces(qpos, qvel, index, params, qfrc)
        twin = np.zeros(2)
        for (iq, iv), (lo, hi, k, b) in zip(index, params, strict=True):
            if qpos[iq] < lo:
                twin[iv] += max(k * (lo - qpos[iq]) - b * qvel[iv], 0.0)
            elif qpos[iq] > hi:
                twin[iv] += min(k * (hi - qpos[iq]) - b * qvel[iv], 0.0)
        np.testing.assert_array_equal(qfrc, twin)


def test_depths_are_our_terrains():
    terrain = random_slopes(np.random.default_rng(2), 0.2, length_m=30.0)
    rng = np.random.default_rng(3)
    positions = np.column_stack(
        [rng.uniform(-5, 35, 50), rng.normal(size=50), rng.uniform(-3, 3, 50)]
    )
    depths = np.zeros(50)
    deepest = ground_depths(positions, terrain.x_m, terrain.z_m, depths)
    twin = [(terrain.height_m(x) - z) * terrain.normal(x)[2] for x, _, z in positions]
    np.testing.assert_allclose(depths, twin, rtol=0, atol=1e-14)
    assert deepest == max(twin)
    # Past a riser's face the depth is the distance to the face (1 cm), not 4 cm under the tread.
    stairs = steps(0.05, 0.3, 3, start_m=1.0)
    positions = np.array([[1.0108, 0.0, 0.01], [1.5, 0.0, 0.09], [0.5, 0.0, 0.01]])
    depths = np.zeros(3)
    ground_depths(positions, stairs.x_m, stairs.z_m, depths)
    twin = [depth_normal_twin(stairs.x_m, stairs.z_m, x, z)[0] for x, _, z in positions]
    np.testing.assert_allclose(depths, twin, rtol=0, atol=1e-14)
    assert depths[0] == pytest.approx(0.0104, abs=1e-4) and depths[1] == pytest.approx(0.01)


def test_foot_events_count_touchdowns_liftoffs_and_body_contacts():
    foot_of = np.array([0, 0, 1, 1, -1, -1], dtype=np.int64)
    forces = np.arange(18.0).reshape(6, 3)
    foot_force, contact = np.zeros((2, 3)), np.zeros(2, dtype=np.int64)
    touchdowns, liftoffs = np.zeros(2, dtype=np.int64), np.zeros(2, dtype=np.int64)
    body = np.zeros(1, dtype=np.int64)
    rng = np.random.default_rng(4)
    twin_contact, twin_down, twin_up = [0, 0], [0, 0], [0, 0]
    for _ in range(300):
        in_contact = rng.integers(0, 2, size=6)
        foot_events(in_contact, forces, foot_of, foot_force, contact, touchdowns, liftoffs, body)
        for foot in (0, 1):
            now = int(in_contact[2 * foot] or in_contact[2 * foot + 1])
            twin_down[foot] += now and not twin_contact[foot]
            twin_up[foot] += twin_contact[foot] and not now
            twin_contact[foot] = now
            expected = (forces[2 * foot] * in_contact[2 * foot]
                        + forces[2 * foot + 1] * in_contact[2 * foot + 1])  # fmt: skip
            np.testing.assert_array_equal(foot_force[foot], expected)
        assert list(contact) == twin_contact and body[0] == in_contact[4:].sum()
    assert list(touchdowns) == twin_down and list(liftoffs) == twin_up


def test_state_status():
    q, v = np.zeros(3), np.zeros(3)
    assert state_status(q, v, 100.0) == STATE_OK
    assert state_status(q, np.array([0.0, 101.0, 0.0]), 100.0) == STATE_BLEW_UP
    assert state_status(np.array([math.nan, 0, 0]), v, 100.0) == STATE_NOT_FINITE
    assert state_status(q, np.array([1e9, math.inf, 0]), 100.0) == STATE_NOT_FINITE
