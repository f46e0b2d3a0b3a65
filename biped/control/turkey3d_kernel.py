"""One 3D Turkey Walking tick in Numba: the fast twin of :class:`TurkeyWalking3D`'s Python tick.

The arithmetic is that of :mod:`biped.control.turkey3d` line for line (``tests/control/
test_turkey3d_kernel.py`` holds the two equal to 1e-12 N m over the recorded sensor readings of
walks); only the packing differs. The gains, set points and the robot's geometry sit in one
structured array :data:`PARAMS_DTYPE`, the controller's state in another, :data:`STATE_DTYPE`,
both with named fields (``p.hip_height_m``, ``s.leg_state[leg]``), so that a tick is one call
with six arguments. The two records cross into Numba as bytes (``record.view(numpy.uint8)``)
and are viewed as :data:`PARAMS_DTYPE` and :data:`STATE_DTYPE` inside: Numba's dispatcher takes
a millisecond to type a structured array, and no time to type bytes. Their shapes are fixed,
M2's structure: 12 actuated joints, four contact points per foot, two of them at the heel.

What stays in Python is the foot-placement policy's decision at a touchdown: the tick writes
the touchdown's state into the ``td_*`` fields and returns the leg that landed; the caller asks
the policy, once per step, and writes its answer into the ``next_*`` fields. (The decision is
read at the next toe-off, never in the tick of the touchdown: at most one leg is out of SUPPORT
at a time, so a touchdown and a toe-off never share a tick.) The policies asked at every tick
of a swing that the kernel knows run inside the tick:
:class:`~biped.control.lateral_placement.InstantaneousCapturePoint`
(:func:`capture_point_update`), and a
:class:`~biped.control.lateral_placement.FollowingPlacement` of Raibert's sagittal rule with a
fixed, a Raibert or the reference M2 lateral rule (:func:`following_update`), and a
:class:`~biped.tasks.planes.FollowingPlanePlacement` whose rule part is one of those (its
agent's part of the last decision held: ``sagittal_held``, :data:`LATERAL_HELD`); any other policy
with an ``update`` method is asked from Python between :func:`tick_begin` and :func:`tick_end`.

The laws this tick shares with Spring Flamingo's (:mod:`biped.control.turkey_kernel`) are
:mod:`biped.control.turkey_laws`' (called as ``law.<name>``), the state machine and its clocks
of :mod:`biped.control.gait` and the swing profile of :mod:`biped.control.swing`; its leg is
:mod:`biped.control.spatial_leg`'s.

The pieces, in the order of a tick:

1. :func:`tick_begin`: the sensors (:func:`~biped.control.spatial_leg.sense_into`), the walking
   line's offset, the velocity filter, each stance foot's friction-bounded yaw torque, and the
   per-leg gait state machine (:func:`~biped.control.gait.leg_state_after`, the compiled
   twin of :func:`~biped.control.gait.next_leg_state` that Spring Flamingo's kernel runs too).
2. :func:`capture_point_update` for each leg in the air, when the policy is the capture point.
3. :func:`tick_end`: the swing torques (:func:`swing_torques`), the virtual components, and the
   stance torques of single support (:func:`~biped.control.spatial_leg.single_support_into`) or
   of double support (:func:`~biped.control.turkey3d.split_wrench_spatial`), bounded by the sole.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from biped.control import terrain_sense as sense
from biped.control import turkey_laws as law
from biped.control.double_support import split_wrench_spatial
from biped.control.footholds import foothold_window_m, riser_between, toe_riser_cap_m
from biped.control.gait import enter_leg_state, leg_state_after
from biped.control.spatial_leg import (
    BODY_STATE_DTYPE,
    LEG_STATE_DTYPE,
    ankle_torque_bounds_into,
    sense_into,
    single_support_into,
    swing_ik_rotation_into,
)
from biped.control.swing import ankle_target, clearance_bump, minimum_jerk, swing_end_height_m
from biped.robots.build import GRAVITY_MPS2

#: :class:`~biped.control.gait.LegState` as plain ints.
SUPPORT, TOE_OFF, SWING, LANDING = 0, 1, 2, 3
#: :func:`tick` and :func:`tick_begin` return this when no leg landed.
NO_TOUCHDOWN = -1
#: ... and this plus the leg when a leg left support on a decision made for the other leg (it
#: landed last, and the other never left support): the caller decides its swing anew from the
#: ``td_*`` fields, the other leg as the stance leg and no step taken.
REDECIDE = 2

_SCALARS = (
    # Tick, set points and virtual components (N, N m, m, s; see Turkey3DParameters).
    "dt_s",
    "desired_speed_mps",
    "hip_height_m",
    "height_stiffness_n_per_m",
    "height_damping_ns_per_m",
    "height_feedforward_n",
    "pitch_stiffness_nm_per_rad",
    "pitch_damping_nms_per_rad",
    "pitch_feedforward_nm",
    "roll_stiffness_nm_per_rad",
    "roll_damping_nms_per_rad",
    "roll_feedforward_nm",
    "yaw_stiffness_nm_per_rad",
    "yaw_damping_nms_per_rad",
    "yaw_feedforward_nm",
    "pitch_desired_rad",
    "yaw_desired_rad",
    "ankle_pitch_gain_nms_per_m",
    "ankle_roll_gain_nms_per_m",
    "cop_margin_m",
    "toe_off_ankle_torque_nm",
    "split_eps",
    "support_load_n",
    "yaw_friction_m",
    "yaw_friction_coefficient",
    "velocity_filter_s",
    # SwingGains3D's trajectory.
    "clearance_m",
    "end_below_sole_m",
    "extend_rate_mps",
    "landing_gain_scale",
    # The robot: ankle pitch axis above the sole, sole below the ankle point, ankle pitch axis
    # above the ankle point, the hips' half spacing, and the body's centre of mass lever
    # (body mass times its height above the hip line, over the total mass).
    "ankle_above_sole_m",
    "sole_below_ankle_m",
    "ankle_roll_below_pitch_m",
    "hip_half_m",
    "com_lever_m",
    # InstantaneousCapturePoint's fields, read when ``capture_point`` is set.
    "icp_stance_time_s",
    "icp_swing_time_s",
    "icp_gain_s",
    "icp_half_width_m",
    "icp_min_end_m",
    "icp_max_end_m",
    "icp_min_outward_m",
    "icp_max_outward_m",
    "icp_min_separation_m",
    "icp_line_time_constant_s",
    "icp_max_line_speed_mps",
    # FollowingPlacement(RaibertPlacement, a lateral rule)'s fields, read when ``following``
    # is set: Raibert's sagittal rule, and the lateral rule of kind ``lateral_kind``.
    "raibert_gain_s",
    "raibert_stance_time_s",
    "raibert_swing_time_s",
    "raibert_min_end_m",
    "raibert_max_end_m",
    "lateral_gain_s",
    "lateral_extra_width_m",
    "lateral_min_outward_m",
    "lateral_max_outward_m",
    "m2ref_velocity_gain_rad_per_mps",
    "m2ref_offset_gain_rad_per_m",
    "m2ref_roll_offset_rad",
    "m2ref_leg_length_m",
    "m2ref_heel_inset_m",
    # What the tick knows of the ground: the code of biped.control.terrain_sense.
    "terrain_knowledge",
    "slope_crouch_run_m",
    # On stairs with "next-step" (Turkey3DParameters' stair_*; has_risers: the terrain has a
    # riser, a segment steeper than terrain_sense.MAX_KNOWN_SLOPE_RAD).
    "has_risers",
    "stair_margin_m",
    "stair_keep_phase",
    "stair_aim_back_m",
    "stair_lift_m",
    "stair_lift_phase",
    "stair_support_load_n",
    "stair_feedforward",
    "stair_toe_clearance_m",
    "stair_toe_gap_m",
)
#: ``lateral_kind``: FixedLateral, RaibertLateral on the speed now, M2ReferenceLateral, or the
#: lateral end of the policy's last decision held (``next_end_y_m``: a learned frontal part of
#: :class:`~biped.tasks.planes.FollowingPlanePlacement`).
LATERAL_FIXED, LATERAL_RAIBERT, LATERAL_M2_REFERENCE, LATERAL_HELD = 0, 1, 2, 3

#: What a touchdown hands to the placement policy: the fields of
#: :class:`~biped.control.placement.TouchdownState`, each stored as ``td_<field>``.
TOUCHDOWN_FIELDS = (
    "t_s",
    "hip_speed_mps",
    "hip_height_m",
    "landed_ankle_ahead_of_hip_m",
    "step_length_m",
    "last_stance_time_s",
    "desired_speed_mps",
    "com_ahead_of_hip_m",
    "step_mean_speed_mps",
    "hip_lateral_speed_mps",
    "step_mean_lateral_speed_mps",
    "com_left_of_hip_m",
    "landed_ankle_left_of_hip_m",
    "swing_hip_left_of_hip_m",
    "body_roll_rad",
    "body_roll_rate_radps",
    "lateral_offset_m",
)


#: The robot's structure the records are shaped for.
N_ACTUATED, N_FOOT_POINTS, N_HEEL_POINTS = 12, 4, 2


def _params_dtype(n_actuated: int, n_foot_points: int, n_heel_points: int) -> np.dtype:
    """The parameter record of a robot with these counts of actuators and contact points.

    Besides the scalars (:data:`_SCALARS`, named as in
    :class:`~biped.control.turkey3d.Turkey3DParameters`): the flags ``compensate_swing_hip``,
    ``ground_speed_matching``, ``capture_point``, ``following`` (with ``sagittal_held``: the
    sagittal end and swing time of the last decision held, not Raibert's; with
    ``sagittal_correction`` Raibert's end plus the held ``correction_x_m``, with
    ``lateral_correction`` the lateral rule's end plus the held outward ``correction_y_m``) and
    its ``lateral_kind``; the state machine's ``gait_thresholds`` (7,)
    (:attr:`~biped.control.gait.GaitParameters.thresholds`); the swing PD gains ``kp``,
    ``kd`` (6,); the
    torque limits ``limit_nm`` (n_actuated,); per leg (first index 0 left, 1 right) the
    actuator ``act``, configuration ``q_index`` and velocity ``v_index`` indices (2, 6), the
    leg's ``geometry`` (2, 7, 4, 3) and IK ``lengths_m`` (2, 4) of
    :class:`~biped.control.spatial_leg.SpatialLeg`, the contact points ``foot_points`` and
    ``heel_points`` and the foot points' sole-plane positions ``point_xy_m`` (2, k, 2); the
    joint ``axes`` (6,), the base quaternion's ``quat_index`` and the ``sole`` (5,) of
    :class:`~biped.control.spatial_leg.SoleRectangle`.
    """
    fields = [(name, np.float64) for name in _SCALARS]
    fields += [
        ("compensate_swing_hip", np.bool_),
        ("ground_speed_matching", np.bool_),
        ("capture_point", np.bool_),
        ("following", np.bool_),
        ("sagittal_held", np.bool_),
        ("sagittal_correction", np.bool_),
        ("lateral_correction", np.bool_),
        ("lateral_kind", np.int64),
        ("gait_thresholds", np.float64, (7,)),
        ("kp", np.float64, (6,)),
        ("kd", np.float64, (6,)),
        ("limit_nm", np.float64, (n_actuated,)),
        ("act", np.int64, (2, 6)),
        ("q_index", np.int64, (2, 6)),
        ("v_index", np.int64, (2, 6)),
        ("geometry", np.float64, (2, 7, 4, 3)),
        ("lengths_m", np.float64, (2, 4)),
        ("axes", np.int64, (6,)),
        ("quat_index", np.int64),
        ("foot_points", np.int64, (2, n_foot_points)),
        ("heel_points", np.int64, (2, n_heel_points)),
        ("point_xy_m", np.float64, (2, n_foot_points, 2)),
        ("sole", np.float64, (5,)),
        ("leg_inertia", np.float64, (2, 6, 6)),
    ]
    return np.dtype(fields, align=True)


def _state_dtype(n_actuated: int) -> np.dtype:
    """The state record: what the Python tick keeps in attributes, and the tick's outputs.

    Per leg (2,): ``leg_state`` (int, :class:`~biped.control.gait.LegState`), the times it
    ``entered_s`` its state, ``left_support_s`` and started its ``support_since_s``, the
    ``swing_start_m`` (2, 3) of its swing and ``need_start``, its swing's ``swing_end_x_m``,
    ``swing_end_y_m`` and ``swing_time_s``, on stairs (``"next-step"``) the ankle's
    ``foothold_m`` (2, 2) interval and the landing ``stair_land_x_m`` its swing keeps to, and
    the ``yaw_cap_nm`` of its stance hip. The next
    swing (the policy's last decision) ``next_end_x_m``, ``next_end_y_m``, ``next_swing_time_s``
    and the leg it was made for, ``decided_for_leg``;
    ``last_stance_time_s``; the last touchdown's time and body position ``last_td_t_s``,
    ``last_td_x_m``, ``last_td_y_m`` (``has_last_td``); the filtered velocity ``v_filt_mps``
    (2,) (``has_v_filt``), the walking line's ``line_origin_m`` (2,) (``has_line``) and
    ``lateral_offset_m``; the capture point's summed step errors ``icp_summed_m`` (m, written
    by Python after each decision); a learned part's corrections of the followed rules,
    ``correction_x_m`` (ahead) and ``correction_y_m`` (outward), written by Python after each
    decision; ``steps``; the outputs ``tau_nm`` (n_actuated,),
    ``wrench`` (6,),
    ``cop_m`` (2, 2); the sensing ``body`` (1,), ``legs`` (2,) and ``rows`` (2, 6, 6) of
    :func:`~biped.control.spatial_leg.sense_into`, the body ``rotation`` (3, 3) and world
    angular velocity ``omega_radps`` (3,); the last touchdown's ``td_*`` fields
    (:data:`TOUCHDOWN_FIELDS`); and the tick's scratch arrays ``work_*``.
    """
    fields = [
        ("leg_state", np.int64, (2,)),
        ("entered_s", np.float64, (2,)),
        ("left_support_s", np.float64, (2,)),
        ("support_since_s", np.float64, (2,)),
        ("swing_start_m", np.float64, (2, 3)),
        ("need_start", np.int64, (2,)),
        ("swing_end_x_m", np.float64, (2,)),
        ("swing_end_y_m", np.float64, (2,)),
        ("swing_time_s", np.float64, (2,)),
        ("foothold_m", np.float64, (2, 2)),
        ("stair_land_x_m", np.float64, (2,)),
        ("yaw_cap_nm", np.float64, (2,)),
        ("next_end_x_m", np.float64),
        ("next_end_y_m", np.float64),
        ("next_swing_time_s", np.float64),
        ("decided_for_leg", np.int64),
        ("last_stance_time_s", np.float64),
        ("last_td_t_s", np.float64),
        ("last_td_x_m", np.float64),
        ("last_td_y_m", np.float64),
        ("has_last_td", np.bool_),
        ("v_filt_mps", np.float64, (2,)),
        ("has_v_filt", np.bool_),
        ("line_origin_m", np.float64, (2,)),
        ("has_line", np.bool_),
        ("lateral_offset_m", np.float64),
        ("icp_summed_m", np.float64),
        ("correction_x_m", np.float64),
        ("correction_y_m", np.float64),
        ("steps", np.int64),
        ("tau_nm", np.float64, (n_actuated,)),
        ("wrench", np.float64, (6,)),
        ("cop_m", np.float64, (2, 2)),
        ("body", BODY_STATE_DTYPE, (1,)),
        ("legs", LEG_STATE_DTYPE, (2,)),
        ("rows", np.float64, (2, 6, 6)),
        ("rotation", np.float64, (3, 3)),
        ("omega_radps", np.float64, (3,)),
        # Scratch space of the tick, so that it allocates nothing.
        ("work_rotation", np.float64, (3, 3, 3)),
        ("work_ik", np.float64, (3, 6)),
        ("work_traj", np.float64, (3,)),
        ("work_hip", np.float64, (3,)),
        ("work_moment", np.float64, (3,)),
        ("work_t6", np.float64, (6,)),
        ("work_bounds", np.float64, (4,)),
        ("work_wrench", np.float64, (6,)),
    ]
    fields += [(f"td_{name}", np.float64) for name in TOUCHDOWN_FIELDS]
    return np.dtype(fields, align=True)


#: The parameter record (:func:`_params_dtype` of M2's structure).
PARAMS_DTYPE = _params_dtype(N_ACTUATED, N_FOOT_POINTS, N_HEEL_POINTS)
#: The state record (:func:`_state_dtype` of M2's structure).
STATE_DTYPE = _state_dtype(N_ACTUATED)


_clip = law.clip_symmetric
_within = law.clip_to


@numba.njit(cache=True)
def base_motion_into(q: np.ndarray, v: np.ndarray, rotation: np.ndarray, omega: np.ndarray) -> None:
    """The free flyer's rotation (3, 3) from ``q[3:7]`` (x, y, z, w) and its angular velocity
    in world axes ``omega = R v[3:6]`` (3,)."""
    x, y, z, w = q[3], q[4], q[5], q[6]
    # Eigen's unit-quaternion formula (spatial_leg._base_rotation's).
    rotation[0, 0] = 1.0 - 2.0 * (y * y + z * z)
    rotation[0, 1] = 2.0 * (x * y - z * w)
    rotation[0, 2] = 2.0 * (x * z + y * w)
    rotation[1, 0] = 2.0 * (x * y + z * w)
    rotation[1, 1] = 1.0 - 2.0 * (x * x + z * z)
    rotation[1, 2] = 2.0 * (y * z - x * w)
    rotation[2, 0] = 2.0 * (x * z - y * w)
    rotation[2, 1] = 2.0 * (y * z + x * w)
    rotation[2, 2] = 1.0 - 2.0 * (x * x + y * y)
    for i in range(3):
        omega[i] = rotation[i, 0] * v[3] + rotation[i, 1] * v[4] + rotation[i, 2] * v[5]


@numba.njit(cache=True)
def predicted_rotation_into(
    rotation: np.ndarray, omega: np.ndarray, dt_s: float, out: np.ndarray
) -> None:
    """``R + dt [omega]x R`` (3, 3): the body's rotation a tick ahead, to first order (the swing
    differences its joint targets over the tick)."""
    for j in range(3):
        r0, r1, r2 = rotation[0, j], rotation[1, j], rotation[2, j]
        out[0, j] = r0 + dt_s * (-omega[2] * r1 + omega[1] * r2)
        out[1, j] = r1 + dt_s * (omega[2] * r0 - omega[0] * r2)
        out[2, j] = r2 + dt_s * (-omega[1] * r0 + omega[0] * r1)


@numba.njit(cache=True)
def yaw_friction_cap_nm(
    point_force_n: np.ndarray,
    points: np.ndarray,
    point_xy_m: np.ndarray,
    load_n: float,
    coefficient: float,
    lever_m: float,
) -> float:
    """The yaw torque a stance foot holds by friction (N m): ``mu sum_i N_i |r_i - r_cop|``
    about the centre of pressure of its points (``coefficient`` ``mu`` > 0), or ``lever_m``
    times the load (``mu`` 0)."""
    if coefficient <= 0.0:
        return lever_m * load_n
    if load_n <= 0.0:
        return 0.0
    total = 0.0
    cx = 0.0
    cy = 0.0
    for k in range(points.shape[0]):
        n = max(point_force_n[points[k], 2], 0.0)
        total += n
        cx += n * point_xy_m[k, 0]
        cy += n * point_xy_m[k, 1]
    if total <= 0.0:
        return 0.0
    cx /= total
    cy /= total
    held = 0.0
    for k in range(points.shape[0]):
        n = max(point_force_n[points[k], 2], 0.0)
        dx = point_xy_m[k, 0] - cx
        dy = point_xy_m[k, 1] - cy
        held += n * math.sqrt(dx * dx + dy * dy)
    return coefficient * held


@numba.njit(cache=True)
def swing_targets_into(
    traj_h: np.ndarray,
    yaw: float,
    R_b: np.ndarray,
    yaw_joint: float,
    geometry: np.ndarray,
    lengths_m: np.ndarray,
    d: np.ndarray,
    out: np.ndarray,
) -> None:
    """Joint targets (6,) that put the ankle pitch axis at ``traj_h`` (3,): from the body
    origin, in the heading frame of yaw ``yaw`` (m); ``R_b`` (3, 3) the body's rotation, the
    hip yaw joint at ``yaw_joint``; ``geometry``, ``lengths_m`` of the leg
    (:class:`~biped.control.spatial_leg.SpatialLeg`); ``d`` (3,) scratch (the target from the
    hip point)."""
    c, s = math.cos(yaw), math.sin(yaw)
    # The hip point from the body origin: R_b (t_hip - t_body), the placements of the hip yaw
    # joint and of the body frame in the base joint.
    for i in range(3):
        hip = 0.0
        for j in range(3):
            hip += R_b[i, j] * (geometry[0, 3, j] - geometry[6, 3, j])
        d[i] = -hip
    d[0] += c * traj_h[0] - s * traj_h[1]
    d[1] += s * traj_h[0] + c * traj_h[1]
    d[2] += traj_h[2]
    swing_ik_rotation_into(d, R_b, yaw_joint, geometry, lengths_m, True, out)


@numba.njit(cache=True)
def capture_point_update(
    p,
    hip_speed_mps: float,
    hip_height_m: float,
    hip_lateral_speed_mps: float,
    landed_ankle_left_of_hip_m: float,
    swing_hip_left_of_hip_m: float,
    lateral_offset_m: float,
    summed_m: float,
) -> tuple[float, float]:
    """:meth:`~biped.control.lateral_placement.InstantaneousCapturePoint.update` (its fields
    ``icp_*`` of ``p``): the swing's end (ahead of, left of the hip), m. ``summed_m``: what the
    policy adds to the sagittal end from its summed step errors, if it sums them (its
    ``integral``'s gain times total, changed only at touchdowns); 0 otherwise."""
    w = math.sqrt(GRAVITY_MPS2 / max(hip_height_m, 0.1))
    shrink = 1.0 - math.tanh(0.5 * w * p.icp_stance_time_s)
    vx, vd = hip_speed_mps, p.desired_speed_mps
    x = vx / w - vd / w * shrink + p.icp_gain_s * (vx - vd)
    x += summed_m
    x = p.icp_min_end_m if x < p.icp_min_end_m else p.icp_max_end_m if x > p.icp_max_end_m else x
    vy = hip_lateral_speed_mps
    if p.icp_line_time_constant_s > 0.0:
        vy_d = -lateral_offset_m / p.icp_line_time_constant_s
        limit = p.icp_max_line_speed_mps
        vy -= -limit if vy_d < -limit else limit if vy_d > limit else vy_d
    side = 1.0 if swing_hip_left_of_hip_m >= 0.0 else -1.0
    y = vy / w + side * p.icp_half_width_m * shrink
    outward = side * y
    low, high = p.icp_min_outward_m, p.icp_max_outward_m
    outward = low if outward < low else high if outward > high else outward
    y = side * outward
    if side * (y - landed_ankle_left_of_hip_m) < p.icp_min_separation_m:
        y = landed_ankle_left_of_hip_m + side * p.icp_min_separation_m
    return x, y


@numba.njit(cache=True)
def _decision_state(
    p, s, stance: int, t_s: float, q: np.ndarray, vx: float, vy: float, stepped: bool
) -> None:
    """Write the policy's view (``td_*``) with ``stance`` on the ground and the other leg to
    swing next, as :meth:`TurkeyWalking3D._decision_state` does."""
    g = s.legs[stance]
    other = s.legs[1 - stance]
    b = s.body[0]
    x_m, y_m = q[0], q[1]
    if not s.has_last_td or t_s <= s.last_td_t_s:
        step_speed, step_lateral = vx, 0.0
    else:
        step_speed = (x_m - s.last_td_x_m) / (t_s - s.last_td_t_s)
        step_lateral = (y_m - s.last_td_y_m) / (t_s - s.last_td_t_s)
    other_side = -1.0 if stance == 0 else 1.0
    s.td_t_s = t_s
    s.td_hip_speed_mps = vx
    s.td_step_mean_speed_mps = step_speed
    s.td_hip_height_m = g.body_above_sole_m
    s.td_landed_ankle_ahead_of_hip_m = g.pitch_axis_ahead_of_body_m
    step_length = g.pitch_axis_ahead_of_body_m - other.pitch_axis_ahead_of_body_m
    s.td_step_length_m = step_length if stepped else 0.0
    s.td_last_stance_time_s = s.last_stance_time_s
    s.td_desired_speed_mps = p.desired_speed_mps
    s.td_com_ahead_of_hip_m = p.com_lever_m * math.sin(b.pitch_rad)
    s.td_hip_lateral_speed_mps = vy
    s.td_step_mean_lateral_speed_mps = step_lateral
    s.td_com_left_of_hip_m = -p.com_lever_m * math.sin(b.roll_rad) * math.cos(b.pitch_rad)
    s.td_landed_ankle_left_of_hip_m = g.pitch_axis_left_of_body_m
    s.td_swing_hip_left_of_hip_m = other_side * p.hip_half_m * s.rotation[1, 1]
    s.td_body_roll_rad = b.roll_rad
    s.td_body_roll_rate_radps = b.roll_rate_radps
    s.td_lateral_offset_m = s.lateral_offset_m


@numba.njit(cache=True)
def _touchdown(p, s, leg: int, t_s: float, q: np.ndarray, vx: float, vy: float) -> None:
    """Write the touchdown's state (``td_*``) as :meth:`TurkeyWalking3D.touchdown` does."""
    _decision_state(p, s, leg, t_s, q, vx, vy, True)
    s.last_td_t_s = t_s
    s.last_td_x_m = q[0]
    s.last_td_y_m = q[1]
    s.has_last_td = True
    s.steps += 1
    s.decided_for_leg = 1 - leg


@numba.njit(cache=True)
def _support_load_n(p) -> float:
    """The load above which a foot in SUPPORT is one (N): ``stair_support_load_n`` on stairs
    known with ``"next-step"``, else ``support_load_n``."""
    if p.terrain_knowledge == 2.0 and p.has_risers > 0.0:
        return p.stair_support_load_n
    return p.support_load_n


@numba.njit(cache=True)
def tick_begin(
    t_s: float,
    q: np.ndarray,
    v: np.ndarray,
    point_force_n: np.ndarray,
    params_bytes: np.ndarray,
    state_bytes: np.ndarray,
    ground: np.ndarray,
) -> int:
    """Sensing, filters and the gait state machine of one tick; the leg that landed,
    :data:`REDECIDE` plus the leg to decide anew, or :data:`NO_TOUCHDOWN`. ``params_bytes``,
    ``state_bytes``: the bytes of a (1,) record of :data:`PARAMS_DTYPE` and of
    :data:`STATE_DTYPE`; ``ground``: the terrain's (2, n) knots
    (:func:`biped.control.terrain_sense.ground_knots`), read as far as the parameters'
    ``terrain_knowledge`` allows."""
    p = params_bytes.view(PARAMS_DTYPE)[0]
    s = state_bytes.view(STATE_DTYPE)[0]
    sense_into(
        q,
        v,
        point_force_n,
        p.q_index,
        p.quat_index,
        p.geometry,
        p.axes,
        p.foot_points,
        p.heel_points,
        p.sole_below_ankle_m,
        p.sole[0],
        s.body,
        s.legs,
        s.rows,
    )
    base_motion_into(q, v, s.rotation, s.omega_radps)
    b = s.body[0]
    vx, vy = b.forward_speed_mps, b.lateral_speed_mps
    if not s.has_line:
        s.line_origin_m[0] = q[0]
        s.line_origin_m[1] = q[1]
        s.has_line = True
    psi_d = p.yaw_desired_rad
    s.lateral_offset_m = -math.sin(psi_d) * (q[0] - s.line_origin_m[0]) + math.cos(psi_d) * (
        q[1] - s.line_origin_m[1]
    )
    if not s.has_v_filt:
        s.v_filt_mps[0] = vx
        s.v_filt_mps[1] = vy
        s.has_v_filt = True
    else:
        a = p.dt_s / (p.dt_s + p.velocity_filter_s)
        s.v_filt_mps[0] += a * (vx - s.v_filt_mps[0])
        s.v_filt_mps[1] += a * (vy - s.v_filt_mps[1])
    for leg in range(2):
        s.yaw_cap_nm[leg] = yaw_friction_cap_nm(
            point_force_n,
            p.foot_points[leg],
            p.point_xy_m[leg],
            s.legs[leg].foot_load_n,
            p.yaw_friction_coefficient,
            p.yaw_friction_m,
        )
    vfx, vfy = s.v_filt_mps[0], s.v_filt_mps[1]
    # The gait state machine (TurkeyWalkingCore._step_states, TurkeyWalking3D.gait_signals).
    landed = NO_TOUCHDOWN
    old0, old1 = s.leg_state[0], s.leg_state[1]
    for leg in range(2):
        g = s.legs[leg]
        old = old0 if leg == 0 else old1
        other = old1 if leg == 0 else old0
        if other == SUPPORT and s.legs[1 - leg].foot_load_n <= _support_load_n(p):
            other = LANDING  # landed, but bounced off: not yet a support
        heel = g.heel_load_n if old == SUPPORT or old == TOE_OFF else g.foot_load_n
        new = leg_state_after(
            p.gait_thresholds,
            old,
            t_s - s.entered_s[leg],
            t_s - s.left_support_s[leg],
            heel,
            g.foot_load_n,
            g.pitch_axis_ahead_of_body_m,
            other,
            s.swing_time_s[leg],
        )
        if new == old:
            continue
        s.leg_state[leg] = new
        stood_s = enter_leg_state(leg, new, t_s, s.entered_s, s.left_support_s, s.support_since_s)
        if new == TOE_OFF:
            s.last_stance_time_s = stood_s
            if s.decided_for_leg != leg:
                # TurkeyWalking3D.leaving_support: the caller decides this leg's swing anew.
                _decision_state(p, s, 1 - leg, t_s, q, vfx, vfy, False)
                s.decided_for_leg = leg
                landed = REDECIDE + leg
            s.swing_end_x_m[leg] = s.next_end_x_m
            s.swing_end_y_m[leg] = s.next_end_y_m
            s.swing_time_s[leg] = s.next_swing_time_s
            s.need_start[leg] = 1
        elif new == SUPPORT:
            _touchdown(p, s, leg, t_s, q, vfx, vfy)
            landed = leg
    return landed


@numba.njit(cache=True)
def _update_swings(p, s) -> None:
    """Each leg in the air: its swing's end from the per-tick rule of the state now, the
    capture point's (:func:`capture_point_update`, TurkeyWalking3D._update_swings with its
    _policy_view) when ``p.capture_point`` is set, else the following rule's
    (:func:`following_update`; with ``p.sagittal_held`` the sagittal end and swing time, with
    ``p.lateral_kind`` :data:`LATERAL_HELD` the lateral end, of the policy's last decision,
    ``next_*``, held as :class:`~biped.tasks.planes.FollowingPlanePlacement` holds its agent's;
    with ``p.sagittal_correction`` / ``p.lateral_correction`` the rule's end plus the held
    correction, clipped to the rule's reach / width band)."""
    vfx, vfy = s.v_filt_mps[0], s.v_filt_mps[1]
    for leg in range(2):
        if s.leg_state[leg] == SUPPORT:
            continue
        stance = s.legs[1 - leg]
        swing_hip_left_m = (1.0 - 2.0 * leg) * p.hip_half_m * s.rotation[1, 1]
        if p.capture_point:
            x, y = capture_point_update(
                p,
                vfx,
                stance.body_above_sole_m,
                vfy,
                stance.pitch_axis_left_of_body_m,
                swing_hip_left_m,
                s.lateral_offset_m,
                s.icp_summed_m,
            )
            swing_time_s = p.icp_swing_time_s
        else:
            x, y = following_update(
                p,
                vfx,
                stance.body_above_sole_m,
                vfy,
                stance.pitch_axis_left_of_body_m,
                swing_hip_left_m,
                s.last_stance_time_s,
                s.icp_summed_m,
            )
            swing_time_s = p.raibert_swing_time_s
            if p.sagittal_held:  # a learned sagittal part: its decision holds
                x, swing_time_s = s.next_end_x_m, s.next_swing_time_s
            if p.sagittal_correction:  # a learned correction of Raibert's end, held
                x += s.correction_x_m
                low, high = p.raibert_min_end_m, p.raibert_max_end_m
                x = low if x < low else high if x > high else x
            if p.lateral_kind == LATERAL_HELD:  # a learned frontal part: its decision holds
                y = s.next_end_y_m
            elif p.lateral_correction:  # a learned outward correction of the rule's end, held
                side = 1.0 if swing_hip_left_m >= 0.0 else -1.0
                outward = side * y + s.correction_y_m
                low, high = p.lateral_min_outward_m, p.lateral_max_outward_m
                outward = low if outward < low else high if outward > high else outward
                y = side * outward
        s.swing_end_x_m[leg] = x
        s.swing_end_y_m[leg] = y
        s.swing_time_s[leg] = swing_time_s


@numba.njit(cache=True)
def following_update(
    p,
    hip_speed_mps: float,
    hip_height_m: float,
    hip_lateral_speed_mps: float,
    landed_ankle_left_of_hip_m: float,
    swing_hip_left_of_hip_m: float,
    last_stance_time_s: float,
    summed_m: float,
) -> tuple[float, float]:
    """:meth:`~biped.control.lateral_placement.FollowingPlacement.update` of a
    :class:`~biped.control.placement.RaibertPlacement` (its ``follow``: ``summed_m`` its
    integral's gain times total) and the lateral rule ``p.lateral_kind``: the swing's end
    (ahead of, left of the hip), m; of kind :data:`LATERAL_HELD`, the lateral end is the
    caller's (0 here)."""
    t_st = p.raibert_stance_time_s if p.raibert_stance_time_s > 0.0 else last_stance_time_s
    v = hip_speed_mps
    x = v * t_st / 2.0 + p.raibert_gain_s * (v - p.desired_speed_mps) + summed_m
    low, high = p.raibert_min_end_m, p.raibert_max_end_m
    x = low if x < low else high if x > high else x
    side = 1.0 if swing_hip_left_of_hip_m >= 0.0 else -1.0
    if p.lateral_kind == LATERAL_HELD:
        return x, 0.0
    if p.lateral_kind == LATERAL_FIXED:
        return x, swing_hip_left_of_hip_m + side * p.lateral_extra_width_m
    if p.lateral_kind == LATERAL_RAIBERT:
        y = swing_hip_left_of_hip_m + p.lateral_gain_s * hip_lateral_speed_mps
    else:
        d = -side * landed_ankle_left_of_hip_m - p.m2ref_heel_inset_m
        angle = (
            side * (p.m2ref_roll_offset_rad + p.m2ref_offset_gain_rad_per_m * d)
            + p.m2ref_velocity_gain_rad_per_mps * hip_lateral_speed_mps
        )
        length = p.m2ref_leg_length_m if p.m2ref_leg_length_m > 0.0 else hip_height_m
        y = swing_hip_left_of_hip_m + length * math.sin(angle)
    outward = side * y
    low, high = p.lateral_min_outward_m, p.lateral_max_outward_m
    outward = low if outward < low else high if outward > high else outward
    return x, side * outward


@numba.njit(cache=True)
def _sole_bounds(p, g, load: float, out: np.ndarray) -> None:
    """TurkeyWalking3D.ankle_torque_bounds: (pitch low, high, roll low, high) ankle torques,
    N m."""
    ankle_torque_bounds_into(
        load, g.ground_force_x_n, g.ground_force_y_n, g.ankle_roll_rad, p.sole, p.cop_margin_m, out
    )


@numba.njit(cache=True)
def _ankle_targets(p, g, load: float, vx: float, vy: float, bounds: np.ndarray) -> tuple:
    """TurkeyWalking3D._ankle_targets: the wanted (pitch, roll) torques of a stance ankle."""
    _sole_bounds(p, g, load, bounds)
    tau_p = law.ankle_speed_torque_nm(
        p.ankle_pitch_gain_nms_per_m, vx, p.desired_speed_mps, bounds[0], bounds[1]
    )
    tau_r = law.ankle_speed_torque_nm(-p.ankle_roll_gain_nms_per_m, vy, 0.0, bounds[2], bounds[3])
    return tau_p, tau_r


@numba.njit(cache=True)
def _record_cop(p, s, leg: int, tau_p: float, tau_r: float) -> None:
    """TurkeyWalking3D._record_cop: the centre of pressure the ankle torques demand."""
    g = s.legs[leg]
    fx, fy = g.ground_force_x_n, g.ground_force_y_n
    fn = g.foot_load_n
    if fn <= 0.0:
        return
    c, sn = math.cos(g.ankle_roll_rad), math.sin(g.ankle_roll_rad)
    y = -(tau_r + p.sole_below_ankle_m * fy) / fn
    lever = p.sole_below_ankle_m * c + p.ankle_roll_below_pitch_m
    s.cop_m[leg, 0] = (tau_p + y * fx * sn - lever * fx) / (fn * c + fy * sn)
    s.cop_m[leg, 1] = y


@numba.njit(cache=True)
def ground_views(p, s, q: np.ndarray, ground: np.ndarray, out: np.ndarray) -> None:
    """TurkeyWalking3D._ground_views into ``out`` (2, 4)."""
    know = int(p.terrain_knowledge)
    smooth_h = 0.0
    smooth_slope = 0.0
    if know == 2:
        smooth_h, smooth_slope = sense.smooth_ground(ground, q[0], sense.GROUND_WINDOW_M)
    yaw = s.body[0].yaw_rad
    cy, sy = math.cos(yaw), math.sin(yaw)
    for leg in range(2):
        g = s.legs[leg]
        ankle_x = q[0] + (cy * g.ankle_ahead_of_body_m - sy * g.ankle_left_of_body_m)
        a, b, c, d = sense.ground_view(
            ground,
            know,
            ankle_x,
            q[0],
            g.body_above_sole_m,
            p.sole[1],
            p.sole[0],
            p.slope_crouch_run_m,
            smooth_h,
            smooth_slope,
        )
        out[leg, 0] = a
        out[leg, 1] = b
        out[leg, 2] = c
        out[leg, 3] = d


@numba.njit(cache=True)
def _stair_foothold(
    p, s, leg: int, ground: np.ndarray, first: bool, t: float, T: float, end_x: float, hip_m: float
) -> tuple:
    """TurkeyWalking3D._stair_foothold: on stairs going up, the swing's end ``end_x`` (ahead of
    the hip, m) moved so that no corner of the sole lands within ``stair_margin_m`` of a riser
    (:func:`~biped.control.footholds.foothold_window_m`, a riser may pass under the sole's
    middle), the interval and then the landing itself (``hip_m`` the hip's x as the phase ends)
    kept from ``stair_keep_phase`` of the swing on. Returns (whether on stairs, the end, the
    sole's pitch as it lands: the chord's across an edge, else 0)."""
    land = end_x + hip_m
    if sense.smooth_ground(ground, land, sense.GROUND_WINDOW_M)[1] <= 0.0:
        return False, end_x, 0.0  # level or going down: the tick as it was
    keep = p.stair_keep_phase * T
    if first or t < keep:
        low, high = foothold_window_m(ground, land, p.sole[1], p.sole[0], p.stair_margin_m, True)
        s.foothold_m[leg, 0] = low
        s.foothold_m[leg, 1] = high
    low, high = s.foothold_m[leg, 0], s.foothold_m[leg, 1]
    shift = (low if land < low else high if land > high else land) - land
    end_x += shift
    land += shift
    on_stairs = low > -math.inf or high < math.inf
    if first or t < keep:
        s.stair_land_x_m[leg] = land
    else:
        end_x += s.stair_land_x_m[leg] - land
        land = s.stair_land_x_m[leg]
    pitch = 0.0
    if riser_between(ground, land - p.sole[1], land + p.sole[0]):
        # Across a stair's edge: the sole lands on the line from tread to tread.
        pitch = sense.sole_chord(ground, land, p.sole[1], p.sole[0])[1]
    return on_stairs, end_x, pitch


@numba.njit(cache=True)
def _stair_lift_m(p, phase: float, lift_m: float) -> float:
    """The swing floor's lift on stairs (m): at least ``stair_lift_m`` above every edge under
    and ahead of the sole until ``stair_lift_phase`` of the swing, then down to the swing's
    reach below the ground (``-end_below_sole_m``) as the phase ends."""
    held = p.stair_lift_m
    a = p.stair_lift_phase
    if phase >= a:
        held += (-p.end_below_sole_m - held) * (phase - a) / (1.0 - a)
    return held if lift_m < held else lift_m


#: The joint acceleration fed forward is bounded by this (rad/s^2): a swing's targets
#: accelerate at up to about 25 rad/s^2; a kink of the swing's floor would give one tick more.
FEEDFORWARD_MAX_ACCEL_RADPS2 = 60.0


@numba.njit(cache=True)
def inertia_feedforward(
    inertia: np.ndarray, ik: np.ndarray, dt: float, scale: float, out: np.ndarray
) -> None:
    """Add to the swing torques ``out`` (6,) ``scale`` times the leg's joint inertia
    ``inertia`` (6, 6) times the targets' acceleration: the second difference of the joint
    targets ``ik`` (3, 6) a tick apart, each bounded by :data:`FEEDFORWARD_MAX_ACCEL_RADPS2`
    (the hip yaw, held at its set point, is left out)."""
    acc = np.zeros(6)
    for j in range(1, 6):
        a = (ik[2, j] - 2.0 * ik[1, j] + ik[0, j]) / (dt * dt)
        bound = FEEDFORWARD_MAX_ACCEL_RADPS2
        acc[j] = bound if a > bound else -bound if a < -bound else a
    for j in range(1, 6):
        tau = 0.0
        for i in range(1, 6):
            tau += inertia[j, i] * acc[i]
        out[j] += scale * tau


@numba.njit(cache=True)
def swing_torques(
    p, s, leg: int, t_s: float, q: np.ndarray, v: np.ndarray, out: np.ndarray, ground: np.ndarray
) -> None:
    """TurkeyWalking3D._swing_torques: the PD torques (6,) of a leg out of SUPPORT."""
    g = s.legs[leg]
    b = s.body[0]
    yaw = b.yaw_rad
    first = s.need_start[leg] != 0
    if first:
        s.swing_start_m[leg, 0] = g.pitch_axis_ahead_of_body_m
        s.swing_start_m[leg, 1] = g.pitch_axis_left_of_body_m
        s.swing_start_m[leg, 2] = g.pitch_axis_above_body_m
        s.need_start[leg] = 0
    x0, y0, z0 = s.swing_start_m[leg, 0], s.swing_start_m[leg, 1], s.swing_start_m[leg, 2]
    t = t_s - s.left_support_s[leg]
    T = s.swing_time_s[leg]
    dt = p.dt_s
    z_end = swing_end_height_m(p.hip_height_m, p.ankle_above_sole_m, p.end_below_sole_m)
    know = int(p.terrain_knowledge)
    end_x = s.swing_end_x_m[leg]
    pitch_end = 0.0  # the sole's pitch as the swing ends (rad, toe up): level but across an edge
    on_stairs = False  # a foothold kept on stairs going up
    if know > 0:  # the swing ends on the ground the robot knows
        views = np.empty((2, 4))
        ground_views(p, s, q, ground, views)
        if know == 1:
            z_end += sense.slope_rise_m(views[1 - leg, 2], end_x) + views[1 - leg, 3]
        else:
            left_s = T - t
            hip_end = q[0] + s.v_filt_mps[0] * (left_s if left_s > 0.0 else 0.0)
            if p.has_risers > 0.0:
                hip = q[0] + s.v_filt_mps[0] * left_s if p.ground_speed_matching else hip_end
                on_stairs, end_x, pitch_end = _stair_foothold(
                    p, s, leg, ground, first, t, T, end_x, hip
                )
            under = sense.sole_chord(ground, hip_end + end_x, p.sole[1], p.sole[0])[0]
            smooth = sense.smooth_ground(ground, hip_end, sense.GROUND_WINDOW_M)[0]
            z_end += views[1 - leg, 3] + under - smooth
            if on_stairs:  # aimed short by the swing's overshoot
                end_x -= p.stair_aim_back_m
    yaw_joint = p.yaw_desired_rad - yaw
    # The hip yaw's set rate: at rest; on stairs going up the body's yaw rate turned back, so
    # that its damping holds the foot's yaw in the world, square to the risers, rather than
    # dragging it round with the body (TurkeyWalking3D._swing_torques).
    yaw_rate = -s.omega_radps[2] if on_stairs else 0.0
    R_now = s.work_rotation[0]
    R_next = s.work_rotation[1]
    R_now[:, :] = s.rotation
    predicted_rotation_into(R_now, s.omega_radps, dt, R_next)
    # On stairs the leg's inertia is fed forward: the joint targets' acceleration over the
    # phase (a third target two ticks ahead, the body's rotation predicted to first order).
    feed = on_stairs and p.stair_feedforward > 0.0 and t + 2.0 * dt <= T
    # On stairs going up the toe is kept behind a riser until above its top.
    toe_cap = math.inf
    if on_stairs:
        cy, sy = math.cos(yaw), math.sin(yaw)
        left_s = T - t
        hip_end = q[0] + s.v_filt_mps[0] * (left_s if left_s > 0.0 else 0.0)
        # The rearmost toe corner asks the rule, the foremost is held behind the face
        # (TurkeyWalking3D._swing_torques).
        spread = p.sole[2] * abs(math.sin(yaw + q[p.q_index[leg, 0]]))
        toe_cap = (
            toe_riser_cap_m(
                ground,
                q[0] + cy * g.toe_ahead_of_body_m - sy * g.toe_left_of_body_m - spread,
                q[2] + g.toe_above_body_m,
                hip_end + end_x + p.sole[0],
                p.stair_toe_clearance_m,
                p.stair_toe_gap_m,
            )
            - spread
        )
    if feed:
        predicted_rotation_into(R_now, s.omega_radps, 2.0 * dt, s.work_rotation[2])
    traj = s.work_traj
    ik = s.work_ik
    for k in range(3 if feed else 2):
        tk = t + k * dt
        yk = yaw + s.omega_radps[2] * (k * dt)
        xa, za = ankle_target(tk, T, x0, z0, end_x, z_end, p.clearance_m, p.extend_rate_mps)
        if toe_cap < math.inf:
            cap = toe_cap - p.sole[0] - (q[0] + s.v_filt_mps[0] * (tk - t))
            xa = cap if xa > cap else xa
        pitch = pitch_end * minimum_jerk(tk / T if tk < T else 1.0) if pitch_end != 0.0 else 0.0
        # On stairs going up a foot in TOE_OFF pushes off its tread: no floor lifts it yet (the
        # edge ahead would lift it by the rise at once, and the other leg carry the body alone).
        toe_off_on_stairs = on_stairs and s.leg_state[leg] == TOE_OFF
        if know == 2 and tk < T and not toe_off_on_stairs:
            # The sole above the ground under and ahead of it, by the clearance bump.
            lift = p.clearance_m * clearance_bump(tk / T) - p.end_below_sole_m
            if on_stairs:
                lift = _stair_lift_m(p, tk / T, lift)
            floor = sense.swing_floor_m(
                ground,
                q[0] + s.v_filt_mps[0] * (tk - t) + xa,
                p.sole[1],
                p.sole[0],
                p.ankle_above_sole_m,
                pitch,
                lift,
            )
            low = floor - q[2]
            za = low if za < low else za
        if p.ground_speed_matching and tk > T:
            xa -= s.v_filt_mps[0] * (tk - T)
        traj[0] = xa
        traj[1] = y0 + (s.swing_end_y_m[leg] - y0) * minimum_jerk(tk / T)
        traj[2] = za
        swing_targets_into(
            traj,
            yk,
            s.work_rotation[k],
            p.yaw_desired_rad - yk,
            p.geometry[leg],
            p.lengths_m[leg],
            s.work_hip,
            ik[k],
        )
        if pitch != 0.0:
            ik[k, 4] -= pitch  # (a positive ankle pitch turns the toe down)
    ik0, ik1 = ik[0], ik[1]
    scale = p.landing_gain_scale if s.leg_state[leg] == LANDING else 1.0
    for j in range(6):
        kp = p.kp[j] * scale if scale != 1.0 else p.kp[j]
        kd = p.kd[j] * scale if scale != 1.0 else p.kd[j]
        qj = q[p.q_index[leg, j]]
        vj = v[p.v_index[leg, j]]
        if j == 0:  # the hip yaw held at its set point
            out[0] = law.joint_pd_nm(kp, kd, yaw_joint, yaw_rate, qj, vj)
        else:
            out[j] = law.joint_pd_nm(kp, kd, ik0[j], (ik1[j] - ik0[j]) / dt, qj, vj)
    if feed:
        inertia_feedforward(p.leg_inertia[leg], ik, dt, p.stair_feedforward, out)
    if s.leg_state[leg] == TOE_OFF:
        bounds = s.work_bounds
        _sole_bounds(p, g, g.foot_load_n, bounds)
        out[4] = _within(p.toe_off_ankle_torque_nm, bounds[0], bounds[1])


@numba.njit(cache=True)
def tick_end(
    t_s: float,
    q: np.ndarray,
    v: np.ndarray,
    params_bytes: np.ndarray,
    state_bytes: np.ndarray,
    ground: np.ndarray,
) -> None:
    """Swing torques, the virtual components and the stance torques into the state's
    ``tau_nm``; arguments as :func:`tick_begin`."""
    p = params_bytes.view(PARAMS_DTYPE)[0]
    s = state_bytes.view(STATE_DTYPE)[0]
    b = s.body[0]
    tau = s.tau_nm
    lim = p.limit_nm
    light = _support_load_n(p)
    support0 = law.leg_supports(s.leg_state[0], s.legs[0].foot_load_n, light)
    support1 = law.leg_supports(s.leg_state[1], s.legs[1].foot_load_n, light)
    swing_moment = s.work_moment
    swing_moment[:] = 0.0
    t6 = s.work_t6
    for leg in range(2):
        if support0 if leg == 0 else support1:
            continue
        if s.leg_state[leg] == SUPPORT:
            for j in range(6):
                t6[j] = law.joint_damping_nm(p.kd[j], v[p.v_index[leg, j]])
        else:
            swing_torques(p, s, leg, t_s, q, v, t6, ground)
        for j in range(6):
            tau[p.act[leg, j]] = _clip(t6[j], lim[p.act[leg, j]])
        # Row j of J_rel^T ends in -a_j: the joint's axis, world axes (the hip yaw and pitch,
        # COMPENSATED_SWING_JOINTS).
        for j in (0, 2):
            for i in range(3):
                swing_moment[i] -= tau[p.act[leg, j]] * s.rows[leg, j, 3 + i]
    for leg in range(2):
        s.cop_m[leg, 0] = np.nan
        s.cop_m[leg, 1] = np.nan
    n_support = int(support0) + int(support1)
    W = s.wrench
    if n_support == 0:
        W[:] = 0.0
        return
    views = np.empty((2, 4))
    ground_views(p, s, q, ground, views)
    z = law.support_height_m(support0, support1, views[0, 1], views[1, 1])
    crouch = law.support_height_m(support0, support1, views[0, 3], views[1, 3])
    vz_set = 0.0
    if p.terrain_knowledge > 0.0:  # the ground under the body moves with it along the slope
        grade = law.support_height_m(support0, support1, views[0, 2], views[1, 2])
        vz_set = sense.slope_rise_m(grade, b.forward_speed_mps)
    roll, pitch, yaw = b.roll_rad, b.pitch_rad, b.yaw_rad
    hs, hd, hf = law.spring_damper_parts(
        p.height_stiffness_n_per_m,
        p.height_damping_ns_per_m,
        p.height_feedforward_n,
        z,
        b.vertical_speed_mps,
        p.hip_height_m - crouch,
        vz_set,
    )
    rs, rd, rf = law.spring_damper_parts(
        p.roll_stiffness_nm_per_rad,
        p.roll_damping_nms_per_rad,
        p.roll_feedforward_nm,
        roll,
        b.roll_rate_radps,
        0.0,
        0.0,
    )
    ps, pd, pf = law.spring_damper_parts(
        p.pitch_stiffness_nm_per_rad,
        p.pitch_damping_nms_per_rad,
        p.pitch_feedforward_nm,
        pitch,
        b.pitch_rate_radps,
        p.pitch_desired_rad,
        0.0,
    )
    ys, yd, yf = law.spring_damper_parts(
        p.yaw_stiffness_nm_per_rad,
        p.yaw_damping_nms_per_rad,
        p.yaw_feedforward_nm,
        yaw,
        s.omega_radps[2],
        p.yaw_desired_rad,
        0.0,
    )
    fz = hs + hd + hf
    m_roll = rs + rd + rf
    m_pitch = ps + pd + pf
    m_yaw = ys + yd + yf
    cy, sy = math.cos(yaw), math.sin(yaw)
    W[2] = fz
    W[3] = cy * m_roll - sy * m_pitch
    W[4] = sy * m_roll + cy * m_pitch
    W[5] = m_yaw
    vx, vy = b.forward_speed_mps, b.lateral_speed_mps
    bounds = s.work_bounds
    if n_support == 1:
        leg = 0 if support0 else 1
        _single_support(p, s, leg, vx, vy, swing_moment, bounds, t6)
    else:
        _double_support(p, s, vx, vy, bounds)


@numba.njit(cache=True)
def _single_support(p, s, leg, vx, vy, swing_moment, bounds, t6) -> None:
    """TurkeyWalking3D._single_support."""
    g = s.legs[leg]
    W = s.wrench
    Wl = s.work_wrench
    Wl[:] = W
    if p.compensate_swing_hip:
        for i in range(3):
            Wl[3 + i] += swing_moment[i]
    load = law.stance_load_n(g.foot_load_n, W[2])
    tau_p, tau_r = _ankle_targets(p, g, load, vx, vy, bounds)
    single_support_into(s.rows[leg], Wl, tau_p, tau_r, t6)
    W[0], W[1] = Wl[0], Wl[1]
    t6[0] = _clip(t6[0], s.yaw_cap_nm[leg])
    tau, lim = s.tau_nm, p.limit_nm
    for j in range(6):
        tau[p.act[leg, j]] = _clip(t6[j], lim[p.act[leg, j]])
    _record_cop(p, s, leg, tau[p.act[leg, 4]], tau[p.act[leg, 5]])


@numba.njit(cache=True)
def _double_support(p, s, vx, vy, bounds) -> None:
    """TurkeyWalking3D._double_support."""
    gl, gr = s.legs[0], s.legs[1]
    weight_left = law.support_weight_left(gl.foot_load_n, gr.foot_load_n)
    lead = law.leading_leg(gl.pitch_axis_ahead_of_body_m, gr.pitch_axis_ahead_of_body_m)
    wanted = np.zeros((2, 2))
    g = s.legs[lead]
    tau_p, _ = _ankle_targets(p, g, g.foot_load_n, vx, vy, bounds)
    wanted[lead, 0] = tau_p
    C_l = np.empty((2, 6))
    C_r = np.empty((2, 6))
    for r in range(2):
        for i in range(6):
            C_l[r, i] = s.rows[0, 4 + r, i]
            C_r[r, i] = s.rows[1, 4 + r, i]
    Wd = s.wrench.copy()
    Wd[0] = 0.0
    Wd[1] = 0.0
    Wl = split_wrench_spatial(C_l, C_r, Wd, weight_left, wanted[0], wanted[1], p.split_eps)
    tau, lim = s.tau_nm, p.limit_nm
    Wi = np.empty(6)
    t6 = np.empty(6)
    for leg in range(2):
        for i in range(6):
            Wi[i] = Wl[i] if leg == 0 else Wd[i] - Wl[i]
        t6[:] = np.ascontiguousarray(s.rows[leg]) @ Wi
        g = s.legs[leg]
        _sole_bounds(p, g, g.foot_load_n, bounds)
        t6[4] = _within(t6[4], bounds[0], bounds[1])
        t6[5] = _within(t6[5], bounds[2], bounds[3])
        t6[0] = _clip(t6[0], s.yaw_cap_nm[leg])
        for j in range(6):
            tau[p.act[leg, j]] = _clip(t6[j], lim[p.act[leg, j]])
        _record_cop(p, s, leg, tau[p.act[leg, 4]], tau[p.act[leg, 5]])


@numba.njit(cache=True)
def follow_and_end(
    t_s: float,
    q: np.ndarray,
    v: np.ndarray,
    params_bytes: np.ndarray,
    state_bytes: np.ndarray,
    ground: np.ndarray,
) -> None:
    """The second half of :func:`tick` again, after the caller changed the decision in the
    tick (a :data:`REDECIDE`): the per-tick swing update of :func:`_update_swings`, then
    :func:`tick_end`, so that a swing holding that decision holds the new one from this tick,
    as the Python tick has it."""
    p = params_bytes.view(PARAMS_DTYPE)[0]
    if p.capture_point or p.following:
        _update_swings(p, state_bytes.view(STATE_DTYPE)[0])
    tick_end(t_s, q, v, params_bytes, state_bytes, ground)


@numba.njit(cache=True)
def tick(
    t_s: float,
    q: np.ndarray,
    v: np.ndarray,
    point_force_n: np.ndarray,
    params_bytes: np.ndarray,
    state_bytes: np.ndarray,
    ground: np.ndarray,
) -> int:
    """A whole tick (:func:`tick_begin`, the per-tick swing update of :func:`_update_swings`
    when ``capture_point`` or ``following`` is set, :func:`tick_end`); returns what
    :func:`tick_begin` returns."""
    landed = tick_begin(t_s, q, v, point_force_n, params_bytes, state_bytes, ground)
    p = params_bytes.view(PARAMS_DTYPE)[0]
    if p.capture_point or p.following:
        _update_swings(p, state_bytes.view(STATE_DTYPE)[0])
    tick_end(t_s, q, v, params_bytes, state_bytes, ground)
    return landed
