"""The progress line: what it says, where it writes, and that --quiet means quiet."""

import io

from biped.console import TrialProgress, format_duration


def test_format_duration():
    assert format_duration(83.4) == "1:23"
    assert format_duration(3725) == "1:02:05"


def test_progress_line_reports_trial_walk_best_and_goal():
    p = TrialProgress(total=10, goal_s=100.0, label="cmac seed 0", stream=io.StringIO())
    p.update(1, 12.5)
    line = p.line(2, 3.0)
    assert "cmac seed 0" in line and "trial 2/10" in line
    assert "walked    3.0 s" in line and "best   12.5 / 100 s" in line
    assert line.count("#") == 4  # 2 of 10 trials on a 20-wide bar


def test_off_a_terminal_it_writes_every_nth_trial_and_the_summary():
    out = io.StringIO()
    p = TrialProgress(total=30, goal_s=100.0, stream=out, every=10)
    for trial in range(1, 26):
        p.update(trial, float(trial))
    p.finish("learned to walk in 25 trials")
    lines = out.getvalue().splitlines()
    assert [ln.split("trial ")[1].split("/")[0] for ln in lines[:-1]] == ["1", "10", "20"]
    assert lines[-1] == "learned to walk in 25 trials"


def test_quiet_writes_nothing():
    out = io.StringIO()
    p = TrialProgress(total=5, goal_s=100.0, stream=out, quiet=True)
    p.update(1, 5.0)
    p.finish("done")
    assert out.getvalue() == ""
