"""A learning run's whole state in one .npz file: the agent, the generator, the trials so far.

Written after every trial (atomically, through :func:`biped.learning.save_npz`), so a run that
is interrupted resumes from its last trial and ends exactly as an uninterrupted run: the learner
(weights, configuration, update count), the generator's ``bit_generator.state``, the per-trial
records, the touchdown states visited and the config are all there. The learner's arrays carry
the prefix ``learner.``, so :meth:`biped.learning.QLearner.from_state_dict` reads them back
unchanged; a 3D robot's second (frontal) agent, when it has one, carries ``frontal_learner.``.
"""

from __future__ import annotations

import dataclasses
import json
import os
from pathlib import Path

import numpy as np

from biped.learning import QLearner, load_npz, save_npz
from biped.learning.io import with_prefix, without_prefix
from biped.tasks.twrl import Progress, TrialRecord
from biped.tasks.twrl_config import TWRLConfig
from biped.validation import check_seed

CHECKPOINT_FORMAT = "biped.experiments.checkpoint/1"

_RECORD_FIELDS = [f.name for f in dataclasses.fields(TrialRecord)]


def _generator_from_state(state: dict) -> np.random.Generator:
    if not isinstance(state, dict):
        raise ValueError(f"checkpoint: the generator's state is not a mapping: {state!r:.60}")
    name = state.get("bit_generator")
    bit_generator_class = getattr(np.random, str(name), None)
    if not (
        isinstance(bit_generator_class, type)
        and issubclass(bit_generator_class, np.random.BitGenerator)
    ):
        raise ValueError(f"checkpoint: unknown bit generator {name!r}")
    bit_generator = bit_generator_class()
    bit_generator.state = state
    return np.random.Generator(bit_generator)


def checkpoint_arrays(
    progress: Progress, config: TWRLConfig, seed: int, wall_s: float
) -> dict[str, np.ndarray]:
    """Every array of a checkpoint (see the module)."""
    arrays = with_prefix("learner", progress.learner.state_dict())
    if progress.frontal_learner is not None:
        arrays.update(with_prefix("frontal_learner", progress.frontal_learner.state_dict()))
    arrays["format"] = np.array(CHECKPOINT_FORMAT)
    arrays["config"] = np.array(json.dumps(config.to_dict()))
    arrays["seed"] = np.array(seed, dtype=np.int64)
    arrays["rng_state"] = np.array(json.dumps(progress.rng.bit_generator.state))
    arrays["trial"] = np.array(progress.trials, dtype=np.int64)
    arrays["wall_s"] = np.array(wall_s, dtype=np.float64)
    arrays["touchdown_states"] = progress.visited_states()
    for name in _RECORD_FIELDS:
        values = [getattr(r, name) for r in progress.records]
        dtype = str if name in ("failure", "reason") else None
        arrays[f"records.{name}"] = np.array(values, dtype=dtype)
    return arrays


def save_checkpoint(
    path: str | os.PathLike[str],
    progress: Progress,
    config: TWRLConfig,
    seed: int,
    wall_s: float = 0.0,
) -> Path:
    """Write the checkpoint of ``progress`` to ``path``, atomically."""
    return save_npz(path, checkpoint_arrays(progress, config, seed, wall_s))


@dataclasses.dataclass
class Checkpoint:
    """What a checkpoint holds.

    Attributes
    ----------
    progress : Progress
        Learner, generator and records, ready to continue.
    config : TWRLConfig
        The run's configuration.
    seed : int
        The run's seed.
    wall_s : float
        Wall time spent on the run so far (s).
    """

    progress: Progress
    config: TWRLConfig
    seed: int
    wall_s: float


def _records(arrays: dict[str, np.ndarray], n: int) -> list[TrialRecord]:
    columns = {name: arrays[f"records.{name}"].tolist() for name in _RECORD_FIELDS}
    if any(len(column) != n for column in columns.values()):
        raise ValueError("checkpoint: the records do not match the trial counter")
    return [TrialRecord(**{name: columns[name][i] for name in _RECORD_FIELDS}) for i in range(n)]


def load_checkpoint(path: str | os.PathLike[str]) -> Checkpoint:
    """Read a checkpoint written by :func:`save_checkpoint`.

    Raises
    ------
    ValueError
        Naming the file, if it is not a complete checkpoint of this format (empty, truncated,
        another program's .npz, arrays that do not fit together). Nothing is unpickled.
    OSError
        If the file cannot be read at all.
    """
    arrays = load_npz(path)
    if "format" not in arrays or str(arrays["format"]) != CHECKPOINT_FORMAT:
        raise ValueError(f"{path}: not a checkpoint of format {CHECKPOINT_FORMAT!r}")
    try:
        learner = QLearner.from_state_dict(without_prefix("learner", arrays))
        frontal = None
        if any(key.startswith("frontal_learner.") for key in arrays):
            frontal = QLearner.from_state_dict(without_prefix("frontal_learner", arrays))
        rng = _generator_from_state(json.loads(str(arrays["rng_state"])))
        records = _records(arrays, int(arrays["trial"]))
        visited = list(arrays["touchdown_states"]) if "touchdown_states" in arrays else []
        config = TWRLConfig.from_dict(json.loads(str(arrays["config"])))
        seed = check_seed(int(arrays["seed"]), "seed")
        wall_s = float(arrays["wall_s"])
    except KeyError as err:
        raise ValueError(f"{path}: not a complete checkpoint: no array {err}") from None
    except (TypeError, ValueError, IndexError, AttributeError, OverflowError) as err:
        raise ValueError(f"{path}: not a valid checkpoint: {err}") from None
    return Checkpoint(
        progress=Progress(learner, rng, records, visited, frontal),
        config=config,
        seed=seed,
        wall_s=wall_s,
    )
