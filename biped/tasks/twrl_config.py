"""Everything that defines a TW-RL learning run, in one frozen, validated, JSON-ready dataclass.

A run is its :class:`TWRLConfig` and a seed; :meth:`TWRLConfig.to_dict` is what a run directory
records, and :meth:`TWRLConfig.from_dict` rebuilds the same config from it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, fields

from biped.control.presets import MAX_SPEED_MPS
from biped.control.terrain_sense import TERRAIN_KNOWLEDGE as CONTROLLER_TERRAIN_KNOWLEDGE
from biped.dynamics.mujoco_engine import ENGINES
from biped.dynamics.terrain import parse_terrain_spec
from biped.learning import APPROXIMATORS
from biped.learning.approximator import check_weight_count
from biped.robots.registry import SPECS
from biped.robots.specs import M2Spec
from biped.tasks.actions import ACTION_BASES, LEARN_MODES, PRESET_REACH_M, grid, make_action_set
from biped.tasks.conditions import MAX_PUSH_NS
from biped.tasks.failure import SPEED_WINDOW_MPS
from biped.tasks.observation import REWARDS, TERRAIN_KNOWLEDGE
from biped.validation import MAX_DURATION_S

#: With the terrain knowledge "local-slope", the state box along the slope is +- this (rad):
#: twice the steepest random slopes learned on here (0.1 rad); steeper slopes are clipped to it.
SLOPE_STATE_MAX_RAD = 0.2
#: With the terrain knowledge "next-riser": how far ahead of the landed ankle a riser is looked
#: for (m; more than the longest tread learned on, 0.4 m), the distance's state box 0..this;
#: the rise's box +- :data:`RISE_STATE_MAX_M` (m, beyond the tallest rise, 0.08 m); the CMAC's
#: tile widths along the two (m); 3 table cells and 3 GRBF centres along each.
NEXT_RISER_HORIZON_M = 0.5
RISE_STATE_MAX_M = 0.1
RISER_TILE_WIDTH_M = (0.08, 0.2)
#: ``initial_value`` is at least minus this: ten times the failure's return, -1.
MAX_INITIAL_DEPTH = 10.0
#: The most validation courses a run may ask for.
MAX_VALIDATION_COURSES = 100

_TUPLE_LENGTHS = {
    "random_speed_range_mps": 2,
    "speed_window_mps": 2,
    "push_interval_s": 2,
    "speed_command_interval_s": 2,
    "end_range_m": 3,
    "correction_range_m": 3,
    "swing_time_range_s": 3,
    "state_lower": 3,
    "state_upper": 3,
    "table_cells": 3,
    "cmac_tile_width": 3,
    "grbf_centres": 3,
    "lateral_range_m": 3,
    "lateral_correction_range_m": 3,
    "frontal_state_lower": 2,
    "frontal_state_upper": 2,
    "frontal_table_cells": 2,
    "frontal_cmac_tile_width": 2,
    "frontal_grbf_centres": 2,
    "lateral_speed_window_mps": 2,
    "random_sway_range_mps": 2,
}

#: What a 3D robot learns (``TWRLConfig.learn_planes``): the sagittal placement (the lateral by
#: the reference M2 rule), the frontal one (the sagittal by Raibert's rule), both as two agents,
#: or both as one agent over the joint state and the product of the action sets. A planar robot
#: learns "sagittal".
LEARN_PLANES = ("sagittal", "frontal", "both", "joint")
#: The fields only a 3D robot reads: :meth:`TWRLConfig.to_dict` leaves them out for a planar
#: robot, so that a planar run's record is what it was before they existed.
FIELDS_3D = (
    "learn_planes",
    "lateral_range_m",
    "frontal_state_lower",
    "frontal_state_upper",
    "frontal_table_cells",
    "frontal_cmac_tile_width",
    "frontal_roll_state",
    "frontal_grbf_centres",
    "lateral_speed_window_mps",
    "max_tilt_rad",
    "lateral_pushes_max_ns",
    "start_sway_mps",
    "random_sway_range_mps",
    "blame_by_plane",
    "sagittal_learns_frontal_failures",
    "lateral_action_base",
    "lateral_correction_range_m",
)
#: The 3D fields a 3D record leaves out at their defaults (the lateral base "none"), as
#: ``action_base``: every run before them records what it always did.
FIELDS_3D_AT_A_BASE = ("lateral_action_base", "lateral_correction_range_m")
#: What a 3D robot's frontal actions are (``TWRLConfig.lateral_action_base``): lateral end
#: positions, or outward corrections of the reference M2 lateral rule.
LATERAL_ACTION_BASES = ("none", "m2-reference")


def is_3d(robot: str) -> bool:
    """Whether the registered robot ``robot`` is a 3D one (M2's structure)."""
    spec = SPECS.get(robot)
    return spec is not None and issubclass(spec, M2Spec)


@dataclass(frozen=True)
class TWRLConfig:
    """A TW-RL learning run. Bad values raise ValueError naming the field.

    The state box and resolutions are in the state's order: hip speed (m/s), landed ankle ahead
    of the hip (m), step length (m).

    Attributes
    ----------
    robot : str
        Registered robot name.
    robot_params : tuple of str
        ``NAME=VALUE`` changes of the robot's spec.
    approximator : str
        "table", "cmac" or "grbf".
    learn : str
        "end-position", "swing-time" or "both".
    ankle_control : bool
        The stance ankle's local speed control on (its gain) or off (gain 0).
    ankle_gain_nms_per_m : float
        B_a when on (N m per m/s).
    desired_speed_mps : float
        The ankle control's set point v_d (m/s).
    random_start : bool
        One of the six start postures and a random speed each trial, instead of the fixed start.
    start_speed_mps : float
        Initial speed of the fixed start (m/s).
    random_speed_range_mps : tuple of float
        (low, high) of the random start's uniform speed (m/s).
    end_range_m : tuple of float
        (low, high, step) of the learned swing end positions ahead of the hip (m); with
        ``action_base`` "raibert" or "raibert-clipped" only its low and high are read: the
        reach the end position is clipped to; with "raibert-capped" its grid is the reach
        caps (each above -0.05 m).
    action_base : str
        What an end-position action is (:data:`~biped.tasks.actions.ACTION_BASES`): "none"
        (the default), the end position itself; "raibert", a correction of
        ``correction_range_m`` added to Raibert's end position for the touchdown state (the
        ``raibert`` preset's rule, k = 0.3 s, T_st = 0.2 s, without its summed speed error),
        clipped to ``end_range_m``'s low..high; "raibert-clipped" (planar robots), the
        correction added to that end position (its summed speed error included) clipped to the
        preset's own reach -0.05..0.25 m first, so that it moves the foot at every speed, the
        sum then clipped to ``end_range_m``'s low..high; "raibert-capped" (planar robots),
        each action a reach cap of ``end_range_m``'s grid: the preset's end position (its
        summed speed error included) clipped to -0.05 m .. the cap (the cap 0.25 m is the
        preset itself; ``correction_range_m`` unused, left at its default and not recorded).
        Planar robots learn "end-position"
        or "both" (each correction paired with every swing time of ``swing_time_range_s``);
        3D robots "end-position" only, and the base "raibert" only.
    correction_range_m : tuple of float
        (low, high, step) of the corrections with ``action_base`` "raibert" or
        "raibert-clipped" (m).
    swing_time_range_s : tuple of float
        (low, high, step) of the learned swing times (s).
    fixed_end_m, fixed_swing_time_s : float
        The end position (m) and swing time (s) held when that parameter is not learned.
    state_lower, state_upper : tuple of float
        The approximators' state box.
    table_cells : tuple of int
        Cells per dimension of the table.
    cmac_tile_width : tuple of float
        Tile widths of the CMAC.
    cmac_tilings : int
        Number of CMAC tilings.
    grbf_centres : tuple of int
        Centres per dimension of the Gaussian RBF network (widths: the spacing).
    alpha, gamma, epsilon : float
        Q-learning step size, discount and exploration (see
        :class:`~biped.learning.QLearningConfig`).
    trace_decay : float
        Lambda of Watkins' Q(lambda), in [0, 1]; 0 is one-step Q-learning. The default 0.5
        won over ten seeds on both flat protocols (the study ``state-use-*`` of
        :mod:`biped.experiments.protocols`).
    initial_value : float
        Q everywhere before learning, <= 0 (no return exceeds 0). 0 (the default) is
        optimistic: every untried action looks best until it fails. A negative value is
        optimistic only for actions worse than it: with the speed reward, whose every step
        costs ``-w |v_step - v_d|``, an untried action (at 0) otherwise always beats every tried
        one, also in the frozen greedy policy; ``-w e / (1 - gamma)`` makes an action that
        holds the speed within ``e`` m/s look better than an untried one.
    success_walk_s : float
        A trial that walks this long without failure ends learning (s).
    max_trials : int
        Learning gives up after this many trials.
    success_trials : int
        Learning ends when this many consecutive trials each walk ``success_walk_s`` without
        failure. 1 (the default) is the seed's rule: the first such trial ends learning, and
        one lucky course can end it; more asks the policy to walk several courses in a row
        (random terrain, starts or pushes differ from trial to trial), learning all along.
        At most ``max_trials``.
    validation_courses : int
        0 (the default: the seed's stopping rule alone), or N: when ``success_trials`` in a row
        have walked, learning ends only if the frozen greedy policy also walks at least
        ``validation_min_success`` of N fixed validation courses, drawn from streams that no
        learning run and no held-out evaluation uses (:mod:`biped.tasks.validation`); if not,
        learning goes on. At most :data:`MAX_VALIDATION_COURSES`.
    validation_min_success : float
        The fraction of the validation courses the frozen policy must walk, in (0, 1].
    validation_terrains : tuple of str
        () (the default: every validation course draws its ground from ``terrain``), or one
        terrain spec per validation course (``validation_courses`` of them, each a fixed
        ground: ``stairs:RISE_M:TREAD_M`` with numbers, not ranges), so that the validation
        set covers chosen corners of a drawn range rather than a few draws of it. The rest of
        a course (its start, pushes, commands) is drawn from its stream as without it.
        Left out of :meth:`to_dict` when () (a run's record is what it was before the field
        existed).
    max_step_interval_s : float
        No touchdown for this long is a failure ("stall"): standing still is not walking (s).
    min_hip_height_m : float
        The hip below this is a fall (m).
    speed_window_mps : tuple of float
        (low, high): the open interval the hip's mean forward speed must stay in (m/s); outside
        it is a failure of kind "speed". The default is the seed's -0.1..1.3 m/s. A push study
        may widen it, so that a failure tests the walk rather than a speed a push imposed (a
        10 N s push changes Spring Flamingo's speed by 0.7 m/s). Left out of :meth:`to_dict`
        when it is the default (a run's record is what it was before the field existed).
    speed_averaging_s : float
        The speed a failure tests is the hip's mean over this long (s), so that the
        millisecond jump of the hip's velocity at a foot strike is no failure.
    terrain : str
        The ground of every trial: ``flat``, ``slope:RAD``, ``random-slopes:MAX_RAD`` (drawn anew
        each trial from the run's generator), ``stairs:RISE_M:TREAD_M`` (negative rise: down),
        ``random-stairs:RISE_M:TREAD_M`` (flights up and down) or
        ``mixed:MAX_RAD:RISE_M:TREAD_M`` (flights and random slopes), a stair's numbers each a
        number or a range ``LO..HI`` drawn per trial;
        see :func:`~biped.dynamics.terrain.parse_terrain_spec`. Stored in its canonical text.
    pushes_max_ns : float
        Pushes on the trunk during every trial, forward or backward, of impulses uniform in
        [-pushes_max_ns, pushes_max_ns] (N s), each over 0.1 s; 0 for none
        (:func:`~biped.tasks.conditions.draw_pushes`).
    push_interval_s : tuple of float
        (low, high): the time to the first push, and between pushes, is uniform in it (s).
    speed_command_mps : tuple of float
        () for none (the default: ``desired_speed_mps`` holds), or (low, high): every trial
        commands a speed uniform in it (m/s), 0 < low <= high < 1.3, which the controller's
        ``desired_speed_mps`` follows and the learner sees as a fourth state component
        (its box is (low, high), 0.05 m/s wider each side when low = high; CMAC tiles half the
        range wide, at least 0.05 m/s; 3 table cells; 3 GRBF centres).
    speed_command_interval_s : tuple of float
        (low, high): the command changes after a time uniform in it, and again as long after
        (s); an interval longer than ``success_walk_s`` keeps one command per trial
        (:func:`~biped.tasks.conditions.draw_speed_commands`).
    reward : str
        "seed" (0 while walking, -1 on a failure) or "speed" (adds the term ``speed_error``,
        ``-speed_error_weight_per_mps |v_step - v_d|`` per step; see
        :func:`~biped.tasks.observation.reward`).
    speed_error_weight_per_mps : float
        The weight of the speed-error term (reward per m/s), >= 0.
    terrain_knowledge : str
        What the robot knows of the ground (:data:`~biped.tasks.observation.TERRAIN_KNOWLEDGE`):
        "none" (the default, the seed's: heights from the stance foot, nothing more), or
        "local-slope": the slope under the landed ankle at every touchdown, a last state
        component (box +-:data:`SLOPE_STATE_MAX_RAD`; 3 table cells; 3 GRBF centres); or
        "next-step": in that component, the grade of the ground from the landed ankle to 0.3 m
        ahead (a step's rise over its run; :func:`~biped.tasks.twrl.known_ground_rad`); or
        "next-riser": two last components instead, the rise of the first riser ahead of the
        landed ankle and how far ahead it starts (:func:`~biped.tasks.twrl.known_riser`;
        boxes +-:data:`RISE_STATE_MAX_M` and 0..:data:`NEXT_RISER_HORIZON_M`, CMAC tiles
        :data:`RISER_TILE_WIDTH_M`; planar robots only). The
        learner's knowledge; the controller's tick is ``controller_terrain_knowledge``. A 3D
        robot's sagittal agent (and a joint agent, after its sagittal numbers) sees it at the
        stance foot's ankle pitch axis; its frontal agent does not (the ground is a profile in
        x, level sideways), and ``learn_planes`` "frontal" refuses it.
    controller_terrain_knowledge : str
        What Turkey Walking's tick knows of the ground of every trial
        (:data:`~biped.control.terrain_sense.TERRAIN_KNOWLEDGE`): "none" (the default, the
        seed's), "local-slope" (the slope under each foot: the height set point above the ground
        under the hip, the swing ending on the slope with the sole pitched to it, the stance
        ankle's centre-of-pressure bound in the sole's frame) or "next-step" (also the ground
        where the swing lands and under its way: it clears a riser and reaches down a step).
        The learner's state does not change with it. M2's tick reads it once its kernel does.
    slope_tile_width_rad : float
        With "local-slope": the CMAC's tile width along the slope (rad), > 0.
    engine : str
        The physics engine every trial walks on (:data:`~biped.dynamics.mujoco_engine.ENGINES`):
        "ours" (the default, :class:`~biped.dynamics.simulator.Simulator`) or "mujoco"
        (:class:`~biped.dynamics.mujoco_engine.MujocoSimulator`, MuJoCo's own contact with
        parameters derived from our ground). A run learned on one and evaluated on the other
        is the sim-to-sim transfer (``biped evaluate RUN --engine``).
    init_agent : str
        "" (the default): learning starts from zero knowledge. Otherwise the path of a run
        directory (its ``checkpoint.npz``) or of a checkpoint, whose agents' weights the run
        starts from (learned on flat ground, say), read when the run starts and never again (a
        resumed run continues from its own checkpoint). Its approximator, state box and action
        set must be this config's (:mod:`biped.experiments.init_agent`). Left out of
        :meth:`to_dict` when "".

    The fields below are a 3D robot's (M2's); a planar robot ignores them and must keep
    ``learn_planes`` "sagittal" (:mod:`biped.tasks.frontal` has the frontal state and actions).

    learn_planes : str
        One of :data:`LEARN_PLANES`.
    lateral_range_m : tuple of float
        (low, high, step) of the learned lateral end positions of the swing ankle, outward of the
        body origin towards the swing leg's side (m): M2's hips are 0.092 m out.
    frontal_state_lower, frontal_state_upper : tuple of float
        The frontal agent's state box: lateral hip speed towards the swing side (m/s), landed
        ankle towards the swing side of the hip (m).
    frontal_table_cells, frontal_cmac_tile_width, frontal_grbf_centres : tuple
        The frontal agent's resolutions, as ``table_cells`` and the others for the sagittal.
    frontal_roll_state : bool
        The frontal state has the body roll towards the swing side (rad) as a third component
        (box +-``FRONTAL_ROLL_MAX_RAD`` of :mod:`biped.tasks.frontal`).
    lateral_speed_window_mps : tuple of float
        The open interval the mean lateral hip speed must stay in (m/s); outside it is a
        failure of kind "speed".
    max_tilt_rad : float
        A body rolled or pitched further than this has fallen (rad).
    lateral_pushes_max_ns : float
        Sideways pushes on the trunk, impulses uniform in +-this (N s) at the intervals of
        ``push_interval_s``, drawn after the forward ones; 0 for none.
    start_sway_mps : float
        Lateral speed of the fixed start towards its first stance foot (m/s).
    random_sway_range_mps : tuple of float
        (low, high) of the random start's uniform lateral speed towards its first stance foot
        (m/s); the random start also draws which foot stands first.
    blame_by_plane : bool
        A plane's agent is told, as the -1 of a failure, only the failures of its own plane and
        those of both (:attr:`~biped.tasks.failure.Failure.plane`); a failure of the other plane
        ends its walk as a time limit would, without a lesson. False (the class's default, every
        run before it existed): every agent learns every failure. The 3D task's default is True
        (:data:`TASK_DEFAULTS_3D`). A joint agent is told every failure either way.
    sagittal_learns_frontal_failures : bool
        With ``blame_by_plane``, the sagittal agent is told the frontal plane's failures too,
        as its own: only the frontal agent is spared the other plane's. The sagittal placement
        moves the lateral motion (a step's time and length set how far the sideways sway
        grows), so a sagittal agent never told of the lateral failures it causes learns
        placements that walk the fixed start and fail elsewhere by the lateral speed window
        (docs/learning.md). False (the class's default, every run before it existed); the 3D
        task's default is True (:data:`TASK_DEFAULTS_3D`).
    lateral_action_base : str
        What a frontal action is (:data:`LATERAL_ACTION_BASES`): "none" (the default), the
        lateral end position of ``lateral_range_m``; "m2-reference", an outward correction of
        ``lateral_correction_range_m`` added to the end of the ``m2-reference`` preset's
        lateral rule, followed through the swing and kept in its width band
        (:class:`~biped.tasks.planes.FollowingPlanePlacement`; ``learn_planes`` "frontal" or
        "both"). For a 3D robot ``action_base`` "raibert" likewise makes a sagittal action a
        correction of ``correction_range_m`` added to the 3D ``raibert`` preset's sagittal end
        (followed, its summed step error included, clipped to its reach -0.1..0.4 m, with its
        swing time; ``end_range_m`` unread; ``learn_planes`` "sagittal" or "both").
    lateral_correction_range_m : tuple of float
        (low, high, step) of the outward corrections with ``lateral_action_base``
        "m2-reference" (m).
    """

    robot: str = "spring-flamingo"
    robot_params: tuple[str, ...] = ()
    approximator: str = "cmac"
    learn: str = "end-position"
    ankle_control: bool = True
    ankle_gain_nms_per_m: float = 40.0
    desired_speed_mps: float = 0.5
    random_start: bool = False
    start_speed_mps: float = 0.4
    random_speed_range_mps: tuple[float, float] = (0.2, 0.6)
    end_range_m: tuple[float, float, float] = (-0.05, 0.35, 0.04)
    action_base: str = "none"
    correction_range_m: tuple[float, float, float] = (-0.08, 0.08, 0.02)
    swing_time_range_s: tuple[float, float, float] = (0.25, 0.45, 0.04)
    fixed_end_m: float = 0.12
    fixed_swing_time_s: float = 0.35
    state_lower: tuple[float, float, float] = (-0.1, -0.1, -0.1)
    state_upper: tuple[float, float, float] = (1.3, 0.4, 0.7)
    table_cells: tuple[int, int, int] = (2, 2, 2)
    cmac_tile_width: tuple[float, float, float] = (1.2, 0.5, 0.8)
    cmac_tilings: int = 8
    grbf_centres: tuple[int, int, int] = (3, 3, 3)
    alpha: float = 0.5
    gamma: float = 0.9
    epsilon: float = 0.0
    trace_decay: float = 0.5
    initial_value: float = 0.0
    success_walk_s: float = 100.0
    max_trials: int = 200
    success_trials: int = 1
    validation_courses: int = 0
    validation_min_success: float = 1.0
    validation_terrains: tuple[str, ...] = ()
    max_step_interval_s: float = 2.0
    min_hip_height_m: float = 0.5
    speed_window_mps: tuple[float, float] = SPEED_WINDOW_MPS
    speed_averaging_s: float = 0.1
    terrain: str = "flat"
    pushes_max_ns: float = 0.0
    push_interval_s: tuple[float, float] = (2.0, 6.0)
    speed_command_mps: tuple[float, ...] = ()
    speed_command_interval_s: tuple[float, float] = (20.0, 40.0)
    reward: str = "seed"
    speed_error_weight_per_mps: float = 1.0
    terrain_knowledge: str = "none"
    controller_terrain_knowledge: str = "none"
    slope_tile_width_rad: float = 0.1
    engine: str = "ours"
    init_agent: str = ""
    learn_planes: str = "sagittal"
    lateral_range_m: tuple[float, float, float] = (0.04, 0.16, 0.02)
    frontal_state_lower: tuple[float, float] = (-0.6, -0.35)
    frontal_state_upper: tuple[float, float] = (0.6, 0.05)
    frontal_table_cells: tuple[int, int] = (2, 2)
    frontal_cmac_tile_width: tuple[float, float] = (0.6, 0.2)
    frontal_roll_state: bool = False
    frontal_grbf_centres: tuple[int, int] = (3, 3)
    lateral_speed_window_mps: tuple[float, float] = (-0.6, 0.6)
    max_tilt_rad: float = 0.5
    lateral_pushes_max_ns: float = 0.0
    start_sway_mps: float = 0.15
    random_sway_range_mps: tuple[float, float] = (0.0, 0.3)
    blame_by_plane: bool = False
    sagittal_learns_frontal_failures: bool = False
    lateral_action_base: str = "none"
    lateral_correction_range_m: tuple[float, float, float] = (-0.06, 0.06, 0.02)

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, list):
                object.__setattr__(self, f.name, tuple(value))
        spec = parse_terrain_spec(self.terrain, "TWRLConfig.terrain")
        object.__setattr__(self, "terrain", spec.text)
        _check_choices(self)
        _check_numbers(self)
        _check_ranges(self)
        _check_size(self)

    def to_dict(self) -> dict:
        """JSON-ready: tuples as lists; a planar robot's without :data:`FIELDS_3D`; without
        ``init_agent`` when it is "" (a run from zero knowledge records what it always did); without
        ``speed_window_mps`` when it is the seed's; without ``action_base`` and
        ``correction_range_m`` when the base is "none" (without ``correction_range_m`` when
        it is "raibert-capped", which does not read it; ``lateral_action_base`` and
        ``lateral_correction_range_m`` likewise)."""
        skip = () if is_3d(self.robot) else FIELDS_3D
        skip += () if self.action_base != "none" else ("action_base", "correction_range_m")
        skip += ("correction_range_m",) if self.action_base == "raibert-capped" else ()
        skip += (
            ()
            if self.lateral_action_base != "none"
            else ("lateral_action_base", "lateral_correction_range_m")
        )
        skip += () if self.init_agent else ("init_agent",)
        skip += () if self.validation_terrains else ("validation_terrains",)
        skip += () if self.speed_window_mps != SPEED_WINDOW_MPS else ("speed_window_mps",)
        return {
            f.name: list(v) if isinstance(v := getattr(self, f.name), tuple) else v
            for f in fields(self)
            if f.name not in skip
        }

    @classmethod
    def from_dict(cls, data: dict) -> TWRLConfig:
        """The config of :meth:`to_dict`'s output; unknown keys are refused by name."""
        names = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - names)
        if unknown:
            raise ValueError(f"TWRLConfig has no field {', '.join(map(repr, unknown))}")
        return cls(**data)

    def replace(self, **changes: object) -> TWRLConfig:
        """A copy with ``changes`` (validated)."""
        return dataclasses.replace(self, **changes)


#: What the TW-RL task of a 3D robot changes from :class:`TWRLConfig`'s defaults
#: (:func:`task_defaults`): both planes learned, as two agents; sideways pushes, without which a
#: constant lateral placement already walks; and M2's own sagittal actions. Spring Flamingo's
#: -0.05..0.35 m every 0.04 m are 11 end positions of which M2 walks 6 s from its start on 2
#: to 4 (held constant without pushes: 0.03 and 0.07 m with any of the 7 lateral ends, -0.01
#: and 0.11 m with some; 0.15 m and beyond fall or run off within 3 s), so 7 to 9 of the 11
#: actions its agent tries at every new state are lost trials, and
#: a failure anywhere (the CMAC's tiles span the state box) sends it back to them; M2's
#: -0.04..0.20 m every 0.03 m are 9 actions around its band, 5 of them in it (docs/learning.md:
#: 6 of 10 seeds walked 100 s within 150 trials with the planar range, 9 of 10 with this).
#: The frontal agent is told only the failures of its own plane (and of both): told every
#: failure, the frontal agent of seed 6 learned a narrow stance that walked 60 s by trial 22,
#: then lost it to the next trials' sagittal failures (walking backwards, pitching over) and
#: never found it again in 150 trials. The sagittal agent is told every failure
#: (``sagittal_learns_frontal_failures``): spared the frontal ones, it learned placements that
#: walked the fixed start and fell out of the lateral speed window on held-out random starts
#: (median 0.17 of 20 over seeds 0..9; seed 2's sagittal agent with the frontal agent learned
#: told every failure 0.05, the converse pair 1.00). With both: trials to 100 s 36, 63, 6, 21,
#: 12, 41, 16, 3, 6, 26, held out median 0.80 (docs/learning.md). The step size is half the
#: planar one, 0.25: with 0.5, one failure after a long walk moved the walking actions' Q half
#: way to -1 across the wide tiles, and from random starts seed 3 walked 89 s at trial 29, then
#: 1 to 3 s trials to trial 200, from starts the capture point walks (docs/learning.md).
TASK_DEFAULTS_3D = {
    "alpha": 0.25,
    "learn_planes": "both",
    "lateral_pushes_max_ns": 5.0,
    "end_range_m": (-0.04, 0.20, 0.03),
    "blame_by_plane": True,
    "sagittal_learns_frontal_failures": True,
}


def task_defaults(robot: str) -> TWRLConfig:
    """The default learning task of robot ``robot``: :class:`TWRLConfig`'s defaults, with
    :data:`TASK_DEFAULTS_3D` for a 3D robot."""
    return TWRLConfig(robot=robot, **(TASK_DEFAULTS_3D if is_3d(robot) else {}))


def _fail(name: str, rule: str, value: object) -> None:
    raise ValueError(f"TWRLConfig.{name} {rule}, got {value!r}")


def _is_number(x: object) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def _check_choices(c: TWRLConfig) -> None:
    if c.approximator not in APPROXIMATORS:
        _fail("approximator", f"must be one of {', '.join(APPROXIMATORS)}", c.approximator)
    if c.reward not in REWARDS:
        _fail("reward", f"must be one of {', '.join(REWARDS)}", c.reward)
    if c.controller_terrain_knowledge not in CONTROLLER_TERRAIN_KNOWLEDGE:
        _fail(
            "controller_terrain_knowledge",
            f"must be one of {', '.join(CONTROLLER_TERRAIN_KNOWLEDGE)}",
            c.controller_terrain_knowledge,
        )
    if c.terrain_knowledge not in TERRAIN_KNOWLEDGE:
        _fail(
            "terrain_knowledge", f"must be one of {', '.join(TERRAIN_KNOWLEDGE)}",
            c.terrain_knowledge,
        )  # fmt: skip
    if c.engine not in ENGINES:
        _fail("engine", f"must be one of {', '.join(ENGINES)}", c.engine)
    if c.learn not in LEARN_MODES:
        _fail("learn", f"must be one of {', '.join(LEARN_MODES)}", c.learn)
    if c.action_base not in ACTION_BASES:
        _fail("action_base", f"must be one of {', '.join(ACTION_BASES)}", c.action_base)
    if c.action_base != "none":
        planar = not (isinstance(c.robot, str) and is_3d(c.robot))
        if not planar and c.action_base != "raibert":
            _fail("action_base", "must be 'none' or 'raibert' for a 3D robot", c.action_base)
        allowed = ("end-position", "both") if planar else ("end-position",)
        if c.learn not in allowed:
            _fail("action_base", "corrects the end position: needs learn "
                  f"{' or '.join(repr(a) for a in allowed)}, not {c.learn!r}",
                  c.action_base)  # fmt: skip
        if c.action_base == "raibert-capped":
            default = TWRLConfig.__dataclass_fields__["correction_range_m"].default
            if tuple(c.correction_range_m) != default:
                _fail("correction_range_m", "is not read with action_base 'raibert-capped' "
                      f"(its actions are end_range_m's caps): leave it at {default}",
                      c.correction_range_m)  # fmt: skip
        if not planar and c.learn_planes not in ("sagittal", "both"):
            _fail("action_base", "corrects a sagittal agent's end position: a 3D robot needs "
                  f"learn_planes 'sagittal' or 'both', not {c.learn_planes!r}",
                  c.action_base)  # fmt: skip
    if c.lateral_action_base not in LATERAL_ACTION_BASES:
        _fail("lateral_action_base", f"must be one of {', '.join(LATERAL_ACTION_BASES)}",
              c.lateral_action_base)  # fmt: skip
    if c.lateral_action_base != "none":
        if isinstance(c.robot, str) and not is_3d(c.robot):
            _fail("lateral_action_base", "must be 'none' for a planar robot",
                  c.lateral_action_base)  # fmt: skip
        if c.learn_planes not in ("frontal", "both"):
            _fail("lateral_action_base", "corrects a frontal agent's lateral end: needs "
                  f"learn_planes 'frontal' or 'both', not {c.learn_planes!r}",
                  c.lateral_action_base)  # fmt: skip
    if c.learn_planes not in LEARN_PLANES:
        _fail("learn_planes", f"must be one of {', '.join(LEARN_PLANES)}", c.learn_planes)
    if c.learn_planes != "sagittal" and isinstance(c.robot, str) and not is_3d(c.robot):
        _fail("learn_planes", "must be 'sagittal' for a planar robot", c.learn_planes)
    if (
        c.terrain_knowledge != "none"
        and c.learn_planes == "frontal"
        and isinstance(c.robot, str)
        and is_3d(c.robot)
    ):
        _fail("terrain_knowledge", "is a state component of a 3D robot's sagittal or joint "
              "agent (the ground is a profile in x: sideways it is level); learn_planes "
              "'frontal' learns neither: give terrain_knowledge 'none'",
              c.terrain_knowledge)  # fmt: skip
    if c.terrain_knowledge == "next-riser" and isinstance(c.robot, str) and is_3d(c.robot):
        _fail("terrain_knowledge", "'next-riser' is a planar robot's state (a 3D robot's "
              "agents know 'none', 'local-slope' or 'next-step')", c.terrain_knowledge)  # fmt: skip
    for name in (
        "ankle_control",
        "random_start",
        "frontal_roll_state",
        "blame_by_plane",
        "sagittal_learns_frontal_failures",
    ):
        if not isinstance(getattr(c, name), bool):
            _fail(name, "must be true or false", getattr(c, name))
    if not isinstance(c.robot, str) or not c.robot:
        _fail("robot", "must be a robot name", c.robot)
    if not isinstance(c.init_agent, str):
        _fail("init_agent", 'must be a path (a run directory or checkpoint) or ""', c.init_agent)
    if not isinstance(c.robot_params, tuple) or not all(
        isinstance(p, str) and "=" in p for p in c.robot_params
    ):
        _fail("robot_params", "must be NAME=VALUE strings", c.robot_params)


def _check_numbers(c: TWRLConfig) -> None:
    for name, length in _TUPLE_LENGTHS.items():
        value = getattr(c, name)
        if not (isinstance(value, tuple) and len(value) == length and all(map(_is_number, value))):
            _fail(name, f"must be {length} finite numbers", value)
    positive = (
        "start_speed_mps",
        "fixed_swing_time_s",
        "alpha",
        "success_walk_s",
        "max_step_interval_s",
        "min_hip_height_m",
        "speed_averaging_s",
        "slope_tile_width_rad",
        "max_tilt_rad",
    )
    for name in positive:
        if not (_is_number(getattr(c, name)) and getattr(c, name) > 0.0):
            _fail(name, "must be a positive number", getattr(c, name))
    finite = (
        "ankle_gain_nms_per_m",
        "desired_speed_mps",
        "fixed_end_m",
        "pushes_max_ns",
        "speed_error_weight_per_mps",
        "start_sway_mps",
    )
    for name in finite:
        if not _is_number(getattr(c, name)):
            _fail(name, "must be a finite number", getattr(c, name))
    if c.speed_error_weight_per_mps < 0.0:
        _fail("speed_error_weight_per_mps", "must be >= 0", c.speed_error_weight_per_mps)
    command = c.speed_command_mps
    if not (
        isinstance(command, tuple) and len(command) in (0, 2) and all(map(_is_number, command))
    ):
        _fail("speed_command_mps", "must be [] (none) or [low, high] in m/s", command)
    window_high = c.speed_window_mps[1]  # two finite numbers: checked above
    if command and not 0.0 < command[0] <= command[1] < window_high:
        _fail(
            "speed_command_mps",
            f"must be (low, high) with 0 < low <= high < {window_high:g} m/s (speed_window_mps)",
            command,
        )
    if c.ankle_gain_nms_per_m < 0.0:
        _fail("ankle_gain_nms_per_m", "must be >= 0", c.ankle_gain_nms_per_m)
    for name in ("gamma", "epsilon", "trace_decay"):
        if not (_is_number(getattr(c, name)) and 0.0 <= getattr(c, name) <= 1.0):
            _fail(name, "must be in [0, 1]", getattr(c, name))
    if c.alpha > 1.0:
        _fail("alpha", "must be in (0, 1]", c.alpha)
    if not (_is_number(c.initial_value) and -MAX_INITIAL_DEPTH <= c.initial_value <= 0.0):
        _fail("initial_value", f"must be in [-{MAX_INITIAL_DEPTH:g}, 0]", c.initial_value)
    # The same ranges as the command line's (walk --speed, --duration).
    for name in ("desired_speed_mps", "start_speed_mps"):
        if not 0.0 < getattr(c, name) <= MAX_SPEED_MPS:
            _fail(name, f"must be in (0, {MAX_SPEED_MPS:g}] m/s", getattr(c, name))
    for name in ("success_walk_s", "max_step_interval_s"):
        if not getattr(c, name) <= MAX_DURATION_S:
            _fail(name, f"must be at most {MAX_DURATION_S:g} s", getattr(c, name))
    if not 0.001 <= c.speed_averaging_s <= 1.0:
        _fail("speed_averaging_s", "must be in [0.001, 1] s", c.speed_averaging_s)
    for name in ("max_trials", "cmac_tilings", "success_trials"):
        value = getattr(c, name)
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            _fail(name, "must be a positive integer", value)


def _check_ranges(c: TWRLConfig) -> None:
    courses = c.validation_courses
    if (
        isinstance(courses, bool)
        or not isinstance(courses, int)
        or not (0 <= courses <= MAX_VALIDATION_COURSES)
    ):
        _fail("validation_courses", f"must be an integer in [0, {MAX_VALIDATION_COURSES}]", courses)
    rate = c.validation_min_success
    if not (_is_number(rate) and 0.0 < rate <= 1.0):
        _fail("validation_min_success", "must be in (0, 1]", rate)
    terrains = c.validation_terrains
    if not isinstance(terrains, tuple) or not all(isinstance(t, str) for t in terrains):
        _fail("validation_terrains", "must be terrain specs (strings)", terrains)
    if terrains:
        if len(terrains) != courses:
            _fail("validation_terrains", f"must name one terrain per validation course "
                  f"(validation_courses = {courses}), got {len(terrains)}", terrains)  # fmt: skip
        for text in terrains:
            if parse_terrain_spec(text, "TWRLConfig.validation_terrains").random:
                _fail("validation_terrains", "must each be a fixed ground (numbers, not "
                      f"ranges LO..HI, nor a random kind); got {text!r}", terrains)  # fmt: skip
    if c.success_trials > c.max_trials:
        _fail("success_trials", f"must be at most max_trials ({c.max_trials})", c.success_trials)
    for name in ("table_cells", "grbf_centres"):
        value = getattr(c, name)
        if not all(isinstance(n, int) and not isinstance(n, bool) and n >= 1 for n in value):
            _fail(name, "must be positive integers", value)
    if not all(x > 0.0 for x in c.cmac_tile_width):
        _fail("cmac_tile_width", "must be positive", c.cmac_tile_width)
    if not all(lo < hi for lo, hi in zip(c.state_lower, c.state_upper, strict=True)):
        _fail("state_upper", f"must exceed state_lower {c.state_lower} everywhere", c.state_upper)
    for name in ("pushes_max_ns", "lateral_pushes_max_ns"):
        if not 0.0 <= getattr(c, name) <= MAX_PUSH_NS:
            _fail(name, f"must be in [0, {MAX_PUSH_NS:g}] N s", getattr(c, name))
    if c.lateral_pushes_max_ns > 0.0 and isinstance(c.robot, str) and not is_3d(c.robot):
        _fail("lateral_pushes_max_ns", "must be 0 for a planar robot", c.lateral_pushes_max_ns)
    for name in ("frontal_table_cells", "frontal_grbf_centres"):
        value = getattr(c, name)
        if not all(isinstance(n, int) and not isinstance(n, bool) and n >= 1 for n in value):
            _fail(name, "must be positive integers", value)
    if not all(x > 0.0 for x in c.frontal_cmac_tile_width):
        _fail("frontal_cmac_tile_width", "must be positive", c.frontal_cmac_tile_width)
    lower, upper = c.frontal_state_lower, c.frontal_state_upper
    if not all(lo < hi for lo, hi in zip(lower, upper, strict=True)):
        _fail("frontal_state_upper", f"must exceed frontal_state_lower {lower}", upper)
    low, high = c.speed_window_mps
    if not -MAX_SPEED_MPS <= low < 0.0 < high <= MAX_SPEED_MPS:
        _fail(
            "speed_window_mps",
            f"must be (low, high) with -{MAX_SPEED_MPS:g} <= low < 0 < high "
            f"<= {MAX_SPEED_MPS:g} m/s",
            (low, high),
        )
    low, high = c.lateral_speed_window_mps
    if not low < 0.0 < high:
        _fail(
            "lateral_speed_window_mps", "must be (low, high) with low < 0 < high (m/s)", (low, high)
        )
    low, high = c.random_sway_range_mps
    if not -MAX_SPEED_MPS <= low <= high <= MAX_SPEED_MPS:
        _fail(
            "random_sway_range_mps",
            f"must be (low, high) with -{MAX_SPEED_MPS:g} <= low <= high <= {MAX_SPEED_MPS:g} m/s",
            (low, high),
        )
    if not c.max_tilt_rad < math.pi / 2.0:
        _fail("max_tilt_rad", "must be in (0, pi/2) rad", c.max_tilt_rad)
    grid("TWRLConfig.lateral_range_m", *c.lateral_range_m)
    grid("TWRLConfig.lateral_correction_range_m", *c.lateral_correction_range_m)
    for name in ("push_interval_s", "speed_command_interval_s"):
        low, high = getattr(c, name)
        if not 0.0 < low <= high:
            _fail(name, "must be (low, high) with 0 < low <= high (s)", (low, high))
    low, high = c.random_speed_range_mps
    if not 0.0 <= low <= high <= MAX_SPEED_MPS:
        _fail(
            "random_speed_range_mps",
            f"must be (low, high) with 0 <= low <= high <= {MAX_SPEED_MPS:g} m/s",
            (low, high),
        )
    grid("TWRLConfig.end_range_m", *c.end_range_m)
    grid("TWRLConfig.correction_range_m", *c.correction_range_m)
    if c.action_base == "raibert-capped":
        if not (c.end_range_m[0] < c.end_range_m[1] and c.end_range_m[0] > PRESET_REACH_M[0]):
            _fail("end_range_m", "must have low < high and low above the preset's low reach "
                  f"{PRESET_REACH_M[0]:g} m (its grid the reach caps, with action_base "
                  "'raibert-capped')", c.end_range_m)  # fmt: skip
    elif c.action_base != "none" and not c.end_range_m[0] < c.end_range_m[1]:
        _fail("end_range_m", "must have low < high (the reach of the end position, with "
              f"action_base {c.action_base!r})", c.end_range_m)  # fmt: skip
    grid("TWRLConfig.swing_time_range_s", *c.swing_time_range_s)
    if not c.swing_time_range_s[0] > 0.0:
        _fail("swing_time_range_s", "must start above 0 s", c.swing_time_range_s)


def _check_size(c: TWRLConfig) -> None:
    """Refuse an approximator too large to allocate (memory bound), before anything runs."""
    actions = make_action_set(
        c.learn, c.end_range_m, c.swing_time_range_s, c.fixed_end_m, c.fixed_swing_time_s,
        c.action_base, c.correction_range_m,
    )  # fmt: skip
    if c.approximator == "table":
        what, n_features, remedy = "table_cells", math.prod(c.table_cells), "use fewer cells"
    elif c.approximator == "grbf":
        what, n_features, remedy = "grbf_centres", math.prod(c.grbf_centres), "use fewer centres"
    else:
        box = zip(c.state_lower, c.state_upper, c.cmac_tile_width, strict=True)
        tiles = math.prod(math.ceil(min((hi - lo) / w, 2.0**62)) + 1 for lo, hi, w in box)
        if c.terrain_knowledge in ("local-slope", "next-step"):
            extent = 2.0 * SLOPE_STATE_MAX_RAD / c.slope_tile_width_rad
            tiles *= math.ceil(min(extent, 2.0**62)) + 1
        elif c.terrain_knowledge == "next-riser":
            extents = (2.0 * RISE_STATE_MAX_M, NEXT_RISER_HORIZON_M)
            tiles *= math.prod(
                math.ceil(e / w) + 1 for e, w in zip(extents, RISER_TILE_WIDTH_M, strict=True)
            )
        what, n_features, remedy = "cmac_tile_width", c.cmac_tilings * tiles, "widen the tiles"
    try:
        check_weight_count(what, n_features, actions.n_actions, remedy)
        if is_3d(c.robot) and c.learn_planes != "sagittal":
            lateral = (
                c.lateral_correction_range_m
                if c.lateral_action_base != "none"
                else c.lateral_range_m
            )
            n_lateral = len(grid("lateral_range_m", *lateral))
            if c.approximator == "table":
                what, frontal = "frontal_table_cells", math.prod(c.frontal_table_cells)
            elif c.approximator == "grbf":
                what, frontal = "frontal_grbf_centres", math.prod(c.frontal_grbf_centres)
            else:
                box = zip(
                    c.frontal_state_lower, c.frontal_state_upper, c.frontal_cmac_tile_width,
                    strict=True,
                )  # fmt: skip
                frontal = c.cmac_tilings * math.prod(
                    math.ceil(min((hi - lo) / w, 2.0**62)) + 1 for lo, hi, w in box
                )
                what = "frontal_cmac_tile_width"
            if c.learn_planes == "joint":
                check_weight_count(
                    what, n_features * frontal, actions.n_actions * n_lateral, remedy
                )
            else:
                check_weight_count(what, frontal, n_lateral, remedy)
    except ValueError as err:
        raise ValueError(f"TWRLConfig.{err}") from None
