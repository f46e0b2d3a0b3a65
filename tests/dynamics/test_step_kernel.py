"""The kernels the simulator calls through an address table do what the plain kernels do."""

import numpy as np
import pytest

from biped.dynamics import SimulationDiverged, Simulator, flat
from biped.dynamics.step_kernel import (
    ACTUATE,
    EXTERNAL,
    INTEGRATE,
    PASSIVE,
    actuate_kernel,
    actuate_kernel_at,
    address_table,
    direct_kernels,
    physics_kernel,
    physics_kernel_at,
)


def _arrays(sim: Simulator):
    return sim._x, sim._flags, sim._fp, sim._ip, sim._ddq


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_kernels_through_the_table_equal_the_plain_kernels_bit_for_bit(robot, seed):
    """Every mode, from seeded states in contact: same status, same state to the last bit, through
    the dispatcher or the compiled function directly."""
    rng = np.random.default_rng(seed)
    sim = Simulator(robot)
    q = robot.neutral_configuration()
    q[1 if robot.planar else 2] -= 0.003  # the feet in the ground: contact forces act
    sim.reset(q, rng.normal(size=robot.nv) * 0.1)
    sim.add_external_force("body", (5.0, 0.0, -3.0), 0.0, 0.01)
    x, flags, fp, ip, ddq = _arrays(sim)
    ddq[:] = rng.normal(size=robot.nv)  # as if aba had run
    start_x, start_flags = x.copy(), flags.copy()
    command = rng.normal(size=len(robot.actuated_joints)) * 20.0
    for mode in (PASSIVE, INTEGRATE | PASSIVE, INTEGRATE | PASSIVE | ACTUATE | EXTERNAL):
        x[:], flags[:] = start_x, start_flags
        status = physics_kernel(mode, x, flags, fp, ip, ddq)
        expected_x, expected_flags = x.copy(), flags.copy()
        for kernel in (physics_kernel_at, direct_kernels()[0]):
            x[:], flags[:] = start_x, start_flags
            assert kernel(mode, sim._table) == status
            assert np.array_equal(x, expected_x) and np.array_equal(flags, expected_flags)
    x[:], flags[:] = start_x, start_flags
    status = actuate_kernel(command, x, flags, fp, ip)
    expected_x, expected_flags = x.copy(), flags.copy()
    strided = np.repeat(command, 2)[::2]  # the direct call reads any strides
    for kernel, given in ((actuate_kernel_at, command), (direct_kernels()[1], strided)):
        x[:], flags[:] = start_x, start_flags
        assert kernel(given, sim._table) == status
        assert np.array_equal(x, expected_x) and np.array_equal(flags, expected_flags)


def test_the_table_follows_a_new_terrain(spring_flamingo):
    """set_terrain packs new parameters: the kernels read those, not the replaced ones."""
    q = spring_flamingo.neutral_configuration()
    q[1] -= 0.002  # the feet 2 mm in the ground
    sim = Simulator(spring_flamingo)
    sim.reset(q)
    on_flat = sim.point_depth_m
    sim.set_terrain(flat(0.05))
    q[1] += 0.05
    sim.reset(q)
    assert np.allclose(sim.point_depth_m, on_flat, atol=1e-12)
    assert np.all(on_flat > 0.0)


@pytest.mark.parametrize(
    "name, bad",
    [
        ("x", np.zeros(8, dtype=np.float32)),
        ("flags", np.zeros(8)),
        ("fp", np.zeros((2, 4))),
        ("ip", np.zeros(16, dtype=np.int64)[::2]),
        ("ddq", [0.0] * 8),
    ],
)
def test_an_array_the_kernels_cannot_read_in_place_is_refused(name, bad):
    arrays = {
        "x": np.zeros(8),
        "flags": np.zeros(8, dtype=np.int64),
        "fp": np.zeros(8),
        "ip": np.zeros(8, dtype=np.int64),
        "ddq": np.zeros(8),
    }
    arrays[name] = bad
    with pytest.raises(ValueError, match=f"^{name} must be a contiguous 1-D"):
        address_table(**arrays)


def test_a_divergence_mid_period_reports_the_physics_step_it_happened_on(spring_flamingo):
    """Four physics steps per command or one: the same state, so the same time of the blow-up."""
    times = []
    for steps in (4, 1):
        sim = Simulator(spring_flamingo, control_period_s=steps * 5e-4)
        v = np.zeros(spring_flamingo.nv)
        v[1] = -200.0  # slams into the ground within a few physics steps
        sim.reset(spring_flamingo.neutral_configuration(), v)
        with pytest.raises(SimulationDiverged) as info:
            for _ in range(40):
                sim.step(np.zeros(6))
        times.append(info.value.t_s)
    assert times[0] == times[1]
    assert times[0] % (4 * 5e-4) != 0.0  # it did happen inside a control period
