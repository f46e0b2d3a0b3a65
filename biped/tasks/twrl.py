"""TW-RL: Turkey Walking whose foot placement is learned by Q-learning, trial after trial.

:class:`WalkingTask` holds the robot, the simulator, the controller (Turkey Walking in
placement mode, its set points scaled to the robot) and a :class:`LearnedPlacement`. A trial
starts from the fixed start (legs parallel, 0.4 m/s) or a random one, walks until a failure
(fall, speed out of the window, a body part on the ground, a stall) or until
``success_walk_s``, and learns at every touchdown. :func:`learn` runs trials until one walks
``success_walk_s`` without failure or ``max_trials`` is reached; its whole state between trials
is a :class:`Progress` (the learner, the generator, the records), which is what a checkpoint
holds.

Every random draw (tie-breaks, start postures and speeds, random terrains) comes from the run's
one ``numpy.random.Generator``, so a seed reproduces a run bit for bit. A trial's start and
surroundings are its :class:`~biped.tasks.conditions.TrialConditions`:
:meth:`WalkingTask.conditions` draws them, :meth:`WalkingTask.begin` sets the simulator up in
them; learning and the evaluation of a frozen policy share both.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from biped.control.placement import FootPlacementPolicy, TouchdownState
from biped.control.terrain_sense import RISER_RISE_PER_RUN
from biped.control.turkey import TurkeyParameters, TurkeyWalking
from biped.control.turkey3d import Turkey3DParameters, TurkeyWalking3D
from biped.dynamics.mujoco_engine import make_simulator
from biped.dynamics.simulator import Sensors, SimulationDiverged
from biped.dynamics.terrain import Terrain, parse_terrain_spec
from biped.learning import QLearner, QLearningConfig, make_approximator
from biped.robots import make_robot
from biped.robots.robot import Robot
from biped.tasks.actions import ActionSet, grid, make_action_set
from biped.tasks.conditions import TrialConditions, draw_pushes, draw_speed_commands
from biped.tasks.failure import Failure, FailureCheck, FailureCheck3D, MeanSpeed
from biped.tasks.frontal import (
    FRONTAL_ROLL_CELLS,
    FRONTAL_ROLL_CENTRES,
    FRONTAL_ROLL_MAX_RAD,
    FRONTAL_ROLL_TILE_RAD,
    LateralActions,
    lateral_actions,
)
from biped.tasks.frozen import FrozenPolicy
from biped.tasks.learned import LearnedPlacement
from biped.tasks.observation import STATE_NAMES
from biped.tasks.planes import (
    PLANE_AGENTS,
    PlanePlacement,
    frontal_observer,
    joint_observer,
    joint_swing,
    plane_placement,
    sagittal_observer,
)
from biped.tasks.scaling import scaled_turkey_parameters
from biped.tasks.starts import (
    Start,
    posture_start,
    random_posture_start,
    random_start_3d,
    start_3d,
)
from biped.tasks.twrl_config import (
    NEXT_RISER_HORIZON_M,
    RISE_STATE_MAX_M,
    RISER_TILE_WIDTH_M,
    SLOPE_STATE_MAX_RAD,
    TWRLConfig,
    is_3d,
)
from biped.tasks.validation import Validation, validate

#: How often (control ticks) the posture and stall checks run; the speed is checked every tick.
CHECK_EVERY_TICKS = 10


@dataclass(frozen=True)
class Episode:
    """One walk of a policy from a start, as :meth:`WalkingTask.run_episode` returns it.

    Attributes
    ----------
    start : Start
        Where it started.
    walk_s : float
        Time walked before the failure, or ``success_walk_s`` (s).
    failure : Failure or None
        Why it ended; None if it walked ``success_walk_s``.
    steps : int
        Touchdowns.
    distance_m : float
        Forward distance of the hip (m).
    lateral_drift_m : float or None
        A 3D robot's sideways distance of the body origin from its start, at the end (m).
    roll_rms_rad : float or None
        A 3D robot's body roll RMS over the walk's posture checks (rad).
    speed_errors_mps : tuple of float or None
        With speed commands (``TWRLConfig.speed_command_mps``): at each touchdown of the walk,
        in order, ``|v_step - v_d|`` (m/s), the quantity the ``"speed"`` reward weighs
        (:mod:`biped.tasks.observation`): ``v_step`` the hip's mean forward speed since the
        previous touchdown (at the walk's first touchdown, the hip speed there), ``v_d`` the
        command in force at the touchdown. The start's decision is no touchdown and is not in
        it. None without speed commands.
    """

    start: Start
    walk_s: float
    failure: Failure | None
    steps: int
    distance_m: float
    lateral_drift_m: float | None = None
    roll_rms_rad: float | None = None
    speed_errors_mps: tuple[float, ...] | None = None

    @classmethod
    def ended(
        cls,
        start: Start,
        walk_s: float,
        failure: Failure | None,
        steps: int,
        start_xy_m: tuple[float, float],
        end_q: np.ndarray,
        check=None,
        touchdowns: Sequence[TouchdownState] | None = None,
    ) -> Episode:
        """The episode of a walk that began with the base at ``start_xy_m`` (m) and ended at
        the configuration ``end_q``; a 3D robot's ``check`` (its posture check) gives the roll
        RMS, and the lateral drift is measured, only when it is given. ``touchdowns`` (the
        controller's, given only when the walk has speed commands) give ``speed_errors_mps``:
        those of its last ``steps``, this walk's."""
        x0, y0 = start_xy_m
        distance_m = float(end_q[0]) - x0
        errors = None
        if touchdowns is not None:
            walked = touchdowns[len(touchdowns) - int(steps) :] if steps else ()
            errors = tuple(abs(td.step_mean_speed_mps - td.desired_speed_mps) for td in walked)
        if check is None:
            return cls(start, walk_s, failure, int(steps), distance_m, speed_errors_mps=errors)
        drift_m = abs(float(end_q[1]) - y0)
        roll = check.roll_rms_rad()
        return cls(start, walk_s, failure, int(steps), distance_m, drift_m, roll, errors)


@dataclass(frozen=True)
class EpisodePlan:
    """An episode ready to walk (:meth:`WalkingTask.plan_episode`).

    Attributes
    ----------
    conditions : TrialConditions
        Its start, terrain, pushes and speed commands.
    controller : TurkeyWalking or TurkeyWalking3D
        Its controller, with the episode's parameters and policy (not yet reset).
    """

    conditions: TrialConditions
    controller: TurkeyWalking | TurkeyWalking3D


@dataclass(frozen=True)
class TrialRecord:
    """One trial.

    Attributes
    ----------
    trial : int
        1-based.
    walk_s : float
        Time walked before the failure, or ``success_walk_s`` (s).
    steps : int
        Touchdowns.
    failure : str
        Kind of failure (:data:`~biped.tasks.observation.FAILURE_KINDS`), "" if none.
    reason : str
        The failure in words.
    sim_s : float
        Simulated time of the run so far, this trial included (s).
    posture : int
        Start posture index.
    start_speed_mps : float
        Initial speed (m/s).
    distance_m : float
        Forward distance of the hip (m).
    """

    trial: int
    walk_s: float
    steps: int
    failure: str
    reason: str
    sim_s: float
    posture: int
    start_speed_mps: float
    distance_m: float


def controller_parameters(
    config: TWRLConfig, robot: Robot
) -> TurkeyParameters | Turkey3DParameters:
    """Turkey Walking in placement mode, the ankle on or off, scaled to ``robot``.

    A 3D robot walks under :class:`~biped.control.turkey3d.TurkeyWalking3D` with its own
    defaults; "ankle on" is its stance ankle's pitch and roll controls at their default gains
    (``ankle_gain_nms_per_m`` is the planar robot's), "off" both at 0.
    """
    if not robot.planar:
        params = Turkey3DParameters(desired_speed_mps=config.desired_speed_mps)
        if config.ankle_control:
            return params
        return replace(params, ankle_pitch_gain_nms_per_m=0.0, ankle_roll_gain_nms_per_m=0.0)
    gain = config.ankle_gain_nms_per_m if config.ankle_control else 0.0
    base = TurkeyParameters(
        desired_speed_mps=config.desired_speed_mps,
        speed_mode="placement",
        ankle_gain_nms_per_m=gain,
    )
    return scaled_turkey_parameters(robot, base)


def action_set(config: TWRLConfig) -> ActionSet:
    """The discrete actions of ``config``: for a 3D robot with ``action_base`` "raibert", the
    corrections of ``correction_range_m`` as plain values (the placement adds them to the
    followed base rule: :func:`~biped.tasks.planes.plane_placement`)."""
    if config.action_base != "none" and is_3d(config.robot):
        corrections = grid("TWRLConfig.correction_range_m", *config.correction_range_m)
        return ActionSet(corrections, (config.fixed_swing_time_s,))
    return make_action_set(
        config.learn,
        config.end_range_m,
        config.swing_time_range_s,
        config.fixed_end_m,
        config.fixed_swing_time_s,
        config.action_base,
        config.correction_range_m,
    )


#: The commanded speed's resolution in the state, with speed commands (see TWRLConfig).
COMMAND_TABLE_CELLS = 3
COMMAND_GRBF_CENTRES = 3
#: The narrowest the command's dimension of the box and of a CMAC tile gets (m/s).
MIN_COMMAND_WIDTH_MPS = 0.05
#: The ground slope's resolution in the state, with the terrain knowledge "local-slope".
SLOPE_TABLE_CELLS = 3
SLOPE_GRBF_CENTRES = 3


#: With the terrain knowledge "next-step": how far ahead of the landed ankle the ground's grade
#: is taken (m), about a step.
NEXT_STEP_AHEAD_M = 0.3


def knows_slope(config: TWRLConfig) -> bool:
    """Whether the learner of ``config`` sees the ground in one last state component (the
    slope under its landed foot, or the grade of the next step)."""
    return config.terrain_knowledge in ("local-slope", "next-step")


def knows_riser(config: TWRLConfig) -> bool:
    """Whether the learner of ``config`` sees the next riser (two last state components:
    its rise and its distance ahead of the landed ankle, terrain knowledge "next-riser")."""
    return config.terrain_knowledge == "next-riser"


def _riser_segments(terrain: Terrain) -> np.ndarray:
    """Which knot segments of ``terrain``'s profile are risers: steeper than the controller's
    :data:`~biped.control.terrain_sense.MAX_KNOWN_SLOPE_RAD` (no sole stands on them), read as
    its tangent :data:`~biped.control.terrain_sense.RISER_RISE_PER_RUN`, as the controller does."""
    return np.abs(np.diff(terrain.z_m)) > RISER_RISE_PER_RUN * np.diff(terrain.x_m)


def next_riser(
    terrain: Terrain,
    x_m: float,
    horizon_m: float = NEXT_RISER_HORIZON_M,
    steep: np.ndarray | None = None,
):
    """The first riser of ``terrain`` that starts ahead of ``x_m``: ``(rise_m, ahead_m)``,
    its rise (m, the height change over its segments, negative down) and how far ahead of
    ``x_m`` it starts (m); ``(0.0, horizon_m)`` if none starts within ``horizon_m``.

    A riser is a run of consecutive knot segments each steeper than
    :data:`~biped.control.terrain_sense.MAX_KNOWN_SLOPE_RAD`; slopes, however long, are none.
    ``steep``: the terrain's :func:`_riser_segments`, when the caller holds them already.
    """
    x, z = terrain.x_m, terrain.z_m
    if steep is None:
        steep = _riser_segments(terrain)
    i = int(np.searchsorted(x, x_m, side="right"))  # the first knot strictly ahead of x_m
    n = steep.size
    while i < n and not steep[i]:
        i += 1
    if i >= n or x[i] - x_m > horizon_m:
        return 0.0, float(horizon_m)
    j = i
    while j < n and steep[j]:
        j += 1
    return float(z[j] - z[i]), float(x[i] - x_m)


def known_riser(config: TWRLConfig, terrain: Terrain):
    """What the learner of ``config`` is told of the next riser of ``terrain`` at a landed
    ankle's x: :func:`next_riser` there ("next-riser"); None for any other knowledge."""
    if not knows_riser(config):
        return None
    steep = _riser_segments(terrain)  # once per terrain, not at every touchdown

    def riser_ahead(x_m: float) -> tuple[float, float]:
        return next_riser(terrain, x_m, steep=steep)

    return riser_ahead


def known_ground_rad(config: TWRLConfig, terrain: Terrain) -> Callable[[float], float] | None:
    """What the learner of ``config`` is told of ``terrain`` at a landed ankle's x (rad): the
    slope there ("local-slope"), or the grade of the ground from there to
    :data:`NEXT_STEP_AHEAD_M` ahead, ``atan((h(x + L) - h(x)) / L)`` ("next-step": a step's rise
    over that run); None for "none"."""
    if config.terrain_knowledge == "local-slope":
        return terrain.slope_rad
    if config.terrain_knowledge == "next-step":
        height = terrain.height_m

        def grade_ahead_rad(x_m: float) -> float:
            rise = height(x_m + NEXT_STEP_AHEAD_M) - height(x_m)
            return math.atan2(rise, NEXT_STEP_AHEAD_M)

        return grade_ahead_rad
    return None


def state_box(config: TWRLConfig) -> tuple[list[float], list[float]]:
    """The approximators' state box: the config's, then the command's range with commands,
    then +-``SLOPE_STATE_MAX_RAD`` with the terrain knowledge "local-slope" or "next-step", or
    the rise's +-``RISE_STATE_MAX_M`` and the distance's 0..``NEXT_RISER_HORIZON_M`` with
    "next-riser"."""
    lower, upper = list(config.state_lower), list(config.state_upper)
    if config.speed_command_mps:
        low, high = config.speed_command_mps
        if high - low < MIN_COMMAND_WIDTH_MPS:
            low, high = low - MIN_COMMAND_WIDTH_MPS, high + MIN_COMMAND_WIDTH_MPS
        lower.append(low)
        upper.append(high)
    if knows_slope(config):
        lower.append(-SLOPE_STATE_MAX_RAD)
        upper.append(SLOPE_STATE_MAX_RAD)
    if knows_riser(config):
        lower += [-RISE_STATE_MAX_M, 0.0]
        upper += [RISE_STATE_MAX_M, NEXT_RISER_HORIZON_M]
    return lower, upper


def approximator_options(config: TWRLConfig) -> dict:
    """The keyword options of ``config.approximator``'s constructor."""
    command = bool(config.speed_command_mps)
    slope = knows_slope(config)
    riser = 2 * knows_riser(config)
    if config.approximator == "table":
        cells = [COMMAND_TABLE_CELLS] * command + [SLOPE_TABLE_CELLS] * (slope + riser)
        return {"n_cells": list(config.table_cells) + cells}
    if config.approximator == "cmac":
        widths = list(config.cmac_tile_width)
        if command:
            low, high = config.speed_command_mps
            if high - low < MIN_COMMAND_WIDTH_MPS:
                low, high = low - MIN_COMMAND_WIDTH_MPS, high + MIN_COMMAND_WIDTH_MPS
            widths.append(max((high - low) / 2.0, MIN_COMMAND_WIDTH_MPS))
        if slope:
            widths.append(config.slope_tile_width_rad)
        if riser:
            widths += list(RISER_TILE_WIDTH_M)
        return {"tile_width": widths, "n_tilings": config.cmac_tilings}
    centres = [COMMAND_GRBF_CENTRES] * command + [SLOPE_GRBF_CENTRES] * (slope + riser)
    return {"n_centres": list(config.grbf_centres) + centres}


def agent_names(config: TWRLConfig) -> tuple[str, ...]:
    """The agents a run of ``config`` learns (:data:`~biped.tasks.planes.PLANE_AGENTS`): a planar
    robot's one sagittal agent; a 3D robot's by ``learn_planes``."""
    return PLANE_AGENTS[config.learn_planes] if is_3d(config.robot) else ("sagittal",)


def frontal_action_set(config: TWRLConfig) -> LateralActions:
    """The frontal agent's lateral end positions (with ``lateral_action_base``, its outward
    corrections of the base rule's: :func:`~biped.tasks.planes.plane_placement`)."""
    if config.lateral_action_base != "none":
        return lateral_actions(config.lateral_correction_range_m, config.fixed_swing_time_s)
    return lateral_actions(config.lateral_range_m, config.fixed_swing_time_s)


def frontal_box(config: TWRLConfig) -> tuple[list[float], list[float], dict]:
    """The frontal agent's state box and approximator options (:mod:`biped.tasks.frontal`)."""
    lower, upper = list(config.frontal_state_lower), list(config.frontal_state_upper)
    roll = config.frontal_roll_state
    if roll:
        lower.append(-FRONTAL_ROLL_MAX_RAD)
        upper.append(FRONTAL_ROLL_MAX_RAD)
    if config.approximator == "table":
        options = {"n_cells": list(config.frontal_table_cells) + [FRONTAL_ROLL_CELLS] * roll}
    elif config.approximator == "cmac":
        widths = list(config.frontal_cmac_tile_width) + [FRONTAL_ROLL_TILE_RAD] * roll
        options = {"tile_width": widths, "n_tilings": config.cmac_tilings}
    else:
        options = {"n_centres": list(config.frontal_grbf_centres) + [FRONTAL_ROLL_CENTRES] * roll}
    return lower, upper, options


def agent_box(config: TWRLConfig, name: str) -> tuple[list[float], list[float], dict, int]:
    """Agent ``name``'s state box, approximator options and number of actions."""
    if name == "sagittal":
        lower, upper = state_box(config)
        return lower, upper, approximator_options(config), action_set(config).n_actions
    f_lower, f_upper, f_options = frontal_box(config)
    n_lateral = frontal_action_set(config).n_actions
    if name == "frontal":
        return f_lower, f_upper, f_options, n_lateral
    lower, upper = state_box(config)
    options = approximator_options(config)
    joint = {key: list(value) + list(f_options[key]) for key, value in options.items()
             if key != "n_tilings"}  # fmt: skip
    if "n_tilings" in options:
        joint["n_tilings"] = options["n_tilings"]
    return lower + f_lower, upper + f_upper, joint, action_set(config).n_actions * n_lateral


def new_learners(config: TWRLConfig) -> list[QLearner]:
    """The zero-knowledge learners of :func:`agent_names`, in that order."""
    return [_zero_learner(config, *agent_box(config, name)) for name in agent_names(config)]


def new_learner(config: TWRLConfig) -> QLearner:
    """A learner with zero knowledge: Q = ``config.initial_value`` everywhere (0 by default,
    optimistic, since rewards are <= 0); the first of :func:`new_learners`."""
    return _zero_learner(config, *agent_box(config, agent_names(config)[0]))


def _zero_learner(
    config: TWRLConfig, lower: list[float], upper: list[float], options: dict, n_actions: int
) -> QLearner:
    q = make_approximator(config.approximator, lower, upper, n_actions, **options)
    # Every reward is 0 or less (0 or -1, or the speed reward's -w |v - v_d|), so no return
    # exceeds 0: the ceiling keeps Q there (see QLearner.update for how generalisation would
    # otherwise lift it above).
    learning = QLearningConfig(
        config.alpha,
        config.gamma,
        config.epsilon,
        initial_value=config.initial_value,
        trace_decay=config.trace_decay,
        max_value=0.0,
    )
    return QLearner(q, learning)


@dataclass
class Progress:
    """The whole state of a learning run between two trials.

    Attributes
    ----------
    learner : QLearner
        The agent.
    rng : numpy.random.Generator
        The run's only source of randomness.
    records : list of TrialRecord
        The trials so far.
    touchdown_states : list of numpy.ndarray
        The learner's state at every touchdown so far (the starts' synthetic states not
        included), shape (3,) each (4 with speed commands): the states it visited.
    frontal_learner : QLearner or None
        A 3D robot's second agent, the frontal one, when ``learn_planes`` is "both"
        (``learner`` is then the sagittal one).
    validation : tuple of (int, Validation) or None
        With ``validation_courses``: the trial count at the last validation and its outcome
        (:mod:`biped.tasks.validation`). Not saved in a checkpoint: a pure function of the
        agent, it is walked again on resuming.
    """

    learner: QLearner
    rng: np.random.Generator
    records: list[TrialRecord] = field(default_factory=list)
    touchdown_states: list[np.ndarray] = field(default_factory=list)
    frontal_learner: QLearner | None = None
    validation: tuple[int, Validation] | None = None

    @property
    def learners(self) -> list[QLearner]:
        """Every agent, in the order of :func:`agent_names`."""
        extra = [self.frontal_learner] if self.frontal_learner is not None else []
        return [self.learner, *extra]

    @property
    def trials(self) -> int:
        """Trials run."""
        return len(self.records)

    @property
    def sim_s(self) -> float:
        """Simulated time so far (s)."""
        return self.records[-1].sim_s if self.records else 0.0

    def visited_states(self) -> np.ndarray:
        """:attr:`touchdown_states` as one array, shape (n, 3) (or (n, 4))."""
        if not self.touchdown_states:
            return np.zeros((0, len(STATE_NAMES)))
        return np.array(self.touchdown_states, dtype=np.float64)

    @property
    def succeeded(self) -> bool:
        """The last trial walked without failure."""
        return bool(self.records) and self.records[-1].failure == ""

    @property
    def successes_in_a_row(self) -> int:
        """How many of the last trials, in a row, walked without failure."""
        count = 0
        for record in reversed(self.records):
            if record.failure != "":
                break
            count += 1
        return count

    def learned(self, config: TWRLConfig) -> bool:
        """Whether learning is done: the last ``config.success_trials`` trials all walked, and
        with ``validation_courses``, the frozen policy passed its validation after the last."""
        if self.successes_in_a_row < config.success_trials:
            return False
        if config.validation_courses == 0:
            return True
        last = self.validation
        return last is not None and last[0] == self.trials and last[1].passed

    def validation_due(self, config: TWRLConfig) -> bool:
        """Whether the seed's rule is met at this trial but the validation of ``config`` has
        not been walked yet."""
        return (
            config.validation_courses > 0
            and self.successes_in_a_row >= config.success_trials
            and (self.validation is None or self.validation[0] != self.trials)
        )


def new_progress(config: TWRLConfig, seed: int) -> Progress:
    """A fresh run: zero-knowledge learners and ``numpy.random.default_rng(seed)``."""
    learners = new_learners(config)
    frontal = learners[1] if len(learners) > 1 else None
    return Progress(learners[0], np.random.default_rng(seed), frontal_learner=frontal)


class WalkingTask:
    """The walking task of one config: robot, simulator, controller and failure checks.

    Parameters
    ----------
    config : TWRLConfig
        The run's configuration.
    """

    def __init__(self, config: TWRLConfig) -> None:
        self.config = config
        self.robot = make_robot(config.robot, list(config.robot_params))
        self.params = controller_parameters(config, self.robot)
        self.actions = action_set(config)
        self.terrain_spec = parse_terrain_spec(config.terrain, "TWRLConfig.terrain")
        # A fixed ground is built once; random slopes are drawn anew for every trial.
        fixed_ground = None if self.terrain_spec.random else self.terrain_spec.make()
        self.sim = make_simulator(config.engine, self.robot, terrain=fixed_ground)
        self._speed_changes: list[tuple[int, float]] = []
        self.spatial = not self.robot.planar
        #: The mean lateral speed (3D robots only; None for a planar one).
        self.mean_lateral_speed: MeanSpeed | None = None
        if self.spatial:
            self.frontal_actions = frontal_action_set(config)
            self.check = self.new_check(self.sim.terrain)
            self.mean_lateral_speed = MeanSpeed(config.speed_averaging_s, self.sim.control_period_s)
            # Built once (its sensing is costly); each walk gives it its placement and params.
            self.controller_3d = TurkeyWalking3D(
                self.robot, self.params, control_period_s=self.sim.control_period_s
            )
        else:
            self.check = self.new_check(self.sim.terrain)
        self.mean_speed = MeanSpeed(config.speed_averaging_s, self.sim.control_period_s)

    def new_check(self, terrain: Terrain) -> FailureCheck | FailureCheck3D:
        """The failure checks of this task's config on ``terrain`` (a walk's own)."""
        config = self.config
        if self.spatial:
            return FailureCheck3D(
                terrain,
                min_hip_height_m=config.min_hip_height_m,
                max_tilt_rad=config.max_tilt_rad,
                speed_window_mps=config.speed_window_mps,
                lateral_speed_window_mps=config.lateral_speed_window_mps,
                max_step_interval_s=config.max_step_interval_s,
            )
        return FailureCheck(
            self.robot,
            terrain,
            min_hip_height_m=config.min_hip_height_m,
            speed_window_mps=config.speed_window_mps,
            max_step_interval_s=config.max_step_interval_s,
        )

    def start(self, rng: np.random.Generator) -> Start:
        """The next trial's start (draws from ``rng`` only for a random start)."""
        c = self.config
        if self.spatial:
            height = self.params.hip_height_m
            if c.random_start:
                return random_start_3d(
                    self.robot, rng, c.random_speed_range_mps, c.random_sway_range_mps, height
                )
            return start_3d(self.robot, c.start_speed_mps, c.start_sway_mps, "left", height)
        if c.random_start:
            return random_posture_start(
                self.robot, rng, c.random_speed_range_mps, self.params.hip_height_m
            )
        return posture_start(self.robot, 0, c.start_speed_mps, self.params.hip_height_m)

    def conditions(self, rng: np.random.Generator) -> TrialConditions:
        """The next trial's start and surroundings, drawn from ``rng`` in the order of
        :mod:`biped.tasks.conditions` (nothing is drawn for what the config leaves fixed)."""
        c = self.config
        start = self.start(rng)
        spec = self.terrain_spec
        terrain = spec.make(rng) if spec.random else self.sim.terrain
        pushes = draw_pushes(rng, c.pushes_max_ns, c.push_interval_s, c.success_walk_s)
        if self.spatial and c.lateral_pushes_max_ns > 0.0:
            sideways = draw_pushes(
                rng, c.lateral_pushes_max_ns, c.push_interval_s, c.success_walk_s, sideways=True
            )
            pushes = tuple(sorted(pushes + sideways, key=lambda p: p.start_s))
        commands = draw_speed_commands(
            rng, c.speed_command_mps, c.speed_command_interval_s, c.success_walk_s
        )
        return TrialConditions(start, terrain, pushes, commands)

    def begin(self, conditions: TrialConditions) -> Sensors:
        """Put the simulator in ``conditions``: its ground, the start state, the pushes to come;
        return the sensors."""
        if conditions.terrain is not self.sim.terrain:
            self.sim.set_terrain(conditions.terrain)
            self.check.terrain = conditions.terrain
        start = conditions.start
        sensors = self.sim.reset(start.q, start.v)
        self.mean_speed.reset(float(sensors.q[0]), start.speed_mps)
        if self.mean_lateral_speed is not None:
            self.mean_lateral_speed.reset(float(sensors.q[1]), float(start.v[1]))
        for push in conditions.pushes:
            push.apply(self.sim)
        self._speed_changes = self.speed_changes(conditions)
        return sensors

    def run_trial(self, progress: Progress) -> TrialRecord:
        """Run and learn from one trial; append its record to ``progress`` and return it."""
        policy = self.trial_policy(progress)
        return self.record_trial(progress, policy, self.run_episode(policy, progress.rng))

    def trial_policy(self, progress: Progress) -> FootPlacementPolicy:
        """The learning placement of the next trial of ``progress`` (its learners, learning
        from its generator at every touchdown)."""
        c = self.config
        weight = c.speed_error_weight_per_mps if c.reward == "speed" else None
        if self.spatial:
            return self.plane_policy(progress.learners, progress.rng, progress.touchdown_states)
        return LearnedPlacement(
            progress.learner,
            self.actions,
            progress.rng,
            speed_command=bool(c.speed_command_mps),
            ground_slope=knows_slope(c),
            speed_error_weight_per_mps=weight,
            visited=progress.touchdown_states,
            next_riser=knows_riser(c),
        )

    def record_trial(
        self, progress: Progress, policy: FootPlacementPolicy, episode: Episode
    ) -> TrialRecord:
        """The end of a trial walked by ``policy`` (:meth:`trial_policy`): the failure's
        lesson to the learners, the record appended to ``progress`` and returned."""
        failure = episode.failure
        if failure is not None:
            if self.spatial:
                policy.fail(failure.kind, failure.plane)
            else:
                policy.fail(failure.kind)
        record = TrialRecord(
            trial=progress.trials + 1,
            walk_s=episode.walk_s,
            steps=episode.steps,
            failure=failure.kind if failure else "",
            reason=failure.reason if failure else "",
            sim_s=progress.sim_s + episode.walk_s,
            posture=episode.start.posture,
            start_speed_mps=episode.start.speed_mps,
            distance_m=episode.distance_m,
        )
        progress.records.append(record)
        return record

    def plane_policy(
        self,
        learners: list[QLearner],
        rng: np.random.Generator | None = None,
        visited: list[np.ndarray] | None = None,
    ) -> PlanePlacement:
        """:func:`plane_policy` of this task's config."""
        return plane_policy(self.config, learners, rng, visited)

    def frozen_policy(self, learners: list[QLearner]) -> FootPlacementPolicy:
        """The frozen greedy policy of ``learners``, as validation and ``biped evaluate`` both
        walk it: a 3D robot's :meth:`plane_policy`; a planar robot's
        :class:`~biped.tasks.frozen.FrozenPolicy` of its one learner, its state ending with the
        ground whenever the learner knows some (:func:`knows_slope`)."""
        if self.spatial:
            return self.plane_policy(learners)
        return FrozenPolicy(
            learners[0],
            self.actions,
            ground_slope=knows_slope(self.config),
            next_riser=knows_riser(self.config),
        )

    def start_touchdown(self, start: Start, params) -> TouchdownState:
        """A 3D start as the touchdown its first decision sees: the stance foot under its hip,
        the body moving at the start's speed and sway."""
        half = self.controller_3d.hip_half_m
        side = 1.0 if start.first_swing == "left" else -1.0
        return TouchdownState(
            t_s=0.0,
            hip_speed_mps=start.speed_mps,
            hip_height_m=params.hip_height_m,
            landed_ankle_ahead_of_hip_m=0.0,
            step_length_m=0.0,
            last_stance_time_s=0.4,
            desired_speed_mps=params.desired_speed_mps,
            step_mean_speed_mps=start.speed_mps,
            hip_lateral_speed_mps=float(start.v[1]),
            landed_ankle_left_of_hip_m=-side * half,
            swing_hip_left_of_hip_m=side * half,
        )

    def run_episode(
        self,
        policy: FootPlacementPolicy,
        rng: np.random.Generator,
        conditions: TrialConditions | None = None,
    ) -> Episode:
        """Draw the conditions (start, terrain, ...) from ``rng`` and walk ``policy`` until a
        failure or ``success_walk_s``.

        The one walk that learning (:meth:`run_trial`) and the evaluation of a frozen policy
        (:mod:`biped.tasks.evaluate`) share: the same conditions, controller and failure checks.
        A policy with a ``start_trial(observation)`` method is told the start's state first.
        ``conditions``, when given, are walked instead of drawn (a push search's one push).
        """
        plan = self.plan_episode(policy, rng, conditions=conditions)
        conditions, controller = plan.conditions, plan.controller
        start = conditions.start
        sensors = self.begin(conditions)
        controller.reset(0.0, first_swing=start.first_swing)
        if self.spatial:
            self.check.reset_measures()
        start_xy_m = float(sensors.q[0]), float(sensors.q[1])
        walk_s, failure = self._walk(controller, sensors)
        check = self.check if self.spatial else None
        touchdowns = controller.touchdowns if conditions.speed_commands else None
        return Episode.ended(
            start, walk_s, failure, controller.steps, start_xy_m, self.sim.sensors.q, check,
            touchdowns,
        )  # fmt: skip

    def plan_episode(
        self,
        policy: FootPlacementPolicy,
        rng: np.random.Generator,
        controller_3d: TurkeyWalking3D | None = None,
        conditions: TrialConditions | None = None,
    ) -> EpisodePlan:
        """What :meth:`run_episode` does before the walk: the conditions drawn from ``rng``
        (or ``conditions``, then nothing is drawn), the controller of ``policy`` built (a 3D
        robot's: ``controller_3d``, by default the task's own, given this walk's parameters and
        policy) and the policy told the start
        (``start_trial``). The walk itself is the caller's: :meth:`begin`, the controller's
        reset at ``first_swing``, the ticks (a batch of them: :mod:`biped.tasks.batch_walk`)."""
        if conditions is None:
            conditions = self.conditions(rng)
        start = conditions.start
        observation = start.observation()
        params = self.params
        if conditions.speed_commands:
            first = conditions.speed_commands[0].speed_mps
            params = with_speed(params, first)
            observation = replace(observation, desired_speed_mps=first)
        start_trial = getattr(policy, "start_trial", None)
        if self.spatial:
            controller = self.controller_3d if controller_3d is None else controller_3d
            controller.params = params
            controller.placement = policy
            if self.config.controller_terrain_knowledge != "none":
                controller.set_terrain(conditions.terrain, self.config.controller_terrain_knowledge)
            known = known_ground_rad(self.config, conditions.terrain)
            controller.known_ground_rad = known
            if start_trial is not None:
                touchdown = self.start_touchdown(start, params)
                if known is not None:  # the start's stance foot is under the hip
                    touchdown = replace(touchdown, ground_slope_rad=known(float(start.q[0])))
                start_trial(touchdown)
            return EpisodePlan(conditions, controller)
        known_slope = known_ground_rad(self.config, conditions.terrain)
        if known_slope is not None:
            stance_x_m = float(start.q[0]) + observation.landed_ankle_ahead_of_hip_m
            observation = replace(observation, ground_slope_rad=known_slope(stance_x_m))
        riser = known_riser(self.config, conditions.terrain)
        if riser is not None:
            stance_x_m = float(start.q[0]) + observation.landed_ankle_ahead_of_hip_m
            observation = replace(observation, next_riser=riser(stance_x_m))
        tick_knows = self.config.controller_terrain_knowledge
        controller = TurkeyWalking(
            self.robot,
            params,
            policy,
            control_period_s=self.sim.control_period_s,
            known_slope_rad=known_slope,
            terrain=conditions.terrain if tick_knows != "none" else None,
            terrain_knowledge=tick_knows,
            known_riser=riser,
        )
        if start_trial is not None:
            start_trial(observation)
        return EpisodePlan(conditions, controller)

    def speed_changes(self, conditions: TrialConditions) -> list[tuple[int, float]]:
        """The speed commands after the first, as (control tick, speed m/s): the command at
        t = 0 is the controller's own; the changes come at control ticks."""
        period = self.sim.control_period_s
        return [(int(round(c.t_s / period)), c.speed_mps) for c in conditions.speed_commands[1:]]

    def _walk(self, controller: TurkeyWalking, sensors) -> tuple[float, Failure | None]:
        """Tick until a failure or ``success_walk_s``; return the time walked and the failure."""
        period = self.sim.control_period_s
        n_ticks = int(round(self.config.success_walk_s / period))
        check = self.check
        low, high = check.low_mps, check.high_mps
        control, step, mean_speed = controller.control, self.sim.step, self.mean_speed.update
        lateral = self.mean_lateral_speed
        lateral_speed = lateral.update if lateral is not None else None
        if lateral is not None:
            lateral_low, lateral_high = check.lateral_low_mps, check.lateral_high_mps
        steps_seen, last_touchdown_s = 0, 0.0
        changes = iter(self._speed_changes)
        change_tick, change_mps = next(changes, (-1, 0.0))
        for tick in range(n_ticks):
            if tick == change_tick:
                controller.set_desired_speed(change_mps)
                change_tick, change_mps = next(changes, (-1, 0.0))
            tau = control(tick * period, sensors.q, sensors.v, sensors.point_force_n)
            t = (tick + 1) * period
            try:
                sensors = step(tau)
            except SimulationDiverged as exc:
                return t, Failure("fall", f"simulation diverged: {exc.reason}")
            speed = mean_speed(sensors.q[0])
            if not low < speed < high:
                return t, check.speed(speed)
            if lateral_speed is not None:
                vy = lateral_speed(sensors.q[1])
                if not lateral_low < vy < lateral_high:
                    return t, check.lateral_speed(vy)
            if tick % CHECK_EVERY_TICKS == 0:
                if controller.steps != steps_seen:
                    steps_seen, last_touchdown_s = controller.steps, t
                failure = check.periodic(sensors, t, last_touchdown_s)
                if failure is not None:
                    return t, failure
        return n_ticks * period, None


def learn(
    task: WalkingTask,
    progress: Progress,
    on_trial: Callable[[Progress], None] | None = None,
) -> Progress:
    """Run trials until ``success_trials`` in a row walk ``success_walk_s`` without failure
    (one, by default), or ``max_trials``; with ``validation_courses``, until the frozen policy
    also walks the validation courses after such a trial (:mod:`biped.tasks.validation`).

    ``progress`` may come from a checkpoint: learning continues exactly where it stopped.
    ``on_trial(progress)`` is called after every trial (to checkpoint, log or plot).
    """
    config = task.config
    while True:
        if progress.validation_due(config):
            progress.validation = (progress.trials, validate(task, progress.learners))
        if progress.learned(config) or progress.trials >= config.max_trials:
            return progress
        task.run_trial(progress)
        if on_trial is not None:
            on_trial(progress)


def plane_policy(
    config: TWRLConfig,
    learners: list[QLearner],
    rng: np.random.Generator | None = None,
    visited: list[np.ndarray] | None = None,
) -> PlanePlacement:
    """A 3D robot's placement by ``learners`` (in the order of :func:`agent_names`): learning,
    its ties and exploration drawn from ``rng``, or frozen greedy when ``rng`` is None
    (:class:`~biped.tasks.frozen.FrozenPolicy`). The first agent's touchdown states are
    appended to ``visited``."""
    names = agent_names(config)
    if len(learners) != len(names):
        raise ValueError(f"learn_planes {config.learn_planes!r} needs {len(names)} learners")
    sagittal_actions, lateral = action_set(config), frontal_action_set(config)
    roll, slope = config.frontal_roll_state, knows_slope(config)
    parts = []
    for i, (name, learner) in enumerate(zip(names, learners, strict=True)):
        if name == "sagittal":
            observe = sagittal_observer(slope) if slope else None
            actions, swing_of = sagittal_actions, None
        elif name == "frontal":
            actions, observe, swing_of = lateral, frontal_observer(roll), lateral.swing
        else:
            actions = _JointActions(sagittal_actions.n_actions * lateral.n_actions)
            observe = joint_observer(roll, slope)
            swing_of = joint_swing(sagittal_actions, lateral)
        if rng is None:
            part = FrozenPolicy(learner, actions, observe=observe, swing_of=swing_of)
        else:
            first = visited if i == 0 else None
            part = LearnedPlacement(
                learner, actions, rng, visited=first, observe=observe, swing_of=swing_of
            )
        parts.append(part)
    return plane_placement(
        config.learn_planes,
        parts,
        config.blame_by_plane,
        config.sagittal_learns_frontal_failures,
        config.action_base,
        config.lateral_action_base,
    )


@dataclass(frozen=True)
class _JointActions:
    """What a joint agent's policy needs of its action set: the count (its swings come from
    :func:`~biped.tasks.planes.joint_swing`)."""

    n_actions: int


def learned_placement(
    learner: QLearner, actions: ActionSet, ground_slope: bool = False, next_riser: bool = False
) -> FrozenPolicy:
    """The frozen greedy policy of ``learner``: no learning, ties broken deterministically;
    ``ground_slope``: its state ends with the slope under the landed ankle; ``next_riser``:
    with the next riser's rise and distance."""
    return FrozenPolicy(learner, actions, ground_slope=ground_slope, next_riser=next_riser)


def with_speed(params: TurkeyParameters, speed_mps: float) -> TurkeyParameters:
    """``params`` with the desired speed ``speed_mps``."""
    return replace(params, desired_speed_mps=float(speed_mps))
