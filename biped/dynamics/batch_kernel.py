"""The batched physics kernels: the single robot's fused kernel run over N robots in one call.

:func:`batch_period` runs a whole control period of every robot, the ABA in Numba, in one call;
:func:`batch_actuate` and :func:`batch_physics` are the steps of the ``pin.abaInParallel`` path.

A :class:`~biped.dynamics.batch_simulator.BatchSimulator` keeps robot r's arrays in row r of
five 2-D arrays, each row laid out exactly as the single robot's arrays
(:class:`~biped.dynamics.step_kernel.KernelLayout`): the state ``x`` (N, state size), the
flags (N, flag size), the parameters ``fp`` (N, width) and ``ip`` (N, int size) (per row: each
robot has its own terrain, so its own knots and knot count) and the accelerations ``ddq``
(N, nv). The kernels here loop over the rows and call the single robot's
:func:`~biped.dynamics.step_kernel.physics_kernel` and
:func:`~biped.dynamics.step_kernel.actuate_kernel` on each (inlined, the same arithmetic in the
same order), so a robot's arithmetic is the single robot's whatever the other rows hold.

On the abaInParallel path, after a robot's row is advanced its q, v and generalized force are
copied into the (N, nq), (N, nv) and (N, nv) buffers that ``pin.abaInParallel`` reads as
(nq, N), (nv, N) matrices (a C-ordered (N, n) array is a column-major (n, N) one: no copy at the
Pinocchio boundary).

A row whose step returns a non-zero status (divergence, a contact point too deep) is marked
dead (``live[r] = 0``) with its status kept in ``status[r]``: the kernels skip dead rows, so the
other robots finish the control period and the simulator raises for the dead one afterwards.
"""

from __future__ import annotations

import os

import numba
import numpy as np

from biped.bare_views import bare_floats, bare_ints
from biped.dynamics.aba_kernel import tree_aba
from biped.dynamics.step_kernel import (
    ACTUATE,
    EXTERNAL,
    EXTERNAL_COLUMNS,
    INTEGRATE,
    MAX_EXTERNAL_FORCES,
    OK,
    PASSIVE,
    POINT_COLUMNS,
    actuate_kernel,
    physics_kernel,
)

#: External forces one robot may have scheduled (not yet ended) at one time. A task schedules
#: all of an episode's pushes at its start: a 100 s episode pushed forward and sideways, each
#: every 2 s at the soonest (``push_interval_s``), holds up to 100. Each physics step scans only
#: the forces a robot has, so the bound costs memory (9 kB a robot), not time.
MAX_SCHEDULED = 128

_HELD = INTEGRATE | PASSIVE | ACTUATE
_LAST = INTEGRATE | PASSIVE


@numba.njit(cache=True, inline="always")
def _fill_external(
    xr: np.ndarray, fr: np.ndarray, ipr: np.ndarray, k: int, ints: np.ndarray, floats: np.ndarray,
    count: int,
) -> int:
    """Fill a row's external-force slots with its scheduled forces acting on the physics step
    that arrives at state ``k``, in the order scheduled (the single simulator's
    ``_fill_slots``); ``EXTERNAL`` if there are any, else 0.

    ``ints`` holds rows (joint, start step, end step), ``floats`` rows (force 3, point 3), for
    the first ``count`` scheduled forces.
    """
    nq, nv, nj, npt, na = ipr[0], ipr[1], ipr[2], ipr[3], ipr[4]
    xo = nq + 3 * nv + 2 * na + POINT_COLUMNS * npt + 6 + 12 * nj
    fo = npt + 7
    for i in range(MAX_EXTERNAL_FORCES):
        fr[fo + i] = 0
    filled = 0
    for e in range(count):
        if ints[3 * e + 1] <= k < ints[3 * e + 2] and filled < MAX_EXTERNAL_FORCES:
            fr[fo + filled] = ints[3 * e]
            for c in range(EXTERNAL_COLUMNS):
                xr[xo + EXTERNAL_COLUMNS * filled + c] = floats[EXTERNAL_COLUMNS * e + c]
            filled += 1
    return EXTERNAL if filled else 0


@numba.njit(cache=True, inline="always")
def _export_row(r: int, x: np.ndarray, nq: int, nv: int, q_out, v_out, tau_out) -> None:
    """Copy row r's q, v and generalized force (``tau_total``) into the aba buffers."""
    for i in range(nq):
        q_out[r, i] = x[i]
    for i in range(nv):
        v_out[r, i] = x[nq + i]
        tau_out[r, i] = x[nq + nv + i]


@numba.njit(cache=True)
def batch_physics(
    mode: int,
    x: np.ndarray,
    flags: np.ndarray,
    fp: np.ndarray,
    ip: np.ndarray,
    ddq: np.ndarray,
    q_out: np.ndarray,
    v_out: np.ndarray,
    tau_out: np.ndarray,
    live: np.ndarray,
    status: np.ndarray,
    steps: np.ndarray,
    ext_ints: np.ndarray,
    ext_floats: np.ndarray,
    ext_count: np.ndarray,
) -> int:
    """:func:`physics_kernel` of ``mode`` on every live row; the number of rows that died.

    Rows with ``live[r] == 0`` are left untouched; a row whose status is not OK gets
    ``live[r] = 0`` and ``status[r]`` set (its buffers are not refreshed). ``steps[r]`` counts
    the physics steps integrated (``INTEGRATE``), the one that failed included.
    """
    n = x.shape[0]
    nq = ip[0, 0]
    nv = ip[0, 1]
    died = 0
    for r in range(n):
        if not live[r]:
            continue
        xr = x[r]
        m = mode
        if mode & INTEGRATE and ext_count[r]:
            m |= _fill_external(
                xr, flags[r], ip[r], steps[r] + 1, ext_ints[r], ext_floats[r], ext_count[r]
            )
        s = physics_kernel(m, xr, flags[r], fp[r], ip[r], ddq[r])
        if mode & INTEGRATE:
            steps[r] += 1
        if s != OK:
            live[r] = 0
            status[r] = s
            died += 1
            continue
        _export_row(r, xr, nq, nv, q_out, v_out, tau_out)
    return died


@numba.njit(cache=True)
def batch_actuate(
    command: np.ndarray,
    x: np.ndarray,
    flags: np.ndarray,
    fp: np.ndarray,
    ip: np.ndarray,
    q_out: np.ndarray,
    v_out: np.ndarray,
    tau_out: np.ndarray,
    live: np.ndarray,
    status: np.ndarray,
) -> int:
    """:func:`actuate_kernel` of ``command[r]`` (N, na) on every live row; the rows that died."""
    n = x.shape[0]
    nq = ip[0, 0]
    nv = ip[0, 1]
    died = 0
    for r in range(n):
        if not live[r]:
            continue
        xr = x[r]
        s = actuate_kernel(command[r], xr, flags[r], fp[r], ip[r])
        if s != OK:
            live[r] = 0
            status[r] = s
            died += 1
            continue
        _export_row(r, xr, nq, nv, q_out, v_out, tau_out)
    return died


@numba.njit(cache=True, inline="always")
def _robot_period(
    r: int,
    command: np.ndarray,
    n_steps: int,
    x: np.ndarray,
    flags: np.ndarray,
    fp: np.ndarray,
    ip: np.ndarray,
    ddq: np.ndarray,
    steps: np.ndarray,
    ext_ints: np.ndarray,
    ext_floats: np.ndarray,
    ext_count: np.ndarray,
    joints: np.ndarray,
    placements: np.ndarray,
    dyn: np.ndarray,
    scratch: np.ndarray,
) -> int:
    """Row r's control period: the command through the actuators, then per physics step the ABA
    at the current state and :func:`physics_kernel` (all steps but the last also take the held
    command through the actuators, as the single simulator's); its status."""
    nq = ip[r, 0]
    nv = ip[r, 1]
    xr = x[r]
    fr = flags[r]
    fpr = fp[r]
    ipr = ip[r]
    ar = ddq[r]
    s = actuate_kernel(command[r], xr, fr, fpr, ipr)
    q = xr[0:nq]
    v = xr[nq : nq + nv]
    tau = xr[nq + nv : nq + 2 * nv]
    k = 0
    while s == OK and k < n_steps:
        tree_aba(q, v, tau, joints, placements, dyn, scratch, ar)
        mode = _HELD if k < n_steps - 1 else _LAST
        if ext_count[r]:
            mode |= _fill_external(
                xr, fr, ipr, steps[r] + 1, ext_ints[r], ext_floats[r], ext_count[r]
            )
        s = physics_kernel(mode, xr, fr, fpr, ipr, ar)
        steps[r] += 1
        k += 1
    return s


@numba.njit(cache=True, inline="always")
def _bare_period_arrays(
    command, x, flags, fp, ip, ddq, live, status, steps, ext_ints, ext_floats, ext_count,
    joints, placements, dyn, scratch,
):  # fmt: skip
    """The arrays of a period kernel as views without reference counts
    (:func:`~biped.dynamics.step_kernel.bare_floats`): the rows and blocks the robots' steps
    take of them then cost no atomic counting (a quarter of the period's time)."""
    return (
        bare_floats(command), bare_floats(x), bare_ints(flags), bare_floats(fp), bare_ints(ip),
        bare_floats(ddq), bare_ints(live), bare_ints(status), bare_ints(steps),
        bare_ints(ext_ints), bare_floats(ext_floats), bare_ints(ext_count), bare_ints(joints),
        bare_floats(placements), bare_floats(dyn), bare_floats(scratch),
    )  # fmt: skip


@numba.njit(cache=True)
def batch_period(
    command: np.ndarray,
    n_steps: int,
    x: np.ndarray,
    flags: np.ndarray,
    fp: np.ndarray,
    ip: np.ndarray,
    ddq: np.ndarray,
    live: np.ndarray,
    status: np.ndarray,
    steps: np.ndarray,
    ext_ints: np.ndarray,
    ext_floats: np.ndarray,
    ext_count: np.ndarray,
    joints: np.ndarray,
    placements: np.ndarray,
    dyn: np.ndarray,
    scratch: np.ndarray,
) -> int:
    """A whole control period of ``n_steps`` physics steps for every live row, robot by robot,
    the ABA in Numba (:func:`~biped.dynamics.aba_kernel.tree_aba`); the number of rows that died.

    ``joints``, ``placements`` (flat) and ``dyn`` are the tree's, shared by all rows;
    ``scratch`` (threads, size) the ABA's, row 0 used here (each ABA overwrites it before
    reading it, so no row sees another's). A row whose status is not OK gets ``live[r] = 0``
    and ``status[r]`` set.
    """
    (
        command, x, flags, fp, ip, ddq, live, status, steps, ext_ints, ext_floats, ext_count,
        joints, placements, dyn, scratch,
    ) = _bare_period_arrays(
        command, x, flags, fp, ip, ddq, live, status, steps, ext_ints, ext_floats, ext_count,
        joints, placements, dyn, scratch,
    )  # fmt: skip
    died = 0
    for r in range(x.shape[0]):
        if not live[r]:
            continue
        s = _robot_period(
            r, command, n_steps, x, flags, fp, ip, ddq, steps, ext_ints, ext_floats, ext_count,
            joints, placements, dyn,
            scratch[0],
        )  # fmt: skip
        if s != OK:
            live[r] = 0
            status[r] = s
            died += 1
    return died


@numba.njit(cache=True, parallel=True)
def batch_period_parallel(
    command: np.ndarray,
    n_steps: int,
    x: np.ndarray,
    flags: np.ndarray,
    fp: np.ndarray,
    ip: np.ndarray,
    ddq: np.ndarray,
    live: np.ndarray,
    status: np.ndarray,
    steps: np.ndarray,
    ext_ints: np.ndarray,
    ext_floats: np.ndarray,
    ext_count: np.ndarray,
    joints: np.ndarray,
    placements: np.ndarray,
    dyn: np.ndarray,
    scratch: np.ndarray,
) -> int:
    """:func:`batch_period` with the robots shared among Numba's threads (``prange``), each
    thread its own row of ``scratch``. The same arithmetic robot by robot: bit for bit the same
    results whatever the number of threads."""
    (
        command, x, flags, fp, ip, ddq, live, status, steps, ext_ints, ext_floats, ext_count,
        joints, placements, dyn, scratch,
    ) = _bare_period_arrays(
        command, x, flags, fp, ip, ddq, live, status, steps, ext_ints, ext_floats, ext_count,
        joints, placements, dyn, scratch,
    )  # fmt: skip
    died = 0
    for r in numba.prange(x.shape[0]):
        if live[r]:
            s = _robot_period(
                r, command, n_steps, x, flags, fp, ip, ddq, steps, ext_ints, ext_floats, ext_count,
            joints, placements, dyn,
                scratch[numba.get_thread_id()],
            )  # fmt: skip
            if s != OK:
                live[r] = 0
                status[r] = s
                died += 1
    return died


@numba.njit(cache=True)
def row_physics(
    r: int,
    mode: int,
    x: np.ndarray,
    flags: np.ndarray,
    fp: np.ndarray,
    ip: np.ndarray,
    ddq: np.ndarray,
    q_out: np.ndarray,
    v_out: np.ndarray,
    tau_out: np.ndarray,
) -> int:
    """:func:`physics_kernel` of ``mode`` on row ``r`` alone (a reset); its status."""
    xr = x[r]
    s = physics_kernel(mode, xr, flags[r], fp[r], ip[r], ddq[r])
    _export_row(r, xr, ip[0, 0], ip[0, 1], q_out, v_out, tau_out)
    return s


_F2 = "float64[:, ::1]"
_I2 = "int64[:, ::1]"
_I1 = "int64[::1]"
#: The signatures the batch simulator calls the kernels with (all arrays C-contiguous).
_EXT = f"{_I2}, {_F2}, {_I1}"  # the scheduled external forces
BATCH_PHYSICS_SIGNATURE = (
    f"int64(int64, {_F2}, {_I2}, {_F2}, {_I2}, {_F2}, {_F2}, {_F2}, {_F2}, {_I1}, {_I1}, {_I1}, "
    f"{_EXT})"
)
BATCH_PERIOD_SIGNATURE = (
    f"int64({_F2}, int64, {_F2}, {_I2}, {_F2}, {_I2}, {_F2}, {_I1}, {_I1}, {_I1}, {_EXT}, "
    f"{_I1}, float64[::1], float64[::1], {_F2})"
)
BATCH_ACTUATE_SIGNATURE = (
    f"int64({_F2}, {_F2}, {_I2}, {_F2}, {_I2}, {_F2}, {_F2}, {_F2}, {_I1}, {_I1})"
)


def direct_period_kernel(parallel: bool = False):
    """The compiled function of :func:`batch_period`, or of :func:`batch_period_parallel`
    (see :func:`direct_batch_kernels`)."""
    kernel = batch_period_parallel if parallel else batch_period
    return kernel.compile(BATCH_PERIOD_SIGNATURE)


def direct_batch_kernels():
    """The compiled functions of :func:`batch_physics` and :func:`batch_actuate`.

    Called without the dispatcher's type matching (as the single robot's
    :func:`~biped.dynamics.step_kernel.direct_kernels`): pass only C-contiguous arrays of the
    signatures' types (float64 2-D, int64 2-D and 1-D), which the simulator guarantees.
    """
    return (
        batch_physics.compile(BATCH_PHYSICS_SIGNATURE),
        batch_actuate.compile(BATCH_ACTUATE_SIGNATURE),
    )


def batch_kernels_compiled() -> bool:
    """True when Numba's on-disk cache holds :func:`batch_period`, the kernel a default
    :class:`~biped.dynamics.batch_simulator.BatchSimulator` compiles first (over a minute on a
    fresh install): for a command to say so instead of sitting silent."""
    try:
        return os.path.exists(batch_period._cache._cache_file._index_path)
    except AttributeError:  # another Numba's internals: assume the worst, say it may compile
        return False
