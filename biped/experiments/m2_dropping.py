"""Constant dropping on M2's learning task, beside the learners' trials to 100 s.

``python -m biped.experiments.m2_dropping RUNS_DIR [--seeds N]`` runs
:func:`~biped.experiments.baselines.constant_dropping` (constants in both planes: every
sagittal end of M2's action set with every lateral end outward of the body, 9 x 7; one held per
trial, dropped when its trial fails) on the config of the runs in ``RUNS_DIR/seed-NNN`` (one
variant of an M2 study), for the seeds of those runs (or 0..N-1), and writes
``RUNS_DIR/constant-dropping.json``, which :mod:`biped.experiments.report` shows under the
study's table of trials. Seed ``s``'s order of constants and its starts and pushes come from
``numpy.random.default_rng(s)``, as a learning run's do.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from biped.experiments.baselines import constant_dropping
from biped.experiments.files import same_config_fields, write_json
from biped.experiments.m2_evaluation import variant_runs
from biped.experiments.protocols import trial_quantiles
from biped.tasks.twrl_config import TWRLConfig

#: The file a variant's runs are written to.
FILE_NAME = "constant-dropping.json"

#: The fields of a config that decide constant dropping's runs (not how an agent learns):
#: equal in two variants, one variant's runs hold for the other.
DROPPING_TASK_FIELDS = (
    "robot",
    "robot_params",
    "engine",
    "learn",
    "ankle_control",
    "ankle_gain_nms_per_m",
    "desired_speed_mps",
    "random_start",
    "start_speed_mps",
    "random_speed_range_mps",
    "start_sway_mps",
    "random_sway_range_mps",
    "end_range_m",
    "swing_time_range_s",
    "fixed_end_m",
    "fixed_swing_time_s",
    "lateral_range_m",
    "success_walk_s",
    "max_trials",
    "success_trials",
    "max_step_interval_s",
    "min_hip_height_m",
    "max_tilt_rad",
    "lateral_speed_window_mps",
    "speed_averaging_s",
    "terrain",
    "pushes_max_ns",
    "lateral_pushes_max_ns",
    "push_interval_s",
    "speed_command_mps",
    "speed_command_interval_s",
    "controller_terrain_knowledge",
    # With an action base the constants are corrections of the rules (held as learning holds
    # an action), not ends: a task of its own.
    "action_base",
    "correction_range_m",
    "lateral_action_base",
    "lateral_correction_range_m",
)


def same_dropping_task(a: dict, b: dict) -> bool:
    """Whether configs ``a`` and ``b`` (``to_dict()``) give constant dropping the same runs."""
    return same_config_fields(a, b, DROPPING_TASK_FIELDS)


def m2_dropping(config: TWRLConfig, seeds: Sequence[int]) -> dict:
    """Constant dropping's runs of ``seeds`` on ``config``.

    Returns ``config``, ``runs`` (per seed: ``seed``, ``success``, ``trials_to_success``,
    ``final_constant``, ``n_constants``, ``sim_s``, ``walk_s_per_trial``) and ``statistics``
    (:func:`~biped.experiments.protocols.trial_quantiles`).
    """
    keys = (
        "seed",
        "success",
        "trials_to_success",
        "final_constant",
        "n_constants",
        "sim_s",
        "walk_s_per_trial",
    )
    runs = []
    for seed in seeds:
        run = constant_dropping(config, int(seed))
        runs.append({k: run[k] for k in keys if k in run})
    return {"config": config.to_dict(), "runs": runs, "statistics": trial_quantiles(runs)}


def main(argv: list[str] | None = None) -> int:
    """The command of the module's docstring."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs_dir", help="a study variant's directory of seed-NNN runs")
    parser.add_argument("--seeds", type=int, default=None, help="seeds 0..N-1 (default: the runs')")
    args = parser.parse_args(argv)
    root = Path(args.runs_dir)
    run_dirs, config = variant_runs(parser, root)
    if args.seeds is not None:
        if args.seeds < 1:
            parser.error(f"--seeds must be a positive number of seeds, got {args.seeds}")
        seeds = list(range(args.seeds))
    else:
        seeds = [int(p.name.partition("-")[2]) for p in run_dirs]
    write_json(root / FILE_NAME, m2_dropping(config, seeds))
    print(root / FILE_NAME)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
