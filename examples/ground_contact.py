"""The compliant ground, checked against the answers of a first physics course.

A block dropped on flat ground sinks until its springs carry its weight, ``m g / (n k)``; on a
slope it sticks while ``tan(slope) < mu`` and otherwise slides with acceleration
``g (sin - mu cos)``. Writes ``ground_contact.png``: penetration against time, and the speed
along the slope for a sticking and a sliding case, each beside the analytic answer.

Run: ``python examples/ground_contact.py [--quick] [--out DIR]``.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from biped.dynamics import GroundContact, Simulator, flat, slope  # noqa: E402
from biped.robots import GRAVITY_MPS2  # noqa: E402
from biped.robots.block import BlockSpec, build_block  # noqa: E402


def settle(duration_s: float) -> tuple[np.ndarray, np.ndarray, float]:
    """Drop a 12 kg block from 2 cm; return time, mean penetration and m g / (n k)."""
    spec = BlockSpec(mass_kg=12.0)
    block = build_block(spec)
    contact = GroundContact()
    sim = Simulator(block, terrain=flat(), contact=contact)
    q = block.neutral_configuration()
    q[1] += 0.02
    sim.reset(q)
    t, depth = [], []
    for _ in range(int(duration_s / sim.control_period_s)):
        sim.step(np.zeros(0))
        t.append(sim.t_s)
        depth.append(sim.point_depth_m.mean())
    n = len(block.contact_points)
    return (
        np.array(t),
        np.array(depth),
        spec.mass_kg * GRAVITY_MPS2 / (n * contact.normal_stiffness_n_per_m),
    )


def slide(angle_rad: float, mu: float, duration_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Speed of a block along a slope (m/s, positive downhill) against time."""
    spec = BlockSpec(mass_kg=5.0, length_m=0.3, height_m=0.05)
    block = build_block(spec)
    sim = Simulator(block, terrain=slope(angle_rad), contact=GroundContact(friction_coefficient=mu))
    q = block.neutral_configuration()
    q[1] = spec.height_m / 2 / math.cos(angle_rad)
    q[2] = -angle_rad  # the block's bottom parallel to the slope
    sim.reset(q)
    downhill = np.array([-math.cos(angle_rad), -math.sin(angle_rad)])
    t, speed = [], []
    for _ in range(int(duration_s / sim.control_period_s)):
        sim.step(np.zeros(0))
        t.append(sim.t_s)
        speed.append(sim.v[:2] @ downhill)
    return np.array(t), np.array(speed)


def main(argv: list[str] | None = None) -> Path:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter runs")
    parser.add_argument("--out", default="out", help="directory for the figure")
    args = parser.parse_args(argv)
    duration = 0.5 if args.quick else 1.5
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    t, depth, expected = settle(duration)
    ax1.plot(t, depth * 1e3, label="simulated, mean over the corners")
    ax1.axhline(expected * 1e3, color="k", ls="--", label="m g / (n k)")
    ax1.set(
        xlabel="time (s)",
        ylabel="penetration (mm; < 0 above ground)",
        title="A block settles on flat ground",
    )
    ax1.legend()
    mu = 0.7
    for angle in (0.5, 0.7):
        t, speed = slide(angle, mu, duration)
        accel = max(GRAVITY_MPS2 * (math.sin(angle) - mu * math.cos(angle)), 0.0)
        label = f"slope {math.degrees(angle):.0f} deg, tan = {math.tan(angle):.2f}"
        ax2.plot(t, speed, label=label)
        ax2.plot(t, accel * (t - t[0]), color="k", ls=":", lw=2)
        print(
            f"{label}: mu = {mu}, {'slides' if accel > 0 else 'sticks'}; "
            f"analytic acceleration {accel:.3f} m/s^2, final speed {speed[-1]:.3f} m/s"
        )
    ax2.set(
        xlabel="time (s)",
        ylabel="speed down the slope (m/s)",
        title=f"Stick or slip (mu = {mu}); dotted: g (sin - mu cos) t",
    )
    ax2.legend()
    fig.tight_layout()
    path = out / "ground_contact.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    print(f"settled penetration {depth[-1] * 1e3:.3f} mm, m g / (n k) = {expected * 1e3:.3f} mm")
    print(f"wrote {path}")
    return path


if __name__ == "__main__":
    main()
