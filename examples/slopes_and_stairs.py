"""Turkey Walking off flat ground: slopes up and down, random slopes, stairs up and down, courses.

Both robots, Spring Flamingo (planar) and M2 (3D), each on the terrains of issue 12's bars for
it. Raibert placement walks each terrain twice: blind (``terrain_knowledge`` "none": heights from
the stance foot, the seed's controller) and knowing the terrain ("next-step": the slope under
each foot and the ground where the swing lands, :mod:`biped.control.terrain_sense`; on M2 also
footholds off the stair risers, :mod:`biped.control.footholds`). Every terrain is a ``--terrain``
spec of ``biped walk`` and ``biped learn``, the random ones drawn from one seed. The figure of
each robot draws, per terrain, the ground under the robot, the hip's path of both walks and stick
figures of the knowing walk along the way (M2 seen from its side); the printout says how each
walk ended. Stepping down is the hard case for the blind planar robot: the swing foot, aimed by
the hip's height above the stance foot, meets the lower tread late; for M2 it is stepping up,
its 0.2 m soles catching the risers.

Run: ``python examples/slopes_and_stairs.py [--robot spring-flamingo|m2|both] [--quick]
[--duration S] [--out DIR]``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from biped.control.presets import make_controller, make_controller_3d  # noqa: E402
from biped.dynamics import parse_terrain_spec  # noqa: E402
from biped.robots import make_robot  # noqa: E402
from biped.tasks.walking import walk  # noqa: E402
from biped.viz.animate import Skeleton, figure_points  # noqa: E402

#: Every terrain Spring Flamingo walks, by its ``--terrain`` spec.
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
#: Every terrain M2 walks (its bars: 0.1 rad slopes and random slopes, 3 cm stairs).
TERRAINS_M2 = {
    "up a 0.1 rad slope": "slope:0.1",
    "down a 0.1 rad slope": "slope:-0.1",
    "random slopes up to 0.1 rad": "random-slopes:0.1",
    "stairs up, 3 cm rises, 0.3 m treads": "stairs:0.03:0.3",
    "stairs down, 3 cm rises, 0.3 m treads": "stairs:-0.03:0.3",
    "stairs up, 3 cm rises, 0.25-0.4 m treads": "stairs:0.03:0.25..0.4",
}
#: What the controller knows in the two walks of each terrain.
KNOWLEDGE = ("none", "next-step")


def _walk(robot, terrain, knowledge: str, duration_s: float):
    make = make_controller if robot.planar else make_controller_3d
    controller = make(robot, "raibert", 0.5)
    if knowledge != "none":
        controller.set_terrain(terrain, knowledge)
    return walk(robot, controller, duration_s, terrain=terrain, record=True, record_every=20)


def _ending(result) -> str:
    if result.fell:
        return f"fell at {result.walked_s:.1f} s ({result.fall_reason})"
    return f"walked {result.walked_s:.0f} s"


def walk_terrains(robot, terrains: dict[str, str], duration_s: float, seed: int, out: Path):
    """Walk ``robot`` on each terrain blind and knowing it; draw the figure; how each walk ended."""
    up = 1 if robot.planar else 2  # the index of the base's height in q
    skeleton = Skeleton.of(robot)
    data = robot.model.createData()
    fig, axes = plt.subplots(len(terrains), 1, figsize=(10, 2.2 * len(terrains)))
    outcomes = {}
    for ax, (name, text) in zip(axes, terrains.items(), strict=True):
        terrain = parse_terrain_spec(text).make(np.random.default_rng(seed))
        results = {k: _walk(robot, terrain, k, duration_s) for k in KNOWLEDGE}
        x_all = np.concatenate([r.record.q[:, 0] for r in results.values()])
        xs = np.linspace(min(x_all.min(), 0.0) - 0.3, x_all.max() + 0.5, 800)
        ax.plot(xs, [terrain.height_m(v) for v in xs], color="0.4", lw=1.5)
        for knowledge, colour in zip(KNOWLEDGE, ("tab:red", "tab:green"), strict=True):
            rec = results[knowledge].record
            ax.plot(rec.q[:, 0], rec.q[:, up], color=colour, lw=1, label=f"hip, {knowledge}")
        rec = results[KNOWLEDGE[-1]].record
        for k in np.linspace(0, len(rec.t_s) - 1, 12).astype(int):
            for a, b, _ in figure_points(robot, skeleton, data, rec.q[k]):
                ax.plot([a[0], b[0]], [a[2], b[2]], color="k", lw=0.7, alpha=0.6)
        endings = "; ".join(f"{k}: {_ending(r)}" for k, r in results.items())
        ax.set_title(f"{robot.name}, {name} ({text}): {endings}", fontsize=8)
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
                f"{robot.name}, {name}, {knowledge}: {_ending(result)}; mean speed "
                f"{result.mean_speed_mps:.2f} m/s; climbed {climbed:+.2f} m"
            )
    axes[0].legend(fontsize=7, loc="upper left")
    axes[-1].set_xlabel("x (m)")
    fig.tight_layout()
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"slopes_and_stairs_{robot.name}.png"
    fig.savefig(path, dpi=80)
    plt.close(fig)
    print(f"wrote {path}")
    return outcomes


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--robot", choices=("spring-flamingo", "m2", "both"), default="both",
        help="which robot walks its terrains (default both)",
    )  # fmt: skip
    parser.add_argument("--quick", action="store_true", help="5 s walks instead of 20 s")
    parser.add_argument("--duration", type=float, default=None, help="seconds per walk")
    parser.add_argument("--seed", type=int, default=0, help="seeds the random terrains")
    parser.add_argument("--out", default="out", help="directory for the figures")
    args = parser.parse_args(argv)
    duration = args.duration or (5.0 if args.quick else 20.0)
    names = ("spring-flamingo", "m2") if args.robot == "both" else (args.robot,)
    terrains = {"spring-flamingo": TERRAINS, "m2": TERRAINS_M2}
    return {
        name: walk_terrains(make_robot(name), terrains[name], duration, args.seed, Path(args.out))
        for name in names
    }


if __name__ == "__main__":
    main()
