"""The 3D leg kernel of the 3D Turkey Walking tick, against Pinocchio and SpatialLeg."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from biped.control.leg3d_kernel import (
    P_ANKLE,
    P_HIP,
    P_KNEE,
    P_PITCH,
    P_ROLL,
    P_SOLE,
    euler_zyx,
    leg_kinematics,
    quaternion_matrix,
    stance_rows,
    swing_ik,
)
from biped.control.spatial_leg import SpatialLeg
from biped.control.vmc import FrameVMC
from biped.robots import make_robot

N_CONFIGURATIONS = 1000


@pytest.fixture(scope="module")
def robot():
    return make_robot("m2")


def _geom(robot) -> np.ndarray:
    s = robot.spec
    return np.array(
        [
            s.hip_spacing_half_m,
            s.hip_pitch_below_roll_m,
            s.thigh_length_m,
            s.shin_length_m,
            s.ankle_roll_below_pitch_m,
            s.sole_below_ankle_m,
        ]
    )


def _configurations(robot, n: int, seed: int):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        q = robot.neutral_configuration()
        q[:3] = rng.uniform(-1.0, 1.0, 3)
        quat = rng.normal(size=4)
        q[3:7] = quat / np.linalg.norm(quat)
        q[7:] = rng.uniform(-0.8, 0.8, robot.nq - 7)
        yield q, rng.normal(scale=50.0, size=6)


def _legs(robot, q, geom):
    R = np.empty((3, 3))
    quaternion_matrix(q[3], q[4], q[5], q[6], R)
    for side, sign in (("left", 1.0), ("right", -1.0)):
        i = robot.joint_q_index(f"{side}_hip_yaw")
        pts, axes, Rf = np.empty((6, 3)), np.empty((6, 3)), np.empty((3, 3))
        leg_kinematics(q[:3].copy(), R, q[i : i + 6].copy(), sign, geom, pts, axes, Rf)
        yield side, R, pts, axes, Rf


def test_kinematics_equal_pinocchio_placements(robot):
    model, data, geom = robot.model, robot.model.createData(), _geom(robot)
    joints = {
        P_HIP: "hip_yaw",
        P_PITCH: "hip_pitch",
        P_KNEE: "knee",
        P_ANKLE: "ankle_pitch",
        P_ROLL: "ankle_roll",
    }
    for q, _ in _configurations(robot, 200, seed=1):
        pin.framesForwardKinematics(model, data, q)
        for side, R, pts, _, Rf in _legs(robot, q, geom):
            np.testing.assert_allclose(R, data.oMi[1].rotation, atol=1e-12)
            for row, name in joints.items():
                placement = data.oMi[model.getJointId(f"{side}_{name}")]
                np.testing.assert_allclose(pts[row], placement.translation, atol=1e-12)
            sole = data.oMf[model.getFrameId(f"{side}_sole")].translation
            np.testing.assert_allclose(pts[P_SOLE], sole, atol=1e-12)
            foot = data.oMi[model.getJointId(f"{side}_ankle_roll")].rotation
            np.testing.assert_allclose(Rf, foot, atol=1e-12)


def test_stance_transform_equals_frame_vmc_and_spatial_leg(robot):
    """J^T W of the kernel = FrameVMC (Pinocchio) = SpatialLeg, at 1000 seeded states."""
    geom = _geom(robot)
    vmc = {s: FrameVMC(robot, "body", f"{s}_sole") for s in ("left", "right")}
    spatial = {s: SpatialLeg(robot, s) for s in ("left", "right")}
    rows = np.empty((6, 6))
    worst = 0.0
    for q, W in _configurations(robot, N_CONFIGURATIONS, seed=2):
        for side, _, pts, axes, _ in _legs(robot, q, geom):
            stance_rows(q[:3].copy(), pts, axes, rows)
            tau = rows @ W
            iv = robot.joint_v_index(f"{side}_hip_yaw")
            reference = vmc[side].torques(q, W)
            worst = max(worst, np.abs(tau - reference[iv : iv + 6]).max())
            worst = max(worst, np.abs(tau - spatial[side].stance_torques(q, W)).max())
            # The wrench is internal: the base's generalised forces vanish.
            assert np.abs(reference[:6]).max() < 1e-10
    assert worst < 1e-10


def test_stance_torques_hold_the_wrench_in_static_equilibrium(robot):
    """Without gravity, joint torques J^T W with the foot welded and W on the body origin are
    in equilibrium: rnea with zero motion and the wrench as an external force gives them."""
    model = robot.model.copy()
    model.gravity = pin.Motion.Zero()
    data = model.createData()
    geom = _geom(robot)
    rows = np.empty((6, 6))
    for q, W in _configurations(robot, 50, seed=3):
        for side, R, pts, axes, _ in _legs(robot, q, geom):
            stance_rows(q[:3].copy(), pts, axes, rows)
            tau = rows @ W
            # The body pushed by W; the foot pushed by -W (at the body origin): its moment about
            # the ankle roll joint is that of -F applied at the body origin.
            fext = [pin.Force.Zero() for _ in range(model.njoints)]
            body_f = pin.Force(R.T @ W[:3], R.T @ W[3:])
            fext[1] = body_f
            jf = model.getJointId(f"{side}_ankle_roll")
            pin.forwardKinematics(model, data, q)
            oMf = data.oMi[jf]
            r = q[:3] - oMf.translation
            f_world = -W[:3]
            m_world = -W[3:] + np.cross(r, f_world)
            fext[jf] = pin.Force(oMf.rotation.T @ f_world, oMf.rotation.T @ m_world)
            g = pin.rnea(model, data, q, np.zeros(model.nv), np.zeros(model.nv), fext)
            iv = robot.joint_v_index(f"{side}_hip_yaw")
            # rnea gives the torques that hold still under the external forces: -J^T W on the
            # leg's joints, nothing on the other leg and the base.
            np.testing.assert_allclose(-g[iv : iv + 6], tau, atol=1e-9)
            np.testing.assert_allclose(g[:6], 0.0, atol=1e-9)


def test_swing_ik_reaches_the_target_with_the_sole_level(robot):
    geom = _geom(robot)
    rng = np.random.default_rng(4)
    out = np.empty(6)
    for q, _ in _configurations(robot, 300, seed=5):
        q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(*rng.uniform(-0.3, 0.3, 3))).coeffs()
        for side, R, pts, _, _ in _legs(robot, q, geom):
            target = pts[P_HIP] + R @ np.array([0.0, 0.0, -0.7]) + rng.uniform(-0.1, 0.1, 3)
            swing_ik(target, pts[P_HIP].copy(), R, 0.1, geom, out)
            sign = 1.0 if side == "left" else -1.0
            p2, a2, Rf = np.empty((6, 3)), np.empty((6, 3)), np.empty((3, 3))
            leg_kinematics(q[:3].copy(), R, out, sign, geom, p2, a2, Rf)
            np.testing.assert_allclose(p2[P_ANKLE], target, atol=1e-10)
            np.testing.assert_allclose(Rf[:, 2], [0.0, 0.0, 1.0], atol=1e-10)
            assert out[0] == 0.1 and 0.0 <= out[3] <= np.pi


def test_euler_angles_invert_the_rotation():
    rng = np.random.default_rng(6)
    for _ in range(100):
        rpy = rng.uniform([-1.5, -1.5, -3.0], [1.5, 1.5, 3.0])
        R = pin.rpy.rpyToMatrix(*rpy)
        np.testing.assert_allclose(euler_zyx(R), rpy, atol=1e-12)
