"""Any trial of a run directory, walked again and recorded.

A run is reproducible bit for bit from its config and seed, so trial ``n`` of a run is recorded
by learning again, silently, through trials 1 to n - 1, then recording trial n: no time series
need be stored while learning. The last trial of a successful run is the walk that succeeded.

(Replaying the final agent frozen, :class:`~biped.tasks.frozen.FrozenPolicy`, is not the same
walk: with optimistic initial values every untried action keeps the top value 0; learning broke
those ties with the run's generator, the frozen policy toward the middle of the action set, so
it may try an action that learning never did. :mod:`biped.tasks.evaluate` judges it.)
"""

from __future__ import annotations

import os
from pathlib import Path

from biped.experiments.checkpoint import load_checkpoint
from biped.experiments.files import read_json
from biped.experiments.init_agent import start_progress
from biped.robots.robot import Robot
from biped.tasks.twrl import TrialRecord, WalkingTask
from biped.tasks.twrl_config import TWRLConfig
from biped.tasks.walking import WalkRecord, WalkRecorder
from biped.validation import check_seed


def run_config(run_dir: str | os.PathLike[str]) -> tuple[TWRLConfig, int]:
    """The config and seed a run directory was made with (its ``config.json``).

    Raises
    ------
    ValueError
        If there is no ``config.json``, or it is not the JSON object ``{"seed": ..., "config":
        {...}}`` of a valid config (the message names the file).
    """
    path = Path(run_dir) / "config.json"
    if not path.is_file():
        raise ValueError(f"{run_dir} is not a run directory: it has no config.json")
    return parse_run_config(read_json(path), path)


def parse_run_config(data: object, source: str | os.PathLike[str]) -> tuple[TWRLConfig, int]:
    """The config and seed of a ``config.json``'s parsed content (``source`` names the file)."""
    if not isinstance(data, dict) or not isinstance(data.get("config"), dict):
        raise ValueError(
            f"{source}: not a run's config.json (an object with 'seed' and 'config' expected)"
        )
    try:
        return TWRLConfig.from_dict(data["config"]), check_seed(data.get("seed"), "seed")
    except (TypeError, ValueError) as err:
        raise ValueError(f"{source}: {err}") from None


class _RecordingTask(WalkingTask):
    """A walking task that records the ticks of its trials."""

    def __init__(self, config: TWRLConfig, every: int) -> None:
        super().__init__(config)
        self.every = every
        self.record: WalkRecord | None = None

    def _walk(self, controller, sensors):
        period = self.sim.control_period_s
        n_ticks = int(round(self.config.success_walk_s / period))
        recorder = WalkRecorder(self.robot, n_ticks, self.every)
        step = self.sim.step
        ticks = [0]

        def recording_step(tau):
            s = step(tau)
            ticks[0] += 1
            if ticks[0] % self.every == 0:
                recorder.add(ticks[0] * period, s, controller.leg_state, tau)
            return s

        self.sim.step = recording_step
        try:
            return super()._walk(controller, sensors)
        finally:
            del self.sim.step  # back to the class's method
            self.record = recorder.finish(self.sim.terrain)


def record_trial(
    run_dir: str | os.PathLike[str], trial: int, every: int = 5
) -> tuple[Robot, TrialRecord, WalkRecord]:
    """Trial ``trial`` (1-based) of the run in ``run_dir``, recorded every ``every`` ticks.

    Raises
    ------
    ValueError
        If the directory is not a run, or the run never had that trial.
    """
    config, seed = run_config(run_dir)
    trials_run = _trials_run(Path(run_dir))
    if not 1 <= trial <= max(trials_run, 1):
        raise ValueError(f"trial must be between 1 and {trials_run} for {run_dir}, got {trial}")
    silent = WalkingTask(config)
    progress = start_progress(config, seed)
    for _ in range(trial - 1):
        silent.run_trial(progress)
    recording = _RecordingTask(config, every)
    record = recording.run_trial(progress)
    return recording.robot, record, recording.record


def _trials_run(run_dir: Path) -> int:
    checkpoint = run_dir / "checkpoint.npz"
    if not checkpoint.exists():
        return 0
    return load_checkpoint(checkpoint).progress.trials
