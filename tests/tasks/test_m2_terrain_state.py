"""M2's learner told the ground (``TWRLConfig.terrain_knowledge`` on a 3D robot): the sagittal
agent's last state component is the slope under its stance ankle, or the grade of the next
0.3 m, as an independent computation (Pinocchio's kinematics of the tick's configuration and
the terrain's profile) finds it; the state box and tiles are the planar learner's; a run is
seeded and resumes exactly; M2's default learner is what it was, bit for bit."""

import hashlib
import math

import numpy as np
import pinocchio as pin
import pytest

from biped.dynamics.terrain import Terrain
from biped.tasks.conditions import TrialConditions
from biped.tasks.twrl import (
    NEXT_STEP_AHEAD_M,
    WalkingTask,
    agent_box,
    learn,
    new_learners,
    new_progress,
)
from biped.tasks.twrl_config import SLOPE_STATE_MAX_RAD, TWRLConfig, task_defaults

#: A ground whose slope changes every 0.25 m from the start on (up to 0.1 rad either way), so
#: that the slope under a foot says where the foot is.
KNOTS_X_M = np.arange(-1.0, 6.01, 0.25)
_SLOPES_RAD = 0.1 * np.sin(1.7 * np.arange(KNOTS_X_M.size - 1) + 0.3)
GROUND = Terrain(
    KNOTS_X_M, np.concatenate(([0.0], np.cumsum(0.25 * np.tan(_SLOPES_RAD)))), "test-profile"
)

M2_KNOWING = task_defaults("m2").replace(
    controller_terrain_knowledge="local-slope", success_walk_s=4.0, max_trials=3
)


def _pitch_axes_world(robot, q: np.ndarray) -> list[np.ndarray]:
    """The left and right ankle pitch joints' origins, world axes (m), by Pinocchio."""
    model = robot.model
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    return [data.oMi[model.getJointId(f"{side}_ankle_pitch")].translation.copy()
            for side in ("left", "right")]  # fmt: skip


def _told(knowledge: str, x_m: float) -> float:
    """What the learner should be told at the ankle's world x, from the profile itself."""
    if knowledge == "local-slope":
        i = np.searchsorted(GROUND.x_m, x_m, side="right") - 1
        return math.atan2(GROUND.z_m[i + 1] - GROUND.z_m[i], GROUND.x_m[i + 1] - GROUND.x_m[i])
    ahead = NEXT_STEP_AHEAD_M
    rise = np.interp(x_m + ahead, GROUND.x_m, GROUND.z_m) - np.interp(x_m, GROUND.x_m, GROUND.z_m)
    return math.atan2(rise, ahead)


@pytest.mark.parametrize("knowledge", ["local-slope", "next-step"])
def test_the_sagittal_state_ends_with_the_ground_at_the_stance_ankle(knowledge):
    config = M2_KNOWING.replace(terrain_knowledge=knowledge)
    task = WalkingTask(config)
    progress = new_progress(config, 0)
    policy = task.trial_policy(progress)
    rng = np.random.default_rng(0)
    start = task.start(rng)
    plan = task.plan_episode(policy, rng, conditions=TrialConditions(start, GROUND))
    controller = plan.controller
    # The walk's first decision is told the ground under the start's stance ankle (at the hip).
    assert policy.sagittal._start[3] == pytest.approx(_told(knowledge, start.q[0]), abs=1e-12)
    sensors = task.begin(plan.conditions)
    controller.reset(0.0, first_swing=start.first_swing)
    visited = progress.touchdown_states
    period = task.sim.control_period_s
    checked, last_touchdown_s = [], 0.0
    for tick in range(int(3.0 / period)):
        q = sensors.q.copy()
        seen = len(visited)
        tau = controller.control(tick * period, q, sensors.v, sensors.point_force_n)
        if len(visited) > seen:
            last_touchdown_s = tick * period
            state = visited[-1]
            assert state.shape == (4,)
            # The stance ankle: the one whose pitch axis is state[1] ahead of the body origin,
            # in the heading frame (the yaw of the base's quaternion, x y z w).
            x, y, z, w = q[3:7]
            yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
            axes = _pitch_axes_world(task.robot, q)
            ahead = [math.cos(yaw) * (p[0] - q[0]) + math.sin(yaw) * (p[1] - q[1]) for p in axes]
            leg = int(np.argmin([abs(a - state[1]) for a in ahead]))
            assert ahead[leg] == pytest.approx(state[1], abs=1e-9)
            assert state[3] == pytest.approx(_told(knowledge, axes[leg][0]), abs=1e-9)
            checked.append(state[3])
        sensors = task.sim.step(tau)
        if task.check.periodic(sensors, (tick + 1) * period, last_touchdown_s) is not None:
            break
    # Steps on several slopes.
    assert len(checked) >= 4 and len({round(s, 12) for s in checked}) >= 3
    assert max(abs(s) for s in checked) > 0.02


def test_the_ground_s_component_has_the_planar_box_and_tiles_and_only_the_sagittal_agent():
    config = task_defaults("m2").replace(terrain_knowledge="next-step")
    lower, upper, options, _ = agent_box(config, "sagittal")
    blind_lower, _, blind_options, _ = agent_box(task_defaults("m2"), "sagittal")
    assert lower == [*blind_lower, -SLOPE_STATE_MAX_RAD] and upper[-1] == SLOPE_STATE_MAX_RAD
    assert options["tile_width"] == [*blind_options["tile_width"], config.slope_tile_width_rad]
    assert agent_box(config, "frontal")[:3] == agent_box(task_defaults("m2"), "frontal")[:3]
    sagittal, frontal = new_learners(config)
    assert (sagittal.approximator.dim, frontal.approximator.dim) == (4, 2)
    joint = config.replace(learn_planes="joint")
    assert new_learners(joint)[0].approximator.dim == 4 + 2
    with pytest.raises(ValueError, match="TWRLConfig.terrain_knowledge is a state component"):
        TWRLConfig(robot="m2", learn_planes="frontal", terrain_knowledge="local-slope")


def _digest(progress) -> str:
    h = hashlib.sha256()
    for learner in progress.learners:
        for _, value in sorted(learner.state_dict().items()):
            if isinstance(value, str):
                h.update(value.encode())
            else:
                h.update(np.ascontiguousarray(np.asarray(value)).tobytes())
    return h.hexdigest()[:16]


def test_m2_s_default_learner_is_unchanged_bit_for_bit():
    """Measured before the learner could know the ground (3f14894): seed 2 of M2's task with
    the rules' corrections on random slopes, the tick knowing the next step, 3 trials of 4 s."""
    config = task_defaults("m2").replace(
        terrain="random-slopes:0.1",
        controller_terrain_knowledge="next-step",
        action_base="raibert",
        lateral_action_base="m2-reference",
        max_trials=3,
        success_walk_s=4.0,
    )
    progress = learn(WalkingTask(config), new_progress(config, 2))
    assert [(r.walk_s, r.failure, r.steps) for r in progress.records] == [
        (3.341, "speed", 7),
        (4.0, "", 9),
    ]
    assert _digest(progress) == "65bda9c9882ccbe3"


def test_a_knowing_m2_run_is_seeded_and_resumes_exactly(tmp_path):
    from biped.experiments.checkpoint import load_checkpoint
    from biped.experiments.run import run_learning

    config = M2_KNOWING.replace(terrain="random-slopes:0.1", terrain_knowledge="local-slope")
    whole = run_learning(config, 1, tmp_path / "whole")
    run_learning(config, 1, tmp_path / "cut", stop_after_trials=1)
    resumed = run_learning(config, 1, tmp_path / "cut")
    assert resumed["walk_s_per_trial"] == whole["walk_s_per_trial"]
    a = load_checkpoint(tmp_path / "whole" / "checkpoint.npz").progress
    b = load_checkpoint(tmp_path / "cut" / "checkpoint.npz").progress
    assert _digest(a) == _digest(b)
    assert a.learners[0].approximator.dim == 4
    # The state's ground component varied over the run's touchdowns (the slopes began).
    assert np.ptp(a.visited_states()[:, 3]) > 0.01


def test_a_saved_knowing_m2_agent_walks_frozen_told_the_ground(tmp_path, m2):
    """``biped walk m2 --controller learned``'s controller for an agent that knows the ground:
    it must be told it (refused by name without), and then its sagittal agent sees it."""
    from biped.experiments.learn_command import learned_controller
    from biped.experiments.run import run_learning
    from biped.tasks.twrl import known_ground_rad
    from biped.tasks.walking import walk

    config = M2_KNOWING.replace(terrain_knowledge="local-slope", max_trials=1)
    run_learning(config, 0, tmp_path / "run")
    agent = tmp_path / "run" / "checkpoint.npz"
    with pytest.raises(ValueError, match="terrain_knowledge 'local-slope': give what it knows"):
        learned_controller(m2, agent, 0.5)
    controller = learned_controller(m2, agent, 0.5, known_ground_rad(config, GROUND))
    result = walk(m2, controller, 1.5, terrain=GROUND)
    told = [td.ground_slope_rad for td in controller.touchdowns]
    assert result.steps >= 2 and any(abs(s) > 0.01 for s in told)
    # Each one the slope of one of the ground's segments.
    for slope in told:
        assert np.min(np.abs(_SLOPES_RAD - slope)) < 1e-12
