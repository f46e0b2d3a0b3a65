"""What a robot is: parameter specs, and the Pinocchio model with contacts and limits built from them."""

from biped.robots.build import GRAVITY_MPS2, build_robot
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
    "get_spec",
    "make_robot",
    "parse_params",
    "robot_names",
    "vary",
]
