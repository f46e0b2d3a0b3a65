"""Speed of ``biped sweep`` on Dask distributed, printed as JSON.

Eight learning runs (seeds 0..7 of the default fixed-start config, learning only), each into a
fresh output directory, four ways measured one after the other in one process:

- on Dask, the ``LocalCluster`` that ``biped sweep`` starts
  (:func:`biped.experiments.executors.local_cluster`: single-threaded worker processes with
  its settings) of 1 worker and of 2 workers, started and warmed up, by importing the package
  and loading the compiled kernels, before the clock starts (their start-up is reported apart,
  as ``dask_startup_s``);
- a process pool of 1 worker and of 2 workers (forked from this warm process), the fallback
  without Dask.

``speedup`` is the 1-worker Dask time over the 2-worker Dask time (the issue's bar: at least
1.7 on 2 idle cores); ``pool_speedup`` is the same for the process pool, what these runs gain
from a second core without Dask; ``dask_overhead_ms_per_task`` is (2-worker Dask time -
2-worker pool time) / 8 in milliseconds. ``cpu_s`` is the CPU time (user and system) this
process and its worker processes spent on each way's sweep, and ``dask_cpu_overhead_pct`` the
2-worker Dask sweep's over the 2-worker pool's: unlike the wall times, these hardly depend on
what else the machine runs. The summaries of the four ways are checked to be equal (wall times
apart).

Run: ``python benchmarks/bench_sweep.py`` on an idle machine (``--quick``: 8 short runs, to check
that it works; its figures mean little). On a busy one the JSON says so in ``note``: the wall
times then measure this session's share of the machine (under load 5 to 10 from other jobs,
``pool_speedup`` came out 0.95), while the CPU times still compare Dask with the pool. Needs
the ``sweep`` extra.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import tempfile
import time
from pathlib import Path

from biped.experiments.executors import LOCAL_CLUSTER_CONFIG, local_cluster
from biped.experiments.run import run_learning
from biped.experiments.sweep import run_sweep
from biped.experiments.sweep_spec import SweepSpec
from biped.tasks.twrl_config import TWRLConfig

#: The learning runs of the benchmark.
RUNS = 8


def _warm_up() -> str:
    """On a worker: import the package and load (or compile) the physics kernels."""
    run_learning(TWRLConfig(max_trials=1, success_walk_s=1.0), 0)
    return str(os.getpid())


def _cpu_s() -> float:
    """CPU time so far of this process, its finished children and its running ones."""
    import psutil  # a dependency of distributed

    total = 0.0
    for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN):
        usage = resource.getrusage(who)
        total += usage.ru_utime + usage.ru_stime
    for child in psutil.Process().children(recursive=True):
        try:
            times = child.cpu_times()
        except psutil.Error:  # ended meanwhile
            continue
        total += times.user + times.system
    return total


def _without_wall(summary: dict) -> list:
    return [(v["label"], v["walk_s_per_trial"]) for v in summary["variants"]]


def _time_dask(spec: SweepSpec, root: Path, workers: int) -> tuple[float, float, float, dict]:
    """(start-up s, sweep s, sweep CPU s, summary) on a warm LocalCluster of ``workers``."""
    from distributed import Client

    started = time.perf_counter()
    with local_cluster(workers) as cluster, Client(cluster) as client:
        client.wait_for_workers(workers)
        client.run(_warm_up)
        startup = time.perf_counter() - started
        started, cpu = time.perf_counter(), _cpu_s()
        outcome = run_sweep([spec], root, scheduler=cluster.scheduler_address)
        wall, cpu = time.perf_counter() - started, _cpu_s() - cpu
    if outcome.errors:
        raise RuntimeError(f"the Dask sweep failed: {outcome.errors}")
    return startup, wall, cpu, outcome.summaries[spec.name]


def _time_pool(spec: SweepSpec, root: Path, workers: int) -> tuple[float, float, dict]:
    """(sweep s, sweep CPU s, summary) on a process pool of ``workers``."""
    started, cpu = time.perf_counter(), _cpu_s()
    outcome = run_sweep([spec], root, workers=workers, backend="pool")
    wall, cpu = time.perf_counter() - started, _cpu_s() - cpu
    if outcome.errors:
        raise RuntimeError(f"the pool sweep failed: {outcome.errors}")
    return wall, cpu, outcome.summaries[spec.name]


def main(argv: list[str] | None = None) -> None:
    """Print the benchmark's JSON."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="short runs: check that it works")
    args = parser.parse_args(argv)
    config = TWRLConfig()
    if args.quick:
        config = config.replace(ankle_control=False, success_walk_s=5.0, max_trials=6)
    spec = SweepSpec("bench", (("default", "default", config),), tuple(range(RUNS)), None)
    _warm_up()
    load_start = os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix="bench-sweep-") as tmp:
        root = Path(tmp)
        startup_1, dask_1_s, dask_1_cpu, summary_1 = _time_dask(spec, root / "dask-1", 1)
        startup_2, dask_2_s, dask_2_cpu, summary_2 = _time_dask(spec, root / "dask-2", 2)
        pool_1_s, pool_1_cpu, summary_pool_1 = _time_pool(spec, root / "pool-1", 1)
        pool_2_s, pool_2_cpu, summary_pool = _time_pool(spec, root / "pool-2", 2)
    same = (
        _without_wall(summary_1)
        == _without_wall(summary_2)
        == _without_wall(summary_pool_1)
        == _without_wall(summary_pool)
    )
    report = {
        "runs": RUNS,
        "config": "quick: no ankle control, 5 s to succeed, 6 trials at most"
        if args.quick
        else "fixed start, ankle control, CMAC, end position (defaults), seeds 0..7",
        "dask_1_worker_s": round(dask_1_s, 2),
        "dask_2_workers_s": round(dask_2_s, 2),
        "pool_1_worker_s": round(pool_1_s, 2),
        "pool_2_workers_s": round(pool_2_s, 2),
        "speedup": round(dask_1_s / dask_2_s, 2),
        "speedup_bar": 1.7,
        "pool_speedup": round(pool_1_s / pool_2_s, 2),
        "dask_overhead_ms_per_task": round(1000.0 * (dask_2_s - pool_2_s) / RUNS, 1),
        "dask_startup_s": {"1_worker": round(startup_1, 2), "2_workers": round(startup_2, 2)},
        "cpu_s": {
            "dask_1_worker": round(dask_1_cpu, 2),
            "dask_2_workers": round(dask_2_cpu, 2),
            "pool_1_worker": round(pool_1_cpu, 2),
            "pool_2_workers": round(pool_2_cpu, 2),
        },
        "dask_cpu_overhead_pct": round(100.0 * (dask_2_cpu - pool_2_cpu) / pool_2_cpu, 1),
        "results_identical": same,
        "dask_worker_settings": LOCAL_CLUSTER_CONFIG,
        "dask_submission": "at most one task per worker thread submitted, in order",
        "cpu_count": os.cpu_count(),
        "load_average_1min": {"start": round(load_start, 2), "end": round(os.getloadavg()[0], 2)},
        "machine": platform.machine(),
        "python": platform.python_version(),
    }
    cores = os.cpu_count() or 1
    if max(load_start, os.getloadavg()[0]) > 0.5 * cores:
        # Linux shares a busy machine's cores among sessions (autogroups), not processes: a
        # second worker then adds no CPU, and the speedups measure the share, not the sweep.
        report["note"] = (
            f"the machine was busy (load {load_start:.1f} on {cores} cores): the wall times and "
            "speedups measure this session's share of it; cpu_s and dask_cpu_overhead_pct hold"
        )
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
