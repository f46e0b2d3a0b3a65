"""The batch simulator: each robot of a batch is the single simulator's robot.

Accelerations against ``pin.aba``; trajectories against the single :class:`Simulator` through
walking contact; a robot's trajectory bit for bit whatever N, its slot and the other robots;
resets of one slot that leave the others alone; bad input and divergence named by field and slot.
"""

import numpy as np
import pinocchio as pin
import pytest

from biped.control.presets import make_controller, make_controller_3d
from biped.dynamics import SimulationDiverged, Simulator, flat, random_slopes
from biped.dynamics.batch_kernel import MAX_SCHEDULED
from biped.dynamics.batch_simulator import ABA_ENGINES, BatchSimulationDiverged, BatchSimulator
from biped.tasks.walking import start_state
from biped.tasks.walking3d import start_state_3d


def _in_the_air(robot, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A seeded state 1 m above the ground, the joints near neutral inside their soft stops."""
    q = robot.neutral_configuration()
    iq = [robot.joint_q_index(j) for j in robot.actuated_joints]
    q[iq] += rng.uniform(-0.3, 0.3, size=len(iq))
    q[[robot.joint_q_index(j) for j in robot.actuated_joints if j.endswith("knee")]] = 0.5
    if robot.planar:
        q[1] += 1.0
        q[2] = rng.uniform(-0.3, 0.3)
    else:
        q[2] += 1.0
        axis = rng.normal(size=3)
        turn = pin.AngleAxis(rng.uniform(0.0, 0.4), axis / np.linalg.norm(axis))
        q[3:7] = pin.Quaternion(turn).coeffs()
    return q, rng.normal(size=robot.nv)


@pytest.mark.parametrize("engine", ABA_ENGINES)
def test_accelerations_equal_pin_aba(robot, engine):
    """One physics step per period from seeded states in the air: the accelerations it
    integrated are pin.aba's of tau = S^T u (the single simulator's), to 1e-10 relative
    (torques near the limits on a light foot reach 1e4 rad/s^2, where round-off is 1e-12);
    through abaInParallel, bit for bit those of pin.aba in Pinocchio's WORLD convention."""
    rng = np.random.default_rng(3)
    n = 6
    batch = BatchSimulator(robot, n, dt_s=5e-4, control_period_s=5e-4, aba=engine)
    states = [_in_the_air(robot, rng) for _ in range(n)]
    for slot, (q, v) in enumerate(states):
        batch.reset(slot, q, v)
    u = rng.uniform(-0.8, 0.8, size=(n, len(robot.actuated_joints))) * robot.torque_limit_nm
    batch.step(u)
    data = robot.model.createData()
    for slot, (q, v) in enumerate(states):
        tau = np.zeros(robot.nv)
        tau[list(robot.actuated_v_index)] = u[slot]
        got = batch.accelerations[slot]
        if engine == "pinocchio":
            world = pin.aba(robot.model, data, q, v, tau, pin.Convention.WORLD)
            assert np.array_equal(got, world)
        expected = pin.aba(robot.model, data, q, v, tau)
        assert np.all(np.abs(got - expected) <= 1e-10 * np.maximum(1.0, np.abs(expected)))
        assert np.max(np.abs(expected)) > 1.0  # not trivially zero


def _controller(robot, speed_mps: float):
    if robot.planar:
        return make_controller(robot, "raibert", speed_mps)
    return make_controller_3d(robot, "capture-point", speed_mps)


def _start(robot, speed_mps: float):
    return start_state(robot, speed_mps) if robot.planar else start_state_3d(robot, speed_mps)


def _walk_batch(
    robot, batch: BatchSimulator, slots, speeds, ticks: int, reset_at=None, pushes=None
):
    """Walk a controller per slot in ``slots`` (the others hold zero torque); the q of each
    walked slot after every tick. ``reset_at``: (tick, slot, speed) to restart one slot;
    ``pushes``: per slot, (start_s, impulse_ns) pushes on the trunk scheduled at the start."""
    controllers = {}
    for slot, speed in zip(slots, speeds, strict=True):
        batch.reset(slot, *_start(robot, speed))
        for start_s, impulse in (pushes or {}).get(slot, ()):
            batch.apply_push(slot, "body", impulse, start_s)
        controllers[slot] = _controller(robot, speed)
        controllers[slot].reset(0.0)
    tau = np.zeros((batch.n_robots, len(robot.actuated_joints)))
    trace = np.zeros((ticks, len(slots), robot.nq))
    for tick in range(ticks):
        if reset_at is not None and tick == reset_at[0]:
            _, slot, speed = reset_at
            batch.reset(slot, *_start(robot, speed))
            controllers[slot] = _controller(robot, speed)
            controllers[slot].reset(0.0)
        for slot, controller in controllers.items():
            s = batch.sensors(slot)
            tau[slot] = controller.control(batch.t_s(slot), s.q, s.v, s.point_force_n)
        batch.step(tau)
        for i, slot in enumerate(slots):
            trace[tick, i] = batch.sensors(slot).q
    return trace


def _walk_single(robot, speed_mps: float, ticks: int, pushes=()) -> np.ndarray:
    sim = Simulator(robot)
    sensors = sim.reset(*_start(robot, speed_mps))
    for start_s, impulse in pushes:
        sim.apply_push("body", impulse, start_s)
    controller = _controller(robot, speed_mps)
    controller.reset(0.0)
    trace = np.zeros((ticks, robot.nq))
    for tick in range(ticks):
        tau = controller.control(sim.t_s, sensors.q, sensors.v, sensors.point_force_n)
        sensors = sim.step(tau)
        trace[tick] = sensors.q
    return trace


@pytest.mark.parametrize("engine", ABA_ENGINES)
def test_each_robot_of_a_batch_walks_as_the_single_simulator_walks(robot, engine):
    """2 s of walking (touchdowns, lift-offs, slip) for three robots at three speeds: each
    within 1e-6 of the same walk alone on the single simulator, with either ABA."""
    speeds = (0.3, 0.4, 0.5)
    ticks = 2000
    batch = BatchSimulator(robot, 3, aba=engine)
    trace = _walk_batch(robot, batch, (0, 1, 2), speeds, ticks)
    for i, speed in enumerate(speeds):
        alone = _walk_single(robot, speed, ticks)
        assert np.max(np.abs(trace[:, i] - alone)) < 1e-6
        assert alone[-1, 0] - alone[0, 0] > 0.3  # it walked forward


@pytest.mark.parametrize("n, engine", [(1, "numba"), (8, "numba"), (32, "numba"), (8, "pinocchio")])
def test_a_robots_trajectory_is_bit_identical_whatever_n_and_the_others(
    spring_flamingo, n, engine
):
    """Slot n - 1 walks the same walk to the last bit in a batch of 1, 8 or 32 whose other
    robots walk at other speeds on other ground (at N = 1 there are none)."""
    ticks = 300
    alone = BatchSimulator(spring_flamingo, 1, aba=engine)
    reference = _walk_batch(spring_flamingo, alone, (0,), (0.4,), ticks)
    rng = np.random.default_rng(n)
    terrains = [random_slopes(rng, 0.1) for _ in range(n - 1)] + [flat()]
    batch = BatchSimulator(spring_flamingo, n, terrain=terrains, aba=engine)
    slots = tuple(range(n))
    speeds = tuple(rng.uniform(0.2, 0.6, size=n - 1)) + (0.4,)
    trace = _walk_batch(spring_flamingo, batch, slots, speeds, ticks)
    assert np.array_equal(trace[:, -1], reference[:, 0])


@pytest.mark.parametrize("engine", ABA_ENGINES)
def test_two_threads_give_the_same_bits_as_one(spring_flamingo, engine):
    """Five robots on their own ground, shared among two threads: every trajectory bit for bit
    that of one thread."""
    ticks = 200
    rng = np.random.default_rng(4)
    terrains = [random_slopes(rng, 0.1) for _ in range(5)]
    speeds = (0.2, 0.3, 0.4, 0.5, 0.6)
    traces = [
        _walk_batch(
            spring_flamingo,
            BatchSimulator(spring_flamingo, 5, terrain=terrains, aba=engine, threads=threads),
            tuple(range(5)),
            speeds,
            ticks,
        )
        for threads in (1, 2)
    ]
    assert np.array_equal(traces[0], traces[1])


def test_a_reset_mid_batch_leaves_the_others_alone(robot):
    """Slot 1 restarts at tick 150 at another speed; slots 0 and 2 go on bit for bit as in a
    batch without the reset."""
    ticks = 300
    plain = _walk_batch(robot, BatchSimulator(robot, 3), (0, 1, 2), (0.3, 0.4, 0.5), ticks)
    reset = _walk_batch(
        robot, BatchSimulator(robot, 3), (0, 1, 2), (0.3, 0.4, 0.5), ticks, reset_at=(150, 1, 0.2)
    )
    assert np.array_equal(plain[:, [0, 2]], reset[:, [0, 2]])
    assert not np.array_equal(plain[150:, 1], reset[150:, 1])


def test_a_robot_reset_onto_new_ground_walks_as_a_simulator_built_on_it(spring_flamingo):
    """A slot reset onto a terrain with more knots than any row had (the parameters widen)
    runs bit for bit as a fresh batch built on that terrain."""
    ground = random_slopes(np.random.default_rng(1), 0.1)
    fresh = BatchSimulator(spring_flamingo, 2, terrain=ground)
    moved = BatchSimulator(spring_flamingo, 2)
    moved.reset(1, *start_state(spring_flamingo), terrain=ground)
    assert moved.terrain(1) is ground and moved.terrain(0) is not ground
    a = _walk_batch(spring_flamingo, fresh, (1,), (0.4,), 200)
    b = _walk_batch(spring_flamingo, moved, (1,), (0.4,), 200)
    assert np.array_equal(a, b)


@pytest.mark.parametrize("engine", ABA_ENGINES)
def test_pushed_robots_walk_as_pushed_on_the_single_simulator(robot, engine):
    """Three robots, pushed differently (none; a push now, at t = 0, and a lateral or downward
    one later; two overlapping pushes): each within 1e-6 of the same pushes on the single
    simulator over 1.5 s, and an unpushed robot bit for bit as in a batch without pushes."""
    side = 0.0 if robot.planar else 3.0
    pushes = {
        1: [(0.0, (4.0, 0.0, 0.0)), (0.6, (0.0, side, -3.0))],
        2: [(0.4, (-3.0, 0.0, 0.0)), (0.45, (2.0, side, 0.0))],
    }
    ticks = 1500
    speeds = (0.3, 0.4, 0.5)
    pushed = BatchSimulator(robot, 3, aba=engine)
    trace = _walk_batch(robot, pushed, (0, 1, 2), speeds, ticks, pushes=pushes)
    plain = _walk_batch(robot, BatchSimulator(robot, 3, aba=engine), (0, 1, 2), speeds, ticks)
    assert np.array_equal(trace[:, 0], plain[:, 0])
    for slot in (1, 2):
        alone = _walk_single(robot, speeds[slot], ticks, pushes[slot])
        assert np.max(np.abs(trace[:, slot] - alone)) < 1e-6
        assert np.max(np.abs(trace[:, slot] - plain[:, slot])) > 1e-3  # the pushes acted


def test_bad_pushes_are_refused_naming_the_field(spring_flamingo):
    batch = BatchSimulator(spring_flamingo, 2)
    with pytest.raises(ValueError, match="force_n"):
        batch.add_external_force(0, "body", (1.0, 2.0, 0.0), 0.0, 0.01)
    with pytest.raises(ValueError, match="body"):
        batch.apply_push(0, "tail", (1.0, 0.0, 0.0), 0.0)
    with pytest.raises(ValueError, match="slot"):
        batch.apply_push(2, "body", (1.0, 0.0, 0.0), 0.0)
    batch.step(np.zeros((2, 6)))
    with pytest.raises(ValueError, match="before now"):
        batch.apply_push(0, "body", (1.0, 0.0, 0.0), 0.0)
    for _ in range(4):
        batch.apply_push(1, "body", (1.0, 0.0, 0.0), 0.01, 0.01)
    with pytest.raises(ValueError, match="at most 4"):
        batch.apply_push(1, "body", (1.0, 0.0, 0.0), 0.01, 0.01)
    assert len(batch.external_forces(1)) == 4 and batch.external_forces(0) == ()
    batch.reset(1, *start_state(spring_flamingo))
    assert batch.external_forces(1) == ()


def test_a_slot_holds_every_push_of_a_long_pushed_episode(spring_flamingo):
    """A task schedules an episode's pushes at its start: 100 pushes 1 s apart (a 100 s episode
    pushed forward and sideways every 2 s) are all held, in time order; one more than
    MAX_SCHEDULED is refused by name."""
    batch = BatchSimulator(spring_flamingo, 2)
    for k in range(100):
        batch.apply_push(1, "body", (1.0, 0.0, 0.0), 1.0 + k)
    held = batch.external_forces(1)
    assert len(held) == 100
    assert [f.start_step for f in held] == sorted(f.start_step for f in held)
    for k in range(100, MAX_SCHEDULED):
        batch.apply_push(1, "body", (1.0, 0.0, 0.0), 1.0 + k)
    with pytest.raises(ValueError, match=f"at most {MAX_SCHEDULED}"):
        batch.apply_push(1, "body", (1.0, 0.0, 0.0), 1.0 + MAX_SCHEDULED)
    assert batch.external_forces(0) == ()


def test_sensors_of_a_slot_are_the_rows_of_the_batch_sensors(m2):
    batch = BatchSimulator(m2, 3)
    for slot, speed in enumerate((0.2, 0.3, 0.4)):
        batch.reset(slot, *start_state_3d(m2, speed))
    out = batch.step(np.zeros((3, len(m2.actuated_joints))))
    assert out is batch.batch_sensors
    for slot in range(3):
        s = batch.sensors(slot)
        for name in s.__dataclass_fields__:
            assert np.array_equal(getattr(out, name)[slot], getattr(s, name)), name
    assert out.point_force_n.shape == (3, len(m2.contact_points), 3)
    assert np.all(out.foot_contact == 1) and np.all(out.point_force_n[:, :, 2] > 0.0)
    assert np.allclose(batch.times_s, 1e-3)
    with pytest.raises(ValueError, match="read-only"):
        out.q[0, 0] = 1.0


def test_a_frozen_robot_stays_put_and_ignores_its_command(spring_flamingo):
    batch = BatchSimulator(spring_flamingo, 2)
    for slot in range(2):
        batch.reset(slot, *start_state(spring_flamingo))
    batch.freeze(0)
    q0 = batch.q[0]
    tau = np.zeros((2, 6))
    tau[0] = np.nan
    for _ in range(20):
        batch.step(tau)
    assert np.array_equal(batch.q[0], q0) and batch.t_s(0) == 0.0 and batch.t_s(1) == 0.02
    assert list(batch.active) == [False, True]
    batch.reset(0, *start_state(spring_flamingo))
    assert list(batch.active) == [True, True]


def test_divergence_names_the_slot_and_the_others_finish_the_period(spring_flamingo):
    """Slot 1 slams into the ground: the error names slot 1, slot 0 and 2 advanced the whole
    period, slot 1 is frozen, the next step does not raise again, a reset brings it back."""
    batch = BatchSimulator(spring_flamingo, 3)
    q, v = start_state(spring_flamingo)
    for slot in range(3):
        batch.reset(slot, q, v)
    slam = v.copy()
    slam[1] = -200.0
    batch.reset(1, q, slam)
    tau = np.zeros((3, 6))
    with pytest.raises(BatchSimulationDiverged) as info:
        for _ in range(10):
            batch.step(tau)
    err = info.value
    assert isinstance(err, SimulationDiverged)
    assert err.slot == 1 and err.slots == (1,) and "slot 1" in str(err)
    assert err.kind == "penetration" and np.all(np.isfinite(err.q))
    assert batch.t_s(0) == batch.t_s(2) > err.t_s - 1e-3
    assert list(batch.active) == [True, False, True]
    batch.step(tau)  # the others go on; the frozen one is not reported twice
    assert np.all(np.isfinite(batch.q))
    batch.reset(1, q, v)
    batch.step(tau)
    assert batch.t_s(1) == 1e-3


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"n_robots": 0}, "n_robots"),
        ({"n_robots": 2.0}, "n_robots"),
        ({"n_robots": True}, "n_robots"),
        ({"n_robots": 2, "threads": 0}, "threads"),
        ({"n_robots": 2, "threads": 10**6}, "threads"),
        ({"n_robots": 2, "aba": "featherstone"}, "aba"),
        ({"n_robots": 2, "terrain": [flat()]}, "terrain"),
        ({"n_robots": 2, "dt_s": -1.0}, "dt_s"),
    ],
)
def test_bad_construction_is_refused_naming_the_field(spring_flamingo, kwargs, field):
    with pytest.raises(ValueError, match=field):
        BatchSimulator(spring_flamingo, **kwargs)


def test_bad_commands_and_resets_are_refused_naming_the_field(spring_flamingo, m2):
    batch = BatchSimulator(spring_flamingo, 2)
    with pytest.raises(ValueError, match="tau_nm must have shape"):
        batch.step(np.zeros(6))
    with pytest.raises(ValueError, match="tau_nm must have shape"):
        batch.step(np.zeros((3, 6)))
    bad = np.zeros((2, 6))
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match="tau_nm must be finite.*row 1"):
        batch.step(bad)
    q, v = start_state(spring_flamingo)
    with pytest.raises(ValueError, match="slot"):
        batch.reset(2, q, v)
    with pytest.raises(ValueError, match="slot"):
        batch.sensors(-1)
    with pytest.raises(ValueError, match="shape"):
        batch.reset(0, q[:5], v)
    nan_q = q.copy()
    nan_q[3] = np.nan
    with pytest.raises(ValueError, match="finite"):
        batch.reset(0, nan_q, v)
    with pytest.raises(ValueError, match="terrain"):
        batch.reset(0, q, v, terrain="flat")
    with pytest.raises(ValueError, match="tau_applied_nm"):
        batch.reset(0, q, v, tau_applied_nm=np.zeros(5))
    deep = q.copy()
    deep[1] -= 1.0
    with pytest.raises(ValueError, match="max_penetration_m"):
        batch.reset(0, deep, v)
    batch3 = BatchSimulator(m2, 1)
    q3 = m2.neutral_configuration()
    q3[3:7] = (0.0, 0.0, 0.0, 2.0)
    with pytest.raises(ValueError, match="quaternion"):
        batch3.reset(0, q3)


def test_the_compiled_kernel_is_in_the_cache_once_a_batch_has_stepped(spring_flamingo):
    from biped.dynamics.batch_kernel import batch_kernels_compiled

    BatchSimulator(spring_flamingo, 1).step(np.zeros((1, 6)))
    assert batch_kernels_compiled()


def _paused_state(batch: BatchSimulator, slot: int) -> list[np.ndarray]:
    s = batch.sensors(slot)
    return [
        np.array(a, copy=True)
        for a in (s.q, s.v, s.tau_applied_nm, s.point_force_n, s.foot_contact, s.touchdowns,
                  batch.anchors_m[slot], batch.point_in_contact[slot], [batch.t_s(slot)])
    ]  # fmt: skip


@pytest.mark.parametrize("engine", ABA_ENGINES)
def test_a_paused_robot_is_untouched_and_resumes_as_if_never_stopped(spring_flamingo, engine):
    """Slot 0 pauses for 80 ticks mid-walk, a push scheduled in its own time, while slot 1
    walks on: its state stays bit for bit as it was, and once resumed both robots walk the
    walks of a batch that never paused, to the last bit."""
    robot, ticks, pause_at, paused_ticks = spring_flamingo, 300, 120, 80
    push = {0: ((0.2, (4.0, 0.0, 0.0)),)}
    plain = _walk_batch(robot, BatchSimulator(robot, 2, aba=engine), (0, 1), (0.3, 0.5), ticks,
                        pushes=push)  # fmt: skip
    batch = BatchSimulator(robot, 2, aba=engine)
    controllers = {}
    for slot, speed in ((0, 0.3), (1, 0.5)):
        batch.reset(slot, *_start(robot, speed))
        controllers[slot] = _controller(robot, speed)
        controllers[slot].reset(0.0)
    batch.apply_push(0, "body", push[0][0][1], push[0][0][0])
    tau = np.zeros((2, len(robot.actuated_joints)))
    trace = {0: [], 1: []}
    tick = 0
    while len(trace[0]) < ticks:
        paused = pause_at <= tick < pause_at + paused_ticks
        if tick == pause_at:
            batch.pause(0)
            held = _paused_state(batch, 0)
        if tick == pause_at + paused_ticks:
            now = _paused_state(batch, 0)
            assert all(np.array_equal(a, b) for a, b in zip(held, now, strict=True))
            batch.resume(0)
        walking = (1,) if paused else (0, 1)
        for slot in walking:
            s = batch.sensors(slot)
            tau[slot] = controllers[slot].control(batch.t_s(slot), s.q, s.v, s.point_force_n)
        tau[0] = np.nan if paused else tau[0]  # a paused robot's command is not read
        batch.step(tau)
        for slot in walking:
            if len(trace[slot]) < ticks:
                trace[slot].append(batch.sensors(slot).q.copy())
        tick += 1
    assert list(batch.active) == [True, True]
    assert np.array_equal(np.array(trace[0]), plain[:, 0])
    assert np.array_equal(np.array(trace[1]), plain[:, 1])
    assert plain[-1, 0, 0] - plain[0, 0, 0] > 0.1  # it walked, through its push


def test_a_diverged_robot_cannot_be_resumed(spring_flamingo):
    """Only a reset brings back a robot that diverged; a paused healthy one resumes."""
    batch = BatchSimulator(spring_flamingo, 1)
    q, v = start_state(spring_flamingo)
    slam = v.copy()
    slam[1] = -200.0
    batch.reset(0, q, slam)
    with pytest.raises(BatchSimulationDiverged):
        for _ in range(10):
            batch.step(np.zeros((1, 6)))
    with pytest.raises(ValueError, match="only reset"):
        batch.resume(0)
    batch.reset(0, q, v)
    batch.pause(0)
    assert list(batch.active) == [False]
    batch.resume(0)
    assert list(batch.active) == [True]
