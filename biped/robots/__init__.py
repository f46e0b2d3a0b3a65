"""What a robot is: specs, the Pinocchio model built from them, and its URDF and MJCF export."""

from biped.robots.build import GRAVITY_MPS2, build_robot
from biped.robots.export import export, model_from_urdf, to_mjcf, to_urdf, write_mjcf, write_urdf
from biped.robots.registry import get_spec, make_robot, parse_params, robot_names
from biped.robots.robot import ContactPoint, Robot, SoftStop
from biped.robots.specs import M2Spec, RobotSpec, SpringFlamingoSpec, vary

__all__ = [
    "GRAVITY_MPS2",
    "ContactPoint",
    "M2Spec",
    "Robot",
    "RobotSpec",
    "SoftStop",
    "SpringFlamingoSpec",
    "build_robot",
    "export",
    "get_spec",
    "make_robot",
    "model_from_urdf",
    "parse_params",
    "robot_names",
    "to_mjcf",
    "to_urdf",
    "vary",
    "write_mjcf",
    "write_urdf",
]
