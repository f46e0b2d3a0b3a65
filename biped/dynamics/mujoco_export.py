"""An MJCF that MuJoCo's own loader and viewer simulate as our MuJoCo engine does (``biped export
--floor``).

:func:`biped.robots.export.to_mjcf` with ``floor=True`` is the rigid-body twin with a plane and
contact spheres at MuJoCo's default contact. :func:`mjcf_with_ground` writes into it what
:class:`~biped.dynamics.mujoco_engine.MujocoSimulator` sets on the compiled model: the elliptic
cone and ``impratio``, and on each contact pair of a sphere with the ground (a plane, or the
terrain's boxes) the ``solref`` derived from our ground for the sphere's body
(:func:`~biped.dynamics.mujoco_engine.mujoco_contact_parameters`), the frictional rows'
``solreffriction``, ``solimp``, ``condim`` and the friction coefficient, so that a
person opening the file in ``python -m mujoco.viewer`` sees our ground's stiffness, damping and
friction. It adds what a file alone needs and the adapter does in Python: 5 mm spheres on the
body points (knees, trunk), paired with the ground as the foot spheres are, so that a robot
that falls lies on the floor instead of sinking through it, and a keyframe ``stand`` at a given
posture (the feet on the floor).

What the file cannot hold: the knee soft stops (our spring-damper law; the adapter applies it as
generalized forces) and a controller. Unpowered, the robot folds up and comes to rest on its
spheres; ``tests/dynamics/test_mujoco_export.py`` loads the file with
``mujoco.MjModel.from_xml_path``, lets it fall from ``stand`` and checks that the floor then
carries its weight.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

from biped.dynamics.contact import GroundContact
from biped.dynamics.mujoco_engine import (
    FRICTION_IMPRATIO,
    MujocoSimulator,
    set_pair_parameters,
)
from biped.dynamics.mujoco_terrain import with_contact_pairs
from biped.dynamics.simulator import DEFAULT_DT_S
from biped.dynamics.terrain import Terrain
from biped.robots.export import MJCF_CONTACT_SPHERE_RADIUS_M
from biped.robots.robot import Robot

#: The pair attributes copied from the compiled model onto the ``<pair>`` elements (MJCF's
#: ``condim`` is the compiled ``pair_dim``).
_PAIR_ATTRIBUTES = ("friction", "solimp", "solref", "solreffriction", "margin", "gap")


def mjcf_with_ground(
    robot: Robot,
    q_stand: np.ndarray,
    terrain: Terrain | None = None,
    contact: GroundContact | None = None,
    dt_s: float = DEFAULT_DT_S,
) -> str:
    """The robot, our ground as MuJoCo contact, body spheres and the keyframe ``stand``.

    Parameters
    ----------
    robot : Robot
        What to export.
    q_stand : numpy.ndarray
        Shape (nq,), Pinocchio's configuration of the keyframe ``stand`` (zero velocity).
    terrain : Terrain, optional
        The ground: flat at z = 0 by default (a plane), boxes otherwise.
    contact : GroundContact, optional
        Our ground parameters, converted as :class:`MujocoSimulator` converts them.
    dt_s : float
        The time step (s).

    Returns
    -------
    str
        An MJCF document that ``mujoco.MjModel.from_xml_string`` loads as is.
    """
    sim = MujocoSimulator(robot, terrain=terrain, contact=contact, dt_s=dt_s)
    mj, m = sim._mj, sim.mj_model
    doc = ET.fromstring(sim.mjcf)
    option = doc.find("option")
    option.set("cone", "elliptic")
    option.set("impratio", repr(FRICTION_IMPRATIO))
    floor = doc.find(".//geom[@name='floor']")
    if floor is not None:
        gid = mj.mj_name2id(m, mj.mjtObj.mjOBJ_GEOM, "floor")
        floor.set("pos", " ".join(repr(float(x)) for x in m.geom_pos[gid]))
    # Body spheres in contact pairs with the ground as the foot spheres are (each pair's
    # parameters derived for its sphere's own body), so that a fallen robot rests on the floor.
    first = robot.contact_points[0].name + "_sphere"
    sphere = doc.find(f".//geom[@name='{first}']")
    for point in robot.body_points:
        body = doc.find(f".//body/site[@name='{point.name}']/..")
        if body is None:
            raise ValueError(f"body point {point.name!r} has no site")
        ball = ET.SubElement(body, "geom", dict(sphere.attrib))
        ball.set("name", f"{point.name}_sphere")
        ball.set("pos", " ".join(repr(float(x)) for x in point.local_position_m))
        ball.set("size", repr(MJCF_CONTACT_SPHERE_RADIUS_M))
    names = [f"{point.name}_sphere" for point in robot.body_points]
    doc = ET.fromstring(with_contact_pairs(ET.tostring(doc, encoding="unicode"), names))
    compiled = mj.MjModel.from_xml_string(ET.tostring(doc, encoding="unicode"))
    set_pair_parameters(compiled, sim.contact, dt_s)
    # The compiler orders the pairs its own way: match them by their geoms' names.
    geom_name = lambda g: mj.mj_id2name(compiled, mj.mjtObj.mjOBJ_GEOM, int(g))  # noqa: E731
    index = {
        frozenset((geom_name(g1), geom_name(g2))): p
        for p, (g1, g2) in enumerate(zip(compiled.pair_geom1, compiled.pair_geom2, strict=True))
    }
    for pair in doc.iter("pair"):
        p = index[frozenset((pair.get("geom1"), pair.get("geom2")))]
        for name in _PAIR_ATTRIBUTES:
            value = np.atleast_1d(getattr(compiled, f"pair_{name}")[p])
            pair.set(name, " ".join(repr(v.item()) for v in value))
    qpos, _ = sim._map.to_mujoco(np.asarray(q_stand, dtype=float), np.zeros(robot.nv))
    keyframe = ET.SubElement(doc, "keyframe")
    ET.SubElement(keyframe, "key", name="stand", qpos=" ".join(repr(float(x)) for x in qpos))
    ET.indent(doc)
    return ET.tostring(doc, encoding="unicode") + "\n"
