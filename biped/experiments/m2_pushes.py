"""M2's frozen agents and its baselines pushed sideways: the largest push each survives.

``python -m biped.experiments.m2_pushes RUNS_DIR [--no-agents] [--no-baselines | --baselines
NAME,NAME,...]`` searches, for the frozen agents of every ``RUNS_DIR/seed-NNN`` (one variant of
an M2 study) and the baselines (:data:`~biped.experiments.m2_evaluation.M2_BASELINES` or those
named), the largest sideways push survived each way
(:func:`~biped.tasks.push_search.largest_lateral_push`: from the task's fixed start, one push at
5 s, 1 N s more each trial until a walk fails within 10 s), and writes
``RUNS_DIR/lateral-pushes.json``, which :mod:`biped.experiments.report` shows as a column of
the variant's held-out table. Nothing in a search is random.

The pushed walks take an agent through states it did not see from its start alone; the
touchdown decisions it makes over them tell whether it only found a constant
(:func:`placements_chosen` is 1).
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from biped.experiments.checkpoint import load_checkpoint
from biped.experiments.files import same_config_fields, write_json
from biped.experiments.m2_evaluation import (
    M2_BASELINES,
    add_baseline_arguments,
    chosen_baselines,
    variant_runs,
)
from biped.tasks.push_search import (
    POLICY_DURATION_S,
    POLICY_START_NS,
    POLICY_STEP_NS,
    PUSH_AT_S,
    largest_lateral_push,
)
from biped.tasks.twrl_config import TWRLConfig

#: The file a variant's searches are written to.
FILE_NAME = "lateral-pushes.json"

#: The fields of a config that decide a push search's walks: equal in two files, a baseline's
#: search of one holds for the other (the search walks the fixed start without drawn pushes).
PUSH_TASK_FIELDS = (
    "robot",
    "robot_params",
    "engine",
    "ankle_control",
    "ankle_gain_nms_per_m",
    "desired_speed_mps",
    "start_speed_mps",
    "start_sway_mps",
    "fixed_swing_time_s",
    "min_hip_height_m",
    "max_tilt_rad",
    "lateral_speed_window_mps",
    "max_step_interval_s",
    "speed_averaging_s",
    "terrain",
    "controller_terrain_knowledge",
)


def same_push_task(a: dict, b: dict) -> bool:
    """Whether configs ``a`` and ``b`` (``to_dict()``) give a baseline the same searches (on
    the same ground, as the tick knows it: a search on flat ground is not one on slopes)."""
    return same_config_fields(a, b, PUSH_TASK_FIELDS)


def _kept(result: dict) -> dict:
    return {k: result[k] for k in ("left_ns", "right_ns", "largest_lateral_push_ns")}


def placements_chosen(choices: Sequence[Sequence[float]], learn_planes: str) -> int:
    """How many distinct placements an agent chose in the planes it learns (``choices`` of
    :func:`~biped.tasks.push_search.largest_lateral_push`): the end ahead of the hip for
    ``sagittal``, the end outward for ``frontal``, the pair for ``both`` and ``joint``. One
    is a learner that found only a constant."""
    index = {"sagittal": (0,), "frontal": (1,)}.get(learn_planes, (0, 1))
    return len({tuple(c[i] for i in index) for c in choices})


def _agent(config: TWRLConfig, run_dir: str | Path, learners: list, start_ns: float) -> dict:
    result = largest_lateral_push(config, learners, start_ns=start_ns)
    return {
        "run_dir": str(run_dir),
        **_kept(result),
        "placements_chosen": placements_chosen(result["choices"], config.learn_planes),
        "choices": result["choices"],
    }


def m2_pushes(
    run_dirs: Sequence[str | Path],
    baselines: Sequence[str] = M2_BASELINES,
    config: TWRLConfig | None = None,
    start_ns: float = POLICY_START_NS,
) -> dict:
    """The lateral push searches of the agents of ``run_dirs`` and of ``baselines``.

    The runs must share one config (one study variant); with no runs, ``config`` is the task.
    ``start_ns`` is the first push tried (N s). Returns ``config``, the search's
    ``push_at_s``, ``duration_s``, ``start_ns`` and ``step_ns``, ``agents`` (per run:
    ``run_dir``, ``left_ns``, ``right_ns``, ``largest_lateral_push_ns``) and ``baselines``
    (by name, the same three).
    """
    saved = [load_checkpoint(Path(d) / "checkpoint.npz") for d in run_dirs]
    if saved:
        config = saved[0].config
    if config is None:
        raise ValueError("m2_pushes needs run directories or a config")
    if any(s.config != config for s in saved[1:]):
        raise ValueError("the runs of m2_pushes must share one config (one study variant)")
    agents = [
        _agent(config, d, s.progress.learners, start_ns)
        for d, s in zip(run_dirs, saved, strict=True)
    ]
    named = {
        name: _kept(largest_lateral_push(config, name, start_ns=start_ns)) for name in baselines
    }
    return {
        "config": config.to_dict(),
        "push_at_s": PUSH_AT_S,
        "duration_s": POLICY_DURATION_S,
        "start_ns": start_ns,
        "step_ns": POLICY_STEP_NS,
        "agents": agents,
        "baselines": named,
    }


def main(argv: list[str] | None = None) -> int:
    """The command of the module's docstring."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs_dir", help="a study variant's directory of seed-NNN runs")
    parser.add_argument("--no-agents", action="store_true", help="the baselines only")
    add_baseline_arguments(parser, "push", "the agents only")
    args = parser.parse_args(argv)
    root = Path(args.runs_dir)
    run_dirs, config = variant_runs(parser, root)
    if args.no_agents:
        run_dirs = []
    baselines = chosen_baselines(parser, args)
    write_json(root / FILE_NAME, m2_pushes(run_dirs, baselines, config))
    print(root / FILE_NAME)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
