"""The illusion of VMC in 3D: standing M2, displaced in roll (or pitch), rings as its modes predict.

:func:`ring` stands M2 on :class:`~biped.control.standing3d.Standing3D`, lets it settle,
displaces the body along the predicted mode of one axis (:mod:`biped.control.standing_modes`:
the virtual springs and dampers, the body's inertia with the legs that follow it, gravity) and
records the angle as it rings back. :func:`ring_frequency_damping` reads the natural frequency
and damping ratio off the recording by zero crossings and the logarithmic decrement, with no
model of the robot at all: the two sides of the check are independent.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from biped.control.components import LinearSpringDamper, RotationalSpringDamper
from biped.control.standing3d import Standing3D
from biped.control.standing_modes import (
    AXES,
    FeetFixedBody,
    StandingMode,
    dominant_mode,
    standing_modes,
)
from biped.dynamics.contact import GroundContact
from biped.dynamics.simulator import DEFAULT_DT_S, Simulator
from biped.robots.build import GRAVITY_MPS2
from biped.robots.robot import Robot
from biped.tasks.walking3d import body_angles, start_state_3d

#: (stiffness N m/rad, damping N m s/rad) of the roll and pitch springs of the ring check: light
#: damping, so that the body rings for a few periods.
RING_ROLL = (200.0, 5.0)
RING_PITCH = (150.0, 5.0)


@dataclass(frozen=True)
class Ring:
    """A recorded ring and its prediction.

    Attributes
    ----------
    t_s : numpy.ndarray
        (n,) time since the release (s).
    angle_rad : numpy.ndarray
        (n,) the body angle of the axis (roll or pitch), less its standing value (rad).
    predicted : StandingMode
        The mode the body was displaced along.
    axis : str
        ``"roll"`` or ``"pitch"``.
    """

    t_s: np.ndarray
    angle_rad: np.ndarray
    predicted: StandingMode
    axis: str


def standing_controller(
    robot: Robot,
    roll: tuple[float, float] = RING_ROLL,
    pitch: tuple[float, float] = RING_PITCH,
    yaw: tuple[float, float] = (60.0, 8.0),
    linear: tuple[float, float] = (3000.0, 300.0),
) -> Standing3D:
    """``Standing3D`` with these (stiffness, damping) pairs; the height carries the weight."""
    return Standing3D(
        robot,
        height=LinearSpringDamper(*linear, robot.total_mass_kg * GRAVITY_MPS2),
        horizontal=LinearSpringDamper(*linear),
        roll=RotationalSpringDamper(*roll),
        pitch=RotationalSpringDamper(*pitch),
        yaw=RotationalSpringDamper(*yaw),
    )


def controller_gains(controller: Standing3D) -> tuple[np.ndarray, np.ndarray]:
    """(stiffness, damping), each (6,), of the controller's components on the body axes."""
    h, z = controller.horizontal, controller.height
    rot = (controller.roll, controller.pitch, controller.yaw)
    k = [h.stiffness_n_per_m, h.stiffness_n_per_m, z.stiffness_n_per_m]
    b = [h.damping_ns_per_m, h.damping_ns_per_m, z.damping_ns_per_m]
    k += [c.stiffness_nm_per_rad for c in rot]
    b += [c.damping_nms_per_rad for c in rot]
    return np.array(k), np.array(b)


def ring(
    robot: Robot,
    controller: Standing3D,
    axis: str = "roll",
    amplitude_rad: float = 0.01,
    settle_s: float = 1.5,
    duration_s: float = 1.5,
    contact: GroundContact | None = None,
    dt_s: float = DEFAULT_DT_S,
) -> Ring:
    """Settle standing, displace along the ``axis`` mode by ``amplitude_rad``, and record.

    The displacement is the real part of the predicted mode (its velocity too), scaled to
    ``amplitude_rad`` on ``axis``: the linear model then rings in that one mode alone. The legs
    are re-solved so that the soles stay where they settled. ``contact`` and ``dt_s`` are the
    simulator's ground and physics step (its defaults if not given).
    """
    if axis not in ("roll", "pitch"):
        raise ValueError(f"axis must be 'roll' or 'pitch', got {axis!r}")
    if not (math.isfinite(amplitude_rad) and 0.0 < amplitude_rad <= 0.1):
        raise ValueError(f"amplitude_rad must be in (0, 0.1] rad, got {amplitude_rad!r}")
    sim = Simulator(robot, contact=contact, dt_s=dt_s)
    q, v = start_state_3d(robot, 0.0, sway_mps=0.0)
    sensors = sim.reset(q, v)
    period = sim.control_period_s
    control = controller.control
    for tick in range(int(round(settle_s / period))):
        sensors = sim.step(control(tick * period, sensors.q, sensors.v, sensors.point_force_n))
    body = FeetFixedBody(robot, sensors.q)
    k = AXES.index(axis)
    mode = dominant_mode(body, standing_modes(body, *controller_gains(controller)), axis)
    shape = mode.shape / mode.shape[k] * amplitude_rad
    x0 = shape.real
    q0 = body.configuration(x0)
    v0 = body.velocity_map(q0) @ (mode.eigenvalue * shape).real
    standing = body_angles(sensors.q)[k - 3]
    sensors = sim.reset(q0, v0)
    n = int(round(duration_s / period))
    angle = np.zeros(n)
    for tick in range(n):
        angle[tick] = body_angles(sensors.q)[k - 3] - standing
        sensors = sim.step(control(tick * period, sensors.q, sensors.v, sensors.point_force_n))
    return Ring(np.arange(n) * period, angle, mode, axis)


def ring_frequency_damping(
    t_s: np.ndarray, x: np.ndarray, n_half_periods: int = 4
) -> tuple[float, float]:
    """(natural frequency rad/s, damping ratio) of a free damped oscillation about 0.

    ``x = A e^(-sigma t) cos(w_d t + phi)`` crosses zero every ``pi / w_d`` and its extrema, also
    ``pi / w_d`` apart, shrink by ``e^(sigma pi / w_d)`` each: ``w_d`` from the mean spacing of
    the first ``n_half_periods + 1`` zero crossings (interpolated), the logarithmic decrement
    from the extrema between them (each refined by a parabola through its three samples);
    ``zeta = delta / sqrt(pi^2 + delta^2)`` with ``delta`` the decrement per half period,
    ``w_n = sqrt(w_d^2 + sigma^2)``.

    Raises
    ------
    ValueError
        If the record holds fewer than ``n_half_periods + 1`` zero crossings.
    """
    t = np.asarray(t_s, dtype=float)
    x = np.asarray(x, dtype=float)
    idx = np.nonzero(np.signbit(x[:-1]) != np.signbit(x[1:]))[0]
    if len(idx) < n_half_periods + 1:
        raise ValueError(
            f"the record crosses zero {len(idx)} times; {n_half_periods + 1} are needed"
        )
    idx = idx[: n_half_periods + 1]
    crossings = t[idx] - x[idx] * (t[idx + 1] - t[idx]) / (x[idx + 1] - x[idx])
    half_period_s = float(np.mean(np.diff(crossings)))
    peaks = []
    for a, b in zip(idx[:-1], idx[1:], strict=True):
        i = a + 1 + int(np.argmax(np.abs(x[a + 1 : b + 1])))
        y0, y1, y2 = np.abs(x[i - 1 : i + 2])
        denominator = y0 - 2.0 * y1 + y2
        peaks.append(y1 - 0.125 * (y2 - y0) ** 2 / denominator if denominator < 0.0 else y1)
    delta = float(np.mean(np.log(np.array(peaks[:-1]) / np.array(peaks[1:]))))
    zeta = delta / math.sqrt(math.pi**2 + delta**2)
    wd = math.pi / half_period_s
    return wd / math.sqrt(1.0 - zeta * zeta), zeta
