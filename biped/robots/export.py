"""Export a robot's Pinocchio model as URDF or MJCF, so that other tools load exactly our robot.

Both writers walk the Pinocchio model (``model.joints``, ``model.parents``,
``model.jointPlacements``, ``model.inertias``, ``model.frames``); nothing is written by hand per
robot. Numbers are written in Python's shortest round-trip form, so a round trip is exact up to
the parsers' own arithmetic.

URDF
    One link per Pinocchio joint, named after the joint's body frame (``body``, ``left_thigh``),
    or ``{joint}_link`` for a joint without one. The link frame is the joint frame and each
    ``<inertial>`` holds the full rotational inertia about the centre of mass in that frame.
    Links that carry no mass (the planar base's ``base_x`` and ``base_z``, M2's hip yaw links)
    have no ``<inertial>``. A planar robot is rooted at a massless link ``world`` and keeps its
    base joints (prismatic x, prismatic z, revolute y); a free-flyer robot omits its root joint,
    so load it with ``pin.JointModelFreeFlyer()`` as root joint (:func:`model_from_urdf` does).
    Every operational frame (contact points, soles) becomes a massless link of the same name on a
    fixed joint ``{frame}_joint``; Pinocchio reads it back as a ``BODY`` frame at the same place.
    Revolute and prismatic joints carry ``<limit>`` with the model's effort, velocity and position
    limits; the last two are the largest double, Pinocchio's "no limit" (the knee stops are
    soft and live in the simulator). URDF wants a ``<limit>`` on these joints, and a
    ``continuous`` joint would load as a two-coordinate (cos, sin) joint, so a revolute
    joint it is.

MJCF
    One ``<body>`` per Pinocchio joint, with its ``<inertial>``. MuJoCo refuses moving bodies
    without mass, so a massless joint's body is merged into its single child body: the merged
    body holds both joints, in chain order, each with its axis and anchor expressed in the child's
    frame at q = 0. MuJoCo applies a body's joints in sequence, each in the frame moved by the
    previous ones, which is exactly the chain, so the dynamics are unchanged. The planar base
    becomes three joints (slide x, slide z, hinge y) on the trunk body; a free-flyer root becomes
    a ``<freejoint>``. Each of ``robot.actuated_joints`` gets a ``<motor>``, in that order,
    with ``ctrlrange`` = its torque limit. The option block sets ``timestep``,
    ``integrator="Euler"`` and the model's gravity. No joint damping, armature, friction loss or
    limits, and the stick-figure geoms are ``contype="0" conaffinity="0"`` and weightless
    (``inertiafromgeom="false"``): MuJoCo adds nothing to the rigid-body dynamics. Operational
    frames become ``<site>`` elements of the same name. ``floor=True`` adds a plane and small
    colliding spheres at the contact points, for running MuJoCo's own contact model.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from biped.robots.robot import Robot

#: Name of the massless URDF root link of a robot without a free-flyer base.
URDF_WORLD_LINK = "world"
#: Radius of the MJCF stick-figure capsules (m); they are for drawing only.
MJCF_STICK_RADIUS_M = 0.015
#: Size of the MJCF sites at the operational frames (m).
MJCF_SITE_SIZE_M = 0.01
#: Radius of the colliding spheres at the contact points when ``to_mjcf(..., floor=True)`` (m).
MJCF_CONTACT_SPHERE_RADIUS_M = 0.005

_AXES = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


@dataclass(frozen=True)
class _Joint:
    """One Pinocchio joint as the writers see it."""

    index: int
    name: str
    kind: str  # "revolute", "prismatic" or "free"
    axis: np.ndarray  # unit axis in the joint frame; unused for "free"
    link: str
    children: list[int] = field(default_factory=list)


def _fmt(x: float) -> str:
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"cannot export the non-finite number {x!r}")
    return repr(x + 0.0)  # + 0.0 turns -0.0 into 0.0


def _vec(values) -> str:
    return " ".join(_fmt(x) for x in np.asarray(values, dtype=float).ravel())


def _joint_kind(jmodel) -> tuple[str, np.ndarray]:
    """Kind and axis of a Pinocchio joint model; ``ValueError`` for joints we cannot export."""
    short = jmodel.shortname()
    if short == "JointModelFreeFlyer":
        return "free", np.zeros(3)
    for prefix, kind in (("JointModelR", "revolute"), ("JointModelP", "prismatic")):
        if short in (prefix + "X", prefix + "Y", prefix + "Z"):
            return kind, np.array(_AXES[short[-1]])
    if short in ("JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned"):
        axis = np.asarray(jmodel.axis, dtype=float)
        kind = "revolute" if "Revolute" in short else "prismatic"
        return kind, axis / np.linalg.norm(axis)
    raise ValueError(f"cannot export joint model {short}: only R/P (x, y, z, unaligned), FreeFlyer")


def _is_identity(placement: pin.SE3, tol: float = 1e-15) -> bool:
    return bool(
        np.allclose(placement.rotation, np.eye(3), rtol=0.0, atol=tol)
        and np.allclose(placement.translation, 0.0, rtol=0.0, atol=tol)
    )


def _joints(model: pin.Model) -> list[_Joint]:
    """Joints 1..njoints-1 with their link names and children, indexed by joint id - 1."""
    links: dict[int, str] = {}
    for frame in model.frames:
        if (
            frame.type == pin.FrameType.BODY
            and frame.parentJoint not in links
            and _is_identity(frame.placement)
        ):
            links[frame.parentJoint] = frame.name
    joints = []
    for j in range(1, model.njoints):
        kind, axis = _joint_kind(model.joints[j])
        joints.append(_Joint(j, model.names[j], kind, axis, links.get(j, f"{model.names[j]}_link")))
    for j in range(1, model.njoints):
        parent = model.parents[j]
        if parent > 0:
            joints[parent - 1].children.append(j)
    return joints


def _free_root(model: pin.Model, joints: list[_Joint]) -> bool:
    """Whether the model has a free-flyer base (joint 1, the only child of the world)."""
    free = [j for j in joints if j.kind == "free"]
    if not free:
        return False
    root = free[0]
    roots = [j for j in joints if model.parents[j.index] == 0]
    if len(free) > 1 or root.index != 1 or len(roots) != 1:
        raise ValueError("a free-flyer model must have one free flyer, joint 1, as its only root")
    if not _is_identity(model.jointPlacements[1]):
        raise ValueError("the free-flyer joint must sit at the world origin (identity placement)")
    return True


def _op_frames(model: pin.Model) -> list[pin.Frame]:
    return [f for f in model.frames if f.type == pin.FrameType.OP_FRAME]


def _massless(inertia: pin.Inertia) -> bool:
    return inertia.mass <= 0.0 and not np.any(inertia.inertia)


# --------------------------------------------------------------------------------------- URDF


def _urdf_origin(parent: ET.Element, placement: pin.SE3) -> None:
    rpy = pin.rpy.matrixToRpy(placement.rotation)
    ET.SubElement(parent, "origin", xyz=_vec(placement.translation), rpy=_vec(rpy))


def _urdf_link(robot_el: ET.Element, name: str, inertia: pin.Inertia | None) -> None:
    link = ET.SubElement(robot_el, "link", name=name)
    if inertia is None or _massless(inertia):
        return
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "origin", xyz=_vec(inertia.lever), rpy="0 0 0")
    ET.SubElement(inertial, "mass", value=_fmt(inertia.mass))
    I = inertia.inertia  # noqa: E741 (the textbook symbol)
    ET.SubElement(
        inertial,
        "inertia",
        ixx=_fmt(I[0, 0]),
        ixy=_fmt(I[0, 1]),
        ixz=_fmt(I[0, 2]),
        iyy=_fmt(I[1, 1]),
        iyz=_fmt(I[1, 2]),
        izz=_fmt(I[2, 2]),
    )


def to_urdf(robot: Robot) -> str:
    """The robot as a URDF document (see the module docstring for the mapping).

    Parameters
    ----------
    robot : Robot
        The robot to export.

    Returns
    -------
    str
        URDF XML. Load it with :func:`model_from_urdf`.
    """
    model = robot.model
    joints = _joints(model)
    free = _free_root(model, joints)
    if not free and not _massless(model.inertias[0]):
        raise ValueError("the world (joint 0) must carry no mass")
    doc = ET.Element("robot", name=robot.name)
    link_of = {0: URDF_WORLD_LINK} | {j.index: j.link for j in joints}
    if free:
        _urdf_link(doc, joints[0].link, model.inertias[1])
    else:
        _urdf_link(doc, URDF_WORLD_LINK, None)
    for j in joints:
        if j.kind == "free":
            continue
        _urdf_link(doc, j.link, model.inertias[j.index])
        el = ET.SubElement(doc, "joint", name=j.name, type=j.kind)
        _urdf_origin(el, model.jointPlacements[j.index])
        ET.SubElement(el, "parent", link=link_of[model.parents[j.index]])
        ET.SubElement(el, "child", link=j.link)
        ET.SubElement(el, "axis", xyz=_vec(j.axis))
        iq, iv = model.joints[j.index].idx_q, model.joints[j.index].idx_v
        ET.SubElement(
            el,
            "limit",
            effort=_fmt(model.effortLimit[iv]),
            velocity=_fmt(model.velocityLimit[iv]),
            lower=_fmt(model.lowerPositionLimit[iq]),
            upper=_fmt(model.upperPositionLimit[iq]),
        )
    for frame in _op_frames(model):
        if free and frame.parentJoint == 0:
            raise ValueError(f"frame {frame.name!r} on the world cannot go into a floating URDF")
        _urdf_link(doc, frame.name, None)
        el = ET.SubElement(doc, "joint", name=f"{frame.name}_joint", type="fixed")
        _urdf_origin(el, frame.placement)
        ET.SubElement(el, "parent", link=link_of[frame.parentJoint])
        ET.SubElement(el, "child", link=frame.name)
    ET.indent(doc)
    return '<?xml version="1.0"?>\n' + ET.tostring(doc, encoding="unicode") + "\n"


def model_from_urdf(urdf: str, floating: bool, root_joint_name: str = "root") -> pin.Model:
    """Load a URDF document (text) into Pinocchio, with a free-flyer root if ``floating``.

    Parameters
    ----------
    urdf : str
        URDF XML, e.g. from :func:`to_urdf`.
    floating : bool
        Add a ``pin.JointModelFreeFlyer`` root joint (use ``robot.planar is False``).
    root_joint_name : str
        Name of that root joint (ours is ``"root"``).
    """
    if floating:
        return pin.buildModelFromXML(urdf, pin.JointModelFreeFlyer(), root_joint_name)
    return pin.buildModelFromXML(urdf)


# --------------------------------------------------------------------------------------- MJCF


def _quat_wxyz(rotation: np.ndarray) -> np.ndarray:
    q = pin.Quaternion(rotation)
    return np.array([q.w, q.x, q.y, q.z])


def _mjcf_inertial(body: ET.Element, inertia: pin.Inertia) -> None:
    I = inertia.inertia  # noqa: E741 (the textbook symbol)
    attrs = {"pos": _vec(inertia.lever), "mass": _fmt(inertia.mass)}
    if np.any(I - np.diag(np.diag(I))):
        attrs["fullinertia"] = _vec([I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]])
    else:
        attrs["diaginertia"] = _vec(np.diag(I))
    ET.SubElement(body, "inertial", attrs)


def _mjcf_stick(body: ET.Element, name: str, end: np.ndarray) -> None:
    if np.linalg.norm(end) > 1e-9:
        ET.SubElement(
            body,
            "geom",
            name=name,
            type="capsule",
            fromto=_vec(np.concatenate([np.zeros(3), end])),
            size=_fmt(MJCF_STICK_RADIUS_M),
        )


class _MjcfWriter:
    """Writes the MJCF body tree, merging massless bodies into their only child."""

    def __init__(self, model: pin.Model, joints: list[_Joint]) -> None:
        self.model = model
        self.joints = joints
        self.frames_of: dict[int, list[pin.Frame]] = {}
        for frame in _op_frames(model):
            self.frames_of.setdefault(frame.parentJoint, []).append(frame)

    def body(self, parent_el: ET.Element, j: int, chain: tuple[int, ...] = ()) -> None:
        """Write joint ``j``'s body under ``parent_el``; ``chain`` are massless joints above it."""
        model, joint = self.model, self.joints[j - 1]
        if _massless(model.inertias[j]):
            if len(joint.children) != 1 or j in self.frames_of:
                raise ValueError(
                    f"joint {joint.name!r} carries no mass: MuJoCo needs it merged into a single "
                    "child body, but it has "
                    f"{len(joint.children)} children and {len(self.frames_of.get(j, []))} frames"
                )
            self.body(parent_el, joint.children[0], (*chain, j))
            return
        chain = (*chain, j)
        # Pose of the merged body (the frame of j) in its parent's frame at q = 0.
        pose = pin.SE3.Identity()
        for k in chain:
            pose = pose * model.jointPlacements[k]
        el = ET.SubElement(
            parent_el,
            "body",
            name=joint.link,
            pos=_vec(pose.translation),
            quat=_vec(_quat_wxyz(pose.rotation)),
        )
        _mjcf_inertial(el, model.inertias[j])
        for i, k in enumerate(chain):
            self._joint(el, k, chain[i + 1 :])
        self._geoms_and_sites(el, j)
        for child in joint.children:
            self.body(el, child)

    def _joint(self, body_el: ET.Element, k: int, below: tuple[int, ...]) -> None:
        """Joint ``k`` of a merged body; ``below`` are the chain joints between it and the body."""
        joint = self.joints[k - 1]
        if joint.kind == "free":
            if below or self.model.parents[k] != 0:
                raise ValueError(f"free flyer {joint.name!r} must be the only joint of a root body")
            ET.SubElement(body_el, "freejoint", name=joint.name)
            return
        # Frame of joint k relative to the body frame at q = 0: the inverse of the placements below.
        offset = pin.SE3.Identity()
        for m in below:
            offset = offset * self.model.jointPlacements[m]
        in_body = offset.inverse()
        ET.SubElement(
            body_el,
            "joint",
            name=joint.name,
            type="hinge" if joint.kind == "revolute" else "slide",
            pos=_vec(in_body.translation),
            axis=_vec(in_body.rotation @ joint.axis),
        )

    def _geoms_and_sites(self, body_el: ET.Element, j: int) -> None:
        model, joint = self.model, self.joints[j - 1]
        _mjcf_stick(body_el, f"{joint.link}_com", model.inertias[j].lever)
        for child in joint.children:
            end = model.jointPlacements[child].translation
            _mjcf_stick(body_el, f"{joint.link}_to_{self.joints[child - 1].link}", end)
        for frame in self.frames_of.get(j, []):
            ET.SubElement(
                body_el,
                "site",
                name=frame.name,
                pos=_vec(frame.placement.translation),
                quat=_vec(_quat_wxyz(frame.placement.rotation)),
                size=_fmt(MJCF_SITE_SIZE_M),
            )


def _mjcf_floor(world: ET.Element, robot: Robot) -> None:
    """A colliding floor plane, and colliding spheres at the contact points' sites."""
    ET.SubElement(
        world, "geom", name="floor", type="plane", size="0 0 1", contype="1", conaffinity="1"
    )
    for contact in robot.contact_points:
        body = world.find(f".//body/site[@name='{contact.name}']/..")
        if body is None:
            raise ValueError(f"contact point {contact.name!r} has no site")
        ET.SubElement(
            body,
            "geom",
            name=f"{contact.name}_sphere",
            type="sphere",
            pos=_vec(contact.local_position_m + [0.0, 0.0, MJCF_CONTACT_SPHERE_RADIUS_M]),
            size=_fmt(MJCF_CONTACT_SPHERE_RADIUS_M),
            contype="1",
            conaffinity="1",
        )


def to_mjcf(robot: Robot, dt_s: float = 0.0005, floor: bool = False) -> str:
    """The robot as an MJCF (MuJoCo) document (see the module docstring for the mapping).

    Parameters
    ----------
    robot : Robot
        The robot to export.
    dt_s : float
        MuJoCo time step (s), written to ``<option timestep>``.
    floor : bool
        Add a plane at z = 0 and, on each of ``robot.contact_points``, a sphere of radius
        :data:`MJCF_CONTACT_SPHERE_RADIUS_M` that collides with it, its lowest point on the
        contact point when the foot is flat (its centre one radius above, along the foot's z), so
        that MuJoCo's own contact model can be run (for speed comparisons; it is not our
        compliant ground law). Without it nothing collides.

    Returns
    -------
    str
        MJCF XML; ``mujoco.MjModel.from_xml_string`` loads it. Motor ``i`` drives
        ``robot.actuated_joints[i]`` with ``ctrlrange`` +-``robot.torque_limit_nm[i]``, so
        ``ctrl`` is a torque command in the robot's own order.
    """
    if not (math.isfinite(dt_s) and dt_s > 0.0):
        raise ValueError(f"dt_s must be a positive finite time step (s), got {dt_s!r}")
    model = robot.model
    joints = _joints(model)
    _free_root(model, joints)
    if model.frames and any(f.parentJoint == 0 for f in _op_frames(model)):
        raise ValueError("operational frames on the world are not exported to MJCF")
    doc = ET.Element("mujoco", model=robot.name)
    ET.SubElement(doc, "compiler", angle="radian", inertiafromgeom="false", autolimits="true")
    ET.SubElement(
        doc,
        "option",
        timestep=_fmt(dt_s),
        integrator="Euler",
        gravity=_vec(model.gravity.linear),
    )
    default = ET.SubElement(doc, "default")
    ET.SubElement(
        default,
        "joint",
        damping="0",
        armature="0",
        frictionloss="0",
        stiffness="0",
        limited="false",
    )
    ET.SubElement(default, "geom", contype="0", conaffinity="0", density="0", rgba="0.6 0.6 0.7 1")
    ET.SubElement(default, "site", rgba="0.9 0.2 0.2 1")
    world = ET.SubElement(doc, "worldbody")
    writer = _MjcfWriter(model, joints)
    for j in joints:
        if model.parents[j.index] == 0:
            writer.body(world, j.index)
    if floor:
        _mjcf_floor(world, robot)
    actuators = ET.SubElement(doc, "actuator")
    for name, limit in zip(robot.actuated_joints, robot.torque_limit_nm, strict=True):
        ET.SubElement(
            actuators,
            "motor",
            name=name,
            joint=name,
            gear="1",
            ctrlrange=_vec([-limit, limit]),
            ctrllimited="true",
        )
    ET.indent(doc)
    return ET.tostring(doc, encoding="unicode") + "\n"


# ------------------------------------------------------------------------------------- files


def write_urdf(robot: Robot, path: str | Path) -> Path:
    """Write :func:`to_urdf` of ``robot`` to ``path``; return the path."""
    path = Path(path)
    path.write_text(to_urdf(robot), encoding="utf-8")
    return path


def write_mjcf(robot: Robot, path: str | Path, dt_s: float = 0.0005, floor: bool = False) -> Path:
    """Write :func:`to_mjcf` of ``robot`` to ``path``; return the path."""
    path = Path(path)
    path.write_text(to_mjcf(robot, dt_s, floor), encoding="utf-8")
    return path


def export(robot: Robot, fmt: str, path: str | Path, dt_s: float = 0.0005) -> Path:
    """Write ``robot`` as ``fmt`` (``"urdf"`` or ``"mjcf"``) to ``path``; return the path."""
    if fmt == "urdf":
        return write_urdf(robot, path)
    if fmt == "mjcf":
        return write_mjcf(robot, path, dt_s)
    raise ValueError(f"fmt must be 'urdf' or 'mjcf', got {fmt!r}")
