"""Bad input gets a clear error; a diverging simulation raises and never returns NaN."""

import numpy as np
import pytest

from biped.dynamics import GroundContact, SimulationDiverged, Simulator


def test_control_period_must_be_whole_steps(spring_flamingo):
    with pytest.raises(ValueError, match="whole number"):
        Simulator(spring_flamingo, dt_s=3e-4, control_period_s=1e-3)


@pytest.mark.parametrize("dt", [0.0, -1e-3, float("nan")])
def test_bad_dt(spring_flamingo, dt):
    with pytest.raises(ValueError, match="dt_s"):
        Simulator(spring_flamingo, dt_s=dt)


def test_bad_lag(spring_flamingo):
    with pytest.raises(ValueError, match="actuator_lag_s"):
        Simulator(spring_flamingo, actuator_lag_s=-0.1)


def test_nan_state_is_refused(spring_flamingo):
    sim = Simulator(spring_flamingo)
    q = spring_flamingo.neutral_configuration()
    q[3] = np.nan
    with pytest.raises(ValueError, match="finite"):
        sim.reset(q)


def test_wrong_shapes_are_refused(spring_flamingo, m2):
    sim = Simulator(spring_flamingo)
    with pytest.raises(ValueError, match="shape"):
        sim.reset(np.zeros(5))
    with pytest.raises(ValueError, match="tau_nm must have shape"):
        sim.step(np.zeros(3))
    sim3 = Simulator(m2)
    q = m2.neutral_configuration()
    q[3:7] = [0.0, 0.0, 0.0, 2.0]
    with pytest.raises(ValueError, match="quaternion"):
        sim3.reset(q)


def test_nan_torque_is_refused(spring_flamingo):
    sim = Simulator(spring_flamingo)
    with pytest.raises(ValueError, match="finite"):
        sim.step(np.full(6, np.nan))


def test_start_inside_the_ground_is_refused(spring_flamingo):
    sim = Simulator(spring_flamingo)
    q = spring_flamingo.neutral_configuration()
    q[1] -= 0.2
    with pytest.raises(ValueError, match="max_penetration_m"):
        sim.reset(q)


def test_divergence_raises_with_time_and_state(spring_flamingo):
    sim = Simulator(spring_flamingo)
    v = np.zeros(spring_flamingo.nv)
    v[1] = -200.0  # slams into the ground: an absurd penetration within a step or two
    sim.reset(spring_flamingo.neutral_configuration(), v)
    with pytest.raises(SimulationDiverged) as info:
        for _ in range(10):
            sim.step(np.zeros(6))
    assert info.value.t_s > 0.0
    assert info.value.q.shape == (spring_flamingo.nq,)
    assert "penetrat" in str(info.value)


def test_never_returns_nan(spring_flamingo):
    """A violent random torque sequence either stays finite or raises, never yields NaN."""
    rng = np.random.default_rng(5)
    sim = Simulator(spring_flamingo)
    try:
        for _ in range(2000):
            sensors = sim.step(rng.normal(size=6) * 100.0)
            assert np.all(np.isfinite(sensors.q)) and np.all(np.isfinite(sensors.v))
    except SimulationDiverged as err:
        assert np.all(np.isfinite(err.q)) or "finite" in err.reason


def test_a_slam_into_the_ground_is_penetration_and_an_unstable_robot_a_blow_up(spring_flamingo):
    """The reason fits: a fast impact at sane speeds is penetration; a robot too light for the
    time step blows up (speeds past 1000 m/s or rad/s within ms), which is not the ground's
    fault."""
    from biped.robots import make_robot

    sim = Simulator(spring_flamingo)
    v = np.zeros(spring_flamingo.nv)
    v[1] = -200.0
    sim.reset(spring_flamingo.neutral_configuration(), v)
    with pytest.raises(SimulationDiverged) as slam:
        for _ in range(10):
            sim.step(np.zeros(6))
    assert slam.value.kind == "penetration" and slam.value.reason.startswith("penetration")
    light = make_robot("spring-flamingo", ["foot_mass_kg=0.001", "foot_inertia_kgm2=1e-7"])
    with pytest.raises(ValueError, match="rock on the ground"):
        Simulator(light)  # its feet on the default ground: refused before a step
    sim = Simulator(light, contact=GroundContact(normal_damping_ns_per_m=0.0))  # no ground damper
    with pytest.raises(SimulationDiverged) as blow_up:
        for _ in range(100):
            sim.step(np.zeros(6))
    assert blow_up.value.kind == "blow-up" and "blew up" in blow_up.value.reason
    assert blow_up.value.t_s < 0.05
    assert "penetration:" not in str(blow_up.value)
    assert "above z = 0" in blow_up.value.reason  # it blew up in the air, not in the ground


@pytest.mark.parametrize("n_steps", [0, -1, 2.5, True, 10**7])
def test_a_step_count_that_is_not_a_whole_positive_number_is_refused(spring_flamingo, n_steps):
    sim = Simulator(spring_flamingo)
    with pytest.raises(ValueError, match="n_steps"):
        sim.step(np.zeros(6), n_steps)
    assert sim.t_s == 0.0  # nothing was simulated
    sim.step(np.zeros(6), 3)
    assert sim.t_s == pytest.approx(3 * sim.dt_s)


def test_absurd_time_steps_are_refused(spring_flamingo):
    with pytest.raises(ValueError, match="physics steps per control period"):
        Simulator(spring_flamingo, dt_s=1e-300)
    with pytest.raises(ValueError, match="control_period_s"):
        Simulator(spring_flamingo, control_period_s="1e-3")
