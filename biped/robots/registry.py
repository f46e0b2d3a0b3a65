"""Robots by name, and parameter overrides given as text (``thigh_mass_kg=0.9``)."""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable

from biped.robots.build import build_robot
from biped.robots.robot import Robot
from biped.robots.specs import M2Spec, RobotSpec, SpringFlamingoSpec, vary

SPECS: dict[str, type] = {"spring-flamingo": SpringFlamingoSpec, "m2": M2Spec}


def robot_names() -> tuple[str, ...]:
    """Names accepted by :func:`get_spec` and the ``biped`` command."""
    return tuple(SPECS)


def get_spec(name: str, **changes: float) -> RobotSpec:
    """The default spec of robot ``name``, with ``changes`` applied.

    Raises
    ------
    ValueError
        For an unknown robot name, an unknown parameter or an invalid value.
    """
    if name not in SPECS:
        raise ValueError(f"unknown robot {name!r}; known robots: {', '.join(SPECS)}")
    return vary(SPECS[name](), **changes)


def parse_params(spec: RobotSpec, assignments: Iterable[str]) -> dict[str, object]:
    """Parse ``NAME=VALUE`` strings into typed changes for ``spec``.

    A scalar field takes one number; an inertia field takes three, comma-separated.

    Raises
    ------
    ValueError
        For text not of the form ``NAME=VALUE``, an unknown name, a name given twice (which of
        the two was meant is not for us to guess), or a value that is not a number (or three).
    """
    kinds = {f.name: getattr(spec, f.name) for f in dataclasses.fields(spec)}
    changes: dict[str, object] = {}
    for text in assignments:
        name, sep, raw = text.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ValueError(f"parameter {text!r} is not of the form NAME=VALUE")
        if name not in kinds or name == "name":
            known = ", ".join(sorted(k for k in kinds if k != "name"))
            raise ValueError(f"{type(spec).__name__} has no parameter {name!r}; known: {known}")
        if name in changes:
            raise ValueError(f"parameter {name} is given twice; give each parameter once")
        try:
            if isinstance(kinds[name], tuple):
                value: object = tuple(float(x) for x in raw.split(","))
                if len(value) != 3:  # type: ignore[arg-type]
                    raise ValueError
            else:
                value = float(raw)
        except ValueError:
            shape = (
                "three comma-separated numbers" if isinstance(kinds[name], tuple) else "a number"
            )
            raise ValueError(f"parameter {name}: {raw!r} is not {shape}") from None
        changes[name] = value
    return changes


def merge_params(base: Iterable[str], overrides: Iterable[str]) -> tuple[str, ...]:
    """``NAME=VALUE`` changes ``base`` with ``overrides``, which win by name (in their order).

    Raises
    ------
    ValueError
        If ``overrides`` names one parameter twice (which one was meant is not for us to guess).
    """
    overrides = tuple(overrides)
    seen: set[str] = set()
    for text in overrides:
        name = text.partition("=")[0].strip()
        if name in seen:
            raise ValueError(f"parameter {name} is given twice; give each parameter once")
        seen.add(name)
    kept = tuple(p for p in base if p.partition("=")[0].strip() not in seen)
    return (*kept, *overrides)


def make_robot(name: str, params: Iterable[str] = ()) -> Robot:
    """Build robot ``name`` with ``NAME=VALUE`` parameter overrides."""
    spec = get_spec(name)
    return build_robot(vary(spec, **parse_params(spec, params)))
