"""Virtual components, the ankle bound, the state machine, the swing profile and the policies."""

from __future__ import annotations

import math

import numpy as np
import pytest

from biped.control.ankle import AnkleControl
from biped.control.components import LinearDamper, LinearSpringDamper, RotationalSpringDamper
from biped.control.gait import GaitParameters, LegState, leg_state_after, next_leg_state
from biped.control.placement import (
    CapturePointPlacement,
    FixedPlacement,
    RaibertPlacement,
    TouchdownState,
)
from biped.control.swing import ankle_target, clearance_bump, minimum_jerk


def test_spring_damper_parts_sum_and_signs():
    c = LinearSpringDamper(1500.0, 150.0, 140.0)
    spring, damper, ff = c.parts(0.80, 0.1, 0.82)
    assert spring == pytest.approx(1500.0 * 0.02)
    assert damper == pytest.approx(-15.0)
    assert ff == 140.0
    assert c.force(0.80, 0.1, 0.82) == pytest.approx(spring + damper + ff)
    r = RotationalSpringDamper(70.0, 12.0)
    assert r.moment(0.1, 0.0, 0.0) < 0.0  # pulls a forward lean back
    assert sum(r.parts(0.1, 0.5, 0.0)) == pytest.approx(r.moment(0.1, 0.5, 0.0))
    assert LinearDamper(100.0).force(0.6, 0.5) == pytest.approx(-10.0)
    with pytest.raises(ValueError, match="stiffness_n_per_m"):
        LinearSpringDamper(-1.0, 0.0)


def test_ankle_torque_keeps_the_centre_of_pressure_on_the_sole():
    a = AnkleControl(40.0, toe_ahead_of_ankle_m=0.1725, heel_behind_ankle_m=0.0575, margin_m=0.02)
    rng = np.random.default_rng(0)
    for _ in range(200):
        fn = rng.uniform(0.0, 300.0)
        tau = a.torque_nm(rng.uniform(-2.0, 2.0), rng.uniform(0.0, 1.0), fn)
        if fn > 0:
            cop = tau / fn  # ahead of the ankle
            assert -0.0575 + 0.02 - 1e-12 <= cop <= 0.1725 - 0.02 + 1e-12
    assert a.torque_nm(1.0, 0.5, 0.0) == 0.0  # no load, no torque
    assert a.torque_nm(0.6, 0.5, 1000.0) == pytest.approx(4.0)  # too fast: toe down
    with pytest.raises(ValueError, match="margin_m"):
        AnkleControl(1.0, 0.1, 0.05, margin_m=0.06)


def test_state_machine_transitions():
    p = GaitParameters()
    S, T, W, L = LegState.SUPPORT, LegState.TOE_OFF, LegState.SWING, LegState.LANDING
    # Support -> toe-off needs time, the other foot down, the heel unloaded and the leg behind.
    assert next_leg_state(p, S, 0.30, 0.0, 10.0, 60.0, -0.1, S, 0.35) == T
    assert next_leg_state(p, S, 0.20, 0.0, 10.0, 60.0, -0.1, S, 0.35) == S
    assert next_leg_state(p, S, 0.30, 0.0, 25.0, 60.0, -0.1, S, 0.35) == S
    assert next_leg_state(p, S, 0.30, 0.0, 10.0, 60.0, +0.1, S, 0.35) == S
    assert next_leg_state(p, S, 0.30, 0.0, 10.0, 60.0, -0.1, W, 0.35) == S
    # Toe-off -> swing when unloaded or after its longest time.
    assert next_leg_state(p, T, 0.01, 0.01, 0.0, 5.0, -0.1, S, 0.35) == W
    assert next_leg_state(p, T, 0.01, 0.01, 0.0, 50.0, -0.1, S, 0.35) == T
    assert next_leg_state(p, T, 0.10, 0.10, 0.0, 50.0, -0.1, S, 0.35) == W
    # Swing -> landing when the phase is over; -> support on a loaded heel after the minimum time.
    assert next_leg_state(p, W, 0.36, 0.36, 0.0, 0.0, 0.2, S, 0.35) == L
    assert next_leg_state(p, W, 0.10, 0.10, 30.0, 30.0, 0.2, S, 0.35) == W
    assert next_leg_state(p, W, 0.25, 0.25, 30.0, 30.0, 0.2, S, 0.35) == S
    assert next_leg_state(p, L, 0.05, 0.40, 16.0, 16.0, 0.2, S, 0.35) == S
    with pytest.raises(ValueError, match="toe_off_heel_force_n"):
        GaitParameters(toe_off_heel_force_n=-1.0)


def test_swing_profile_ends_and_clearance():
    assert minimum_jerk(0.0) == 0.0 and minimum_jerk(1.0) == 1.0
    assert minimum_jerk(0.5) == pytest.approx(0.5)
    assert clearance_bump(0.5) == pytest.approx(1.0) and clearance_bump(0.0) == 0.0
    x, z = ankle_target(0.0, 0.35, -0.2, -0.78, 0.15, -0.79, 0.06, 0.3)
    assert (x, z) == pytest.approx((-0.2, -0.78))
    x, z = ankle_target(0.35, 0.35, -0.2, -0.78, 0.15, -0.79, 0.06, 0.3)
    assert (x, z) == pytest.approx((0.15, -0.79))
    x, z = ankle_target(0.45, 0.35, -0.2, -0.78, 0.15, -0.79, 0.06, 0.3)
    assert x == pytest.approx(0.15) and z == pytest.approx(-0.79 - 0.03)  # holds and extends
    _, z_mid = ankle_target(0.175, 0.35, -0.2, -0.78, 0.15, -0.79, 0.06, 0.3)
    assert z_mid == pytest.approx(-0.785 + 0.06)


def _touchdown(v: float, vd: float) -> TouchdownState:
    return TouchdownState(
        t_s=1.0,
        hip_speed_mps=v,
        hip_height_m=0.82,
        landed_ankle_ahead_of_hip_m=0.15,
        step_length_m=0.35,
        last_stance_time_s=0.5,
        desired_speed_mps=vd,
        step_mean_speed_mps=v,
    )


def test_placement_policies_formulas():
    fixed = FixedPlacement(0.12, 0.35)
    assert fixed.choose(_touchdown(0.7, 0.5)).end_ahead_of_hip_m == 0.12
    raibert = RaibertPlacement(gain_s=0.2, stance_time_s=0.4, swing_time_s=0.3)
    s = raibert.choose(_touchdown(0.7, 0.5))
    assert s.end_ahead_of_hip_m == pytest.approx(0.7 * 0.4 / 2 + 0.2 * 0.2)
    assert s.swing_time_s == 0.3
    cp = CapturePointPlacement(gain_s=0.1, stance_time_s=0.5)
    tc = math.sqrt(0.82 / 9.81)
    offset = 0.5 * tc * (1.0 - math.tanh(0.5 / (2 * tc)))
    x = cp.choose(_touchdown(0.7, 0.5)).end_ahead_of_hip_m
    assert x == pytest.approx(0.7 * tc - offset + 0.1 * 0.2)
    # Faster than desired: the foot goes further ahead, for every policy with feedback.
    for policy in (raibert, cp):
        slow = policy.choose(_touchdown(0.5, 0.5)).end_ahead_of_hip_m
        fast = policy.choose(_touchdown(0.8, 0.5)).end_ahead_of_hip_m
        assert fast > slow


def test_integral_term_accumulates_the_step_speed_error():
    policy = RaibertPlacement(gain_s=0.0, stance_time_s=0.4, integral_gain_m_per_mps=0.05)
    first = policy.choose(_touchdown(0.6, 0.5)).end_ahead_of_hip_m
    second = policy.choose(_touchdown(0.6, 0.5)).end_ahead_of_hip_m
    assert second - first == pytest.approx(0.05 * 0.1)
    policy.reset()
    assert policy.choose(_touchdown(0.6, 0.5)).end_ahead_of_hip_m == pytest.approx(first)


def test_compiled_state_machine_equals_next_leg_state():
    """leg_state_after (both robots' Numba ticks) is next_leg_state on a seeded grid of states,
    times, loads and positions around the thresholds."""
    rng = np.random.default_rng(3)
    seen = set()
    for params in (GaitParameters(), GaitParameters(toe_off_heel_force_n=100.0, behind_m=0.02)):
        for _ in range(5000):
            args = (
                int(rng.integers(0, 4)),
                rng.uniform(0.0, 0.5),
                rng.uniform(0.0, 0.6),
                rng.uniform(0.0, 150.0),
                rng.uniform(0.0, 150.0),
                rng.uniform(-0.2, 0.2),
                int(rng.integers(0, 4)),
                rng.uniform(0.2, 0.5),
            )
            expected = next_leg_state(params, *args)
            assert leg_state_after(params.thresholds, *args) == expected
            seen.add((args[0], int(expected)))
    assert len(seen) >= 9  # every transition out of every state was taken
