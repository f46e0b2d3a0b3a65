"""Turkey Walking of a 3D biped (M2's structure), the sagittal and the frontal plane decoupled.

The same design as the planar :mod:`biped.control.turkey`, with the frontal plane added:

- The per-leg gait state machine of :mod:`biped.control.gait`, the swing profile of
  :mod:`biped.control.swing` (in x and z, and its minimum-jerk phase in y), the virtual
  components of :mod:`biped.control.components`, the sole-rectangle centre-of-pressure bound of
  :mod:`biped.control.spatial_leg` and the placement policies of :mod:`biped.control.placement`
  and :mod:`biped.control.lateral_placement`.
- Sagittal: height by a vertical spring-damper with the weight as feed-forward, body pitch by a
  rotational spring-damper, speed by foot placement plus the stance ankle's pitch torque
  ``B_a (v_x - v_d)``, bounded by the sole's length.
- Frontal: body roll by a rotational spring-damper, the stance ankle's roll torque
  ``-B_y v_y`` bounded by the sole's width, and the lateral swing placement.
- Yaw: a rotational spring-damper about z; its moment reaches the ground mostly through the
  stance hip's yaw joint.
- The sensors are read by :class:`~biped.control.spatial_leg.LegPairSensing` (one Numba call:
  the body's attitude and velocity, each leg's geometry and load as named fields, and each leg's
  ``J_rel^T``). The "ankle" of this controller is the ankle pitch axis's point (the ankle pitch
  joint's origin): the swing plans it, the state machine and the placement policy read it.
- The body wrench ``W = (F, M)`` (world axes, at the body origin) becomes stance-leg torques
  through ``tau = J_rel^T W`` (:func:`biped.control.spatial_leg.sense_into`'s rows, equal to
  :class:`~biped.control.vmc.FrameVMC`). In single support the controller commands ``F_z`` and
  ``M`` and the two ankle torques; ``F_x`` and ``F_y`` follow from the two ankle rows
  (:func:`~biped.control.spatial_leg.single_support_into`). In double support the wrench is
  shared between the legs so that each ankle comes closest to its wanted torques
  (:func:`split_wrench_spatial`).
- The swing leg tracks its ankle trajectory (relative to the body origin, in the heading frame)
  through :func:`~biped.control.spatial_leg.swing_ik_rotation_into` with the sole level and the
  foot's heading held, by joint PD; its hip torques are taken off the stance leg's moment, so
  that the body feels only the virtual components.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import NamedTuple

import numpy as np

from biped.control import turkey3d_kernel as kernel
from biped.control.components import LinearSpringDamper, RotationalSpringDamper
from biped.control.double_support import split_wrench_spatial
from biped.control.footholds import has_risers
from biped.control.footholds import python as foothold
from biped.control.gait import GaitParameters, LegState
from biped.control.lateral_placement import (
    FixedLateral,
    FollowingPlacement,
    InstantaneousCapturePoint,
    M2ReferenceLateral,
    RaibertLateral,
    SpatialPlacement,
)
from biped.control.placement import (
    FixedPlacement,
    FootPlacementPolicy,
    RaibertPlacement,
    SwingParameters,
    TouchdownState,
)
from biped.control.spatial_leg import (
    LegPairSensing,
    SoleRectangle,
    ankle_torque_bounds_into,
    single_support_into,
)
from biped.control.swing import ankle_target, clearance_bump, minimum_jerk, swing_end_height_m
from biped.control.terrain_sense import GROUND_WINDOW_M
from biped.control.terrain_sense import python as sense
from biped.control.turkey3d_kernel import (
    base_motion_into,
    inertia_feedforward,
    predicted_rotation_into,
    swing_targets_into,
    yaw_friction_cap_nm,
)
from biped.control.turkey_core import SIDES, GaitSignals, TurkeyWalkingCore
from biped.control.turkey_laws import python as law
from biped.dynamics.terrain import Terrain
from biped.robots.build import GRAVITY_MPS2
from biped.robots.robot import Robot
from biped.robots.specs import M2Spec

_kernel_tick = kernel.tick
#: M2's weight (N), the height spring's feed-forward.
M2_WEIGHT_N = 24.94 * GRAVITY_MPS2
#: M2's gait thresholds: IHMC's M2 leaves SUPPORT once the heel carries less than 100 N (of a
#: 242 N robot) after at least 0.2 s. The planar 20 N kept M2's trailing heel loaded for up to
#: 0.5 s of double support, in which the frontal pendulum stalls and the sway drifts on.
M2_GAIT = GaitParameters(toe_off_heel_force_n=100.0, min_support_time_s=0.2)
#: Joints of one leg, body to foot.
LEG_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
#: The swing hip joints whose torque the stance leg takes over (yaw, pitch; not roll: measured,
#: taking over the swing hip's roll torque cancels the frontal pendulum's push on the body).
COMPENSATED_SWING_JOINTS = (0, 2)


class SpatialTick(NamedTuple):
    """What the Python tick sensed this tick (its :class:`~biped.control.turkey_core.
    TurkeyRobot` methods' ``tick``).

    Attributes
    ----------
    geo : numpy.ndarray
        (2,) the legs' :data:`~biped.control.spatial_leg.LEG_STATE_DTYPE` records.
    rows : numpy.ndarray
        (2, 6, 6) each leg's ``J_rel^T`` (:func:`~biped.control.spatial_leg.sense_into`).
    base_m : numpy.ndarray
        (3,) the body origin's position (m).
    vx_mps, vy_mps : float
        The filtered forward and lateral body speed that the policy sees (m/s).
    roll_rad, roll_rate_radps, pitch_rad, yaw_rad : float
        The body's attitude (rad) and roll rate (rad/s).
    rotation : numpy.ndarray
        (3, 3) the body's rotation.
    omega_radps : numpy.ndarray
        (3,) its angular velocity, world axes (rad/s).
    """

    geo: np.ndarray
    rows: np.ndarray
    base_m: np.ndarray
    vx_mps: float
    vy_mps: float
    roll_rad: float
    roll_rate_radps: float
    pitch_rad: float
    yaw_rad: float
    rotation: np.ndarray
    omega_radps: np.ndarray


@dataclass(frozen=True)
class SwingGains3D:
    """Joint PD gains of the 3D swing leg and the shape of its trajectory.

    The foot is light about its roll axis (6e-4 kg m^2): with the 1 ms zero-order-hold period the
    ankle roll damping must keep ``kd T / I`` well below 2.

    Attributes
    ----------
    kp_nm_per_rad, kd_nms_per_rad : tuple of float
        (6,) PD gains of hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll. The hip
        yaw is soft and well damped, as IHMC's M2 swing (9.2 N m/rad, 5.7 N m s/rad): its
        torque reacts on the body, and only the stance foot's friction holds the body's yaw
        (at 40/1.5 the swing's reaction saturated the stance yaw at every step).
    clearance_m : float
        Height of the clearance bump at mid-swing (m).
    end_below_sole_m : float
        The trajectory ends this far below the standing sole height (m).
    extend_rate_mps : float
        After the phase, the ankle target descends at this rate until touchdown (m/s).
    landing_gain_scale : float
        The PD gains are scaled by this in LANDING, while the leg reaches for the ground: a
        compliant leg meets the ground more softly than a stiff one (a 6.4 kg leg landing under
        the full gains reached two body weights).
    """

    kp_nm_per_rad: tuple[float, ...] = (9.2, 600.0, 600.0, 300.0, 20.0, 4.0)
    kd_nms_per_rad: tuple[float, ...] = (5.7, 30.0, 30.0, 12.0, 0.5, 0.15)
    clearance_m: float = 0.06
    end_below_sole_m: float = 0.01
    extend_rate_mps: float = 0.3
    landing_gain_scale: float = 0.25

    def __post_init__(self) -> None:
        for name in ("kp_nm_per_rad", "kd_nms_per_rad"):
            gains = getattr(self, name)
            if len(gains) != 6 or not all(math.isfinite(g) and g >= 0.0 for g in gains):
                raise ValueError(
                    f"SwingGains3D.{name} must be six non-negative finite numbers, got {gains!r}"
                )
        for name in ("clearance_m", "end_below_sole_m", "extend_rate_mps", "landing_gain_scale"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"SwingGains3D.{name} must be non-negative, got {value!r}")


#: The posture the swing leg's joint inertia is taken at (rad): hip pitch, knee, ankle pitch
#: of M2's standing start, the knee bent as through most of a swing.
NOMINAL_SWING_POSTURE_RAD = (-0.33, 0.65, -0.33)


def leg_joint_inertia(robot: Robot, side: str) -> np.ndarray:
    """The joint-space inertia (6, 6) of the ``side`` leg's joints (hip yaw, hip roll, hip
    pitch, knee, ankle pitch, ankle roll; kg m^2): their block of the mass matrix (Pinocchio's
    CRBA) at :data:`NOMINAL_SWING_POSTURE_RAD`, the body held still."""
    import pinocchio as pin

    model = robot.model
    q = pin.neutral(model)
    joints = ("hip_pitch", "knee", "ankle_pitch")
    for name, angle in zip(joints, NOMINAL_SWING_POSTURE_RAD, strict=True):
        q[robot.joint_q_index(f"{side}_{name}")] = angle
    M = pin.crba(model, model.createData(), q)
    i = robot.joint_v_index(f"{side}_hip_yaw")
    return np.array(M[i : i + 6, i : i + 6])


@dataclass(frozen=True)
class Turkey3DParameters:
    """Gains and set points of 3D Turkey Walking.

    Attributes
    ----------
    desired_speed_mps : float
        v_d, forward (m/s).
    hip_height_m : float
        z_d, body origin above the stance sole (m): M2's straight-leg 0.966 m less a knee bend.
    height : LinearSpringDamper
        Vertical spring-damper; its feed-forward is the weight (N).
    pitch, roll, yaw : RotationalSpringDamper
        Body attitude spring-dampers (IHMC's M2: 100/20, 200/20, 30/4; here pitch 150/20 and
        yaw 60/8, which held the heading best of those tried).
    pitch_desired_rad, yaw_desired_rad : float
        Set points (rad); the roll set point is 0.
    ankle_pitch_gain_nms_per_m : float
        B_a of the stance ankle's pitch torque ``B_a (v_x - v_d)`` (N m per m/s).
    ankle_roll_gain_nms_per_m : float
        B_y of the stance ankle's roll torque ``-B_y v_y`` (N m per m/s): the centre of pressure
        moves under the sway, as IHMC's M2 stance ankle roll does (there about 100 N m per m/s,
        bounded by the sole); foot placement alone lets a sway grow within a stance.
    cop_margin_m : float
        The centre of pressure stays this far inside the sole (m).
    toe_off_ankle_torque_nm : float
        Push-off torque of the ankle in TOE_OFF, clipped to the foot (N m).
    gait : GaitParameters
        State machine thresholds; :data:`M2_GAIT` by default.
    swing : SwingGains3D
        Swing-leg PD and trajectory shape.
    compensate_swing_hip : bool
        Add the swing hip's yaw and pitch moments on the body to the stance leg's
        (:data:`COMPENSATED_SWING_JOINTS`).
    split_eps : float
        Tie-break weight of the double-support split (m^2).
    support_load_n : float
        A SUPPORT leg takes part in the wrench only while its foot carries more than this (N);
        the other leg leaves SUPPORT only while this one carries more than that.
    yaw_friction_m : float
        With ``yaw_friction_coefficient`` 0: a stance hip's yaw torque is clipped to this times
        its foot's load (N m per N): beyond what friction holds about the vertical, the foot
        would spin on the ground.
    yaw_friction_coefficient : float
        When positive, the stance hip's yaw torque is clipped instead to what the foot's contact
        points hold by friction about their centre of pressure, ``mu sum_i N_i |r_i - r_cop|``,
        with this ``mu`` (the simulator's is 0.7; less leaves a margin for the points' share of
        the horizontal force). A flat foot holds 0.078 m times its load at mu 0.7, a foot on its
        toe edge 0.031 m: a fixed lever must take the toe's value everywhere.
    velocity_filter_s : float
        Time constant of the low-pass filter on the body velocity that the placement policy
        sees (s): a heavy leg's touchdown jolts the body origin's velocity for a few ms.
    ground_speed_matching : bool
        After the swing phase, move the ankle target back at the body's speed, so that the foot
        lands with little speed over the ground.
    slope_crouch_run_m : float
        With terrain knowledge, the hip is held ``|tan s|`` times this lower on a slope ``s``
        (m; :func:`~biped.control.terrain_sense.slope_crouch_m`).
    stair_margin_m, stair_keep_phase, stair_aim_back_m : float
        On stairs going up (``terrain_knowledge`` ``"next-step"``, a riser near the landing,
        the ground's smoothed slope there rising; :meth:`TurkeyWalking3D._stair_foothold`): no
        corner of the sole lands within ``stair_margin_m`` of a riser (m; a riser may pass under
        the sole's middle, the sole then pitched to the chord from tread to tread); the
        foothold's interval and the landing itself are kept from ``stair_keep_phase`` of the
        swing on; the swing's end is aimed ``stair_aim_back_m`` short of the landing (m; 0
        since the leg's inertia is fed forward, ``stair_feedforward``: before, the swing
        landed 2-7 cm past its place and was aimed 3 cm short).
    stair_lift_m, stair_lift_phase : float
        There, the swing's floor keeps the sole at least ``stair_lift_m`` above every edge under
        and ahead of it (m) until ``stair_lift_phase`` of the swing, then reaches down to the
        swing's end. Not in TOE_OFF: the trailing foot pushes off its tread first (the edge
        ahead of its toe would lift it by the rise at once; since s24).
    stair_support_load_n : float
        On a terrain with risers known with ``"next-step"``, ``support_load_n`` is this (N): a
        foot landed on one edge carries a few newtons, and must take part in the wrench (and
        let the other leg leave) rather than hang under joint damping.
    stair_feedforward : float
        On stairs going up, the swing's joint PD is given this times the leg's joint inertia
        (:func:`leg_joint_inertia`) times its targets' acceleration over the phase (0: none;
        :func:`~biped.control.turkey3d_kernel.inertia_feedforward`): the PD alone, with only
        the targets' rate fed forward, lagged the swing by 4-5 cm at mid-swing and landed the
        ankle 2.5-5.6 cm past its target; with 0.7 of the inertia, 0.5-2.4 cm (measured, 3 cm
        / 0.3 m stairs up; 0.7 walks more drawn courses than 0.5, 0.6, 0.8 or 1: the body is
        not held still, and with it free the hip pitch's inertia is 0.54 of the block).
    stair_toe_clearance_m, stair_toe_gap_m : float
        On stairs going up, while the swing foot's toe (sensed: the toe edge's middle) is less
        than ``stair_toe_clearance_m`` above the top of a riser between it and where it lands,
        the ankle's target is held so that the toe's stays ``stair_toe_gap_m`` behind that
        riser's face (m; :func:`~biped.control.footholds.toe_riser_cap_m`), in TOE_OFF too (the
        target does not run on while the toe pushes off): the toe rises past the riser's top
        edge before it reaches it. Since s26's riser contact (a toe against a face is pushed
        back through it, not lifted onto the tread): a toe that left its tread 1-3 cm behind
        the next riser, pitched toe-down by its push-off, reached the face 2 cm below its top,
        caught there and fell (3 cm / 0.3 m stairs up, 5.6 s).
    """

    desired_speed_mps: float = 0.5
    hip_height_m: float = 0.92
    height: LinearSpringDamper = field(
        default_factory=lambda: LinearSpringDamper(3000.0, 300.0, M2_WEIGHT_N)
    )
    pitch: RotationalSpringDamper = field(
        default_factory=lambda: RotationalSpringDamper(150.0, 20.0)
    )
    roll: RotationalSpringDamper = field(
        default_factory=lambda: RotationalSpringDamper(200.0, 20.0)
    )
    yaw: RotationalSpringDamper = field(default_factory=lambda: RotationalSpringDamper(60.0, 8.0))
    pitch_desired_rad: float = 0.0
    yaw_desired_rad: float = 0.0
    ankle_pitch_gain_nms_per_m: float = 60.0
    ankle_roll_gain_nms_per_m: float = 40.0
    cop_margin_m: float = 0.01
    toe_off_ankle_torque_nm: float = 10.0
    gait: GaitParameters = field(default_factory=lambda: M2_GAIT)
    swing: SwingGains3D = field(default_factory=SwingGains3D)
    compensate_swing_hip: bool = True
    split_eps: float = 1.0
    support_load_n: float = 5.0
    yaw_friction_m: float = 0.03
    yaw_friction_coefficient: float = 0.4
    velocity_filter_s: float = 0.05
    ground_speed_matching: bool = True
    slope_crouch_run_m: float = 0.25
    stair_margin_m: float = 0.03
    stair_keep_phase: float = 0.5
    stair_aim_back_m: float = 0.0
    stair_lift_m: float = 0.015
    stair_lift_phase: float = 0.85
    stair_support_load_n: float = 1.0
    stair_feedforward: float = 0.7
    stair_toe_clearance_m: float = 0.01
    stair_toe_gap_m: float = 0.01

    def __post_init__(self) -> None:
        for name in (
            "desired_speed_mps",
            "pitch_desired_rad",
            "yaw_desired_rad",
            "toe_off_ankle_torque_nm",
        ):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise ValueError(f"Turkey3DParameters.{name} must be finite, got {value!r}")
        for name in (
            "ankle_pitch_gain_nms_per_m",
            "ankle_roll_gain_nms_per_m",
            "cop_margin_m",
            "split_eps",
            "support_load_n",
            "velocity_filter_s",
            "yaw_friction_m",
            "yaw_friction_coefficient",
            "stair_margin_m",
            "stair_keep_phase",
            "stair_aim_back_m",
            "stair_lift_m",
            "stair_support_load_n",
            "stair_feedforward",
            "stair_toe_clearance_m",
            "stair_toe_gap_m",
        ):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
                raise ValueError(f"Turkey3DParameters.{name} must be non-negative, got {value!r}")
        if not 0.5 < self.hip_height_m < 1.0:
            raise ValueError(
                f"Turkey3DParameters.hip_height_m must be in (0.5, 1.0) m, got {self.hip_height_m}"
            )
        if not 0.0 < self.stair_lift_phase < 1.0:
            raise ValueError(
                "Turkey3DParameters.stair_lift_phase must be in (0, 1), got "
                f"{self.stair_lift_phase!r}"
            )


class TurkeyWalking3D(TurkeyWalkingCore):
    """The Turkey Walking controller of a 3D biped of M2's structure.

    The skeleton (gait clocks, touchdowns, the placement policy) is
    :class:`~biped.control.turkey_core.TurkeyWalkingCore`'s; this class adds the 3D robot's
    :class:`~biped.control.turkey_core.TurkeyRobot` methods: the ``J_rel^T`` stance transform,
    the spatial swing IK with the sole level and the sole rectangle's centre-of-pressure bound,
    and the frontal plane's pieces (roll, yaw, the lateral placement, the friction yaw cap).

    Parameters
    ----------
    robot : Robot
        A 3D robot built from an :class:`~biped.robots.specs.M2Spec`.
    params : Turkey3DParameters
        Gains and set points.
    placement : FootPlacementPolicy, optional
        Chooses each swing in both planes; by default a fixed step under the hip.
    control_period_s : float
        The tick (s); the swing targets' rates are differenced over it.
    fast : bool
        Run the tick in Numba (:mod:`biped.control.turkey3d_kernel`, one call per tick, the
        policy asked from Python at touchdowns only); False runs the methods of this class, the
        readable twin that the tests hold the kernel to.
    terrain : Terrain, optional
        The ground the robot walks on (its profile in x), as far as ``terrain_knowledge`` lets
        the tick read it.
    terrain_knowledge : str
        What the tick knows of ``terrain``
        (:data:`~biped.control.terrain_sense.TERRAIN_KNOWLEDGE`): as Spring Flamingo's tick
        (:mod:`biped.control.terrain_sense`) for the height spring, the swing's end and its
        floor; the sole stays level in the swing (its centre-of-pressure bound is the foot's
        frame's already).
    known_ground_rad : callable, optional
        What a placement policy is told of the ground: at each decision the
        :class:`~biped.control.placement.TouchdownState`'s ``ground_slope_rad`` is
        ``known_ground_rad(x_m)``, ``x_m`` the world x of the stance foot's ankle pitch axis
        (the learner's terrain knowledge: :func:`biped.tasks.twrl.known_ground_rad`). None (the
        default): 0, the policy told nothing. The tick itself does not read it
        (``terrain_knowledge`` is the tick's); an attribute, so a walk may set its own.

    Attributes
    ----------
    leg_state : list of LegState
        The left (0) and right (1) leg's state.
    touchdowns : list of TouchdownState
        Every touchdown so far.
    steps : int
        Touchdowns so far.
    swing_params : SwingParameters
        The policy's last decision: the next swing.
    swing_of_leg : list of SwingParameters
        The swing each leg follows (or last followed).
    tau_nm : numpy.ndarray
        (n_act,) the last tick's joint torques (N m).
    wrench : numpy.ndarray
        (6,) the last body wrench (F, M), world axes at the body origin.
    cop_m : numpy.ndarray
        (2, 2) the centre of pressure each stance foot's last ankle torques demand, in the sole
        frame (x forward, y left, from below the ankle; m); NaN for a leg not in stance.
    """

    def __init__(
        self,
        robot: Robot,
        params: Turkey3DParameters | None = None,
        placement: FootPlacementPolicy | None = None,
        control_period_s: float = 1e-3,
        fast: bool = True,
        terrain: Terrain | None = None,
        terrain_knowledge: str = "none",
        known_ground_rad: Callable[[float], float] | None = None,
    ) -> None:
        if robot.planar or not isinstance(robot.spec, M2Spec):
            raise ValueError(f"TurkeyWalking3D needs a 3D M2-like robot, got {robot.name!r}")
        self._set_ground(terrain, terrain_knowledge)
        self.known_ground_rad = known_ground_rad
        spec = robot.spec
        self.robot = robot
        self.dt_s = float(control_period_s)
        self._placement = (
            placement
            if placement is not None
            else SpatialPlacement(FixedPlacement(0.1, 0.35), FixedLateral())
        )
        self.sensing = LegPairSensing(robot)
        self.hip_half_m = float(spec.hip_spacing_half_m)
        self.mass_kg = robot.total_mass_kg
        self.ankle_above_sole_m = spec.ankle_roll_below_pitch_m + spec.sole_below_ankle_m
        names = robot.actuated_joints
        self._act = [[names.index(f"{s}_{j}") for j in LEG_JOINTS] for s in SIDES]
        self._q_leg = [robot.joint_q_index(f"{s}_hip_yaw") for s in SIDES]
        self._v_leg = [robot.joint_v_index(f"{s}_hip_yaw") for s in SIDES]
        self._points = [list(robot.contact_points_of(s)) for s in SIDES]
        self._limit = robot.torque_limit_nm.copy()
        #: Each foot's contact points in the sole plane (n, 2), for the friction torque.
        self._point_xy = [
            np.array([robot.contact_points[i].local_position_m[:2] for i in self._points[k]])
            for k in range(2)
        ]
        self._yaw_cap_nm = [0.0, 0.0]
        self.fast = bool(fast)
        sensing = self.sensing
        shape = (len(names), sensing.foot_points.shape[1], sensing.heel_points.shape[1])
        if shape != (kernel.N_ACTUATED, kernel.N_FOOT_POINTS, kernel.N_HEEL_POINTS):
            raise ValueError(
                f"robot {robot.name!r}: {shape[0]} actuated joints, {shape[1]} contact points "
                f"per foot, {shape[2]} at the heel; TurkeyWalking3D's kernel needs M2's 12, 4, 2"
            )
        self._P = np.zeros(1, kernel.PARAMS_DTYPE)
        self._S = np.zeros(1, kernel.STATE_DTYPE)
        # The kernel's arguments: the records' bytes.
        self._P_bytes = self._P.view(np.uint8)
        self._S_bytes = self._S.view(np.uint8)
        # Both ticks write their outputs here, so that these stay the same arrays.
        self.tau_nm = self._S["tau_nm"][0]
        self.wrench = self._S["wrench"][0]
        self.cop_m = self._S["cop_m"][0]
        self._R = np.zeros((3, 3))
        self._omega = np.zeros(3)
        self._R_next = np.zeros((3, 3))
        self._ik0 = np.zeros(6)
        self._ik1 = np.zeros(6)
        self._t6 = np.zeros(6)
        self._hip = np.zeros(3)
        self._sole = SoleRectangle.from_spec(spec).array
        #: Each leg's joint inertia (2, 6, 6), fed forward in the swing on stairs.
        self._leg_inertia = np.stack([leg_joint_inertia(robot, side) for side in SIDES])
        self._ik2 = np.zeros(6)
        self._R_next2 = np.zeros((3, 3))
        self._toe_m, self._heel_m = float(self._sole[0]), float(self._sole[1])
        self._bounds = np.zeros(4)
        self.params = params if params is not None else Turkey3DParameters()
        self.reset()

    # -- parameters ------------------------------------------------------------------------------

    @property
    def placement(self) -> FootPlacementPolicy:
        """The foot-placement policy; a new one takes effect at the next decision."""
        return self._placement

    @placement.setter
    def placement(self, placement: FootPlacementPolicy) -> None:
        self._placement = placement
        self._pack_kernel_params()

    @property
    def params(self) -> Turkey3DParameters:
        """Gains and set points; assigning new ones takes effect at the next tick."""
        return self._params

    @params.setter
    def params(self, params: Turkey3DParameters) -> None:
        room = min(self._sole[0], self._sole[1], self._sole[2])
        if params.cop_margin_m >= room:
            raise ValueError(
                f"Turkey3DParameters.cop_margin_m = {params.cop_margin_m} m leaves no room on "
                f"the sole (less than {room} m)"
            )
        self._params = params
        self._kp = np.array(params.swing.kp_nm_per_rad)
        self._kd = np.array(params.swing.kd_nms_per_rad)
        self._pack_kernel_params()

    def _pack_kernel_params(self) -> None:
        """The kernel's parameter record from the params, the robot and the placement."""
        P = self.params
        p = self._P[0]
        spec = self.robot.spec
        sensing = self.sensing
        scalars = {
            "dt_s": self.dt_s,
            "desired_speed_mps": P.desired_speed_mps,
            "hip_height_m": P.hip_height_m,
            "height_stiffness_n_per_m": P.height.stiffness_n_per_m,
            "height_damping_ns_per_m": P.height.damping_ns_per_m,
            "height_feedforward_n": P.height.feedforward_n,
            "pitch_desired_rad": P.pitch_desired_rad,
            "yaw_desired_rad": P.yaw_desired_rad,
            "ankle_pitch_gain_nms_per_m": P.ankle_pitch_gain_nms_per_m,
            "ankle_roll_gain_nms_per_m": P.ankle_roll_gain_nms_per_m,
            "cop_margin_m": P.cop_margin_m,
            "toe_off_ankle_torque_nm": P.toe_off_ankle_torque_nm,
            "split_eps": P.split_eps,
            "support_load_n": P.support_load_n,
            "yaw_friction_m": P.yaw_friction_m,
            "yaw_friction_coefficient": P.yaw_friction_coefficient,
            "velocity_filter_s": P.velocity_filter_s,
            "clearance_m": P.swing.clearance_m,
            "end_below_sole_m": P.swing.end_below_sole_m,
            "extend_rate_mps": P.swing.extend_rate_mps,
            "landing_gain_scale": P.swing.landing_gain_scale,
            "ankle_above_sole_m": self.ankle_above_sole_m,
            "sole_below_ankle_m": spec.sole_below_ankle_m,
            "ankle_roll_below_pitch_m": spec.ankle_roll_below_pitch_m,
            "hip_half_m": self.hip_half_m,
            "com_lever_m": spec.body_mass_kg * spec.body_com_above_hip_m / self.mass_kg,
            "terrain_knowledge": float(self._know),
            "slope_crouch_run_m": P.slope_crouch_run_m,
            "has_risers": float(has_risers(self._ground)),
            "stair_margin_m": P.stair_margin_m,
            "stair_keep_phase": P.stair_keep_phase,
            "stair_aim_back_m": P.stair_aim_back_m,
            "stair_lift_m": P.stair_lift_m,
            "stair_lift_phase": P.stair_lift_phase,
            "stair_support_load_n": P.stair_support_load_n,
            "stair_feedforward": P.stair_feedforward,
            "stair_toe_clearance_m": P.stair_toe_clearance_m,
            "stair_toe_gap_m": P.stair_toe_gap_m,
        }
        for name in ("pitch", "roll", "yaw"):
            component = getattr(P, name)
            scalars[f"{name}_stiffness_nm_per_rad"] = component.stiffness_nm_per_rad
            scalars[f"{name}_damping_nms_per_rad"] = component.damping_nms_per_rad
            scalars[f"{name}_feedforward_nm"] = component.feedforward_nm
        # The capture point runs inside the kernel; any other per-tick policy from Python.
        icp = self.placement if type(self.placement) is InstantaneousCapturePoint else None
        p["capture_point"] = icp is not None
        following = self._kernel_following(scalars, p)
        p["following"] = following
        p["sagittal_held"] = following and bool(p["sagittal_held"])
        #: The kernel follows the body through the swing itself (no Python per tick).
        self._kernel_follows = icp is not None or following
        #: ... holding a part of the policy's decision, which a decision in the tick changes.
        self._kernel_holds = following and (
            bool(p["sagittal_held"])
            or int(p["lateral_kind"]) == kernel.LATERAL_HELD
            or bool(p["sagittal_correction"])
            or bool(p["lateral_correction"])
        )
        update = getattr(self.placement, "update", None)
        self._python_update = None if self._kernel_follows else update
        if icp is not None:
            for name in (
                "stance_time_s",
                "swing_time_s",
                "gain_s",
                "half_width_m",
                "min_end_m",
                "max_end_m",
                "min_outward_m",
                "max_outward_m",
                "min_separation_m",
                "line_time_constant_s",
                "max_line_speed_mps",
            ):
                scalars[f"icp_{name}"] = getattr(icp, name)
        for name, value in scalars.items():
            p[name] = value
        p["compensate_swing_hip"] = P.compensate_swing_hip
        p["ground_speed_matching"] = P.ground_speed_matching
        p["gait_thresholds"] = P.gait.thresholds
        p["kp"] = self._kp
        p["kd"] = self._kd
        p["limit_nm"] = self._limit
        p["act"] = np.array(self._act)
        p["q_index"] = sensing.q_index
        p["v_index"] = np.stack([leg.v_index for leg in sensing.legs])
        p["geometry"] = sensing.geometry
        p["lengths_m"] = np.stack([leg.lengths_m for leg in sensing.legs])
        p["axes"] = sensing.axes
        p["quat_index"] = sensing.quat_index
        p["foot_points"] = sensing.foot_points
        p["heel_points"] = sensing.heel_points
        p["point_xy_m"] = np.stack(self._point_xy)
        p["sole"] = self._sole
        p["leg_inertia"] = self._leg_inertia

    # -- episode ---------------------------------------------------------------------------------

    def reset(self, t_s: float = 0.0, first_swing: str = "right") -> None:
        """Start a walk at ``t_s``: the ``first_swing`` leg begins its swing, the other supports."""
        swing = self._reset_gait(t_s, first_swing, 0.4)
        self._swing_start = np.zeros((2, 3))
        #: On stairs (``"next-step"``): each swing's ankle interval and landing (world x, m).
        self._foothold = np.zeros((2, 2))
        self._stair_land_x_m = np.zeros(2)
        P = self.params
        hip_y = (1.0 if swing == 0 else -1.0) * self.hip_half_m
        td = TouchdownState(
            t_s=t_s,
            hip_speed_mps=P.desired_speed_mps,
            hip_height_m=P.hip_height_m,
            landed_ankle_ahead_of_hip_m=0.0,
            step_length_m=0.0,
            last_stance_time_s=self._last_stance_time_s,
            desired_speed_mps=P.desired_speed_mps,
            step_mean_speed_mps=P.desired_speed_mps,
            landed_ankle_left_of_hip_m=-hip_y,
            swing_hip_left_of_hip_m=hip_y,
        )
        self._first_decision(td)
        #: The leg the last decision was made for (the leg that swings next).
        self._decided_for_leg = swing
        self.wrench[:] = 0.0
        self.cop_m[:] = np.nan
        self._v_filt: list[float] | None = None
        self._line_origin: tuple[float, float] | None = None
        self._lateral_offset_m = 0.0
        self._reset_kernel_state(t_s, swing)

    def _reset_kernel_state(self, t_s: float, swing: int) -> None:
        """The kernel's state record as :meth:`reset` leaves the Python tick's attributes."""
        S = self._S
        S[0] = np.zeros((), S.dtype)
        st = S[0]
        st["leg_state"] = [int(x) for x in self._leg_state]
        for name in ("entered_s", "left_support_s", "support_since_s"):
            st[name] = t_s
        st["last_stance_time_s"] = self._last_stance_time_s
        st["last_td_t_s"] = t_s
        st["decided_for_leg"] = swing
        st["need_start"][swing] = 1
        for leg in (0, 1):
            self._write_swing(leg, self.swing_params)
        self._write_next_swing(self.swing_params)
        st["cop_m"] = np.nan

    def _kernel_following(self, scalars: dict, p) -> bool:
        """Whether the placement is one the kernel follows itself, and if so, put its fields in
        ``scalars`` and its lateral kind in ``p``: a FollowingPlacement of Raibert's sagittal
        rule and a fixed, Raibert-on-the-speed-now or reference M2 lateral rule (exactly these
        classes), or a placement whose ``followed_rules()`` names such rules for some of its
        planes and None for the others, whose part of each decision it holds through the swing
        (:meth:`biped.tasks.planes.FollowingPlanePlacement.followed_rules`)."""
        policy = self.placement
        p["sagittal_held"] = False
        corrected_planes = getattr(policy, "corrected_planes", None)
        corrected = corrected_planes() if corrected_planes is not None else (False, False)
        p["sagittal_correction"], p["lateral_correction"] = corrected
        if type(policy) is FollowingPlacement:
            sagittal, lateral = policy.sagittal, policy.lateral
        else:
            followed_rules = getattr(policy, "followed_rules", None)
            rules = followed_rules() if followed_rules is not None else None
            if rules is None:
                return False
            sagittal, lateral = rules
        if sagittal is None:
            p["sagittal_held"] = True
        elif type(sagittal) is not RaibertPlacement:
            return False
        if lateral is None:
            p["lateral_kind"] = kernel.LATERAL_HELD
        elif type(lateral) is FixedLateral:
            p["lateral_kind"] = kernel.LATERAL_FIXED
            scalars["lateral_extra_width_m"] = lateral.extra_width_m
        elif type(lateral) is RaibertLateral and not lateral.use_step_mean_speed:
            p["lateral_kind"] = kernel.LATERAL_RAIBERT
            scalars["lateral_gain_s"] = lateral.gain_s
        elif type(lateral) is M2ReferenceLateral:
            p["lateral_kind"] = kernel.LATERAL_M2_REFERENCE
            scalars["m2ref_velocity_gain_rad_per_mps"] = lateral.velocity_gain_rad_per_mps
            scalars["m2ref_offset_gain_rad_per_m"] = lateral.stance_offset_gain_rad_per_m
            scalars["m2ref_roll_offset_rad"] = lateral.roll_offset_rad
            scalars["m2ref_leg_length_m"] = lateral.leg_length_m
            scalars["m2ref_heel_inset_m"] = lateral.heel_inset_m
        else:
            return False
        if lateral is not None and p["lateral_kind"] != kernel.LATERAL_FIXED:
            scalars["lateral_min_outward_m"] = lateral.min_outward_m
            scalars["lateral_max_outward_m"] = lateral.max_outward_m
        if sagittal is not None:
            scalars["raibert_gain_s"] = sagittal.gain_s
            scalars["raibert_stance_time_s"] = sagittal.stance_time_s
            scalars["raibert_swing_time_s"] = sagittal.swing_time_s
            scalars["raibert_min_end_m"] = sagittal.min_end_m
            scalars["raibert_max_end_m"] = sagittal.max_end_m
        return True

    def _write_swing(self, leg: int, swing: SwingParameters) -> None:
        st = self._S[0]
        st["swing_end_x_m"][leg] = swing.end_ahead_of_hip_m
        st["swing_end_y_m"][leg] = swing.end_left_of_hip_m
        st["swing_time_s"][leg] = swing.swing_time_s

    def _write_next_swing(self, swing: SwingParameters) -> None:
        """The policy's decision into the kernel's state (and, for the capture point, what it
        adds to each swing from its summed step errors until the next decision)."""
        st = self._S[0]
        st["next_end_x_m"] = swing.end_ahead_of_hip_m
        st["next_end_y_m"] = swing.end_left_of_hip_m
        st["next_swing_time_s"] = swing.swing_time_s
        # The summed step errors of the policy the kernel follows with (its sagittal rule's).
        policy = self.placement
        # A learned part's corrections of the rules the kernel follows (outward, lateral).
        corrections = getattr(policy, "corrections", (0.0, 0.0))
        st["correction_x_m"], st["correction_y_m"] = corrections
        if self._P[0]["following"]:
            base = getattr(policy, "sagittal_base", None)
            if base is not None:
                policy = base
            else:
                policy = None if self._P[0]["sagittal_held"] else policy.sagittal
        integral = getattr(policy, "integral", None)
        summed = integral.gain * integral.total if integral is not None else 0.0
        st["icp_summed_m"] = summed if self._kernel_follows else 0.0

    # -- state, read from whichever tick runs ------------------------------------------------------

    @property
    def swing_params(self) -> SwingParameters:
        """The next swing (the policy's last decision); assigning one (a learner's action, say)
        makes it the swing of the next leg to leave support, in either tick."""
        return self._swing_params

    @swing_params.setter
    def swing_params(self, swing: SwingParameters) -> None:
        self._swing_params = swing
        self._write_next_swing(swing)

    def _kernel_leg_states(self) -> list[LegState]:
        return [LegState(int(x)) for x in self._S[0]["leg_state"]]

    @property
    def steps(self) -> int:
        """Touchdowns so far."""
        return int(self._S[0]["steps"]) if self.fast else self._steps

    @property
    def swing_of_leg(self) -> list[SwingParameters]:
        """The swing each leg follows (or last followed)."""
        if not self.fast:
            return list(self._swing_of_leg)
        st = self._S[0]
        return [
            SwingParameters(
                float(st["swing_end_x_m"][leg]),
                float(st["swing_time_s"][leg]),
                float(st["swing_end_y_m"][leg]),
            )
            for leg in (0, 1)
        ]

    # -- the tick --------------------------------------------------------------------------------

    def control(
        self, t_s: float, q: np.ndarray, v: np.ndarray, point_force_n: np.ndarray
    ) -> np.ndarray:
        """Joint torques (n_act,) from the sensors; the returned array is reused each tick.

        Parameters
        ----------
        t_s : float
            Time (s).
        q, v : numpy.ndarray
            Configuration (nq,) and velocity (nv,); the base velocity is in the body frame, as
            Pinocchio's free flyer has it.
        point_force_n : numpy.ndarray
            (n_points, 3) ground force on each contact point (N).
        """
        if self.fast:
            if self._python_update is None:
                # The whole tick in one call (the common case, kept short: it runs at 1 kHz).
                event = _kernel_tick(
                    t_s, q, v, point_force_n, self._P_bytes, self._S_bytes, self._ground
                )
                if event >= 0:
                    self.after_kernel_event(t_s, q, v, event)
                return self.tau_nm
            return self._control_fast(t_s, q, v, point_force_n)
        P = self.params
        body, legs, rows = self.sensing.sense(q, v, point_force_n)
        b = body[0]
        roll, pitch, yaw = b["roll_rad"], b["pitch_rad"], b["yaw_rad"]
        vx, vy = b["forward_speed_mps"], b["lateral_speed_mps"]
        roll_rate, pitch_rate = b["roll_rate_radps"], b["pitch_rate_radps"]
        R, omega = self._R, self._omega
        base_motion_into(q, v, R, omega)
        cy, sy = math.cos(yaw), math.sin(yaw)
        base = q[0:3]
        if self._line_origin is None:
            self._line_origin = (float(base[0]), float(base[1]))
        psi_d = P.yaw_desired_rad
        self._lateral_offset_m = -math.sin(psi_d) * (base[0] - self._line_origin[0]) + math.cos(
            psi_d
        ) * (base[1] - self._line_origin[1])
        if self._v_filt is None:
            self._v_filt = [vx, vy]
        else:
            a = self.dt_s / (self.dt_s + P.velocity_filter_s)
            self._v_filt[0] += a * (vx - self._v_filt[0])
            self._v_filt[1] += a * (vy - self._v_filt[1])
        for leg in (0, 1):
            load = legs[leg]["foot_load_n"]
            self._yaw_cap_nm[leg] = self._yaw_friction_cap(leg, point_force_n, load)
        geo = legs
        vfx, vfy = self._v_filt
        tick = SpatialTick(geo, rows, base, vfx, vfy, roll, roll_rate, pitch, yaw, R, omega)
        self._step_states(t_s, tick)
        update = getattr(self.placement, "update", None)
        if update is not None:
            self._update_swings(update, t_s, geo, vfx, vfy, roll, roll_rate, pitch)
        state = self._leg_state
        # (Python bools: numpy's add two as a logical or.)
        support = self._supports(geo[0]["foot_load_n"], geo[1]["foot_load_n"])
        tau = self.tau_nm
        lim = self._limit
        swing_moment = np.zeros(3)
        for leg in (0, 1):
            if support[leg]:
                continue
            iv = self._v_leg[leg]
            ia = self._act[leg]
            if state[leg] == LegState.SUPPORT:
                t6 = self._t6
                for j in range(6):
                    t6[j] = law.joint_damping_nm(self._kd[j], v[iv + j])
            else:
                t6 = self._swing_torques(leg, t_s, tick, q, v)
            for j in range(6):
                tau[ia[j]] = law.clip_symmetric(t6[j], lim[ia[j]])
            # Row j of J_rel^T ends in -a_j: the joint's axis, world axes.
            for j in COMPENSATED_SWING_JOINTS:
                swing_moment -= tau[ia[j]] * rows[leg, j, 3:6]
        self.cop_m[:] = np.nan
        n_support = support[0] + support[1]
        if n_support == 0:
            self.wrench[:] = 0.0
            return tau
        views = self._ground_views(q, tick)
        z = law.support_height_m(support[0], support[1], views[0][1], views[1][1])
        crouch = law.support_height_m(support[0], support[1], views[0][3], views[1][3])
        vz_set = 0.0
        if self._know > 0:  # the ground under the body moves with it along the slope
            grade = law.support_height_m(support[0], support[1], views[0][2], views[1][2])
            vz_set = sense.slope_rise_m(grade, vx)
        fz = P.height.force(z, b["vertical_speed_mps"], P.hip_height_m - crouch, vz_set)
        m_roll = P.roll.moment(roll, roll_rate, 0.0)
        m_pitch = P.pitch.moment(pitch, pitch_rate, P.pitch_desired_rad)
        m_yaw = P.yaw.moment(yaw, omega[2], P.yaw_desired_rad)
        W = self.wrench
        W[2] = fz
        W[3] = cy * m_roll - sy * m_pitch
        W[4] = sy * m_roll + cy * m_pitch
        W[5] = m_yaw
        if n_support == 1:
            leg = 0 if support[0] else 1
            self._single_support(leg, tick, W, vx, vy, swing_moment)
        else:
            self._double_support(tick, W, vx, vy)
        return tau

    # -- the fast tick (biped.control.turkey3d_kernel) -------------------------------------------

    def _control_fast(
        self, t_s: float, q: np.ndarray, v: np.ndarray, point_force_n: np.ndarray
    ) -> np.ndarray:
        """The kernel's tick in two halves, the policy's ``update`` asked in between."""
        P, S = self._P_bytes, self._S_bytes
        event = kernel.tick_begin(t_s, q, v, point_force_n, P, S, self._ground)
        if event >= 0:
            self._touchdown_fast(event, q)
        self._update_swings_fast(t_s)
        kernel.tick_end(t_s, q, v, P, S, self._ground)
        return self.tau_nm

    @property
    def ticks_in_one_call(self) -> bool:
        """Whether the fast tick is one kernel call (:func:`~biped.control.turkey3d_kernel.tick`)
        with Python only at an event: not so for a policy with an ``update`` that the kernel
        does not run, which Python asks every tick."""
        return self.fast and self._python_update is None

    def after_kernel_event(self, t_s: float, q: np.ndarray, v: np.ndarray, event: int) -> None:
        """The Python half of a one-call tick that reported ``event`` (>= 0): the policy's
        decision, and the torques again when the swing changed after them (a batch of
        controllers calls it for the robots with an event)."""
        self._touchdown_fast(event, q)
        if event >= kernel.REDECIDE and not self._kernel_follows:
            # The swing changed after the tick's torques: the torques again.
            kernel.tick_end(t_s, q, v, self._P_bytes, self._S_bytes, self._ground)
        elif event >= kernel.REDECIDE and self._kernel_holds:
            # The held part of the swing changed after the tick's update: both again.
            kernel.follow_and_end(t_s, q, v, self._P_bytes, self._S_bytes, self._ground)

    def kernel_records(self) -> tuple[np.ndarray, np.ndarray]:
        """The fast tick's (1,) parameter and state records
        (:data:`~biped.control.turkey3d_kernel.PARAMS_DTYPE`, ``STATE_DTYPE``)."""
        return self._P, self._S

    def move_kernel_records(self, params: np.ndarray, state: np.ndarray) -> None:
        """Hold the fast tick's records in ``params`` and ``state`` ((1,) records of
        :meth:`kernel_records`' dtypes, one-row slices of a batch's stacks, say): their values
        copied there, the tick reads and writes them from now on."""
        for new, old in ((params, self._P), (state, self._S)):
            if new.shape != (1,) or new.dtype != old.dtype or not new.flags.c_contiguous:
                raise ValueError(f"kernel record of shape {new.shape}, needs (1,) of its dtype")
            new[...] = old
        self._P, self._S = params, state
        self._P_bytes = params.view(np.uint8)
        self._S_bytes = state.view(np.uint8)
        self.tau_nm = state["tau_nm"][0]
        self.wrench = state["wrench"][0]
        self.cop_m = state["cop_m"][0]

    def _touchdown_fast(self, event: int, q: np.ndarray) -> None:
        """The policy's decision at the touchdown the kernel reported (its ``td_*`` fields),
        or for the leg it reported leaving support on a stale one (``event`` is
        :data:`~biped.control.turkey3d_kernel.REDECIDE` plus the leg); ``q`` the tick's
        configuration."""
        st = self._S[0]
        td = TouchdownState(**{name: float(st[f"td_{name}"]) for name in kernel.TOUCHDOWN_FIELDS})
        if self.known_ground_rad is not None:
            td = self._told_ground(td, float(q[0]), float(st["body"][0]["yaw_rad"]))
        if event < kernel.REDECIDE:
            self.touchdowns.append(td)
        self.swing_params = self.placement.choose(td)
        if event >= kernel.REDECIDE and not self._kernel_follows:
            # (The kernel's capture point has already followed the body this tick.)
            self._write_swing(event - kernel.REDECIDE, self.swing_params)

    def _update_swings_fast(self, t_s: float) -> None:
        """:meth:`_update_swings` of a policy that the kernel does not know, from the kernel's
        state."""
        st = self._S[0]
        legs = st["legs"]
        body = st["body"][0]
        vfx, vfy = (float(x) for x in st["v_filt_mps"])
        for leg in (0, 1):
            if st["leg_state"][leg] == LegState.SUPPORT:
                continue
            state = self._policy_view(
                t_s,
                legs[1 - leg],
                legs[leg],
                vfx,
                vfy,
                float(body["roll_rad"]),
                float(body["roll_rate_radps"]),
                float(body["pitch_rad"]),
                float(st["last_stance_time_s"]),
                float(st["lateral_offset_m"]),
                (1.0 - 2.0 * leg) * self.hip_half_m * float(st["rotation"][1, 1]),
            )
            self._write_swing(leg, self._python_update(state))

    def _yaw_friction_cap(self, leg: int, point_force_n: np.ndarray, load_n: float) -> float:
        """The yaw torque a stance foot holds by friction (N m): ``mu sum_i N_i |r_i - r_cop|``
        about the centre of pressure, or ``yaw_friction_m`` times the load."""
        P = self.params
        return yaw_friction_cap_nm(
            point_force_n,
            self.sensing.foot_points[leg],
            self._point_xy[leg],
            load_n,
            P.yaw_friction_coefficient,
            P.yaw_friction_m,
        )

    # -- the 3D robot's TurkeyRobot methods -------------------------------------------------------

    def gait_signals(self, leg: int, tick: SpatialTick, old: tuple[int, int]) -> GaitSignals:
        """The heel's (in the air: the whole foot's) and the foot's load, the ankle pitch axis
        ahead of the body, and the other leg's state, LANDING while its foot bounced off."""
        g = tick.geo[leg]
        other = old[1 - leg]
        if other == LegState.SUPPORT and tick.geo[1 - leg]["foot_load_n"] <= self._support_load_n():
            other = LegState.LANDING  # landed, but bounced off: not yet a support
        # A 3D foot may land on its toe or an edge: in the air, the whole foot's load is the
        # touchdown signal; on the ground, the heel's is the toe-off signal.
        heel = (
            g["heel_load_n"]
            if old[leg] in (LegState.SUPPORT, LegState.TOE_OFF)
            else g["foot_load_n"]
        )
        return GaitSignals(heel, g["foot_load_n"], g["pitch_axis_ahead_of_body_m"], other)

    def touchdown(self, leg: int, t_s: float, tick: SpatialTick) -> None:
        """The placement policy's decision at ``leg``'s touchdown, for the other leg."""
        td = self._decision_state(leg, t_s, tick, True)
        self.decide(td, float(tick.base_m[0]), float(tick.base_m[1]))
        self._decided_for_leg = 1 - leg

    def leaving_support(self, leg: int, t_s: float, tick: SpatialTick) -> None:
        """A leg that landed last leaves support while the other never did: the decision of
        its touchdown was for the other leg (its side, its hip); decide again."""
        if self._decided_for_leg != leg:
            self._redecide(leg, t_s, tick)

    def stance_leg_torques(self, leg: int, tick: SpatialTick, wrench: np.ndarray) -> np.ndarray:
        """The six joint torques ``J_rel^T W`` of a stance leg for the body wrench ``W`` (6,)
        (world axes at the body origin; equal to :class:`~biped.control.vmc.FrameVMC`)."""
        return tick.rows[leg] @ wrench

    def swing_joint_targets(
        self, leg: int, tick: SpatialTick, ankle_now_m: np.ndarray, ankle_next_m: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Joint targets (6,) now and a tick ahead that put the ankle pitch axis at
        ``ankle_now_m``, ``ankle_next_m`` (3,) (from the body origin, heading frame), the sole
        level and the hip yaw at its set point
        (:func:`~biped.control.turkey3d_kernel.swing_targets_into`); the body's rotation and
        yaw a tick ahead predicted from its angular velocity."""
        P = self.params
        geometry = self.sensing.geometry[leg]
        lengths = self.sensing.legs[leg].lengths_m
        R, omega, yaw = tick.rotation, tick.omega_radps, tick.yaw_rad
        R_next = self._R_next
        predicted_rotation_into(R, omega, self.dt_s, R_next)
        yaw_next = yaw + omega[2] * self.dt_s
        out = (self._ik0, self._ik1)
        for k, (traj, Rk, yk) in enumerate(
            ((ankle_now_m, R, yaw), (ankle_next_m, R_next, yaw_next))
        ):
            swing_targets_into(
                traj, yk, Rk, P.yaw_desired_rad - yk, geometry, lengths, self._hip, out[k]
            )
        return out

    def _swing_target_two_ticks_ahead(
        self, leg: int, tick: SpatialTick, ankle_m: np.ndarray
    ) -> np.ndarray:
        """Joint targets (6,) as :meth:`swing_joint_targets`' for the ankle at ``ankle_m`` two
        ticks ahead, the body's rotation and yaw predicted from its angular velocity."""
        P = self.params
        R, omega, yaw = tick.rotation, tick.omega_radps, tick.yaw_rad
        predicted_rotation_into(R, omega, 2.0 * self.dt_s, self._R_next2)
        y2 = yaw + omega[2] * (2.0 * self.dt_s)
        swing_targets_into(
            ankle_m,
            y2,
            self._R_next2,
            P.yaw_desired_rad - y2,
            self.sensing.geometry[leg],
            self.sensing.legs[leg].lengths_m,
            self._hip,
            self._ik2,
        )
        return self._ik2

    def ankle_torque_bounds(self, leg: int, tick: SpatialTick, load_n: float) -> np.ndarray:
        """(pitch low, pitch high, roll low, roll high) ankle torques, N m, that keep the
        centre of pressure on the sole rectangle with the margin
        (:func:`~biped.control.spatial_leg.ankle_torque_bounds_into`)."""
        return self._sole_bounds(leg, tick.geo[leg], load_n)

    # -- pieces of the tick ----------------------------------------------------------------------

    def _sole_bounds(self, leg: int, g, load: float) -> np.ndarray:
        fx, fy = g["ground_force_x_n"], g["ground_force_y_n"]
        roll = g["ankle_roll_rad"]
        ankle_torque_bounds_into(
            load, fx, fy, roll, self._sole, self.params.cop_margin_m, self._bounds
        )
        return self._bounds

    def _ankle_targets(
        self, leg: int, tick, load: float, vx: float, vy: float
    ) -> tuple[float, float]:
        """Wanted (pitch, roll) torques of a stance ankle: local speed control, foot-bounded."""
        P = self.params
        b = self.ankle_torque_bounds(leg, tick, load)
        tau_p = law.ankle_speed_torque_nm(
            P.ankle_pitch_gain_nms_per_m, vx, P.desired_speed_mps, b[0], b[1]
        )
        tau_r = law.ankle_speed_torque_nm(-P.ankle_roll_gain_nms_per_m, vy, 0.0, b[2], b[3])
        return tau_p, tau_r

    def _record_cop(self, leg: int, g, tau_p: float, tau_r: float) -> None:
        """The centre of pressure the ankle torques demand, in the sole frame (the balance of
        :class:`~biped.control.spatial_leg.SoleRectangle`, light foot)."""
        fx, fy = g["ground_force_x_n"], g["ground_force_y_n"]
        fn = g["foot_load_n"]
        if fn <= 0.0:
            return
        spec = self.robot.spec
        c, s = math.cos(g["ankle_roll_rad"]), math.sin(g["ankle_roll_rad"])
        y = -(tau_r + spec.sole_below_ankle_m * fy) / fn
        lever = spec.sole_below_ankle_m * c + spec.ankle_roll_below_pitch_m
        self.cop_m[leg, 0] = (tau_p + y * fx * s - lever * fx) / (fn * c + fy * s)
        self.cop_m[leg, 1] = y

    def _single_support(self, leg: int, tick, W: np.ndarray, vx: float, vy: float, swing_moment):
        P = self.params
        g = tick.geo[leg]
        rows = tick.rows[leg]
        Wl = W.copy()
        if P.compensate_swing_hip:
            Wl[3:6] += swing_moment
        load = law.stance_load_n(g["foot_load_n"], W[2])
        tau_p, tau_r = self._ankle_targets(leg, tick, load, vx, vy)
        # F_x, F_y from the two ankle rows: rows[4] . W = tau_p, rows[5] . W = tau_r.
        t6 = self._t6
        single_support_into(rows, Wl, tau_p, tau_r, t6)
        W[0], W[1] = Wl[0], Wl[1]
        t6[0] = law.clip_symmetric(t6[0], self._yaw_cap_nm[leg])
        ia = self._act[leg]
        tau, lim = self.tau_nm, self._limit
        for j in range(6):
            tau[ia[j]] = law.clip_symmetric(t6[j], lim[ia[j]])
        self._record_cop(leg, g, tau[ia[4]], tau[ia[5]])

    def _double_support(self, tick, W: np.ndarray, vx: float, vy: float) -> None:
        P = self.params
        geo, rows = tick.geo, tick.rows
        gl, gr = geo
        weight_left = law.support_weight_left(gl["foot_load_n"], gr["foot_load_n"])
        lead = law.leading_leg(gl["pitch_axis_ahead_of_body_m"], gr["pitch_axis_ahead_of_body_m"])
        wanted = np.zeros((2, 2))
        tau_p, _ = self._ankle_targets(lead, tick, geo[lead]["foot_load_n"], vx, vy)
        wanted[lead, 0] = tau_p
        # No horizontal damper: the net horizontal force is what the ankles imply.
        C_l = np.ascontiguousarray(rows[0, 4:6])
        C_r = np.ascontiguousarray(rows[1, 4:6])
        # Choose F_x, F_y of the whole so that the summed ankle torques are the wanted ones.
        Wd = W.copy()
        Wd[0] = Wd[1] = 0.0
        Wl = split_wrench_spatial(C_l, C_r, Wd, weight_left, wanted[0], wanted[1], P.split_eps)
        tau, lim = self.tau_nm, self._limit
        for leg, Wi in ((0, Wl), (1, Wd - Wl)):
            t6 = self.stance_leg_torques(leg, tick, Wi)
            g = geo[leg]
            b = self.ankle_torque_bounds(leg, tick, g["foot_load_n"])
            t6[4] = law.clip_to(t6[4], b[0], b[1])
            t6[5] = law.clip_to(t6[5], b[2], b[3])
            t6[0] = law.clip_symmetric(t6[0], self._yaw_cap_nm[leg])
            ia = self._act[leg]
            for j in range(6):
                tau[ia[j]] = law.clip_symmetric(t6[j], lim[ia[j]])
            self._record_cop(leg, g, tau[ia[4]], tau[ia[5]])

    def _ground_views(self, q, tick: SpatialTick) -> list[tuple[float, float, float, float]]:
        """Each leg's :func:`~biped.control.terrain_sense.ground_view`: (the slope under its
        foot, the body above the ground under it, the slope the height spring follows, the
        crouch), the foot's world x from its place ahead of and beside the body along the
        heading."""
        smooth_h = smooth_slope = 0.0
        if self._know == 2:
            smooth_h, smooth_slope = sense.smooth_ground(self._ground, q[0], GROUND_WINDOW_M)
        cy, sy = math.cos(tick.yaw_rad), math.sin(tick.yaw_rad)
        views = []
        for leg in (0, 1):
            g = tick.geo[leg]
            ankle_x = q[0] + (cy * g["ankle_ahead_of_body_m"] - sy * g["ankle_left_of_body_m"])
            views.append(
                sense.ground_view(
                    self._ground,
                    self._know,
                    ankle_x,
                    q[0],
                    g["body_above_sole_m"],
                    self._heel_m,
                    self._toe_m,
                    self.params.slope_crouch_run_m,
                    smooth_h,
                    smooth_slope,
                )  # fmt: skip
            )
        return views

    def _swing_torques(self, leg, t_s, tick: SpatialTick, q, v) -> np.ndarray:
        P = self.params
        G = P.swing
        g = tick.geo[leg]
        first = bool(self._need_start[leg])
        if first:
            self._swing_start[leg] = (
                g["pitch_axis_ahead_of_body_m"],
                g["pitch_axis_left_of_body_m"],
                g["pitch_axis_above_body_m"],
            )
            self._need_start[leg] = False
        x0, y0, z0 = self._swing_start[leg]
        sp = self._swing_of_leg[leg]
        t = t_s - self._left_support_s[leg]
        T = sp.swing_time_s
        dt = self.dt_s
        z_end = swing_end_height_m.py_func(
            P.hip_height_m, self.ankle_above_sole_m, G.end_below_sole_m
        )
        end_x = sp.end_ahead_of_hip_m
        pitch_end = 0.0  # the sole's pitch as the swing ends: level but across an edge
        on_stairs = False  # a foothold kept on stairs going up
        if self._know > 0:  # the swing ends on the ground the robot knows
            stance = self._ground_views(q, tick)[1 - leg]
            if self._know == 1:
                z_end += sense.slope_rise_m(stance[2], end_x) + stance[3]
            else:
                left_s = T - t
                hip_end = q[0] + tick.vx_mps * (left_s if left_s > 0.0 else 0.0)
                if self._has_risers:
                    hip = q[0] + tick.vx_mps * left_s if P.ground_speed_matching else hip_end
                    on_stairs, end_x, pitch_end = self._stair_foothold(leg, first, t, T, end_x, hip)
                under = sense.sole_chord(self._ground, hip_end + end_x, self._heel_m, self._toe_m)
                smooth = sense.smooth_ground(self._ground, hip_end, GROUND_WINDOW_M)[0]
                z_end += stance[3] + under[0] - smooth
                if on_stairs:  # aimed short by the swing's overshoot
                    end_x -= P.stair_aim_back_m
        yaw_joint = P.yaw_desired_rad - tick.yaw_rad
        # On stairs the leg's inertia is fed forward: the targets' acceleration over the phase
        # (a third target two ticks ahead).
        feed = on_stairs and P.stair_feedforward > 0.0 and t + 2.0 * dt <= T
        times = (t, t + dt, t + 2.0 * dt) if feed else (t, t + dt)
        # On stairs going up the toe is kept behind a riser until above its top.
        toe_cap = math.inf
        if on_stairs:
            cy, sy = math.cos(tick.yaw_rad), math.sin(tick.yaw_rad)
            hip_end = q[0] + tick.vx_mps * max(T - t, 0.0)
            # The toe edge's corners lie either side of its middle (the sensed toe) along x by
            # half its width times the sine of the foot's yaw (the body's plus the hip yaw's):
            # the rearmost corner asks the rule, which lets go only once it is past the face
            # or above the top, and the foremost is held behind the face.
            spread = self._sole[2] * abs(math.sin(tick.yaw_rad + q[self._q_leg[leg]]))
            toe_cap = (
                foothold.toe_riser_cap_m(
                    self._ground,
                    q[0] + cy * g["toe_ahead_of_body_m"] - sy * g["toe_left_of_body_m"] - spread,
                    q[2] + g["toe_above_body_m"],
                    hip_end + end_x + self._toe_m,
                    P.stair_toe_clearance_m,
                    P.stair_toe_gap_m,
                )
                - spread
            )
        traj = (np.empty(3), np.empty(3), np.empty(3))
        pitches = [0.0, 0.0, 0.0]
        for k, tk in enumerate(times):
            xa, za = ankle_target(tk, T, x0, z0, end_x, z_end, G.clearance_m, G.extend_rate_mps)
            if toe_cap < math.inf:
                cap = toe_cap - self._toe_m - (q[0] + tick.vx_mps * (tk - t))
                xa = cap if xa > cap else xa
            if pitch_end != 0.0:
                pitches[k] = pitch_end * minimum_jerk(tk / T if tk < T else 1.0)
            # On stairs going up a foot in TOE_OFF pushes off its tread: no floor lifts it yet
            # (the edge ahead would lift it by the rise at once, the other leg carry the body).
            toe_off_on_stairs = on_stairs and self.leg_state[leg] == LegState.TOE_OFF
            if self._know == 2 and tk < T and not toe_off_on_stairs:
                # The sole above the ground under and ahead of it, by the clearance bump.
                lift = G.clearance_m * clearance_bump.py_func(tk / T) - G.end_below_sole_m
                if on_stairs:
                    lift = self._stair_lift_m(tk / T, lift)
                ahead = tk - t
                floor = sense.swing_floor_m(
                    self._ground, q[0] + tick.vx_mps * ahead + xa, self._heel_m, self._toe_m,
                    self.ankle_above_sole_m, pitches[k], lift,
                )  # fmt: skip
                low = floor - q[2]
                za = low if za < low else za
            if P.ground_speed_matching and tk > T:
                xa -= self._v_filt[0] * (tk - T)
            traj[k][0] = xa
            traj[k][1] = y0 + (sp.end_left_of_hip_m - y0) * minimum_jerk(tk / T)
            traj[k][2] = za
        out = self.swing_joint_targets(leg, tick, traj[0], traj[1])
        if feed:
            out = (*out, self._swing_target_two_ticks_ahead(leg, tick, traj[2]))
        for k in range(len(out)):
            if pitches[k] != 0.0:
                out[k][4] -= pitches[k]  # (a positive ankle pitch turns the toe down)
        i = self._q_leg[leg]
        iv = self._v_leg[leg]
        q6 = q[i : i + 6]
        v6 = v[iv : iv + 6]
        kp, kd = self._kp, self._kd
        if self.leg_state[leg] == LegState.LANDING:
            kp, kd = kp * G.landing_gain_scale, kd * G.landing_gain_scale
        t6 = self._t6
        # The hip yaw is held at its set point (the foot at the world's yaw_desired_rad) and
        # damped towards rest; on stairs going up towards the set point's own rate, the body's
        # yaw rate turned back, so that the damping holds the foot's yaw in the world, square to
        # the risers. Damped towards rest it dragged the foot round with the body, which yaws
        # there at up to 130 deg/s (the swing's reaction, which a stance foot on a heel corner
        # across an edge holds only to its friction cap of 3-7 N m): 5.7 N m s/rad of damping
        # against 9.2 N m/rad of stiffness. Measured (s28, Raibert, 3 cm / 0.3 m stairs, 2-20
        # s): the feet land 9.6 deg off square (median; 90th percentile 12.1) against 11.9
        # (16.3) before and 8.7 (8.9) on flat ground, the body's yaw sd 5.0 deg against 5.9.
        yaw_rate = -tick.omega_radps[2] if on_stairs else 0.0
        t6[0] = law.joint_pd_nm(kp[0], kd[0], yaw_joint, yaw_rate, q6[0], v6[0])  # the hip yaw held
        for j in range(1, 6):
            t6[j] = law.joint_pd_nm(
                kp[j], kd[j], out[0][j], (out[1][j] - out[0][j]) / dt, q6[j], v6[j]
            )
        if feed:
            inertia_feedforward(self._leg_inertia[leg], np.stack(out), dt, P.stair_feedforward, t6)
        if self.leg_state[leg] == LegState.TOE_OFF:
            b = self.ankle_torque_bounds(leg, tick, g["foot_load_n"])
            t6[4] = law.clip_to(P.toe_off_ankle_torque_nm, b[0], b[1])
        return t6

    def _stair_foothold(
        self, leg: int, first: bool, t: float, T: float, end_x: float, hip_m: float
    ) -> tuple[bool, float, float]:
        """On stairs going up (the smoothed ground rising where the foot lands), the swing's
        end ``end_x`` (ahead of the hip, m) moved into
        :func:`~biped.control.footholds.foothold_window_m`'s interval: no corner of the sole
        within ``stair_margin_m`` of a riser, a riser under its middle allowed; the interval
        and then the landing itself (``hip_m`` the hip's x as the phase ends, carried on at its
        speed) kept from ``stair_keep_phase`` of the swing on. Returns (whether on stairs, the
        end, the sole's pitch as it lands: the chord's across an edge, else 0)."""
        P = self.params
        ground = self._ground
        land = end_x + hip_m
        if sense.smooth_ground(ground, land, GROUND_WINDOW_M)[1] <= 0.0:
            return False, end_x, 0.0  # level or going down: the tick as it was
        keep = P.stair_keep_phase * T
        if first or t < keep:
            self._foothold[leg] = foothold.foothold_window_m(
                ground, land, self._heel_m, self._toe_m, P.stair_margin_m, True
            )
        low, high = self._foothold[leg]
        shift = (low if land < low else high if land > high else land) - land
        end_x += shift
        land += shift
        on_stairs = bool(low > -math.inf or high < math.inf)
        if first or t < keep:
            self._stair_land_x_m[leg] = land
        else:
            end_x += self._stair_land_x_m[leg] - land
            land = self._stair_land_x_m[leg]
        pitch = 0.0
        if foothold.riser_between(ground, land - self._heel_m, land + self._toe_m):
            # Across a stair's edge: the sole lands on the line from tread to tread.
            pitch = sense.sole_chord(ground, land, self._heel_m, self._toe_m)[1]
        return on_stairs, end_x, pitch

    def _stair_lift_m(self, phase: float, lift_m: float) -> float:
        """The swing floor's lift on stairs (m): at least ``stair_lift_m`` until
        ``stair_lift_phase`` of the swing, then down to ``-end_below_sole_m`` at its end."""
        P = self.params
        held = P.stair_lift_m
        a = P.stair_lift_phase
        if phase >= a:
            held += (-P.swing.end_below_sole_m - held) * (phase - a) / (1.0 - a)
        return held if lift_m < held else lift_m

    @property
    def _has_risers(self) -> bool:
        return bool(self._P[0]["has_risers"] > 0.0)

    def _update_swings(self, update, t_s, geo, vx, vy, roll, roll_rate, pitch) -> None:
        """Ask a policy with an ``update`` method again for each leg in the air."""
        for leg in (0, 1):
            if self.leg_state[leg] == LegState.SUPPORT:
                continue
            state = self._policy_view(
                t_s,
                geo[1 - leg],
                geo[leg],
                vx,
                vy,
                roll,
                roll_rate,
                pitch,
                self._last_stance_time_s,
                self._lateral_offset_m,
                (1.0 - 2.0 * leg) * self.hip_half_m * self._R[1, 1],
            )
            self._swing_of_leg[leg] = update(state)

    def _policy_view(
        self,
        t_s,
        stance,
        swing,
        vx,
        vy,
        roll,
        roll_rate,
        pitch,
        last_stance_time_s,
        lateral_offset_m,
        swing_hip_left_of_hip_m,
    ) -> TouchdownState:
        """The policy's view of now, with ``stance`` the leg on the ground."""
        spec = self.robot.spec
        lever = spec.body_mass_kg * spec.body_com_above_hip_m / self.mass_kg
        return TouchdownState(
            t_s=t_s,
            hip_speed_mps=vx,
            hip_height_m=stance["body_above_sole_m"],
            landed_ankle_ahead_of_hip_m=stance["pitch_axis_ahead_of_body_m"],
            step_length_m=stance["pitch_axis_ahead_of_body_m"]
            - swing["pitch_axis_ahead_of_body_m"],
            last_stance_time_s=last_stance_time_s,
            desired_speed_mps=self.params.desired_speed_mps,
            com_ahead_of_hip_m=lever * math.sin(pitch),
            hip_lateral_speed_mps=vy,
            com_left_of_hip_m=-lever * math.sin(roll) * math.cos(pitch),
            landed_ankle_left_of_hip_m=stance["pitch_axis_left_of_body_m"],
            swing_hip_left_of_hip_m=swing_hip_left_of_hip_m,
            body_roll_rad=roll,
            body_roll_rate_radps=roll_rate,
            lateral_offset_m=lateral_offset_m,
        )

    def _redecide(self, leg: int, t_s: float, tick: SpatialTick) -> None:
        """A new decision for ``leg``, which leaves support without a step of the other leg
        (it landed, the body did not pass onto it, and it trails now): the policy sees the
        state with the other leg as the stance leg and ``step_length_m`` 0 (no step taken, so
        no step error is summed)."""
        stance = 1 - leg
        self.decide(self._decision_state(stance, t_s, tick, False))
        self._decided_for_leg = leg

    def _decision_state(
        self, stance: int, t_s: float, tick: SpatialTick, stepped: bool
    ) -> TouchdownState:
        """What the policy sees with ``stance`` on the ground and the other leg to swing next;
        the step means run from the last touchdown."""
        g = tick.geo[stance]
        other = tick.geo[1 - stance]
        vx, vy = tick.vx_mps, tick.vy_mps
        roll, roll_rate, pitch = tick.roll_rad, tick.roll_rate_radps, tick.pitch_rad
        x_m, y_m = float(tick.base_m[0]), float(tick.base_m[1])
        step_speed, step_lateral = self._step_means(t_s, x_m, y_m, vx)
        spec = self.robot.spec
        lever = spec.body_mass_kg * spec.body_com_above_hip_m / self.mass_kg
        R = self._R
        other_side = -1.0 if stance == 0 else 1.0
        step_length = g["pitch_axis_ahead_of_body_m"] - other["pitch_axis_ahead_of_body_m"]
        td = TouchdownState(
            t_s=t_s,
            hip_speed_mps=vx,
            step_mean_speed_mps=step_speed,
            hip_height_m=g["body_above_sole_m"],
            landed_ankle_ahead_of_hip_m=g["pitch_axis_ahead_of_body_m"],
            step_length_m=step_length if stepped else 0.0,
            last_stance_time_s=self._last_stance_time_s,
            desired_speed_mps=self.params.desired_speed_mps,
            com_ahead_of_hip_m=lever * math.sin(pitch),
            hip_lateral_speed_mps=vy,
            step_mean_lateral_speed_mps=step_lateral,
            com_left_of_hip_m=-lever * math.sin(roll) * math.cos(pitch),
            landed_ankle_left_of_hip_m=g["pitch_axis_left_of_body_m"],
            swing_hip_left_of_hip_m=other_side * self.hip_half_m * R[1, 1],
            body_roll_rad=roll,
            body_roll_rate_radps=roll_rate,
            lateral_offset_m=self._lateral_offset_m,
        )
        if self.known_ground_rad is None:
            return td
        return self._told_ground(td, x_m, float(tick.yaw_rad))

    def _told_ground(self, td: TouchdownState, x_m: float, yaw_rad: float) -> TouchdownState:
        """``td`` with the ground a policy is told of (:attr:`known_ground_rad`) at the stance
        ankle's pitch axis: its world x is the body origin's ``x_m`` plus the axis's heading
        frame offset (``landed_ankle_ahead_of_hip_m``, ``landed_ankle_left_of_hip_m``) turned
        by the body's yaw ``yaw_rad``."""
        c, s = math.cos(yaw_rad), math.sin(yaw_rad)
        x = x_m + c * td.landed_ankle_ahead_of_hip_m - s * td.landed_ankle_left_of_hip_m
        return replace(td, ground_slope_rad=float(self.known_ground_rad(x)))


__all__ = [
    "LEG_JOINTS",
    "M2_GAIT",
    "M2_WEIGHT_N",
    "SwingGains3D",
    "Turkey3DParameters",
    "TurkeyWalking3D",
    "split_wrench_spatial",
]
