"""Speed of the control half: the controller tick, and closed-loop walking against physics alone.

Prints one JSON object per robot and engine (Spring Flamingo, then M2, on our engine; then both
on MuJoCo), each with ``engine``, ``robot`` and ``real_time_factor``. Our engine's objects have:

- ``controller_us_per_tick``: sensors to torques (state machine, virtual components, closed-form
  VMC, swing IK), replayed over the sensor readings of a real walk;
- ``real_time_factor``: simulated seconds per wall second of the closed-loop walk (controller at
  1 kHz, physics at 2 kHz);
- ``physics_only_real_time_factor``: the same run's torques replayed open loop, physics alone;
- ``physics_us_per_control_period`` beside ``controller_us_per_tick``;
- for M2, ``python_tick_us_per_tick``: the same replay through the readable Python tick
  (``TurkeyWalking3D(fast=False)``), and ``kernel_speedup``, its ratio to the Numba tick;
- ``load_average_1min``: the machine's load when the robot's figures were taken (2 cores shared);
- ``controller_cpu_us_per_tick``, ``physics_cpu_us_per_control_period`` and
  ``real_time_factor_cpu``: the same, in the process's CPU time instead of wall time: what the
  code costs, without the time the process waited for a core on a loaded machine.

M2 walks under ``--controller-3d`` (``capture-point`` by default, the preset that walks 100 s;
see ``docs/turkey-walking-3d.md``); a walk that falls is measured over the ticks it walked
(``walked_s``).

The MuJoCo objects (``engine`` "mujoco", :class:`~biped.dynamics.mujoco_engine.MujocoSimulator`
with MuJoCo's own contact) time the same closed-loop walk: ``real_time_factor`` (wall) and
``real_time_factor_cpu``, and ``real_time_factor_vs_ours``, the ratio to our engine's measured in
the same run. M2 falls early on MuJoCo's contact (``docs/simulation.md``): its figure is over the
seconds it walked.

Run: ``python benchmarks/bench_control.py [--duration 20] [--controller raibert] [--speed 0.7]
[--controller-3d capture-point]``
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

from biped.control.presets import make_controller, make_controller_3d
from biped.dynamics import Simulator
from biped.robots import make_robot
from biped.tasks.walking import START_SPEED_3D_MPS, start_state, walk
from biped.tasks.walking3d import start_state_3d


def main(argv: list[str] | None = None) -> list[dict]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="walk length (s)")
    parser.add_argument("--controller", default="raibert", help="Spring Flamingo's preset")
    parser.add_argument("--controller-3d", default="capture-point", help="M2's preset")
    parser.add_argument("--speed", type=float, default=0.7, help="desired speed (m/s)")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)

    results = [
        measure("spring-flamingo", args.controller, args.speed, args.duration, args.repeats),
        measure("m2", args.controller_3d, args.speed, args.duration, args.repeats),
    ]
    for ours, controller in zip(results[:2], (args.controller, args.controller_3d), strict=True):
        results.append(
            measure_mujoco(ours, controller, args.speed, args.duration, args.repeats)
        )
    for out in results:
        print(json.dumps(out, indent=2))
    return results


def _best(run, repeats: int) -> tuple[float, float]:
    """The least wall and the least CPU time (s) of ``repeats`` calls of ``run()``."""
    wall, cpu = [], []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        run()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return min(wall), min(cpu)


def measure(name: str, controller_name: str, speed: float, duration: float, repeats: int) -> dict:
    """The figures of one robot (the module docstring's keys)."""
    robot = make_robot(name)
    factory = make_controller if robot.planar else make_controller_3d
    make = lambda: factory(robot, controller_name, speed)  # noqa: E731
    walk(robot, make(), 1.0)  # compile the Numba kernels

    # Closed loop.
    results = []
    closed, closed_cpu = _best(lambda: results.append(walk(robot, make(), duration)), repeats)
    result = results[-1]
    if result.fell and robot.planar:
        raise RuntimeError(f"the benchmark walk fell: {result.fall_reason}")
    walked = result.walked_s

    # Record the sensors and torques of one walk, to replay each half alone.
    sim = Simulator(robot)
    q, v = start_state(robot) if robot.planar else start_state_3d(robot, START_SPEED_3D_MPS)
    sensors = sim.reset(q, v)
    controller = make()
    controller.reset(0.0)
    n = int(round(walked / sim.control_period_s)) - 20  # stop short of the fall
    qs = np.zeros((n, robot.nq))
    vs = np.zeros((n, robot.nv))
    fs = np.zeros((n,) + sensors.point_force_n.shape)
    taus = np.zeros((n, len(robot.actuated_joints)))
    for i in range(n):
        qs[i], vs[i], fs[i] = sensors.q, sensors.v, sensors.point_force_n
        taus[i] = controller.control(i * 1e-3, sensors.q, sensors.v, sensors.point_force_n)
        sensors = sim.step(taus[i])

    def replay(fast: bool):
        controller = make()
        controller.fast = fast
        control = controller.control

        def run():
            controller.reset(0.0)
            for i in range(n):
                control(i * 1e-3, qs[i], vs[i], fs[i])

        return run

    def replay_physics():
        sim.reset(q, v)
        step = sim.step
        for i in range(n):
            step(taus[i])

    ctrl, ctrl_cpu = _best(replay(True), repeats)
    python_tick = _best(replay(False), repeats)[0] if not robot.planar else None
    phys, phys_cpu = _best(replay_physics, repeats)

    out = {
        "engine": "ours",
        "robot": name,
        "controller": controller_name,
        "desired_speed_mps": speed,
        "walk_duration_s": duration,
        "walked_s": walked,
        "fell": result.fell,
        "mean_speed_mps": result.mean_speed_mps,
        "controller_us_per_tick": 1e6 * ctrl / n,
        "physics_us_per_control_period": 1e6 * phys / n,
        "physics_steps_per_control_period": sim.steps_per_control,
        "real_time_factor": walked / closed,
        "physics_only_real_time_factor": n * sim.control_period_s / phys,
        "load_average_1min": os.getloadavg()[0],
        "controller_cpu_us_per_tick": 1e6 * ctrl_cpu / n,
        "physics_cpu_us_per_control_period": 1e6 * phys_cpu / n,
        "real_time_factor_cpu": walked / closed_cpu,
    }
    if python_tick is not None:
        out["python_tick_us_per_tick"] = 1e6 * python_tick / n
        out["kernel_speedup"] = python_tick / ctrl
    return out


def measure_mujoco(
    ours: dict, controller_name: str, speed: float, duration: float, repeats: int
) -> dict:
    """The closed-loop walk of :func:`measure` on MuJoCo; ``ours`` is that robot's figures."""
    from biped.dynamics.mujoco_engine import MujocoSimulator

    name = ours["robot"]
    robot = make_robot(name)
    factory = make_controller if robot.planar else make_controller_3d
    make = lambda: factory(robot, controller_name, speed)  # noqa: E731
    sim = MujocoSimulator(robot)
    walk(robot, make(), 0.1, simulator=sim)  # compile the adapter's kernels
    results = []
    closed, closed_cpu = _best(
        lambda: results.append(walk(robot, make(), duration, simulator=sim)), repeats
    )
    result = results[-1]
    real_time_factor = result.walked_s / closed
    return {
        "engine": "mujoco",
        "robot": name,
        "controller": controller_name,
        "desired_speed_mps": speed,
        "walk_duration_s": duration,
        "walked_s": result.walked_s,
        "fell": result.fell,
        "mean_speed_mps": result.mean_speed_mps,
        "real_time_factor": real_time_factor,
        "real_time_factor_cpu": result.walked_s / closed_cpu,
        "real_time_factor_vs_ours": real_time_factor / ours["real_time_factor"],
        "load_average_1min": os.getloadavg()[0],
    }


if __name__ == "__main__":
    main()
