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
    return (
        isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(value)
    )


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
