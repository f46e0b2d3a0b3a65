"""Spring Flamingo learns where to put its feet, from zero knowledge (TW-RL).

Turkey Walking keeps the body's height and pitch with virtual springs and dampers; a Q-learner
over a CMAC chooses, at every touchdown, where the next swing foot lands. Trials run until the
robot fails (falls, or its speed leaves -0.1..1.3 m/s) and restart; learning ends at the first
trial that walks 100 s. Writes into --out: the run directory (config, per-trial CSV,
checkpoint, summary), the learning curve, the learned value map, the gait of the successful
trial and an animation of its first seconds.

Run: ``python examples/learn_to_walk.py [--quick] [--seed N] [--out DIR]``. With ``--quick``
success is 10 s of walking instead of 100 s.
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

from biped.experiments.plots import plot_runs
from biped.experiments.replay import record_trial
from biped.experiments.run import run_learning
from biped.tasks.twrl_config import TWRLConfig
from biped.viz.animate import animate


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="success at 10 s, not 100 s")
    parser.add_argument("--seed", type=int, default=0, help="seeds the run")
    parser.add_argument("--out", default="out", help="directory for the run and its figures")
    args = parser.parse_args(argv)
    config = TWRLConfig(success_walk_s=10.0, max_trials=60) if args.quick else TWRLConfig()
    out = Path(args.out)
    run_dir = out / "learn_to_walk_run"
    if run_dir.exists():
        shutil.rmtree(run_dir)  # this example learns from zero every time

    summary = run_learning(config, args.seed, run_dir)
    curve = ", ".join(f"{w:.1f}" for w in summary["walk_s_per_trial"])
    print(f"walking time per trial (s): {curve}")
    if summary["success"]:
        print(
            f"walked {config.success_walk_s:g} s at trial {summary['trials_to_success']}, "
            f"after {summary['sim_s']:.0f} s of simulated trials ({summary['wall_s']:.1f} s)"
        )
    else:
        print(f"no trial walked {config.success_walk_s:g} s in {summary['trials']} trials")

    for path in plot_runs(run_dir, out):
        print(f"wrote {path}")
    robot, record, walk = record_trial(run_dir, summary["trials"], every=10)
    shown = walk.t_s <= (2.0 if args.quick else 6.0)
    gif = animate(
        robot,
        walk.t_s[shown],
        walk.q[shown],
        out / "learned_walk.gif",
        title=f"trial {record.trial}",
    )
    print(f"wrote {gif}")
    return summary


if __name__ == "__main__":
    main()
