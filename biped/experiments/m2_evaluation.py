"""M2's learned agents and its baselines on the same held-out episodes, for the results page.

``python -m biped.experiments.m2_evaluation RUNS_DIR [--episodes N] [--success-s S]
[--random-start] [--seed S] [--batch N] [--no-baselines | --baselines NAME,NAME,...]``
walks the frozen agents of every ``RUNS_DIR/seed-NNN`` (one variant of an M2 study,
:data:`~biped.experiments.protocols.M2_STUDIES`) and the baselines of :data:`M2_BASELINES`
(or those named by ``--baselines``) on the same episodes of
:func:`~biped.tasks.evaluate.evaluate` (the run's
own task: its start, its sideways pushes), and writes ``RUNS_DIR/held-out.json``, which
:mod:`biped.experiments.report` shows beside the study's table.

The baselines are the issue's: Raibert's rule and the capture point in both planes, the
reference M2 rule (lateral, Raibert sagittal), constant sagittal ends with the reference
lateral rule (``constant:END_M``), constant lateral ends with Raibert's sagittal rule
(``lateral:OUT_M``) and a constant in both planes; each constant band is the one that walks
from M2's start (docs/learning.md).
"""

from __future__ import annotations

import argparse
import statistics
from collections.abc import Sequence
from pathlib import Path

from biped.experiments.checkpoint import load_checkpoint
from biped.experiments.files import write_json
from biped.experiments.run_dir import seed_run_dirs
from biped.tasks.evaluate import evaluate
from biped.tasks.twrl_config import TWRLConfig

#: The baselines beside M2's agents (:data:`~biped.tasks.evaluate.BASELINES_3D`).
M2_BASELINES = (
    "raibert",
    "capture-point",
    "m2-reference",
    "constant:0.02",
    "constant:0.05",
    "constant:0.08",
    "constant:0.11",
    "lateral:0.04",
    "lateral:0.06",
    "lateral:0.08",
    "lateral:0.10",
    "lateral:0.12",
    "constant:0.05:0.08",
)

#: The file beside a variant's runs that holds their held-out evaluation.
FILE_NAME = "held-out.json"

#: What the file keeps of each evaluation.
KEYS = (
    "success_rate",
    "mean_walk_s",
    "mean_speed_mps",
    "mean_lateral_drift_m",
    "mean_roll_rms_rad",
    "failures",
)


def _kept(result: dict) -> dict:
    return {key: result[key] for key in KEYS}


def m2_held_out(
    run_dirs: Sequence[str | Path],
    changes: dict | None = None,
    episodes: int = 10,
    seed: int = 0,
    baselines: Sequence[str] = M2_BASELINES,
    batch: int = 1,
) -> dict:
    """The frozen agents of ``run_dirs`` and ``baselines`` on the same held-out episodes.

    ``changes`` (config fields, e.g. ``success_walk_s``, ``random_start``) apply to the runs'
    config, which must be one config for all of them. Returns ``episodes``, ``seed``,
    ``config``, ``agents`` (per run: its ``run_dir`` and the :data:`KEYS`),
    ``success_rate_median``, ``baselines`` (by name) and ``best_baseline`` (None without
    baselines); with ``batch``, the episodes walked in lockstep that many at a time (1: one at a
    time; see :func:`~biped.tasks.evaluate.evaluate`), and ``batch`` in the result.
    """
    if not run_dirs:
        raise ValueError("m2_held_out needs at least one run directory")
    saved = [load_checkpoint(Path(d) / "checkpoint.npz") for d in run_dirs]
    config: TWRLConfig = saved[0].config
    if any(s.config != config for s in saved[1:]):
        raise ValueError("the runs of m2_held_out must share one config (one study variant)")
    config = config.replace(**(changes or {}))
    agents = [
        {
            "run_dir": str(d),
            **_kept(evaluate(config, s.progress.learners, episodes, seed, batch=batch)),
        }
        for d, s in zip(run_dirs, saved, strict=True)
    ]
    named = {name: _kept(evaluate(config, name, episodes, seed, batch=batch)) for name in baselines}
    key = lambda n: (named[n]["success_rate"], named[n]["mean_walk_s"])  # noqa: E731
    best = max(named, key=key) if named else None
    return {
        "episodes": episodes,
        "seed": seed,
        "batch": batch,
        "config": config.to_dict(),
        "agents": agents,
        "success_rate_median": statistics.median(a["success_rate"] for a in agents),
        "baselines": named,
        "best_baseline": best,
    }


def variant_runs(
    parser: argparse.ArgumentParser, runs_dir: str | Path
) -> tuple[list[Path], TWRLConfig]:
    """The ``seed-NNN`` runs of one study variant under ``runs_dir``
    (:func:`~biped.experiments.run_dir.seed_run_dirs`) and their config (the first run's), for
    the M2 commands that need both (:mod:`biped.experiments.m2_pushes`,
    :mod:`biped.experiments.m2_dropping`); no run there is a usage error of ``parser``."""
    run_dirs = seed_run_dirs(runs_dir)
    if not run_dirs:
        parser.error(f"no seed-NNN/checkpoint.npz under {Path(runs_dir)}")
    return run_dirs, load_checkpoint(run_dirs[0] / "checkpoint.npz").config


def add_baseline_arguments(parser: argparse.ArgumentParser, verb: str, agents_only: str) -> None:
    """Give ``parser`` the baselines' options of the M2 commands (this one's and
    :mod:`biped.experiments.m2_pushes`'): ``--no-baselines`` (help ``agents_only``) and
    ``--baselines NAMES``, those to ``verb`` instead of all of :data:`M2_BASELINES`; read them
    with :func:`chosen_baselines`."""
    parser.add_argument("--no-baselines", action="store_true", help=agents_only)
    parser.add_argument(
        "--baselines",
        default=None,
        metavar="NAMES",
        help=f"comma-separated baselines to {verb} instead of all of M2_BASELINES",
    )


def chosen_baselines(parser: argparse.ArgumentParser, args: argparse.Namespace) -> tuple[str, ...]:
    """The baselines the options of :func:`add_baseline_arguments` name: none with
    ``--no-baselines``, those of ``--baselines``, else :data:`M2_BASELINES`; both options given
    is a usage error of ``parser``."""
    if args.baselines is None:
        return () if args.no_baselines else M2_BASELINES
    if args.no_baselines:
        parser.error("--baselines and --no-baselines exclude each other")
    return tuple(name for name in args.baselines.split(",") if name)


def main(argv: list[str] | None = None) -> int:
    """The command of the module's docstring."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs_dir", help="a study variant's directory of seed-NNN runs")
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0, help="the evaluation seed")
    parser.add_argument("--success-s", type=float, default=None, help="episode length (s)")
    parser.add_argument("--random-start", action="store_true")
    parser.add_argument(
        "--batch",
        type=int,
        default=1,
        help="episodes walked in lockstep on the batch simulator (default 1: one at a time)",
    )
    add_baseline_arguments(parser, "walk", "the agents only (the baselines elsewhere)")
    args = parser.parse_args(argv)
    root = Path(args.runs_dir)
    run_dirs = seed_run_dirs(root)
    changes: dict = {"random_start": True} if args.random_start else {}
    if args.success_s is not None:
        changes["success_walk_s"] = args.success_s
    baselines = chosen_baselines(parser, args)
    result = m2_held_out(run_dirs, changes, args.episodes, args.seed, baselines, args.batch)
    write_json(root / FILE_NAME, result)
    print(root / FILE_NAME)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
