"""Plain-NumPy twins of the Numba kernels, and a straightforward Pinocchio step to compare with."""

from __future__ import annotations

import numpy as np
import pinocchio as pin


def terrain_twin(x_knots: np.ndarray, z_knots: np.ndarray, x: float) -> tuple[float, float, float]:
    """Height and normal by np.interp, extrapolating the end segments."""
    if x < x_knots[0]:
        i = 0
    elif x > x_knots[-1]:
        i = len(x_knots) - 2
    else:
        i = min(np.searchsorted(x_knots, x, side="right") - 1, len(x_knots) - 2)
    slope = (z_knots[i + 1] - z_knots[i]) / (x_knots[i + 1] - x_knots[i])
    h = z_knots[i] + slope * (x - x_knots[i])
    n = np.array([-slope, 1.0]) / np.hypot(slope, 1.0)
    return h, n[0], n[1]


def closest_points(x_knots, z_knots, x, z):
    """Each segment's closest point to (x, z) (clamped to its ends, the end segments extended):
    its parameter t, and the offsets (qx, qz) from (x, z) to it."""
    x0, dx, dz = x_knots[:-1], np.diff(x_knots), np.diff(z_knots)
    t = ((x - x0) * dx + (z - z_knots[:-1]) * dz) / (dx * dx + dz * dz)
    clamped = t.copy()
    clamped[1:] = np.maximum(clamped[1:], 0.0)
    clamped[:-1] = np.minimum(clamped[:-1], 1.0)
    return t, x0 + clamped * dx - x, z_knots[:-1] + clamped * dz - z


def depth_normal_twin(
    x_knots: np.ndarray,
    z_knots: np.ndarray,
    x: float,
    z: float,
    anchor_x: float = 0.0,
    anchor_z: float = 0.0,
    in_contact: int = 0,
) -> tuple[float, float, float]:
    """The contact's (depth, nx, nz) by brute force: the height field's ``(h - z) n_z``, unless
    a riser (a segment steeper than 45 deg) reaches into [x - g, x + g] (g = h - z > 0) or, in
    contact, lies under the anchor. Then, in contact, the segment of the whole profile nearest
    the anchor is the tracked surface: if the point's perpendicular foot falls within it, the
    distance to its line along its outward normal (its direction turned a quarter turn
    anticlockwise); else (and at touchdown) the distance to the nearest point of the whole
    profile (every segment, clamped; the end segments extended) and the unit vector to it."""
    h, nx, nz = terrain_twin(x_knots, z_knots, x)
    depth = (h - z) * nz
    if depth <= 0.0:
        return depth, nx, nz
    gap = h - z
    x0, x1 = x_knots[:-1], x_knots[1:]
    dx, dz = np.diff(x_knots), np.diff(z_knots)
    riser = np.abs(dz) > dx
    left = np.where(np.arange(x0.size) == 0, -np.inf, x0)
    right = np.where(np.arange(x0.size) == x0.size - 1, np.inf, x1)
    near = (right >= x - gap) & (left <= x + gap)
    under_anchor = (left <= anchor_x) & (anchor_x < right)
    if not np.any(near & riser) and not (in_contact and np.any(under_anchor & riser)):
        return depth, nx, nz
    if in_contact:
        _, ax_off, az_off = closest_points(x_knots, z_knots, anchor_x, anchor_z)
        k = int(np.argmin(np.hypot(ax_off, az_off)))
        t, _, _ = closest_points(x_knots, z_knots, x, z)
        if (t[k] >= 0.0 or k == 0) and (t[k] <= 1.0 or k == x0.size - 1):
            e = np.array([dx[k], dz[k]]) / np.hypot(dx[k], dz[k])
            outward = np.array([-e[1], e[0]])
            tracked = float((np.array([x0[k], z_knots[k]]) - np.array([x, z])) @ outward)
            if tracked > 0.0:
                return tracked, outward[0], outward[1]
    _, qx, qz = closest_points(x_knots, z_knots, x, z)
    i = int(np.argmin(np.hypot(qx, qz)))
    d = float(np.hypot(qx[i], qz[i]))
    return d, qx[i] / d, qz[i] / d


def contact_twin(p, vel, depth, nx, nz, params, anchor, in_contact):
    """The contact law of ROBOTS.md written with vectors, at the penetration ``depth`` along
    the normal (nx, 0, nz); returns (force, anchor, flag, depth)."""
    kn, bn, kt, bt, mu, _ = params
    n = np.array([nx, 0.0, nz])
    if depth <= 0.0:
        return np.zeros(3), anchor.copy(), 0, depth
    anchor = anchor.copy() if in_contact else p + depth * n
    vn = vel @ n
    fn = max(kn * depth - bn * vn, 0.0)
    delta = p - anchor
    delta_t = delta - (delta @ n) * n
    vel_t = vel - vn * n
    ft = -kt * delta_t - bt * vel_t
    if np.linalg.norm(ft) > mu * fn:
        ft = ft * (mu * fn / np.linalg.norm(ft))
        anchor = p + depth * n + ft / kt
    return fn * n + ft, anchor, 1, depth


class PinocchioStep:
    """Semi-implicit Euler written the straightforward way: Pinocchio frames and Jacobians."""

    def __init__(self, sim) -> None:
        self.sim = sim
        self.model = sim.model
        self.data = self.model.createData()
        self.params = sim.contact.as_array()
        self.points = sim.robot.contact_points + sim.robot.body_points
        n = len(self.points)
        self.anchors = np.zeros((n, 3))
        self.flags = np.zeros(n, dtype=int)

    def step(self, q, v, tau_act_full, external=()):
        """One step from (q, v); ``external`` holds (joint, point in its frame, world force)
        triples, given to ``pin.aba`` as spatial forces in the joints' frames."""
        m, d, robot = self.model, self.data, self.sim.robot
        pin.forwardKinematics(m, d, q, v)
        pin.updateFramePlacements(m, d)
        pin.computeJointJacobians(m, d, q)
        tau = tau_act_full.copy()
        for s in robot.soft_stops:
            jid = m.getJointId(s.joint)
            iq, iv = m.joints[jid].idx_q, m.joints[jid].idx_v
            if q[iq] < s.lower_rad:
                tau[iv] += max(
                    s.stiffness_nm_per_rad * (s.lower_rad - q[iq]) - s.damping_nms_per_rad * v[iv],
                    0.0,
                )
            elif q[iq] > s.upper_rad:
                tau[iv] += min(
                    s.stiffness_nm_per_rad * (s.upper_rad - q[iq]) - s.damping_nms_per_rad * v[iv],
                    0.0,
                )
        terrain = self.sim.terrain
        for i, c in enumerate(self.points):
            p = d.oMf[c.frame_id].translation.copy()
            vel = pin.getFrameVelocity(m, d, c.frame_id, pin.LOCAL_WORLD_ALIGNED).linear
            a = self.anchors[i]
            depth, nx, nz = depth_normal_twin(
                terrain.x_m, terrain.z_m, p[0], p[2], a[0], a[2], self.flags[i]
            )
            f, self.anchors[i], self.flags[i], _ = contact_twin(
                p, vel, depth, nx, nz, self.params, self.anchors[i], self.flags[i]
            )
            if self.flags[i]:
                J = pin.getFrameJacobian(m, d, c.frame_id, pin.LOCAL_WORLD_ALIGNED)[:3]
                tau += J.T @ f
        fext = pin.StdVec_Force()
        for _ in range(m.njoints):
            fext.append(pin.Force.Zero())
        for joint, point, force in external:
            f_local = d.oMi[joint].rotation.T @ np.asarray(force, dtype=float)
            fext[joint] = fext[joint] + pin.Force(f_local, np.cross(point, f_local))
        a = pin.aba(m, d, q, v, tau, fext)
        v_next = v + self.sim.dt_s * a
        return pin.integrate(m, q, v_next * self.sim.dt_s), v_next
