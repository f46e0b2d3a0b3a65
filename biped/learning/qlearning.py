"""Watkins' Q-learning over a discrete action set, with any :class:`Approximator`.

After taking action a in state s and seeing reward r and the next state s', the learner moves
Q(s, a) toward the target ``r + gamma * max_a' Q(s', a')`` (or ``r`` if s' is terminal) by a
fraction alpha of the temporal-difference (TD) error. Actions are chosen greedily, ties broken
at random, with an optional epsilon of uniformly random actions. When every reward is <= 0
(the walking task: 0 while walking, -1 on failure), the default initial value 0 is optimistic:
untried actions look best, and the learner explores without any epsilon.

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
from biped.learning.greedy import best_and_ties, nth_best
from biped.learning.io import load_npz, save_npz, with_prefix, without_prefix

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
    """

    alpha: float = 0.1
    gamma: float = 0.9
    epsilon: float = 0.0
    initial_value: float = 0.0

    def __post_init__(self) -> None:
        _check_number("alpha", self.alpha, 0.0, 1.0, open_low=True)
        _check_number("gamma", self.gamma, 0.0, 1.0, open_low=False)
        _check_number("epsilon", self.epsilon, 0.0, 1.0, open_low=False)
        _check_number("initial_value", self.initial_value, open_low=True)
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

        ``next_state`` is not read when ``terminal`` (it may be None).
        """
        target = self.target(reward, next_state, terminal)
        error = self.approximator.update(state, action, target, self.config.alpha)
        self.n_updates += 1
        return error

    def state_dict(self) -> dict[str, np.ndarray]:
        """Every array needed to rebuild this learner exactly."""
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
