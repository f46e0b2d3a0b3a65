"""The interface every action-value approximator implements, and the checks they share.

An approximator holds Q(s, a) for a continuous state s (a 1-D float array of dimension ``dim``)
and a discrete action a in ``range(n_actions)``. All of them are linear in their weights, which are
one float64 array of shape ``(n_features, n_actions)``: a state activates some features, and the
value of every action is the weighted sum over the active features. The interface is small on
purpose, so that the learner (``qlearning.QLearner``) can use any of them:

- :meth:`Approximator.values` -- the values of all actions in one state, a new array;
- :meth:`Approximator.update` -- move Q(s, a) toward a target by a fraction ``step_size`` of the
  error, and return that error;
- :meth:`Approximator.reset` -- set the weights so that Q is (about) one value everywhere;
- :meth:`Approximator.update_direction` -- the weight change of a unit update at a state, what
  an eligibility trace of Q(lambda) accumulates (:mod:`biped.learning.traces`);
- :meth:`Approximator.weight_ceiling` -- the largest weight that keeps Q at or below a value,
  how the learner keeps Q within the returns the rewards allow;
- :meth:`Approximator.state_dict` / :meth:`Approximator.from_state_dict` -- every array needed to
  rebuild the approximator bit for bit (this is what goes into an .npz file).

``step_size`` means the same for every approximator: an update with step size alpha at a state
moves the estimate there by exactly alpha * (target - estimate). Each approximator scales its
weight change by its features so that this holds, which makes one alpha comparable across them.

States outside the box ``[lower, upper]`` are clipped to it, per dimension, before use; a state
with a NaN or infinite component is refused with a ``ValueError``.
"""

from __future__ import annotations

import abc
import math
import operator
from collections.abc import Mapping
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike

from biped.learning.greedy import largest
from biped.learning.traces import ReplacingTraces


class Approximator(abc.ABC):
    """Q(s, a) over a box of continuous states and ``n_actions`` discrete actions.

    Parameters
    ----------
    lower, upper
        Shape (dim,): the corners of the state box, in the state's units, ``lower < upper``.
    n_actions
        The number of discrete actions, >= 1.
    """

    kind: ClassVar[str]
    """The name the factory knows this approximator by ("table", "cmac", "grbf")."""

    _weights: np.ndarray
    """Shape (n_features, n_actions): set by each subclass, changed only in place."""

    def __init__(self, lower: ArrayLike, upper: ArrayLike, n_actions: int) -> None:
        self.lower, self.upper = check_box(lower, upper)
        self.n_actions = check_positive_int("n_actions", n_actions)
        self.dim = int(self.lower.shape[0])

    @property
    def weights(self) -> np.ndarray:
        """Shape (n_features, n_actions): the weights, read-only view (use :meth:`update`)."""
        view = self._weights.view()
        view.flags.writeable = False
        return view

    @property
    def n_parameters(self) -> int:
        """The number of learned parameters (weights)."""
        return int(self._weights.size)

    @abc.abstractmethod
    def values(self, state: ArrayLike) -> np.ndarray:
        """Return Q(state, a) for every action a, shape (n_actions,), a new array."""

    @abc.abstractmethod
    def update(self, state: ArrayLike, action: int, target: float, step_size: float) -> float:
        """Move Q(state, action) toward ``target`` and return ``target - Q`` before the move.

        The estimate at ``state`` moves by exactly ``step_size * (target - estimate)``, as long
        as the state's active features are distinct (they always are, except in a hashed CMAC
        where two tilings of this state collide, which moves it further).
        """

    @abc.abstractmethod
    def update_direction(self, state: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Return the rows of :attr:`weights` a state activates and their coefficients g.

        Adding ``step_size * error * g`` to ``weights[rows, a]`` is what :meth:`update` does
        (up to rounding): it moves Q(state, a) by ``step_size * error``. Shapes (n,) and (n,).
        """

    @abc.abstractmethod
    def weight_ceiling(self, max_value: float) -> float:
        """Return the largest weight such that all weights at or below it keep Q <= max_value.

        ``max_value`` may be +inf (no ceiling, returned as is). Raises ValueError if no weight
        bound implies ``Q <= max_value`` for this approximator.
        """

    def clip_weights(
        self, ceiling: float, rows: np.ndarray | None = None, action: int | None = None
    ) -> None:
        """Lower every weight above ``ceiling`` to it (only ``weights[rows, action]`` if given)."""
        if rows is None:
            np.minimum(self._weights, ceiling, out=self._weights)
            return
        column = self._weights[:, self.check_action(action)]
        column[rows] = np.minimum(column[rows], ceiling)

    def add_to_weights(self, change: np.ndarray, scale: float) -> None:
        """Add ``scale * change`` to the weights (``change`` of their shape): a traced update."""
        if change.shape != self._weights.shape:
            raise ValueError(
                f"change must have the weights' shape {self._weights.shape}, got {change.shape}"
            )
        check_target(scale)
        self._weights += scale * change

    def step_traces(
        self,
        traces: ReplacingTraces,
        greedy: bool,
        factor: float,
        rows: np.ndarray,
        action: int,
        coefficients: np.ndarray,
        scale: float,
        ceiling: float,
    ) -> None:
        """One traced update of the weights (:meth:`ReplacingTraces.step
        <biped.learning.traces.ReplacingTraces.step>`): the traces decay (or are cut), (rows,
        action) is visited, the weights move by ``scale * e`` and those moved are lowered to
        ``ceiling``."""
        check_target(scale)
        traces.step(self._weights, greedy, factor, rows, action, coefficients, scale, ceiling)

    @abc.abstractmethod
    def reset(self, initial_value: float) -> None:
        """Set the weights so that Q(s, a) = ``initial_value`` everywhere (or about, see kind)."""

    @abc.abstractmethod
    def state_dict(self) -> dict[str, np.ndarray]:
        """Every array needed to rebuild this approximator exactly, ``"kind"`` among them."""

    @classmethod
    @abc.abstractmethod
    def from_state_dict(cls, state: Mapping[str, np.ndarray]) -> Approximator:
        """Rebuild an approximator from :meth:`state_dict`'s output, weights included."""

    def value(self, state: ArrayLike, action: int) -> float:
        """Return Q(state, action)."""
        return float(self.values(state)[self.check_action(action)])

    def max_value(self, state: ArrayLike) -> float:
        """Return max over actions of Q(state, a)."""
        return largest(self.values(state))

    def copy(self) -> Approximator:
        """Return an independent copy, weights included."""
        return type(self).from_state_dict(self.state_dict())

    def _box_state_dict(self) -> dict[str, np.ndarray]:
        return {
            "kind": np.array(self.kind),
            "lower": self.lower.copy(),
            "upper": self.upper.copy(),
            "n_actions": np.array(self.n_actions, dtype=np.int64),
            "weights": self._weights.copy(),
        }

    def _load_weights(self, weights: np.ndarray) -> None:
        weights = np.asarray(weights)
        if weights.shape != self._weights.shape or weights.dtype != np.float64:
            raise ValueError(
                f"weights must be float64 of shape {self._weights.shape}, "
                f"got {weights.dtype} of shape {weights.shape}"
            )
        self._weights[...] = weights

    def _check_state(self, state: ArrayLike) -> np.ndarray:
        state = np.asarray(state, dtype=np.float64)
        if state.shape != (self.dim,):
            raise ValueError(f"state must have shape ({self.dim},), got shape {state.shape}")
        return state

    def check_action(self, action: int) -> int:
        # The kernels do not check bounds: an action out of range must never reach them.
        try:
            action = operator.index(action)
        except TypeError:
            raise ValueError(f"action must be an integer, got {action!r}") from None
        if not 0 <= action < self.n_actions:
            raise ValueError(f"action must be in [0, {self.n_actions}), got {action}")
        return action

    def _refuse_state(self, state: np.ndarray) -> ValueError:
        return ValueError(f"state must be finite, got {state!r}")

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}(dim={self.dim}, n_actions={self.n_actions}, "
            f"n_parameters={self.n_parameters})"
        )


def check_box(lower: ArrayLike, upper: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Return ``lower`` and ``upper`` as float64 arrays of shape (dim,), or raise ValueError."""
    lower_arr = np.array(lower, dtype=np.float64, ndmin=1)
    upper_arr = np.array(upper, dtype=np.float64, ndmin=1)
    if lower_arr.ndim != 1 or lower_arr.shape != upper_arr.shape or lower_arr.size == 0:
        raise ValueError(
            f"lower and upper must be 1-D of one non-zero length, got shapes "
            f"{lower_arr.shape} and {upper_arr.shape}"
        )
    if not (np.all(np.isfinite(lower_arr)) and np.all(np.isfinite(upper_arr))):
        raise ValueError(f"lower and upper must be finite, got {lower_arr} and {upper_arr}")
    if not np.all(lower_arr < upper_arr):
        raise ValueError(
            f"lower must be below upper in every dimension, got {lower_arr} and {upper_arr}"
        )
    return lower_arr, upper_arr


MAX_WEIGHTS = 2**28
"""The most weights (2 GiB of float64) any approximator allocates: a larger one is a typo."""


def check_weight_count(what: str, n_features: int, n_actions: int, remedy: str) -> None:
    """Refuse ``n_features * n_actions`` weights above :data:`MAX_WEIGHTS`, before allocating.

    Raises
    ------
    ValueError
        Naming ``what`` gives the features, the memory they would take, and ``remedy``.
    """
    n = int(n_features) * int(n_actions)
    if n > MAX_WEIGHTS:
        raise ValueError(
            f"{what}: {n_features} features of {n_actions} actions are {n} weights "
            f"({8 * n / 2**30:.3g} GiB), more than the {MAX_WEIGHTS} (2 GiB) allowed; {remedy}"
        )


def check_positive_int(name: str, value: object) -> int:
    """Return ``value`` as an int >= 1, or raise a ValueError naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    return int(value)


def check_finite(name: str, value: object) -> float:
    """Return ``value`` as a finite float, or raise a ValueError naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    if not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    return float(value)


def per_dimension(name: str, value: ArrayLike, dim: int, dtype: type) -> np.ndarray:
    """Broadcast a scalar or a (dim,) sequence to a new array of shape (dim,), or raise."""
    arr = np.asarray(value)
    if arr.ndim > 1 or (arr.ndim == 1 and arr.shape[0] != dim):
        raise ValueError(f"{name} must be a scalar or have shape ({dim},), got shape {arr.shape}")
    if dtype is np.int64 and not (np.issubdtype(arr.dtype, np.integer) and arr.dtype != bool):
        raise ValueError(f"{name} must be integers, got {value!r}")
    return np.array(np.broadcast_to(arr, (dim,)), dtype=dtype)


def check_step_size(step_size: float) -> None:
    """Refuse a step size that is not in (0, 1] (a larger one overshoots the target)."""
    if not 0.0 < step_size <= 1.0:
        raise ValueError(f"step_size must be in (0, 1], got {step_size!r}")


def check_target(target: float) -> None:
    """Refuse a NaN or infinite target before it poisons the weights."""
    if not math.isfinite(target):
        raise ValueError(f"target must be finite, got {target!r}")
