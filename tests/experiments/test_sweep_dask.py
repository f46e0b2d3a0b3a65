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
