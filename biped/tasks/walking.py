"""Closed-loop walking: a controller and a simulator, tick by tick, until time is up or a fall.

:func:`walk` runs one walk and returns a :class:`WalkResult`; :func:`start_state` is the standard
start (legs parallel, feet flat, a forward speed); :func:`run_walk_command` is what the ``biped``
command line calls.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

import numpy as np

from biped.control.planar_leg import two_link_ik
from biped.control.presets import (
    CONTROLLER_NAMES,
    CONTROLLER_NAMES_3D,
    make_controller,
    make_controller_3d,
)
from biped.dynamics.engine import PhysicsEngine
from biped.dynamics.mujoco_engine import make_simulator
from biped.dynamics.simulator import SimulationDiverged, Simulator
from biped.dynamics.terrain import Terrain, parse_terrain_spec
from biped.robots.robot import Robot
from biped.tasks.walking3d import FallCheck3D, frontal_measures, start_state_3d

if TYPE_CHECKING:  # conditions stand on this module (through the starts)
    from biped.tasks.conditions import Push

#: The seed's fixed start: legs parallel, 0.4 m/s forward.
START_SPEED_MPS = 0.4
#: Hip height of the standard start (m): the controllers' set point.
START_HIP_HEIGHT_M = 0.82
#: Forward speed of the standard 3D start (m/s).
START_SPEED_3D_MPS = 0.3


class WalkingController(Protocol):
    """What :func:`walk` needs of a controller."""

    leg_state: list
    steps: int

    def reset(self, t_s: float = 0.0) -> None:
        """Start a walk at time ``t_s``."""
        ...

    def control(
        self, t_s: float, q: np.ndarray, v: np.ndarray, point_force_n: np.ndarray
    ) -> np.ndarray:
        """Torques of the actuated joints."""
        ...


@dataclass
class WalkRecord:
    """Time series of a walk, one row per control tick (every ``record_every``-th).

    Attributes
    ----------
    t_s : numpy.ndarray
        (n,) time (s).
    q : numpy.ndarray
        (n, nq) configuration.
    hip_speed_mps, hip_height_m, pitch_rad : numpy.ndarray
        (n,) horizontal hip velocity (m/s), hip height above z = 0 (m), body pitch (rad).
    leg_state : numpy.ndarray
        (n, 2) gait state of the left and right leg (:class:`~biped.control.gait.LegState`).
    heel_force_n, toe_force_n : numpy.ndarray
        (n, 2) normal force on the heel and toe of the left and right foot (N).
    tau_nm : numpy.ndarray
        (n, n_act) commanded torques (N m).
    terrain : Terrain or None
        The ground walked on (None: flat at z = 0).
    """

    t_s: np.ndarray
    q: np.ndarray
    hip_speed_mps: np.ndarray
    hip_height_m: np.ndarray
    pitch_rad: np.ndarray
    leg_state: np.ndarray
    heel_force_n: np.ndarray
    toe_force_n: np.ndarray
    tau_nm: np.ndarray
    terrain: Terrain | None = None

    @property
    def foot_force_n(self) -> np.ndarray:
        """(n, 2) normal force on the left and right foot (N)."""
        return self.heel_force_n + self.toe_force_n


@dataclass
class WalkResult:
    """The outcome of one walk.

    Attributes
    ----------
    walked_s : float
        Time walked before the end or the fall (s).
    fell : bool
        True if the walk ended in a fall.
    fall_reason : str
        Why it counts as a fall ("" if it did not fall).
    distance_m : float
        Forward distance of the hip (m).
    mean_speed_mps : float
        ``distance_m / walked_s`` (m/s).
    steps : int
        Touchdowns.
    mean_speed_last_half_mps : float
        Mean hip speed over the second half of the time walked (m/s): the steady speed, without
        the start's transient.
    record : WalkRecord or None
        Time series if asked for.
    frontal : dict or None
        3D robots: ``lateral_drift_m`` (|y| at the end), ``heading_change_rad``,
        ``roll_rms_rad``, ``pitch_rms_rad`` (see :func:`~biped.tasks.walking3d.frontal_measures`);
        None after a divergence.
    divergence : SimulationDiverged or None
        The simulator's error (time, state, reason) if the walk ended because the simulation
        diverged; it counts as a fall, and ``distance_m`` is then the distance at the last
        tick before it (the state after a divergence means nothing).
    """

    walked_s: float
    fell: bool
    fall_reason: str
    distance_m: float
    mean_speed_mps: float
    steps: int
    mean_speed_last_half_mps: float = 0.0
    record: WalkRecord | None = field(default=None, repr=False)
    frontal: dict | None = None
    divergence: SimulationDiverged | None = field(default=None, repr=False)

    def mean_speed_between(self, t0_s: float, t1_s: float) -> float:
        """Mean hip speed over [t0_s, t1_s] (m/s), from the record (distance over time)."""
        if self.record is None:
            raise ValueError("mean_speed_between needs a walk run with record=True")
        t = self.record.t_s
        x = self.record.q[:, 0]
        i0 = int(np.searchsorted(t, t0_s))
        i1 = int(np.searchsorted(t, t1_s, side="right")) - 1
        if i1 <= i0:
            raise ValueError(f"no recorded interval between {t0_s} s and {t1_s} s")
        return float((x[i1] - x[i0]) / (t[i1] - t[i0]))


def start_state(
    robot: Robot,
    speed_mps: float = START_SPEED_MPS,
    hip_height_m: float = START_HIP_HEIGHT_M,
) -> tuple[np.ndarray, np.ndarray]:
    """The standard start: legs parallel, feet flat on z = 0, body upright, moving forward.

    Returns
    -------
    q, v : numpy.ndarray
        Configuration and velocity.
    """
    if not robot.planar:
        raise ValueError(f"start_state is for planar robots; {robot.name!r} is not")
    spec = robot.spec
    reach = hip_height_m - spec.sole_below_ankle_m
    if not 0.1 < reach < spec.thigh_length_m + spec.shin_length_m:
        raise ValueError(f"hip_height_m = {hip_height_m} m is out of the legs' reach")
    hip, knee, ankle = two_link_ik(0.0, -reach, 0.0, spec.thigh_length_m, spec.shin_length_m)
    q = robot.neutral_configuration()
    q[1] = hip_height_m
    for side in ("left", "right"):
        q[robot.joint_q_index(f"{side}_hip")] = hip
        q[robot.joint_q_index(f"{side}_knee")] = knee
        q[robot.joint_q_index(f"{side}_ankle")] = ankle
    v = np.zeros(robot.nv)
    v[0] = speed_mps
    return q, v


class _FallCheck:
    """Body height, knees and trunk against the ground (planar robots; flat or known terrain)."""

    def __init__(self, robot: Robot, terrain: Terrain, min_hip_height_m: float) -> None:
        spec = robot.spec
        self.l1 = spec.thigh_length_m
        self.trunk_m = 2.0 * spec.body_com_above_hip_m
        self.knee_q = [robot.joint_q_index(f"{s}_hip") for s in ("left", "right")]
        self.terrain = terrain
        self.min_hip_height_m = min_hip_height_m

    def __call__(self, q: np.ndarray) -> str:
        x, z, pitch = float(q[0]), float(q[1]), float(q[2])
        ground = self.terrain.height_m(x)
        if z - ground < self.min_hip_height_m:
            return f"hip height {z - ground:.3f} m below {self.min_hip_height_m} m"
        top_x = x + self.trunk_m * math.sin(pitch)
        if z + self.trunk_m * math.cos(pitch) < self.terrain.height_m(top_x) + 0.05:
            return "trunk on the ground"
        for i in self.knee_q:
            th1 = pitch + float(q[i])
            kx = x - self.l1 * math.sin(th1)
            kz = z - self.l1 * math.cos(th1)
            if kz < self.terrain.height_m(kx) + 0.02:
                return "knee on the ground"
        return ""


def walk(
    robot: Robot,
    controller: WalkingController,
    duration_s: float,
    q0: np.ndarray | None = None,
    v0: np.ndarray | None = None,
    terrain: Terrain | None = None,
    dt_s: float = 5e-4,
    control_period_s: float = 1e-3,
    min_hip_height_m: float = 0.5,
    record: bool = False,
    record_every: int = 1,
    simulator: PhysicsEngine | None = None,
    pushes: Sequence[Push] = (),
) -> WalkResult:
    """Walk ``controller`` on ``robot`` for ``duration_s`` or until it falls.

    Parameters
    ----------
    robot : Robot
        The robot.
    controller : WalkingController
        For example :class:`~biped.control.turkey.TurkeyWalking`; it is reset at t = 0.
    duration_s : float
        Time to walk (s).
    q0, v0 : numpy.ndarray, optional
        Start state; :func:`start_state` by default.
    terrain : Terrain, optional
        Flat by default.
    dt_s, control_period_s : float
        Physics step and control period (s); the torque is held over each control period.
    min_hip_height_m : float
        A fall: the hip lower than this above the ground (m). A knee or the trunk on the ground,
        or a diverging simulation, is a fall as well.
    record : bool
        Keep time series (:class:`WalkRecord`).
    record_every : int
        Keep every n-th tick.
    simulator : PhysicsEngine, optional
        Walk on this simulator, ours or another engine's (it is reset); ``dt_s``,
        ``control_period_s`` and ``terrain`` are then its own.
    pushes : sequence of Push
        Pushes on the trunk during the walk (:class:`~biped.tasks.conditions.Push`).
    """
    if not (math.isfinite(duration_s) and duration_s > 0.0):
        raise ValueError(f"duration_s must be positive, got {duration_s!r}")
    if record_every < 1:
        raise ValueError(f"record_every must be >= 1, got {record_every}")
    sim = simulator
    if sim is None:
        sim = Simulator(robot, terrain=terrain, dt_s=dt_s, control_period_s=control_period_s)
    if q0 is None or v0 is None:
        if robot.planar:
            q_start, v_start = start_state(robot)
        else:
            q_start, v_start = start_state_3d(robot, START_SPEED_3D_MPS)
        q0 = q_start if q0 is None else q0
        v0 = v_start if v0 is None else v0
    sensors = sim.reset(q0, v0)
    for push in pushes:
        push.apply(sim)
    controller.reset(0.0)
    if robot.planar:
        fall_check = _FallCheck(robot, sim.terrain, min_hip_height_m)
    else:
        fall_check = FallCheck3D(sim.terrain, min_hip_height_m)
    q_first = sensors.q.copy()
    period = sim.control_period_s
    n_ticks = int(round(duration_s / period))
    rec = WalkRecorder(robot, n_ticks, record_every) if record else None
    x0 = float(sensors.q[0])
    hip_x = np.empty(n_ticks + 1)  # after each tick, for the mean speed of the last half
    hip_x[0] = x0
    reason = ""
    divergence = None
    tick = 0
    step = sim.step
    control = controller.control
    for tick in range(n_ticks):
        t = tick * period
        tau = control(t, sensors.q, sensors.v, sensors.point_force_n)
        if rec is not None and tick % record_every == 0:
            rec.add(t, sensors, controller.leg_state, tau)
        try:
            sensors = step(tau)
        except SimulationDiverged as exc:
            reason = f"simulation diverged: {exc.reason}"
            divergence = exc
            break
        hip_x[tick + 1] = sensors.q[0]
        if tick % 10 == 0:
            if sensors.body_contact[0] > 0:
                reason = "a knee or the trunk touched the ground"
                break
            reason = fall_check(sensors.q)
            if reason:
                break
    else:
        tick = n_ticks
    walked = (tick + 1) * period if reason else n_ticks * period
    walked = min(walked, n_ticks * period)
    # After a divergence the simulator's state means nothing: the walk ends where the last
    # good tick left it.
    x_end = float(hip_x[tick]) if divergence is not None else float(sensors.q[0])
    distance = x_end - x0
    n_walked = int(round(walked / period))
    half = n_walked // 2
    last_half_s = (n_walked - half) * period
    last_half = float(x_end - hip_x[half]) / last_half_s if last_half_s > 0.0 else 0.0
    return WalkResult(
        walked_s=walked,
        fell=bool(reason),
        fall_reason=reason,
        distance_m=distance,
        mean_speed_mps=distance / walked if walked > 0.0 else 0.0,
        steps=int(controller.steps),
        mean_speed_last_half_mps=last_half,
        record=rec.finish(sim.terrain) if rec is not None else None,
        frontal=(
            None
            if robot.planar or divergence is not None
            else frontal_measures(q_first, sensors.q, fall_check)
        ),
        divergence=divergence,
    )


class WalkRecorder:
    """Collects a :class:`WalkRecord` tick by tick (rows preallocated for ``n_ticks // every``)."""

    def __init__(self, robot: Robot, n_ticks: int, every: int) -> None:
        n = n_ticks // every + 1
        self.n = 0
        self.t = np.zeros(n)
        self.q = np.zeros((n, robot.nq))
        self.state = np.zeros((n, 2), dtype=np.int64)
        self.heel = np.zeros((n, 2))
        self.toe = np.zeros((n, 2))
        self.tau = np.zeros((n, len(robot.actuated_joints)))
        left = robot.contact_points_of("left")
        right = robot.contact_points_of("right")
        self.heel_idx = [left[0], right[0]]
        self.toe_idx = [left[1], right[1]]
        self.planar = robot.planar
        if not robot.planar:  # four corners a foot: the back two are the heel, the front the toe
            names = [c.name for c in robot.contact_points]
            self.heel_idx = [[i for i in side if "back" in names[i]] for side in (left, right)]
            self.toe_idx = [[i for i in side if "front" in names[i]] for side in (left, right)]

    def add(self, t: float, sensors, leg_state, tau: np.ndarray) -> None:
        i = self.n
        self.t[i] = t
        self.q[i] = sensors.q
        self.state[i] = leg_state
        fz = sensors.point_force_n[:, 2]
        if self.planar:
            self.heel[i] = fz[self.heel_idx]
            self.toe[i] = fz[self.toe_idx]
        else:
            self.heel[i] = [fz[k].sum() for k in self.heel_idx]
            self.toe[i] = [fz[k].sum() for k in self.toe_idx]
        self.tau[i] = tau
        self.n += 1

    def finish(self, terrain: Terrain | None = None) -> WalkRecord:
        """The record of the ticks added, on ``terrain``."""
        n = self.n
        q = self.q[:n]
        # Hip speed from positions: v is not recorded to keep the row small.
        t = self.t[:n]
        speed = np.gradient(q[:, 0], t) if n > 1 else np.zeros(n)
        if self.planar:
            height, pitch = q[:, 1].copy(), q[:, 2].copy()
        else:
            height = q[:, 2].copy()
            qx, qy, qz, qw = q[:, 3], q[:, 4], q[:, 5], q[:, 6]
            pitch = np.arcsin(np.clip(2.0 * (qw * qy - qz * qx), -1.0, 1.0))
        return WalkRecord(
            t_s=t,
            q=q,
            hip_speed_mps=speed,
            hip_height_m=height,
            pitch_rad=pitch,
            leg_state=self.state[:n],
            heel_force_n=self.heel[:n],
            toe_force_n=self.toe[:n],
            tau_nm=self.tau[:n],
            terrain=terrain,
        )


def run_walk_command(
    robot: Robot,
    controller_name: str,
    speed_mps: float,
    duration_s: float,
    plot_dir: str | None = None,
    controller: WalkingController | None = None,
    terrain: str = "flat",
    seed: int = 0,
    pushes: Sequence[Push] = (),
    engine: str = "ours",
    controller_terrain_knowledge: str = "none",
) -> dict:
    """Walk a named controller (see :data:`~biped.control.presets.CONTROLLER_NAMES`, and
    :data:`~biped.control.presets.CONTROLLER_NAMES_3D` for a 3D robot).

    A ``controller`` given (a learned one, say) walks instead, reported under
    ``controller_name``. ``terrain`` is a terrain spec
    (:func:`~biped.dynamics.terrain.parse_terrain_spec`); random slopes are drawn from
    ``numpy.random.default_rng(seed)``. ``pushes`` push the trunk during the walk. ``engine``
    is the physics: ``"ours"`` or ``"mujoco"``
    (:class:`~biped.dynamics.mujoco_engine.MujocoSimulator`, MuJoCo's contact; the terrain as
    boxes). ``controller_terrain_knowledge`` is what the controller's tick knows of the ground
    (:data:`~biped.control.terrain_sense.TERRAIN_KNOWLEDGE`; the controller is given the ground
    unless it is ``"none"``).

    Returns
    -------
    dict
        ``walked_s``, ``fell``, ``fall_reason``, ``mean_speed_mps`` (over the whole walk),
        ``mean_speed_last_half_mps`` (over its second half), ``distance_m``, ``steps``,
        ``desired_speed_mps``, ``controller``, ``engine``, ``terrain``,
        ``controller_terrain_knowledge``,
        ``pushes``, and
        ``figures`` (paths) when ``plot_dir`` is given; for 3D robots also ``lateral_drift_m``,
        ``heading_change_rad``, ``roll_rms_rad``, ``pitch_rms_rad``.

    Raises
    ------
    SimulationDiverged
        If the simulation diverged: that is no walking result (no speed or distance to report).
    """
    spec = parse_terrain_spec(terrain, "terrain")
    if controller is None:
        names = CONTROLLER_NAMES if robot.planar else CONTROLLER_NAMES_3D
        if controller_name not in names:
            raise ValueError(
                f"controller must be one of {', '.join(names)} for {robot.name!r}; "
                f"got {controller_name!r}"
            )
        if robot.planar:
            controller = make_controller(robot, controller_name, speed_mps)
        else:
            controller = make_controller_3d(robot, controller_name, speed_mps)
    ground = spec.make(np.random.default_rng(seed))
    if controller_terrain_knowledge != "none":
        controller.set_terrain(ground, controller_terrain_knowledge)
    result = walk(
        robot,
        controller,
        duration_s,
        record=plot_dir is not None,
        record_every=5,
        simulator=make_simulator(engine, robot, terrain=ground),
        pushes=pushes,
    )
    if result.divergence is not None:
        raise result.divergence
    out = {
        "controller": controller_name,
        "engine": engine,
        "terrain": spec.text,
        "controller_terrain_knowledge": controller_terrain_knowledge,
        "pushes": [push.to_dict() for push in pushes],
        "desired_speed_mps": float(speed_mps),
        "walked_s": result.walked_s,
        "fell": result.fell,
        "fall_reason": result.fall_reason,
        "mean_speed_mps": result.mean_speed_mps,
        "mean_speed_last_half_mps": result.mean_speed_last_half_mps,
        "distance_m": result.distance_m,
        "steps": result.steps,
    }
    if result.frontal is not None:
        out.update(result.frontal)
    if plot_dir is not None and result.record is not None:
        from biped.viz.walk_plots import save_walk_figures

        out["figures"] = save_walk_figures(
            result.record, robot, plot_dir, title=f"{controller_name} at {speed_mps} m/s"
        )
    return out
