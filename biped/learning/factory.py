"""Build an approximator by name, and rebuild one from its saved arrays."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike

from biped.learning.approximator import Approximator
from biped.learning.cmac import CMAC
from biped.learning.rbf import GaussianRBF
from biped.learning.table import TableApproximator

APPROXIMATORS: dict[str, type[Approximator]] = {
    TableApproximator.kind: TableApproximator,
    CMAC.kind: CMAC,
    GaussianRBF.kind: GaussianRBF,
}
"""The approximator classes by the name the factory knows them by."""


def _approximator_class(kind: str) -> type[Approximator]:
    try:
        return APPROXIMATORS[kind]
    except (KeyError, TypeError):
        known = ", ".join(repr(name) for name in APPROXIMATORS)
        raise ValueError(f"kind must be one of {known}, got {kind!r}") from None


def make_approximator(
    kind: str, lower: ArrayLike, upper: ArrayLike, n_actions: int, **options: object
) -> Approximator:
    """Return a new approximator of ``kind`` over the box [lower, upper] with n_actions actions.

    Parameters
    ----------
    kind
        "table" (:class:`TableApproximator`), "cmac" (:class:`CMAC`) or "grbf"
        (:class:`GaussianRBF`).
    lower, upper
        Shape (dim,): the state box.
    n_actions
        The number of discrete actions.
    **options
        The keyword parameters of that class (``n_cells``; ``tile_width``, ``n_tilings``,
        ``hash_size``, ``hash_seed``; ``n_centres``, ``widths``, ``normalised``,
        ``cutoff_widths``; ``initial_value`` for all).

    Raises
    ------
    ValueError
        If ``kind`` is unknown (the message lists the known ones) or an option is invalid.
    """
    cls = _approximator_class(kind)
    try:
        return cls(lower, upper, n_actions, **options)
    except TypeError as error:
        # An unknown option is a bad value for this kind, not a programming error elsewhere.
        raise ValueError(f"bad options for kind {kind!r}: {error}") from None


def approximator_from_state_dict(state: Mapping[str, np.ndarray]) -> Approximator:
    """Rebuild an approximator of whatever kind from its :meth:`Approximator.state_dict`."""
    if "kind" not in state:
        raise ValueError("state has no 'kind': not an approximator's state_dict")
    return _approximator_class(str(state["kind"])).from_state_dict(state)
