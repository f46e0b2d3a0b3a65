"""The compliant ground contact of ROBOTS.md: one point, one call.

Normal: a unilateral spring-damper on the penetration depth d (measured along the terrain normal)
and its rate, ``f_n = max(0, k_n d + b_n d_dot)``; the ground never pulls.

Tangential: a spring-damper that pulls the point towards its anchor, the place where it touched
down: ``f_t = -k_t (p - a)_t - b_t v_t``. When ``|f_t| > mu f_n`` the point slips: the force is
scaled back onto the friction cone and the anchor is dragged so that the spring alone would give
that force. When the point leaves the ground, its anchor is forgotten.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numba
import numpy as np


@dataclass(frozen=True)
class GroundContact:
    """Parameters of the compliant ground, per contact point.

    Attributes
    ----------
    normal_stiffness_n_per_m : float
        k_n. 2e4-5e4 N/m per point is usual for robots of 15-25 kg.
    normal_damping_ns_per_m : float
        b_n. Explicit damping is stable while ``dt * b / m < 2`` for every mode it damps; the
        stiffest is a light foot rocking about its ankle, ``b_n (x_heel^2 + x_toe^2) / I_ankle``:
        on Spring Flamingo 150 N s/m gives ``dt * b / I = 0.97`` at dt = 0.5 ms, 300 N s/m
        would be unstable (2.0).
    tangential_stiffness_n_per_m : float
        k_t of the anchor spring.
    tangential_damping_ns_per_m : float
        b_t of the anchor damper.
    friction_coefficient : float
        mu, the slip threshold |f_t| <= mu f_n.
    max_penetration_m : float
        A deeper penetration is taken as divergence (the simulation raises).
    """

    normal_stiffness_n_per_m: float = 3.0e4
    normal_damping_ns_per_m: float = 150.0
    tangential_stiffness_n_per_m: float = 3.0e4
    tangential_damping_ns_per_m: float = 150.0
    friction_coefficient: float = 0.7
    max_penetration_m: float = 0.05

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            positive = f.name in ("normal_stiffness_n_per_m", "max_penetration_m")
            bad = not isinstance(value, (int, float)) or not math.isfinite(value)
            bad = bad or value < 0.0 or (positive and value == 0.0)
            if bad:
                rule = "positive" if positive else "non-negative"
                raise ValueError(f"GroundContact.{f.name} must be {rule} and finite, got {value!r}")

    def as_array(self) -> np.ndarray:
        """(k_n, b_n, k_t, b_t, mu, max_penetration), the layout :func:`contact_force` takes."""
        return np.array(
            [
                self.normal_stiffness_n_per_m,
                self.normal_damping_ns_per_m,
                self.tangential_stiffness_n_per_m,
                self.tangential_damping_ns_per_m,
                self.friction_coefficient,
                self.max_penetration_m,
            ]
        )


@numba.njit(cache=True)
def contact_force(
    p: np.ndarray,
    vel: np.ndarray,
    height: float,
    nx: float,
    nz: float,
    params: np.ndarray,
    anchor: np.ndarray,
    force: np.ndarray,
    in_contact: int,
) -> tuple[int, float]:
    """Ground reaction force on one point; updates ``anchor`` and writes ``force`` in place.

    Parameters
    ----------
    p, vel : numpy.ndarray
        Shape (3,), world position (m) and velocity (m/s) of the point.
    height, nx, nz : float
        Terrain height under the point (m) and unit normal (nx, 0, nz).
    params : numpy.ndarray
        (k_n, b_n, k_t, b_t, mu, max_penetration), see :class:`GroundContact`.
    anchor : numpy.ndarray
        Shape (3,), the touchdown anchor (m); read when in contact, rewritten.
    force : numpy.ndarray
        Shape (3,), output: the force on the point (N).
    in_contact : int
        1 if the point was on the ground at the previous step.

    Returns
    -------
    (in_contact, depth) : tuple of int and float
        Contact flag after this step and the penetration depth (m, > 0 when in contact).
    """
    depth = (height - p[2]) * nz
    if depth <= 0.0:
        force[0] = 0.0
        force[1] = 0.0
        force[2] = 0.0
        return 0, depth
    if in_contact == 0:
        # Touchdown: the anchor is where the point meets the surface.
        anchor[0] = p[0] + depth * nx
        anchor[1] = p[1]
        anchor[2] = p[2] + depth * nz
    kn = params[0]
    bn = params[1]
    kt = params[2]
    bt = params[3]
    mu = params[4]
    vn = vel[0] * nx + vel[2] * nz
    fn = kn * depth - bn * vn
    if fn < 0.0:
        fn = 0.0
    # Tangential displacement from the anchor and tangential velocity.
    dx = p[0] - anchor[0]
    dy = p[1] - anchor[1]
    dz = p[2] - anchor[2]
    dn = dx * nx + dz * nz
    tx = dx - dn * nx
    ty = dy
    tz = dz - dn * nz
    vtx = vel[0] - vn * nx
    vty = vel[1]
    vtz = vel[2] - vn * nz
    fx = -kt * tx - bt * vtx
    fy = -kt * ty - bt * vty
    fz = -kt * tz - bt * vtz
    ft = math.sqrt(fx * fx + fy * fy + fz * fz)
    limit = mu * fn
    if ft > limit:
        # Slip: onto the friction cone, and the anchor follows so the spring alone gives it.
        scale = limit / ft
        fx *= scale
        fy *= scale
        fz *= scale
        if kt > 0.0:
            anchor[0] = p[0] + depth * nx + fx / kt
            anchor[1] = p[1] + fy / kt
            anchor[2] = p[2] + depth * nz + fz / kt
    force[0] = fn * nx + fx
    force[1] = fy
    force[2] = fn * nz + fz
    return 1, depth
