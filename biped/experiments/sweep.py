"""``biped sweep``: many learning runs as independent tasks, on one machine or a Dask cluster.

A sweep (:class:`~biped.experiments.sweep_spec.SweepSpec`) is split into tasks:

- one per (variant, seed): the learning run, in its own run directory
  ``OUT/NAME/VARIANT/seed-NNN``, then (with an evaluation) its frozen agent on the held-out
  episodes and constant dropping's run of the seed;
- with ``lockstep`` N > 1, one per (variant, group of N seeds) instead: the group's runs
  learning in lockstep slots (:mod:`biped.experiments.lockstep`), then each one's evaluation;
- one per variant and baseline (every action held constant, Raibert, the capture point) on the
  held-out episodes, shared by the variants of equal config.

Evaluations go to the cache ``OUT/evaluations`` (:mod:`biped.experiments.baselines`). When every
task of a sweep has finished, its summary ``OUT/NAME/summary.json`` is written, the same as
:func:`~biped.experiments.protocols.run_protocol` writes; the results page reads it
(``biped report OUT``).

Nothing is lost: a task that is run again (the sweep restarted after an interruption, or a task
resubmitted after its worker died) skips a run that has finished (its ``summary.json``), resumes
a run cut short from its checkpoint, and reads a finished evaluation from the cache. A run
resumed from its checkpoint ends exactly as it would have without the interruption, so the
summaries are bit-identical to an uninterrupted serial sweep's, wall times apart.
"""

from __future__ import annotations

import dataclasses
import os
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from biped.experiments.baselines import (
    agent_job,
    baseline_job,
    baseline_names,
    baseline_summary,
    drop_job,
    held_out_summary,
    run_job,
)
from biped.experiments.executors import TaskCounts, choose_backend, run_tasks
from biped.experiments.files import read_json, write_json
from biped.experiments.lockstep import run_learning_lockstep
from biped.experiments.protocols import variant_summary
from biped.experiments.run import run_learning
from biped.experiments.run_dir import recorded_physics
from biped.experiments.seeds import lockstep_groups, seed_dir
from biped.experiments.sweep_spec import SweepSpec
from biped.tasks.twrl_config import TWRLConfig


@dataclasses.dataclass(frozen=True)
class SweepTask:
    """One task: a learning run (and its evaluation), or one baseline's evaluation.

    Attributes
    ----------
    kind : str
        ``"learn"``, ``"lockstep"`` (several seeds' learning runs) or ``"baseline"``.
    config : dict
        The run's config (:meth:`TWRLConfig.to_dict`).
    seed : int
        The learning run's seed (``"learn"``).
    run_dir : str
        The learning run's directory (``"learn"``).
    baseline : str
        The baseline's name (``"baseline"``; see
        :func:`~biped.experiments.baselines.baseline_names`).
    episodes : int or None
        Held-out episodes; None: no evaluation.
    evaluation_seed : int
        Their seed.
    cache : str
        The evaluation cache directory.
    seeds, run_dirs : tuple
        ``"lockstep"``: its runs' seeds and directories.
    physics : str
        ``"lockstep"``: the slots' physics (``"stack"`` or ``"batch"``).
    """

    kind: str
    config: dict
    seed: int = 0
    run_dir: str = ""
    baseline: str = ""
    episodes: int | None = None
    evaluation_seed: int = 0
    cache: str = ""
    seeds: tuple[int, ...] = ()
    run_dirs: tuple[str, ...] = ()
    physics: str = ""


def _same_config(recorded: object, config: TWRLConfig) -> bool:
    """Whether a run's recorded config is ``config``: a record made before a field existed
    (which then holds its default) is the same config."""
    if not isinstance(recorded, dict):
        return False
    try:
        return TWRLConfig.from_dict(recorded) == config
    except (TypeError, ValueError):
        return False


def finished_summary(
    run_dir: str | os.PathLike[str], config: TWRLConfig, seed: int, physics: str | None = None
) -> dict | None:
    """The summary of the run of ``config`` and ``seed`` (on ``physics``: None for the single
    simulator, see :func:`~biped.experiments.run_dir.recorded_physics`) finished in
    ``run_dir``, or None."""
    path = Path(run_dir) / "summary.json"
    if not path.exists():
        return None
    summary = read_json(path)
    if summary.get("seed") != seed or not _same_config(summary.get("config"), config):
        raise ValueError(
            f"{run_dir}: it holds a finished run of another config or seed; use another --out"
        )
    if summary.get("physics") != recorded_physics(physics):
        raise ValueError(
            f"{run_dir}: it holds a finished run on other physics "
            f"({summary.get('physics') or 'single simulators'}); give the same "
            "--lockstep-physics, or another --out"
        )
    return summary


def run_sweep_task(task: SweepTask) -> dict:
    """Run one task (on a worker); see the module. Running it again does no work twice.

    Returns
    -------
    dict
        ``"learn"``: ``summary`` (the run's), ``agent`` and ``drop`` (its evaluation and
        constant dropping's run, None without an evaluation) and ``computed`` (False when the
        run had already finished); ``"lockstep"``: ``runs`` (each its run's result as a
        ``"learn"`` task's) and ``computed``; ``"baseline"``: ``result`` and ``computed``.
    """
    config = TWRLConfig.from_dict(task.config)
    cache = task.cache or None
    if task.kind == "baseline":
        job = baseline_job(config, task.baseline, task.episodes, task.evaluation_seed, cache)
        computed = cache is None or not (Path(cache) / f"{job[2]}.json").exists()
        return {"result": run_job(job), "computed": computed}
    if task.kind == "lockstep":
        return _run_lockstep_task(task, config, cache)
    summary = finished_summary(task.run_dir, config, task.seed)
    computed = summary is None
    if summary is None:
        summary = run_learning(config, task.seed, task.run_dir)
    return _evaluated(task, config, cache, task.seed, task.run_dir, summary, computed)


def _evaluated(
    task: SweepTask,
    config: TWRLConfig,
    cache: str | None,
    seed: int,
    run_dir: str,
    summary: dict,
    computed: bool,
) -> dict:
    """A learning run's result: its summary, and its evaluation if the sweep has one."""
    agent = drop = None
    if task.episodes is not None:
        agent = run_job(agent_job(config, run_dir, task.episodes, task.evaluation_seed, cache))
        drop = run_job(drop_job(config, seed, cache))
    return {"summary": summary, "agent": agent, "drop": drop, "computed": computed}


def _run_lockstep_task(task: SweepTask, config: TWRLConfig, cache: str | None) -> dict:
    """A group's runs in lockstep (those not finished yet), then each one's evaluation;
    ``runs``: each run's result as a ``"learn"`` task's, in the group's order."""
    summaries = [
        finished_summary(d, config, s, task.physics)
        for s, d in zip(task.seeds, task.run_dirs, strict=True)
    ]
    todo = [i for i, summary in enumerate(summaries) if summary is None]
    if todo:
        learned = run_learning_lockstep(
            config, [task.seeds[i] for i in todo], [task.run_dirs[i] for i in todo], task.physics
        )
        for i, summary in zip(todo, learned, strict=True):
            summaries[i] = summary
    runs = [
        _evaluated(task, config, cache, s, d, summary, i in todo)
        for i, (s, d, summary) in enumerate(zip(task.seeds, task.run_dirs, summaries, strict=True))
    ]
    return {"runs": runs, "computed": bool(todo)}


def _learn_key(spec: SweepSpec, folder: str, seed: int) -> str:
    return f"{spec.name}/{folder}/seed-{seed:03d}"


def _lockstep_key(spec: SweepSpec, folder: str, seeds: Sequence[int]) -> str:
    return f"{spec.name}/{folder}/lockstep-" + "-".join(f"{s:03d}" for s in seeds)


def _baseline_key(config: TWRLConfig, name: str, spec: SweepSpec, cache: str) -> str:
    return f"baseline/{baseline_job(config, name, spec.episodes, spec.evaluation_seed, cache)[2]}"


def sweep_tasks(
    specs: Sequence[SweepSpec], out: str | os.PathLike[str]
) -> list[tuple[str, SweepTask]]:
    """Every task of ``specs`` under ``out``, by key: the learning runs, then the baselines."""
    root = Path(out).resolve()  # workers on other machines need no working directory of ours
    cache = str(root / "evaluations")
    learning, baselines = [], {}
    for spec in specs:
        for _, folder, config in spec.variants:
            data = config.to_dict()
            if spec.lockstep > 1:
                for group in lockstep_groups(spec.seeds, spec.lockstep):
                    dirs = tuple(str(seed_dir(root / spec.name / folder, s)) for s in group)
                    task = SweepTask(
                        "lockstep", data, episodes=spec.episodes,
                        evaluation_seed=spec.evaluation_seed, cache=cache, seeds=tuple(group),
                        run_dirs=dirs, physics=spec.lockstep_physics,
                    )  # fmt: skip
                    learning.append((_lockstep_key(spec, folder, group), task))
            for seed in spec.seeds if spec.lockstep == 1 else ():
                run_dir = str(seed_dir(root / spec.name / folder, seed))
                task = SweepTask(
                    "learn", data, seed, run_dir, "", spec.episodes, spec.evaluation_seed, cache
                )
                learning.append((_learn_key(spec, folder, seed), task))
            if spec.episodes is None:
                continue
            for name in baseline_names(config):
                task = SweepTask(
                    "baseline", data, 0, "", name, spec.episodes, spec.evaluation_seed, cache
                )
                baselines.setdefault(_baseline_key(config, name, spec, cache), task)
    return learning + list(baselines.items())


def run_results(specs: Sequence[SweepSpec], results: dict) -> dict:
    """``results`` with each finished lockstep task's runs also under their own runs' keys
    (as ``"learn"`` tasks report them), which :func:`sweep_summary` reads."""
    expanded = dict(results)
    for spec in specs:
        if spec.lockstep == 1:
            continue
        for _, folder, _ in spec.variants:
            for group in lockstep_groups(spec.seeds, spec.lockstep):
                result = results.get(_lockstep_key(spec, folder, group))
                if result is None:
                    continue
                for seed, run in zip(group, result["runs"], strict=True):
                    expanded[_learn_key(spec, folder, seed)] = run
    return expanded


def sweep_summary(spec: SweepSpec, out: str | os.PathLike[str], results: dict) -> dict:
    """The summary of ``spec`` from its tasks' ``results`` (by key, lockstep tasks expanded
    by :func:`run_results`), as the protocols write it."""
    cache = str(Path(out).resolve() / "evaluations")
    summary = {"protocol": spec.name, "seeds": list(spec.seeds), "variants": []}
    for label, folder, config in spec.variants:
        learned = [results[_learn_key(spec, folder, seed)] for seed in spec.seeds]
        evaluation = None
        if spec.episodes is not None:
            named = {
                name: results[_baseline_key(config, name, spec, cache)]["result"]
                for name in baseline_names(config)
            }
            evaluation = (
                held_out_summary([r["agent"] for r in learned]),
                baseline_summary(config, named, [r["drop"] for r in learned]),
            )
        summaries = [r["summary"] for r in learned]
        variant = variant_summary(label, config, summaries, evaluation, folder)
        summary["variants"].append(variant)
    return summary


@dataclasses.dataclass
class SweepOutcome:
    """What a sweep did.

    Attributes
    ----------
    summaries : dict
        The summary of every sweep whose tasks all finished, by its name.
    errors : dict
        The error of every task that failed for good, by its key.
    counts : TaskCounts
        The tasks at the end.
    """

    summaries: dict
    errors: dict
    counts: TaskCounts


def run_sweep(
    specs: Sequence[SweepSpec],
    out: str | os.PathLike[str],
    workers: int | None = None,
    scheduler: str | None = None,
    retries: int = 2,
    on_progress: Callable[[TaskCounts, str | None, dict | None], None] | None = None,
    backend: str | None = None,
) -> SweepOutcome:
    """Run every task of ``specs`` and write each finished sweep's ``OUT/NAME/summary.json``.

    Parameters
    ----------
    specs : sequence of SweepSpec
        Distinct names.
    out : path
        The output directory; with a remote scheduler, a path every worker sees (a shared
        filesystem).
    workers, scheduler, retries, on_progress, backend
        As :func:`biped.experiments.executors.run_tasks`.
    """
    names = [spec.name for spec in specs]
    if len(set(names)) != len(names):
        raise ValueError(f"the sweeps' names must be distinct, got {names}")
    backend = choose_backend(workers, scheduler, retries, backend)  # refused before any write
    tasks = sweep_tasks(specs, out)
    (Path(out) / "evaluations").mkdir(parents=True, exist_ok=True)
    outcome = run_tasks(run_sweep_task, tasks, workers, scheduler, retries, on_progress, backend)
    results = run_results(specs, outcome.results)
    summaries = {}
    for spec in specs:
        if any(key in outcome.errors for key, _ in sweep_tasks([spec], out)):
            continue  # an incomplete sweep writes no summary; running it again completes it
        summary = sweep_summary(spec, out, results)
        write_json(Path(out) / spec.name / "summary.json", summary)
        summaries[spec.name] = summary
    counts = dataclasses.replace(
        TaskCounts(len(tasks)), done=len(outcome.results), failed=len(outcome.errors)
    )
    return SweepOutcome(summaries, outcome.errors, counts)


class SweepProgress:
    """The progress line of a sweep: tasks done, running and failed, and the time left.

    The time left is the mean time per task computed so far (skipped runs and cached
    evaluations left out) times the tasks left; on a terminal the line is rewritten in place,
    elsewhere one line is written every ``every_s`` seconds and at the end.
    """

    def __init__(self, stream=None, quiet: bool = False, every_s: float = 10.0) -> None:
        import sys

        self.stream = stream if stream is not None else sys.stderr
        self.quiet = quiet
        self.every_s = every_s
        self.start = time.perf_counter()
        self.computed = 0
        self.last_written = -float("inf")
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())

    def line(self, counts: TaskCounts) -> str:
        """The progress line for ``counts``."""
        from biped.console import format_duration

        elapsed = time.perf_counter() - self.start
        left = counts.total - counts.done - counts.failed
        if left == 0:
            eta = "none left"
        elif self.computed:
            eta = f"about {format_duration(elapsed / self.computed * left)} left"
        else:
            eta = "time left unknown yet"
        retried = f" ({counts.retried} retried)" if counts.retried else ""
        return (
            f"sweep: {counts.done}/{counts.total} tasks done, {counts.running} running, "
            f"{counts.failed} failed{retried}; {format_duration(elapsed)} elapsed, {eta}"
        )

    def __call__(self, counts: TaskCounts, key: str | None, result: dict | None) -> None:
        """Report a finished task (``key``), or a refresh (``key`` None)."""
        if result is not None and result.get("computed"):
            self.computed += 1
        if self.quiet:
            return
        now = time.perf_counter()
        text = self.line(counts)
        if self._tty:
            self.stream.write("\r\x1b[2K" + text)
        elif now - self.last_written >= self.every_s or counts.done + counts.failed == counts.total:
            self.stream.write(text + "\n")
            self.last_written = now
        self.stream.flush()

    def finish(self, message: str) -> None:
        """End the line and write ``message``."""
        if self.quiet:
            return
        if self._tty:
            self.stream.write("\n")
        self.stream.write(message + "\n")
        self.stream.flush()
