"""Builders: a parameter spec becomes a :class:`~biped.robots.robot.Robot`.

Joint sign conventions (ROBOTS.md) follow from using Pinocchio's revolute-about-y joint for every
pitch joint: a positive rotation about +y turns +x towards -z, so a positive body pitch leans the
trunk forward, a positive hip angle swings a hanging leg backward and a positive knee angle bends
the knee the natural way (the shin swings back behind the thigh). ``tests/robots`` checks each.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from biped.robots.robot import ContactPoint, Robot, SoftStop
from biped.robots.specs import M2Spec, RobotSpec, SpringFlamingoSpec

GRAVITY_MPS2 = 9.81
SIDES = (("left", 1.0), ("right", -1.0))


def _translation(x: float, y: float, z: float) -> pin.SE3:
    return pin.SE3(np.eye(3), np.array([x, y, z], dtype=float))


def _inertia(mass_kg: float, com_m: tuple[float, float, float], moments_kgm2) -> pin.Inertia:
    return pin.Inertia(mass_kg, np.array(com_m, dtype=float), np.diag(np.asarray(moments_kgm2)))


class _TreeBuilder:
    """Adds joints, bodies and frames to a Pinocchio model, keeping the frame bookkeeping."""

    def __init__(self) -> None:
        self.model = pin.Model()
        self.model.name = ""
        self.model.gravity = pin.Motion(np.array([0.0, 0.0, -GRAVITY_MPS2, 0.0, 0.0, 0.0]))
        self._joint_frame = {0: 0}

    def joint(
        self,
        parent: int,
        joint_model,
        placement: pin.SE3,
        name: str,
        body: str | None = None,
        inertia: pin.Inertia | None = None,
    ) -> int:
        jid = self.model.addJoint(parent, joint_model, placement, name)
        fid = self.model.addJointFrame(jid, self._joint_frame[parent])
        self._joint_frame[jid] = fid
        if inertia is not None:
            self.model.appendBodyToJoint(jid, inertia, pin.SE3.Identity())
        if body is not None:
            self.model.addBodyFrame(body, jid, pin.SE3.Identity(), fid)
        return jid

    def frame(self, name: str, joint: int, position_m: tuple[float, float, float]) -> int:
        frame = pin.Frame(
            name, joint, self._joint_frame[joint], _translation(*position_m), pin.FrameType.OP_FRAME
        )
        return self.model.addFrame(frame)


def _contact(builder: _TreeBuilder, name: str, foot: str, joint: int, position_m) -> ContactPoint:
    fid = builder.frame(name, joint, position_m)
    return ContactPoint(name, foot, joint, fid, np.array(position_m, dtype=float))


def build_spring_flamingo(spec: SpringFlamingoSpec) -> Robot:
    """Build the planar Spring Flamingo (or any biped of its structure) from ``spec``."""
    b = _TreeBuilder()
    b.model.name = spec.name
    I3 = np.ones(3)
    base_x = b.joint(0, pin.JointModelPX(), pin.SE3.Identity(), "base_x")
    base_z = b.joint(base_x, pin.JointModelPZ(), pin.SE3.Identity(), "base_z")
    trunk = b.joint(
        base_z,
        pin.JointModelRY(),
        pin.SE3.Identity(),
        "base_pitch",
        body="body",
        inertia=_inertia(
            spec.body_mass_kg, (0, 0, spec.body_com_above_hip_m), spec.body_inertia_kgm2 * I3
        ),
    )
    contacts: list[ContactPoint] = []
    body_points: list[ContactPoint] = []
    actuated: list[str] = []
    limits: list[float] = []
    stops: list[SoftStop] = []
    for side, sign in SIDES:
        hip = b.joint(
            trunk,
            pin.JointModelRY(),
            _translation(0.0, sign * spec.leg_lateral_offset_m, 0.0),
            f"{side}_hip",
            body=f"{side}_thigh",
            inertia=_inertia(
                spec.thigh_mass_kg,
                (0, 0, -spec.thigh_com_below_hip_m),
                spec.thigh_inertia_kgm2 * I3,
            ),
        )
        knee = b.joint(
            hip,
            pin.JointModelRY(),
            _translation(0.0, 0.0, -spec.thigh_length_m),
            f"{side}_knee",
            body=f"{side}_shin",
            inertia=_inertia(
                spec.shin_mass_kg, (0, 0, -spec.shin_com_below_knee_m), spec.shin_inertia_kgm2 * I3
            ),
        )
        ankle = b.joint(
            knee,
            pin.JointModelRY(),
            _translation(0.0, 0.0, -spec.shin_length_m),
            f"{side}_ankle",
            body=f"{side}_foot",
            inertia=_inertia(
                spec.foot_mass_kg,
                (spec.foot_com_ahead_of_ankle_m, 0, -spec.foot_com_below_ankle_m),
                spec.foot_inertia_kgm2 * I3,
            ),
        )
        z = -spec.sole_below_ankle_m
        b.frame(f"{side}_sole", ankle, (0.0, 0.0, z))
        contacts.append(
            _contact(b, f"{side}_heel", side, ankle, (-spec.heel_behind_ankle_m, 0.0, z))
        )
        contacts.append(
            _contact(b, f"{side}_toe", side, ankle, (spec.toe_ahead_of_ankle_m, 0.0, z))
        )
        actuated += [f"{side}_hip", f"{side}_knee", f"{side}_ankle"]
        limits += [spec.hip_torque_limit_nm, spec.knee_torque_limit_nm, spec.ankle_torque_limit_nm]
        stop, kneecap = _knee(b, side, spec, thigh=hip)
        stops.append(stop)
        body_points.append(kneecap)
    body_points += _trunk_points(b, trunk, spec.body_com_above_hip_m)
    return _finish(b.model, spec, True, actuated, limits, contacts, stops, body_points)


def build_m2(spec: M2Spec) -> Robot:
    """Build the 3D M2 (or any biped of its structure) from ``spec``."""
    b = _TreeBuilder()
    b.model.name = spec.name
    root = b.joint(
        0,
        pin.JointModelFreeFlyer(),
        pin.SE3.Identity(),
        "root",
        body="body",
        inertia=_inertia(
            spec.body_mass_kg, (0, 0, spec.body_com_above_hip_m), spec.body_inertia_kgm2
        ),
    )
    contacts: list[ContactPoint] = []
    body_points: list[ContactPoint] = []
    actuated: list[str] = []
    limits: list[float] = []
    stops: list[SoftStop] = []
    for side, sign in SIDES:
        yaw = b.joint(
            root,
            pin.JointModelRZ(),
            _translation(0.0, sign * spec.hip_spacing_half_m, 0.0),
            f"{side}_hip_yaw",
            body=f"{side}_hip_yaw_link",
        )
        roll = b.joint(
            yaw,
            pin.JointModelRX(),
            pin.SE3.Identity(),
            f"{side}_hip_roll",
            body=f"{side}_gimbal",
            inertia=_inertia(spec.gimbal_mass_kg, (0, 0, 0), spec.gimbal_inertia_kgm2),
        )
        pitch = b.joint(
            roll,
            pin.JointModelRY(),
            _translation(0.0, 0.0, -spec.hip_pitch_below_roll_m),
            f"{side}_hip_pitch",
            body=f"{side}_thigh",
            inertia=_inertia(
                spec.thigh_mass_kg,
                (0, sign * spec.thigh_com_lateral_m, -spec.thigh_com_below_hip_m),
                spec.thigh_inertia_kgm2,
            ),
        )
        knee = b.joint(
            pitch,
            pin.JointModelRY(),
            _translation(0.0, 0.0, -spec.thigh_length_m),
            f"{side}_knee",
            body=f"{side}_shin",
            inertia=_inertia(
                spec.shin_mass_kg, (0, 0, -spec.shin_com_below_knee_m), spec.shin_inertia_kgm2
            ),
        )
        ankle_pitch = b.joint(
            knee,
            pin.JointModelRY(),
            _translation(0.0, 0.0, -spec.shin_length_m),
            f"{side}_ankle_pitch",
            body=f"{side}_ankle_link",
            inertia=_inertia(spec.ankle_link_mass_kg, (0, 0, 0), spec.ankle_link_inertia_kgm2),
        )
        ankle_roll = b.joint(
            ankle_pitch,
            pin.JointModelRX(),
            _translation(0.0, 0.0, -spec.ankle_roll_below_pitch_m),
            f"{side}_ankle_roll",
            body=f"{side}_foot",
            inertia=_inertia(
                spec.foot_mass_kg,
                (spec.foot_com_ahead_of_ankle_m, 0, -spec.foot_com_below_ankle_m),
                spec.foot_inertia_kgm2,
            ),
        )
        z = -spec.sole_below_ankle_m
        half_width = spec.foot_width_m / 2.0
        b.frame(f"{side}_sole", ankle_roll, (0.0, 0.0, z))
        for end, x in (("front", spec.toe_ahead_of_ankle_m), ("back", -spec.heel_behind_ankle_m)):
            for edge, y in (("left", half_width), ("right", -half_width)):
                contacts.append(_contact(b, f"{side}_{end}_{edge}", side, ankle_roll, (x, y, z)))
        joints = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
        actuated += [f"{side}_{j}" for j in joints]
        limits += [
            spec.hip_yaw_torque_limit_nm,
            spec.hip_roll_torque_limit_nm,
            spec.hip_pitch_torque_limit_nm,
            spec.knee_torque_limit_nm,
            spec.ankle_pitch_torque_limit_nm,
            spec.ankle_roll_torque_limit_nm,
        ]
        stop, kneecap = _knee(b, side, spec, thigh=pitch)
        stops.append(stop)
        body_points.append(kneecap)
    body_points += _trunk_points(b, root, spec.body_com_above_hip_m)
    return _finish(b.model, spec, False, actuated, limits, contacts, stops, body_points)


def _knee(b: _TreeBuilder, side: str, spec: RobotSpec, thigh: int) -> tuple[SoftStop, ContactPoint]:
    """The knee's soft stops at 0 and pi, and a kneecap point on the thigh's far end.

    ROBOTS.md gives the stop at 0 for Spring Flamingo, 0..pi for M2; the one at pi on Spring
    Flamingo is ours, so that a collapsed robot lies on the ground instead of folding its shin
    through its thigh. The kneecap sits on the thigh so that the shin link carries no frame.
    """
    stop = SoftStop(
        f"{side}_knee",
        0.0,
        np.pi,
        spec.knee_stop_stiffness_nm_per_rad,
        spec.knee_stop_damping_nms_per_rad,
    )
    kneecap = _contact(b, f"{side}_kneecap", "body", thigh, (0.0, 0.0, -spec.thigh_length_m))
    return stop, kneecap


def _trunk_points(b: _TreeBuilder, trunk: int, com_above_hip_m: float) -> list[ContactPoint]:
    """Points at the bottom (the hip axis) and the top of the trunk, for detecting falls."""
    return [
        _contact(b, "trunk_bottom", "body", trunk, (0.0, 0.0, 0.0)),
        _contact(b, "trunk_top", "body", trunk, (0.0, 0.0, 2.0 * com_above_hip_m)),
    ]


def _finish(
    model: pin.Model,
    spec: RobotSpec,
    planar: bool,
    actuated: list[str],
    limits: list[float],
    contacts: list[ContactPoint],
    stops: list[SoftStop],
    body_points: list[ContactPoint] = (),
) -> Robot:
    v_index = np.array([model.joints[model.getJointId(n)].idx_v for n in actuated], dtype=np.int64)
    effort = np.zeros(model.nv)
    effort[v_index] = limits
    model.effortLimit = effort
    return Robot(
        spec=spec,
        model=model,
        planar=planar,
        actuated_joints=tuple(actuated),
        actuated_v_index=v_index,
        torque_limit_nm=np.array(limits, dtype=float),
        contact_points=tuple(contacts),
        soft_stops=tuple(stops),
        body_points=tuple(body_points),
    )


def build_robot(spec: RobotSpec) -> Robot:
    """Build the robot that ``spec`` describes."""
    if isinstance(spec, SpringFlamingoSpec):
        return build_spring_flamingo(spec)
    if isinstance(spec, M2Spec):
        return build_m2(spec)
    raise TypeError(f"no builder for {type(spec).__name__}")
