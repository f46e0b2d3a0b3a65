"""The VMC showcase checks: the transform against Pinocchio, and the virtual-spring illusion.

:func:`check_vmc` runs both and returns the figures the command line prints.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import least_squares

from biped.control.components import LinearSpringDamper, RotationalSpringDamper
from biped.control.planar_leg import stance_jacobian
from biped.control.standing import StandingVMC
from biped.control.vmc import FrameVMC
from biped.dynamics.simulator import Simulator
from biped.robots.build import GRAVITY_MPS2
from biped.robots.registry import make_robot
from biped.robots.robot import Robot
from biped.tasks.walking import start_state

#: (k N/m, b N s/m) pairs of the illusion check.
ILLUSION_PAIRS = ((1000.0, 60.0), (2500.0, 150.0))


def jacobian_error(robot: Robot, n_configurations: int, seed: int) -> float:
    """Largest |closed-form - Pinocchio| entry of the stance-leg Jacobian over random states."""
    spec = robot.spec
    rng = np.random.default_rng(seed)
    worst = 0.0
    for side in ("left", "right"):
        vmc = FrameVMC(robot, "body", f"{side}_foot")
        cols = [robot.joint_v_index(f"{side}_{j}") for j in ("ankle", "knee", "hip")]
        i = robot.joint_q_index(f"{side}_hip")
        for _ in range(n_configurations):
            q = robot.neutral_configuration()
            q[0] = rng.uniform(-2.0, 2.0)
            q[1] = rng.uniform(0.3, 1.2)
            q[2:] = rng.uniform(-math.pi, math.pi, robot.nq - 2)
            closed = stance_jacobian(q[2], q[i], q[i + 1], spec.thigh_length_m, spec.shin_length_m)
            worst = max(worst, float(np.abs(vmc.relative_jacobian(q)[:, cols] - closed).max()))
    return worst


def height_step_response(
    robot: Robot,
    stiffness_n_per_m: float,
    damping_ns_per_m: float,
    step_m: float = 0.01,
    duration_s: float = 2.0,
    hip_height_m: float = 0.80,
) -> tuple[np.ndarray, np.ndarray]:
    """Hip height after a step of ``step_m`` in the desired height, standing in double support.

    Returns
    -------
    t_s, z_m : numpy.ndarray
        Time since the step (s) and hip height (m), one sample per control tick.
    """
    mass = robot.total_mass_kg
    controller = StandingVMC(
        robot,
        height=LinearSpringDamper(stiffness_n_per_m, damping_ns_per_m, mass * GRAVITY_MPS2),
        horizontal=LinearSpringDamper(3000.0, 300.0),
        pitch=RotationalSpringDamper(70.0, 12.0),
        hip_height_m=hip_height_m,
    )
    sim = Simulator(robot)
    q, v = start_state(robot, speed_mps=0.0, hip_height_m=hip_height_m)
    sensors = sim.reset(q, v)
    period = sim.control_period_s
    # Settle on the spring first, then step the set point.
    for tick in range(int(1.0 / period)):
        tau = controller.control(tick * period, sensors.q, sensors.v, sensors.point_force_n)
        sensors = sim.step(tau)
    controller.hip_height_m = hip_height_m + step_m
    n = int(duration_s / period)
    t = np.arange(n) * period
    z = np.zeros(n)
    for tick in range(n):
        z[tick] = sensors.q[1]
        tau = controller.control(tick * period, sensors.q, sensors.v, sensors.point_force_n)
        sensors = sim.step(tau)
    return t, z


def fit_second_order(t_s: np.ndarray, z_m: np.ndarray) -> tuple[float, float]:
    """Natural frequency (rad/s) and damping ratio of an underdamped step response."""

    def model(p: np.ndarray) -> np.ndarray:
        wn, zeta, a, b, z_inf = p
        zeta = min(max(zeta, 0.0), 0.999)
        wd = wn * math.sqrt(1.0 - zeta * zeta)
        return z_inf + np.exp(-zeta * wn * t_s) * (a * np.cos(wd * t_s) + b * np.sin(wd * t_s))

    z_inf0 = float(z_m[-1])
    # Initial frequency from the first zero crossings of the error.
    e = z_m - z_inf0
    crossings = np.nonzero(np.diff(np.sign(e)))[0]
    wn0 = math.pi / (t_s[crossings[1]] - t_s[crossings[0]]) if len(crossings) > 1 else 10.0
    p0 = np.array([wn0, 0.3, z_m[0] - z_inf0, 0.0, z_inf0])
    fit = least_squares(lambda p: model(p) - z_m, p0, x_scale=[10.0, 0.1, 0.01, 0.01, 0.1])
    return float(fit.x[0]), float(fit.x[1])


def check_vmc(n_configurations: int = 1000, seed: int = 0) -> dict:
    """The transform check and the illusion check on Spring Flamingo.

    Returns
    -------
    dict
        ``jacobian_max_abs_error`` (closed form vs Pinocchio, over ``configurations`` random
        states per leg), ``configurations``, ``mass_kg``, and ``illusion``: for each (k, b) pair
        the predicted and measured natural frequency (rad/s) and damping ratio, with their
        relative errors.
    """
    robot = make_robot("spring-flamingo")
    mass = robot.total_mass_kg
    illusion = []
    for k, b in ILLUSION_PAIRS:
        t, z = height_step_response(robot, k, b)
        wn, zeta = fit_second_order(t, z)
        wn_pred = math.sqrt(k / mass)
        zeta_pred = b / (2.0 * math.sqrt(k * mass))
        illusion.append(
            {
                "stiffness_n_per_m": k,
                "damping_ns_per_m": b,
                "natural_frequency_predicted_radps": wn_pred,
                "natural_frequency_measured_radps": wn,
                "natural_frequency_relative_error": abs(wn - wn_pred) / wn_pred,
                "damping_ratio_predicted": zeta_pred,
                "damping_ratio_measured": zeta,
                "damping_ratio_relative_error": abs(zeta - zeta_pred) / zeta_pred,
            }
        )
    return {
        "jacobian_max_abs_error": jacobian_error(robot, n_configurations, seed),
        "configurations": int(n_configurations),
        "mass_kg": mass,
        "illusion": illusion,
    }
