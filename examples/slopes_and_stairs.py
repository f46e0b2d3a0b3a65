"""Turkey Walking off flat ground: slopes up and down, random slopes, stairs up and down, courses.

Raibert placement walks each terrain twice: blind (``terrain_knowledge`` "none": heights from the
stance foot, the seed's controller) and knowing the terrain ("next-step": the slope under each
foot and the ground where the swing lands, :mod:`biped.control.terrain_sense`). Every terrain is
a ``--terrain`` spec of ``biped walk`` and ``biped learn``, the random ones drawn from one seed.
The figure draws, per terrain, the ground under the robot, the hip's path of both walks and stick
figures of the knowing walk along the way; the printout says how each walk ended. Stepping down
is the hard case: blind, the swing foot, aimed by the hip's height above the stance foot, meets
the lower tread late.

Run: ``python examples/slopes_and_stairs.py [--quick] [--duration S] [--out DIR]``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from biped.control.presets import make_controller  # noqa: E402
from biped.dynamics import parse_terrain_spec  # noqa: E402
from biped.robots import make_robot  # noqa: E402
from biped.tasks.walking import walk  # noqa: E402
from biped.viz.walk_plots import stick_points  # noqa: E402

#: Every terrain walked, by its ``--terrain`` spec.
TERRAINS = {
    "up a 0.15 rad slope": "slope:0.15",
    "down a 0.15 rad slope": "slope:-0.15",
    "random slopes up to 0.15 rad": "random-slopes:0.15",
    "stairs up, 5 cm rises, 0.3 m treads": "stairs:0.05:0.3",
    "stairs down, 5 cm rises, 0.3 m treads": "stairs:-0.05:0.3",
    "stairs up, 3-8 cm rises, 0.25-0.4 m treads": "stairs:0.03..0.08:0.25..0.4",
    "flights up and down, 3-8 cm rises": "random-stairs:0.03..0.08:0.25..0.4",
    "a mixed course: flights and 0.15 rad slopes": "mixed:0.15:0.03..0.08:0.25..0.4",
}
#: What the controller knows in the two walks of each terrain.
KNOWLEDGE = ("none", "next-step")


def _walk(robot, terrain, knowledge: str, duration_s: float):
    controller = make_controller(robot, "raibert", 0.5)
    if knowledge != "none":
        controller.set_terrain(terrain, knowledge)
    return walk(robot, controller, duration_s, terrain=terrain, record=True, record_every=20)


def _ending(result) -> str:
    if result.fell:
        return f"fell at {result.walked_s:.1f} s ({result.fall_reason})"
    return f"walked {result.walked_s:.0f} s"


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="5 s walks instead of 20 s")
    parser.add_argument("--duration", type=float, default=None, help="seconds per walk")
    parser.add_argument("--seed", type=int, default=0, help="seeds the random terrains")
    parser.add_argument("--out", default="out", help="directory for the figure")
    args = parser.parse_args(argv)
    duration = args.duration or (5.0 if args.quick else 20.0)
    robot = make_robot("spring-flamingo")
    fig, axes = plt.subplots(len(TERRAINS), 1, figsize=(10, 2.2 * len(TERRAINS)))
    outcomes = {}
    for ax, (name, text) in zip(axes, TERRAINS.items(), strict=True):
        terrain = parse_terrain_spec(text).make(np.random.default_rng(args.seed))
        results = {k: _walk(robot, terrain, k, duration) for k in KNOWLEDGE}
        x_all = np.concatenate([r.record.q[:, 0] for r in results.values()])
        xs = np.linspace(min(x_all.min(), 0.0) - 0.3, x_all.max() + 0.5, 800)
        ax.plot(xs, [terrain.height_m(v) for v in xs], color="0.4", lw=1.5)
        for knowledge, colour in zip(KNOWLEDGE, ("tab:red", "tab:green"), strict=True):
            rec = results[knowledge].record
            ax.plot(rec.q[:, 0], rec.q[:, 1], color=colour, lw=1, label=f"hip, {knowledge}")
        rec = results[KNOWLEDGE[-1]].record
        for k in np.linspace(0, len(rec.t_s) - 1, 12).astype(int):
            for line in stick_points(robot, rec.q[k]).values():
                ax.plot(line[:, 0], line[:, 1], color="k", lw=0.7, alpha=0.6)
        endings = "; ".join(f"{k}: {_ending(r)}" for k, r in results.items())
        ax.set_title(f"{name} ({text}): {endings}", fontsize=8)
        ax.set_aspect("equal")
        ax.set_ylabel("z (m)")
        outcomes[name] = {}
        for knowledge, result in results.items():
            x = result.record.q[:, 0]
            climbed = terrain.height_m(x[-1]) - terrain.height_m(x[0])
            outcomes[name][knowledge] = {
                "fell": result.fell, "walked_s": result.walked_s, "climbed_m": climbed,
            }  # fmt: skip
            print(
                f"{name}, {knowledge}: {_ending(result)}; mean speed "
                f"{result.mean_speed_mps:.2f} m/s; climbed {climbed:+.2f} m"
            )
    axes[0].legend(fontsize=7, loc="upper left")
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
