"""Checks of parameter dataclasses, shared by every layer (this module stands on nothing).

Bad input gets a ``ValueError`` that names the class, the field and the rule.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Collection
from dataclasses import fields


def is_number(value: object) -> bool:
    """A finite real number (``True`` is an int to Python, but not a mass or a gain)."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(value)


def check_non_negative_fields(obj: object, positive: Collection[str] = ()) -> None:
    """Every field of the dataclass ``obj`` is a finite number >= 0; those in ``positive`` > 0.

    Raises
    ------
    ValueError
        Naming the first field that breaks its rule.
    """
    for f in fields(obj):  # type: ignore[arg-type]
        value = getattr(obj, f.name)
        strict = f.name in positive
        if not is_number(value) or value < 0.0 or (strict and value == 0.0):
            rule = "a positive" if strict else "a non-negative"
            raise ValueError(
                f"{type(obj).__name__}.{f.name} must be {rule} finite number, got {value!r}"
            )


#: Seeds are stored as int64 (checkpoints, NumPy); 2**63 and above cannot be saved.
MAX_SEED = 2**63 - 1

#: The longest simulated time a command or a run may ask for (s): an hour of walking is
#: 3.6 million control periods, and every longer figure has been a typo.
MAX_DURATION_S = 3600.0


def check_seed(value: object, name: str = "seed") -> int:
    """``value`` as a seed: an integer in [0, 2**63 - 1] (what a checkpoint's int64 holds).

    Raises
    ------
    ValueError
        Naming ``name`` and the allowed range.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 0:
        raise ValueError(f"{name} must be a non-negative integer, got {value!r}")
    if value > MAX_SEED:
        raise ValueError(f"{name} must be at most 2**63 - 1 = {MAX_SEED}, got {value}")
    return int(value)


def check_duration_s(value: object, name: str, max_s: float = MAX_DURATION_S) -> float:
    """``value`` as a duration: a finite number in (0, ``max_s``] seconds.

    Raises
    ------
    ValueError
        Naming ``name`` and the allowed range (inf and nan included).
    """
    if not is_number(value) or not 0.0 < value <= max_s:  # type: ignore[operator]
        raise ValueError(f"{name} must be in (0, {max_s:g}] s, got {value!r}")
    return float(value)  # type: ignore[arg-type]


def check_whole_number(value: object, name: str, low: int, high: int, note: str = "") -> int:
    """``value`` as an int, a whole number (not a bool) in [low, high] (``note`` follows the
    range in the message).

    Raises
    ------
    ValueError
        Naming ``name`` and the allowed range.
    """
    if isinstance(value, numbers.Integral) and not isinstance(value, bool) and low <= value <= high:
        return int(value)
    raise ValueError(f"{name} must be a whole number in [{low}, {high}]{note}, got {value!r}")


def check_in_range(value: object, name: str, low: float, high: float, unit: str = "") -> float:
    """``value`` as a finite number in [low, high] (``unit`` for the message).

    Raises
    ------
    ValueError
        Naming ``name`` and the allowed range.
    """
    if not is_number(value) or not low <= value <= high:  # type: ignore[operator]
        suffix = f" {unit}" if unit else ""
        raise ValueError(f"{name} must be in [{low:g}, {high:g}]{suffix}, got {value!r}")
    return float(value)  # type: ignore[arg-type]


def parse_speed_range(text: str | None, option: str) -> tuple[float, float] | None:
    """The (low, high) of a command-line ``option``'s ``LOW:HIGH`` in m/s (``--speed-command``,
    ``--speed-window``); None if not given."""
    if text is None:
        return None
    try:
        low, high = (float(x) for x in text.split(":"))
    except ValueError:
        raise ValueError(f"{option} must be LOW:HIGH in m/s, got {text!r}") from None
    return (low, high)
