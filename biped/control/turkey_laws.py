"""The laws of a Turkey Walking tick that do not depend on the robot, written once for all.

Turkey Walking is one design for the planar Spring Flamingo (:mod:`biped.control.turkey`) and the
3D M2 (:mod:`biped.control.turkey3d`); what differs per robot is the leg's VMC transform, the
swing leg's inverse kinematics and how the sole bounds the centre of pressure (see
``docs/turkey-walking.md``, "One design, two robots"). Everything else of the tick is here:

- the virtual components' law, ``k (x_d - x) + b (v_d - v) + F_ff`` (:func:`spring_damper_parts`;
  :mod:`biped.control.components`' dataclasses evaluate the same source);
- which legs support (:func:`leg_supports`), how much each carries and which leads
  (:func:`support_weight_left`,
  :func:`leading_leg`, :func:`support_height_m`, :func:`stance_load_n`);
- the stance ankle's local speed control ``B_a (v - v_d)``, clipped to the interval that keeps
  the centre of pressure on the sole (:func:`ankle_speed_torque_nm`; the interval is the robot's:
  :func:`biped.control.ankle.sole_interval_nm` for a planar foot,
  :func:`biped.control.spatial_leg.ankle_torque_bounds_into` for a sole rectangle);
- the swing leg's joint PD on its targets and their rates (:func:`joint_pd_nm`), the damping
  that holds a leg whose foot bounced off (:func:`joint_damping_nm`), and the torque limits
  (:func:`clip_symmetric`, :func:`clip_to`).

Each function is compiled by Numba for the two robots' one-call ticks
(:mod:`biped.control.turkey_kernel`, :mod:`biped.control.turkey3d_kernel`, which call
``turkey_laws.clip_to`` and so on), and the readable Python twins call the same source as plain
Python through :data:`python` (``python.clip_to``, the functions' ``py_func``): one text, run
twice, so that the tests' kernel-equals-Python comparisons also hold the two robots to one law.
All are scalar float arithmetic on their arguments, and allocate nothing.
"""

from __future__ import annotations

from types import SimpleNamespace

import numba


@numba.njit(cache=True)
def clip_symmetric(x: float, limit: float) -> float:
    """``x`` clipped to ``[-limit, limit]`` (a joint's torque limit)."""
    return -limit if x < -limit else limit if x > limit else x


@numba.njit(cache=True)
def clip_to(x: float, low: float, high: float) -> float:
    """``x`` clipped to ``[low, high]``."""
    return low if x < low else high if x > high else x


@numba.njit(cache=True)
def spring_damper_parts(
    stiffness: float,
    damping: float,
    feedforward: float,
    x: float,
    rate: float,
    x_desired: float,
    rate_desired: float,
) -> tuple[float, float, float]:
    """A virtual spring-damper's (spring, damper, feed-forward) parts, in the units of its gains:
    ``k (x_d - x)``, ``b (v_d - v)``, ``F_ff``; the component's output is their sum."""
    return stiffness * (x_desired - x), damping * (rate_desired - rate), feedforward


@numba.njit(cache=True)
def leg_supports(state: int, foot_load_n: float, support_load_n: float) -> bool:
    """Whether a leg takes part in the body wrench: in SUPPORT (0) with its foot carrying more
    than ``support_load_n`` (N). A supporting leg whose foot has bounced off cannot push (the
    wrench would only spin the light leg); it holds still under joint damping instead."""
    return state == 0 and foot_load_n > support_load_n


@numba.njit(cache=True)
def support_height_m(
    left_supports: bool, right_supports: bool, left_height_m: float, right_height_m: float
) -> float:
    """The body's height that the height spring sees: the mean over the legs that support
    (at least one must)."""
    z = 0.0
    n = 0
    if left_supports:
        z += left_height_m
        n += 1
    if right_supports:
        z += right_height_m
        n += 1
    return z / n


@numba.njit(cache=True)
def support_weight_left(left_load_n: float, right_load_n: float) -> float:
    """The left leg's share in [0, 1] of a double-support wrench, the tie-break of
    :mod:`biped.control.double_support`: its share of the feet's load (half when the feet carry
    almost nothing)."""
    load = left_load_n + right_load_n
    return 0.5 if load <= 1.0 else min(max(left_load_n / load, 0.0), 1.0)


@numba.njit(cache=True)
def leading_leg(left_ankle_ahead_m: float, right_ankle_ahead_m: float) -> int:
    """The leg (0 left, 1 right) whose ankle is further ahead of the hip: in double support
    its ankle runs the local speed control, the trailing one is relieved."""
    return 0 if left_ankle_ahead_m > right_ankle_ahead_m else 1


@numba.njit(cache=True)
def stance_load_n(foot_load_n: float, height_force_n: float) -> float:
    """The normal force the single-support ankle may count on (N): the foot's measured load
    lags the command by a tick, so when the command drops the smaller of the two keeps the
    centre of pressure on the sole."""
    if foot_load_n < height_force_n:
        return foot_load_n
    return height_force_n if height_force_n > 0.0 else 0.0


@numba.njit(cache=True)
def ankle_speed_torque_nm(
    gain: float, speed_mps: float, speed_desired_mps: float, low_nm: float, high_nm: float
) -> float:
    """The stance ankle's local speed control ``B_a (v - v_d)`` (N m), clipped to the interval
    ``[low_nm, high_nm]`` that keeps the centre of pressure on the sole."""
    tau = gain * (speed_mps - speed_desired_mps)
    return low_nm if tau < low_nm else high_nm if tau > high_nm else tau


@numba.njit(cache=True)
def joint_pd_nm(
    kp: float, kd: float, target: float, target_rate: float, angle: float, rate: float
) -> float:
    """A swing joint's PD torque ``k_p (q* - q) + k_d (dq* - dq)`` (N m)."""
    return kp * (target - angle) + kd * (target_rate - rate)


@numba.njit(cache=True)
def joint_damping_nm(kd: float, rate: float) -> float:
    """``-k_d dq`` (N m): how a SUPPORT leg whose foot bounced off holds still."""
    return -kd * rate


#: The laws as plain Python functions (each one's ``py_func``), for the readable Python ticks:
#: called from Python, a compiled function costs a dispatch; its source costs a call.
python = SimpleNamespace(
    ankle_speed_torque_nm=ankle_speed_torque_nm.py_func,
    clip_symmetric=clip_symmetric.py_func,
    clip_to=clip_to.py_func,
    joint_damping_nm=joint_damping_nm.py_func,
    joint_pd_nm=joint_pd_nm.py_func,
    leading_leg=leading_leg.py_func,
    leg_supports=leg_supports.py_func,
    spring_damper_parts=spring_damper_parts.py_func,
    stance_load_n=stance_load_n.py_func,
    support_height_m=support_height_m.py_func,
    support_weight_left=support_weight_left.py_func,
)

__all__ = [
    "ankle_speed_torque_nm",
    "clip_symmetric",
    "clip_to",
    "joint_damping_nm",
    "joint_pd_nm",
    "leading_leg",
    "leg_supports",
    "python",
    "spring_damper_parts",
    "stance_load_n",
    "support_height_m",
    "support_weight_left",
]
