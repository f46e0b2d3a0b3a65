"""Seeded random states of a robot, for the dynamics checks of tests/robots."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from biped.robots import Robot


def random_state(
    robot: Robot, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A random ``(q, v, tau)``: joint angles within +-1 rad, a unit-norm base quaternion (3D)."""
    model = robot.model
    q = rng.uniform(-1.0, 1.0, model.nq)
    if not robot.planar:
        quat = rng.normal(size=4)
        q[3:7] = quat / np.linalg.norm(quat)
    v = rng.normal(size=model.nv)
    tau = rng.normal(scale=5.0, size=model.nv)
    return q, v, tau


def full_mass_matrix(model: pin.Model, data: pin.Data, q: np.ndarray) -> np.ndarray:
    """``pin.crba`` fills the upper triangle only: mirror it into a full matrix."""
    M = np.triu(pin.crba(model, data, q))
    return M + np.triu(M, 1).T


def assert_close(actual: np.ndarray, expected: np.ndarray, tol: float) -> float:
    """Assert ``|actual - expected| <= tol * max(1, max |expected|)``; return the relative error."""
    scale = max(1.0, float(np.max(np.abs(expected))))
    err = float(np.max(np.abs(np.asarray(actual) - np.asarray(expected)))) / scale
    assert err <= tol, f"relative error {err:.3g} > {tol:.3g}"
    return err
