"""The illusion in 3D: standing M2, displaced in roll or pitch, rings as its modes predict.

The prediction (:mod:`biped.control.standing_modes`) is the virtual springs and dampers acting on
the body's pose with the feet held still: the body's inertia with the legs that follow it, the
potential energy's curvature, the coupling of roll with the sideways and yaw motion of the origin.
The measurement reads the ring of the simulated robot by zero crossings and the logarithmic
decrement, and by a least-squares fit of a damped cosine; neither knows the model.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from biped.control.standing_modes import FeetFixedBody
from biped.dynamics.contact import GroundContact
from biped.robots import make_robot
from biped.tasks.vmc_check import fit_second_order
from biped.tasks.vmc_check3d import RING_ROLL, ring, ring_frequency_damping, standing_controller
from biped.tasks.walking3d import start_state_3d

#: The default ground's springs ten times stiffer: the feet then stay put (to 0.1 mm).
STIFF_GROUND = GroundContact(3.0e5, 150.0, 3.0e5, 150.0)


@pytest.fixture(scope="module")
def m2():
    return make_robot("m2")


@pytest.fixture(scope="module")
def rings(m2):
    out = {(axis, "default"): ring(m2, standing_controller(m2), axis) for axis in ("roll", "pitch")}
    out[("roll", "stiff")] = ring(
        m2, standing_controller(m2), "roll", contact=STIFF_GROUND, dt_s=2.5e-4
    )
    return out


def _errors(measured: tuple[float, float], predicted) -> tuple[float, float]:
    wn, zeta = measured
    return (
        abs(wn / predicted.natural_frequency_radps - 1.0),
        abs(zeta / predicted.damping_ratio - 1.0),
    )


@pytest.mark.parametrize("axis", ["roll", "pitch"])
def test_standing_m2_rings_at_the_frequency_and_damping_its_modes_predict(rings, axis):
    r = rings[(axis, "default")]
    for fit in (
        ring_frequency_damping(r.t_s, r.angle_rad, 2),
        fit_second_order(r.t_s, r.angle_rad),
    ):
        frequency_error, damping_error = _errors(fit, r.predicted)
        assert frequency_error < 0.1
        assert damping_error < 0.1


def test_with_the_feet_held_still_the_roll_ring_is_the_prediction_to_one_percent(rings):
    """What is left on the default ground (2% in frequency, 5% in damping) is the ground."""
    r = rings[("roll", "stiff")]
    for n_half_periods in (2, 3, 4):
        measured = ring_frequency_damping(r.t_s, r.angle_rad, n_half_periods)
        frequency_error, damping_error = _errors(measured, r.predicted)
        assert frequency_error < 0.01
        assert damping_error < 0.01


def test_the_trunk_alone_about_its_origin_is_not_what_rings(m2, rings):
    """sqrt((k - m_b g h_b) / (I_xx + m_b h_b^2)) misses the legs and the sideways coupling."""
    spec = m2.spec
    m, h = spec.body_mass_kg, spec.body_com_above_hip_m
    k, b = RING_ROLL
    inertia = spec.body_inertia_kgm2[0] + m * h * h
    stiffness = k - m * 9.81 * h
    wn_trunk = math.sqrt(stiffness / inertia)
    zeta_trunk = b / (2.0 * math.sqrt(stiffness * inertia))
    r = rings[("roll", "stiff")]
    wn, zeta = ring_frequency_damping(r.t_s, r.angle_rad, 2)
    assert wn < 0.8 * wn_trunk  # 13.4 against 18.3 rad/s
    assert zeta > 1.3 * zeta_trunk  # 0.37 against 0.25


def test_a_damped_cosine_is_read_back_exactly():
    t = np.arange(2000) * 1e-3
    wn, zeta = 13.0, 0.37
    wd = wn * math.sqrt(1 - zeta**2)
    x = 0.01 * np.exp(-zeta * wn * t) * np.cos(wd * t + 0.4)
    measured = ring_frequency_damping(t, x, 3)
    assert measured == pytest.approx((wn, zeta), rel=1e-4)


def test_the_legs_follow_the_body_with_the_soles_still(m2):
    """The velocity map (Jacobians) equals the derivative of the pose map (Newton IK)."""
    q, _ = start_state_3d(m2, 0.0, sway_mps=0.0)
    body = FeetFixedBody(m2, q)
    rng = np.random.default_rng(0)
    x = rng.uniform(-0.02, 0.02, 6)
    xdot = rng.uniform(-1.0, 1.0, 6)
    h = 1e-6
    finite = pin.difference(
        m2.model, body.configuration(x - h * xdot), body.configuration(x + h * xdot)
    ) / (2 * h)
    q_x = body.configuration(x)
    # The map takes the world angular velocity; x holds a rotation vector: omega = J_l theta'.
    velocity = np.concatenate([xdot[:3], pin.Jexp3(-x[3:]) @ xdot[3:]])
    v = body.velocity_map(q_x) @ velocity
    np.testing.assert_allclose(v, finite, atol=1e-6)
    data = m2.model.createData()
    pin.forwardKinematics(m2.model, data, q_x, v)
    for side in ("left", "right"):
        frame = m2.frame_id(f"{side}_sole")
        sole = pin.getFrameVelocity(m2.model, data, frame, pin.LOCAL).vector
        np.testing.assert_allclose(sole, 0.0, atol=1e-9)
    M_b = body.mass_matrix()
    np.testing.assert_allclose(M_b, M_b.T, atol=1e-12)
    # The legs add to the trunk's roll inertia about its origin, they never take from it.
    spec = m2.spec
    trunk = spec.body_inertia_kgm2[0] + spec.body_mass_kg * spec.body_com_above_hip_m**2
    assert M_b[3, 3] > trunk


@pytest.mark.parametrize(("axis", "amplitude_rad"), [("roll", 0.02), ("pitch", 0.04)])
def test_standing_m2_comes_back_from_a_larger_displacement(m2, axis, amplitude_rad):
    """Before the split's pitch targets and tie-break, 0.02 rad of either wound the hip yaw
    joints up until the lighter foot spun and the simulation blew up."""
    r = ring(m2, standing_controller(m2), axis, amplitude_rad)
    assert np.abs(r.angle_rad[-100:]).max() < 0.01 * amplitude_rad
