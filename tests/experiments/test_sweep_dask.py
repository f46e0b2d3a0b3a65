"""Sweeps on Dask distributed: a LocalCluster, a worker killed mid-sweep, a separate scheduler.

Skipped without the ``sweep`` extra (``pip install -e ".[sweep]"``).
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from biped.experiments.files import read_json
from biped.experiments.sweep import run_sweep
from biped.experiments.sweep_spec import protocol_spec, read_sweep_spec

from .sweep_helpers import LONGER, SHORT, run_files, without_wall_times

distributed = pytest.importorskip("distributed")

#: Learning only, four runs of a few trials each: what the worker-death tests sweep.
GRID = f"""
name = "grid"
seeds = [0, 1]
episodes = 0
[base]
ankle_control = false
success_walk_s = {LONGER.success_walk_s}
max_trials = {LONGER.max_trials}
[grid]
fixed_end_m = [0.12, 0.16]
"""


@pytest.fixture(scope="module")
def grid_reference(tmp_path_factory):
    """The grid swept serially, in this process: what every other way must give."""
    root = tmp_path_factory.mktemp("serial")
    (root / "grid.toml").write_text(GRID)
    spec = read_sweep_spec(root / "grid.toml")
    outcome = run_sweep([spec], root / "out", workers=1)
    assert not outcome.errors
    return root / "grid.toml", root / "out"


def test_a_sweep_on_a_local_cluster_of_two_workers_equals_the_serial_path(
    tmp_path, ankle_reference
):
    reference, reference_root = ankle_reference
    spec = protocol_spec("ankle", [0, 1], episodes=2, base=SHORT)
    outcome = run_sweep([spec], tmp_path / "dask", workers=2, backend="dask")
    assert not outcome.errors and outcome.counts.done == outcome.counts.total
    summary = read_json(tmp_path / "dask" / "ankle" / "summary.json")
    assert without_wall_times(summary) == without_wall_times(reference)
    assert run_files(tmp_path / "dask") == run_files(reference_root)


def _partial_run(out: Path) -> bool:
    """Whether some run under ``out`` has trials saved but has not finished."""
    return any(
        not (run / "summary.json").exists() and (run / "checkpoint.npz").exists()
        for run in out.glob("*/*/seed-*")
    )


def test_a_worker_killed_mid_sweep_loses_nothing(tmp_path, grid_reference):
    spec_path, reference = grid_reference
    spec = read_sweep_spec(spec_path)
    out = tmp_path / "out"
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        outcome = {}

        def sweep() -> None:
            outcome["result"] = run_sweep([spec], out, scheduler=cluster.scheduler_address)

        thread = threading.Thread(target=sweep)
        thread.start()
        try:
            deadline = time.monotonic() + 240
            while not _partial_run(out) and thread.is_alive() and time.monotonic() < deadline:
                time.sleep(0.02)
            busy = [w for w, keys in client.processing().items() if keys]
            assert busy and thread.is_alive(), "the sweep ended before a worker could be killed"
            pids = client.run(os.getpid, workers=busy[:1])
            os.kill(pids[busy[0]], signal.SIGKILL)
        finally:
            thread.join(timeout=300)
    assert not thread.is_alive()
    result = outcome["result"]
    assert not result.errors and result.counts.done == result.counts.total == 4
    assert run_files(out) == run_files(reference)
    assert without_wall_times(read_json(out / "grid" / "summary.json")) == without_wall_times(
        read_json(reference / "grid" / "summary.json")
    )


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _stop(process: subprocess.Popen) -> None:
    if process.poll() is None:
        process.terminate()
        try:
            process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait(timeout=20)


def test_a_sweep_through_a_separate_dask_scheduler_and_worker(tmp_path, grid_reference):
    spec_path, reference = grid_reference
    address = f"tcp://127.0.0.1:{_free_port()}"
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    dask = [sys.executable, "-m", "dask"]
    processes = []
    try:
        processes.append(
            subprocess.Popen(
                [
                    *dask,
                    "scheduler",
                    "--host",
                    "127.0.0.1",
                    "--port",
                    address.rsplit(":", 1)[1],
                    "--no-dashboard",
                ],
                **quiet,
            )  # fmt: skip
        )
        processes.append(
            subprocess.Popen(
                [*dask, "worker", address, "--no-nanny", "--nthreads", "1", "--no-dashboard"],
                **quiet,
            )  # fmt: skip
        )
        with distributed.Client(address, timeout=120) as client:
            client.wait_for_workers(1, timeout=120)
        sweep = subprocess.run(
            [sys.executable, "-m", "biped.cli", "sweep", str(spec_path), "--scheduler", address,
             "--out", str(tmp_path / "out")],
            capture_output=True, text=True, timeout=300,
        )  # fmt: skip
        assert sweep.returncode == 0, sweep.stderr
    finally:
        for process in reversed(processes):
            _stop(process)
    assert "sweep: 4/4 tasks done, 0 running, 0 failed" in sweep.stderr
    assert "grid / fixed_end_m=0.12: " in sweep.stdout
    assert run_files(tmp_path / "out") == run_files(reference)


class _FakeFuture:
    def __init__(self, key: str, task: str, fails: bool) -> None:
        self.key, self.task, self.fails = key, task, fails
        self.status = "pending"

    def result(self):
        return f"ran {self.task}"

    def exception(self):
        return RuntimeError(f"{self.task} failed")

    def release(self) -> None:
        pass


class _FakeCluster:
    """A client and ``wait`` whose tasks end one per wait, in the order the script names them.

    Records what was submitted and the most tasks ever in flight; ``threads`` are the worker
    threads it reports, ``fail_once`` the tasks whose first attempt fails.
    """

    def __init__(self, threads: int, finishing: list[str], fail_once: set[str]) -> None:
        self.threads = threads
        self.finishing = list(finishing)
        self.fail_once = set(fail_once)
        self.in_flight: dict[str, _FakeFuture] = {}
        self.submitted: list[str] = []
        self.most_in_flight = 0

    def submit(self, function, task, key, pure, retries):
        assert not pure and retries == 0
        future = _FakeFuture(key, task, task in self.fail_once and task not in self.submitted)
        self.submitted.append(task)
        self.in_flight[task] = future
        self.most_in_flight = max(self.most_in_flight, len(self.in_flight))
        return future

    def nthreads(self) -> dict:
        return {f"tcp://worker-{i}": 1 for i in range(self.threads)}

    def wait(self, futures, timeout, return_when):
        assert return_when == "FIRST_COMPLETED" and len(futures) == len(self.in_flight)
        task = next(t for t in self.finishing if t in self.in_flight)  # the script's next one
        self.finishing.remove(task)
        future = self.in_flight.pop(task)
        future.status = "error" if future.fails else "finished"
        return type("Done", (), {"done": {future}})()


def test_dask_sweeps_submit_one_task_per_worker_thread_and_a_failed_one_first():
    from biped.experiments.executors import _Book, _drive_dask

    tasks = [(name, name) for name in "abcdef"]
    counts = []
    book = _Book(tasks, 1, lambda c, key, result: counts.append((key, c.done, c.running)))
    # b ends first, its thread takes c, which fails: c runs again before d, e and f.
    fake = _FakeCluster(2, ["b", "c", "a", "c", "d", "e", "f"], fail_once={"c"})
    _drive_dask(fake, lambda task: task, book, fake.wait)
    assert fake.most_in_flight == 2
    assert fake.submitted == ["a", "b", "c", "c", "d", "e", "f"]
    assert book.results == {name: f"ran {name}" for name in "abcdef"} and not book.errors
    assert book.counts.retried == 1
    assert counts[-1] == ("f", 6, 0)  # the last line: all done, none running
    assert counts[0] == ("b", 1, 2)  # b's thread already took c


def test_the_local_cluster_runs_its_workers_without_the_profiler():
    from biped.experiments.executors import LOCAL_CLUSTER_CONFIG, local_cluster

    def settings(dask_worker) -> tuple:
        import dask

        return (
            "profile" in dask_worker.periodic_callbacks,
            dask_worker.periodic_callbacks["tick"].callback_time,
            dask.config.get("distributed.worker.memory.monitor-interval"),
        )

    with local_cluster(2) as cluster, distributed.Client(cluster) as client:
        client.wait_for_workers(2)
        seen = client.run(settings)
    assert LOCAL_CLUSTER_CONFIG["distributed.worker.profile.enabled"] is False
    assert list(seen.values()) == [(False, 1000.0, "1s")] * 2
