"""A learned agent frozen: its greedy foot placement, with ties broken deterministically.

:class:`FrozenPolicy` is what is evaluated on held-out episodes (:mod:`biped.tasks.evaluate`)
and what ``biped walk --controller learned`` replays. It never learns and draws no random
numbers, so a frozen agent walks the same way every time it meets the same states.

The tie-break, stated: of the actions whose Q value is within :data:`TIE_TOLERANCE` of the
best, the one whose index is nearest the middle of the action set (index ``(n - 1) / 2``), the
lower index when two are equally near. Why: the actions a learner cannot tell apart are mostly
the ones it never tried at that state, which still hold the optimistic initial value 0. The
middle of the action set is the least extreme guess among them (the set spans the sensible
range of end positions or swing times); it does not depend on the order in which learning
happened to try actions; and unlike the lowest index, it does not always pick the foot furthest
behind. The tolerance is far above the round-off of sums of a few weights (about 1e-16) and far
below the smallest real difference one update makes (``alpha / n_tilings`` of a reward of -1,
about 0.06 with the defaults).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from biped.control.placement import SwingParameters, TouchdownState
from biped.learning import QLearner
from biped.learning.greedy import nearest_best
from biped.tasks.actions import ActionSet
from biped.tasks.learned import AgentPlacement
from biped.tasks.observation import STATE_NAMES

#: Actions whose Q value is within this of the best count as tied.
TIE_TOLERANCE = 1e-9


def frozen_action(values: np.ndarray) -> int:
    """The frozen greedy action of the action values ``values`` (see the module's tie-break)."""
    q = np.asarray(values, dtype=np.float64)
    if q.ndim != 1 or q.size == 0:
        raise ValueError(f"values must be a non-empty 1-D array, got shape {q.shape}")
    if not np.all(np.isfinite(q)):
        raise ValueError("values must be finite")
    return int(nearest_best(q, TIE_TOLERANCE, (q.size - 1) / 2.0))


class FrozenPolicy(AgentPlacement):
    """Place each swing by ``learner``'s greedy action, ties broken by :func:`frozen_action`.

    Parameters
    ----------
    learner : QLearner
        The agent; it is read, never updated.
    actions : ActionSet
        What each action index means.
    speed_command : bool, optional
        The state holds the commanded speed as a fourth component; by default, when the
        learner's states have one component more than the seed's three and the ground slope
        is not it (an agent that learned with speed commands).
    ground_slope : bool
        The state holds the slope under the landed ankle as its last component (an agent of
        the terrain knowledge "local-slope"; the controller must be given the ground).
    next_riser : bool
        The state ends with the next riser's rise and distance (an agent of the terrain
        knowledge "next-riser"; the controller must be given ``known_riser``).
    observe, swing_of : callable, optional
        As in :class:`~biped.tasks.learned.LearnedPlacement`: the state of a touchdown and the
        swing of an action (a 3D robot's frontal or joint agent); with ``observe`` the state's
        size is the learner's.

    Attributes
    ----------
    decisions : int
        Actions chosen since construction.
    """

    def __init__(
        self,
        learner: QLearner,
        actions: ActionSet,
        speed_command: bool | None = None,
        ground_slope: bool = False,
        observe: Callable[[TouchdownState], np.ndarray] | None = None,
        swing_of: Callable[[int, TouchdownState], SwingParameters] | None = None,
        next_riser: bool = False,
    ) -> None:
        super().__init__(learner, actions, ground_slope, next_riser, observe, swing_of)
        if observe is not None:
            self.speed_command = False
            return
        if speed_command is None:
            ground = self.ground_slope + 2 * self.next_riser
            speed_command = learner.approximator.dim == len(STATE_NAMES) + 1 + ground
        self.speed_command = bool(speed_command)
        expected = len(STATE_NAMES) + self.speed_command + self.ground_slope + 2 * self.next_riser
        if learner.approximator.dim != expected:
            raise ValueError(
                f"the learner's states have {learner.approximator.dim} components; with "
                f"speed_command={self.speed_command}, ground_slope={self.ground_slope} and "
                f"next_riser={self.next_riser} "
                f"they would have {expected}"
            )

    def reset(self) -> None:
        """A new walk: a residual action set's base forgets its summed speed error (nothing
        else of a frozen policy changes)."""
        if self._base is not None:
            self._base.reset()

    def choose(self, state: TouchdownState) -> SwingParameters:
        """The greedy swing at this touchdown."""
        if self._start is not None:
            s, self._start = self._start, None
        else:
            s = self.touchdown_state(state)
        self.decisions += 1
        return self.action_swing(frozen_action(self.learner.values(s)), state)
