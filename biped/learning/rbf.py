"""A Gaussian radial-basis-function network: Gaussians centred on a grid, linear in its weights.

Along dimension k, ``n_centres[k]`` centres are spread evenly from ``lower_k`` to ``upper_k``
(one centre sits in the middle if ``n_centres[k] == 1``). Feature j of a state s is the product
over dimensions of ``exp(-0.5 * ((s_k - c_jk) / width_k) ** 2)``, an axis-aligned Gaussian; the
width defaults to the spacing of the centres. Normalised, the features are divided by their sum,
so they form a partition of unity (a constant is represented exactly and the network
interpolates rather than decays between centres). Q(s, a) = sum_j phi_j(s) w_ja.

Because the Gaussians are separable and the centres lie on a grid, the features are an outer
product of ``dim`` short 1-D vectors, and so are their sum and sum of squares: a state costs
``sum(n_centres)`` exponentials, not ``prod(n_centres)``. With ``cutoff_widths``, centres farther
than that many widths from the state (along any dimension) are skipped, trading a small
discontinuity (a feature of relative size ``exp(-cutoff_widths**2 / 2)``) for speed on large grids.

The update is gradient descent on the squared error with the step scaled by the squared norm of
the features (normalised least mean squares): ``w_a += alpha * (target - Q) * phi / |phi|^2``,
which moves Q(s, a) by exactly ``alpha * (target - Q)``, as every approximator here does.

States outside the box are clipped to it per dimension.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numba
import numpy as np
from numpy.typing import ArrayLike

from biped.learning.approximator import (
    Approximator,
    check_finite,
    check_step_size,
    check_target,
    check_weight_count,
    per_dimension,
)

MIN_WIDTH_OVER_SPACING = 0.05
"""Narrower Gaussians leave holes between the centres where every feature underflows."""


@numba.njit(cache=True)
def grbf_features(
    state: np.ndarray,
    grid: np.ndarray,
    n_centres: np.ndarray,
    cutoff_widths: float,
    normalised: bool,
    index: np.ndarray,
    phi: np.ndarray,
) -> tuple[int, float]:
    """Write the active features into ``index`` (flat C-order centre) and ``phi`` (value).

    ``grid`` has shape (5, dim), its rows the lower corner, the upper corner, the first centre,
    the spacing of the centres and the inverse width (one array rather than five: each argument
    costs a tenth of a microsecond). ``index`` and ``phi`` must hold ``prod(n_centres)``
    entries. ``cutoff_widths`` may be inf (every centre is active). Returns the number of active
    features and the sum of their squares (after normalisation), or (-1, nan) if the state is
    not finite.
    """
    dim = state.shape[0]
    for k in range(dim):
        if not math.isfinite(state[k]):
            return -1, np.nan
    widest = 0
    for k in range(dim):
        widest = max(widest, n_centres[k])
    g = np.empty(widest)
    count = 1
    index[0] = 0
    phi[0] = 1.0
    total = 1.0
    for k in range(dim):
        x = min(max(state[k], grid[0, k]), grid[1, k])
        first_centre, spacing, inv_width = grid[2, k], grid[3, k], grid[4, k]
        first = 0
        last = n_centres[k] - 1
        if math.isfinite(cutoff_widths) and spacing > 0.0:
            reach = cutoff_widths / inv_width
            first = max(first, int(math.ceil((x - reach - first_centre) / spacing)))
            last = min(last, int(math.floor((x + reach - first_centre) / spacing)))
        n_here = last - first + 1
        sum_here = 0.0
        for j in range(n_here):
            z = (x - first_centre - (first + j) * spacing) * inv_width
            g[j] = math.exp(-0.5 * z * z)
            sum_here += g[j]
        # Expand the outer product in place: entry m becomes entries m * n_here + j. Going
        # from the back, no entry is overwritten before it is read.
        for m in range(count - 1, -1, -1):
            p = phi[m]
            row = index[m] * n_centres[k] + first
            for j in range(n_here - 1, -1, -1):
                phi[m * n_here + j] = p * g[j]
                index[m * n_here + j] = row + j
        count *= n_here
        total *= sum_here
    scale = 1.0 / total if normalised else 1.0
    squares = 0.0
    for m in range(count):
        phi[m] *= scale
        squares += phi[m] * phi[m]
    return count, squares


@numba.njit(cache=True)
def grbf_values(
    state: np.ndarray,
    grid: np.ndarray,
    n_centres: np.ndarray,
    cutoff_widths: float,
    normalised: bool,
    index: np.ndarray,
    phi: np.ndarray,
    weights: np.ndarray,
    out: np.ndarray,
) -> bool:
    """Write ``sum_m phi[m] * weights[index[m]]`` over the active features into ``out``.

    The arguments before ``weights`` are those of :func:`grbf_features` (``index`` and ``phi``
    are scratch). Returns False if the state is not finite.
    """
    count, _ = grbf_features(state, grid, n_centres, cutoff_widths, normalised, index, phi)
    if count < 0:
        return False
    out[:] = 0.0
    for m in range(count):
        row = index[m]
        p = phi[m]
        for a in range(out.shape[0]):
            out[a] += p * weights[row, a]
    return True


@numba.njit(cache=True)
def grbf_update(
    state: np.ndarray,
    grid: np.ndarray,
    n_centres: np.ndarray,
    cutoff_widths: float,
    normalised: bool,
    index: np.ndarray,
    phi: np.ndarray,
    weights: np.ndarray,
    action: int,
    target: float,
    step_size: float,
) -> float:
    """Move Q(state, action) toward ``target`` by ``step_size`` of the error (NLMS).

    The arguments before ``weights`` are those of :func:`grbf_features`. Returns the error
    before the update, or NaN (and changes nothing) if the state is not finite.
    """
    count, squares = grbf_features(state, grid, n_centres, cutoff_widths, normalised, index, phi)
    if count < 0:
        return np.nan
    estimate = 0.0
    for m in range(count):
        estimate += phi[m] * weights[index[m], action]
    error = target - estimate
    gain = step_size * error / squares
    for m in range(count):
        weights[index[m], action] += gain * phi[m]
    return error


class GaussianRBF(Approximator):
    """Gaussian RBF network with centres on a grid over the state box.

    Parameters
    ----------
    lower, upper
        Shape (dim,): the state box; the outer centres lie on its faces. States outside the box
        are clipped to it.
    n_actions
        The number of discrete actions; every centre holds one weight per action.
    n_centres
        A scalar or shape (dim,): centres along each dimension, >= 1.
    widths
        A scalar or shape (dim,): the standard deviation of the Gaussians along each dimension,
        in state units. Default: the spacing of the centres (the box's extent with one centre).
        At least ``MIN_WIDTH_OVER_SPACING`` times the spacing.
    normalised
        Divide the features by their sum (a partition of unity). Default True.
    cutoff_widths
        None to use every centre; otherwise skip centres farther than this many widths, > 0
        (3 to 4 is usual).
    initial_value
        Q everywhere before learning; see :meth:`reset`.
    """

    kind = "grbf"

    def __init__(
        self,
        lower: ArrayLike,
        upper: ArrayLike,
        n_actions: int,
        n_centres: ArrayLike = 7,
        widths: ArrayLike | None = None,
        normalised: bool = True,
        cutoff_widths: float | None = None,
        initial_value: float = 0.0,
    ) -> None:
        super().__init__(lower, upper, n_actions)
        self.n_centres = per_dimension("n_centres", n_centres, self.dim, np.int64)
        if np.any(self.n_centres < 1):
            raise ValueError(f"n_centres must be >= 1 in every dimension, got {self.n_centres}")
        n_features = math.prod(int(n) for n in self.n_centres)
        check_weight_count("n_centres", n_features, self.n_actions, "use fewer centres")
        extent = self.upper - self.lower
        several = self.n_centres > 1
        self.spacing = np.where(several, extent / np.maximum(self.n_centres - 1, 1), 0.0)
        self._first_centre = np.where(several, self.lower, 0.5 * (self.lower + self.upper))
        if widths is None:
            widths = np.where(several, self.spacing, extent)
        self.widths = per_dimension("widths", widths, self.dim, np.float64)
        least = MIN_WIDTH_OVER_SPACING * np.where(several, self.spacing, extent)
        if not np.all(np.isfinite(self.widths) & (self.widths >= least)):
            raise ValueError(
                f"widths must be finite and at least {MIN_WIDTH_OVER_SPACING} times the "
                f"spacing {least / MIN_WIDTH_OVER_SPACING}, got {self.widths}"
            )
        self._grid = np.stack(
            [self.lower, self.upper, self._first_centre, self.spacing, 1.0 / self.widths]
        )
        if not isinstance(normalised, (bool, np.bool_)):
            raise ValueError(f"normalised must be a bool, got {normalised!r}")
        self.normalised = bool(normalised)
        if cutoff_widths is not None:
            cutoff_widths = check_finite("cutoff_widths", cutoff_widths)
            if cutoff_widths <= 0.0:
                raise ValueError(f"cutoff_widths must be positive, got {cutoff_widths}")
        self.cutoff_widths = cutoff_widths
        self._index = np.empty(n_features, dtype=np.int64)
        self._phi = np.empty(n_features)
        self._weights = np.empty((n_features, self.n_actions))
        self._arguments = self._kernel_arguments()
        self.reset(initial_value)

    @property
    def centres(self) -> np.ndarray:
        """Shape (prod(n_centres), dim): the centres, in the order of the rows of weights."""
        axes = [
            self._first_centre[k] + self.spacing[k] * np.arange(self.n_centres[k])
            for k in range(self.dim)
        ]
        grid = np.meshgrid(*axes, indexing="ij")
        return np.stack([g.ravel() for g in grid], axis=1)

    def _kernel_arguments(self) -> tuple:
        cutoff = math.inf if self.cutoff_widths is None else self.cutoff_widths
        return (self._grid, self.n_centres, cutoff, self.normalised, self._index, self._phi)

    def features(self, state: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Return the active features: their rows of :attr:`weights` and their values."""
        state = self._check_state(state)
        count, _ = grbf_features(state, *self._arguments)
        if count < 0:
            raise self._refuse_state(state)
        return self._index[:count].copy(), self._phi[:count].copy()

    def values(self, state: ArrayLike) -> np.ndarray:
        """Return Q(state, a) for every action a, shape (n_actions,), a new array."""
        state = self._check_state(state)
        out = np.empty(self.n_actions)
        if not grbf_values(state, *self._arguments, self._weights, out):
            raise self._refuse_state(state)
        return out

    def update(self, state: ArrayLike, action: int, target: float, step_size: float) -> float:
        """Move Q(state, action) by ``step_size * (target - Q)`` along the gradient; return the
        error."""
        state = self._check_state(state)
        action = self.check_action(action)
        check_target(target)
        check_step_size(step_size)
        error = grbf_update(
            state, *self._arguments, self._weights, action, float(target), float(step_size)
        )
        if math.isnan(error):
            raise self._refuse_state(state)
        return error

    def update_direction(self, state: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """The active features, coefficients ``phi / |phi|^2`` (normalised least mean squares)."""
        state = self._check_state(state)
        count, squares = grbf_features(state, *self._arguments)
        if count < 0:
            raise self._refuse_state(state)
        return self._index[:count].copy(), self._phi[:count] / squares

    def weight_ceiling(self, max_value: float) -> float:
        """Normalised, Q is a weighted mean of weights: the ceiling is ``max_value``.

        Unnormalised, Q is a sum of weights times positive features of no fixed sum: only the
        ceilings 0 (weights <= 0 keep Q <= 0) and +inf can be kept.
        """
        max_value = float(max_value)
        if self.normalised or max_value in (0.0, math.inf):
            return max_value
        raise ValueError(
            f"max_value must be 0 or inf for an unnormalised GaussianRBF, got {max_value!r}"
        )

    def reset(self, initial_value: float) -> None:
        """Set the weights so that Q = ``initial_value``.

        Normalised, every weight is ``initial_value`` and Q is exactly that everywhere.
        Unnormalised, a constant is not representable; the weights are set so that Q is
        ``initial_value`` at the centre of the box, and less toward its faces.
        """
        initial_value = check_finite("initial_value", initial_value)
        if self.normalised or initial_value == 0.0:
            self._weights.fill(initial_value)
            return
        self._weights.fill(1.0)
        self._weights.fill(initial_value / self.values(0.5 * (self.lower + self.upper))[0])

    def state_dict(self) -> dict[str, np.ndarray]:
        """Every array needed to rebuild this network exactly."""
        state = self._box_state_dict()
        state["n_centres"] = self.n_centres.copy()
        state["widths"] = self.widths.copy()
        state["normalised"] = np.array(self.normalised)
        cutoff = math.inf if self.cutoff_widths is None else self.cutoff_widths
        state["cutoff_widths"] = np.array(cutoff, dtype=np.float64)
        return state

    @classmethod
    def from_state_dict(cls, state: Mapping[str, np.ndarray]) -> GaussianRBF:
        """Rebuild a network from :meth:`state_dict`'s output."""
        cutoff = float(state["cutoff_widths"])
        rbf = cls(
            state["lower"],
            state["upper"],
            int(state["n_actions"]),
            n_centres=state["n_centres"],
            widths=state["widths"],
            normalised=bool(state["normalised"]),
            cutoff_widths=None if math.isinf(cutoff) else cutoff,
        )
        rbf._load_weights(state["weights"])
        return rbf
