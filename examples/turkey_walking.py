"""Turkey Walking, the original: speed by a horizontal virtual damper in double support.

Spring Flamingo starts with its legs parallel at 0.4 m/s and walks at the desired speed. Time
series (hip speed, height, pitch, gait states, foot forces) and a stick-figure strip go to --out.

    python examples/turkey_walking.py [--quick] [--speed 0.5] [--out DIR]
"""

from __future__ import annotations

import argparse
import json

from biped.control.presets import make_controller
from biped.robots import make_robot
from biped.tasks.walking import walk
from biped.viz.walk_plots import plot_time_series, save_walk_figures


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="5 s instead of 30 s")
    parser.add_argument("--speed", type=float, default=0.5, help="desired speed (m/s)")
    parser.add_argument("--out", default="out", help="directory for the figures")
    args = parser.parse_args(argv)
    duration = 5.0 if args.quick else 30.0
    robot = make_robot("spring-flamingo")
    controller = make_controller(robot, "double-support", args.speed)
    result = walk(robot, controller, duration, record=True, record_every=5)
    title = f"Turkey Walking (double-support damper) at {args.speed} m/s"
    figures = save_walk_figures(result.record, robot, args.out, title=title, stem="turkey")
    # Overlay the desired speed on the time series.
    fig = plot_time_series(result.record, title, desired_speed_mps=args.speed)
    fig.savefig(figures[0], dpi=110)
    report = {
        "walked_s": result.walked_s,
        "fell": result.fell,
        "mean_speed_mps": result.mean_speed_mps,
        "steps": result.steps,
        "figures": figures,
    }
    print(json.dumps(report, indent=2))
    return report


if __name__ == "__main__":
    main()
