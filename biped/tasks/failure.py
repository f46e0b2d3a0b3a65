"""When a learning trial fails: a fall, a speed out of the window, a body part on the ground.

A body part on the ground is seen twice: by the simulator's body contact points (knees, trunk
top) and by geometry, which also covers a terrain the contact points might miss.

The speed a failure tests is the hip's *mean* horizontal speed over the last
``averaging_s`` (:class:`MeanSpeed`, 0.1 s in learning), not its instantaneous velocity: when a
swing foot strikes the ground, the hip's velocity jumps for a few milliseconds (measured on Spring
Flamingo: +0.46 m/s to -0.18 m/s in 1 ms, back within 3 ms), while the body's speed hardly
changes. Over 0.1 s such a spike moves the mean by about 0.01 m/s; a genuine fall backwards or a
run away still leaves the window, about 50 ms later than the instantaneous speed would.

The checks read only the configuration and velocity (and, for a stall, the time since the last
touchdown), so they cost a few float operations per call. Each returns a :class:`Failure` with
a kind (one of :data:`~biped.tasks.observation.FAILURE_KINDS`, a term of the reward) and a
reason a person reads.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from biped.control.spatial_leg import base_rpy
from biped.dynamics.terrain import Terrain, terrain_height_normal
from biped.robots.robot import Robot

#: The seed's window of the horizontal hip speed (m/s), open at both ends.
SPEED_WINDOW_MPS = (-0.1, 1.3)
#: The planes a 3D robot's failure may belong to (:attr:`Failure.plane`); "" is both.
FAILURE_PLANES = ("", "sagittal", "frontal")


@dataclass(frozen=True)
class Failure:
    """Why a trial ended.

    Attributes
    ----------
    kind : str
        One of :data:`~biped.tasks.observation.FAILURE_KINDS`.
    reason : str
        In words, with the numbers.
    plane : str
        A 3D robot's plane of the failure (:data:`FAILURE_PLANES`): "sagittal" (the forward
        speed out of its window, the body pitched past its limit), "frontal" (the lateral
        speed out of its window, the body rolled past its limit), or "" (both, or neither
        alone: the hip too low, a body part on the ground, a stall, a planar robot's).
    """

    kind: str
    reason: str
    plane: str = ""


class FailureCheck:
    """The failure tests of a planar Spring-Flamingo-like robot on a terrain.

    Parameters
    ----------
    robot : Robot
        The robot (its spec gives the thigh length and trunk size).
    terrain : Terrain
        The ground.
    min_hip_height_m : float
        A fall: the hip lower than this above the ground (m).
    speed_window_mps : tuple of float
        The open interval the hip speed must stay in (m/s).
    max_step_interval_s : float
        A stall: no touchdown for this long (s); walking means stepping. ``inf`` disables it.
    """

    def __init__(
        self,
        robot: Robot,
        terrain: Terrain,
        min_hip_height_m: float = 0.5,
        speed_window_mps: tuple[float, float] = SPEED_WINDOW_MPS,
        max_step_interval_s: float = 2.0,
    ) -> None:
        spec = robot.spec
        self.thigh_m = spec.thigh_length_m
        self.trunk_m = 2.0 * spec.body_com_above_hip_m
        self.hip_q = [robot.joint_q_index(f"{side}_hip") for side in ("left", "right")]
        self.terrain = terrain
        self.min_hip_height_m = float(min_hip_height_m)
        self.low_mps, self.high_mps = (float(x) for x in speed_window_mps)
        self.max_step_interval_s = float(max_step_interval_s)

    @property
    def periodic_limits(self) -> np.ndarray:
        """The ``limits`` of :func:`planar_periodic_failed` (thigh, trunk, minimum hip height,
        maximum step interval)."""
        return np.array(
            [self.thigh_m, self.trunk_m, self.min_hip_height_m, self.max_step_interval_s]
        )

    def speed(self, speed_mps: float) -> Failure | None:
        """The hip speed (its mean over the last ticks, :class:`MeanSpeed`) outside the window."""
        vx = float(speed_mps)
        if self.low_mps < vx < self.high_mps:
            return None
        return Failure(
            "speed", f"mean hip speed {vx:.3f} m/s outside ({self.low_mps}, {self.high_mps})"
        )

    def body_contact(self, flags: np.ndarray) -> Failure | None:
        """A body contact point (knee, trunk) touching the ground: the simulator's flag."""
        if flags[0] > 0:
            return Failure("body_contact", "a knee or the trunk touched the ground")
        return None

    def posture(self, q: np.ndarray) -> Failure | None:
        """The hip too low, or the trunk or a knee on the ground."""
        x, z, pitch = float(q[0]), float(q[1]), float(q[2])
        above = z - self.terrain.height_m(x)
        if above < self.min_hip_height_m:
            return Failure("fall", f"hip height {above:.3f} m below {self.min_hip_height_m} m")
        top_x = x + self.trunk_m * math.sin(pitch)
        if z + self.trunk_m * math.cos(pitch) < self.terrain.height_m(top_x) + 0.05:
            return Failure("body_contact", "trunk on the ground")
        for i in self.hip_q:
            th1 = pitch + float(q[i])
            kx = x - self.thigh_m * math.sin(th1)
            kz = z - self.thigh_m * math.cos(th1)
            if kz < self.terrain.height_m(kx) + 0.02:
                return Failure("body_contact", "knee on the ground")
        return None

    def periodic(self, sensors, t_s: float, last_touchdown_s: float) -> Failure | None:
        """The checks a walk runs every few ticks: body contact, posture, stall, in that order."""
        return (
            self.body_contact(sensors.body_contact)
            or self.posture(sensors.q)
            or self.stall(t_s, last_touchdown_s)
        )

    def stall(self, t_s: float, last_touchdown_s: float) -> Failure | None:
        """No touchdown for longer than ``max_step_interval_s``."""
        if t_s - last_touchdown_s <= self.max_step_interval_s:
            return None
        return Failure("stall", f"no step for {t_s - last_touchdown_s:.2f} s")


@numba.njit(cache=True)
def planar_periodic_failed(
    body_contact: int,
    q: np.ndarray,
    x_knots: np.ndarray,
    z_knots: np.ndarray,
    hip_q: np.ndarray,
    limits: np.ndarray,
    t_s: float,
    last_touchdown_s: float,
) -> bool:
    """Whether :meth:`FailureCheck.periodic` finds a failure: its arithmetic, compiled, for a
    batch of walks to test every slot in one call (and ask the Python check for the
    :class:`Failure` only where one is found). ``limits``: the check's thigh length, trunk
    length, ``min_hip_height_m`` and ``max_step_interval_s``; ``hip_q``: the hips' q
    indices; the terrain's knots (:attr:`~biped.dynamics.terrain.Terrain.knots`' rows)."""
    if body_contact > 0:
        return True
    x = q[0]
    z = q[1]
    pitch = q[2]
    thigh_m = limits[0]
    trunk_m = limits[1]
    if z - terrain_height_normal(x_knots, z_knots, x)[0] < limits[2]:
        return True
    top_x = x + trunk_m * math.sin(pitch)
    if z + trunk_m * math.cos(pitch) < terrain_height_normal(x_knots, z_knots, top_x)[0] + 0.05:
        return True
    for k in range(hip_q.shape[0]):
        th1 = pitch + q[hip_q[k]]
        kx = x - thigh_m * math.sin(th1)
        kz = z - thigh_m * math.cos(th1)
        if kz < terrain_height_normal(x_knots, z_knots, kx)[0] + 0.02:
            return True
    return t_s - last_touchdown_s > limits[3]


class MeanSpeed:
    """The mean horizontal hip speed over the last ``averaging_s``, updated every control tick.

    The mean is the distance the hip moved over the window divided by its duration, from a ring
    of the last positions. Before a walk has lasted a window, the positions before its start are
    taken as those of a hip that moved at the start speed.

    Parameters
    ----------
    averaging_s : float
        The window (s), at least one control period.
    period_s : float
        The control period (s): one position is kept per period.
    """

    def __init__(self, averaging_s: float, period_s: float) -> None:
        if not (math.isfinite(averaging_s) and averaging_s >= period_s > 0.0):
            raise ValueError(
                f"averaging_s must be at least the control period {period_s} s, got {averaging_s!r}"
            )
        self.n = int(round(averaging_s / period_s))
        self.window_s = self.n * period_s
        self._x = np.zeros(self.n)
        self._i = 0

    def reset(self, x_m: float, speed_mps: float) -> None:
        """A new walk from hip position ``x_m`` (m) at ``speed_mps`` (m/s)."""
        back = np.arange(self.n - 1, -1, -1) * (self.window_s / self.n)
        self._x[:] = x_m - speed_mps * back
        self._i = 0

    def update(self, x_m: float) -> float:
        """Record the hip position of this tick (m); return the mean speed over the window."""
        i = self._i
        mean = (x_m - self._x[i]) / self.window_s
        self._x[i] = x_m
        self._i = i + 1 if i + 1 < self.n else 0
        return mean


class BatchMeanSpeed:
    """N :class:`MeanSpeed` s in one array, updated together: row r's mean is what row r's own
    :class:`MeanSpeed` returns, bit for bit (the same arithmetic, elementwise).

    Parameters
    ----------
    n_rows : int
        N.
    averaging_s, period_s : float
        As for :class:`MeanSpeed`.
    """

    def __init__(self, n_rows: int, averaging_s: float, period_s: float) -> None:
        one = MeanSpeed(averaging_s, period_s)
        self.n = one.n
        self.window_s = one.window_s
        self._back = np.arange(self.n - 1, -1, -1) * (self.window_s / self.n)
        self._x = np.zeros((n_rows, self.n))
        self._i = np.zeros(n_rows, dtype=np.int64)

    def reset(self, row: int, x_m: float, speed_mps: float) -> None:
        """Row ``row`` starts a new walk (:meth:`MeanSpeed.reset`)."""
        self._x[row] = x_m - speed_mps * self._back
        self._i[row] = 0

    def update(self, x_m: np.ndarray) -> np.ndarray:
        """Record every row's hip position (N,) of this tick; return the (N,) mean speeds."""
        mean = np.empty(len(self._i))
        for row in range(len(self._i)):
            mean[row] = ring_mean_update(self._x[row], self._i, row, float(x_m[row]), self.window_s)
        return mean

    @property
    def ring(self) -> tuple[np.ndarray, np.ndarray]:
        """The (N, n) positions and the (N,) next index, for a compiled caller of
        :func:`ring_mean_update`."""
        return self._x, self._i


@numba.njit(cache=True)
def ring_mean_update(ring: np.ndarray, index: np.ndarray, row: int, x_m: float, window_s: float):
    """:meth:`MeanSpeed.update` of one ring (``ring``, its next index ``index[row]``)."""
    i = index[row]
    mean = (x_m - ring[i]) / window_s
    ring[i] = x_m
    index[row] = i + 1 if i + 1 < ring.shape[0] else 0
    return mean


class FailureCheck3D:
    """The failure tests of a 3D robot (M2's structure): those of :class:`FailureCheck` where
    the two agree (the forward speed window, the body contact flag, the stall), with the
    posture in 3D and a lateral speed window.

    A fall is the body origin lower than ``min_hip_height_m`` above the ground, or the body
    rolled or pitched further than ``max_tilt_rad``; a knee or the trunk on the ground is the
    simulator's body contact flag. The lateral speed tested is the mean over the same window as
    the forward one (:class:`MeanSpeed` of the body's y); out of its window it is a failure of
    kind "speed".

    Parameters
    ----------
    terrain : Terrain
        The ground.
    min_hip_height_m : float
        A fall: the body origin lower than this above the ground (m).
    max_tilt_rad : float
        A fall: roll or pitch beyond this (rad).
    speed_window_mps, lateral_speed_window_mps : tuple of float
        The open intervals the forward and the lateral mean speed must stay in (m/s).
    max_step_interval_s : float
        A stall: no touchdown for this long (s).
    """

    def __init__(
        self,
        terrain: Terrain,
        min_hip_height_m: float = 0.5,
        max_tilt_rad: float = 0.5,
        speed_window_mps: tuple[float, float] = SPEED_WINDOW_MPS,
        lateral_speed_window_mps: tuple[float, float] = (-0.6, 0.6),
        max_step_interval_s: float = 2.0,
    ) -> None:
        self.terrain = terrain
        self.min_hip_height_m = float(min_hip_height_m)
        self.max_tilt_rad = float(max_tilt_rad)
        self.low_mps, self.high_mps = (float(x) for x in speed_window_mps)
        self.lateral_low_mps, self.lateral_high_mps = (float(x) for x in lateral_speed_window_mps)
        self.max_step_interval_s = float(max_step_interval_s)
        self.reset_measures()

    def reset_measures(self) -> None:
        """Forget the roll of the checks so far (a new walk)."""
        self.n_checks = 0
        self.roll_sq = 0.0

    def roll_rms_rad(self) -> float:
        """RMS of the body roll over the posture checks since :meth:`reset_measures` (rad)."""
        return math.sqrt(self.roll_sq / self.n_checks) if self.n_checks else 0.0

    body_contact = FailureCheck.body_contact
    stall = FailureCheck.stall
    periodic = FailureCheck.periodic

    def speed(self, speed_mps: float) -> Failure | None:
        """The mean forward hip speed outside its window: a failure of the sagittal plane."""
        failure = FailureCheck.speed(self, speed_mps)
        return None if failure is None else Failure(failure.kind, failure.reason, "sagittal")

    def lateral_speed(self, speed_mps: float) -> Failure | None:
        """The mean lateral hip speed outside its window: a failure of the frontal plane."""
        vy = float(speed_mps)
        if self.lateral_low_mps < vy < self.lateral_high_mps:
            return None
        return Failure(
            "speed",
            f"mean lateral hip speed {vy:.3f} m/s outside "
            f"({self.lateral_low_mps}, {self.lateral_high_mps})",
            "frontal",
        )

    def posture(self, q: np.ndarray) -> Failure | None:
        """The body origin too low, or the body tipped past ``max_tilt_rad``."""
        above = float(q[2]) - self.terrain.height_m(float(q[0]))
        if above < self.min_hip_height_m:
            return Failure("fall", f"hip height {above:.3f} m below {self.min_hip_height_m} m")
        roll, pitch, _ = base_rpy(q, 3)
        self.n_checks += 1
        self.roll_sq += roll * roll
        rolled, pitched = abs(roll) > self.max_tilt_rad, abs(pitch) > self.max_tilt_rad
        if rolled or pitched:
            plane = "" if rolled and pitched else "frontal" if rolled else "sagittal"
            return Failure(
                "fall",
                f"body tipped over (roll {roll:.2f} rad, pitch {pitch:.2f} rad, "
                f"limit {self.max_tilt_rad} rad)",
                plane,
            )
        return None
