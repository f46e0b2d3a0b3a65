"""Speed of many robots stepped at once, as ratios against baselines measured in the same run.

Prints JSON ``{"benchmark": "batch", "rows": [...]}``, one row per (kind, robot, N). Each row
kind is one function ``<kind>_row(robot, n_robots, args) -> dict`` listed in :data:`ROW_KINDS`;
a new kind (the closed loop: physics and controller) is one more function and one more entry.

``physics`` rows: each robot standing under a posture hold whose torques over ``--periods``
control periods are recorded once (``bench_dynamics.OurStanding``) and replayed, so a block
times the steps alone. Fields:

- ``us_per_robot_step``: one physics step of one robot in the batch (the batch's time over a
  block divided by N and by the physics steps), for each ABA engine of the batch
  (``"numba"``, ``"pinocchio"``: ``pin.abaInParallel``), on ``--threads`` threads;
- ``us_per_step``: the single :class:`~biped.dynamics.Simulator` replaying the same torques;
- ``floor_us_per_step``: one ``pin.aba`` plus one ``pin.integrate`` from Python;
- ``speedup``: ``us_per_step / us_per_robot_step`` (medians over alternating blocks, so the
  load of a shared machine falls on all alike), and ``single_ratio_to_floor``;
- the same in the thread's CPU time (``cpu_us_per_robot_step``, ``speedup_cpu``, ...), which
  leaves out the time the process waited for a core: steadier on a loaded machine (with
  ``--threads`` > 1 it misses the other threads' work).

``closed-loop`` rows: N episodes of ``--walk-s`` (the default task's fixed start, Raibert's
rule) walked in lockstep by :class:`~biped.tasks.batch_walk.BatchEpisodes` (the batch
simulator and the batched Turkey Walking tick, the failure checks included), against one
episode walked alone by ``WalkingTask.run_episode`` (the median of ``--single-repeats`` walks
in each block): ``us_per_robot_step`` and ``us_per_step`` per physics step of one robot,
``floor_us_per_step`` as above, ``speedup`` (median over ``--loop-blocks`` interleaved blocks,
with its range), and the same in CPU time (``cpu_us_per_robot_step``, ``cpu_us_per_step``,
``speedup_cpu``). Then ``biped evaluate``'s 20 episodes of 100 s on 2
processes, unbatched and batched: ``evaluate_20_episodes_wall_s``,
``evaluate_20_episodes_batched_wall_s`` (and whether the two walked the same episodes).

Run: ``python benchmarks/bench_batch.py [--blocks N] [--periods N] [--sizes 1,8,32,128]
[--kinds physics,closed-loop] [--threads 1] [--walk-s 1] [--loop-blocks 5]
[--single-repeats 5] [--evaluate-batch 32]``. Numbers
from a loaded machine scatter; rerun idle.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Callable

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from bench_dynamics import STEPS_PER_CALL, OurStanding, time_floor  # noqa: E402

from biped.dynamics import DEFAULT_DT_S, BatchSimulator  # noqa: E402
from biped.experiments.evaluate_command import DEFAULT_BATCH  # noqa: E402
from biped.robots import Robot, make_robot  # noqa: E402
from biped.tasks.batch_walk import BatchEpisodes, EpisodeJob  # noqa: E402
from biped.tasks.evaluate import baseline_policy, evaluate  # noqa: E402
from biped.tasks.twrl import WalkingTask  # noqa: E402
from biped.tasks.twrl_config import TWRLConfig, task_defaults  # noqa: E402

ROBOTS = ("spring-flamingo", "m2")
ABA_ENGINES = ("numba", "pinocchio")


class BatchStanding:
    """N robots of a batch, each standing from the single bench's start state under its
    recorded torques; times only ``BatchSimulator.step``."""

    def __init__(self, ours: OurStanding, n_robots: int, aba: str, threads: int) -> None:
        self.ours = ours
        self.batch = BatchSimulator(
            ours.robot,
            n_robots,
            dt_s=DEFAULT_DT_S,
            control_period_s=DEFAULT_DT_S * STEPS_PER_CALL,
            aba=aba,
            threads=threads,
        )
        self.torques = [np.ascontiguousarray(np.tile(t, (n_robots, 1))) for t in ours.torques]
        self.run()  # compile and warm up

    def run(self) -> tuple[float, float]:
        """Microseconds per robot per physics step over the recorded periods, wall and CPU."""
        batch = self.batch
        for slot in range(batch.n_robots):
            batch.reset(slot, *self.ours.start)
        step, torques = batch.step, self.torques
        t0, c0 = time.perf_counter(), time.thread_time()
        for tau in torques:
            step(tau)
        wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
        steps = len(torques) * STEPS_PER_CALL * batch.n_robots
        return wall / steps * 1e6, cpu / steps * 1e6


def _median(values: list[float]) -> float:
    return round(float(np.median(values)), 3)


def physics_row(robot: Robot, n_robots: int, args: argparse.Namespace) -> dict:
    """Physics alone: the batch per robot step against the single simulator and the floor."""
    ours = OurStanding(robot, args.periods)
    batches = {aba: BatchStanding(ours, n_robots, aba, args.threads) for aba in ABA_ENGINES}
    names = ("single", "floor", *ABA_ENGINES)
    times: dict[str, list[float]] = {name: [] for name in names}
    cpu: dict[str, list[float]] = {name: [] for name in names}
    q, v = ours.start[0], ours.start[1]
    for _ in range(args.blocks):
        timed = {
            "single": ours.run(),
            "floor": time_floor(robot, q, v, args.periods * STEPS_PER_CALL),
            **{aba: batch.run() for aba, batch in batches.items()},
        }
        for name, (wall_us, cpu_us) in timed.items():
            times[name].append(wall_us)
            cpu[name].append(cpu_us)
    single = np.array(times["single"])
    single_cpu = np.array(cpu["single"])
    return {
        "kind": "physics",
        "robot": robot.name,
        "n_robots": n_robots,
        "threads": args.threads,
        "us_per_robot_step": {a: _median(times[a]) for a in ABA_ENGINES},
        "us_per_step": _median(times["single"]),
        "floor_us_per_step": _median(times["floor"]),
        "speedup": {a: _median(single / np.array(times[a])) for a in ABA_ENGINES},
        "single_ratio_to_floor": _median(single / np.array(times["floor"])),
        "cpu_us_per_robot_step": {a: _median(cpu[a]) for a in ABA_ENGINES},
        "cpu_us_per_step": _median(cpu["single"]),
        "floor_cpu_us_per_step": _median(cpu["floor"]),
        "speedup_cpu": {a: _median(single_cpu / np.array(cpu[a])) for a in ABA_ENGINES},
        "single_ratio_to_floor_cpu": _median(single_cpu / np.array(cpu["floor"])),
    }


#: The closed loop's walk: the default task's fixed start, Raibert's rule (walks both robots).
CLOSED_LOOP_POLICY = "raibert"


def _closed_loop_task(robot: Robot, walk_s: float) -> WalkingTask:
    return WalkingTask(task_defaults(robot.name).replace(success_walk_s=walk_s))


def closed_loop_row(robot: Robot, n_robots: int, args: argparse.Namespace) -> dict:
    """The closed loop, physics and controller: N episodes of ``--walk-s`` in lockstep
    (:class:`~biped.tasks.batch_walk.BatchEpisodes`) against one episode walked alone
    (:meth:`~biped.tasks.twrl.WalkingTask.run_episode`), per robot and physics step.

    The single baseline is measured robustly, in the same process as the batch: each of
    ``--loop-blocks`` blocks walks ``--single-repeats`` single episodes, then the batch, then
    the floor, and keeps the median of the single walks; the speedup is the median over the
    blocks of (the block's single median / its batch), so the load of a shared machine falls
    on both alike. The same in the thread's CPU time (``cpu_*``, ``speedup_cpu``), steadier on
    a loaded machine; ``speedup_range`` the least and the most of the blocks' ratios."""
    task = _closed_loop_task(robot, args.walk_s)
    policy = baseline_policy(CLOSED_LOOP_POLICY, task.config)
    steps = int(round(args.walk_s / task.sim.dt_s))
    episodes = BatchEpisodes(task, n_robots)

    def batched() -> tuple[float, float]:
        jobs = [EpisodeJob(i, policy, np.random.default_rng(0)) for i in range(n_robots)]
        t0, c0 = time.perf_counter(), time.thread_time()
        done = episodes.run(jobs)
        wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
        if any(e.failure is not None for e in done.values()):
            raise RuntimeError(f"{robot.name}: a closed-loop episode fell; the timing is off")
        return wall / (n_robots * steps) * 1e6, cpu / (n_robots * steps) * 1e6

    def single() -> tuple[float, float]:
        t0, c0 = time.perf_counter(), time.thread_time()
        task.run_episode(policy, np.random.default_rng(0))
        wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
        return wall / steps * 1e6, cpu / steps * 1e6

    batched(), single()  # compile and warm up
    start = task.start(np.random.default_rng(0))
    names = ("batched", "single", "floor")
    times: dict[str, list[float]] = {name: [] for name in names}
    cpu: dict[str, list[float]] = {name: [] for name in names}
    for _ in range(args.loop_blocks):
        singles = np.array([single() for _ in range(args.single_repeats)])
        timed = {
            "single": tuple(np.median(singles, axis=0)),
            "batched": batched(),
            "floor": time_floor(robot, start.q, start.v, steps),
        }
        for name, (wall_us, cpu_us) in timed.items():
            times[name].append(wall_us)
            cpu[name].append(cpu_us)
    ratio = np.array(times["single"]) / np.array(times["batched"])
    ratio_cpu = np.array(cpu["single"]) / np.array(cpu["batched"])
    return {
        "kind": "closed-loop",
        "robot": robot.name,
        "n_robots": n_robots,
        "walk_s": args.walk_s,
        "blocks": args.loop_blocks,
        "single_repeats": args.single_repeats,
        "us_per_robot_step": _median(times["batched"]),
        "us_per_step": _median(times["single"]),
        "floor_us_per_step": _median(times["floor"]),
        "speedup": _median(list(ratio)),
        "speedup_range": [round(float(ratio.min()), 3), round(float(ratio.max()), 3)],
        "single_ratio_to_floor": _median(list(np.array(times["single"]) / times["floor"])),
        "cpu_us_per_robot_step": _median(cpu["batched"]),
        "cpu_us_per_step": _median(cpu["single"]),
        "speedup_cpu": _median(list(ratio_cpu)),
        "speedup_cpu_range": [round(float(ratio_cpu.min()), 3), round(float(ratio_cpu.max()), 3)],
    }


#: The timed evaluation: ``biped evaluate`` of 20 episodes of 100 s, Raibert's rule from random
#: starts, evaluation seed 0, on 2 processes (bench_learning's), unbatched and batched.
EVALUATION_WORKERS = 2


def evaluation_figures(batch: int) -> dict:
    """Wall seconds of the timed evaluation unbatched and in lockstep ``batch`` at a time; the
    two must agree episode by episode (success and walk time)."""
    config = TWRLConfig(random_start=True)
    results, walls = {}, {}
    for name, size in (("unbatched", 1), ("batched", batch)):
        t0 = time.perf_counter()
        results[name] = evaluate(
            config, "raibert", episodes=20, seed=0, workers=EVALUATION_WORKERS, batch=size
        )
        walls[name] = round(time.perf_counter() - t0, 2)
    same = all(
        results["batched"][key] == results["unbatched"][key]
        for key in ("walk_s_per_episode", "success_rate")
    )
    return {
        "evaluate_20_episodes_wall_s": walls["unbatched"],
        "evaluate_20_episodes_batched_wall_s": walls["batched"],
        "evaluate_batch": batch,
        "evaluate_workers": EVALUATION_WORKERS,
        "evaluate_sim_s": round(sum(results["unbatched"]["walk_s_per_episode"]), 1),
        "evaluate_speedup": round(walls["unbatched"] / walls["batched"], 2),
        "evaluate_same_episodes": same,
    }


#: The row kinds, by name: each a function (robot, n_robots, args) -> dict.
ROW_KINDS: dict[str, Callable[[Robot, int, argparse.Namespace], dict]] = {
    "physics": physics_row,
    "closed-loop": closed_loop_row,
}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--blocks", type=int, default=15, help="alternating timed blocks (median)")
    parser.add_argument("--periods", type=int, default=200, help="control periods per block")
    parser.add_argument("--sizes", default="1,8,32,128", help="batch sizes N, comma-separated")
    parser.add_argument("--robots", default=",".join(ROBOTS), help="robots, comma-separated")
    parser.add_argument(
        "--kinds", default=",".join(ROW_KINDS), help=f"row kinds of {', '.join(ROW_KINDS)}"
    )
    parser.add_argument("--threads", type=int, default=1, help="threads of pin.abaInParallel")
    parser.add_argument("--walk-s", type=float, default=1.0, help="closed-loop episode (s)")
    parser.add_argument("--loop-blocks", type=int, default=5, help="closed-loop blocks (median)")
    parser.add_argument(
        "--single-repeats", type=int, default=5,
        help="single closed-loop episodes per block (their median is the block's baseline)",
    )  # fmt: skip
    parser.add_argument(
        "--evaluate-batch", type=int, default=DEFAULT_BATCH,
        help="time biped evaluate (20 x 100 s) unbatched and at this batch; 0 skips it",
    )  # fmt: skip
    args = parser.parse_args(argv)
    sizes = [int(n) for n in args.sizes.split(",")]
    rows = []
    for kind in args.kinds.split(","):
        for name in args.robots.split(","):
            robot = make_robot(name)
            for n in sizes:
                rows.append(ROW_KINDS[kind](robot, n, args))
    report = {"benchmark": "batch", "dt_s": DEFAULT_DT_S, "rows": rows}
    if args.evaluate_batch > 0:
        report.update(evaluation_figures(args.evaluate_batch))
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
