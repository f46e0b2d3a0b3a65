"""Check the hand-derived VMC transform of the planar stance leg against Pinocchio.

At random configurations, the closed-form Jacobian d(x, z, pitch)/d(ankle, knee, hip) of
``biped.control.planar_leg`` is compared with the relative Jacobian of the body and foot frames
from Pinocchio; a histogram of the errors is written to --out.

    python examples/vmc_transform_check.py [--quick] [--out DIR]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from biped.control.planar_leg import stance_jacobian  # noqa: E402
from biped.control.vmc import FrameVMC  # noqa: E402
from biped.robots import make_robot  # noqa: E402


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="100 configurations, not 5000")
    parser.add_argument("--out", default="out", help="directory for the figure")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    n = 100 if args.quick else 5000
    robot = make_robot("spring-flamingo")
    spec = robot.spec
    vmc = FrameVMC(robot, "body", "left_foot")
    cols = [robot.joint_v_index(f"left_{j}") for j in ("ankle", "knee", "hip")]
    i = robot.joint_q_index("left_hip")
    rng = np.random.default_rng(args.seed)
    errors = np.zeros(n)
    for k in range(n):
        q = robot.neutral_configuration()
        q[2:] = rng.uniform(-np.pi, np.pi, robot.nq - 2)
        closed = stance_jacobian(q[2], q[i], q[i + 1], spec.thigh_length_m, spec.shin_length_m)
        errors[k] = np.abs(vmc.relative_jacobian(q)[:, cols] - closed).max()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.hist(np.log10(np.maximum(errors, 1e-18)), bins=40)
    ax.set_xlabel("log10 max |J_closed - J_pinocchio|")
    ax.set_ylabel("configurations")
    ax.set_title(f"closed-form vs Pinocchio stance Jacobian, {n} configurations")
    fig.tight_layout()
    fig.savefig(out / "vmc_transform_errors.png", dpi=110)
    plt.close(fig)
    report = {"configurations": n, "jacobian_max_abs_error": float(errors.max())}
    print(json.dumps(report, indent=2))
    return report


if __name__ == "__main__":
    main()
