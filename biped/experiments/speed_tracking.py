"""Does a learned agent walk at the speed it is commanded? The bar of the speed-command study.

The study ``speed-commands`` (:mod:`biped.experiments.protocols`) learns with a command drawn
per trial from 0.3..0.9 m/s. Here each seed's final agent, frozen, walks held-out episodes with
one command held the whole walk (``speed_command_mps = (v, v)``, the config otherwise the
run's), for v in :data:`COMMANDS_MPS`; so do Raibert's rule and the capture point, whose
controller gets the same set point. The measure is ``mean_speed_mps`` of
:func:`~biped.tasks.evaluate.evaluate`: distance over time, the start (0.4 m/s) included. The
bar: within :data:`TOLERANCE_MPS` of v; an agent counts as within (:func:`tracks`) only if it
also walks the whole ``success_walk_s`` (a walk that falls after a second has the start's
speed, not the command's).

From the fixed start on flat ground nothing is random, so each (policy, command) is one walk
of ``success_walk_s``, counted ``episodes`` times.

Run: ``python -m biped.experiments.speed_tracking RUNS_DIR`` after (or while) ``biped sweep
--protocol speed-commands --out RUNS_DIR``; it writes ``RUNS_DIR/speed-commands/
speed_tracking.json``, which ``biped report`` shows.
"""

from __future__ import annotations

import argparse
import os
import statistics
from collections.abc import Sequence
from pathlib import Path

from biped.experiments.checkpoint import load_checkpoint
from biped.experiments.files import read_json, write_json
from biped.experiments.protocols import _slug, protocol_variants
from biped.tasks.evaluate import evaluate
from biped.tasks.twrl import action_set
from biped.tasks.twrl_config import TWRLConfig

#: The commands of the bar (m/s).
COMMANDS_MPS = (0.3, 0.6, 0.9)
#: How close the mean speed must come to the command (m/s).
TOLERANCE_MPS = 0.1
#: The study whose runs are measured by default, and the file the measurement goes to.
STUDY = "speed-commands"
#: The studies of one variant each that learn with speed commands (``--study``).
SPEED_STUDIES = ("speed-commands", "speed-commands-q0", "residual-speed-commands")
FILE_NAME = "speed_tracking.json"


def tracks(walk: dict, command_mps: float) -> bool:
    """Whether ``walk`` (one of an agent's rows) walked every episode within the tolerance."""
    close = abs(walk["mean_speed_mps"] - command_mps) <= TOLERANCE_MPS
    return walk["success_rate"] == 1.0 and close


def _walk(config: TWRLConfig, policy, command_mps: float, episodes: int, seed: int) -> dict:
    held = config.replace(speed_command_mps=(command_mps, command_mps))
    result = evaluate(held, policy, episodes=episodes, seed=seed)
    return {k: result[k] for k in ("mean_speed_mps", "success_rate", "mean_walk_s")}


def _constants(config: TWRLConfig, command_mps: float, episodes: int, seed: int) -> list[dict]:
    """Every action of the action set held every step, at ``command_mps``: its end position
    (``end_m``, m ahead of the hip), or with a residual set its correction of the base
    (``correction_m``), and walk."""
    actions = action_set(config)
    key = "correction_m" if actions.residual else "end_m"
    rows = []
    for i in range(actions.n_actions):
        walk = _walk(config, f"action:{i}", command_mps, episodes, seed)
        rows.append({key: actions.value_m(i), **walk})
    return rows


def speed_tracking(
    config: TWRLConfig,
    run_dirs: Sequence[str | os.PathLike[str]],
    commands_mps: Sequence[float] = COMMANDS_MPS,
    episodes: int = 1,
    seed: int = 0,
    baselines: bool = True,
) -> dict:
    """Each run's frozen agent, Raibert's rule and the capture point at each command.

    Without ``baselines`` the agents only (their rows have no ``raibert`` and
    ``capture_point``).

    Returns
    -------
    dict
        ``commands_mps``, ``tolerance_mps``, and per command (its text as the key) ``agents``
        (per seed: ``mean_speed_mps``, ``success_rate``, ``mean_walk_s``), ``within`` (how many
        agents :func:`tracks` the command), ``median_speed_mps`` and the baselines ``raibert``,
        ``capture_point`` and ``constants`` (every action of the action set held every step,
        each with its ``end_m``, or a residual set's ``correction_m``).
    """
    learners = [load_checkpoint(Path(d) / "checkpoint.npz").progress.learner for d in run_dirs]
    by_command = {}
    for v in commands_mps:
        agents = [_walk(config, learner, v, episodes, seed) for learner in learners]
        speeds = [a["mean_speed_mps"] for a in agents]
        by_command[f"{v:g}"] = {
            "agents": agents,
            "within": sum(1 for a in agents if tracks(a, v)),
            "median_speed_mps": statistics.median(speeds) if speeds else None,
        }
        if baselines:
            by_command[f"{v:g}"].update(
                raibert=_walk(config, "raibert", v, episodes, seed),
                capture_point=_walk(config, "capture-point", v, episodes, seed),
                constants=_constants(config, v, episodes, seed),
            )
    return {
        "commands_mps": [float(v) for v in commands_mps],
        "tolerance_mps": TOLERANCE_MPS,
        "episodes": episodes,
        "seed": seed,
        "by_command": by_command,
    }


def main(argv: list[str] | None = None) -> int:
    """``python -m biped.experiments.speed_tracking RUNS_DIR [--episodes N] [--seed S] [--study
    NAME]``.

    Measures every finished run (one with a ``summary.json``) of the study's variant under
    ``RUNS_DIR/NAME`` (``speed-commands`` by default, or another of :data:`SPEED_STUDIES`),
    each seed's walks cached in ``speed_tracking/seed-NNN.json`` (run again, it measures only
    the runs finished since), and writes the whole.
    """
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs_dir", help="where `biped sweep --protocol speed-commands` wrote")
    parser.add_argument("--episodes", type=int, default=1, help="held-out episodes (1)")
    parser.add_argument("--seed", type=int, default=0, help="their seed (0)")
    parser.add_argument(
        "--study", default=STUDY, choices=SPEED_STUDIES, help=f"whose runs ({STUDY})"
    )
    args = parser.parse_args(argv)
    (label, config), = protocol_variants(args.study)
    study = Path(args.runs_dir) / args.study
    runs = sorted(p.parent for p in (study / _slug(label)).glob("seed-*/summary.json"))
    cache = study / "speed_tracking"
    cache.mkdir(parents=True, exist_ok=True)
    if not runs:
        parser.error(f"no finished run under {study / _slug(label)}")
    path = cache / "baselines.json"
    if not path.exists():
        write_json(path, speed_tracking(config, [], episodes=args.episodes, seed=args.seed))
    baselines = read_json(path)
    per_seed = []
    for run in runs:
        path = cache / f"{run.name}.json"
        if not path.exists():
            measured = speed_tracking(
                config, [run], episodes=args.episodes, seed=args.seed, baselines=False
            )
            write_json(path, measured)
        per_seed.append(read_json(path))
    result = _merge(baselines, per_seed)
    result.update(variant=label, seeds=[int(run.name.partition("-")[2]) for run in runs])
    write_json(study / FILE_NAME, result)
    for v, row in result["by_command"].items():
        speeds = [round(a["mean_speed_mps"], 3) for a in row["agents"]]
        raibert = round(row["raibert"]["mean_speed_mps"], 3)
        print(v, row["within"], "of", len(speeds), speeds, "raibert", raibert)
    return 0


def _merge(baselines: dict, per_seed: Sequence[dict]) -> dict:
    """One :func:`speed_tracking` result from the baselines' (of no run) and those of one run
    each without baselines."""
    merged = {k: baselines[k] for k in ("commands_mps", "tolerance_mps", "episodes", "seed")}
    merged["by_command"] = {}
    for v, first in baselines["by_command"].items():
        agents = [a for result in per_seed for a in result["by_command"][v]["agents"]]
        speeds = [a["mean_speed_mps"] for a in agents]
        merged["by_command"][v] = {
            "agents": agents,
            "within": sum(1 for a in agents if tracks(a, float(v))),
            "median_speed_mps": statistics.median(speeds),
            "raibert": first["raibert"],
            "capture_point": first["capture_point"],
        }
        if "constants" in first:
            merged["by_command"][v]["constants"] = first["constants"]
    return merged


if __name__ == "__main__":
    raise SystemExit(main())
