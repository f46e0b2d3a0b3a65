"""Turkey Walking: virtual model control of a planar biped, with two ways to control speed.

Every tick the controller reads the sensors (q, v, the normal force on each heel and toe), steps
the per-leg gait state machine and computes torques:

- Height: a vertical virtual spring-damper between the ground and the hip, with the weight as
  feed-forward, ``F_z = k_z (z_d - z) - b_z dz/dt + m g``.
- Pitch: a rotational spring-damper on the body, ``M_y = k_p (p_d - p) - b_p dp/dt``.
- Speed, mode ``"double-support"`` (the original): a horizontal damper
  ``F_x = b_x (v_d - v)`` acts in double support; the swing always ends at the same place.
- Speed, mode ``"placement"``: a :class:`~biped.control.placement.FootPlacementPolicy` chooses
  the next swing at every touchdown; no horizontal damper.
- In single support (both modes) the stance ankle runs the local speed control of
  :mod:`biped.control.ankle`, and ``F_x`` is whatever that ankle torque implies
  (:func:`~biped.control.planar_leg.horizontal_force_for_ankle_torque`).
- In double support the wrench is shared between the legs by :mod:`biped.control.double_support`
  with the trailing ankle relieved (centre of pressure under the ankle); the leading ankle is
  relieved too in mode ``"double-support"`` and runs the local speed control in ``"placement"``.
- A SUPPORT leg whose foot has bounced off the ground takes no part in the wrench (the torques
  would only spin the light leg); it holds still under joint damping until the foot is back.
- The swing leg tracks :mod:`biped.control.swing`; its hip torque is taken off the stance hip so
  that the body feels only the virtual pitch moment.

The tick is plain float arithmetic on preallocated state, with no Pinocchio call. It runs in
one Numba call (:mod:`biped.control.turkey_kernel`, about 2 us); the methods of this class are the
same tick written to be read, and the tests hold the two bit for bit equal.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from biped.control import footholds
from biped.control import turkey_kernel as kernel
from biped.control.ankle import AnkleControl
from biped.control.components import LinearDamper, LinearSpringDamper, RotationalSpringDamper
from biped.control.double_support import split_wrench
from biped.control.gait import GaitParameters, LegState
from biped.control.placement import (
    FixedPlacement,
    FootPlacementPolicy,
    SwingParameters,
    TouchdownState,
)
from biped.control.planar_leg import two_link_ik
from biped.control.swing import SwingGains, ankle_target, clearance_bump, swing_end_height_m
from biped.control.terrain_sense import GROUND_WINDOW_M, SWING_LOOKAHEAD_M, TREAD_X_LEAD
from biped.control.terrain_sense import python as sense
from biped.control.turkey_core import GaitSignals, TurkeyWalkingCore
from biped.control.turkey_laws import python as law
from biped.dynamics.terrain import Terrain
from biped.robots.build import GRAVITY_MPS2
from biped.robots.robot import Robot
from biped.robots.specs import SpringFlamingoSpec

SPEED_MODES = ("double-support", "placement")

#: Names of the parts of the body wrench, in the order of :attr:`TurkeyWalking.wrench_parts`.
WRENCH_PART_NAMES = (
    "height_spring",
    "height_damper",
    "weight_feedforward",
    "pitch_spring",
    "pitch_damper",
    "speed_damper",
    "ankle_implied_fx",
)


class PlanarLegGeometry(NamedTuple):
    """One planar leg as the tick sees it (the Python tick's record; the kernel's ``G_*``
    columns of :mod:`biped.control.turkey_kernel` hold the same).

    Attributes
    ----------
    hip_rad, knee_rad, ankle_rad : float
        Joint angles (rad).
    hip_ahead_of_knee_m, hip_above_knee_m : float
        The thigh: ``l1 sin(th1)``, ``l1 cos(th1)``, ``th1`` the thigh's angle from the vertical
        (m).
    knee_ahead_of_ankle_m, knee_above_ankle_m : float
        The shin: ``l2 sin(th2)``, ``l2 cos(th2)`` (m).
    heel_load_n, foot_load_n : float
        Normal force on the heel, and on the heel and toe together (N).
    hip_above_sole_m : float
        The hip above the lower end of the sole (heel or toe), m.
    ground_force_x_n : float
        The ground's horizontal force on the foot (N).
    slope_rad : float
        The slope under the ankle as the controller knows it (rad; 0 with the terrain knowledge
        ``"none"``, :mod:`biped.control.terrain_sense`).
    hip_above_ground_m : float
        The hip above the ground under it, seen from this foot (m): ``hip_above_sole_m`` less
        the slope's rise over the hip's lead (equal to it without knowledge).
    sole_load_n, sole_force_x_n : float
        The ground's force on the foot along the sole's normal and along the sole (N): the
        world's vertical and horizontal force turned by ``slope_rad``.
    crouch_m : float
        How much lower the hip is held on this foot's slope
        (:func:`~biped.control.terrain_sense.slope_crouch_m`; 0 without knowledge).
    grade_rad : float
        The slope the height spring follows (rad): ``slope_rad`` with ``"local-slope"``, the
        map's smoothed over a step about the hip with ``"next-step"``
        (:func:`~biped.control.terrain_sense.smooth_ground`), 0 without knowledge.
    """

    hip_rad: float
    knee_rad: float
    ankle_rad: float
    hip_ahead_of_knee_m: float
    hip_above_knee_m: float
    knee_ahead_of_ankle_m: float
    knee_above_ankle_m: float
    heel_load_n: float
    foot_load_n: float
    hip_above_sole_m: float
    ground_force_x_n: float
    slope_rad: float = 0.0
    hip_above_ground_m: float = 0.0
    sole_load_n: float = 0.0
    sole_force_x_n: float = 0.0
    crouch_m: float = 0.0
    grade_rad: float = 0.0


class PlanarTick(NamedTuple):
    """What the Python tick sensed this tick (its :class:`~biped.control.turkey_core.
    TurkeyRobot` methods' ``tick``).

    Attributes
    ----------
    geo : list of PlanarLegGeometry
        The left and the right leg.
    x_m, vx_mps : float
        The hip's forward position (m) and speed (m/s).
    pitch_rad, pitch_rate_radps : float
        The body's pitch (rad) and its rate (rad/s).
    z_m, vz_mps : float
        The hip's height (m) and vertical speed (m/s).
    """

    geo: list[PlanarLegGeometry]
    x_m: float
    vx_mps: float
    pitch_rad: float
    pitch_rate_radps: float
    z_m: float = 0.0
    vz_mps: float = 0.0


@dataclass(frozen=True)
class TurkeyParameters:
    """Gains and set points of Turkey Walking.

    Attributes
    ----------
    desired_speed_mps : float
        v_d (m/s).
    hip_height_m : float
        z_d, hip above the stance sole (m): the straight-leg 0.88 m minus a knee bend.
    height : LinearSpringDamper
        Vertical virtual spring-damper; its feed-forward is the weight (N).
    pitch : RotationalSpringDamper
        Body pitch virtual spring-damper.
    pitch_desired_rad : float
        p_d (rad).
    speed_damper : LinearDamper
        Horizontal damper of double support (mode ``"double-support"``).
    ankle_gain_nms_per_m : float
        B_a of the stance-ankle local control (N m per m/s).
    cop_margin_m : float
        Centre of pressure margin inside the sole (m).
    toe_off_ankle_torque_nm : float
        Push-off torque of the ankle in TOE_OFF, clipped to the foot (N m).
    speed_mode : str
        ``"double-support"`` or ``"placement"``.
    gait : GaitParameters
        State machine thresholds.
    swing : SwingGains
        Swing-leg PD and trajectory shape.
    compensate_swing_hip : bool
        Take the swing hip torque off the stance hip.
    split_eps_m2 : float
        Tie-break weight of the double-support split (m^2).
    support_load_n : float
        A SUPPORT leg takes part in the virtual wrench only while its foot carries more than
        this (N).
    slope_crouch_run_m : float
        With terrain knowledge, on a slope ``s`` the hip is held ``|tan s|`` times this lower
        (m; :func:`~biped.control.terrain_sense.slope_crouch_m`): a foot this far from the hip
        on the slope's lower side is then as far below it as on level ground, within reach.
    stair_support_load_n : float
        On stairs known with ``"next-step"`` (a terrain with risers), ``support_load_n`` is
        this instead (N): a foot just landed on the higher tread that carries a few newtons
        still takes part in the wrench and presses on its tread, instead of being held still
        and carried up off it as the trailing leg lifts the body.
    stair_heel_clearance_m, stair_heel_gap_m : float
        On stairs going up known with ``"next-step"``, while the swing foot's sensed heel is
        not ``stair_heel_gap_m`` past the top edge of a riser between it and where it lands,
        the ankle's target is held so that the sole stays ``stair_heel_clearance_m`` above
        that riser's top (m; :func:`~biped.control.footholds.heel_riser_floor_m`), through
        the swing's time: the heel comes down on the tread past the edge. Since s26's riser
        contact (a corner past a riser's face is pushed back out through it, not lifted onto
        the tread), a foot still 2 cm short of its foothold as it came down landed with its
        heel on the nosing or against the face, slid off the edge to the lower tread and
        stalled the walk (Raibert on 16 of the 20 held-out courses of
        ``terrain-stairs-validation`` up).
    """

    desired_speed_mps: float = 0.5
    hip_height_m: float = 0.82
    height: LinearSpringDamper = field(
        default_factory=lambda: LinearSpringDamper(1500.0, 150.0, 140.0)
    )
    pitch: RotationalSpringDamper = field(
        default_factory=lambda: RotationalSpringDamper(70.0, 12.0)
    )
    pitch_desired_rad: float = 0.0
    speed_damper: LinearDamper = field(default_factory=lambda: LinearDamper(100.0))
    ankle_gain_nms_per_m: float = 40.0
    cop_margin_m: float = 0.02
    toe_off_ankle_torque_nm: float = 10.0
    speed_mode: str = "double-support"
    gait: GaitParameters = field(default_factory=GaitParameters)
    swing: SwingGains = field(default_factory=SwingGains)
    compensate_swing_hip: bool = True
    split_eps_m2: float = 1e-4
    support_load_n: float = 5.0
    slope_crouch_run_m: float = 0.25
    stair_support_load_n: float = 1.0
    stair_heel_clearance_m: float = 0.01
    stair_heel_gap_m: float = 0.01

    def __post_init__(self) -> None:
        if self.speed_mode not in SPEED_MODES:
            raise ValueError(
                f"TurkeyParameters.speed_mode must be one of {SPEED_MODES}, got {self.speed_mode!r}"
            )
        for name in (
            "desired_speed_mps",
            "hip_height_m",
            "pitch_desired_rad",
            "toe_off_ankle_torque_nm",
            "split_eps_m2",
            "ankle_gain_nms_per_m",
        ):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise ValueError(f"TurkeyParameters.{name} must be finite, got {value!r}")
        if not 0.3 < self.hip_height_m:
            raise ValueError(
                f"TurkeyParameters.hip_height_m must exceed 0.3 m, got {self.hip_height_m}"
            )
        for name in ("stair_heel_clearance_m", "stair_heel_gap_m"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
                raise ValueError(f"TurkeyParameters.{name} must be non-negative, got {value!r}")


class TurkeyWalking(TurkeyWalkingCore):
    """The Turkey Walking controller of a planar biped (Spring Flamingo's structure).

    The skeleton (gait clocks, touchdowns, the placement policy) is
    :class:`~biped.control.turkey_core.TurkeyWalkingCore`'s; this class adds the planar robot's
    :class:`~biped.control.turkey_core.TurkeyRobot` methods: the closed-form two-link stance
    transform, the two-link swing IK and the planar foot's centre-of-pressure interval.

    Parameters
    ----------
    robot : Robot
        A planar robot built from a :class:`~biped.robots.specs.SpringFlamingoSpec`.
    params : TurkeyParameters
        Gains and set points.
    placement : FootPlacementPolicy, optional
        Chooses each swing; :class:`~biped.control.placement.FixedPlacement` by default.
    control_period_s : float
        The tick (s); the swing targets' rates are differenced over it.
    fast : bool
        Run the tick as one Numba call (:mod:`biped.control.turkey_kernel`); False runs the
        readable Python methods of this class, its reference twin.
    known_slope_rad : callable, optional
        What the robot knows of the ground: None (the default), nothing; or the ground's slope
        (rad, positive uphill) at a horizontal position x (m), for example
        :meth:`biped.dynamics.terrain.Terrain.slope_rad`, and every
        :class:`~biped.control.placement.TouchdownState` carries the slope under the landed
        ankle (``ground_slope_rad``) for a placement policy to use. The tick itself does not
        use it (``terrain_knowledge`` is the tick's).
    known_riser : callable, optional
        The first riser ahead of a horizontal position x (m): ``(rise_m, ahead_m)``
        (:func:`biped.tasks.twrl.known_riser`); every ``TouchdownState`` then carries it at
        the landed ankle (``next_rise_m``, ``next_riser_ahead_m``). The tick does not use it.
    terrain : Terrain, optional
        The ground the robot walks on, as far as ``terrain_knowledge`` lets the tick read it.
    terrain_knowledge : str
        What the tick knows of ``terrain`` (:data:`~biped.control.terrain_sense.TERRAIN_KNOWLEDGE`):
        ``"none"`` (the default; ``terrain`` unread), ``"local-slope"`` (the slope under each
        foot) or ``"next-step"`` (also the ground where the swing lands and under its way);
        see :mod:`biped.control.terrain_sense`. With knowledge, every ``TouchdownState``
        carries the known slope under the landed ankle unless ``known_slope_rad`` is given.

    Attributes
    ----------
    leg_state : list of int
        :class:`LegState` of the left (0) and right (1) leg.
    touchdowns : list of TouchdownState
        Every touchdown so far.
    """

    def __init__(
        self,
        robot: Robot,
        params: TurkeyParameters | None = None,
        placement: FootPlacementPolicy | None = None,
        control_period_s: float = 1e-3,
        fast: bool = True,
        known_slope_rad: Callable[[float], float] | None = None,
        terrain: Terrain | None = None,
        terrain_knowledge: str = "none",
        known_riser: Callable[[float], tuple[float, float]] | None = None,
    ) -> None:
        if not (robot.planar and isinstance(robot.spec, SpringFlamingoSpec)):
            raise ValueError(
                f"TurkeyWalking needs a planar Spring-Flamingo-like robot, got {robot.name!r}"
            )
        self.robot = robot
        self._params = params if params is not None else TurkeyParameters()
        self.placement = placement if placement is not None else FixedPlacement()
        self.known_slope_rad = known_slope_rad
        self.known_riser = known_riser
        self.dt_s = float(control_period_s)
        spec = robot.spec
        self.l1 = spec.thigh_length_m
        self.l2 = spec.shin_length_m
        self.sole_m = spec.sole_below_ankle_m
        self.heel_m = spec.heel_behind_ankle_m
        self.toe_m = spec.toe_ahead_of_ankle_m
        self.mass_kg = robot.total_mass_kg
        names = robot.actuated_joints
        self._act = [
            [names.index(f"{side}_{j}") for j in ("hip", "knee", "ankle")]
            for side in ("left", "right")
        ]
        self._q_leg = [robot.joint_q_index(f"{side}_hip") for side in ("left", "right")]
        self._heel = [robot.contact_points_of(side)[0] for side in ("left", "right")]
        self._toe = [robot.contact_points_of(side)[1] for side in ("left", "right")]
        for side, heel, toe in zip(("left", "right"), self._heel, self._toe, strict=False):
            if not (
                robot.contact_points[heel].name.endswith("heel")
                and robot.contact_points[toe].name.endswith("toe")
            ):
                raise ValueError(f"robot {robot.name!r}: {side} foot needs heel and toe points")
        self._limit = robot.torque_limit_nm.tolist()
        self.tau_nm = np.zeros(len(names))
        # Plain floats during the tick (cheaper than array element writes); arrays on demand.
        self._wrench = (0.0, 0.0, 0.0)
        self._parts = (0.0,) * 7
        self._leg_state = [LegState.SUPPORT, LegState.SUPPORT]
        self.touchdowns: list[TouchdownState] = []
        self.fast = bool(fast)
        self._set_ground(terrain, terrain_knowledge)
        self.params = self._params  # builds the ankle control and the kernel's parameters
        self._st = np.zeros(kernel.N_FLOAT_STATE)
        self._ist = np.zeros(kernel.N_INT_STATE, dtype=np.int64)
        self._out = np.zeros(kernel.N_OUT)
        self.reset()

    # -- episode ----------------------------------------------------------------------------------

    def reset(
        self, t_s: float = 0.0, first_swing: str = "right", q: np.ndarray | None = None
    ) -> None:
        """Start a walk at ``t_s``: the ``first_swing`` leg begins its swing, the other supports.

        ``q`` (optional) gives the swing's start position; without it the first tick takes it.
        """
        swing = self._reset_gait(t_s, first_swing, 0.5)
        self._swing_start = [(0.0, -0.8), (0.0, -0.8)]
        self._foot_x = [0.0, 0.0]  # the swings' footholds on stairs, world ankle x (m)
        self._on_tread = [False, False]  # whether each is (the swing to it and the stance)
        td = TouchdownState(
            t_s=t_s,
            hip_speed_mps=self.params.desired_speed_mps,
            hip_height_m=self.params.hip_height_m,
            landed_ankle_ahead_of_hip_m=0.0,
            step_length_m=0.0,
            last_stance_time_s=self._last_stance_time_s,
            desired_speed_mps=self.params.desired_speed_mps,
            step_mean_speed_mps=self.params.desired_speed_mps,
        )
        self._first_decision(td)
        self._wrench = (0.0, 0.0, 0.0)
        self._parts = (0.0,) * 7
        self._reset_kernel_state(t_s, swing)

    def _kernel_leg_states(self) -> list[LegState]:
        return [LegState(int(x)) for x in self._ist[kernel.J_STATE : kernel.J_STATE + 2]]

    @property
    def leg_state(self) -> list[LegState]:
        """:class:`LegState` of the left (0) and right (1) leg; assignable (both ticks)."""
        return TurkeyWalkingCore.leg_state.fget(self)

    @leg_state.setter
    def leg_state(self, states) -> None:
        self._leg_state = [LegState(int(x)) for x in states]
        self._ist[kernel.J_STATE : kernel.J_STATE + 2] = self._leg_state

    @property
    def steps(self) -> int:
        """Touchdowns so far."""
        return self._steps

    @property
    def swing_params(self) -> SwingParameters:
        """The parameters the next swing will use (chosen at the last touchdown); assignable."""
        return self._swing_params

    @swing_params.setter
    def swing_params(self, params: SwingParameters) -> None:
        self._swing_params = params
        self._st[kernel.S_NEXT_END] = params.end_ahead_of_hip_m
        self._st[kernel.S_NEXT_T] = params.swing_time_s

    @property
    def params(self) -> TurkeyParameters:
        """Gains and set points; assigning new ones takes effect at the next tick."""
        return self._params

    @params.setter
    def params(self, params: TurkeyParameters) -> None:
        spec = self.robot.spec
        self._params = params
        self.ankle = AnkleControl(
            params.ankle_gain_nms_per_m,
            spec.toe_ahead_of_ankle_m,
            spec.heel_behind_ankle_m,
            params.cop_margin_m,
            spec.sole_below_ankle_m,
            spec.foot_mass_kg * GRAVITY_MPS2 * spec.foot_com_ahead_of_ankle_m,
        )
        fp, ip = self._pack_parameters()
        if hasattr(self, "_fp"):
            # In place: a batch (biped.control.batch_turkey) may tick these very arrays.
            self._fp[:] = fp
            self._ip[:] = ip
        else:
            self._fp, self._ip = fp, ip

    # -- the tick ---------------------------------------------------------------------------------

    def control(
        self, t_s: float, q: np.ndarray, v: np.ndarray, point_force_n: np.ndarray
    ) -> np.ndarray:
        """Joint torques (n_act,) from the sensors; the returned array is reused each tick.

        Parameters
        ----------
        t_s : float
            Time (s).
        q, v : numpy.ndarray
            Configuration (nq,) and velocity (nv,).
        point_force_n : numpy.ndarray
            Shape (n_points, 3): ground force on each contact point (N).
        """
        if self.fast:
            return self._control_fast(t_s, q, v, point_force_n)
        P = self.params
        qs = q.tolist()
        vs = v.tolist()
        points = point_force_n.tolist()
        pitch = qs[2]
        pitch_rate = vs[2]
        vx = vs[0]
        vz = vs[1]
        l1, l2 = self.l1, self.l2

        # Leg geometry: hip relative to ankle (x_rel, z_rel), link angles, foot loads.
        geo = []
        smooth_h = smooth_grade = 0.0
        if self._know == 2:  # the map, smoothed over a step about the hip
            smooth_h, smooth_grade = sense.smooth_ground(self._ground, qs[0], GROUND_WINDOW_M)
        for leg in (0, 1):
            i = self._q_leg[leg]
            hip, knee, ankle_angle = qs[i], qs[i + 1], qs[i + 2]
            th1 = pitch + hip
            th2 = th1 + knee
            s1, c1 = l1 * math.sin(th1), l1 * math.cos(th1)
            s2, c2 = l2 * math.sin(th2), l2 * math.cos(th2)
            heel_force = points[self._heel[leg]]
            toe_force = points[self._toe[leg]]
            heel = heel_force[2]
            toe = toe_force[2]
            # Hip height above the lower end of the sole (heel or toe), so that a foot rolling
            # onto its toe does not look like a sinking hip.
            phi = th2 + ankle_angle
            sp, cp = math.sin(phi), math.cos(phi)
            z_heel = sp * self.heel_m - cp * self.sole_m
            z_toe = -sp * self.toe_m - cp * self.sole_m
            height = c1 + c2 - (z_heel if z_heel < z_toe else z_toe)
            fx_foot = heel_force[0] + toe_force[0]
            load = heel + toe
            # What the terrain knowledge adds: the slope under the ankle, the hip above the
            # ground under it, the ground's force in the sole's frame (the sensed ones without).
            if self._know == 0:
                slope, above, sole_load, sole_fx, crouch, grade = (
                    0.0, height, load, fx_foot, 0.0, 0.0,
                )  # fmt: skip
            else:
                slope = sense.known_slope_rad(self._ground, qs[0] - (s1 + s2))
                if self._know == 1:
                    grade = slope
                    above = sense.hip_above_ground_m(height, s1 + s2, slope)
                else:
                    under = sense.sole_chord(
                        self._ground, qs[0] - (s1 + s2), self.heel_m, self.toe_m
                    )[0]
                    grade = smooth_grade
                    above = height + under - smooth_h
                sole_load, sole_fx = sense.slope_frame_forces(load, fx_foot, slope)
                crouch = sense.slope_crouch_m(grade, self.params.slope_crouch_run_m)
            geo.append(
                PlanarLegGeometry(
                    hip,
                    knee,
                    ankle_angle,
                    s1,
                    c1,
                    s2,
                    c2,
                    heel,
                    load,
                    height,
                    fx_foot,
                    slope,
                    above,
                    sole_load,
                    sole_fx,
                    crouch,
                    grade,
                )
            )

        tick = PlanarTick(geo, qs[0], vx, pitch, pitch_rate, qs[1], vz)
        self._step_states(t_s, tick)

        state = self._leg_state
        support = self._supports(geo[0].foot_load_n, geo[1].foot_load_n)
        tau = self.tau_nm
        lim = self._limit
        act = self._act
        swing_hip_tau = 0.0

        # Swing and toe-off legs: joint PD on the swing trajectory.
        for leg in (0, 1):
            if support[leg]:
                continue
            if state[leg] == LegState.SUPPORT:
                h, k, a = self._hold_torques(leg, vs)
            else:
                h, k, a = self._swing_torques(leg, t_s, tick, qs, vs)
            ia = act[leg]
            tau[ia[0]] = h
            tau[ia[1]] = k
            tau[ia[2]] = a
            swing_hip_tau += h

        n_support = support[0] + support[1]
        if n_support == 0:
            self._wrench = (0.0, 0.0, 0.0)
            self._parts = (0.0,) * 7
            return tau

        # Body height above the ground (the stance sole(s) without knowledge), the components.
        z = law.support_height_m(
            support[0], support[1], geo[0].hip_above_ground_m, geo[1].hip_above_ground_m
        )
        crouch = law.support_height_m(support[0], support[1], geo[0].crouch_m, geo[1].crouch_m)
        vz_set = 0.0
        if self._know > 0:  # the ground under the hip moves with it: rises or falls along it
            slope = law.support_height_m(support[0], support[1], geo[0].grade_rad, geo[1].grade_rad)
            vz_set = sense.slope_rise_m(slope, vx)
        hs, hd, hf = P.height.parts(z, vz, P.hip_height_m - crouch, vz_set)
        ps, pd, pf = P.pitch.parts(pitch, pitch_rate, P.pitch_desired_rad)
        fz = hs + hd + hf
        my = ps + (pd + pf)  # summed as the kernel sums it, so the two agree to the bit
        if n_support == 2:
            fx = 0.0
            # The damper of double support; with next-step on stairs too.
            if P.speed_mode == SPEED_MODES[0] or self._on_tread[0] or self._on_tread[1]:
                fx = P.speed_damper.force(vx, P.desired_speed_mps)
            self._parts = (hs, hd, hf, ps, pd + pf, fx, 0.0)
            self._double_support(tick, fx, fz, my, vx)
        else:
            leg = 0 if support[0] else 1
            g = geo[leg]
            low, high = self.ankle_torque_bounds(leg, tick, law.stance_load_n(g.sole_load_n, fz))
            tau_a = law.ankle_speed_torque_nm(
                self.ankle.gain_nms_per_m, vx, P.desired_speed_mps, low, high
            )
            x_rel = g.hip_ahead_of_knee_m + g.knee_ahead_of_ankle_m
            z_rel = g.hip_above_knee_m + g.knee_above_ankle_m
            fx = (x_rel * fz - my - tau_a) / z_rel
            self._parts = (hs, hd, hf, ps, pd + pf, 0.0, fx)
            ta, tk, th = self.stance_leg_torques(leg, tick, (fx, fz, my))
            ia = act[leg]
            if P.compensate_swing_hip:
                th -= swing_hip_tau
            tau[ia[0]] = law.clip_symmetric(th, lim[ia[0]])
            tau[ia[1]] = law.clip_symmetric(tk, lim[ia[1]])
            tau[ia[2]] = law.clip_symmetric(ta, lim[ia[2]])
        self._wrench = (fx, fz, my)
        return tau

    @property
    def wrench(self) -> np.ndarray:
        """(3,) the body wrench (F_x N, F_z N, M_y N m) the stance legs were last asked for."""
        if self.fast:
            return self._out[7:10].copy()
        return np.array(self._wrench)

    @property
    def wrench_parts(self) -> np.ndarray:
        """(7, 3) each virtual component's share of :attr:`wrench`, rows in
        :data:`WRENCH_PART_NAMES` (force parts in F_x or F_z, moment parts in M_y)."""
        hs, hd, hf, ps, pd, sx, ax = self._out[:7].tolist() if self.fast else self._parts
        return np.array(
            [
                [0.0, hs, 0.0],
                [0.0, hd, 0.0],
                [0.0, hf, 0.0],
                [0.0, 0.0, ps],
                [0.0, 0.0, pd],
                [sx, 0.0, 0.0],
                [ax, 0.0, 0.0],
            ]
        )

    # -- the planar robot's TurkeyRobot methods ----------------------------------------------------

    def gait_signals(self, leg: int, tick: PlanarTick, old: tuple[int, int]) -> GaitSignals:
        """The heel's and the foot's load, the ankle ahead of the hip, the other leg's state."""
        g = tick.geo[leg]
        ankle_ahead = -(g.hip_ahead_of_knee_m + g.knee_ahead_of_ankle_m)
        return GaitSignals(g.heel_load_n, g.foot_load_n, ankle_ahead, old[1 - leg])

    def touchdown(self, leg: int, t_s: float, tick: PlanarTick) -> None:
        """The placement policy's decision at ``leg``'s touchdown (:meth:`_ask_policy`)."""
        g = tick.geo[leg]
        other = tick.geo[1 - leg]
        self._ask_policy(
            t_s,
            tick.vx_mps,
            tick.pitch_rad,
            tick.x_m,
            g.hip_above_sole_m,
            -(g.hip_ahead_of_knee_m + g.knee_ahead_of_ankle_m),
            -(other.hip_ahead_of_knee_m + other.knee_ahead_of_ankle_m),
            self._last_stance_time_s,
        )

    def ankle_torque_bounds(self, leg: int, tick: PlanarTick, load_n: float) -> tuple[float, float]:
        """(low, high) ankle torque (N m) that keeps the centre of pressure on the sole, the
        ground's force along the sole counted (:func:`~biped.control.ankle.sole_interval_nm`;
        the horizontal force, without terrain knowledge)."""
        return self.ankle.limits_nm(load_n, tick.geo[leg].sole_force_x_n)

    def swing_joint_targets(
        self,
        leg: int,
        tick: PlanarTick,
        ankle_now_m: tuple[float, float],
        ankle_next_m: tuple[float, float],
    ) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """(hip, knee, ankle) targets now and a tick ahead: the two-link IK
        (:func:`~biped.control.planar_leg.two_link_ik`) of the ankle's (x, z) from the hip, the
        foot level at the body's pitch now and the pitch predicted a tick ahead."""
        pitch = tick.pitch_rad
        now = two_link_ik(ankle_now_m[0], ankle_now_m[1], pitch, self.l1, self.l2)
        ahead = pitch + tick.pitch_rate_radps * self.dt_s
        nxt = two_link_ik(ankle_next_m[0], ankle_next_m[1], ahead, self.l1, self.l2)
        return now, nxt

    def stance_leg_torques(
        self, leg: int, tick: PlanarTick, wrench: tuple[float, float, float]
    ) -> tuple[float, float, float]:
        """(ankle, knee, hip) torques ``J^T F`` of one stance leg for ``F = (F_x, F_z, M_y)``
        (the closed form of :mod:`biped.control.planar_leg`)."""
        g = tick.geo[leg]
        fx, fz, my = wrench
        s1, c1, s2, c2 = (
            g.hip_ahead_of_knee_m,
            g.hip_above_knee_m,
            g.knee_ahead_of_ankle_m,
            g.knee_above_ankle_m,
        )
        tau_a = -(c1 + c2) * fx + (s1 + s2) * fz - my
        tau_k = -c1 * fx + s1 * fz - my
        return tau_a, tau_k, -my

    # -- pieces of the tick -----------------------------------------------------------------------

    def _double_support(self, tick: PlanarTick, fx: float, fz: float, my: float, vx: float) -> None:
        geo = tick.geo
        gl, gr = geo
        weight_left = law.support_weight_left(gl.foot_load_n, gr.foot_load_n)
        # Ankle targets: the trailing ankle relieved; the leading ankle runs the local speed
        # control when placement (not the double-support damper) controls speed.
        tau_l = tau_r = 0.0
        P = self.params
        if P.speed_mode != SPEED_MODES[0]:
            lead = law.leading_leg(
                -(gl.hip_ahead_of_knee_m + gl.knee_ahead_of_ankle_m),
                -(gr.hip_ahead_of_knee_m + gr.knee_ahead_of_ankle_m),
            )
            low, high = self.ankle_torque_bounds(lead, tick, geo[lead].sole_load_n)
            tau_lead = law.ankle_speed_torque_nm(
                self.ankle.gain_nms_per_m, vx, P.desired_speed_mps, low, high
            )
            if lead == 0:
                tau_l = tau_lead
            else:
                tau_r = tau_lead
        fxl, fzl, myl = split_wrench(
            -(gl.hip_above_knee_m + gl.knee_above_ankle_m),
            gl.hip_ahead_of_knee_m + gl.knee_ahead_of_ankle_m,
            -1.0,
            -(gr.hip_above_knee_m + gr.knee_above_ankle_m),
            gr.hip_ahead_of_knee_m + gr.knee_ahead_of_ankle_m,
            -1.0,
            fx,
            fz,
            my,
            weight_left,
            tau_l,
            tau_r,
            P.split_eps_m2,
        )
        tau = self.tau_nm
        lim = self._limit
        for leg, (f0, f1, f2) in ((0, (fxl, fzl, myl)), (1, (fx - fxl, fz - fzl, my - myl))):
            ta, tk, th = self.stance_leg_torques(leg, tick, (f0, f1, f2))
            ta = law.clip_to(ta, *self.ankle_torque_bounds(leg, tick, geo[leg].sole_load_n))
            ia = self._act[leg]
            tau[ia[0]] = law.clip_symmetric(th, lim[ia[0]])
            tau[ia[1]] = law.clip_symmetric(tk, lim[ia[1]])
            tau[ia[2]] = law.clip_symmetric(ta, lim[ia[2]])

    def _hold_torques(self, leg: int, vs) -> tuple[float, float, float]:
        G = self.params.swing
        i = self._q_leg[leg]
        return (
            law.joint_damping_nm(G.hip_kd_nms_per_rad, vs[i]),
            law.joint_damping_nm(G.knee_kd_nms_per_rad, vs[i + 1]),
            law.joint_damping_nm(G.ankle_kd_nms_per_rad, vs[i + 2]),
        )

    def _swing_torques(self, leg, t_s, tick: PlanarTick, qs, vs) -> tuple[float, float, float]:
        P = self.params
        G = P.swing
        g = tick.geo[leg]
        if self._need_start[leg]:
            self._swing_start[leg] = (
                -(g.hip_ahead_of_knee_m + g.knee_ahead_of_ankle_m),
                -(g.hip_above_knee_m + g.knee_above_ankle_m),
            )
            self._need_start[leg] = False
            self._on_tread[leg] = False
            if self._know == 2:  # on stairs: a foothold on a tread, the swing timed to it
                sp = self._swing_of_leg[leg]
                other = tick.geo[1 - leg]
                foot_x, swing_t, on_stairs = sense.tread_step(
                    self._ground,
                    tick.x_m,
                    tick.vx_mps,
                    t_s - self._left_support_s[leg],
                    sp.swing_time_s,
                    sp.end_ahead_of_hip_m + sense.downhill_reach_m(tick.geo[1 - leg].grade_rad),
                    self._swing_start[leg][0],
                    tick.x_m - (other.hip_ahead_of_knee_m + other.knee_ahead_of_ankle_m),
                    self.heel_m,
                    self.toe_m,
                )
                if on_stairs:
                    self._on_tread[leg] = True
                    self._foot_x[leg] = foot_x
                    self._swing_of_leg[leg] = SwingParameters(sp.end_ahead_of_hip_m, swing_t)
        x0, z0 = self._swing_start[leg]
        sp = self._swing_of_leg[leg]
        t = t_s - self._left_support_s[leg]
        z_end = swing_end_height_m.py_func(P.hip_height_m, self.sole_m, G.end_below_sole_m)
        # With terrain knowledge: where the swing ends, and the slope the sole lands on.
        end_x = sp.end_ahead_of_hip_m
        foot = 0.0
        on_tread = self._on_tread[leg]
        if self._know == 1:
            foot = tick.geo[1 - leg].grade_rad
            z_end += sense.slope_rise_m(foot, end_x) + tick.geo[1 - leg].crouch_m
        elif self._know == 2:
            # Where the foot will land (the hip carried on at its speed to the swing's end,
            # the foot further ahead downhill): the swing ends on the sole's line there, in
            # the world, below the hip's height then.
            left_s = sp.swing_time_s - t
            left_s = left_s if left_s > 0.0 else 0.0
            hip_end = tick.x_m + tick.vx_mps * left_s
            if on_tread:  # a foothold on a tread, in the world
                end_x = self._foot_x[leg] - hip_end
            else:
                end_x += sense.downhill_reach_m(tick.geo[1 - leg].grade_rad)
            chord, foot = sense.sole_chord(self._ground, hip_end + end_x, self.heel_m, self.toe_m)
            z_end = sense.landing_end_m(
                chord, self.sole_m, G.end_below_sole_m, tick.z_m + tick.vz_mps * left_s
            )
        dt = self.dt_s
        xa, za = ankle_target(
            t,
            sp.swing_time_s,
            x0,
            z0,
            end_x,
            z_end,
            G.clearance_m,
            G.extend_rate_mps,
        )
        xb, zb = ankle_target(
            t + dt,
            sp.swing_time_s,
            x0,
            z0,
            end_x,
            z_end,
            G.clearance_m,
            G.extend_rate_mps,
        )
        if on_tread:
            # To a tread: the foot over its foothold before it comes down (the horizontal
            # profile run in a part of the swing's time), so that its heel clears the edge.
            lead_s = sp.swing_time_s * TREAD_X_LEAD
            xa = ankle_target(t, lead_s, x0, z0, end_x, z_end, 0.0, 0.0)[0]
            # A tick on, the end relative to the hip a tick on (after the swing's time the
            # foothold stays in the world as the hip moves on).
            left_b = sp.swing_time_s - t - dt
            left_b = left_b if left_b > 0.0 else 0.0
            end_b = self._foot_x[leg] - (tick.x_m + tick.vx_mps * (dt + left_b))
            xb = ankle_target(t + dt, lead_s, x0, z0, end_b, z_end, 0.0, 0.0)[0]
        if self._know == 2 and t < sp.swing_time_s:
            # Above the highest ground under and ahead of the sole, by the clearance bump
            # (to a tread, looking no further ahead than its toe will land).
            look_a = look_b = SWING_LOOKAHEAD_M
            if on_tread:
                look_a = sense.tread_lookahead_m(self._foot_x[leg], tick.x_m + xa)
                look_b = sense.tread_lookahead_m(
                    self._foot_x[leg], tick.x_m + tick.vx_mps * dt + xb
                )
            za = self._above_floor(tick.x_m + xa, tick.z_m, za, t, sp.swing_time_s, foot, look_a)
            zb = self._above_floor(
                tick.x_m + tick.vx_mps * dt + xb, tick.z_m + tick.vz_mps * dt, zb, t + dt,
                sp.swing_time_s, foot, look_b,
            )  # fmt: skip
            if on_tread:
                # Going up: the sole held above a riser's top until the sensed heel is past
                # its edge (the heel lands on the tread, not on the nosing).
                heel_floor = self._heel_floor_m(leg, tick, qs)
                if heel_floor > -math.inf:
                    low_a = heel_floor + self.sole_m - tick.z_m
                    za = low_a if za < low_a else za
                    low_b = heel_floor + self.sole_m - (tick.z_m + tick.vz_mps * dt)
                    zb = low_b if zb < low_b else zb
        (h0, k0, a0), (h1, k1, a1) = self.swing_joint_targets(leg, tick, (xa, za), (xb, zb))
        a0 -= foot  # the sole pitched to the ground it lands on (0 without knowledge)
        a1 -= foot
        i = self._q_leg[leg]
        inv = 1.0 / dt
        lim = self._limit
        ia = self._act[leg]
        th = law.joint_pd_nm(
            G.hip_kp_nm_per_rad, G.hip_kd_nms_per_rad, h0, (h1 - h0) * inv, qs[i], vs[i]
        )
        tk = law.joint_pd_nm(
            G.knee_kp_nm_per_rad, G.knee_kd_nms_per_rad, k0, (k1 - k0) * inv, qs[i + 1], vs[i + 1]
        )
        if self._leg_state[leg] == LegState.TOE_OFF:
            # (The push-off's bound leaves out the ground's horizontal force, as it always has.)
            ta = self.ankle.clip_nm(P.toe_off_ankle_torque_nm, g.sole_load_n)
        else:
            ta = law.joint_pd_nm(
                G.ankle_kp_nm_per_rad,
                G.ankle_kd_nms_per_rad,
                a0,
                (a1 - a0) * inv,
                qs[i + 2],
                vs[i + 2],
            )
        return (
            law.clip_symmetric(th, lim[ia[0]]),
            law.clip_symmetric(tk, lim[ia[1]]),
            law.clip_symmetric(ta, lim[ia[2]]),
        )

    def _heel_floor_m(self, leg: int, tick: PlanarTick, qs) -> float:
        """The lowest world height (m) the swing's target sole may take: ``clearance`` above
        the top of a riser whose edge the sensed heel is not yet past, on the way to the
        leg's tread foothold (:func:`~biped.control.footholds.heel_riser_floor_m`; ``-inf``
        if none)."""
        P = self.params
        g = tick.geo[leg]
        i = self._q_leg[leg]
        phi = tick.pitch_rad + qs[i] + qs[i + 1] + qs[i + 2]
        heel_x = tick.x_m - (g.hip_ahead_of_knee_m + g.knee_ahead_of_ankle_m)
        heel_x -= math.cos(phi) * self.heel_m + math.sin(phi) * self.sole_m
        return footholds.python.heel_riser_floor_m(
            self._ground,
            heel_x,
            self._foot_x[leg] - self.heel_m,
            P.stair_heel_clearance_m,
            P.stair_heel_gap_m,
        )

    def _above_floor(
        self,
        ankle_x_m: float,
        hip_z_m: float,
        z_m: float,
        t_s: float,
        swing_time_s: float,
        sole_slope: float,
        lookahead_m: float = SWING_LOOKAHEAD_M,
    ) -> float:
        """The swing ankle's target ``z_m`` (below the hip at world height ``hip_z_m``) raised
        to :func:`~biped.control.terrain_sense.swing_floor_ahead_m` at world ``ankle_x_m``,
        the floor's lift the clearance bump at ``t_s`` into the swing, looking
        ``lookahead_m`` ahead of the toe."""
        G = self.params.swing
        lift = G.clearance_m * clearance_bump.py_func(t_s / swing_time_s) - G.end_below_sole_m
        floor = sense.swing_floor_ahead_m(
            self._ground, ankle_x_m, self.heel_m, self.toe_m, self.sole_m, sole_slope, lift,
            lookahead_m,
        )  # fmt: skip
        low = floor - hip_z_m
        return low if z_m < low else z_m

    def _ask_policy(
        self,
        t_s: float,
        vx: float,
        pitch: float,
        x_m: float,
        height_m: float,
        landed_x: float,
        other_x: float,
        last_stance_time_s: float,
    ) -> None:
        step_speed, _ = self._step_means(t_s, x_m, 0.0, vx)
        # The trunk carries most of the mass; its centre sits above the hip, leaned by the pitch.
        spec = self.robot.spec
        com = spec.body_mass_kg * spec.body_com_above_hip_m * math.sin(pitch) / self.mass_kg
        known = self.known_slope_rad
        if known is not None:
            slope = float(known(x_m + landed_x))
        else:
            slope = self._known_slope_at(x_m + landed_x)
        rise, ahead = (0.0, 0.0) if self.known_riser is None else self.known_riser(x_m + landed_x)
        td = TouchdownState(
            t_s=t_s,
            hip_speed_mps=vx,
            step_mean_speed_mps=step_speed,
            hip_height_m=height_m,
            landed_ankle_ahead_of_hip_m=landed_x,
            step_length_m=landed_x - other_x,
            last_stance_time_s=last_stance_time_s,
            desired_speed_mps=self.params.desired_speed_mps,
            com_ahead_of_hip_m=com,
            ground_slope_rad=slope,
            next_rise_m=float(rise),
            next_riser_ahead_m=float(ahead),
        )
        self.decide(td, x_m)

    # -- the fast tick (biped.control.turkey_kernel) ---------------------------------------------

    def _control_fast(
        self, t_s: float, q: np.ndarray, v: np.ndarray, point_force_n: np.ndarray
    ) -> np.ndarray:
        fp, ip, st, ist, tau, out = self.kernel_arrays()
        landed = kernel.turkey_tick(
            t_s, q, v, point_force_n, fp, ip, st, ist, tau, out, self._ground
        )
        if landed >= 0:
            self.after_kernel_touchdown(t_s, q, v)
        return self.tau_nm

    def after_kernel_touchdown(self, t_s: float, q: np.ndarray, v: np.ndarray) -> None:
        """The placement policy's decision after a kernel tick reported a touchdown (the
        Python half of the fast tick; a batch of controllers calls it for the robots that
        landed)."""
        st = self._st
        self._ask_policy(
            t_s,
            float(v[0]),
            float(q[2]),
            float(q[0]),
            st[kernel.S_TD_HEIGHT],
            st[kernel.S_TD_LANDED_X],
            st[kernel.S_TD_OTHER_X],
            st[kernel.S_LAST_STANCE],
        )

    def kernel_arrays(self) -> tuple[np.ndarray, ...]:
        """The fast tick's arrays in :func:`~biped.control.turkey_kernel.turkey_tick`'s order
        after ``point_force_n``: float and int parameters, float and int state, torques,
        outputs."""
        return self._fp, self._ip, self._st, self._ist, self.tau_nm, self._out

    def move_kernel_arrays(self, arrays: tuple[np.ndarray, ...]) -> None:
        """Hold the fast tick's arrays in ``arrays`` (of :meth:`kernel_arrays`' shapes, rows
        of a batch's stacks, say): their values copied there, the tick reads and writes them
        from now on."""
        for new, old in zip(arrays, self.kernel_arrays(), strict=True):
            if new.shape != old.shape or new.dtype != old.dtype:
                raise ValueError(
                    f"kernel array of shape {new.shape} {new.dtype}, needs {old.shape} {old.dtype}"
                )
            new[...] = old
        self._fp, self._ip, self._st, self._ist, self.tau_nm, self._out = arrays

    def _pack_parameters(self) -> tuple[np.ndarray, np.ndarray]:
        P, G, S = self.params, self.params.swing, self.params.gait
        fp = np.zeros(kernel.N_FLOAT_PARAMS)
        a = self.ankle
        fp[kernel.F_L1], fp[kernel.F_L2], fp[kernel.F_SOLE] = self.l1, self.l2, self.sole_m
        fp[kernel.F_HEEL], fp[kernel.F_TOE], fp[kernel.F_MARGIN] = (
            self.heel_m,
            self.toe_m,
            a.margin_m,
        )
        fp[kernel.F_FOOT_W] = a.foot_weight_moment_nm
        fp[kernel.F_ZD], fp[kernel.F_KZ], fp[kernel.F_BZ] = (
            P.hip_height_m,
            P.height.stiffness_n_per_m,
            P.height.damping_ns_per_m,
        )
        fp[kernel.F_FFZ], fp[kernel.F_KP], fp[kernel.F_BP] = (
            P.height.feedforward_n,
            P.pitch.stiffness_nm_per_rad,
            P.pitch.damping_nms_per_rad,
        )
        fp[kernel.F_FFP], fp[kernel.F_PD] = P.pitch.feedforward_nm, P.pitch_desired_rad
        fp[kernel.F_BX], fp[kernel.F_VD], fp[kernel.F_BA] = (
            P.speed_damper.damping_ns_per_m,
            P.desired_speed_mps,
            a.gain_nms_per_m,
        )
        fp[kernel.F_TOE_OFF_TAU], fp[kernel.F_EPS] = P.toe_off_ankle_torque_nm, P.split_eps_m2
        fp[kernel.F_SUPPORT_LOAD] = self._support_load_n()
        fp[kernel.F_DS_DAMPER] = 1.0 if P.speed_mode == SPEED_MODES[0] else 0.0
        fp[kernel.F_COMPENSATE] = 1.0 if P.compensate_swing_hip else 0.0
        fp[kernel.F_MIN_SUPPORT], fp[kernel.F_TOE_OFF_HEEL], fp[kernel.F_BEHIND] = (
            S.min_support_time_s,
            S.toe_off_heel_force_n,
            S.behind_m,
        )
        fp[kernel.F_MAX_TOE_OFF], fp[kernel.F_LIFTOFF] = S.max_toe_off_time_s, S.liftoff_force_n
        fp[kernel.F_MIN_SWING], fp[kernel.F_TD_HEEL] = S.min_swing_time_s, S.touchdown_heel_force_n
        fp[kernel.F_HIP_KP], fp[kernel.F_HIP_KD] = G.hip_kp_nm_per_rad, G.hip_kd_nms_per_rad
        fp[kernel.F_KNEE_KP], fp[kernel.F_KNEE_KD] = G.knee_kp_nm_per_rad, G.knee_kd_nms_per_rad
        fp[kernel.F_ANK_KP], fp[kernel.F_ANK_KD] = G.ankle_kp_nm_per_rad, G.ankle_kd_nms_per_rad
        fp[kernel.F_CLEARANCE], fp[kernel.F_END_BELOW] = G.clearance_m, G.end_below_sole_m
        fp[kernel.F_EXTEND], fp[kernel.F_DT] = G.extend_rate_mps, self.dt_s
        fp[kernel.F_LIMIT : kernel.F_LIMIT + len(self._limit)] = self._limit
        fp[kernel.F_KNOWLEDGE] = self._know
        fp[kernel.F_CROUCH_RUN] = P.slope_crouch_run_m
        fp[kernel.F_HEEL_CLEARANCE] = P.stair_heel_clearance_m
        fp[kernel.F_HEEL_GAP] = P.stair_heel_gap_m
        ip = np.zeros(kernel.N_INT_PARAMS, dtype=np.int64)
        ip[kernel.I_QHIP : kernel.I_QHIP + 2] = self._q_leg
        ip[kernel.I_HEEL : kernel.I_HEEL + 2] = self._heel
        ip[kernel.I_TOE : kernel.I_TOE + 2] = self._toe
        ip[kernel.I_ACT : kernel.I_ACT + 6] = [j for leg in self._act for j in leg]
        return fp, ip

    def _reset_kernel_state(self, t_s: float, swing: int) -> None:
        st, ist = self._st, self._ist
        st[:] = 0.0
        st[kernel.S_ENTERED : kernel.S_ENTERED + 2] = t_s
        st[kernel.S_LEFT_SUPPORT : kernel.S_LEFT_SUPPORT + 2] = t_s
        st[kernel.S_SUPPORT_SINCE : kernel.S_SUPPORT_SINCE + 2] = t_s
        st[kernel.S_START_Z : kernel.S_START_Z + 2] = -0.8
        st[kernel.S_END_X : kernel.S_END_X + 2] = self.swing_params.end_ahead_of_hip_m
        st[kernel.S_SWING_T : kernel.S_SWING_T + 2] = self.swing_params.swing_time_s
        st[kernel.S_NEXT_END] = self.swing_params.end_ahead_of_hip_m
        st[kernel.S_NEXT_T] = self.swing_params.swing_time_s
        st[kernel.S_LAST_STANCE] = self._last_stance_time_s
        ist[:] = 0
        ist[kernel.J_STATE + swing] = LegState.SWING
        ist[kernel.J_NEED_START + swing] = 1
        self._out[:] = 0.0


__all__ = [
    "SPEED_MODES",
    "WRENCH_PART_NAMES",
    "TurkeyParameters",
    "TurkeyWalking",
]
