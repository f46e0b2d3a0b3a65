"""What a trial walks in besides its start: the ground, the pushes, the speed command.

Each trial of a learning run (and each episode of an evaluation) draws its conditions from one
generator, in a fixed order: the start (:mod:`biped.tasks.starts`), then the terrain (only random
slopes draw: a new ground every trial), then the pushes, then the speed command. A condition
that a config leaves at its default draws nothing, so a default run's generator, and every
number of it, are what they were before these conditions existed.
"""

from __future__ import annotations

from dataclasses import dataclass

from biped.dynamics.terrain import Terrain
from biped.tasks.starts import Start


@dataclass(frozen=True)
class TrialConditions:
    """One trial's start and surroundings.

    Attributes
    ----------
    start : Start
        Posture and speed.
    terrain : Terrain
        The ground it walks on.
    """

    start: Start
    terrain: Terrain
