"""Physics of the simulator: analytic solutions, conservation, and the straightforward twin."""

import math

import numpy as np
import pytest

from biped.dynamics import DEFAULT_DT_S, GroundContact, Simulator, flat, slope, steps
from biped.robots import GRAVITY_MPS2
from biped.robots.block import BlockSpec, build_block

from .twins import PinocchioStep

G = GRAVITY_MPS2


def test_free_fall_follows_z0_minus_half_g_t2(robot):
    dt = 5e-4
    sim = Simulator(robot, dt_s=dt)
    q = robot.neutral_configuration()
    iz = 1 if robot.planar else 2
    q[iz] = 10.0
    sim.reset(q)
    zero = np.zeros(len(robot.actuated_joints))
    for _ in range(500):
        sim.step(zero)
    t = sim.t_s
    # Semi-implicit Euler gives z_n = z0 - g dt^2 n (n + 1) / 2 exactly: an O(dt) offset g t dt / 2.
    assert sim.q[iz] == pytest.approx(10.0 - G * t**2 / 2 - G * t * dt / 2, abs=1e-9)
    assert abs(sim.q[iz] - (10.0 - G * t**2 / 2)) <= G * t * dt / 2 + 1e-9
    # Nothing but the base translates: in free fall no joint feels a torque.
    np.testing.assert_allclose(sim.q[iz + 1 :] if robot.planar else sim.q[7:], 0.0, atol=1e-9)


def energy_error(robot, dt):
    """Relative energy excursion over 5 s without gravity, contact, stops or damping."""
    sim = Simulator(robot, dt_s=dt, control_period_s=dt * 10, gravity=False, soft_stops=False)
    rng = np.random.default_rng(7)
    q = robot.neutral_configuration()
    q[1 if robot.planar else 2] = 100.0  # far above the ground
    v = rng.normal(size=robot.nv) * 0.5
    sim.reset(q, v)
    e0 = sim.kinetic_energy_j()
    zero = np.zeros(len(robot.actuated_joints))
    worst = 0.0
    for _ in range(int(round(5.0 / sim.control_period_s))):
        sim.step(zero)
        worst = max(worst, abs(sim.kinetic_energy_j() - e0))
    return worst / e0


def test_energy_is_conserved_without_gravity_contact_or_damping(spring_flamingo):
    # Semi-implicit (symplectic) Euler keeps energy within an O(dt) band with no secular drift:
    # the band halves with the step, and at dt = 0.5 ms it stays below 1% over 5 s.
    coarse = energy_error(spring_flamingo, 5e-4)
    fine = energy_error(spring_flamingo, 2.5e-4)
    assert coarse < 1e-2
    assert 1.6 < coarse / fine < 2.5


def test_energy_is_conserved_3d(m2):
    assert energy_error(m2, 5e-4) < 1e-2


@pytest.mark.parametrize("planar", [True, False])
def test_block_settles_at_mg_over_nk(planar):
    spec = BlockSpec(mass_kg=12.0, planar=planar)
    block = build_block(spec)
    contact = GroundContact()
    sim = Simulator(block, contact=contact)
    sim.reset(block.neutral_configuration())
    for _ in range(2000):
        sim.step(np.zeros(0))
    n = len(block.contact_points)
    expected = spec.mass_kg * G / (n * contact.normal_stiffness_n_per_m)
    np.testing.assert_allclose(sim.point_depth_m, expected, rtol=1e-2)
    assert sim.sensors.foot_force_n[:, 2].sum() == pytest.approx(spec.mass_kg * G, rel=1e-3)


def hold_posture(robot, sim, q_ref):
    """Joint PD on the actuated joints (ankle damping kept below the 1 ms hold's limit)."""
    iq = np.array([robot.joint_q_index(j) for j in robot.actuated_joints])
    kp = np.array([300.0, 300.0, 100.0] * 2)
    kd = np.array([5.0, 5.0, 0.5] * 2)
    return kp * (q_ref[iq] - sim.sensors.q[iq]) - kd * sim.sensors.v[robot.actuated_v_index]


def test_robot_settles_at_mg_over_nk(spring_flamingo):
    # With a posture held, the four points share the weight; by linearity their mean depth is
    # m g / (4 k) however the load divides between heels and toes.
    contact = GroundContact()
    sim = Simulator(spring_flamingo, contact=contact)
    q_ref = spring_flamingo.neutral_configuration()
    sim.reset(q_ref)
    for _ in range(1500):
        sim.step(hold_posture(spring_flamingo, sim, q_ref))
    assert np.all(sim.point_in_contact == 1)
    total_force = sim.sensors.foot_force_n[:, 2].sum()
    assert total_force == pytest.approx(spring_flamingo.total_mass_kg * G, rel=1e-2)
    mean_depth = sim.point_depth_m.mean()
    expected = spring_flamingo.total_mass_kg * G / (4 * contact.normal_stiffness_n_per_m)
    assert mean_depth == pytest.approx(expected, rel=1e-2)


def slide_on_slope(angle_rad, mu, duration_s=1.0):
    """Return the block's velocity along the slope against time, after a short settling."""
    spec = BlockSpec(mass_kg=5.0, length_m=0.3, height_m=0.05)
    block = build_block(spec)
    sim = Simulator(block, terrain=slope(angle_rad), contact=GroundContact(friction_coefficient=mu))
    q = block.neutral_configuration()
    # Rest the block's bottom on the slope: rotate by -angle (positive pitch turns +x to -z).
    q[2] = -angle_rad
    q[1] = spec.height_m / 2 / math.cos(angle_rad)
    sim.reset(q)
    downhill = np.array([-math.cos(angle_rad), -math.sin(angle_rad)])
    times, speeds = [], []
    for _ in range(int(duration_s / sim.control_period_s)):
        sim.step(np.zeros(0))
        times.append(sim.t_s)
        speeds.append(sim.v[:2] @ downhill)
    return np.array(times), np.array(speeds)


def test_block_sticks_when_tan_slope_below_mu():
    t, speed = slide_on_slope(angle_rad=0.5, mu=0.7)  # tan 0.5 = 0.546 < 0.7
    assert np.abs(speed[t > 0.2]).max() < 1e-3


@pytest.mark.parametrize("angle_rad, mu", [(0.7, 0.7), (0.4, 0.2)])
def test_block_slides_with_g_sin_minus_mu_cos(angle_rad, mu):
    assert math.tan(angle_rad) > mu
    t, speed = slide_on_slope(angle_rad, mu)
    late = t > 0.3
    acceleration = np.polyfit(t[late], speed[late], 1)[0]
    expected = G * (math.sin(angle_rad) - mu * math.cos(angle_rad))
    assert acceleration == pytest.approx(expected, rel=2e-2)


def test_fast_path_equals_straightforward_pinocchio_step(robot):
    """Kernel + aba against Pinocchio frames, Jacobians and the NumPy contact twin, step by step."""
    rng = np.random.default_rng(11)
    sim = Simulator(robot, control_period_s=5e-4)
    twin = PinocchioStep(sim)
    q = robot.neutral_configuration()
    q[1 if robot.planar else 2] -= 0.002  # start in contact
    v = rng.normal(size=robot.nv) * 0.05
    sim.reset(q, v)
    nv = robot.nv
    for _ in range(400):
        tau = rng.normal(size=len(robot.actuated_joints)) * 5.0
        full = np.zeros(nv)
        full[robot.actuated_v_index] = tau
        q, v = twin.step(q, v, full)
        sim.step(tau)
        assert np.abs(sim.q - q).max() < 1e-9
        assert np.abs(sim.v - v).max() < 1e-7
    assert twin.flags.sum() > 0  # the comparison ran through contact


def test_actuator_lag_is_first_order(spring_flamingo):
    lag = 0.02
    sim = Simulator(spring_flamingo, actuator_lag_s=lag, gravity=False, soft_stops=False)
    q = spring_flamingo.neutral_configuration()
    q[1] = 100.0
    sim.reset(q)
    tau = np.full(6, 1.0)
    for _ in range(20):
        sim.step(tau)
    # After n steps of the exact discretisation the applied torque is 1 - exp(-t / T).
    expected = 1.0 - math.exp(-sim.t_s / lag)
    np.testing.assert_allclose(sim.sensors.tau_applied_nm, expected, rtol=1e-9)


def test_torque_limits_clip_the_command(spring_flamingo):
    sim = Simulator(spring_flamingo, gravity=False)
    sim.step(np.full(6, 1e4))
    np.testing.assert_allclose(sim.sensors.tau_applied_nm, spring_flamingo.torque_limit_nm)


def test_touchdown_and_liftoff_events(spring_flamingo):
    sim = Simulator(spring_flamingo, terrain=flat(0.0))
    q = spring_flamingo.neutral_configuration()
    q[1] += 0.01
    sim.reset(q)
    touchdowns = np.zeros(2, dtype=int)
    for _ in range(200):
        touchdowns += sim.step(np.zeros(6)).touchdowns
    assert np.all(touchdowns >= 1)
    assert np.all(sim.sensors.foot_contact == 1)


def test_a_limp_robot_falls_and_lies_on_its_body_points(spring_flamingo):
    """Knees and trunk have ground contact: a collapse ends lying down, reported, not diverged."""
    sim = Simulator(spring_flamingo)
    q = spring_flamingo.neutral_configuration()
    q[spring_flamingo.joint_q_index("left_knee")] = 0.3
    q[spring_flamingo.joint_q_index("right_knee")] = 0.3
    sim.reset(q)
    touched_at = None
    for _ in range(3000):
        sensors = sim.step(np.zeros(6))
        if touched_at is None and sensors.body_contact[0] > 0:
            touched_at = sim.t_s
    assert touched_at is not None and touched_at < 1.5
    assert np.all(np.isfinite(sim.q))
    # At rest on the ground, hip far below its standing 0.88 m, and nothing moves.
    assert sim.q[1] < 0.5
    assert np.abs(sim.v).max() < 0.05


def test_a_block_bounces_on_its_points_with_the_grounds_damping_ratio():
    """The damping ratio's definition (``GroundContact.damping_ratio``, against the mass each
    point carries): a block of mass m on n points, pressed down and released, rings with
    zeta = b / (2 sqrt(k m / n)); measured by the logarithmic decrement of its vertical bounce,
    which stays in contact (amplitude 0.06 mm, static depth 0.33 mm)."""
    spec = BlockSpec(mass_kg=2.0, planar=True)
    block = build_block(spec)
    n = len(block.contact_points)
    contact = GroundContact().with_damping_ratio(0.2, spec.mass_kg / n)
    assert contact.damping_ratio(spec.mass_kg / n) == pytest.approx(0.2, rel=1e-12)
    sim = Simulator(block, contact=contact, control_period_s=5e-4)
    q, v = block.neutral_configuration(), np.zeros(block.nv)
    z_rest = q[1] - spec.mass_kg * G / (n * contact.normal_stiffness_n_per_m)
    q[1], v[1] = z_rest, -0.01
    sim.reset(q, v)
    z = np.array([sim.step(np.zeros(0)).q[1] - z_rest for _ in range(800)])
    troughs = [i for i in range(1, len(z) - 1) if z[i] < z[i - 1] and z[i] <= z[i + 1]][:4]
    amplitude = np.abs(z[troughs])
    decrement = np.log(amplitude[:-1] / amplitude[1:])
    zeta = decrement / np.sqrt(4.0 * np.pi**2 + decrement**2)
    np.testing.assert_allclose(zeta, 0.2, rtol=0.02)  # the integrator's error is about 1 %
    with pytest.raises(ValueError, match="damping_ratio must be"):
        contact.with_damping_ratio(-0.1, 1.0)
    with pytest.raises(ValueError, match="mass_per_point_kg must be"):
        contact.damping_ratio(0.0)


def test_the_default_ground_about_critically_damps_a_foots_bounce(robot):
    """The foot's mass per point (``foot_mass_per_point_kg``) is the mass of the damping ratio
    for a robot: the default 150 N s/m is about critical for both feet (Spring Flamingo 1.04,
    M2 1.34); ratio 0.2, the underdamped ground of issue 13, is 28.8 N s/m on Spring Flamingo."""
    from biped.dynamics.contact import foot_mass_per_point_kg

    mass_kg = foot_mass_per_point_kg(robot)
    foot = robot.model.inertias[robot.contact_points[0].joint_id].mass
    assert mass_kg == pytest.approx(foot / (2 if robot.nq == 9 else 4), rel=1e-12)
    assert 1.0 < GroundContact().damping_ratio(mass_kg) < 1.4
    if robot.nq == 9:
        b = GroundContact().with_damping_ratio(0.2, mass_kg).normal_damping_ns_per_m
        assert b == pytest.approx(2.0 * 0.2 * np.sqrt(3.0e4 * 0.3466 / 2), rel=1e-12)


def test_a_foots_rocking_damping_is_the_explicit_dampers_number_about_its_last_joint():
    """``foot_rocking_damping``: dt b_n sum(l^2) / I about the joint that carries the points, by
    hand. M2 rolls on 4 points +-w/2 from its ankle roll axis, its foot's inertia about that axis
    I_xx + m z_c^2; Spring Flamingo pitches on its heel and toe. A foot 1.5x wider with the narrow
    foot's inertia is past the explicit damper's stability bound 2; with its own box's, not."""
    from biped.dynamics.contact import foot_rocking_damping
    from biped.experiments.protocols import sole_box_inertia_kgm2, wide_footed_m2_params
    from biped.robots import make_robot
    from biped.robots.specs import M2Spec

    s, dt, b = M2Spec(), 5e-4, GroundContact().normal_damping_ns_per_m

    def by_hand(width_m: float, inertia_xx: float) -> float:
        moment = inertia_xx + s.foot_mass_kg * s.foot_com_below_ankle_m**2
        return dt * b * 4.0 * (width_m / 2.0) ** 2 / moment

    m2 = make_robot("m2")
    assert foot_rocking_damping(m2, dt) == pytest.approx(by_hand(s.foot_width_m, 0.00036326))
    wide_m = 1.5 * s.foot_width_m
    narrow_inertia = make_robot("m2", [f"foot_width_m={wide_m}"])
    assert foot_rocking_damping(narrow_inertia, dt) == pytest.approx(by_hand(wide_m, 0.00036326))
    assert foot_rocking_damping(narrow_inertia, dt) > 2.0
    wide = make_robot("m2", list(wide_footed_m2_params()))
    box_xx = sole_box_inertia_kgm2(s, wide_m)[0]
    assert foot_rocking_damping(wide, dt) == pytest.approx(by_hand(wide_m, box_xx), rel=1e-5)
    assert foot_rocking_damping(wide, dt) < 1.5
    assert sole_box_inertia_kgm2(s, s.foot_width_m) == pytest.approx(s.foot_inertia_kgm2, rel=1e-5)
    sf = make_robot("spring-flamingo")
    assert foot_rocking_damping(sf, dt / 2.0) == pytest.approx(foot_rocking_damping(sf, dt) / 2.0)
    assert 0.9 < foot_rocking_damping(sf, dt) < 1.0  # the GroundContact docstring's 0.97


def test_a_simulator_refuses_feet_that_the_explicit_contact_damping_would_make_chatter():
    """M2's feet widened to 0.133 m with the narrow foot's inertia rock at 2.1 (the stance foot
    chattered and every rule fell within 3 s): refused, naming the number and the remedy; the
    same foot with its sole's inertia (1.37) and M2's own at a quarter of the step are accepted."""
    from biped.dynamics.contact import MAX_FOOT_ROCKING_DAMPING, foot_rocking_damping
    from biped.experiments.protocols import wide_footed_m2_params
    from biped.robots import make_robot

    narrow_inertia = make_robot("m2", ["foot_width_m=0.1333"])
    assert foot_rocking_damping(narrow_inertia, DEFAULT_DT_S) > MAX_FOOT_ROCKING_DAMPING
    with pytest.raises(ValueError, match=r"rock on the ground at .* = 2\.1.*foot_inertia_kgm2"):
        Simulator(narrow_inertia)
    Simulator(narrow_inertia, dt_s=DEFAULT_DT_S / 4)  # 0.53: accepted
    Simulator(make_robot("m2", list(wide_footed_m2_params())))
    soft = GroundContact(normal_damping_ns_per_m=50.0)
    Simulator(narrow_inertia, contact=soft)  # 0.70


def test_a_block_that_hits_a_risers_face_bounces_off_it_horizontally_keeping_its_energy():
    """Issue 12: a corner pushed past a riser's 2 mm run was taken as 2.5 cm under the upper
    tread and kicked up (750 N here). Now a planar block gliding at 0.5 m/s (no gravity,
    frictionless, undamped ground) into the face of a 5 cm step, its corners halfway up, goes
    8 mm into the face, is pushed back along the face's normal (-x, 0.04 up for the 2 mm over
    5 cm slant) and leaves with the kinetic energy it came with."""
    spec = BlockSpec(mass_kg=10.0, length_m=0.4, height_m=0.1, planar=True)
    block = build_block(spec)
    contact = GroundContact(
        normal_damping_ns_per_m=0.0, tangential_damping_ns_per_m=0.0, friction_coefficient=0.0
    )
    sim = Simulator(
        block, terrain=steps(0.05, 0.3, 3, start_m=1.0), contact=contact,
        control_period_s=5e-4, gravity=False,
    )  # fmt: skip
    q = np.array([0.79, 0.075, 0.0])  # the front corner at (0.99, 0.025), 1 cm before the face
    sim.reset(q, np.array([0.5, 0.0, 0.0]))
    e0 = sim.kinetic_energy_j()
    forces, corner_x = [], []
    for _ in range(400):  # until the corner has left the face
        sensors = sim.step(np.zeros(0))
        forces.append(sensors.point_force_n[0].copy())
        corner_x.append(sim.q[0] + 0.2 * math.cos(sim.q[2]) - 0.05 * math.sin(sim.q[2]))
        if len(forces) > 1 and np.any(forces[-2] != 0.0) and np.all(forces[-1] == 0.0):
            break
    forces = np.array(forces)
    face_x = 1.0 + 0.002 * 0.5  # the face halfway up
    assert np.all(forces[-1] == 0.0) and sim.v[0] < -0.3  # it left, backwards
    assert max(corner_x) - face_x > 0.006  # from well past the riser's 2 mm run
    assert np.abs(forces[:, 0]).max() > 150.0  # pushed back ...
    assert np.all(forces[:, 0] <= 0.0)
    assert np.abs(forces[:, 2]).max() < 0.05 * np.abs(forces[:, 0]).max()  # ... not up
    assert sim.kinetic_energy_j() == pytest.approx(e0, rel=1e-2)


def _land_by_an_edge(v, offset_m: float, pitch_rad: float, dt_s: float):
    """A planar 10 kg block (0.4 x 0.1 m, corner contact points) on a frictionless, undamped
    ground, without gravity, its rear corner 0.5 mm over the upper tread of a 5 cm step,
    ``offset_m`` onto it from its convex edge, moving at ``v`` (vx, vz, pitch rate); 0.6 s.
    Returns the kinetic energy at the start, the most at any instant without contact force,
    and at the end (J), and the end velocity."""
    block = build_block(BlockSpec(mass_kg=10.0, length_m=0.4, height_m=0.1, planar=True))
    contact = GroundContact(
        normal_damping_ns_per_m=0.0, tangential_damping_ns_per_m=0.0, friction_coefficient=0.0
    )
    sim = Simulator(
        block, terrain=steps(0.05, 0.3, 1, start_m=1.0), contact=contact, dt_s=dt_s,
        control_period_s=5e-4, gravity=False,
    )  # fmt: skip
    c, s = math.cos(pitch_rad), math.sin(pitch_rad)
    rear_x, rear_z = -0.2 * c + 0.05 * s, -0.2 * s - 0.05 * c  # the rear corner, from the centre
    edge_x = 1.002  # the top of the riser (1 m, 2 mm run)
    q = np.array([edge_x + offset_m - rear_x, 0.0505 + abs(0.4 * s) - rear_z, pitch_rad])
    sim.reset(q, np.asarray(v, dtype=float))
    start = most = sim.kinetic_energy_j()
    for _ in range(int(round(0.6 / dt_s))):
        if not sim.step(np.zeros(0)).point_force_n.any():
            most = max(most, sim.kinetic_energy_j())
    return start, most, sim.kinetic_energy_j(), sim.v.copy()


def test_a_block_landing_by_a_convex_edge_never_gains_energy():
    """Since s27 the contact force depends on the contact's history (a point in the ground keeps
    the surface it touched down on near a riser), so at a convex edge it is not the gradient of
    one potential. It is passive: where a point slides off its tread's end while in the ground,
    its depth drops from the distance to the tread's line to the distance to the nearer face or
    edge, and the spring's k d^2 / 2 is lost; the depth never jumps up, so no energy is made.

    A corner dropped straight down 1 mm onto the tread from the edge (6 mm deep at the bottom)
    is held up by the tread (the nearest surface would be the face and push it sideways) and
    leaves straight up with its energy. Sixteen drawn landings around the edge (-4..8 mm from
    it, pitched, turning, sliding either way) never leave contact with more energy than they
    came with beyond the first-order integrator's error, which shrinks with dt (measured 3.7e-4
    at 0.5 ms, 2.3e-5 at 0.125 ms); those that lose energy (up to 8 % here) lose the same at a
    quarter of the step: the contact's property, not the integrator's. (On the nearest surface
    alone, s26's contact, every one of them keeps its energy, but the dropped corner leaves
    sideways at 0.39 m/s: checked by hand with the anchor ignored.)"""
    start, most, end, v = _land_by_an_edge([0.0, -0.5, 0.0], 0.001, 0.0, DEFAULT_DT_S)
    assert v[1] > 0.0 and abs(v[0]) < 1e-9 and abs(v[2]) < 1e-9  # straight back up
    assert end == pytest.approx(start, rel=5e-4)  # measured 1.5e-4: the integrator's

    rng = np.random.default_rng(0)
    gain = {DEFAULT_DT_S: 0.0, DEFAULT_DT_S / 4: 0.0}
    lost = []
    for _ in range(16):
        v = [rng.uniform(-0.4, 0.4), rng.uniform(-0.8, -0.2), rng.uniform(-1.0, 1.0)]
        offset_m, pitch_rad = rng.uniform(-0.004, 0.008), rng.uniform(-0.05, 0.05)
        ends = {}
        for dt_s in gain:
            start, most, ends[dt_s], _ = _land_by_an_edge(v, offset_m, pitch_rad, dt_s)
            gain[dt_s] = max(gain[dt_s], most / start - 1.0)
            ends[dt_s] /= start
        if ends[DEFAULT_DT_S] < 0.99:
            lost.append(ends[DEFAULT_DT_S])
            assert ends[DEFAULT_DT_S / 4] == pytest.approx(ends[DEFAULT_DT_S], abs=0.01)
    assert gain[DEFAULT_DT_S] < 1e-3
    assert gain[DEFAULT_DT_S / 4] < 0.25 * gain[DEFAULT_DT_S]
    assert lost  # some landings slid off the edge in the ground
