"""The learner's discrete actions: swing end positions, swing times, or both.

An action index picks one :class:`~biped.control.placement.SwingParameters`. What is learned is
one of :data:`LEARN_MODES`: ``"end-position"`` (the swing time fixed), ``"swing-time"`` (the end
position fixed) or ``"both"`` (the product set, end position major: index
``i_end * n_times + i_time``).

An action set's *base* (:data:`ACTION_BASES`) says what an end-position action means:
``"none"`` (the default, every run before it existed), the end position itself; ``"raibert"``,
a correction added to the end position of the ``raibert`` preset of ``biped walk`` at the
touchdown: Raibert's rule ``v T_st / 2 + k (v - v_d)`` (k = 0.3 s, T_st = 0.2 s,
:meth:`~biped.control.placement.RaibertPlacement.rule_m`) plus the preset's summed step speed
error ``k_i sum(v_step - v_d)`` (k_i = 0.05 m per m/s), the sum clipped to the reach;
``"raibert-clipped"``, a correction added to that end position as the preset walks it, already
clipped to the preset's own reach (:data:`PRESET_REACH_M`, -0.05..0.25 m), the sum then clipped
to the set's reach. With ``"raibert"`` every correction of a touchdown whose rule asks for more
than the reach ends at the reach (on the no-ankle slopes, from about 0.8 m/s: the corrections
have no authority there); with ``"raibert-clipped"`` the correction moves the foot at every
speed, and the zero correction is still the preset wherever the set's reach holds the
preset's; ``"raibert-capped"``, a reach cap: the action is the most the end position may be
ahead of the hip (m), and the foot goes to the preset's end position (Raibert's rule plus the
summed speed error) clipped to ``-0.05 .. cap`` (the preset's own low reach, the action's high),
so that the cap 0.25 m is the preset itself and a smaller cap moves the foot back only where
the preset reaches past it. Without the
summed error the rule alone does not walk these robots: on random slopes up to 0.1 rad without
the ankle control it walked 0 of 10 courses of evaluation seed 0 (2.4 s on average), the preset
9 of 10. The summed error is a history, not a function of the touchdown state: each walk's
policy holds its own (:meth:`ActionSet.new_base`, reset at every walk's first decision), and
:meth:`ActionSet.swing` needs the state and that base.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from biped.control.placement import RaibertPlacement, SwingParameters, TouchdownState
from biped.control.presets import PLACEMENT_INTEGRAL_GAIN_M_PER_MPS

LEARN_MODES = ("end-position", "swing-time", "both")
#: What an end-position action is added to: nothing (the end position itself) or Raibert's end
#: position for the touchdown state (the action a correction).
ACTION_BASES = ("none", "raibert", "raibert-clipped", "raibert-capped")
#: The ``raibert`` preset's own reach (m): the end positions its walks are clipped to, and what
#: the base ``"raibert-clipped"`` clips Raibert's end position to before the correction.
PRESET_REACH_M = (RaibertPlacement.min_end_m, RaibertPlacement.max_end_m)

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
        Swing ankle end positions ahead of the hip (m); with the bases ``"raibert"`` and
        ``"raibert-clipped"``, the corrections added to Raibert's end position (m); with
        ``"raibert-capped"``, the caps on the preset's end position (m).
    swing_times_s : tuple of float
        Swing times (s).
    base : str
        One of :data:`ACTION_BASES` (see the module).
    reach_m : tuple of float
        With a base: the (low, high) the end position (the base's plus the correction) is
        clipped to (m); with ``"raibert-capped"``, the preset's low reach and the largest cap;
        unused without a base.
    """

    end_positions_m: tuple[float, ...]
    swing_times_s: tuple[float, ...]
    base: str = "none"
    reach_m: tuple[float, float] = (-math.inf, math.inf)

    def __post_init__(self) -> None:
        if not self.end_positions_m or not self.swing_times_s:
            raise ValueError("ActionSet needs at least one end position and one swing time")
        for t in self.swing_times_s:
            if not t > 0.0:
                raise ValueError(f"ActionSet.swing_times_s must be positive, got {t!r}")
        if self.base not in ACTION_BASES:
            raise ValueError(
                f"ActionSet.base must be one of {', '.join(ACTION_BASES)}, got {self.base!r}"
            )
        low, high = self.reach_m
        if self.base != "none" and not (math.isfinite(low) and math.isfinite(high) and low < high):
            raise ValueError(f"ActionSet.reach_m must be finite (low, high), low < high, got "
                             f"{self.reach_m!r}")  # fmt: skip
        if self.base == "raibert-capped":
            for cap in self.end_positions_m:
                if not (math.isfinite(cap) and PRESET_REACH_M[0] < cap):
                    raise ValueError(
                        f"ActionSet: a reach cap of the base 'raibert-capped' must be above the "
                        f"preset's low reach {PRESET_REACH_M[0]:g} m, got {cap!r}"
                    )
        # Raibert's rule of the ``raibert`` preset (the gains' defaults), for the stateless
        # questions (base_end_m); the walks' own bases are new_base()'s.
        object.__setattr__(self, "_rule", RaibertPlacement())

    def new_base(self) -> RaibertPlacement | None:
        """A walk's own base placement (it sums the step speed errors; ``reset()`` forgets
        them): the ``raibert`` preset, clipped to this set's reach (``"raibert"``) or to its
        own (``"raibert-clipped"``, ``"raibert-capped"``: there each action's cap clips it
        again); None without a base."""
        if not self.residual:
            return None
        low, high = self.reach_m if self.base == "raibert" else PRESET_REACH_M
        return RaibertPlacement(
            swing_time_s=self.swing_times_s[0],
            integral_gain_m_per_mps=PLACEMENT_INTEGRAL_GAIN_M_PER_MPS,
            min_end_m=low,
            max_end_m=high,
        )

    @property
    def residual(self) -> bool:
        """Whether an action is a correction added to a base placement."""
        return self.base != "none"

    def value_m(self, action: int) -> float:
        """The number action ``action`` holds: its end position, its correction, or its cap
        (m)."""
        return self.end_positions_m[int(action) // len(self.swing_times_s)]

    def base_end_m(self, hip_speed_mps: float, desired_speed_mps: float) -> float:
        """The base's end position (m) at a touchdown with these speeds, without the summed
        speed error (a history, not a function of the state): Raibert's rule, unclipped with
        the base ``"raibert"``, clipped to :data:`PRESET_REACH_M` with ``"raibert-clipped"``
        and ``"raibert-capped"`` (the preset's: the cap 0.25 m); 0 without a base."""
        if not self.residual:
            return 0.0
        state = TouchdownState(0.0, float(hip_speed_mps), 0.0, 0.0, 0.0, 0.0,
                               float(desired_speed_mps))  # fmt: skip
        x = self._rule.rule_m(state)
        if self.base != "raibert":
            x = _clip(x, *PRESET_REACH_M)
        return x

    def end_m(self, action: int, hip_speed_mps: float, desired_speed_mps: float) -> float:
        """The end position (m) action ``action`` places the foot at, with these speeds at the
        touchdown (its own without a base; with one, :meth:`base_end_m` plus the correction,
        clipped; with ``"raibert-capped"``, Raibert's rule clipped to -0.05 m .. the cap: the
        summed speed error left out)."""
        value = self.value_m(action)
        if not self.residual:
            return value
        if self.base == "raibert-capped":
            state = TouchdownState(0.0, float(hip_speed_mps), 0.0, 0.0, 0.0, 0.0,
                                   float(desired_speed_mps))  # fmt: skip
            return _clip(self._rule.rule_m(state), PRESET_REACH_M[0], value)
        return self._clip(self.base_end_m(hip_speed_mps, desired_speed_mps) + value)

    @property
    def n_actions(self) -> int:
        """The number of actions."""
        return len(self.end_positions_m) * len(self.swing_times_s)

    def swing(
        self,
        action: int,
        state: TouchdownState | None = None,
        base: RaibertPlacement | None = None,
    ) -> SwingParameters:
        """The swing of action ``action`` at the touchdown ``state``, with the walk's ``base``
        (:meth:`new_base`); only a residual set reads them, and needs them. Called once per
        touchdown: the base adds the step's speed error to its sum.

        Raises
        ------
        ValueError
            With a base and no ``state`` or ``base``.
        """
        i_end, i_time = divmod(int(action), len(self.swing_times_s))
        return self.swing_for(self.end_positions_m[i_end], self.swing_times_s[i_time], state, base)

    def swing_for(
        self,
        value_m: float,
        swing_time_s: float,
        state: TouchdownState | None = None,
        base: RaibertPlacement | None = None,
    ) -> SwingParameters:
        """:meth:`swing` of the numbers an action holds, its end position, correction or cap
        ``value_m`` (m) and its swing time (s), which need not be on the set's grid (a
        continuous agent's: :mod:`biped.tasks.gym_env`). Called once per touchdown, as
        :meth:`swing`.

        Raises
        ------
        ValueError
            With a base and no ``state`` or ``base``; with ``"raibert-capped"``, a cap not
            above the preset's low reach.
        """
        if not self.residual:
            return SwingParameters(value_m, swing_time_s)
        if state is None or base is None:
            raise ValueError(
                f"ActionSet.swing: with the action base {self.base!r} an action's end position "
                "depends on the touchdown state and the walk's summed speed error; pass the "
                "state and the walk's base (ActionSet.new_base())"
            )
        x = base.rule_m(state) + base.integral.update(state)
        if self.base == "raibert-capped":
            # The preset's own sum, clipped as the preset clips it, the cap for its high.
            if not PRESET_REACH_M[0] < value_m:
                raise ValueError(
                    f"ActionSet.swing: a reach cap must be above {PRESET_REACH_M[0]:g} m, "
                    f"got {value_m!r}"
                )
            return SwingParameters(_clip(x, PRESET_REACH_M[0], value_m), swing_time_s)
        if self.base == "raibert-clipped":
            x = _clip(x, base.min_end_m, base.max_end_m)
        x += value_m
        return SwingParameters(self._clip(x), swing_time_s)

    def _clip(self, x_m: float) -> float:
        return _clip(x_m, *self.reach_m)


def _clip(x_m: float, low: float, high: float) -> float:
    return low if x_m < low else high if x_m > high else x_m


class ConstantAction:
    """A placement policy that takes action ``action`` of ``actions`` at every touchdown: a
    constant end position, or with a base (a residual set) a constant correction of it.

    Parameters
    ----------
    actions : ActionSet
        The action set.
    action : int
        The index held.
    """

    def __init__(self, actions: ActionSet, action: int) -> None:
        if isinstance(action, bool) or not 0 <= int(action) < actions.n_actions:
            raise ValueError(
                f"ConstantAction.action must be in 0..{actions.n_actions - 1}, got {action!r}"
            )
        self.actions = actions
        self.action = int(action)
        self.base = actions.new_base()

    def reset(self) -> None:
        """A new walk: the base forgets its summed speed error."""
        if self.base is not None:
            self.base.reset()

    def choose(self, state: TouchdownState) -> SwingParameters:
        """The action's swing at this touchdown."""
        return self.actions.swing(self.action, state, self.base)


def make_action_set(
    mode: str,
    end_range_m: tuple[float, float, float],
    swing_time_range_s: tuple[float, float, float],
    fixed_end_m: float,
    fixed_swing_time_s: float,
    base: str = "none",
    correction_range_m: tuple[float, float, float] | None = None,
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
    base : str
        One of :data:`ACTION_BASES`. With ``"raibert"`` (learn mode ``"end-position"`` or
        ``"both"``) the end-position actions are the corrections of ``correction_range_m``
        (low, high, step; m), and ``end_range_m``'s low and high are the reach the end position
        is clipped to; with ``"both"`` each correction is paired with every swing time of
        ``swing_time_range_s`` (correction major), the base's rule unchanged by the swing time.
        With ``"raibert-capped"`` the end-position actions are the caps of ``end_range_m``'s
        grid (low, high, step; m, each above the preset's low reach -0.05 m), and
        ``correction_range_m`` is not read.
    """
    if mode not in LEARN_MODES:
        raise ValueError(f"learn must be one of {', '.join(LEARN_MODES)}; got {mode!r}")
    if base not in ACTION_BASES:
        raise ValueError(f"action_base must be one of {', '.join(ACTION_BASES)}; got {base!r}")
    if base != "none":
        if mode == "swing-time":
            raise ValueError(
                f"action_base {base!r} corrects the end position: learn must be 'end-position' "
                f"or 'both', got {mode!r}"
            )
        times = (
            grid("swing_time_range_s", *swing_time_range_s)
            if mode == "both"
            else (fixed_swing_time_s,)
        )
        if base == "raibert-capped":
            caps = grid("end_range_m", *end_range_m)
            if not caps[0] > PRESET_REACH_M[0]:
                raise ValueError(
                    f"end_range_m: with action_base 'raibert-capped' its grid is the reach caps, "
                    f"each above the preset's low reach {PRESET_REACH_M[0]:g} m; got "
                    f"{end_range_m!r}"
                )
            return ActionSet(caps, times, base, (PRESET_REACH_M[0], caps[-1]))
        if correction_range_m is None:
            raise ValueError(f"action_base {base!r} needs correction_range_m")
        corrections = grid("correction_range_m", *correction_range_m)
        return ActionSet(corrections, times, base, (end_range_m[0], end_range_m[1]))
    ends = grid("end_range_m", *end_range_m) if mode != "swing-time" else (fixed_end_m,)
    times = (
        grid("swing_time_range_s", *swing_time_range_s)
        if mode != "end-position"
        else (fixed_swing_time_s,)
    )
    return ActionSet(ends, times)
