"""The learner's discrete actions: swing end positions, swing times, or both.

An action index picks one :class:`~biped.control.placement.SwingParameters`. What is learned is
one of :data:`LEARN_MODES`: ``"end-position"`` (the swing time fixed), ``"swing-time"`` (the end
position fixed) or ``"both"`` (the product set, end position major: index
``i_end * n_times + i_time``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from biped.control.placement import SwingParameters

LEARN_MODES = ("end-position", "swing-time", "both")

#: The most values one action grid may have: the seed's grids have 6 and 11, and a learner
#: visits each action at least once, so a thousand is already far beyond any useful run.
MAX_GRID_POINTS = 1000


def grid(name: str, low: float, high: float, step: float) -> tuple[float, ...]:
    """``low, low + step, ..., high`` (``high`` included when it is on the grid), rounded to 1e-9.

    Raises
    ------
    ValueError
        If the range is empty, the step not positive, or the grid has more than
        :data:`MAX_GRID_POINTS` values (the message names ``name``).
    """
    if not all(math.isfinite(x) for x in (low, high, step)):
        raise ValueError(f"{name}: low, high and step must be finite, got {low}, {high}, {step}")
    if step <= 0.0 or high < low:
        raise ValueError(f"{name}: need step > 0 and high >= low, got {low}..{high} by {step}")
    span = (high - low) / step
    if not span < MAX_GRID_POINTS:
        raise ValueError(
            f"{name}: {low}..{high} by {step} has more than {MAX_GRID_POINTS} values; "
            "use a larger step"
        )
    n = int(math.floor(span + 1e-9)) + 1
    return tuple(round(low + i * step, 9) for i in range(n))


@dataclass(frozen=True)
class ActionSet:
    """Every swing the learner may choose.

    Attributes
    ----------
    end_positions_m : tuple of float
        Swing ankle end positions ahead of the hip (m).
    swing_times_s : tuple of float
        Swing times (s).
    """

    end_positions_m: tuple[float, ...]
    swing_times_s: tuple[float, ...]

    def __post_init__(self) -> None:
        if not self.end_positions_m or not self.swing_times_s:
            raise ValueError("ActionSet needs at least one end position and one swing time")
        for t in self.swing_times_s:
            if not t > 0.0:
                raise ValueError(f"ActionSet.swing_times_s must be positive, got {t!r}")

    @property
    def n_actions(self) -> int:
        """The number of actions."""
        return len(self.end_positions_m) * len(self.swing_times_s)

    def swing(self, action: int) -> SwingParameters:
        """The swing of action ``action``."""
        i_end, i_time = divmod(int(action), len(self.swing_times_s))
        return SwingParameters(self.end_positions_m[i_end], self.swing_times_s[i_time])


def make_action_set(
    mode: str,
    end_range_m: tuple[float, float, float],
    swing_time_range_s: tuple[float, float, float],
    fixed_end_m: float,
    fixed_swing_time_s: float,
) -> ActionSet:
    """The action set of learn mode ``mode``.

    Parameters
    ----------
    mode : str
        One of :data:`LEARN_MODES`.
    end_range_m, swing_time_range_s : tuple of float
        (low, high, step) of the learned end positions (m) and swing times (s).
    fixed_end_m, fixed_swing_time_s : float
        The value held when that parameter is not learned.
    """
    if mode not in LEARN_MODES:
        raise ValueError(f"learn must be one of {', '.join(LEARN_MODES)}; got {mode!r}")
    ends = grid("end_range_m", *end_range_m) if mode != "swing-time" else (fixed_end_m,)
    times = (
        grid("swing_time_range_s", *swing_time_range_s)
        if mode != "end-position"
        else (fixed_swing_time_s,)
    )
    return ActionSet(ends, times)
