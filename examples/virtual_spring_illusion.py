"""The illusion of virtual model control: standing on a virtual spring, the robot is a mass on it.

Spring Flamingo stands in double support; a vertical virtual spring k and damper b act between
the ground and its hip, with the weight as feed-forward. After a 1 cm step in the desired height
the hip moves like a mass-spring-damper of the robot's mass m: natural frequency sqrt(k/m),
damping ratio b/(2 sqrt(k m)). The responses and the ideal ones are plotted into --out.

    python examples/virtual_spring_illusion.py [--quick] [--out DIR]
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from biped.robots import make_robot  # noqa: E402
from biped.tasks.vmc_check import fit_second_order, height_step_response  # noqa: E402


def ideal_step(t: np.ndarray, wn: float, zeta: float, step_m: float) -> np.ndarray:
    """Response of a mass-spring-damper to a unit-step set point, scaled by ``step_m``."""
    wd = wn * math.sqrt(1.0 - zeta * zeta)
    decay = np.exp(-zeta * wn * t)
    return step_m * (1.0 - decay * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t)))


def main(argv: list[str] | None = None) -> list[dict]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="one (k, b) pair, shorter run")
    parser.add_argument("--out", default="out", help="directory for the figure")
    args = parser.parse_args(argv)
    pairs = [(1000.0, 60.0)] if args.quick else [(1000.0, 60.0), (2500.0, 150.0), (600.0, 30.0)]
    duration = 1.0 if args.quick else 2.0
    robot = make_robot("spring-flamingo")
    m = robot.total_mass_kg
    fig, ax = plt.subplots(figsize=(8, 4))
    rows = []
    for k, b in pairs:
        t, z = height_step_response(robot, k, b, step_m=0.01, duration_s=duration)
        wn, zeta = fit_second_order(t, z)
        wn_p, zeta_p = math.sqrt(k / m), b / (2.0 * math.sqrt(k * m))
        rows.append(
            {
                "k_n_per_m": k,
                "b_ns_per_m": b,
                "wn_predicted_radps": wn_p,
                "wn_measured_radps": wn,
                "zeta_predicted": zeta_p,
                "zeta_measured": zeta,
            }
        )
        line = ax.plot(t, 1000.0 * (z - z[0]), label=f"k={k:g} N/m, b={b:g} N s/m")[0]
        ax.plot(
            t, 1000.0 * ideal_step(t, wn_p, zeta_p, z[-1] - z[0]), ls="--", color=line.get_color()
        )
    ax.set_xlabel("time after the step (s)")
    ax.set_ylabel("hip height change (mm)")
    ax.set_title(f"virtual spring on a {m:.2f} kg robot (dashed: ideal mass-spring-damper)")
    ax.legend()
    fig.tight_layout()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "virtual_spring_illusion.png", dpi=110)
    plt.close(fig)
    print(json.dumps(rows, indent=2))
    return rows


if __name__ == "__main__":
    main()
