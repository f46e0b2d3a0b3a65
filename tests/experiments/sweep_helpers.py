"""What the sweep tests share: small configs, and summaries compared without their wall times."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from biped.experiments.files import read_json
from biped.learning import load_npz
from biped.tasks.twrl_config import TWRLConfig

#: Fixed start without the ankle control, 2 s to succeed: runs of a few trials, some failing.
SHORT = TWRLConfig(ankle_control=False, success_walk_s=2.0, max_trials=11)
#: Runs of several trials (5 s to succeed), long enough to be cut short mid-run.
LONGER = TWRLConfig(ankle_control=False, success_walk_s=5.0, max_trials=6)


def without_wall_times(data: object) -> object:
    """``data`` with every ``wall_s*`` entry left out: the only thing that differs between runs."""
    if isinstance(data, dict):
        return {k: without_wall_times(v) for k, v in data.items() if not k.startswith("wall_s")}
    if isinstance(data, list):
        return [without_wall_times(v) for v in data]
    return data


def run_files(root: Path) -> dict[str, object]:
    """Every run directory's summary, trials and checkpoint under ``root``, wall times apart."""
    found = {}
    for run in sorted(root.glob("*/*/seed-*")):
        name = run.relative_to(root).as_posix()
        checkpoint = load_npz(run / "checkpoint.npz")
        checkpoint.pop("wall_s")
        found[name] = (
            without_wall_times(read_json(run / "summary.json")),
            (run / "trials.csv").read_text(),
            {k: np.asarray(v).tolist() for k, v in sorted(checkpoint.items())},
        )
    return found
