"""How a robot moves: terrain, compliant ground contact (Numba), integration, the Simulator."""

from biped.dynamics.batch_simulator import BatchSensors, BatchSimulationDiverged, BatchSimulator
from biped.dynamics.contact import GroundContact
from biped.dynamics.engine import ENGINE_MEMBERS, PhysicsEngine
from biped.dynamics.simulator import (
    DEFAULT_CONTROL_PERIOD_S,
    DEFAULT_DT_S,
    Sensors,
    SimulationDiverged,
    Simulator,
)
from biped.dynamics.terrain import (
    Terrain,
    TerrainSpec,
    flat,
    parse_terrain_spec,
    random_slopes,
    slope,
    steps,
)

__all__ = [
    "BatchSensors",
    "BatchSimulationDiverged",
    "BatchSimulator",
    "DEFAULT_CONTROL_PERIOD_S",
    "DEFAULT_DT_S",
    "ENGINE_MEMBERS",
    "GroundContact",
    "PhysicsEngine",
    "Sensors",
    "SimulationDiverged",
    "Simulator",
    "Terrain",
    "TerrainSpec",
    "flat",
    "parse_terrain_spec",
    "random_slopes",
    "slope",
    "steps",
]
