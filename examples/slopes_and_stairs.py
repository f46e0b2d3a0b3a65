"""Turkey Walking off flat ground: slopes, random slopes and stairs, with no terrain knowledge.

The controller sees only its joints and its feet's forces: heights are measured from the stance
foot, so a slope or a step needs no map. Raibert placement walks each terrain for --duration
seconds; the figure draws the terrain, the hip's path above it, and stick figures along the way.
Stepping down stairs is the hard case: the swing foot, aimed by the hip's height above the
stance foot, meets the lower tread late (the printout says how each walk ended).

Run: ``python examples/slopes_and_stairs.py [--quick] [--out DIR]``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from biped.control.presets import make_controller  # noqa: E402
from biped.dynamics import random_slopes, slope, steps  # noqa: E402
from biped.robots import make_robot  # noqa: E402
from biped.tasks.walking import walk  # noqa: E402
from biped.viz.walk_plots import stick_points  # noqa: E402

TERRAINS = {
    "up a 0.1 rad slope": lambda: slope(0.1),
    "down a 0.1 rad slope": lambda: slope(-0.1),
    "random slopes up to 0.1 rad": lambda: random_slopes(np.random.default_rng(0), 0.1),
    "stairs up, 5 cm steps": lambda: steps(0.05, 0.6, 30, start_m=1.0),
    "stairs down, 5 cm steps": lambda: steps(-0.05, 0.6, 30, start_m=1.0),
}


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="5 s walks instead of 20 s")
    parser.add_argument("--duration", type=float, default=None, help="seconds per walk")
    parser.add_argument("--out", default="out", help="directory for the figure")
    args = parser.parse_args(argv)
    duration = args.duration or (5.0 if args.quick else 20.0)
    robot = make_robot("spring-flamingo")
    fig, axes = plt.subplots(len(TERRAINS), 1, figsize=(10, 2.2 * len(TERRAINS)))
    outcomes = {}
    for ax, (name, make) in zip(axes, TERRAINS.items(), strict=True):
        terrain = make()
        controller = make_controller(robot, "raibert", 0.5)
        result = walk(robot, controller, duration, terrain=terrain, record=True, record_every=20)
        rec = result.record
        x = rec.q[:, 0]
        xs = np.linspace(min(x.min(), 0.0) - 0.3, x.max() + 0.5, 400)
        ax.plot(xs, [terrain.height_m(v) for v in xs], color="0.4", lw=1.5)
        ax.plot(x, rec.q[:, 1], color="tab:green", lw=1, label="hip")
        for k in np.linspace(0, len(rec.t_s) - 1, 12).astype(int):
            for line in stick_points(robot, rec.q[k]).values():
                ax.plot(line[:, 0], line[:, 1], color="k", lw=0.7, alpha=0.6)
        climbed = terrain.height_m(x[-1]) - terrain.height_m(x[0])
        ending = (
            f"fell at {result.walked_s:.1f} s ({result.fall_reason})"
            if result.fell
            else (f"walked {result.walked_s:.0f} s")
        )
        ax.set_title(
            f"{name}: {ending}, {result.mean_speed_mps:.2f} m/s, climbed {climbed:+.2f} m",
            fontsize=9,
        )
        ax.set_aspect("equal")
        ax.set_ylabel("z (m)")
        outcomes[name] = {"fell": result.fell, "walked_s": result.walked_s, "climbed_m": climbed}
        print(
            f"{name}: {ending}; mean speed {result.mean_speed_mps:.2f} m/s; "
            f"climbed {climbed:+.2f} m"
        )
    axes[-1].set_xlabel("x (m)")
    fig.tight_layout()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "slopes_and_stairs.png"
    fig.savefig(path, dpi=80)
    plt.close(fig)
    print(f"wrote {path}")
    return outcomes


if __name__ == "__main__":
    main()
