"""A rigid block with contact points at its bottom corners: the simplest body for contact checks."""

from __future__ import annotations

import math
from dataclasses import dataclass

import pinocchio as pin

from biped.robots.build import _contact, _finish, _TreeBuilder
from biped.robots.robot import ContactPoint


@dataclass(frozen=True)
class BlockSpec:
    """A homogeneous box (planar: base x, z, pitch; else a free flyer).

    Contact points: the two bottom edges (planar) or the four bottom corners (3D), assigned to
    the "left" foot (points at +x and, in 3D, +y... are all one body; the split is nominal).
    """

    name: str = "block"
    mass_kg: float = 10.0
    length_m: float = 0.4
    width_m: float = 0.3
    height_m: float = 0.1
    planar: bool = True

    def __post_init__(self) -> None:
        for field in ("mass_kg", "length_m", "width_m", "height_m"):
            value = getattr(self, field)
            if not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
                raise ValueError(
                    f"BlockSpec.{field} must be a positive finite number, got {value!r}"
                )

    @property
    def neutral_base_height_m(self) -> float:
        """Height of the block's centre when it rests on z = 0 (m)."""
        return self.height_m / 2.0


def build_block(spec: BlockSpec):
    """Build a block :class:`~biped.robots.robot.Robot` (no actuators, no soft stops)."""
    b = _TreeBuilder()
    b.model.name = spec.name
    inertia = pin.Inertia.FromBox(spec.mass_kg, spec.length_m, spec.width_m, spec.height_m)
    if spec.planar:
        jx = b.joint(0, pin.JointModelPX(), pin.SE3.Identity(), "base_x")
        jz = b.joint(jx, pin.JointModelPZ(), pin.SE3.Identity(), "base_z")
        body = b.joint(jz, pin.JointModelRY(), pin.SE3.Identity(), "base_pitch", "body", inertia)
        corners = [(sx * spec.length_m / 2, 0.0) for sx in (1.0, -1.0)]
    else:
        body = b.joint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "root", "body", inertia)
        corners = [
            (sx * spec.length_m / 2, sy * spec.width_m / 2)
            for sx in (1.0, -1.0)
            for sy in (1.0, -1.0)
        ]
    contacts: list[ContactPoint] = []
    for i, (x, y) in enumerate(corners):
        foot = "left" if i < len(corners) // 2 else "right"
        contacts.append(_contact(b, f"corner_{i}", foot, body, (x, y, -spec.height_m / 2)))
    return _finish(b.model, spec, spec.planar, [], [], contacts, [])
