"""The default time step, justified: a stand-then-collapse run barely changes at a quarter of it."""

import numpy as np

from biped.dynamics import DEFAULT_DT_S, Simulator


def stand_then_collapse(robot, dt_s):
    """Hip height (m) against time: 0.4 s under a posture PD, then 0.35 s with no torque."""
    sim = Simulator(robot, dt_s=dt_s)
    q_ref = robot.neutral_configuration()
    bend = {"left_hip": -0.2, "left_knee": 0.4, "left_ankle": -0.2}
    for name, angle in bend.items():
        for side in ("left", "right"):
            q_ref[robot.joint_q_index(name.replace("left", side))] = angle
    thigh, shin = robot.spec.thigh_length_m, robot.spec.shin_length_m
    q_ref[1] = (thigh + shin) * np.cos(0.2) + robot.spec.sole_below_ankle_m
    sim.reset(q_ref)
    iq = np.array([robot.joint_q_index(j) for j in robot.actuated_joints])
    kp = np.array([300.0, 300.0, 100.0] * 2)
    kd = np.array([5.0, 5.0, 0.5] * 2)
    heights = []
    for i in range(750):
        tau = kp * (q_ref[iq] - sim.sensors.q[iq]) - kd * sim.sensors.v[robot.actuated_v_index]
        sim.step(tau if i < 400 else np.zeros(6))
        heights.append(sim.sensors.q[1])
    return np.array(heights)


def test_default_dt_is_converged(spring_flamingo):
    coarse = stand_then_collapse(spring_flamingo, DEFAULT_DT_S)
    fine = stand_then_collapse(spring_flamingo, DEFAULT_DT_S / 4)
    assert coarse[400] - coarse[-1] > 0.1  # it did collapse, fast: a demanding comparison
    assert np.abs(coarse - fine).max() < 1e-3
