"""MuJoCo twins of our robots, and the conversions between MuJoCo's state and Pinocchio's.

:func:`mujoco_model` compiles :func:`biped.robots.export.to_mjcf`; :class:`MujocoStateMap`
converts states, forces and accelerations by joint name, so it does not depend on the two
engines ordering joints alike. ``mujoco`` is an optional dependency (the ``bench`` extra) and is
imported only when a function here needs it.

Conventions, for a free-flyer base with world rotation ``R`` (body to world), linear velocity
``v`` of the base origin and angular velocity ``w``, both in the BASE (local) frame as
Pinocchio has them:

============  ======================================  =========================================
quantity      Pinocchio (q, v, tau, a)                MuJoCo free joint (qpos, qvel, qfrc, qacc)
============  ======================================  =========================================
position      ``q[0:3]`` = origin in world            ``qpos[0:3]``, the same
orientation   ``q[3:7]`` = quaternion (x, y, z, w)    ``qpos[3:7]`` = quaternion (w, x, y, z)
velocity      ``v[0:3]`` = ``v`` (local)              ``qvel[0:3]`` = ``R v`` (WORLD)
              ``v[3:6]`` = ``w`` (local)              ``qvel[3:6]`` = ``w`` (local), the same
force         ``tau[0:3]`` = force ``f`` (local)      ``qfrc[0:3]`` = ``R f`` (WORLD)
              ``tau[3:6]`` = torque about the origin  ``qfrc[3:6]``, the same (local)
acceleration  ``a[0:3]`` = dv/dt of the local ``v``   ``qacc[0:3]`` = d(R v)/dt = ``R (a + w x v)``
              ``a[3:6]`` = dw/dt                      ``qacc[3:6]``, the same
============  ======================================  =========================================

One-dof joints (hinge, slide) agree value for value; only their indices differ in general.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from biped.robots.export import to_mjcf
from biped.robots.robot import Robot

if TYPE_CHECKING:
    import mujoco


def mujoco_model(robot: Robot, dt_s: float = 0.0005, floor: bool = False) -> mujoco.MjModel:
    """Compile the MJCF twin of ``robot``: time step ``dt_s``, Euler, no damping or armature.

    Nothing collides unless ``floor`` (see :func:`biped.robots.export.to_mjcf`).
    """
    import mujoco

    return mujoco.MjModel.from_xml_string(to_mjcf(robot, dt_s, floor))


@dataclass(frozen=True)
class MujocoStateMap:
    """Index maps between a robot's Pinocchio vectors and its MuJoCo twin's.

    Build it with :func:`state_map`. Arrays hold MuJoCo indices for the Pinocchio indices of the
    one-dof joints; the free-flyer base, if any, is converted as the module docstring explains.

    Attributes
    ----------
    nq, nv : int
        Sizes of Pinocchio's q and v (MuJoCo's nq and nv are the same).
    q_index, qpos_index : numpy.ndarray
        Shape (n1,), int: ``qpos[qpos_index] = q[q_index]`` for the one-dof joints.
    v_index, qvel_index : numpy.ndarray
        Shape (n1,), int: ``qvel[qvel_index] = v[v_index]`` for the one-dof joints.
    free_q, free_qpos, free_v, free_qvel : int
        First index of the free flyer in q, qpos, v, qvel; -1 when there is none.
    ctrl_v_index : numpy.ndarray
        Shape (nu,), int: index in v of the joint that motor ``i`` drives.
    """

    nq: int
    nv: int
    q_index: np.ndarray
    qpos_index: np.ndarray
    v_index: np.ndarray
    qvel_index: np.ndarray
    free_q: int
    free_qpos: int
    free_v: int
    free_qvel: int
    ctrl_v_index: np.ndarray

    def _rotation(self, q: np.ndarray) -> np.ndarray:
        return pin.Quaternion(q[self.free_q + 3 : self.free_q + 7]).normalized().matrix()

    def to_mujoco(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """MuJoCo ``(qpos, qvel)`` of the Pinocchio state ``(q, v)``."""
        q, v = np.asarray(q, dtype=float), np.asarray(v, dtype=float)
        qpos, qvel = np.empty(self.nq), np.empty(self.nv)
        qpos[self.qpos_index] = q[self.q_index]
        qvel[self.qvel_index] = v[self.v_index]
        if self.free_q >= 0:
            fq, fp, fv, fw = self.free_q, self.free_qpos, self.free_v, self.free_qvel
            qpos[fp : fp + 3] = q[fq : fq + 3]
            qpos[fp + 3] = q[fq + 6]
            qpos[fp + 4 : fp + 7] = q[fq + 3 : fq + 6]
            qvel[fw : fw + 3] = self._rotation(q) @ v[fv : fv + 3]
            qvel[fw + 3 : fw + 6] = v[fv + 3 : fv + 6]
        return qpos, qvel

    def from_mujoco(self, qpos: np.ndarray, qvel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pinocchio ``(q, v)`` of the MuJoCo state ``(qpos, qvel)``."""
        qpos, qvel = np.asarray(qpos, dtype=float), np.asarray(qvel, dtype=float)
        q, v = np.empty(self.nq), np.empty(self.nv)
        q[self.q_index] = qpos[self.qpos_index]
        v[self.v_index] = qvel[self.qvel_index]
        if self.free_q >= 0:
            fq, fp, fv, fw = self.free_q, self.free_qpos, self.free_v, self.free_qvel
            q[fq : fq + 3] = qpos[fp : fp + 3]
            q[fq + 3 : fq + 6] = qpos[fp + 4 : fp + 7]
            q[fq + 6] = qpos[fp + 3]
            v[fv : fv + 3] = self._rotation(q).T @ qvel[fw : fw + 3]
            v[fv + 3 : fv + 6] = qvel[fw + 3 : fw + 6]
        return q, v

    def force_to_mujoco(self, q: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """MuJoCo generalized force (``qfrc_applied``) of Pinocchio's ``tau`` at ``q``."""
        tau = np.asarray(tau, dtype=float)
        qfrc = np.empty(self.nv)
        qfrc[self.qvel_index] = tau[self.v_index]
        if self.free_q >= 0:
            fv, fw = self.free_v, self.free_qvel
            qfrc[fw : fw + 3] = self._rotation(np.asarray(q)) @ tau[fv : fv + 3]
            qfrc[fw + 3 : fw + 6] = tau[fv + 3 : fv + 6]
        return qfrc

    def acceleration_from_mujoco(
        self, q: np.ndarray, v: np.ndarray, qacc: np.ndarray
    ) -> np.ndarray:
        """Pinocchio ``a`` (= dv/dt) of MuJoCo's ``qacc`` at the Pinocchio state ``(q, v)``."""
        qacc, v = np.asarray(qacc, dtype=float), np.asarray(v, dtype=float)
        a = np.empty(self.nv)
        a[self.v_index] = qacc[self.qvel_index]
        if self.free_q >= 0:
            fv, fw = self.free_v, self.free_qvel
            lin, ang = v[fv : fv + 3], v[fv + 3 : fv + 6]
            a[fv : fv + 3] = self._rotation(np.asarray(q)).T @ qacc[fw : fw + 3] - np.cross(
                ang, lin
            )
            a[fv + 3 : fv + 6] = qacc[fw + 3 : fw + 6]
        return a

    def ctrl_of_tau(self, tau: np.ndarray) -> np.ndarray:
        """MuJoCo ``ctrl`` (motor torques) from a full Pinocchio ``tau`` (its actuated entries)."""
        return np.asarray(tau, dtype=float)[self.ctrl_v_index]


def state_map(robot: Robot, mj_model: mujoco.MjModel) -> MujocoStateMap:
    """Match ``robot``'s joints and motors to ``mj_model``'s by name.

    Raises
    ------
    ValueError
        If a joint or motor of the robot is missing from ``mj_model`` or has another type.
    """
    import mujoco

    model = robot.model
    if (mj_model.nq, mj_model.nv) != (model.nq, model.nv):
        raise ValueError(
            f"mj_model has nq, nv = {mj_model.nq}, {mj_model.nv}; robot {robot.name!r} has "
            f"{model.nq}, {model.nv}"
        )
    q_index, qpos_index, v_index, qvel_index = [], [], [], []
    free = (-1, -1, -1, -1)
    for j in range(1, model.njoints):
        name, jm = model.names[j], model.joints[j]
        mj_id = mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if mj_id < 0:
            raise ValueError(f"mj_model has no joint {name!r}")
        adr_q, adr_v = int(mj_model.jnt_qposadr[mj_id]), int(mj_model.jnt_dofadr[mj_id])
        is_free = mj_model.jnt_type[mj_id] == mujoco.mjtJoint.mjJNT_FREE
        if is_free != (jm.shortname() == "JointModelFreeFlyer") or (not is_free and jm.nv != 1):
            raise ValueError(f"joint {name!r} has different types in the robot and mj_model")
        if is_free:
            free = (jm.idx_q, adr_q, jm.idx_v, adr_v)
        else:
            q_index.append(jm.idx_q)
            qpos_index.append(adr_q)
            v_index.append(jm.idx_v)
            qvel_index.append(adr_v)
    ctrl = []
    for i in range(mj_model.nu):
        joint = int(mj_model.actuator_trnid[i, 0])
        name = mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_JOINT, joint)
        ctrl.append(robot.joint_v_index(name))
    as_int = np.array
    return MujocoStateMap(
        nq=model.nq,
        nv=model.nv,
        q_index=as_int(q_index, dtype=np.int64),
        qpos_index=as_int(qpos_index, dtype=np.int64),
        v_index=as_int(v_index, dtype=np.int64),
        qvel_index=as_int(qvel_index, dtype=np.int64),
        free_q=free[0],
        free_qpos=free[1],
        free_v=free[2],
        free_qvel=free[3],
        ctrl_v_index=as_int(ctrl, dtype=np.int64),
    )


def set_state(
    mj_model: mujoco.MjModel,
    mj_data: mujoco.MjData,
    smap: MujocoStateMap,
    q: np.ndarray,
    v: np.ndarray,
) -> None:
    """Write the Pinocchio state ``(q, v)`` into ``mj_data`` and run ``mj_forward``."""
    import mujoco

    mj_data.qpos[:], mj_data.qvel[:] = smap.to_mujoco(q, v)
    mujoco.mj_forward(mj_model, mj_data)


def standing_state(
    robot: Robot, mj_model: mujoco.MjModel, mj_data: mujoco.MjData
) -> MujocoStateMap:
    """Put the MuJoCo twin at rest, standing in ``robot.neutral_configuration()``.

    That is straight legs and flat feet with the soles at z = 0.
    Clears time, controls and applied forces, runs ``mj_forward``, and returns the state map.
    """
    import mujoco

    smap = state_map(robot, mj_model)
    mujoco.mj_resetData(mj_model, mj_data)
    set_state(mj_model, mj_data, smap, robot.neutral_configuration(), np.zeros(robot.nv))
    return smap
