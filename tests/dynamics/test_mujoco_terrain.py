"""Our terrain as MuJoCo boxes: the ground MuJoCo sees is ours, and a walk on it is ours.

Rays cast straight down at sampled x (``mujoco.mj_ray``, beside the robot, at y = 1.5 m) meet
MuJoCo's ground at our terrain's height with our terrain's normal; Raibert walking onto a slope
and up and down stairs on MuJoCo keeps our engine's speed.
"""

import numpy as np
import pytest

from biped.control.presets import make_controller
from biped.dynamics import flat, slope
from biped.dynamics.mujoco_engine import MujocoSimulator, make_simulator
from biped.dynamics.mujoco_terrain import BOX_PREFIX, terrain_boxes
from biped.dynamics.terrain import parse_terrain_spec, random_slopes, steps
from biped.tasks.walking import walk

mujoco = pytest.importorskip("mujoco")

_TERRAINS = {
    "slope": slope(0.2, start_m=1.0),
    "downhill": slope(-0.3),
    "random-slopes": random_slopes(np.random.default_rng(3), 0.1, length_m=60.0),
    "stairs up": steps(0.08, 0.3, 20),
    "stairs down": steps(-0.1, 0.25, 20),
    "mixed course": parse_terrain_spec("mixed:0.15:0.03..0.08:0.25..0.4").make(
        np.random.default_rng(0)
    ),
}


def _ray_down(sim: MujocoSimulator, x_m: float, top_m: float, prefix: str = BOX_PREFIX):
    """The height (m) and unit normal (3,) of the first surface under (x, 1.5, top), a geom
    whose name starts with ``prefix``."""
    geom = np.zeros(1, dtype=np.int32)
    normal = np.zeros(3)
    start = np.array([x_m, 1.5, top_m])
    distance = mujoco.mj_ray(
        sim.mj_model, sim.mj_data, start, np.array([0.0, 0.0, -1.0]), None, 1, -1, geom, normal
    )
    assert distance > 0.0, f"no ground under x = {x_m}"
    name = mujoco.mj_id2name(sim.mj_model, mujoco.mjtObj.mjOBJ_GEOM, int(geom[0]))
    assert name.startswith(prefix)
    return top_m - distance, normal


@pytest.mark.parametrize("name", list(_TERRAINS))
def test_mujoco_sees_our_terrains_height_and_normal(spring_flamingo, name):
    terrain = _TERRAINS[name]
    sim = MujocoSimulator(spring_flamingo, terrain=terrain)
    rng = np.random.default_rng(0)
    # Beyond the knots too: the end segments extend.
    xs = rng.uniform(terrain.x_m[0] - 20.0, terrain.x_m[-1] + 20.0, size=400)
    for x in xs:
        h = terrain.height_m(x)
        height, normal = _ray_down(sim, x, h + 2.0)
        assert height == pytest.approx(h, abs=1e-9), x
        np.testing.assert_allclose(normal, terrain.normal(x), atol=1e-9, err_msg=str(x))


def test_each_segment_is_one_box_whose_top_face_is_the_segment():
    terrain = steps(0.1, 0.3, 3)
    boxes = terrain_boxes(terrain)
    assert len(boxes) == terrain.x_m.size + 1  # the segments and the two extended ends
    for (pos, quat, size), x0, x1, z0, z1 in zip(
        boxes[1:-1], terrain.x_m[:-1], terrain.x_m[1:], terrain.z_m[:-1], terrain.z_m[1:],
        strict=True,
    ):
        rotation = np.zeros(9)
        mujoco.mju_quat2Mat(rotation, quat)
        rotation = rotation.reshape(3, 3)
        top = pos + size[2] * rotation[:, 2]
        ends = [top - size[0] * rotation[:, 0], top + size[0] * rotation[:, 0]]
        np.testing.assert_allclose(ends[0][[0, 2]], [x0, z0], atol=1e-12)
        np.testing.assert_allclose(ends[1][[0, 2]], [x1, z1], atol=1e-12)


def test_a_new_terrain_rebuilds_the_ground(spring_flamingo):
    sim = MujocoSimulator(spring_flamingo)
    q = sim.q
    sim.set_terrain(_TERRAINS["stairs up"])
    sim.reset(q)
    assert _ray_down(sim, 1.5, 1.0)[0] == pytest.approx(0.08 * 2, abs=1e-9)
    sim.set_terrain(flat(-0.05))
    sim.reset(q)
    assert _ray_down(sim, 1.5, 1.0, prefix="floor")[0] == pytest.approx(-0.05, abs=1e-12)
    sim.set_terrain(flat(-0.02))  # flat to flat: the plane moves, the model stays
    sim.reset(q)
    assert _ray_down(sim, 1.5, 1.0, prefix="floor")[0] == pytest.approx(-0.02, abs=1e-12)


# On 3 cm stairs up Raibert falls at 4.5 s on MuJoCo's contact, not with our ground law in MuJoCo
# (ground="ours"): MuJoCo's 5 mm toe sphere, reaching 5 mm ahead of our point, stubs a riser our
# point passes (docs/simulation.md). 3 cm down is a stumbling walk in both engines (touchdowns of
# up to 450 N, the speed between 0.3 and 1.2 m/s), where two engines part as two round-offs
# would; 2 cm down is a regular one.
@pytest.mark.parametrize("spec", ["slope:0.05", "stairs:0.02:0.3", "stairs:-0.02:0.3"])
def test_raibert_walks_onto_a_slope_and_stairs_on_mujoco_at_our_speed(spring_flamingo, spec):
    terrain = parse_terrain_spec(spec).make()
    results = {}
    for engine in ("ours", "mujoco"):
        sim = make_simulator(engine, spring_flamingo, terrain=terrain)
        controller = make_controller(spring_flamingo, "raibert", 0.5)
        results[engine] = walk(spring_flamingo, controller, 6.0, simulator=sim)
    assert not results["mujoco"].fell
    assert results["mujoco"].distance_m > 2.0  # well onto the slope or the stairs (from 1 m)
    assert abs(results["mujoco"].mean_speed_mps - results["ours"].mean_speed_mps) < 0.05
