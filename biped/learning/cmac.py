"""CMAC (tile coding): several offset tilings of the state box, one active tile per tiling.

Each tiling cuts the box into tiles of width ``tile_width[k]`` along dimension k. The tilings
are displaced from one another by fractions of a tile, asymmetrically as in Sutton's tiles3:
tiling i is displaced along dimension k by ``i * (2k + 1) * tile_width[k] / n_tilings`` (the
displacement vector (1, 3, 5, 7, ...)), taken modulo one tile. Odd displacements keep the
tilings from lining up along diagonals; with ``n_tilings`` a power of two (>= 4 * dim is Sutton's
advice) every tiling has a distinct offset in every dimension. The estimate is the sum of the
active tiles' weights, so the resolution is ``tile_width / n_tilings`` while generalisation
reaches about one tile width.

Outside the box, states are clipped to it per dimension: a state beyond ``upper_k`` activates
the same tiles as one at ``upper_k``.

Without hashing, the tiles of all tilings are rows of one dense weight array. With
``hash_size``, a tile's integer key (tiling, coordinate_0, ..., coordinate_{dim-1}) is hashed into
``hash_size`` rows by simple tabulation hashing: the XOR of one random 62-bit integer per key
component, looked up in a table drawn once from ``hash_seed``. The table is part of
:meth:`CMAC.state_dict`, so a saved CMAC hashes identically wherever it is loaded.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numba
import numpy as np
from numpy.typing import ArrayLike

from biped.learning.approximator import (
    MAX_WEIGHTS,
    Approximator,
    check_finite,
    check_positive_int,
    check_step_size,
    check_target,
    check_weight_count,
    per_dimension,
)

_HASH_BITS = 62


@numba.njit(cache=True)
def cmac_tiles(
    state: np.ndarray,
    box: np.ndarray,
    offsets: np.ndarray,
    n_tiles: np.ndarray,
    hash_table: np.ndarray,
    hash_size: int,
    tiles: np.ndarray,
) -> bool:
    """Write the active row of every tiling into ``tiles`` (shape (n_tilings,)).

    ``box`` has shape (3, dim), its rows the lower corner, the upper corner and the inverse
    tile width (one array rather than three: each argument costs a tenth of a microsecond).
    ``offsets`` (n_tilings, dim) are in tiles, in [0, 1); ``n_tiles`` (dim,) is the number of
    tiles per tiling along each dimension. With ``hash_size == 0`` the row is the dense index
    ``i * prod(n_tiles) + flat(coordinates)``; otherwise the XOR of ``hash_table[0, i]`` and
    ``hash_table[k + 1, coordinate_k]``, modulo ``hash_size``. Returns False (and leaves
    ``tiles`` undefined) if the state is not finite.
    """
    n_tilings, dim = offsets.shape
    tiles_per_tiling = 1
    for k in range(dim):
        tiles_per_tiling *= n_tiles[k]
    for k in range(dim):
        if not math.isfinite(state[k]):
            return False
    for i in range(n_tilings):
        index = 0
        key = hash_table[0, i] if hash_size > 0 else 0
        for k in range(dim):
            u = (min(max(state[k], box[0, k]), box[1, k]) - box[0, k]) * box[2, k]
            # n_tiles has room for the displaced last tile; the min only guards rounding.
            c = min(int(math.floor(u + offsets[i, k])), n_tiles[k] - 1)
            index = index * n_tiles[k] + c
            if hash_size > 0:
                key ^= hash_table[k + 1, c]
        tiles[i] = key % hash_size if hash_size > 0 else i * tiles_per_tiling + index
    return True


@numba.njit(cache=True)
def cmac_values(
    state: np.ndarray,
    box: np.ndarray,
    offsets: np.ndarray,
    n_tiles: np.ndarray,
    hash_table: np.ndarray,
    hash_size: int,
    weights: np.ndarray,
    out: np.ndarray,
) -> bool:
    """Write the sum over tilings of the active rows of ``weights`` into ``out``.

    Returns False if the state is not finite (see :func:`cmac_tiles`).
    """
    tiles = np.empty(offsets.shape[0], dtype=np.int64)
    if not cmac_tiles(state, box, offsets, n_tiles, hash_table, hash_size, tiles):
        return False
    out[:] = 0.0
    for i in range(tiles.shape[0]):
        for a in range(out.shape[0]):
            out[a] += weights[tiles[i], a]
    return True


@numba.njit(cache=True)
def cmac_update(
    state: np.ndarray,
    box: np.ndarray,
    offsets: np.ndarray,
    n_tiles: np.ndarray,
    hash_table: np.ndarray,
    hash_size: int,
    weights: np.ndarray,
    action: int,
    target: float,
    step_size: float,
) -> float:
    """Add ``step_size * (target - Q) / n_tilings`` to every active weight of ``action``.

    Returns ``target - Q`` before the update, or NaN (and changes nothing) if the state is not
    finite.
    """
    n_tilings = offsets.shape[0]
    tiles = np.empty(n_tilings, dtype=np.int64)
    if not cmac_tiles(state, box, offsets, n_tiles, hash_table, hash_size, tiles):
        return np.nan
    estimate = 0.0
    for i in range(n_tilings):
        estimate += weights[tiles[i], action]
    error = target - estimate
    increment = step_size * error / n_tilings
    for i in range(n_tilings):
        weights[tiles[i], action] += increment
    return error


def tiling_offsets(n_tilings: int, dim: int) -> np.ndarray:
    """Return shape (n_tilings, dim): tiling i's displacement along k, in tiles, in [0, 1).

    ``(i * (2k + 1) mod n_tilings) / n_tilings``: the displacement vector (1, 3, 5, ...) of
    tiles3, in units of ``tile_width / n_tilings``, modulo one tile (a whole-tile shift only
    renames the tiles).
    """
    i = np.arange(n_tilings, dtype=np.int64)[:, None]
    odd = 2 * np.arange(dim, dtype=np.int64)[None, :] + 1
    return ((i * odd) % n_tilings) / n_tilings


class CMAC(Approximator):
    """Tile coding with ``n_tilings`` asymmetrically offset tilings, optionally hashed.

    Parameters
    ----------
    lower, upper
        Shape (dim,): the state box. States outside it are clipped to it.
    n_actions
        The number of discrete actions; every tile holds one weight per action.
    tile_width
        A scalar or shape (dim,): the width of one tile along each dimension, in state units.
        Default: an eighth of the box.
    n_tilings
        The number of tilings, >= 1; a power of two >= 4 * dim is the usual choice (8..32).
    hash_size
        None for a dense table of ``n_tilings * prod(n_tiles)`` rows; otherwise the number of
        rows tiles are hashed into (collisions share a weight).
    hash_seed
        The seed of the hashing table's random integers (only with ``hash_size``).
    initial_value
        Q everywhere before learning (each weight holds ``initial_value / n_tilings``).
    hash_table
        Shape (dim + 1, max(n_tilings, max(n_tiles))) int64: a hashing table to use instead of
        drawing one from ``hash_seed`` (how :meth:`from_state_dict` restores a saved one).
    """

    kind = "cmac"

    def __init__(
        self,
        lower: ArrayLike,
        upper: ArrayLike,
        n_actions: int,
        tile_width: ArrayLike | None = None,
        n_tilings: int = 8,
        hash_size: int | None = None,
        hash_seed: int = 0,
        initial_value: float = 0.0,
        hash_table: np.ndarray | None = None,
    ) -> None:
        super().__init__(lower, upper, n_actions)
        self.n_tilings = check_positive_int("n_tilings", n_tilings)
        if tile_width is None:
            tile_width = (self.upper - self.lower) / 8.0
        self.tile_width = per_dimension("tile_width", tile_width, self.dim, np.float64)
        if not np.all(np.isfinite(self.tile_width) & (self.tile_width > 0.0)):
            raise ValueError(f"tile_width must be positive and finite, got {self.tile_width}")
        self._box = np.stack([self.lower, self.upper, 1.0 / self.tile_width])
        # The clipped state spans [0, span] tiles; a displaced tiling needs one tile more.
        span = (self.upper - self.lower) * self._box[2]
        if not np.all(span < MAX_WEIGHTS):
            raise ValueError(
                f"tile_width {self.tile_width} makes more than {MAX_WEIGHTS} tiles along a "
                "dimension: widen the tiles"
            )
        self.n_tiles = np.ceil(span).astype(np.int64) + 1
        self.offsets = tiling_offsets(self.n_tilings, self.dim)
        self.hash_size = 0 if hash_size is None else check_positive_int("hash_size", hash_size)
        if isinstance(hash_seed, bool) or not isinstance(hash_seed, (int, np.integer)):
            raise ValueError(f"hash_seed must be a non-negative integer, got {hash_seed!r}")
        if hash_seed < 0:
            raise ValueError(f"hash_seed must be a non-negative integer, got {hash_seed!r}")
        self.hash_seed = int(hash_seed)
        self.hash_table = self._make_hash_table(hash_table)
        n_rows = self.hash_size or self.n_tilings * math.prod(int(n) for n in self.n_tiles)
        check_weight_count("tile_width", n_rows, self.n_actions, "widen the tiles or set hash_size")
        self._weights = np.empty((n_rows, self.n_actions))
        self._arguments = (self._box, self.offsets, self.n_tiles, self.hash_table, self.hash_size)
        # Every state's coefficients: one array, read-only, not one per call.
        self._direction = np.full(self.n_tilings, 1.0 / self.n_tilings)
        self._direction.flags.writeable = False
        self.reset(initial_value)

    def _make_hash_table(self, hash_table: np.ndarray | None) -> np.ndarray:
        shape = (self.dim + 1, max(self.n_tilings, int(self.n_tiles.max())))
        if self.hash_size == 0:
            return np.zeros((0, 0), dtype=np.int64)
        if hash_table is None:
            rng = np.random.default_rng(self.hash_seed)
            return rng.integers(0, 2**_HASH_BITS, size=shape, dtype=np.int64)
        table = np.asarray(hash_table)
        if table.shape != shape or table.dtype != np.int64 or np.any(table < 0):
            raise ValueError(
                f"hash_table must be non-negative int64 of shape {shape}, "
                f"got {table.dtype} of shape {table.shape}"
            )
        return table.copy()

    @property
    def hashed(self) -> bool:
        """Whether tiles are hashed into ``hash_size`` rows."""
        return self.hash_size > 0

    def active_tiles(self, state: ArrayLike) -> np.ndarray:
        """Return shape (n_tilings,) int64: the row of :attr:`weights` each tiling activates."""
        state = self._check_state(state)
        tiles = np.empty(self.n_tilings, dtype=np.int64)
        if not cmac_tiles(state, *self._arguments, tiles):
            raise self._refuse_state(state)
        return tiles

    def values(self, state: ArrayLike) -> np.ndarray:
        """Return Q(state, a) for every action a, shape (n_actions,), a new array."""
        state = self._check_state(state)
        out = np.empty(self.n_actions)
        if not cmac_values(state, *self._arguments, self._weights, out):
            raise self._refuse_state(state)
        return out

    def update(self, state: ArrayLike, action: int, target: float, step_size: float) -> float:
        """Move Q(state, action) by ``step_size * (target - Q)``, spread evenly over the
        active tiles (step size divided by the number of tilings); return the error."""
        state = self._check_state(state)
        action = self.check_action(action)
        check_target(target)
        check_step_size(step_size)
        error = cmac_update(
            state, *self._arguments, self._weights, action, float(target), float(step_size)
        )
        if math.isnan(error):
            raise self._refuse_state(state)
        return error

    def update_direction(self, state: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """The active tiles, each with coefficient ``1 / n_tilings`` (the divided step size)."""
        return self.active_tiles(state), self._direction

    def weight_ceiling(self, max_value: float) -> float:
        """Q is the sum of ``n_tilings`` weights: each at most ``max_value / n_tilings``."""
        return float(max_value) / self.n_tilings

    def reset(self, initial_value: float) -> None:
        """Set every weight to ``initial_value / n_tilings``, so Q = initial_value everywhere."""
        self._weights.fill(check_finite("initial_value", initial_value) / self.n_tilings)

    def state_dict(self) -> dict[str, np.ndarray]:
        """Every array needed to rebuild this CMAC exactly, the hashing table included."""
        state = self._box_state_dict()
        state["tile_width"] = self.tile_width.copy()
        state["n_tilings"] = np.array(self.n_tilings, dtype=np.int64)
        state["hash_size"] = np.array(self.hash_size, dtype=np.int64)
        state["hash_seed"] = np.array(self.hash_seed, dtype=np.int64)
        state["hash_table"] = self.hash_table.copy()
        return state

    @classmethod
    def from_state_dict(cls, state: Mapping[str, np.ndarray]) -> CMAC:
        """Rebuild a CMAC from :meth:`state_dict`'s output."""
        hash_size = int(state["hash_size"])
        cmac = cls(
            state["lower"],
            state["upper"],
            int(state["n_actions"]),
            tile_width=state["tile_width"],
            n_tilings=int(state["n_tilings"]),
            hash_size=hash_size or None,
            hash_seed=int(state["hash_seed"]),
            hash_table=state["hash_table"] if hash_size else None,
        )
        cmac._load_weights(state["weights"])
        return cmac
