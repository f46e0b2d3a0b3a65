"""The Pinocchio models: sizes, masses, the sign conventions of ROBOTS.md, and sound dynamics."""

import numpy as np
import pinocchio as pin
import pytest

from biped.robots import M2Spec, SpringFlamingoSpec, build_robot, make_robot, vary
from tests.robots.states import assert_close, full_mass_matrix, random_state

N_STATES = 20


@pytest.mark.parametrize(
    ("name", "mass_kg", "nq", "nv", "n_act", "n_contacts"),
    [("spring-flamingo", 14.22, 9, 9, 6, 4), ("m2", 24.94, 19, 18, 12, 8)],
)
def test_sizes_and_total_mass(name, mass_kg, nq, nv, n_act, n_contacts):
    robot = make_robot(name)
    assert robot.total_mass_kg == pytest.approx(mass_kg, abs=0.01)
    assert (robot.nq, robot.nv) == (nq, nv)
    assert len(robot.actuated_joints) == len(robot.torque_limit_nm) == n_act
    assert len(robot.contact_points) == n_contacts
    assert robot.model.gravity.linear == pytest.approx([0.0, 0.0, -9.81])


def test_effort_limits_are_the_torque_limits_and_zero_on_the_base(robot):
    effort = robot.model.effortLimit
    np.testing.assert_array_equal(effort[robot.actuated_v_index], robot.torque_limit_nm)
    assert not np.any(np.delete(effort, robot.actuated_v_index))


def test_planar_base_is_px_pz_ry(spring_flamingo):
    model = spring_flamingo.model
    kinds = [model.joints[model.getJointId(n)].shortname() for n in ("base_x", "base_z")]
    assert kinds == ["JointModelPX", "JointModelPZ"]
    assert model.joints[model.getJointId("base_pitch")].shortname() == "JointModelRY"
    assert spring_flamingo.joint_q_index("base_pitch") == 2


def _position(robot, q, frame):
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    return data.oMf[robot.frame_id(frame)].translation.copy()


def _body_com(robot, q):
    data = robot.model.createData()
    pin.forwardKinematics(robot.model, data, q)
    jid = robot.model.frames[robot.frame_id("body")].parentJoint
    return data.oMi[jid].act(robot.model.inertias[jid].lever)


def _pitched(robot, angle_rad):
    q = robot.neutral_configuration()
    if robot.planar:
        q[robot.joint_q_index("base_pitch")] = angle_rad
    else:
        quat = pin.Quaternion(pin.rpy.rpyToMatrix(0.0, angle_rad, 0.0))
        q[3:7] = quat.coeffs()  # (x, y, z, w)
    return q


def _hip_pitch(robot):
    return "left_hip" if robot.planar else "left_hip_pitch"


def _ankle(robot):
    return "left_ankle" if robot.planar else "left_ankle_pitch"


def test_positive_body_pitch_leans_the_trunk_forward(robot):
    upright = _body_com(robot, _pitched(robot, 0.0))
    leaning = _body_com(robot, _pitched(robot, 0.3))
    assert upright[0] == pytest.approx(0.0, abs=1e-12)
    assert leaning[0] == pytest.approx(robot.spec.body_com_above_hip_m * np.sin(0.3))


def test_positive_hip_angle_swings_a_hanging_leg_backward(robot):
    q = robot.neutral_configuration()
    q[robot.joint_q_index(_hip_pitch(robot))] = 0.3
    hip, ankle = _position(robot, q, _hip_pitch(robot)), _position(robot, q, _ankle(robot))
    assert ankle[0] - hip[0] < -0.1


def test_positive_knee_angle_bends_the_shin_back(robot):
    q = robot.neutral_configuration()
    q[robot.joint_q_index("left_knee")] = 0.3
    knee, ankle = _position(robot, q, "left_knee"), _position(robot, q, _ankle(robot))
    assert ankle[0] - knee[0] < -0.1
    assert _position(robot, q, "left_knee")[0] == pytest.approx(0.0, abs=1e-12)


def test_neutral_configuration_stands_on_flat_feet(robot):
    q = robot.neutral_configuration()
    for contact in robot.contact_points:
        assert _position(robot, q, contact.name)[2] == pytest.approx(0.0, abs=1e-12)
    for foot in ("left", "right"):
        points = [robot.contact_points[i].name for i in robot.contact_points_of(foot)]
        xs = [_position(robot, q, name)[0] for name in points]
        assert max(xs) - min(xs) == pytest.approx(robot.spec.foot_length_m)


def test_mass_matrix_is_symmetric_positive_definite(robot):
    model, data = robot.model, robot.model.createData()
    rng = np.random.default_rng(1)
    for _ in range(N_STATES):
        q, _, _ = random_state(robot, rng)
        M = full_mass_matrix(model, data, q)
        # Column i of M, independently of CRBA: the torque that produces a = e_i at v = 0, minus
        # gravity's share. Its agreement with CRBA's upper triangle proves the symmetry.
        g = pin.rnea(model, data, q, np.zeros(model.nv), np.zeros(model.nv))
        columns = np.column_stack(
            [pin.rnea(model, data, q, np.zeros(model.nv), e) - g for e in np.eye(model.nv)]
        )
        assert_close(columns, M, 1e-12)
        assert np.linalg.eigvalsh(M).min() > 0.0


def test_aba_agrees_with_crba_and_rnea(robot):
    model, data = robot.model, robot.model.createData()
    rng = np.random.default_rng(2)
    for _ in range(N_STATES):
        q, v, tau = random_state(robot, rng)
        bias = pin.rnea(model, data, q, v, np.zeros(model.nv))
        a_ref = np.linalg.solve(full_mass_matrix(model, data, q), tau - bias)
        assert_close(pin.aba(model, data, q, v, tau), a_ref, 1e-9)


@pytest.mark.parametrize(
    ("spec", "field", "change"),
    [
        (SpringFlamingoSpec(), "thigh_mass_kg", 0.25),
        (SpringFlamingoSpec(), "foot_mass_kg", -0.1),
        (M2Spec(), "shin_mass_kg", 1.5),
        (M2Spec(), "gimbal_mass_kg", 0.1),
    ],
)
def test_a_varied_link_mass_changes_the_total_by_twice_the_change(spec, field, change):
    before = build_robot(spec).total_mass_kg
    after = build_robot(vary(spec, **{field: getattr(spec, field) + change})).total_mass_kg
    assert after - before == pytest.approx(2.0 * change, abs=1e-12)


def test_a_varied_length_moves_the_feet(spring_flamingo):
    longer = build_robot(vary(spring_flamingo.spec, shin_length_m=0.5))
    q = longer.neutral_configuration()
    assert q[1] == pytest.approx(0.42 + 0.5 + 0.04)
    assert _position(longer, q, "left_heel")[2] == pytest.approx(0.0, abs=1e-12)
