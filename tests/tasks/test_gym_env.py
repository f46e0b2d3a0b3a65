"""The Gymnasium environment: the checker passes, seeds reproduce, a good policy walks."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

from biped.tasks.evaluate import evaluate  # noqa: E402
from biped.tasks.gym_env import ENV_ID, FootPlacementEnv  # noqa: E402
from biped.tasks.gym_vector_env import FootPlacementVectorEnv  # noqa: E402
from biped.tasks.twrl_config import TWRLConfig  # noqa: E402


def test_check_env_passes():
    from gymnasium.utils.env_checker import check_env

    check_env(FootPlacementEnv(learn="both"), skip_render_check=True)


def test_the_action_is_what_the_learn_mode_varies():
    assert FootPlacementEnv(learn="both").action_space.shape == (2,)
    swing_time = FootPlacementEnv(learn="swing-time").action_space
    assert swing_time.shape == (1,) and swing_time.low[0] == pytest.approx(0.25)


def test_registered_id_makes_the_env():
    env = gymnasium.make(f"biped.tasks.gym_env:{ENV_ID}")
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)


def rollout(seed: int, n_steps: int = 12):
    env = FootPlacementEnv(learn="both")
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    observations, rewards = [obs], []
    for _ in range(n_steps):
        obs, r, terminated, truncated, info = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs)
        observations.append(obs)
        rewards.append(r)
        assert sum(info["reward_terms"].values()) == r
        if terminated or truncated:
            break
    return np.array(observations), np.array(rewards)


def test_seeded_random_rollout_is_reproducible():
    a_obs, a_rew = rollout(3)
    b_obs, b_rew = rollout(3)
    assert np.array_equal(a_obs, b_obs) and np.array_equal(a_rew, b_rew)


def test_a_sensible_fixed_placement_walks_and_a_bad_one_fails():
    env = FootPlacementEnv()
    env.reset(seed=0)
    assert env.action_space.shape == (1,)  # the default learns the end position only
    for _ in range(20):
        obs, r, terminated, truncated, info = env.step(np.array([0.12]))
        assert not terminated and r == 0.0
    assert info["steps"] == 20 and 0.2 < obs[0] < 1.3  # walking forward, step by step
    env.reset(seed=0)
    for _ in range(20):  # feet planted far behind the hip: it falls or runs away
        *_, terminated, truncated, info = env.step(np.array([-0.05]))
        if terminated:
            break
    assert terminated and info["failure"]


def test_terrain_and_pushes_reach_the_env_and_speed_commands_are_refused():
    env = FootPlacementEnv(terrain="random-slopes:0.1", pushes_max_ns=5.0)
    env.reset(seed=1)
    first = env.task.sim.terrain
    assert len(env.task.sim.external_forces) > 0  # the episode's pushes are scheduled
    env.reset(seed=2)
    assert env.task.sim.terrain is not first  # a new ground each episode
    for changes in ({"speed_command_mps": (0.3, 0.9)}, {"reward": "speed"}):
        with pytest.raises(ValueError, match="seed's three state numbers"):
            FootPlacementEnv(**changes)


def test_stepping_without_a_running_episode_or_with_a_bad_action_is_refused():
    """Before reset, after the episode ended, or with an action of the wrong size: refused."""
    env = FootPlacementEnv(learn="both")
    with pytest.raises(gymnasium.error.ResetNeeded):
        env.step(np.array([0.12, 0.35]))
    env.reset(seed=0)
    for bad in (np.array([0.12]), np.zeros(3), np.array([np.nan, 0.35]), "fast"):
        with pytest.raises(ValueError, match="action must be"):
            env.step(bad)
    terminated = truncated = False
    while not (terminated or truncated):
        *_, terminated, truncated, _ = env.step(np.array([-0.05, 0.25]))  # falls soon
    with pytest.raises(gymnasium.error.ResetNeeded):
        env.step(np.array([0.12, 0.35]))
    env.reset(seed=1)
    env.step(np.array([0.12, 0.35]))  # a new episode runs again


def test_the_env_refuses_a_state_it_does_not_observe():
    with pytest.raises(ValueError, match="terrain_knowledge = 'none'"):
        FootPlacementEnv(terrain_knowledge="local-slope")


def test_m2_env_passes_the_checker_and_acts_in_both_planes():
    """robot="m2": the joint action (end ahead of the hip, lateral end outward), the joint state."""
    env = FootPlacementEnv(robot="m2")
    assert env.config.lateral_pushes_max_ns == 5.0  # M2's own learning task
    assert env.action_space.shape == (2,) and env.observation_space.shape == (5,)
    assert env.action_space.low[1] == pytest.approx(min(env.config.lateral_range_m[:2]))
    from gymnasium.utils.env_checker import check_env

    check_env(env, skip_render_check=True)


def m2_rollout(seed: int, n_steps: int = 8):
    env = FootPlacementEnv(robot="m2")
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    observations = [obs]
    for _ in range(n_steps):
        obs, r, terminated, truncated, info = env.step(env.action_space.sample())
        observations.append(np.append(obs, r))
        if terminated or truncated:
            break
    return observations


def test_m2_seeded_rollout_is_reproducible():
    a, b = m2_rollout(5), m2_rollout(5)
    assert len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


def test_m2_lateral_end_lands_the_foot_on_its_side_and_a_crossing_one_falls():
    """Without pushes, a foot 0.08 m outward walks 20 steps, each landing on its own side of the
    body (the mirrored frontal state keeps the landed ankle inward of the swing side); the feet
    put 0.04 m outward under a long step 0.35 m ahead fail."""
    env = FootPlacementEnv(robot="m2", lateral_pushes_max_ns=0.0)
    env.reset(seed=0)
    for _ in range(20):
        obs, r, terminated, truncated, info = env.step(np.array([0.07, 0.08]))
        assert not terminated and r == 0.0
        assert obs[4] < 0.0  # the landed foot is on the other side from the leg to swing
    assert info["steps"] == 20 and 0.2 < obs[0] < 1.3
    controller = env.task.controller_3d
    lateral = [abs(td.landed_ankle_left_of_hip_m) for td in controller.touchdowns[-10:]]
    assert 0.04 < np.median(lateral) < 0.12  # near the 0.08 m asked, the body between the feet
    env.reset(seed=0)
    terminated = False
    for _ in range(20):
        *_, terminated, truncated, info = env.step(np.array([0.35, 0.04]))
        if terminated:
            break
    assert terminated and info["failure"]


@pytest.mark.parametrize(
    ("changes", "end_m", "failure", "walk_s"),
    [
        ({"speed_window_mps": (-2.0, 2.0)}, 0.35, "hip height 0.486 m below 0.5 m", 1.191),
        ({"max_step_interval_s": 0.45}, 0.12, "no step for 0.45 s", 1.241),
    ],
)
def test_a_failing_episode_ends_at_the_tick_of_biped_evaluate_and_the_vector_env(
    changes, end_m, failure, walk_s
):
    """A constant end position that falls (the far end of the range, the speed window wide
    enough for the fall to come first) or stalls (a short step interval): the env's episode
    fails as ``biped evaluate --policy constant:END`` walks (learning's walk) does, at the same
    tick, with the same reason; so does the vector env's. The periodic checks run after the
    ticks of index 0, 10, 20... and the stall counts from the first of those after a touchdown,
    in all three (the env checked after ticks 9, 19, 29... and counted from the touchdown's own
    tick: 1.19 s for the fall, 0.78 s for the stall)."""
    config = TWRLConfig(success_walk_s=10.0, **changes)
    row = evaluate(config, f"constant:{end_m}", episodes=1, seed=0, batch=1)["rows"][0]
    assert (row["walk_s"], row["reason"]) == (walk_s, failure)
    env = FootPlacementEnv(config)
    env.reset(seed=0)  # the default start is fixed, on flat ground, without pushes
    vector = FootPlacementVectorEnv(1, config)
    vector.reset(seed=0)
    for _ in range(row["steps"] + 1):
        *_, terminated, truncated, info = env.step(np.array([end_m]))
        *_, v_terminated, _, v_info = vector.step(np.array([[end_m]]))
        if terminated or truncated:
            break
    assert terminated and v_terminated[0]
    assert (info["walk_s"], info["steps"], info["failure"]) == (walk_s, row["steps"], failure)
    assert (v_info["walk_s"][0], v_info["failure"][0]) == (walk_s, failure)
