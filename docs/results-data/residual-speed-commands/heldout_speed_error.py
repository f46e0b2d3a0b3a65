"""The per-step speed error of a speed-command study's policies on the held-out episodes.

Each policy walks the ``episodes`` held-out episodes of evaluation seed 0 one at a time (the
walks of ``biped evaluate``: :meth:`~biped.tasks.twrl.WalkingTask.run_episode` with the episode's
own generator, the commands drawn and changed within each walk as in learning); at every
touchdown but a walk's first it records ``|v_step - v_d|``, the step's mean hip speed against the
command, as the speed reward sees it. Raibert's rule, the capture point, with ``--constants``
every action of the action set held every step, then each seed's frozen agent under RUNS_DIR.

Usage (what wrote the JSON files beside it)::

    python heldout_speed_error.py RUNS_DIR/residual-speed-commands/VARIANT OUT.json 20 \\
        [STUDY] [--constants]

STUDY is the study whose config is walked (default ``residual-speed-commands``); OUT.json is
read first, and what it already holds is not walked again.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from biped.experiments.checkpoint import load_checkpoint
from biped.experiments.protocols import protocol_variants
from biped.tasks.evaluate import baseline_policy, episode_generator
from biped.tasks.twrl import WalkingTask, action_set


class Recording:
    """A placement policy that records each step's speed error and delegates the rest."""

    def __init__(self, inner) -> None:
        self.inner, self.errors = inner, []

    def __getattr__(self, name: str):
        return getattr(self.inner, name)

    def choose(self, state):
        if state.step_length_m != 0.0:
            self.errors.append(abs(state.step_mean_speed_mps - state.desired_speed_mps))
        return self.inner.choose(state)


def measure(task: WalkingTask, make, episodes: int) -> dict:
    """The mean step error over ``episodes`` walks of a new policy ``make()`` each."""
    errors, walked = [], 0
    for e in range(episodes):
        policy = Recording(make())
        episode = task.run_episode(policy, episode_generator(0, e))
        walked += episode.failure is None
        errors += policy.errors
    return {"mean_abs_step_error_mps": float(np.mean(errors)), "steps": len(errors),
            "walked": walked}  # fmt: skip


def main(argv: list[str]) -> int:
    runs, out, episodes = Path(argv[0]), Path(argv[1]), int(argv[2])
    study = next((a for a in argv[3:] if not a.startswith("--")), "residual-speed-commands")
    ((_, config),) = protocol_variants(study)
    task = WalkingTask(config)
    result = json.loads(out.read_text()) if out.exists() else {}
    names = ["raibert", "capture-point"]
    if "--constants" in argv:
        names += [f"action:{i}" for i in range(action_set(config).n_actions)]
    jobs = [(name, lambda name=name: baseline_policy(name, config)) for name in names]
    for run in sorted(runs.glob("seed-*")):
        learners = load_checkpoint(run / "checkpoint.npz").progress.learners
        jobs.append((run.name, lambda learners=learners: task.frozen_policy(learners)))
    for name, make in jobs:
        if name not in result:
            result[name] = measure(task, make, episodes)
            out.write_text(json.dumps(result, indent=1))
            print(name, result[name], flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
