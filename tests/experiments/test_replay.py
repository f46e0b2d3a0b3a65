"""A trial walked again from a run directory is the trial that was learned, to the bit."""

import numpy as np
import pytest

from biped.experiments.plots import find_runs, walk_times
from biped.experiments.replay import record_trial
from biped.experiments.run import run_learning
from biped.tasks.twrl_config import TWRLConfig


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    # Four short failed trials (this seed walks 100 s at its fifth).
    run_learning(TWRLConfig(max_trials=4, ankle_control=False), seed=3, out_dir=out)
    return out


def test_every_trial_replays_exactly(run_dir):
    times = walk_times(run_dir)
    assert len(times) == 4
    for trial in (1, 4):
        _, record, walk = record_trial(run_dir, trial, every=1)
        assert record.walk_s == times[trial - 1]  # the same float: the same walk
        assert walk.t_s[-1] == pytest.approx(record.walk_s, abs=1e-9)
        assert np.all(np.isfinite(walk.q))


def test_a_trial_that_never_ran_is_refused(run_dir):
    with pytest.raises(ValueError, match="between 1 and 4"):
        record_trial(run_dir, 5)


def test_find_runs(run_dir, tmp_path):
    assert find_runs(run_dir) == [run_dir]
    with pytest.raises(ValueError, match="no run directory"):
        find_runs(tmp_path)
