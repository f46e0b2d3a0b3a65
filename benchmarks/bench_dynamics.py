"""Speed of one physics step, as ratios against baselines measured in the same run.

For each robot standing with its feet loaded, prints JSON with:

- ``us_per_step``: our step (fused Numba kernel + ``pin.aba``), timed over blocks of control
  periods that replay the torques of a posture hold from one standing state;
- ``floor_us_per_step``: one ``pin.aba`` plus one ``pin.integrate`` from Python, nothing else;
- ``ratio``: the two divided (the issue's floor is 2.0, the goal 1.2), the median over
  alternating blocks so that the load of a shared machine falls on both alike;
- ``cpu_us_per_step``, ``floor_cpu_us_per_step``, ``ratio_cpu``: the same in the thread's CPU
  time, which leaves out the time the process waited for a core (on a loaded machine the wall
  clock ratios scatter by a tenth from run to run, the CPU ones by a few hundredths);
- where MuJoCo is installed, ``mujoco_us_per_step`` for the exported MJCF (same dt, Euler,
  sphere contacts at our contact points on a plane) and ``ratio_to_mujoco``.

Run: ``python benchmarks/bench_dynamics.py [--blocks N] [--periods N]``.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import pinocchio as pin

from biped.dynamics import DEFAULT_DT_S, Simulator
from biped.robots import Robot, make_robot

STEPS_PER_CALL = 2  # a 1 kHz controller at dt = 0.5 ms
#: Posture-hold gains per joint kind: (kp N m/rad, kd N m s/rad); ankle damping stays below
#: the zero-order-hold limit kd T / I < 2 of a light foot.
GAINS = {
    "hip": (300.0, 5.0),
    "knee": (300.0, 5.0),
    "ankle": (300.0, 0.5),
    "hip_yaw": (300.0, 3.0),
    "hip_roll": (500.0, 5.0),
    "hip_pitch": (500.0, 5.0),
    "ankle_pitch": (200.0, 0.8),
    "ankle_roll": (100.0, 0.3),
}


def posture_gains(robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    kinds = [name.split("_", 1)[1] for name in robot.actuated_joints]
    return np.array([GAINS[k][0] for k in kinds]), np.array([GAINS[k][1] for k in kinds])


class OurStanding:
    """Our simulator standing under a posture hold; times only ``Simulator.step``.

    The hold's torques over ``periods`` control periods from a standing state are recorded
    once; each timed block resets to that state and replays them, so a block times the steps
    alone (no controller, no clock read per period) along the same trajectory every time.
    """

    def __init__(self, robot: Robot, periods: int) -> None:
        self.robot = robot
        self.sim = Simulator(
            robot, dt_s=DEFAULT_DT_S, control_period_s=DEFAULT_DT_S * STEPS_PER_CALL
        )
        self.q_ref = robot.neutral_configuration()
        self.sim.reset(self.q_ref)
        self.iq = np.array([robot.joint_q_index(j) for j in robot.actuated_joints])
        self.kp, self.kd = posture_gains(robot)
        for _ in range(100):  # settle onto all contact points
            self.sim.step(self.hold())
        self.start = (self.sim.q, self.sim.v, self.sim.sensors.tau_applied_nm.copy())
        self.sim.reset(*self.start)
        self.torques = []
        for _ in range(periods):
            self.torques.append(self.hold())
            self.sim.step(self.torques[-1])

    def hold(self) -> np.ndarray:
        s = self.sim.sensors
        return (
            self.kp * (self.q_ref[self.iq] - s.q[self.iq])
            - self.kd * s.v[self.robot.actuated_v_index]
        )

    def run(self) -> tuple[float, float]:
        """Microseconds per physics step over the recorded periods, wall and CPU."""
        self.sim.reset(*self.start)
        step, torques = self.sim.step, self.torques
        t0, c0 = time.perf_counter(), time.thread_time()
        for tau in torques:
            step(tau)
        wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
        steps = len(torques) * STEPS_PER_CALL
        return wall / steps * 1e6, cpu / steps * 1e6


def time_floor(robot: Robot, q: np.ndarray, v: np.ndarray, steps: int) -> tuple[float, float]:
    """Microseconds of one ``pin.aba`` plus one ``pin.integrate`` from Python, wall and CPU."""
    model = robot.model
    data = model.createData()
    tau = np.zeros(model.nv)
    aba, integrate = pin.aba, pin.integrate
    dt = DEFAULT_DT_S
    t0, c0 = time.perf_counter(), time.thread_time()
    for _ in range(steps):
        aba(model, data, q, v, tau)
        integrate(model, q, v * dt)
    wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
    return wall / steps * 1e6, cpu / steps * 1e6


class MujocoStanding:
    """MuJoCo stepping the exported MJCF (Euler, same dt) under the same posture hold."""

    def __init__(self, robot: Robot, ours: OurStanding) -> None:
        import mujoco

        from biped.robots.mujoco_compat import mujoco_model, standing_state

        self.mujoco = mujoco
        self.ours = ours
        self.model = mujoco_model(robot, dt_s=DEFAULT_DT_S, floor=True)
        self.data = mujoco.MjData(self.model)
        self.smap = standing_state(robot, self.model, self.data)
        self.run(100)

    def run(self, periods: int) -> float:
        """Microseconds per ``mj_step`` over ``periods`` control periods."""
        robot, ours = self.ours.robot, self.ours
        step, model, data = self.mujoco.mj_step, self.model, self.data
        tau_v = np.zeros(robot.nv)
        elapsed = 0.0
        for _ in range(periods):
            q, v = self.smap.from_mujoco(data.qpos, data.qvel)
            tau_v[robot.actuated_v_index] = ours.kp * (ours.q_ref[ours.iq] - q[ours.iq]) - (
                ours.kd * v[robot.actuated_v_index]
            )
            data.ctrl[:] = self.smap.ctrl_of_tau(tau_v)
            t0 = time.perf_counter()
            for _ in range(STEPS_PER_CALL):
                step(model, data)
            elapsed += time.perf_counter() - t0
        return elapsed / (periods * STEPS_PER_CALL) * 1e6


def bench(robot: Robot, blocks: int, periods: int) -> dict:
    """Alternate short blocks of ours, the floor and MuJoCo, so machine load hits all alike."""
    ours = OurStanding(robot, periods)
    try:
        mj: MujocoStanding | None = MujocoStanding(robot, ours)
    except ImportError:
        mj = None
    times: dict[str, list[float]] = {"ours": [], "floor": [], "mujoco": []}
    cpu: dict[str, list[float]] = {"ours": [], "floor": []}
    q, v = ours.start[0], ours.start[1]
    for _ in range(blocks):
        for name, (wall_us, cpu_us) in (
            ("ours", ours.run()),
            ("floor", time_floor(robot, q, v, periods * STEPS_PER_CALL)),
        ):
            times[name].append(wall_us)
            cpu[name].append(cpu_us)
        if mj is not None:
            times["mujoco"].append(mj.run(periods))
    ratio = np.array(times["ours"]) / np.array(times["floor"])
    ratio_cpu = np.array(cpu["ours"]) / np.array(cpu["floor"])
    result = {
        "robot": robot.name,
        "dt_s": DEFAULT_DT_S,
        "contact_points_loaded": int(ours.sim.point_in_contact.sum()),
        "contact_points": len(robot.contact_points),
        "us_per_step": round(float(np.median(times["ours"])), 3),
        "floor_us_per_step": round(float(np.median(times["floor"])), 3),
        "ratio": round(float(np.median(ratio)), 3),
        "cpu_us_per_step": round(float(np.median(cpu["ours"])), 3),
        "floor_cpu_us_per_step": round(float(np.median(cpu["floor"])), 3),
        "ratio_cpu": round(float(np.median(ratio_cpu)), 3),
    }
    if mj is not None:
        result["mujoco_us_per_step"] = round(float(np.median(times["mujoco"])), 3)
        to_mj = np.array(times["ours"]) / np.array(times["mujoco"])
        result["ratio_to_mujoco"] = round(float(np.median(to_mj)), 3)
    return result


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--blocks", type=int, default=30, help="alternating timed blocks (median)")
    parser.add_argument("--periods", type=int, default=500, help="control periods per block")
    args = parser.parse_args(argv)
    results = [
        bench(make_robot(name), args.blocks, args.periods) for name in ("spring-flamingo", "m2")
    ]
    print(json.dumps({"benchmark": "dynamics", "results": results}, indent=2))


if __name__ == "__main__":
    main()
