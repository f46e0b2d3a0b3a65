"""Watkins' Q-learning over a discrete action set, with any :class:`Approximator`.

After taking action a in state s and seeing reward r and the next state s', the learner moves
Q(s, a) toward the target ``r + gamma * max_a' Q(s', a')`` (or ``r`` if s' is terminal) by a
fraction alpha of the temporal-difference (TD) error. Actions are chosen greedily, ties broken
at random, with an optional epsilon of uniformly random actions. When every reward is <= 0
(the walking task: 0 while walking, -1 on failure), the default initial value 0 is optimistic:
untried actions look best, and the learner explores without any epsilon.

With ``trace_decay`` (lambda) above 0 the learner is Watkins' Q(lambda): every pair visited since
the last exploratory action shares each TD error through replacing eligibility traces
(:mod:`biped.learning.traces`), so a failure is felt at once by the steps that led to it, not
one step further back per trial. Lambda = 0 is the one-step rule above, computed exactly as
before (no traces are kept). With ``max_value`` finite, the weights are clipped after every update
so that Q never exceeds it: an approximator that generalises (CMAC, Gaussians) otherwise lifts the
value of a neighbouring state above any return the rewards allow (see :meth:`QLearner.update`).

Randomness comes only from the ``numpy.random.Generator`` passed to :meth:`QLearner.act`; the
learner holds none, so a seed reproduces a run bit for bit.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from biped.learning.approximator import Approximator
from biped.learning.factory import approximator_from_state_dict
from biped.learning.greedy import best_and_ties, largest, nth_best
from biped.learning.io import load_npz, save_npz, with_prefix, without_prefix
from biped.learning.traces import ReplacingTraces

FILE_FORMAT = "biped.learning.QLearner/1"
"""The ``format`` entry of a saved learner; loading refuses any other."""


def _uniform_index(rng: np.random.Generator, n: int) -> int:
    """Return a uniform integer in [0, n) from one ``rng.random()``.

    Ten times cheaper than ``rng.integers(n)``; the bias, below 2**-53 * n, is immaterial.
    """
    return min(int(rng.random() * n), n - 1)


def _check_number(
    name: str, value: object, low: float = -math.inf, high: float = math.inf, *, open_low: bool
) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"QLearningConfig.{name} must be a number, got {value!r}")
    if not math.isfinite(value):
        raise ValueError(f"QLearningConfig.{name} must be finite, got {value!r}")
    inside = (low < value if open_low else low <= value) and value <= high
    if not inside:
        bracket = "(" if open_low else "["
        raise ValueError(
            f"QLearningConfig.{name} must be in {bracket}{low}, {high}], got {value!r}"
        )


@dataclass(frozen=True)
class QLearningConfig:
    """The hyperparameters of Q-learning, validated on construction (ValueError names the field).

    Attributes
    ----------
    alpha
        Step size in (0, 1]: the fraction of the TD error by which Q(s, a) moves at s. Usually
        0.05..0.5; the walking task, with deterministic-looking dynamics and few trials, does well
        near 0.1..0.3.
    gamma
        Discount factor in [0, 1]: how much the value of the next state counts. Usually
        0.9..0.99; with a reward of -1 on failure, 1 - gamma sets how many steps ahead a failure
        is felt (about 1 / (1 - gamma)). 1 is allowed for tasks that always terminate.
    epsilon
        Probability in [0, 1] of a uniformly random action instead of the greedy one. Usually
        0..0.1; 0 when the optimistic initial value does the exploring.
    initial_value
        Q(s, a) everywhere before learning, finite. 0 is optimistic when rewards are <= 0; it
        should be at least the best achievable return to be optimistic.
    trace_decay
        Lambda in [0, 1] of Watkins' Q(lambda): traces decay by gamma * lambda per step and are
        cut by an exploratory action. 0 (default) is one-step Q-learning.
    max_value
        An upper bound on every return, or +inf (default: none). When the rewards bound the
        returns (all rewards <= 0 means every return <= 0), the weights are clipped after each
        update so that Q stays at or below it. At least ``initial_value``.
    """

    alpha: float = 0.1
    gamma: float = 0.9
    epsilon: float = 0.0
    initial_value: float = 0.0
    trace_decay: float = 0.0
    max_value: float = math.inf

    def __post_init__(self) -> None:
        _check_number("alpha", self.alpha, 0.0, 1.0, open_low=True)
        _check_number("gamma", self.gamma, 0.0, 1.0, open_low=False)
        _check_number("epsilon", self.epsilon, 0.0, 1.0, open_low=False)
        _check_number("initial_value", self.initial_value, open_low=True)
        _check_number("trace_decay", self.trace_decay, 0.0, 1.0, open_low=False)
        if self.max_value != math.inf:
            _check_number("max_value", self.max_value, open_low=True)
        if not self.max_value >= self.initial_value:
            raise ValueError(
                f"QLearningConfig.max_value must be at least initial_value "
                f"{self.initial_value!r}, got {self.max_value!r}"
            )
        for field in dataclasses.fields(self):
            # Stored as floats, so a config compares and prints the same after a reload.
            object.__setattr__(self, field.name, float(getattr(self, field.name)))


class QLearner:
    """A Q-learning agent: an approximator of Q, a configuration, and the update rule.

    Parameters
    ----------
    approximator
        Holds Q(s, a); the learner updates it in place.
    config
        The hyperparameters; default :class:`QLearningConfig()`.
    reset
        Reset the approximator to ``config.initial_value`` (default). False keeps its weights,
        for example to continue from a trained approximator.
    """

    def __init__(
        self,
        approximator: Approximator,
        config: QLearningConfig | None = None,
        *,
        reset: bool = True,
    ) -> None:
        if not isinstance(approximator, Approximator):
            raise ValueError(f"approximator must be an Approximator, got {type(approximator)}")
        self.approximator = approximator
        self.config = QLearningConfig() if config is None else config
        self.n_updates = 0
        self._ceiling = approximator.weight_ceiling(self.config.max_value)
        self._traces: ReplacingTraces | None = None
        if reset:
            approximator.reset(self.config.initial_value)

    @property
    def n_actions(self) -> int:
        """The number of discrete actions."""
        return self.approximator.n_actions

    def values(self, state: ArrayLike) -> np.ndarray:
        """Return Q(state, a) for every action, shape (n_actions,)."""
        return self.approximator.values(state)

    def greedy(self, state: ArrayLike, rng: np.random.Generator) -> int:
        """Return an action of highest Q in ``state``, ties broken uniformly with ``rng``.

        ``rng`` is drawn from only when there is a tie.
        """
        q = self.approximator.values(state)
        best, ties = best_and_ties(q)
        if ties == 1:
            return best
        return nth_best(q, _uniform_index(rng, ties))

    def act(self, state: ArrayLike, rng: np.random.Generator, epsilon: float | None = None) -> int:
        """Return an epsilon-greedy action in ``state``.

        ``epsilon`` overrides ``config.epsilon`` (0 to act greedily when evaluating). ``rng`` is
        drawn from once for the epsilon test when epsilon > 0, and as :meth:`greedy` says.
        """
        if epsilon is None:
            epsilon = self.config.epsilon
        elif not 0.0 <= epsilon <= 1.0:
            raise ValueError(f"epsilon must be in [0, 1], got {epsilon!r}")
        if epsilon > 0.0 and rng.random() < epsilon:
            return _uniform_index(rng, self.n_actions)
        return self.greedy(state, rng)

    def target(self, reward: float, next_state: ArrayLike, terminal: bool) -> float:
        """Return the TD target: ``reward`` if terminal, else reward + gamma max_a' Q(s', a')."""
        if terminal:
            return float(reward)
        return float(reward) + self.config.gamma * self.approximator.max_value(next_state)

    def update(
        self,
        state: ArrayLike,
        action: int,
        reward: float,
        next_state: ArrayLike,
        terminal: bool,
    ) -> float:
        """Learn from one transition (s, a, r, s'); return the TD error before the update.

        ``next_state`` is not read when ``terminal`` (it may be None). Transitions of one
        episode must come in order; a terminal one ends the episode (see :meth:`end_episode`).

        With a finite ``max_value``, the weights the update raised are then lowered to the
        approximator's :meth:`~biped.learning.approximator.Approximator.weight_ceiling`. Why it
        is needed: a CMAC update at s toward a target above Q(s, a) raises every tile of s,
        also those a neighbour s2 shares with s. If s's other tiles were low (a failure there)
        and s2's own tiles are at 0, Q(s2, a) rises above 0, although no return can. Clipping
        projects the weights back onto those of a Q within the bound; the estimate at s then
        moves by less than ``alpha`` of the error when a weight is at the ceiling.
        """
        target = self.target(reward, next_state, terminal)
        if self.config.trace_decay == 0.0:
            error = self.approximator.update(state, action, target, self.config.alpha)
            if self._ceiling != math.inf:
                rows, _ = self.approximator.update_direction(state)
                self.approximator.clip_weights(self._ceiling, rows, action)
        else:
            error = self._traced_update(state, action, target)
        if terminal:
            self.end_episode()
        self.n_updates += 1
        return error

    def _traced_update(self, state: ArrayLike, action: int, target: float) -> float:
        """Watkins' Q(lambda) with replacing traces: decay or cut, visit, move every traced
        weight by alpha times the TD error (:mod:`biped.learning.traces`, sparse and compiled)."""
        q = self.approximator.values(state)
        action = self.approximator.check_action(action)
        first = self._traces is None
        if first:
            self._traces = ReplacingTraces(self.approximator.weights.shape)
        rows, coefficients = self.approximator.update_direction(state)
        error = float(target) - float(q[action])
        # The action was chosen by the Q of now (no update since): greedy if it ties the best.
        self.approximator.step_traces(
            self._traces,
            q[action] == largest(q),
            self.config.gamma * self.config.trace_decay,
            rows,
            action,
            coefficients,
            self.config.alpha * error,
            self._ceiling,
        )
        if first and self._ceiling != math.inf:
            # A traced update lowers only the weights it moves (as the one-step rule does); the
            # first lowers them all, so that the others are within the ceiling from then on.
            self.approximator.clip_weights(self._ceiling)
        return error

    def end_episode(self) -> None:
        """Cut the eligibility traces: the next update starts a new episode.

        A terminal update does this itself; call it when an episode ends otherwise (a time
        limit, a success). One-step learning (``trace_decay`` 0) keeps no traces.
        """
        if self._traces is not None:
            self._traces.clear()

    def state_dict(self) -> dict[str, np.ndarray]:
        """Every array needed to rebuild this learner exactly, between episodes (the traces,
        zero there, are not saved)."""
        state = {"format": np.array(FILE_FORMAT), "n_updates": np.array(self.n_updates)}
        config = {
            f.name: np.array(getattr(self.config, f.name), dtype=np.float64)
            for f in dataclasses.fields(QLearningConfig)
        }
        state.update(with_prefix("config", config))
        state.update(with_prefix("approximator", self.approximator.state_dict()))
        return state

    @classmethod
    def from_state_dict(cls, state: Mapping[str, np.ndarray]) -> QLearner:
        """Rebuild a learner, weights and all, from :meth:`state_dict`'s output."""
        if "format" not in state or str(state["format"]) != FILE_FORMAT:
            found = str(state["format"]) if "format" in state else None
            raise ValueError(f"not a saved QLearner of format {FILE_FORMAT!r}, found {found!r}")
        config = QLearningConfig(
            **{name: float(value) for name, value in without_prefix("config", state).items()}
        )
        approximator = approximator_from_state_dict(without_prefix("approximator", state))
        learner = cls(approximator, config, reset=False)
        learner.n_updates = int(state["n_updates"])
        return learner

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the learner to the .npz file ``path``, atomically; return the path."""
        return save_npz(path, self.state_dict())

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> QLearner:
        """Read a learner written by :meth:`save`; it continues exactly as the saved one would."""
        return cls.from_state_dict(load_npz(path))

    def __repr__(self) -> str:
        return f"QLearner({self.approximator!r}, {self.config!r}, n_updates={self.n_updates})"
