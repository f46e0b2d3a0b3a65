"""Speed of M2's leg kernels (biped.control.spatial_leg) against the Pinocchio transform.

Prints one JSON object: microseconds per call of ``SpatialLeg.stance_torques``,
``relative_jacobian``, ``ankle_in_hip``, ``swing_ik``, ``ankle_torque_bounds`` and
``LegPairSensing.sense`` (both legs' sensing and ``J_rel^T`` in one call) (the Python
methods, and the Numba kernels called directly, as a compiled controller would), beside one
``FrameVMC.torques`` call measured in the same run, and the ratios to it. Each figure is the
best of ``--repeats`` loops over seeded random configurations, and includes the loop's own cost
(``loop_overhead_us``, reported).

Run: ``python benchmarks/bench_spatial_leg.py [--calls 20000] [--repeats 5]``
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from biped.control.spatial_leg import (
    LegPairSensing,
    SpatialLeg,
    stance_torques_into,
    swing_ik_into,
)
from biped.control.vmc import FrameVMC
from biped.robots import make_robot


def _best_us(call: Callable[[int], object], calls: int, repeats: int) -> float:
    """Best time per call (us) over ``repeats`` loops of ``calls`` calls, ``call(i)``."""
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for i in range(calls):
            call(i)
        best = min(best, time.perf_counter() - t0)
    return 1e6 * best / calls


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=20000, help="calls per timed loop")
    parser.add_argument("--repeats", type=int, default=5, help="timed loops; the best counts")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)

    robot = make_robot("m2")
    leg = SpatialLeg(robot, "left")
    vmc = FrameVMC(robot, "body", leg.foot_frame)
    rng = np.random.default_rng(args.seed)
    n = 256
    qs = np.empty((n, robot.nq))
    for i in range(n):
        qs[i] = pin.randomConfiguration(robot.model, -np.ones(robot.nq), np.ones(robot.nq))
    wrenches = rng.uniform(-200.0, 200.0, (n, 6))
    targets = rng.uniform([-0.3, -0.1, -0.8], [0.3, 0.25, -0.6], (n, 3))
    rpys = rng.uniform(-0.2, 0.2, (n, 3))
    out6 = np.empty(6)
    sensing = LegPairSensing(robot)
    vs = rng.normal(size=(n, robot.nv))
    forces = rng.uniform(0.0, 100.0, (len(robot.contact_points), 3))
    calls, repeats = args.calls, args.repeats
    g, qi, ax, quat, lengths = leg.geometry, leg.q_index, leg.axes, leg.quat_index, leg.lengths_m

    timings = {
        # The loop and the argument look-ups alone, included in every figure below.
        "loop_overhead_us": lambda i: (qs[i % n], wrenches[i % n]),
        "frame_vmc_torques_us": lambda i: vmc.torques(qs[i % n], wrenches[i % n]),
        "stance_torques_us": lambda i: leg.stance_torques(qs[i % n], wrenches[i % n]),
        "stance_torques_kernel_us": lambda i: stance_torques_into(
            qs[i % n], qi, quat, g, ax, wrenches[i % n], out6
        ),
        "relative_jacobian_us": lambda i: leg.relative_jacobian(qs[i % n]),
        "ankle_in_hip_us": lambda i: leg.ankle_in_hip(qs[i % n]),
        "swing_ik_us": lambda i: leg.swing_ik(targets[i % n], rpys[i % n], 0.1),
        "swing_ik_kernel_us": lambda i: swing_ik_into(
            targets[i % n], rpys[i % n], 0.1, g, lengths, out6
        ),
        "ankle_torque_bounds_us": lambda i: leg.ankle_torque_bounds(150.0, 0.01, 5.0, -3.0, 0.05),
        "sense_both_legs_us": lambda i: sensing.sense(qs[i % n], vs[i % n], forces),
    }
    for call in timings.values():
        call(0)  # compile (or load from the cache) before timing
    out: dict[str, object] = {"robot": robot.name, "calls": calls, "repeats": repeats}
    for name, call in timings.items():
        out[name] = _best_us(call, calls, repeats)
    baseline = out["frame_vmc_torques_us"]
    for name in timings:
        if name not in ("frame_vmc_torques_us", "loop_overhead_us"):
            out[name.replace("_us", "_vs_frame_vmc")] = out[name] / baseline
    print(json.dumps(out, indent=2))
    return out


if __name__ == "__main__":
    main()
