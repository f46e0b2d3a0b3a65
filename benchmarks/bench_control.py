"""Speed of the control half: the controller tick, and closed-loop walking against physics alone.

Prints JSON:

- ``controller_us_per_tick``: sensors to torques (state machine, virtual components, closed-form
  VMC, swing IK), replayed over the sensor readings of a real walk;
- ``real_time_factor``: simulated seconds per wall second of the closed-loop walk (controller at
  1 kHz, physics at 2 kHz);
- ``physics_only_real_time_factor``: the same run's torques replayed open loop, physics alone;
- ``physics_us_per_control_period`` beside ``controller_us_per_tick``.

Run: ``python benchmarks/bench_control.py [--duration 20] [--controller raibert] [--speed 0.7]``
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from biped.control.presets import make_controller
from biped.dynamics import Simulator
from biped.robots import make_robot
from biped.tasks.walking import start_state, walk


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="walk length (s)")
    parser.add_argument("--controller", default="raibert")
    parser.add_argument("--speed", type=float, default=0.7, help="desired speed (m/s)")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)

    robot = make_robot("spring-flamingo")
    make = lambda: make_controller(robot, args.controller, args.speed)  # noqa: E731
    walk(robot, make(), 1.0)  # compile the Numba kernels

    # Closed loop.
    closed = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        result = walk(robot, make(), args.duration)
        closed.append(time.perf_counter() - t0)
    if result.fell:
        raise RuntimeError(f"the benchmark walk fell: {result.fall_reason}")

    # Record the sensors and torques of one walk, to replay each half alone.
    sim = Simulator(robot)
    q, v = start_state(robot)
    sensors = sim.reset(q, v)
    controller = make()
    controller.reset(0.0)
    n = int(round(args.duration / sim.control_period_s))
    qs = np.zeros((n, robot.nq))
    vs = np.zeros((n, robot.nv))
    fs = np.zeros((n,) + sensors.point_force_n.shape)
    taus = np.zeros((n, len(robot.actuated_joints)))
    for i in range(n):
        qs[i], vs[i], fs[i] = sensors.q, sensors.v, sensors.point_force_n
        taus[i] = controller.control(i * 1e-3, sensors.q, sensors.v, sensors.point_force_n)
        sensors = sim.step(taus[i])

    ctrl = []
    for _ in range(args.repeats):
        controller = make()
        controller.reset(0.0)
        control = controller.control
        t0 = time.perf_counter()
        for i in range(n):
            control(i * 1e-3, qs[i], vs[i], fs[i])
        ctrl.append(time.perf_counter() - t0)

    phys = []
    for _ in range(args.repeats):
        sim.reset(q, v)
        step = sim.step
        t0 = time.perf_counter()
        for i in range(n):
            step(taus[i])
        phys.append(time.perf_counter() - t0)

    out = {
        "controller": args.controller,
        "desired_speed_mps": args.speed,
        "walk_duration_s": args.duration,
        "mean_speed_mps": result.mean_speed_mps,
        "controller_us_per_tick": 1e6 * min(ctrl) / n,
        "physics_us_per_control_period": 1e6 * min(phys) / n,
        "physics_steps_per_control_period": sim.steps_per_control,
        "real_time_factor": args.duration / min(closed),
        "physics_only_real_time_factor": args.duration / min(phys),
    }
    print(json.dumps(out, indent=2))
    return out


if __name__ == "__main__":
    main()
