"""The speed-control baselines side by side: double-support damper, fixed, Raibert, capture point.

Each controller walks at each desired speed; a table of mean speeds (last half of the walk) is
printed and plotted, and each walk's time series go to --out.

    python examples/baselines.py [--quick] [--out DIR]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from biped.control.presets import CONTROLLER_NAMES, make_controller  # noqa: E402
from biped.robots import make_robot  # noqa: E402
from biped.tasks.walking import walk  # noqa: E402
from biped.viz.walk_plots import save_walk_figures  # noqa: E402


def main(argv: list[str] | None = None) -> list[dict]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="10 s walks at two speeds")
    parser.add_argument("--out", default="out", help="directory for the figures")
    args = parser.parse_args(argv)
    duration = 10.0 if args.quick else 60.0
    speeds = (0.4, 0.7) if args.quick else (0.3, 0.4, 0.5, 0.7, 1.0)
    robot = make_robot("spring-flamingo")
    rows = []
    for name in CONTROLLER_NAMES:
        for speed in speeds:
            result = walk(
                robot, make_controller(robot, name, speed), duration, record=True, record_every=5
            )
            half = result.mean_speed_between(duration / 2, duration) if not result.fell else None
            rows.append(
                {
                    "controller": name,
                    "desired_speed_mps": speed,
                    "walked_s": result.walked_s,
                    "fell": result.fell,
                    "mean_speed_last_half_mps": half,
                    "steps": result.steps,
                }
            )
            if speed == speeds[-1]:
                save_walk_figures(
                    result.record,
                    robot,
                    args.out,
                    title=f"{name} at {speed} m/s",
                    stem=f"baseline_{name}",
                )
    fig, ax = plt.subplots(figsize=(6, 5))
    for name in CONTROLLER_NAMES:
        pts = [
            (r["desired_speed_mps"], r["mean_speed_last_half_mps"])
            for r in rows
            if r["controller"] == name and r["mean_speed_last_half_mps"] is not None
        ]
        if pts:
            ax.plot(*zip(*pts, strict=True), marker="o", label=name)
    ax.plot([0, max(speeds)], [0, max(speeds)], color="k", lw=0.8, ls="--", label="desired")
    ax.set_xlabel("desired speed (m/s)")
    ax.set_ylabel("mean speed, last half (m/s)")
    ax.legend()
    fig.tight_layout()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "baselines_speed.png", dpi=110)
    plt.close(fig)
    print(json.dumps(rows, indent=2))
    return rows


if __name__ == "__main__":
    main()
