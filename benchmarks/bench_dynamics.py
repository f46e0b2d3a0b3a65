"""Speed of one physics step, as ratios against baselines measured in the same run.

For each robot standing with its feet loaded, prints JSON with:

- ``us_per_step``: our step (fused Numba kernel + ``pin.aba``), timed over control periods;
- ``floor_us_per_step``: one ``pin.aba`` plus one ``pin.integrate`` from Python, nothing else;
- ``ratio``: the two divided (the issue's floor is 2.0, the goal 1.2);
- where MuJoCo is installed, ``mujoco_us_per_step`` for the exported MJCF (same dt, Euler,
  sphere contacts at our contact points on a plane) and ``ratio_to_mujoco``.

Run: ``python benchmarks/bench_dynamics.py [--repeats N]``.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import pinocchio as pin

from biped.dynamics import DEFAULT_DT_S, Simulator
from biped.robots import Robot, make_robot

STEPS_PER_CALL = 10
#: Posture-hold gains per joint kind: (kp N m/rad, kd N m s/rad); ankle damping stays below
#: the zero-order-hold limit kd T / I < 2 of a light foot.
GAINS = {
    "hip": (300.0, 5.0),
    "knee": (300.0, 5.0),
    "ankle": (100.0, 0.5),
    "hip_yaw": (300.0, 3.0),
    "hip_roll": (500.0, 5.0),
    "hip_pitch": (500.0, 5.0),
    "ankle_pitch": (200.0, 0.8),
    "ankle_roll": (100.0, 0.3),
}


def posture_gains(robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    kinds = [name.split("_", 1)[1] for name in robot.actuated_joints]
    return np.array([GAINS[k][0] for k in kinds]), np.array([GAINS[k][1] for k in kinds])


def time_ours(robot: Robot, periods: int) -> tuple[float, int, np.ndarray, np.ndarray]:
    """Median-free total: microseconds per physics step, and the contacts loaded at the end."""
    sim = Simulator(robot, dt_s=DEFAULT_DT_S, control_period_s=DEFAULT_DT_S * STEPS_PER_CALL)
    q_ref = robot.neutral_configuration()
    sim.reset(q_ref)
    iq = np.array([robot.joint_q_index(j) for j in robot.actuated_joints])
    iv = robot.actuated_v_index
    kp, kd = posture_gains(robot)
    s = sim.sensors

    def hold() -> np.ndarray:
        return kp * (q_ref[iq] - s.q[iq]) - kd * s.v[iv]

    for _ in range(100):  # settle
        sim.step(hold())
    elapsed = 0.0
    for _ in range(periods):
        tau = hold()
        t0 = time.perf_counter()
        sim.step(tau)
        elapsed += time.perf_counter() - t0
    return elapsed / (periods * STEPS_PER_CALL) * 1e6, int(sim.point_in_contact.sum()), sim.q, sim.v


def time_floor(robot: Robot, q: np.ndarray, v: np.ndarray, steps: int) -> float:
    model = robot.model
    data = model.createData()
    tau = np.zeros(model.nv)
    aba, integrate = pin.aba, pin.integrate
    dt = DEFAULT_DT_S
    t0 = time.perf_counter()
    for _ in range(steps):
        aba(model, data, q, v, tau)
        integrate(model, q, v * dt)
    return (time.perf_counter() - t0) / steps * 1e6


def time_mujoco(robot: Robot, periods: int) -> float | None:
    try:
        import mujoco
    except ImportError:
        return None
    from biped.robots.mujoco_compat import mujoco_model, standing_state

    mj_model = mujoco_model(robot, dt_s=DEFAULT_DT_S, floor=True)
    mj_data = mujoco.MjData(mj_model)
    smap = standing_state(robot, mj_model, mj_data)
    q_ref = robot.neutral_configuration()
    iq = np.array([robot.joint_q_index(j) for j in robot.actuated_joints])
    iv = robot.actuated_v_index
    kp, kd = posture_gains(robot)
    step = mujoco.mj_step
    elapsed = 0.0
    for i in range(periods + 100):
        q, v = smap.from_mujoco(mj_data.qpos, mj_data.qvel)
        tau_v = np.zeros(robot.nv)
        tau_v[iv] = kp * (q_ref[iq] - q[iq]) - kd * v[iv]
        mj_data.ctrl[:] = smap.ctrl_of_tau(tau_v)
        t0 = time.perf_counter()
        for _ in range(STEPS_PER_CALL):
            step(mj_model, mj_data)
        if i >= 100:
            elapsed += time.perf_counter() - t0
    return elapsed / (periods * STEPS_PER_CALL) * 1e6


def bench(robot: Robot, repeats: int, periods: int) -> dict:
    ours, floors, mujocos = [], [], []
    loaded = 0
    for _ in range(repeats):
        us, loaded, q, v = time_ours(robot, periods)
        ours.append(us)
        floors.append(time_floor(robot, q, v, periods * STEPS_PER_CALL))
        mj = time_mujoco(robot, periods)
        if mj is not None:
            mujocos.append(mj)
    result = {
        "robot": robot.name,
        "dt_s": DEFAULT_DT_S,
        "contact_points_loaded": loaded,
        "contact_points": len(robot.contact_points),
        "us_per_step": round(float(np.median(ours)), 3),
        "floor_us_per_step": round(float(np.median(floors)), 3),
    }
    result["ratio"] = round(result["us_per_step"] / result["floor_us_per_step"], 3)
    if mujocos:
        result["mujoco_us_per_step"] = round(float(np.median(mujocos)), 3)
        result["ratio_to_mujoco"] = round(result["us_per_step"] / result["mujoco_us_per_step"], 3)
    return result


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="timed repetitions (median)")
    parser.add_argument("--periods", type=int, default=1000, help="control periods per repetition")
    args = parser.parse_args(argv)
    results = [
        bench(make_robot(name), args.repeats, args.periods) for name in ("spring-flamingo", "m2")
    ]
    print(json.dumps({"benchmark": "dynamics", "results": results}, indent=2))


if __name__ == "__main__":
    main()
