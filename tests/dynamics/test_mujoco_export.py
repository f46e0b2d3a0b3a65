"""``biped export --format mjcf --floor``: a file MuJoCo's own loader simulates as is.

Loaded with ``mujoco.MjModel.from_xml_path`` alone (nothing of ours), the keyframe ``stand`` has
the feet on the floor; unpowered the robot folds up, never sinks through the floor, and (Spring
Flamingo; M2's undamped limbs swing on for longer) comes to rest on it: then the floor carries
its weight.
"""

import numpy as np
import pytest

from biped.cli import main
from biped.dynamics.contact import GroundContact
from biped.dynamics.mujoco_engine import MujocoSimulator, mujoco_contact_parameters
from biped.robots import make_robot

mujoco = pytest.importorskip("mujoco")


def _normal_force_n(m, d) -> float:
    force, total = np.zeros(6), 0.0
    for c in range(d.ncon):
        mujoco.mj_contactForce(m, d, c, force)
        total += force[0]
    return total


@pytest.mark.parametrize("robot", ["spring-flamingo", "m2"])
def test_the_exported_file_rests_on_its_floor(capsys, tmp_path, robot):
    path = tmp_path / f"{robot}.xml"
    assert main(["export", robot, "--format", "mjcf", "--floor", "-o", str(path)]) == 0
    assert "our ground" in capsys.readouterr().out
    m = mujoco.MjModel.from_xml_path(str(path))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, "stand"))
    mujoco.mj_forward(m, d)
    # the colliding spheres: each in its pairs with the floor
    spheres = sorted({int(max(g1, g2)) for g1, g2 in zip(m.pair_geom1, m.pair_geom2, strict=True)})
    names = {f"{c.name}_sphere" for c in make_robot(robot).contact_points}
    feet = [g for g in spheres if mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) in names]
    assert len(feet) == len(names)
    radius = m.geom_size[spheres[0], 0]
    lowest = [d.geom_xpos[g, 2] - radius for g in feet]
    np.testing.assert_allclose(lowest, 0.0, atol=1e-9)  # standing: the soles on the floor
    weight_n = m.body_subtreemass[0] * -m.opt.gravity[2]
    deepest = 0.0
    for _ in range(int(round((4.0 if robot == "spring-flamingo" else 1.0) / m.opt.timestep))):
        mujoco.mj_step(m, d)
        deepest = max(deepest, max(radius - d.geom_xpos[g, 2] for g in spheres))
    # The folding trunk hits the floor at about 4 m/s; our soft ground (30 kN/m) stops it within
    # 7 cm: nothing sinks through.
    assert deepest < 0.1
    if robot == "m2":  # 3D, its limbs undamped: it does not come to rest in seconds
        return
    assert np.max(np.abs(d.qvel)) < 0.05  # at rest, every sphere within mm of the floor
    assert max(radius - d.geom_xpos[g, 2] for g in spheres) < 0.003
    assert _normal_force_n(m, d) == pytest.approx(weight_n, rel=0.01)


def test_the_file_holds_the_engines_contact_parameters(capsys, tmp_path, spring_flamingo):
    path = tmp_path / "sf.xml"
    assert main(["export", "spring-flamingo", "--format", "mjcf", "--floor", "-o", str(path)]) == 0
    m = mujoco.MjModel.from_xml_path(str(path))
    sim = MujocoSimulator(spring_flamingo)
    assert m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert m.opt.impratio == sim.mj_model.opt.impratio
    def pair_of(model, name):  # the pair of the sphere ``name`` with the floor
        g = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)
        return g, next(p for p in range(model.npair) if g in model.pair_geom1[p : p + 1]
                       or g in model.pair_geom2[p : p + 1])  # fmt: skip

    for c in spring_flamingo.contact_points:
        g, p = pair_of(m, f"{c.name}_sphere")
        _, p_sim = pair_of(sim.mj_model, f"{c.name}_sphere")
        k, b = mujoco_contact_parameters(GroundContact(), m.body_invweight0[m.geom_bodyid[g], 0])
        np.testing.assert_allclose(m.pair_solref[p], (-k, -b), rtol=1e-12)
        np.testing.assert_array_equal(m.pair_solref[p], sim.mj_model.pair_solref[p_sim])
        friction = sim.mj_model.pair_solreffriction[p_sim]
        np.testing.assert_array_equal(m.pair_solreffriction[p], friction)
        assert m.pair_friction[p, 0] == GroundContact().friction_coefficient
        assert m.geom_contype[g] == 0  # the sphere touches the floor through its pair alone
    with pytest.raises(SystemExit):
        main(["export", "spring-flamingo", "--format", "urdf", "--floor", "-o", f"{path}.urdf"])
    assert "--floor goes with --format mjcf" in capsys.readouterr().err
