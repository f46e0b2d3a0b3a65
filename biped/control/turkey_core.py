"""The skeleton of a Turkey Walking controller, shared by the planar and the 3D robot.

:class:`TurkeyWalkingCore` is what :class:`~biped.control.turkey.TurkeyWalking` (Spring
Flamingo) and :class:`~biped.control.turkey3d.TurkeyWalking3D` (M2) have in common above the
arithmetic of a tick (which is :mod:`biped.control.turkey_laws`): the per-leg gait clocks and
the state machine's stepping (:func:`~biped.control.gait.next_leg_state`), the touchdown's
bookkeeping and the foot-placement policy's decisions, the episode's reset, and the controller's
call signature. A robot adds what only it knows, the methods of :class:`TurkeyRobot`:

- how its sensors feed the state machine (:meth:`TurkeyRobot.gait_signals`) and what the
  placement policy sees at a touchdown (:meth:`TurkeyRobot.touchdown`);
- its leg: the VMC transform of a stance leg (:meth:`TurkeyRobot.stance_leg_torques`), the
  swing leg's inverse kinematics (:meth:`TurkeyRobot.swing_joint_targets`) and how the sole
  bounds the centre of pressure (:meth:`TurkeyRobot.ankle_torque_bounds`).

The Numba ticks (:mod:`biped.control.turkey_kernel`, :mod:`biped.control.turkey3d_kernel`) are
per robot, each held equal to its Python twin by the tests; they share the compiled state
machine (:func:`~biped.control.gait.leg_state_after`), the swing profile
(:func:`~biped.control.swing.ankle_target`) and the laws of :mod:`biped.control.turkey_laws`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any, NamedTuple, Protocol, runtime_checkable

import numpy as np

from biped.control.footholds import has_risers
from biped.control.gait import LegState, enter_leg_state, next_leg_state
from biped.control.placement import SwingParameters, TouchdownState
from biped.control.terrain_sense import GROUND_WINDOW_M, ground_knots, knowledge_code
from biped.control.terrain_sense import python as sense
from biped.control.turkey_laws import python as law

_enter_leg_state = enter_leg_state.py_func

#: The legs, index 0 and 1.
SIDES = ("left", "right")


class GaitSignals(NamedTuple):
    """What the state machine reads of one leg on one tick
    (:func:`~biped.control.gait.next_leg_state`'s sensor arguments).

    Attributes
    ----------
    heel_load_n : float
        The touchdown and toe-off signal: the heel's normal force (N).
    foot_load_n : float
        The whole foot's normal force (N), the lift-off signal.
    ankle_ahead_of_hip_m : float
        The leg's ankle ahead of the hip (m); negative behind.
    other_state : int
        The other leg's :class:`~biped.control.gait.LegState` as this leg should see it.
    """

    heel_load_n: float
    foot_load_n: float
    ankle_ahead_of_hip_m: float
    other_state: int


@runtime_checkable
class TurkeyRobot(Protocol):
    """The per-robot half of a Turkey Walking controller: what :class:`TurkeyWalkingCore`
    calls, and the three leg pieces that each robot's tick computes its own way.

    ``tick`` is the robot's record of one tick's sensing (its leg geometry, body attitude and
    speed), ``geometry`` one leg's part of it.
    """

    def gait_signals(self, leg: int, tick: Any, old: tuple[int, int]) -> GaitSignals:
        """The state machine's view of ``leg``, ``old`` the legs' states before this tick."""
        ...

    def touchdown(self, leg: int, t_s: float, tick: Any) -> None:
        """``leg`` landed: ask the placement policy (:meth:`TurkeyWalkingCore.decide`)."""
        ...

    def stance_leg_torques(self, leg: int, tick: Any, wrench: Any) -> Any:
        """The VMC transform ``tau = J^T W``: the joint torques of a stance leg that put the
        body wrench ``W`` on the body (planar ``(F_x, F_z, M_y)``, spatial ``(F, M)``)."""
        ...

    def swing_joint_targets(self, leg: int, tick: Any, ankle_now_m: Any, ankle_next_m: Any) -> Any:
        """The swing leg's inverse kinematics: joint targets that put the ankle at
        ``ankle_now_m`` now and at ``ankle_next_m`` a tick ahead (the body's motion over the
        tick predicted), for the swing PD's targets and their rates."""
        ...

    def ankle_torque_bounds(self, leg: int, tick: Any, load_n: float) -> Any:
        """The ankle torque intervals (N m) that keep the centre of pressure on the sole
        under the normal force ``load_n``: (low, high) of the pitch joint, and of the roll
        joint where the robot has one."""
        ...


class TurkeyWalkingCore(ABC):
    """The robot-independent half of the readable Turkey Walking tick (see the module).

    A subclass sets ``params`` (with ``gait`` and ``desired_speed_mps``), ``placement`` and
    ``fast``, implements :class:`TurkeyRobot`, and keeps its kernel's state in step through
    :meth:`_kernel_leg_states` and the ``swing_params`` setter.

    Attributes
    ----------
    touchdowns : list of TouchdownState
        Every touchdown so far.
    """

    # -- the episode -------------------------------------------------------------------------

    def _reset_gait(self, t_s: float, first_swing: str, last_stance_time_s: float) -> int:
        """The gait clocks at the start of a walk: the ``first_swing`` leg (returned, 0 or 1)
        begins its swing, the other supports."""
        if first_swing not in SIDES:
            raise ValueError(f"first_swing must be 'left' or 'right', got {first_swing!r}")
        swing = SIDES.index(first_swing)
        self._leg_state = [LegState.SUPPORT, LegState.SUPPORT]
        self._leg_state[swing] = LegState.SWING
        self._entered_s = [t_s, t_s]
        self._left_support_s = [t_s, t_s]
        self._support_since_s = [t_s, t_s]
        self._last_stance_time_s = last_stance_time_s
        #: The last touchdown's time and body position (x, y; None before the first).
        self._last_touchdown: tuple[float, float | None, float] = (t_s, None, 0.0)
        self._need_start = [False, False]
        self._need_start[swing] = True
        self.touchdowns: list[TouchdownState] = []
        self._steps = 0
        return swing

    def _first_decision(self, state: TouchdownState) -> None:
        """The placement policy starts afresh and chooses the first swing from ``state``."""
        reset_policy = getattr(self.placement, "reset", None)
        if reset_policy is not None:
            reset_policy()
        self.swing_params = self.placement.choose(state)
        self._swing_of_leg: list[SwingParameters] = [self.swing_params, self.swing_params]

    # -- the ground --------------------------------------------------------------------------

    def _set_ground(self, terrain, terrain_knowledge: str) -> None:
        """Remember ``terrain`` and what the tick knows of it (:mod:`biped.control.terrain_sense`):
        its knots for the kernel, the knowledge's code, and whether it knows stairs (a terrain
        with risers, known with ``"next-step"``)."""
        code = knowledge_code(terrain_knowledge)
        if code > 0 and terrain is None:
            raise ValueError(
                f"terrain_knowledge {terrain_knowledge!r} needs the terrain: give terrain="
            )
        self.terrain = terrain
        self.terrain_knowledge = terrain_knowledge
        self._know = code
        self._ground = ground_knots(terrain)
        self._knows_stairs = code == 2 and has_risers(self._ground)
        notify = self.on_ground_change
        if notify is not None:
            notify(self._ground)

    #: Called with the new knots when the terrain changes (a batch holding this controller
    #: keeps its slot's copy so; None: nobody).
    on_ground_change = None

    @property
    def ground_knots(self) -> np.ndarray:
        """The (2, n) terrain knots the fast tick reads (level ground without a terrain)."""
        return self._ground

    def set_terrain(self, terrain, terrain_knowledge: str) -> None:
        """Walk on ``terrain`` (a :class:`~biped.dynamics.terrain.Terrain`, or None) knowing
        ``terrain_knowledge`` of it (:data:`~biped.control.terrain_sense.TERRAIN_KNOWLEDGE`);
        takes effect at the next tick."""
        self._set_ground(terrain, terrain_knowledge)
        self.params = self.params  # the kernel's parameters carry the knowledge

    def _known_slope_at(self, x_m: float) -> float:
        """The slope at ``x_m`` (rad) as the tick knows it: 0 without knowledge, the slope
        under the foot with ``"local-slope"``, the map's smoothed over a step with
        ``"next-step"`` (a staircase's mean slope; :func:`~biped.control.terrain_sense.
        smooth_ground`)."""
        if self._know == 0:
            return 0.0
        if self._know == 1:
            return float(sense.known_slope_rad(self._ground, float(x_m)))
        return float(sense.smooth_ground(self._ground, float(x_m), GROUND_WINDOW_M)[1])

    # -- the gait ----------------------------------------------------------------------------

    @abstractmethod
    def _kernel_leg_states(self) -> list[LegState]:
        """The legs' states in the kernel's state (the fast tick's)."""

    @property
    def leg_state(self) -> list[LegState]:
        """The left (0) and right (1) leg's :class:`~biped.control.gait.LegState`."""
        if self.fast:
            return self._kernel_leg_states()
        return self._leg_state

    def _step_states(self, t_s: float, tick: Any) -> None:
        """One tick of the per-leg state machine with its clocks: a leg leaving SUPPORT takes
        the policy's last decision as its swing, a leg landing is a touchdown."""
        P = self.params
        state = self._leg_state
        old = (state[0], state[1])
        for leg in (0, 1):
            g = self.gait_signals(leg, tick, old)
            new = next_leg_state(
                P.gait,
                old[leg],
                t_s - self._entered_s[leg],
                t_s - self._left_support_s[leg],
                g.heel_load_n,
                g.foot_load_n,
                g.ankle_ahead_of_hip_m,
                g.other_state,
                self._swing_of_leg[leg].swing_time_s,
            )
            if new == old[leg]:
                continue
            state[leg] = LegState(new)
            stood_s = _enter_leg_state(
                leg, new, t_s, self._entered_s, self._left_support_s, self._support_since_s
            )
            if new == LegState.TOE_OFF:
                self._last_stance_time_s = stood_s
                self.leaving_support(leg, t_s, tick)
                self._swing_of_leg[leg] = self.swing_params
                self._need_start[leg] = True
            elif new == LegState.SUPPORT:
                self.touchdown(leg, t_s, tick)

    def _support_load_n(self) -> float:
        """The load above which a foot in SUPPORT is one (N): ``params.stair_support_load_n``
        on stairs the tick knows (a foot just landed on the higher tread carries a few N while
        the trailing leg still lifts the body), else ``params.support_load_n``."""
        P = self.params
        return P.stair_support_load_n if self._knows_stairs else P.support_load_n

    def _supports(self, left_load_n: float, right_load_n: float) -> tuple[bool, bool]:
        """Which legs take part in the body wrench
        (:func:`~biped.control.turkey_laws.leg_supports` with :meth:`_support_load_n`)."""
        state = self._leg_state
        unloaded = self._support_load_n()
        return (
            bool(law.leg_supports(state[0], left_load_n, unloaded)),
            bool(law.leg_supports(state[1], right_load_n, unloaded)),
        )

    def leaving_support(self, leg: int, t_s: float, tick: Any) -> None:
        """``leg`` leaves SUPPORT on this tick, before it takes the policy's last decision as
        its swing; nothing by default."""
        return

    # -- the placement policy ----------------------------------------------------------------

    def _step_means(self, t_s: float, x_m: float, y_m: float, vx: float) -> tuple[float, float]:
        """The body's mean forward and lateral speed since the last touchdown (m/s); ``vx``
        and 0 before the first or on the same tick."""
        t_last, x_last, y_last = self._last_touchdown
        if x_last is None or t_s <= t_last:
            return vx, 0.0
        return (x_m - x_last) / (t_s - t_last), (y_m - y_last) / (t_s - t_last)

    def decide(self, state: TouchdownState, x_m: float | None = None, y_m: float = 0.0) -> None:
        """Ask the placement policy for the next swing from ``state``; with the body position
        ``x_m``, ``y_m`` the state is a touchdown's: recorded, counted, and the start of the
        next step's means."""
        if x_m is not None:
            self._last_touchdown = (state.t_s, x_m, y_m)
            self.touchdowns.append(state)
            self._steps += 1
        self.swing_params = self.placement.choose(state)

    # -- the call ----------------------------------------------------------------------------

    def __call__(self, t_s: float, sensors) -> np.ndarray:
        """:meth:`control` from an object with ``q``, ``v`` and ``point_force_n``."""
        return self.control(t_s, sensors.q, sensors.v, sensors.point_force_n)

    @property
    def desired_speed_mps(self) -> float:
        """v_d (m/s)."""
        return self.params.desired_speed_mps

    def set_desired_speed(self, speed_mps: float) -> None:
        """Change v_d."""
        from dataclasses import replace

        self.params = replace(self.params, desired_speed_mps=float(speed_mps))


__all__ = ["SIDES", "GaitSignals", "TurkeyRobot", "TurkeyWalkingCore"]
