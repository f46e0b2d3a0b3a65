"""The compliant ground contact of ROBOTS.md: one point, one call.

Normal: a unilateral spring-damper on the penetration depth d (measured along the terrain normal)
and its rate, ``f_n = max(0, k_n d + b_n d_dot)``; the ground never pulls. The depth and normal
are :func:`~biped.dynamics.terrain.terrain_depth_normal`'s: the height field's, except near a
riser, where a point in contact keeps the surface its anchor lies on (while within its extent)
and otherwise gets the distance to the nearest surface point and the direction to it.

Tangential: a spring-damper that pulls the point towards its anchor, the place where it touched
down: ``f_t = -k_t (p - a)_t - b_t v_t``. When ``|f_t| > mu f_n`` the point slips: the force is
scaled back onto the friction cone and the anchor is dragged so that the spring alone would give
that force. When the point leaves the ground, its anchor is forgotten.

Damping ratio: ``zeta = b / (2 sqrt(k m))`` against the mass ``m`` each point carries, the ratio
of a body of mass ``n m`` bouncing on ``n`` points (each with k and b in parallel, the mode
``n k`` on ``n m``). For a robot, ``m`` is the foot's: the mass of the body that holds one
foot's contact points, over their number (:func:`foot_mass_per_point_kg`; Spring Flamingo
0.3466 kg over 2 points, M2 0.415 kg over 4): the mode that rings on an underdamped ground is a
foot bouncing on its points. The default ground (150 N s/m) is 1.04 for Spring Flamingo's foot
and 1.35 for M2's; the whole robot bouncing on its four points is 0.23 (Spring Flamingo).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numba
import numpy as np

from biped.validation import check_non_negative_fields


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
    max_penetration_m: float = 0.2

    def __post_init__(self) -> None:
        check_non_negative_fields(self, positive=("normal_stiffness_n_per_m", "max_penetration_m"))

    def damping_ratio(self, mass_per_point_kg: float) -> float:
        """The normal law's damping ratio ``b_n / (2 sqrt(k_n m))`` against the mass each
        point carries (kg; module docstring)."""
        _check_mass(mass_per_point_kg)
        return self.normal_damping_ns_per_m / (
            2.0 * math.sqrt(self.normal_stiffness_n_per_m * mass_per_point_kg)
        )

    def with_damping_ratio(self, damping_ratio: float, mass_per_point_kg: float) -> GroundContact:
        """This ground with both dampers set to ``damping_ratio`` against ``mass_per_point_kg``
        (kg): ``b_n = 2 zeta sqrt(k_n m)``, ``b_t = 2 zeta sqrt(k_t m)``."""
        _check_mass(mass_per_point_kg)
        if not (isinstance(damping_ratio, (int, float)) and 0.0 <= damping_ratio <= 100.0):
            raise ValueError(f"damping_ratio must be a number in [0, 100], got {damping_ratio!r}")
        return replace(
            self,
            normal_damping_ns_per_m=2.0 * damping_ratio
            * math.sqrt(self.normal_stiffness_n_per_m * mass_per_point_kg),
            tangential_damping_ns_per_m=2.0 * damping_ratio
            * math.sqrt(self.tangential_stiffness_n_per_m * mass_per_point_kg),
        )  # fmt: skip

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


def _check_mass(mass_kg: float) -> None:
    if not (isinstance(mass_kg, (int, float)) and math.isfinite(mass_kg) and mass_kg > 0.0):
        raise ValueError(f"mass_per_point_kg must be a positive finite number, got {mass_kg!r}")


def foot_mass_per_point_kg(robot) -> float:
    """The mass each of a foot's contact points carries for :meth:`GroundContact.damping_ratio`:
    the mass of the body that holds the first contact point over the number of points on it
    (kg; Spring Flamingo 0.1733, M2 0.1037)."""
    first = robot.contact_points[0]
    n_points = sum(1 for c in robot.contact_points if c.joint_id == first.joint_id)
    return float(robot.model.inertias[first.joint_id].mass) / n_points


def foot_rocking_damping(robot, dt_s: float, contact: GroundContact | None = None) -> float:
    """The largest ``dt b_n sum(l_i^2) / I`` of the robot's feet: each foot rocking about the
    joint that carries its contact points (Spring Flamingo's ankle, M2's ankle roll), ``l_i``
    each point's lever of a vertical force about the joint's axis and ``I`` the foot's inertia
    about it, standing in the neutral configuration.

    Explicit damping of that mode is stable only below 2 and leaves a sign-alternating error
    ``1 - dt b / I`` per step (the spurious root), which the controller, a whole number of
    physics steps apart, samples in phase: the foot chatters between its edges and its centre
    of pressure is not the one its ankle torques ask for. Measured on M2 (0.94) with its feet
    widened and their inertia kept, from the learning task's start: Raibert, the capture point
    and the reference rule walk at 0.12 m (1.70); at 0.125 m (1.85) the first two fall, at
    0.133 m (2.11) all three within 3 s. Spring Flamingo 0.97 (pitch), M2's feet 1.5x wider with
    the wider sole's inertia 1.37. Only points carried by a one-degree-of-freedom joint count;
    0 if there are none.
    """
    import pinocchio as pin

    contact = contact if contact is not None else GroundContact()
    model = robot.model
    data = model.createData()
    pin.forwardKinematics(model, data, robot.neutral_configuration())
    worst = 0.0
    for joint in sorted({c.joint_id for c in robot.contact_points if c.foot != "body"}):
        if model.joints[joint].nv != 1:  # a floating body on its points (the test block): its
            continue  # rotation is not one foot's rocking about a joint
        axis = np.asarray(data.joints[joint].S).reshape(6, -1)[3:, 0]
        inertia = model.inertias[joint]
        c = np.asarray(inertia.lever)
        shift = inertia.mass * (c @ c * np.eye(3) - np.outer(c, c))
        about_joint = np.asarray(inertia.inertia) + shift
        moment_kgm2 = float(axis @ about_joint @ axis)
        up = data.oMi[joint].rotation.T @ np.array([0.0, 0.0, 1.0])
        levers = [
            float(np.cross(p.local_position_m, up) @ axis)
            for p in robot.contact_points
            if p.joint_id == joint
        ]
        value = dt_s * contact.normal_damping_ns_per_m * sum(x * x for x in levers) / moment_kgm2
        worst = max(worst, value)
    return worst


#: The largest :func:`foot_rocking_damping` a :class:`~biped.dynamics.simulator.Simulator`
#: accepts. The explicit damper's spurious root ``1 - x`` alternates in sign each physics step;
#: at 2 it no longer decays, and already at 1.85 (M2's feet 1.5x wider with the narrow foot's
#: inertia) the stance foot chattered and every rule fell within 3 s. At 1.5 the alternating
#: error at least halves each step. Spring Flamingo 0.97, M2 0.94 at the default 0.5 ms.
MAX_FOOT_ROCKING_DAMPING = 1.5


def check_foot_rocking_damping(robot, dt_s: float, contact: GroundContact) -> None:
    """Refuse a robot, time step and ground whose feet rock past :data:`MAX_FOOT_ROCKING_DAMPING`.

    Raises
    ------
    ValueError
        Naming the value, the bound and what lowers it (a smaller ``dt_s``, a softer normal
        damping, a foot inertia that matches its sole: ``foot_inertia_kgm2``).
    """
    value = foot_rocking_damping(robot, dt_s, contact)  # about 1 ms: once per Simulator
    if not value <= MAX_FOOT_ROCKING_DAMPING:
        raise ValueError(
            f"the feet of {robot.name!r} rock on the ground at dt_s b_n sum(l^2) / I = {value:.3g} "
            f"(dt_s = {dt_s} s, normal damping {contact.normal_damping_ns_per_m} N s/m), above "
            f"{MAX_FOOT_ROCKING_DAMPING}: the explicit contact damping would make the stance foot "
            "chatter from edge to edge. Use a smaller dt_s or a softer normal damping, or give a "
            "wider or longer foot the inertia of its sole (foot_inertia_kgm2)"
        )


@numba.njit(cache=True)
def contact_force(
    px: float,
    py: float,
    pz: float,
    vx: float,
    vy: float,
    vz: float,
    depth: float,
    nx: float,
    nz: float,
    params: np.ndarray,
    ax: float,
    ay: float,
    az: float,
    in_contact: int,
):
    """Ground reaction force on one point, and its anchor after this step.

    Parameters
    ----------
    px, py, pz, vx, vy, vz : float
        World position (m) and velocity (m/s) of the point.
    depth, nx, nz : float
        Penetration depth of the point (m, > 0 in the ground) and the unit normal (nx, 0, nz)
        it is pushed out along, as :func:`~biped.dynamics.terrain.terrain_depth_normal` gives
        them (near a riser: the distance to its face and the face's direction).
    params : numpy.ndarray
        (k_n, b_n, k_t, b_t, mu, max_penetration), see :class:`GroundContact`.
    ax, ay, az : float
        The touchdown anchor (m); read only when ``in_contact``.
    in_contact : int
        1 if the point was on the ground at the previous step.

    Returns
    -------
    (in_contact, depth, fx, fy, fz, ax, ay, az)
        Contact flag after this step, penetration depth (m, > 0 in contact), the force on the
        point (N) and the anchor (m).
    """
    if depth <= 0.0:
        return 0, depth, 0.0, 0.0, 0.0, ax, ay, az
    if in_contact == 0:
        # Touchdown: the anchor is where the point meets the surface.
        ax = px + depth * nx
        ay = py
        az = pz + depth * nz
    kn = params[0]
    bn = params[1]
    kt = params[2]
    bt = params[3]
    mu = params[4]
    vn = vx * nx + vz * nz
    fn = kn * depth - bn * vn
    if fn < 0.0:
        fn = 0.0
    # Tangential displacement from the anchor and tangential velocity.
    dx = px - ax
    dy = py - ay
    dz = pz - az
    dn = dx * nx + dz * nz
    fx = -kt * (dx - dn * nx) - bt * (vx - vn * nx)
    fy = -kt * dy - bt * vy
    fz = -kt * (dz - dn * nz) - bt * (vz - vn * nz)
    ft = math.sqrt(fx * fx + fy * fy + fz * fz)
    limit = mu * fn
    if ft > limit:
        # Slip: onto the friction cone, and the anchor follows so the spring alone gives it.
        scale = limit / ft
        fx *= scale
        fy *= scale
        fz *= scale
        if kt > 0.0:
            ax = px + depth * nx + fx / kt
            ay = py + fy / kt
            az = pz + depth * nz + fz / kt
    return 1, depth, fn * nx + fx, fy, fn * nz + fz, ax, ay, az
