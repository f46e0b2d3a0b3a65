"""How hard is a push study? The baselines' held-out success over push levels.

``python -m biped.experiments.push_levels OUT.json --levels 3,4,5,6,8,10 --policies
raibert,capture-point,constant:0.15 [--speed-window LOW:HIGH] [--desired-speed V] [--study
NAME]`` walks each baseline on the held-out episodes of the default task (fixed start, ankle
control), or of a study's task (its base config in :data:`~biped.experiments.protocols.STUDIES`),
with pushes of up to each level (:attr:`~biped.tasks.twrl_config.TWRLConfig.pushes_max_ns`), and
writes one row per (level, policy, speed window, desired speed): the success rate, the mean walk
and the failures by kind. A study whose
baselines all walk every episode, or none, cannot tell a learner from them; the level where
Raibert's rule walks some of them can (docs/learning.md, "Pushes: which level tests the foot
placement").
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Sequence
from pathlib import Path

from biped.experiments.files import write_json
from biped.tasks.evaluate import evaluate
from biped.tasks.twrl_config import TWRLConfig
from biped.validation import parse_speed_range


def push_level_rows(
    levels_ns: Sequence[float],
    policies: Sequence[str],
    speed_window_mps: tuple[float, float] | None = None,
    episodes: int = 20,
    seed: int = 0,
    batch: int = 20,
    base: TWRLConfig | None = None,
    desired_speed_mps: float | None = None,
) -> list[dict]:
    """One row per (level, policy): ``evaluate`` of the policy under ``base`` (the defaults)
    with pushes of up to the level (N s) and, if given, the speed window (m/s) and the desired
    speed (m/s: the ankle control's set point and the rules' v_d)."""
    base = TWRLConfig() if base is None else base
    if speed_window_mps is not None:
        base = base.replace(speed_window_mps=tuple(speed_window_mps))
    if desired_speed_mps is not None:
        base = base.replace(desired_speed_mps=float(desired_speed_mps))
    rows = []
    for level in levels_ns:
        config = base.replace(pushes_max_ns=float(level))
        for policy in policies:
            result = evaluate(config, policy, episodes=episodes, seed=seed, batch=batch)
            rows.append(
                {
                    "pushes_max_ns": float(level),
                    "policy": policy,
                    "speed_window_mps": list(config.speed_window_mps),
                    "desired_speed_mps": config.desired_speed_mps,
                    "success_rate": result["success_rate"],
                    "mean_walk_s": result["mean_walk_s"],
                    "failures": result["failures"],
                    "walk_s_per_episode": result["walk_s_per_episode"],
                }
            )
    return rows


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", help="the JSON file to write")
    parser.add_argument("--levels", required=True, help="push levels MAX_NS, comma-separated")
    parser.add_argument("--policies", required=True, help="baselines, comma-separated")
    parser.add_argument(
        "--speed-window", default=None, metavar="LOW:HIGH",
        help="the failure checks' speed window (m/s); write a negative LOW as --speed-window=-1:2",
    )
    parser.add_argument(
        "--desired-speed", type=float, default=None, metavar="V",
        help="the ankle control's set point and the rules' v_d (m/s); default the task's",
    )
    parser.add_argument(
        "--study", default=None, metavar="NAME",
        help="walk the task of this study of biped.experiments.protocols (its base config) "
        "instead of the defaults; --speed-window and --desired-speed override it",
    )
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0, help="the evaluation seed")
    parser.add_argument("--batch", type=int, default=20)
    args = parser.parse_args(argv)
    try:
        levels = [float(x) for x in args.levels.split(",")]
        window = parse_speed_range(args.speed_window, "--speed-window")
    except ValueError as err:
        parser.error(f"--levels are numbers, --speed-window LOW:HIGH in m/s ({err})")
    base = None
    if args.study is not None:
        from biped.experiments.protocols import STUDIES

        if args.study not in STUDIES:
            parser.error(f"--study must be one of {', '.join(STUDIES)}; got {args.study!r}")
        base = TWRLConfig(**STUDIES[args.study])
    rows = push_level_rows(
        levels, args.policies.split(","), window, args.episodes, args.seed, args.batch, base,
        args.desired_speed,
    )  # fmt: skip
    write_json(
        Path(os.fspath(args.out)),
        {"episodes": args.episodes, "evaluation_seed": args.seed, "batch": args.batch,
         "study": args.study, "rows": rows},
    )  # fmt: skip
    for row in rows:
        print(
            f"{row['pushes_max_ns']:g} N s {row['policy']} {row['speed_window_mps']} "
            f"v_d {row['desired_speed_mps']:g}: "
            f"{row['success_rate']:.2f} {row['failures']}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
