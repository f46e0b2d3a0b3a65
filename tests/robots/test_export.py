"""URDF and MJCF exports: Pinocchio and MuJoCo load back the same robot, with the same dynamics."""

import dataclasses
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest

from biped.robots import make_robot
from biped.robots.export import (
    export,
    model_from_urdf,
    to_mjcf,
    to_urdf,
    write_mjcf,
    write_urdf,
)
from biped.robots.mujoco_compat import mujoco_model, set_state, standing_state, state_map
from tests.robots.states import assert_close, full_mass_matrix, random_state

N_STATES = 10
#: Relative agreement asked of two engines' forward dynamics (measured: about 2e-13).
ENGINE_TOL = 1e-9


@pytest.fixture(scope="module", params=["spring-flamingo", "m2", "m2-varied"])
def any_robot(request):
    if request.param == "m2-varied":
        return make_robot("m2", ["thigh_mass_kg=3.5", "foot_inertia_kgm2=0.001,0.002,0.0025"])
    return make_robot(request.param)


def _assert_same_dynamics(robot, other: pin.Model, seed: int) -> None:
    model, data, other_data = robot.model, robot.model.createData(), other.createData()
    rng = np.random.default_rng(seed)
    for _ in range(N_STATES):
        q, v, tau = random_state(robot, rng)
        assert_close(
            full_mass_matrix(other, other_data, q), full_mass_matrix(model, data, q), ENGINE_TOL
        )
        assert_close(pin.aba(other, other_data, q, v, tau), pin.aba(model, data, q, v, tau), 1e-9)


def _frame_positions(model: pin.Model, q: np.ndarray, names) -> np.ndarray:
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    return np.array([data.oMf[model.getFrameId(n)].translation for n in names])


# ---------------------------------------------------------------------------------------- URDF


def test_urdf_loads_back_with_the_same_joints(any_robot):
    model = any_robot.model
    other = model_from_urdf(to_urdf(any_robot), floating=not any_robot.planar)
    assert (other.nq, other.nv) == (model.nq, model.nv)
    assert list(other.names) == list(model.names)
    assert [j.shortname() for j in other.joints] == [j.shortname() for j in model.joints]
    assert sum(i.mass for i in other.inertias) == pytest.approx(any_robot.total_mass_kg, abs=1e-12)
    np.testing.assert_array_equal(
        other.effortLimit[any_robot.actuated_v_index], any_robot.torque_limit_nm
    )


def test_urdf_gives_the_same_dynamics(any_robot):
    other = model_from_urdf(to_urdf(any_robot), floating=not any_robot.planar)
    _assert_same_dynamics(any_robot, other, seed=3)


def test_urdf_keeps_the_contact_points_as_frames(any_robot):
    other = model_from_urdf(to_urdf(any_robot), floating=not any_robot.planar)
    names = [c.name for c in any_robot.contact_points] + ["left_sole", "right_sole"]
    q, _, _ = random_state(any_robot, np.random.default_rng(4))
    np.testing.assert_allclose(
        _frame_positions(other, q, names), _frame_positions(any_robot.model, q, names), atol=1e-14
    )


def test_urdf_marks_massless_links_and_effort_limits(m2):
    doc = ET.fromstring(to_urdf(m2))
    links = {link.get("name"): link for link in doc.iter("link")}
    assert links["left_hip_yaw_link"].find("inertial") is None
    assert float(links["body"].find("inertial/mass").get("value")) == m2.spec.body_mass_kg
    efforts = {
        j.get("name"): j.find("limit").get("effort")
        for j in doc.iter("joint")
        if j.get("type") != "fixed"
    }
    assert float(efforts["left_knee"]) == m2.spec.knee_torque_limit_nm
    assert "root" not in efforts  # the free flyer is given at load time


# ---------------------------------------------------------------------------------------- MJCF


def test_pinocchio_loads_our_mjcf_with_the_same_dynamics(any_robot, tmp_path):
    # Pinocchio reads a file, not a string; it turns a body's several joints (the planar base,
    # M2's hip yaw + roll) into one composite joint, which keeps the order of q and v.
    other = pin.buildModelFromMJCF(str(write_mjcf(any_robot, tmp_path / "robot.xml")))
    assert (other.nq, other.nv) == (any_robot.nq, any_robot.nv)
    assert sum(i.mass for i in other.inertias) == pytest.approx(any_robot.total_mass_kg, abs=1e-12)
    _assert_same_dynamics(any_robot, other, seed=5)
    names = [c.name for c in any_robot.contact_points]
    q, _, _ = random_state(any_robot, np.random.default_rng(6))
    np.testing.assert_allclose(
        _frame_positions(other, q, names), _frame_positions(any_robot.model, q, names), atol=1e-14
    )


def test_mjcf_options_and_joints(spring_flamingo):
    doc = ET.fromstring(to_mjcf(spring_flamingo, dt_s=0.0002))
    option = doc.find("option")
    assert option.get("timestep") == "0.0002"
    assert option.get("integrator") == "Euler"
    assert [float(x) for x in option.get("gravity").split()] == [0.0, 0.0, -9.81]
    trunk = doc.find("worldbody/body")
    joints = [(j.get("name"), j.get("type"), j.get("axis")) for j in trunk.findall("joint")]
    assert joints == [
        ("base_x", "slide", "1.0 0.0 0.0"),
        ("base_z", "slide", "0.0 0.0 1.0"),
        ("base_pitch", "hinge", "0.0 1.0 0.0"),
    ]
    motors = [(m.get("joint"), m.get("ctrlrange")) for m in doc.iter("motor")]
    assert motors[:3] == [
        ("left_hip", "-60.0 60.0"),
        ("left_knee", "-60.0 60.0"),
        ("left_ankle", "-30.0 30.0"),
    ]


def test_bad_export_arguments(spring_flamingo, tmp_path):
    with pytest.raises(ValueError, match="dt_s"):
        to_mjcf(spring_flamingo, dt_s=0.0)
    with pytest.raises(ValueError, match="fmt"):
        export(spring_flamingo, "sdf", tmp_path / "x")


def test_export_writes_files(spring_flamingo, tmp_path):
    assert export(spring_flamingo, "urdf", tmp_path / "a.urdf").read_text() == to_urdf(
        spring_flamingo
    )
    assert write_urdf(spring_flamingo, tmp_path / "b.urdf").exists()
    assert export(spring_flamingo, "mjcf", tmp_path / "a.xml", dt_s=0.001).read_text() == to_mjcf(
        spring_flamingo, 0.001
    )


# -------------------------------------------------------------------------------------- MuJoCo


@pytest.fixture(scope="module")
def mujoco():
    return pytest.importorskip("mujoco")


@pytest.fixture(scope="module")
def twin(any_robot, mujoco):
    mj_model = mujoco_model(any_robot)
    return mj_model, mujoco.MjData(mj_model), state_map(any_robot, mj_model)


def test_mujoco_model_matches_sizes_masses_and_adds_nothing(any_robot, twin):
    mj_model, _, smap = twin
    assert (mj_model.nq, mj_model.nv, mj_model.nu) == (
        any_robot.nq,
        any_robot.nv,
        len(any_robot.actuated_joints),
    )
    assert mj_model.body_mass.sum() == pytest.approx(any_robot.total_mass_kg, abs=1e-12)
    assert not np.any(mj_model.dof_damping) and not np.any(mj_model.dof_armature)
    assert not np.any(mj_model.dof_frictionloss) and not np.any(mj_model.jnt_limited)
    assert not np.any(mj_model.geom_contype | mj_model.geom_conaffinity)
    np.testing.assert_array_equal(mj_model.actuator_ctrlrange[:, 1], any_robot.torque_limit_nm)
    np.testing.assert_array_equal(smap.ctrl_v_index, any_robot.actuated_v_index)
    assert mj_model.opt.timestep == 0.0005


def test_state_conversion_round_trips_and_places_the_sites(any_robot, twin, mujoco):
    mj_model, mj_data, smap = twin
    rng = np.random.default_rng(7)
    names = [c.name for c in any_robot.contact_points]
    for _ in range(N_STATES):
        q, v, _ = random_state(any_robot, rng)
        q_back, v_back = smap.from_mujoco(*smap.to_mujoco(q, v))
        np.testing.assert_allclose(q_back, q, atol=1e-15)
        np.testing.assert_allclose(v_back, v, atol=1e-14)
        set_state(mj_model, mj_data, smap, q, v)
        sites = [mj_data.site(n).xpos for n in names]
        np.testing.assert_allclose(sites, _frame_positions(any_robot.model, q, names), atol=1e-14)
        # Same motion, so the same site velocities (MuJoCo's free-joint qvel is world-linear).
        site = mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_SITE, names[0])
        jac = np.zeros((3, mj_model.nv))
        mujoco.mj_jacSite(mj_model, mj_data, jac, None, site)
        data = any_robot.model.createData()
        pin.forwardKinematics(any_robot.model, data, q, v)
        pin.updateFramePlacements(any_robot.model, data)
        expected = pin.getFrameVelocity(
            any_robot.model, data, any_robot.frame_id(names[0]), pin.LOCAL_WORLD_ALIGNED
        ).linear
        np.testing.assert_allclose(jac @ mj_data.qvel, expected, atol=1e-12)


def test_mujoco_mass_matrix_is_ours_in_its_coordinates(any_robot, twin, mujoco):
    """qvel = T v (T rotates the free flyer's linear part to the world): M_pin = T' M_mj T."""
    mj_model, mj_data, smap = twin
    rng = np.random.default_rng(8)
    model, data = any_robot.model, any_robot.model.createData()
    for _ in range(N_STATES):
        q, v, _ = random_state(any_robot, rng)
        set_state(mj_model, mj_data, smap, q, v)
        M_mj = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(mj_model, mj_data, M_mj)
        T = np.column_stack([smap.to_mujoco(q, e)[1] for e in np.eye(model.nv)])
        assert_close(T.T @ M_mj @ T, full_mass_matrix(model, data, q), ENGINE_TOL)


def test_mujoco_forward_dynamics_agree_with_aba(any_robot, twin, mujoco):
    mj_model, mj_data, smap = twin
    model, data = any_robot.model, any_robot.model.createData()
    rng = np.random.default_rng(9)
    for _ in range(N_STATES):
        q, v, tau = random_state(any_robot, rng)
        # Actuated joints through the motors (within their limits), the base by applied forces.
        tau[any_robot.actuated_v_index] = rng.uniform(-1.0, 1.0) * any_robot.torque_limit_nm
        a = pin.aba(model, data, q, v, tau)
        passive = tau.copy()
        passive[any_robot.actuated_v_index] = 0.0
        mj_data.ctrl[:] = smap.ctrl_of_tau(tau)
        mj_data.qfrc_applied[:] = smap.force_to_mujoco(q, passive)
        set_state(mj_model, mj_data, smap, q, v)
        assert_close(smap.acceleration_from_mujoco(q, v, mj_data.qacc), a, ENGINE_TOL)


def test_standing_state_puts_the_soles_on_the_ground(any_robot, mujoco):
    mj_model = mujoco_model(any_robot, dt_s=0.001, floor=True)
    mj_data = mujoco.MjData(mj_model)
    smap = standing_state(any_robot, mj_model, mj_data)
    q, v = smap.from_mujoco(mj_data.qpos, mj_data.qvel)
    np.testing.assert_allclose(q, any_robot.neutral_configuration(), atol=1e-15)
    assert not np.any(v)
    for contact in any_robot.contact_points:
        assert mj_data.site(contact.name).xpos[2] == pytest.approx(0.0, abs=1e-12)
    # With the floor, exactly the contact spheres touch it once the robot sinks into it.
    mj_data.qpos[1 if any_robot.planar else 2] -= 0.001
    mujoco.mj_forward(mj_model, mj_data)
    assert mj_data.ncon == len(any_robot.contact_points)


def _with_massless(robot, joint_names):
    model = pin.Model(robot.model)
    for name in joint_names:
        model.inertias[model.getJointId(name)] = pin.Inertia.Zero()
    return dataclasses.replace(robot, model=model)


def test_a_massless_link_away_from_its_child_merges_with_the_joint_anchored(
    spring_flamingo, mujoco
):
    """A massless shin: the knee moves into the foot body, anchored 0.42 m above the ankle."""
    robot = _with_massless(spring_flamingo, ["left_knee"])
    mj_model = mujoco_model(robot)
    knee = mj_model.joint("left_knee")
    assert mj_model.body(knee.bodyid[0]).name == "left_foot"
    np.testing.assert_allclose(knee.pos, [0.0, 0.0, robot.spec.shin_length_m])
    mj_data, smap = mujoco.MjData(mj_model), state_map(robot, mj_model)
    model, data = robot.model, robot.model.createData()
    rng = np.random.default_rng(10)
    for _ in range(N_STATES):
        q, v, tau = random_state(robot, rng)
        mj_data.qfrc_applied[:] = smap.force_to_mujoco(q, tau)
        set_state(mj_model, mj_data, smap, q, v)
        a = pin.aba(model, data, q, v, tau)
        assert_close(smap.acceleration_from_mujoco(q, v, mj_data.qacc), a, ENGINE_TOL)


def test_a_massless_link_with_two_children_is_refused(spring_flamingo):
    with pytest.raises(ValueError, match="'base_pitch' carries no mass"):
        to_mjcf(_with_massless(spring_flamingo, ["base_pitch"]))


def test_state_map_refuses_another_robots_model(spring_flamingo, m2, mujoco):
    with pytest.raises(ValueError, match="nq, nv"):
        state_map(spring_flamingo, mujoco_model(m2))
