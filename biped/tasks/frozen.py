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

import numpy as np

from biped.control.placement import SwingParameters, TouchdownState
from biped.learning import QLearner
from biped.learning.greedy import nearest_best
from biped.tasks.actions import ActionSet
from biped.tasks.observation import STATE_NAMES, Observation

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


class FrozenPolicy:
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
    ) -> None:
        if learner.n_actions != actions.n_actions:
            raise ValueError(
                f"the learner has {learner.n_actions} actions, the action set {actions.n_actions}"
            )
        self.learner = learner
        self.actions = actions
        self.ground_slope = bool(ground_slope)
        if speed_command is None:
            speed_command = learner.approximator.dim == len(STATE_NAMES) + 1 + self.ground_slope
        self.speed_command = bool(speed_command)
        expected = len(STATE_NAMES) + self.speed_command + self.ground_slope
        if learner.approximator.dim != expected:
            raise ValueError(
                f"the learner's states have {learner.approximator.dim} components; with "
                f"speed_command={self.speed_command} and ground_slope={self.ground_slope} "
                f"they would have {expected}"
            )
        self.decisions = 0
        self._start: np.ndarray | None = None

    def start_trial(self, observation: Observation) -> None:
        """The state of the first decision of the next walk (the controller's is synthetic)."""
        self._start = observation.vector()

    def choose(self, state: TouchdownState) -> SwingParameters:
        """The greedy swing at this touchdown."""
        if self._start is not None:
            s, self._start = self._start, None
        else:
            s = Observation.from_touchdown(state, self.speed_command, self.ground_slope).vector()
        self.decisions += 1
        return self.actions.swing(frozen_action(self.learner.values(s)))
