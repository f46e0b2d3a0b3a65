"""Sweep files (``biped sweep SPEC.toml``): a base config, its variants, the seeds.

A sweep file is TOML::

    # Three ankle gains times two CMAC tilings, ten seeds each.
    name = "ankle-gain"            # the sweep's directory under --out (default: the file's stem)
    seeds = 10                     # seeds 0..9, or a list of seeds: [0, 4, 7]
    episodes = 20                  # held-out episodes of each agent and baseline (0: none)
    evaluation_seed = 0            # the held-out episodes' seed
    base = "../configs/fig4_ankle_control.toml"   # a `biped learn --config` file, or a table:

    [base]                         # the fields of TWRLConfig, as in a `biped learn --config` file
    max_trials = 100

    [grid]                         # every combination of these values, in this order
    ankle_gain_nms_per_m = [20.0, 40.0, 80.0]
    cmac_tilings = [4, 8]

``lockstep = N`` (default 1: each seed alone) learns each variant's seeds in groups of N, each
group's trials walked together in N slots (:mod:`biped.experiments.lockstep`), on
``lockstep_physics = "stack"`` (single simulators: every run bit for bit the run alone; the
default) or ``"batch"`` (the batch simulator: every run its seed's alone on the batch).

Instead of ``[grid]``, ``protocol = "ankle"`` takes the variants of a named protocol
(:mod:`biped.experiments.protocols`) on the base config; its directory is then the protocol's
name, as the results page (:mod:`biped.experiments.report`) expects. A base file's ``seed`` is
ignored: the sweep's ``seeds`` set the seeds. Every key is checked before any work: an unknown
key, a value of the wrong type or out of range is a ``ValueError`` that names the file and the
key.
"""

from __future__ import annotations

import dataclasses
import itertools
import os
from collections.abc import Sequence
from pathlib import Path

from biped.experiments.config_file import (
    _toml_value,
    config_from_mapping,
    read_config_file,
    read_toml,
)
from biped.experiments.lockstep import LOCKSTEP_PHYSICS
from biped.experiments.protocols import M2_STUDIES, _slug, protocol_variants
from biped.experiments.seeds import MAX_LOCKSTEP
from biped.tasks.twrl_config import TWRLConfig
from biped.validation import check_seed, check_whole_number

#: The keys of a sweep file.
SPEC_KEYS = (
    "name", "seeds", "episodes", "evaluation_seed", "base", "protocol", "grid", "lockstep",
    "lockstep_physics",
)  # fmt: skip
#: Held-out episodes of each agent and baseline when a sweep file gives none (as the protocols).
DEFAULT_EPISODES = 20
#: Seeds 0..N-1 when a sweep file gives none (as the results page).
DEFAULT_SEEDS = 10
#: The most seeds a sweep's count may ask for (a list may name larger seeds).
MAX_SEEDS = 1_000_000


@dataclasses.dataclass(frozen=True)
class SweepSpec:
    """What one sweep runs.

    Attributes
    ----------
    name : str
        Its directory under the output directory.
    variants : tuple of (str, str, TWRLConfig)
        Each variant's label, directory name (unique) and config.
    seeds : tuple of int
        Every variant runs once per seed.
    episodes : int or None
        Held-out episodes of each agent and baseline; None: no evaluation.
    evaluation_seed : int
        The held-out episodes' seed.
    lockstep : int
        1: each seed's run alone; N > 1: a variant's seeds in groups of N, each group's runs
        learning in lockstep slots (:mod:`biped.experiments.lockstep`).
    lockstep_physics : str
        The slots' physics, ``"stack"`` or ``"batch"`` (with ``lockstep`` > 1).
    """

    name: str
    variants: tuple[tuple[str, str, TWRLConfig], ...]
    seeds: tuple[int, ...]
    episodes: int | None = DEFAULT_EPISODES
    evaluation_seed: int = 0
    lockstep: int = 1
    lockstep_physics: str = "stack"


def protocol_spec(
    protocol: str,
    seeds: Sequence[int] = range(DEFAULT_SEEDS),
    episodes: int | None = DEFAULT_EPISODES,
    evaluation_seed: int = 0,
    base: TWRLConfig | None = None,
    lockstep: int = 1,
    lockstep_physics: str = "stack",
) -> SweepSpec:
    """The sweep of a named protocol, as :func:`~biped.experiments.protocols.run_protocol` runs."""
    if protocol in M2_STUDIES and episodes is not None:
        raise ValueError(
            f"--protocol {protocol} is M2's: give --no-evaluation (its held-out evaluation is "
            "`biped evaluate`, not the planar baselines)"
        )
    variants = tuple((label, _slug(label), c) for label, c in protocol_variants(protocol, base))
    return check_spec(
        SweepSpec(
            protocol, variants, tuple(seeds), episodes, evaluation_seed, lockstep,
            lockstep_physics,
        ),
        "--protocol",
    )  # fmt: skip


def read_sweep_spec(path: str | os.PathLike[str]) -> SweepSpec:
    """The sweep of a sweep file (see the module).

    Raises
    ------
    ValueError
        If the file is missing or not TOML, or a key is unknown or invalid (named).
    """
    path = Path(path)
    data = read_toml(path, "sweep file")
    return spec_from_mapping(data, source=str(path), stem=path.stem, folder=path.parent)


def spec_from_mapping(
    data: dict, source: str = "sweep", stem: str = "sweep", folder: Path | None = None
) -> SweepSpec:
    """The sweep of an already parsed mapping (see :func:`read_sweep_spec`).

    ``folder`` is where a ``base`` file's relative path starts (the sweep file's folder).
    """
    unknown = sorted(set(data) - set(SPEC_KEYS))
    if unknown:
        raise ValueError(
            f"{source}: unknown key {', '.join(map(repr, unknown))}; "
            f"known keys: {', '.join(SPEC_KEYS)}"
        )
    base = _base(data.get("base", {}), source, folder if folder is not None else Path("."))
    if ("protocol" in data) == ("grid" in data):
        raise ValueError(f"{source}: give exactly one of 'protocol' (a name) and a [grid] table")
    if "protocol" in data:
        protocol = data["protocol"]
        if not isinstance(protocol, str):
            raise ValueError(f"{source}: protocol must be a protocol's name, got {protocol!r}")
        try:
            variants = protocol_variants(protocol, base)
        except ValueError as err:
            raise ValueError(f"{source}: {err}") from None
        name = data.get("name", protocol)
        labelled = tuple((label, _slug(label), c) for label, c in variants)
    else:
        labelled = _grid(data["grid"], base, source)
        name = data.get("name", stem)
    episodes = data.get("episodes", DEFAULT_EPISODES)
    _check_int(episodes, f"{source}: episodes", 0)
    spec = SweepSpec(
        name=name,
        variants=labelled,
        seeds=_seeds(data.get("seeds", DEFAULT_SEEDS), source),
        episodes=episodes or None,
        evaluation_seed=data.get("evaluation_seed", 0),
        lockstep=data.get("lockstep", 1),
        lockstep_physics=data.get("lockstep_physics", "stack"),
    )
    return check_spec(spec, source)


def _check_int(value: object, what: str, low: int) -> None:
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        raise ValueError(f"{what} must be an integer >= {low}, got {value!r}")


def check_spec(spec: SweepSpec, source: str) -> SweepSpec:
    """``spec`` if every field is valid (``source`` names where it came from in the message).

    Raises
    ------
    ValueError
        Naming the field and the allowed values.
    """
    if not isinstance(spec.name, str) or _slug(spec.name) != spec.name or not spec.name:
        raise ValueError(
            f"{source}: name must be a directory name of lower-case letters, digits and '-', "
            f"got {spec.name!r}"
        )
    if spec.episodes is not None:
        _check_int(spec.episodes, f"{source}: episodes", 1)
    check_seed(spec.evaluation_seed, f"{source}: evaluation_seed")
    if not spec.seeds:
        raise ValueError(f"{source}: seeds must not be empty")
    for seed in spec.seeds:
        check_seed(seed, f"{source}: every seed")
    if len(set(spec.seeds)) != len(spec.seeds):
        raise ValueError(f"{source}: seeds must be distinct, got {list(spec.seeds)}")
    check_whole_number(spec.lockstep, f"{source}: lockstep", 1, MAX_LOCKSTEP)
    if spec.lockstep_physics not in LOCKSTEP_PHYSICS:
        raise ValueError(
            f"{source}: lockstep_physics must be one of {', '.join(LOCKSTEP_PHYSICS)}, got "
            f"{spec.lockstep_physics!r}"
        )
    if spec.lockstep > 1 and any(c.engine != "ours" for _, _, c in spec.variants):
        raise ValueError(f"{source}: lockstep walks on engine 'ours' only (not mujoco)")
    return spec


def _seeds(value: object, source: str) -> tuple[int, ...]:
    if isinstance(value, list):
        return tuple(value)
    _check_int(value, f"{source}: seeds (a count, or a list of seeds)", 1)
    if value > MAX_SEEDS:
        raise ValueError(f"{source}: seeds must be at most {MAX_SEEDS} runs, got {value}")
    return tuple(range(value))


def _base(value: object, source: str, folder: Path) -> TWRLConfig:
    if isinstance(value, str):
        path = Path(value) if Path(value).is_absolute() else folder / value
        try:
            return read_config_file(path)[0]
        except ValueError as err:
            raise ValueError(f"{source}: base: {err}") from None
    if not isinstance(value, dict):
        raise ValueError(f"{source}: base must be a config file's path or a [base] table")
    if "seed" in value:
        raise ValueError(f"{source}: base.seed: the sweep's 'seeds' key sets the seeds")
    return config_from_mapping(value, source=f"{source}: [base]")[0]


def _grid(grid: object, base: TWRLConfig, source: str) -> tuple[tuple[str, str, TWRLConfig], ...]:
    if not isinstance(grid, dict) or not grid:
        raise ValueError(f"{source}: grid must be a table of config keys, each a list of values")
    names = {f.name for f in dataclasses.fields(TWRLConfig)}
    for key, values in grid.items():
        if key not in names:
            raise ValueError(
                f"{source}: grid.{key} is not a config key; known keys: {', '.join(sorted(names))}"
            )
        if not isinstance(values, list) or not values:
            raise ValueError(f"{source}: grid.{key} must be a non-empty list of values")
    variants = []
    dirs: set[str] = set()
    for combination in itertools.product(*grid.values()):
        changes = dict(zip(grid, combination, strict=True))
        label = ", ".join(f"{k}={_toml_value(v)}" for k, v in changes.items())
        try:
            config = base.replace(**changes)
        except (TypeError, ValueError) as err:
            raise ValueError(f"{source}: grid ({label}): {err}") from None
        folder = _slug(label)
        if folder in dirs:  # two labels that differ only in punctuation (a minus sign)
            folder = f"{folder}-{len(variants)}"
        dirs.add(folder)
        variants.append((label, folder, config))
    return tuple(variants)
