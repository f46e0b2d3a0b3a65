"""What a controller does each tick: virtual components, the VMC transform, the gait state
machine, swing trajectories, stance-ankle control, Turkey Walking and the foot-placement
baselines. Stands on :mod:`biped.robots` only: controllers read sensor values, they never reach
into a simulator.
"""

from biped.control.ankle import AnkleControl
from biped.control.components import LinearDamper, LinearSpringDamper, RotationalSpringDamper
from biped.control.gait import GaitParameters, LegState, next_leg_state
from biped.control.placement import (
    CapturePointPlacement,
    FixedPlacement,
    FootPlacementPolicy,
    RaibertPlacement,
    SwingParameters,
    TouchdownState,
)
from biped.control.presets import CONTROLLER_NAMES, make_controller, placement_policy
from biped.control.standing import StandingVMC
from biped.control.swing import SwingGains
from biped.control.turkey import WRENCH_PART_NAMES, TurkeyParameters, TurkeyWalking
from biped.control.vmc import FrameVMC

__all__ = [
    "CONTROLLER_NAMES",
    "WRENCH_PART_NAMES",
    "AnkleControl",
    "CapturePointPlacement",
    "FixedPlacement",
    "FootPlacementPolicy",
    "FrameVMC",
    "GaitParameters",
    "LegState",
    "LinearDamper",
    "LinearSpringDamper",
    "RaibertPlacement",
    "RotationalSpringDamper",
    "StandingVMC",
    "SwingGains",
    "SwingParameters",
    "TouchdownState",
    "TurkeyParameters",
    "TurkeyWalking",
    "make_controller",
    "next_leg_state",
    "placement_policy",
]
