"""A foot-placement policy that learns: Q-learning at every touchdown.

:class:`LearnedPlacement` plugs into Turkey Walking through the
:class:`~biped.control.placement.FootPlacementPolicy` interface. At each touchdown it sees the
:class:`~biped.tasks.observation.Observation`, updates Q for the step that led there (reward 0:
the walk went on), and picks the next swing from its :class:`~biped.tasks.actions.ActionSet`.
When the trial fails, :meth:`LearnedPlacement.fail` makes the terminal update with reward -1.

A trial that fails before its first touchdown teaches nothing: its first action is not blamed.
Until the first swing lands, the walk is the start's (posture and speed), not the learner's:
measured on Spring Flamingo, a start 0.2 m ahead of the hip at 0.2 m/s rolls back out of the
speed window before touchdown whatever end position the swing aims at. Blaming the first action
there would lower the value of an action for a failure it could not prevent, at a state (the
start's) that the walk never passes through again. The trial still counts (the robot spent it),
and its record shows it: no steps. Redrawing the start instead would hide such trials, and a
fixed start cannot be redrawn.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from biped.control.placement import SwingParameters, TouchdownState
from biped.learning import QLearner
from biped.tasks.actions import ActionSet
from biped.tasks.observation import Observation, reward


class AgentPlacement:
    """What a learning agent (:class:`LearnedPlacement`) and the same agent frozen
    (:class:`~biped.tasks.frozen.FrozenPolicy`) do alike: the state they see at a touchdown and
    the swing an action means, one code for both, so that a frozen agent is evaluated on the
    states and swings it learned with. ``learner`` and ``actions`` must have as many actions;
    the other arguments are those of :class:`LearnedPlacement`. A subclass sets
    ``speed_command`` (whether the state holds the commanded speed)."""

    speed_command: bool

    def __init__(
        self,
        learner: QLearner,
        actions: ActionSet,
        ground_slope: bool,
        next_riser: bool,
        observe: Callable[[TouchdownState], np.ndarray] | None,
        swing_of: Callable[[int, TouchdownState], SwingParameters] | None,
    ) -> None:
        if learner.n_actions != actions.n_actions:
            raise ValueError(
                f"the learner has {learner.n_actions} actions, the action set {actions.n_actions}"
            )
        self.learner = learner
        self.actions = actions
        self.ground_slope = bool(ground_slope)
        self.next_riser = bool(next_riser)
        self.observe = observe
        self.swing_of = swing_of
        self.decisions = 0
        # A residual action set's base, this policy's own (its summed speed error).
        new_base = getattr(actions, "new_base", None)
        self._base = new_base() if new_base is not None else None
        self._start: np.ndarray | None = None

    def start_trial(self, observation: Observation) -> None:
        """The state of the first decision of the next walk (the controller's is synthetic)."""
        self.start_state(observation.vector())

    def start_state(self, s: np.ndarray) -> None:
        """:meth:`start_trial` with the learner's state vector ``s`` itself."""
        self._start = np.asarray(s, dtype=np.float64)

    def touchdown_state(self, state: TouchdownState) -> np.ndarray:
        """The learner's state at the touchdown ``state``: ``observe``'s, or the
        :class:`Observation` with the components this agent's state holds."""
        if self.observe is not None:
            return self.observe(state)
        return Observation.from_touchdown(
            state, self.speed_command, self.ground_slope, self.next_riser
        ).vector()

    def action_swing(self, action: int, state: TouchdownState) -> SwingParameters:
        """The swing of ``action`` at the touchdown ``state`` (``swing_of``'s, or the action
        set's with this policy's residual base)."""
        if self.swing_of is not None:
            return self.swing_of(action, state)
        return self.actions.swing(action, state, self._base)


class LearnedPlacement(AgentPlacement):
    """Choose each swing with a Q-learner; learn from every step unless ``learning`` is off.

    Parameters
    ----------
    learner : QLearner
        Its approximator's state is the 3-vector of :class:`Observation`.
    actions : ActionSet
        What each action index means.
    rng : numpy.random.Generator
        Breaks ties among equally valued actions (and draws epsilon's random actions).
    learning : bool
        Update Q (True), or only act greedily (False, for replaying a learned agent).
    speed_command : bool
        The state holds the commanded speed as a fourth component (speed commands).
    speed_error_weight_per_mps : float, optional
        Learn from the ``"speed"`` reward with this weight of its speed-error term; None (the
        default) for the seed's 0 / -1 reward (:func:`~biped.tasks.observation.reward`).
    ground_slope : bool
        The state holds the ground slope (or the next step's grade) as a last component.
    next_riser : bool
        The state ends with the next riser's rise and distance (terrain knowledge
        "next-riser").
    visited : list, optional
        The state of every touchdown is appended to it (not the start's synthetic state).
    observe : callable, optional
        The learner's state of a touchdown, ``observe(state) -> numpy.ndarray``; by default the
        seed's :class:`Observation` (a 3D robot's frontal agent sees
        :func:`~biped.tasks.frontal.frontal_vector`).
    swing_of : callable, optional
        The swing of an action at a touchdown, ``swing_of(action, state)``; by default
        ``actions.swing(action)``. ``actions`` then needs only ``n_actions``.

    Attributes
    ----------
    decisions : int
        Actions chosen since construction.
    """

    def __init__(
        self,
        learner: QLearner,
        actions: ActionSet,
        rng: np.random.Generator,
        learning: bool = True,
        speed_command: bool = False,
        speed_error_weight_per_mps: float | None = None,
        ground_slope: bool = False,
        visited: list[np.ndarray] | None = None,
        observe: Callable[[TouchdownState], np.ndarray] | None = None,
        swing_of: Callable[[int, TouchdownState], SwingParameters] | None = None,
        next_riser: bool = False,
    ) -> None:
        super().__init__(learner, actions, ground_slope, next_riser, observe, swing_of)
        self.rng = rng
        self.learning = bool(learning)
        self.speed_command = bool(speed_command)
        self.speed_error_weight_per_mps = speed_error_weight_per_mps
        self.visited = visited
        self._previous: tuple[np.ndarray, int] | None = None
        self._landed = False

    def start_state(self, s: np.ndarray) -> None:
        """:meth:`start_trial` with the learner's state vector ``s`` itself; the learner's
        traces end with the last walk."""
        super().start_state(s)
        self._landed = False
        self.learner.end_episode()

    def reset(self) -> None:
        """A new walk: no step is waiting for its update (and a residual action set's base
        forgets its summed speed error)."""
        self._previous = None
        if self._base is not None:
            self._base.reset()

    def choose(self, state: TouchdownState) -> SwingParameters:
        """Learn from the step that ended here, then pick the next swing."""
        if self._start is not None:
            s, self._start = self._start, None
        else:
            s = self.touchdown_state(state)
            self._landed = True
            if self.visited is not None:
                self.visited.append(s)
        if self.learning and self._previous is not None:
            r, _ = self.step_reward(state)
            self.learner.update(self._previous[0], self._previous[1], r, s, False)
        epsilon = None if self.learning else 0.0
        action = self.learner.act(s, self.rng, epsilon)
        self._previous = (s, action)
        self.decisions += 1
        return self.action_swing(action, state)

    def step_reward(self, state: TouchdownState) -> tuple[float, dict[str, float]]:
        """The reward of the step that ended at the touchdown ``state``, and its terms."""
        weight = self.speed_error_weight_per_mps
        if weight is None:
            return reward(None)
        return reward(None, state.step_mean_speed_mps - state.desired_speed_mps, weight)

    def truncate(self) -> None:
        """The walk ended for a reason that is not this agent's to learn (another plane's
        failure): the step waiting for its update is dropped, as at the end of a walk that
        lasted ``success_walk_s``; nothing is updated."""
        self._previous = None
        self.learner.end_episode()

    def fail(self, kind: str) -> float:
        """The walk failed (``kind`` in FAILURE_KINDS): terminal update; return the reward.

        Before the first touchdown nothing is updated (see the module).
        """
        r, _ = reward(kind)
        if self.learning and self._previous is not None and self._landed:
            self.learner.update(self._previous[0], self._previous[1], r, None, True)
        self._previous = None
        self.learner.end_episode()
        return r
