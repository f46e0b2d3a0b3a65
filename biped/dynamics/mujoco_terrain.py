"""Our terrain as MuJoCo geometry: one box per segment of the piecewise-linear profile.

A :class:`~biped.dynamics.terrain.Terrain` is z = h(x) through knots joined by straight segments
and extended beyond its ends by the end segments' slopes. In MuJoCo each segment becomes a box
whose top face is the segment (the box's local x along it, local z its outward normal, so the box
is turned about the world's y axis by minus the slope), :data:`BOX_HALF_THICKNESS_M` deep and
:data:`BOX_HALF_WIDTH_M` to either side in y; the two end segments are extended by
:data:`END_EXTENSION_M`. Slopes, random slopes and stairs (whose risers are steep segments of
2 mm run) are all boxes; flat ground stays MuJoCo's plane.

Where the boxes meet, MuJoCo's ground is ours up to the contact spheres' radius: at a crest a
sphere rolls over the box's edge (ours switches normal at the knot), in a hollow it touches both
boxes within one radius of the knot. ``tests/dynamics/test_mujoco_terrain.py`` casts rays at
sampled x and checks the height and normal MuJoCo sees against :meth:`Terrain.height_m` and
:meth:`Terrain.normal`.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np

from biped.dynamics.terrain import Terrain

#: Half the depth of a segment's box below its top face (m): deeper than any foot goes.
BOX_HALF_THICKNESS_M = 0.25
#: Half the width of a box across the walking direction (m): wider than any gait's feet.
BOX_HALF_WIDTH_M = 2.0
#: How far the end segments run beyond the first and last knot (m).
END_EXTENSION_M = 100.0
#: The name of segment i's box is this prefix and i.
BOX_PREFIX = "terrain_"


def is_flat(terrain: Terrain) -> bool:
    """Whether the terrain is level everywhere (MuJoCo's plane at its height serves)."""
    return bool(np.ptp(terrain.z_m) == 0.0)


def terrain_boxes(terrain: Terrain) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """The boxes of ``terrain``, one per segment, in order of x.

    Returns
    -------
    list of (pos, quat, size)
        Each box's centre (3,) in the world (m), orientation (4,) as MuJoCo's (w, x, y, z),
        and half sizes (3,) (m).
    """
    x, z = terrain.x_m, terrain.z_m
    start_slope = (z[1] - z[0]) / (x[1] - x[0])
    end_slope = (z[-1] - z[-2]) / (x[-1] - x[-2])
    x = np.concatenate([[x[0] - END_EXTENSION_M], x, [x[-1] + END_EXTENSION_M]])
    z = np.concatenate(
        [[z[0] - END_EXTENSION_M * start_slope], z, [z[-1] + END_EXTENSION_M * end_slope]]
    )
    boxes = []
    for i in range(x.size - 1):
        dx, dz = x[i + 1] - x[i], z[i + 1] - z[i]
        length = math.hypot(dx, dz)
        tangent = np.array([dx, 0.0, dz]) / length
        normal = np.array([-dz, 0.0, dx]) / length
        middle = np.array([0.5 * (x[i] + x[i + 1]), 0.0, 0.5 * (z[i] + z[i + 1])])
        pos = middle - BOX_HALF_THICKNESS_M * normal
        # Local x along the tangent, local z along the normal: a turn about y by -atan2(dz, dx).
        half_angle = -0.5 * math.atan2(tangent[2], tangent[0])
        quat = np.array([math.cos(half_angle), 0.0, math.sin(half_angle), 0.0])
        size = np.array([0.5 * length, BOX_HALF_WIDTH_M, BOX_HALF_THICKNESS_M])
        boxes.append((pos, quat, size))
    return boxes


def add_terrain_geoms(mjcf: str, terrain: Terrain) -> str:
    """The MJCF document ``mjcf`` with the boxes of ``terrain`` (named :data:`BOX_PREFIX` i) in
    its worldbody, colliding (``contype`` = ``conaffinity`` = 1), in place of the floor plane
    (the geom named ``floor``) if it has one."""
    doc = ET.fromstring(mjcf)
    world = doc.find("worldbody")
    if world is None:
        raise ValueError("the MJCF document has no worldbody")
    for plane in world.findall("geom[@name='floor']"):
        world.remove(plane)
    for i, (pos, quat, size) in enumerate(terrain_boxes(terrain)):
        ET.SubElement(
            world,
            "geom",
            name=f"{BOX_PREFIX}{i}",
            type="box",
            pos=" ".join(repr(float(v)) for v in pos),
            quat=" ".join(repr(float(v)) for v in quat),
            size=" ".join(repr(float(v)) for v in size),
            contype="1",
            conaffinity="1",
            rgba="0.5 0.6 0.5 1",
        )
    return ET.tostring(doc, encoding="unicode")


def with_contact_pairs(mjcf: str, spheres: list[str]) -> str:
    """The MJCF document ``mjcf`` with one explicit contact ``<pair>`` of each named sphere with
    each ground geom (the plane ``floor`` or the boxes :data:`BOX_PREFIX` i), the spheres taken
    out of MuJoCo's automatic contacts (``contype`` = ``conaffinity`` = 0).

    Why pairs: only a pair has its own reference for the frictional rows (``solreffriction``),
    which the engine needs apart from the normal's (``biped.dynamics.mujoco_engine``); the pairs'
    parameters are set on the compiled model. Left out of the automatic contacts, the spheres
    touch the ground and nothing else, as our contact points do.
    """
    doc = ET.fromstring(mjcf)
    world = doc.find("worldbody")
    if world is None:
        raise ValueError("the MJCF document has no worldbody")
    grounds = [
        g.get("name") for g in world.findall("geom")
        if g.get("name") == "floor" or (g.get("name") or "").startswith(BOX_PREFIX)
    ]  # fmt: skip
    contact = doc.find("contact")
    if contact is None:
        contact = ET.SubElement(doc, "contact")
    for name in spheres:
        geom = doc.find(f".//geom[@name='{name}']")
        if geom is None:
            raise ValueError(f"the MJCF document has no geom {name!r}")
        geom.set("contype", "0")
        geom.set("conaffinity", "0")
        for ground in grounds:
            ET.SubElement(contact, "pair", geom1=name, geom2=ground, condim="3")
    return ET.tostring(doc, encoding="unicode")
