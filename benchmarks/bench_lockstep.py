"""Speed of lockstep learning and of the vector env, as ratios against the serial path.

Prints JSON ``{"benchmark": "lockstep", "rows": [...]}``:

- ``learning`` rows (Spring Flamingo, random starts, ``--walk-s`` to succeed, at most
  ``--trials`` trials): ``--seeds`` seeds learned one after the other by ``learn`` (the serial
  path, the single simulator), then in one lockstep of as many slots on a stack of single
  simulators and on the batch simulator (``learn_lockstep``); per path ``wall_s``, ``cpu_s``
  (this process's CPU time: steadier on a loaded machine), ``sim_s`` (the runs' walking),
  ``speedup`` and ``speedup_cpu`` over the serial path, and for the stack whether its runs are
  the serial runs trial for trial (``same_as_serial``).
- ``vector-env`` rows: ``--envs`` envs of ``FootPlacementVectorEnv`` on the batch stepping
  ``--env-steps`` steps of a fixed swing (0.12 m ahead, a walk), against one
  ``FootPlacementEnv`` stepping as many steps in all: env steps per wall and CPU second, and
  ``speedup``.

Run: ``python benchmarks/bench_lockstep.py [--seeds 8] [--trials 6] [--walk-s 3]
[--envs 8] [--env-steps 10]``. Numbers from a loaded machine scatter; rerun idle.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from biped.tasks.batch_walk import learn_lockstep
from biped.tasks.gym_env import FootPlacementEnv
from biped.tasks.gym_vector_env import FootPlacementVectorEnv
from biped.tasks.twrl import WalkingTask, learn, new_progress
from biped.tasks.twrl_config import TWRLConfig


def _timed(run):
    wall, cpu = time.perf_counter(), time.process_time()
    out = run()
    return out, time.perf_counter() - wall, time.process_time() - cpu


def _records(progress) -> list:
    return [(r.walk_s, r.failure, r.steps) for r in progress.records]


def learning_row(args: argparse.Namespace) -> dict:
    """The serial path against lockstep on a stack and on the batch (see the module)."""
    config = TWRLConfig(random_start=True, success_walk_s=args.walk_s, max_trials=args.trials)
    task = WalkingTask(config)
    seeds = range(args.seeds)
    learn_lockstep(task, [new_progress(config, 0)])  # compile (or load) the batch's kernels
    serial, wall, cpu = _timed(lambda: [learn(task, new_progress(config, s)) for s in seeds])
    row = {
        "kind": "learning",
        "seeds": args.seeds,
        "sim_s": sum(p.sim_s for p in serial),
        "serial": {"wall_s": wall, "cpu_s": cpu},
    }
    for physics in ("stack", "batch"):
        runs, w, c = _timed(
            lambda physics=physics: learn_lockstep(
                task, [new_progress(config, s) for s in seeds], physics=physics
            )
        )
        row[physics] = {
            "wall_s": w,
            "cpu_s": c,
            "sim_s": sum(p.sim_s for p in runs),
            "speedup": wall / w,
            "speedup_cpu": cpu / c,
        }
        if physics == "stack":
            row[physics]["same_as_serial"] = all(
                _records(a) == _records(b) for a, b in zip(runs, serial, strict=True)
            )
    return row


def vector_env_row(args: argparse.Namespace) -> dict:
    """N envs on the batch against one env stepping as many steps (see the module)."""
    n, steps = args.envs, args.env_steps
    swing = np.array([0.12])
    vector = FootPlacementVectorEnv(n)
    vector.reset(seed=0)
    vector.step(np.tile(swing, (n, 1)))  # compile (or load) the kernels

    def batched() -> None:
        vector.reset(seed=0)
        for _ in range(steps):
            vector.step(np.tile(swing, (n, 1)))

    single = FootPlacementEnv()

    def alone() -> None:
        for i in range(n):
            single.reset(seed=i)
            for _ in range(steps):
                *_, terminated, truncated, _ = single.step(swing)
                if terminated or truncated:
                    single.reset()

    _, wall_1, cpu_1 = _timed(alone)
    _, wall_n, cpu_n = _timed(batched)
    total = n * steps
    return {
        "kind": "vector-env",
        "envs": n,
        "env_steps": total,
        "single_steps_per_s": total / wall_1,
        "vector_steps_per_s": total / wall_n,
        "speedup": wall_1 / wall_n,
        "speedup_cpu": cpu_1 / cpu_n,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=8)
    parser.add_argument("--trials", type=int, default=6)
    parser.add_argument("--walk-s", type=float, default=3.0)
    parser.add_argument("--envs", type=int, default=8)
    parser.add_argument("--env-steps", type=int, default=10)
    args = parser.parse_args(argv)
    rows = [learning_row(args), vector_env_row(args)]
    print(json.dumps({"benchmark": "lockstep", "rows": rows}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
