"""A run killed mid-way (SIGINT or SIGKILL) resumes with `biped learn --resume` to the same end."""

import csv
import signal
import subprocess
import sys
import time

import pytest

from biped.experiments.run import run_learning
from biped.tasks.twrl_config import TWRLConfig

MAX_TRIALS = 12


def trials_done(out) -> int:
    path = out / "trials.csv"
    if not path.exists():
        return 0
    with path.open(newline="") as f:
        return len(list(csv.DictReader(f)))


def learn_cli(*args: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "biped.cli", "learn", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


@pytest.fixture(scope="module")
def uninterrupted():
    return run_learning(TWRLConfig(max_trials=MAX_TRIALS), seed=0)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGKILL], ids=["SIGINT", "SIGKILL"])
def test_killed_run_resumes_to_the_same_result(tmp_path, uninterrupted, sig):
    out = tmp_path / "run"
    proc = learn_cli("spring-flamingo", "--max-trials", str(MAX_TRIALS), "--out", str(out))
    # Seed 0 of the defaults fails two short trials, then walks 100 s (about 3 s of wall time):
    # a signal sent once the first trial is saved lands while the run is still going.
    deadline = time.monotonic() + 120
    while trials_done(out) < 1 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    assert proc.poll() is None, "the run ended before it could be interrupted"
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    stopped_at = trials_done(out)
    assert 1 <= stopped_at < len(uninterrupted["walk_s_per_trial"])
    assert not (out / "summary.json").exists()
    if sig == signal.SIGINT:
        assert proc.returncode == 130
        assert "--resume" in err and "Traceback" not in err
    resumed = learn_cli("--resume", str(out), "--json", "--quiet")
    stdout, err = resumed.communicate(timeout=300)
    assert resumed.returncode == 0, err
    import json

    report = json.loads(stdout)
    assert report["walk_s_per_trial"] == uninterrupted["walk_s_per_trial"]
    assert report["success"] == uninterrupted["success"]
    assert report["sim_s"] == uninterrupted["sim_s"]
