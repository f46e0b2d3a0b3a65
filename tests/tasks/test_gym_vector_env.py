"""The vector env: each of its envs is the single env, whatever the others do.

On single simulators (``physics="stack"``) it gives, env by env, bit for bit what Gymnasium's
own :class:`~gymnasium.vector.SyncVectorEnv` of single :class:`FootPlacementEnv` s gives (the
reference of the next-step autoreset); on the batch, an env walks the same walk to the last bit
in a vector of one and in a vector of three whose other envs act otherwise and end at other
times (so its robot is paused and resumed at its touchdowns while they walk on).
"""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

from biped.tasks.gym_env import ENV_ID, FootPlacementEnv  # noqa: E402
from biped.tasks.gym_vector_env import FootPlacementVectorEnv  # noqa: E402

#: Short episodes, so that terminations and truncations both come within a few steps.
TASK = {"learn": "both", "success_walk_s": 2.0}


def _actions(space, rng: np.random.Generator, n_steps: int) -> list[np.ndarray]:
    return [rng.uniform(space.low, space.high) for _ in range(n_steps)]


def _run(envs, seed, actions) -> tuple[list, dict]:
    """Every step's (obs, reward, terminated, truncated) and info's entries (and their masks:
    which envs stepped, which were reset) of walk_s, steps, failure, posture."""
    obs, _ = envs.reset(seed=seed)
    keys = [f"{m}{k}" for k in ("walk_s", "steps", "failure", "posture") for m in ("", "_")]
    out, infos = [(obs,)], {key: [] for key in keys}
    for a in actions:
        obs, r, terminated, truncated, info = envs.step(a)
        assert envs.observation_space.contains(obs)
        out.append((obs, r, terminated, truncated))
        for key in keys:
            infos[key].append(info.get(key))
    return out, infos


def _vector_equals_sync(vector, sync, seed: int, steps: int) -> list:
    """Step ``vector`` and ``sync`` (a SyncVectorEnv of single envs) with the same random
    actions; assert every step's outputs and info entries equal to the last bit, and return
    the vector's steps."""
    actions = _actions(vector.action_space, np.random.default_rng(0), steps)
    got, got_info = _run(vector, seed, actions)
    want, want_info = _run(sync, seed, actions)
    for mine, theirs in zip(got, want, strict=True):
        assert all(np.array_equal(a, b) for a, b in zip(mine, theirs, strict=True))
    for key in got_info:
        for a, b in zip(got_info[key], want_info[key], strict=True):
            assert (a is None and b is None) or np.array_equal(a, b), key
    return got


@pytest.mark.parametrize("robot, steps, seed", [("spring-flamingo", 14, 5), ("m2", 8, 4)])
def test_each_env_is_the_single_env_bit_for_bit_autoresets_included(robot, steps, seed):
    """Two envs, a few steps of random swings: observations, rewards, terminations,
    truncations and infos equal SyncVectorEnv's of single envs to the last bit, through
    episodes that fail, are truncated (Spring Flamingo) and are reset on the next step."""
    n = 2
    task = TASK if robot == "spring-flamingo" else {"robot": robot, "success_walk_s": 2.0}
    vector = FootPlacementVectorEnv(n, physics="stack", **task)
    sync = gymnasium.vector.SyncVectorEnv([lambda: FootPlacementEnv(**task) for _ in range(n)])
    got = _vector_equals_sync(vector, sync, seed, steps)
    terminated = np.array([s[2] for s in got[1:]])
    truncated = np.array([s[3] for s in got[1:]])
    assert terminated.any() or truncated.any()  # episodes ended, and were reset
    if robot == "spring-flamingo":
        assert terminated.any() and truncated.any()  # both kinds of end


@pytest.mark.parametrize("robot", ["spring-flamingo", "m2"])
def test_an_env_on_the_batch_walks_the_same_whatever_num_envs_and_the_others(robot):
    """Env 1 of three on the batch, its seed and actions those of a vector of one: the same
    observations, rewards, terminations and truncations bit for bit, while env 0 and env 2
    act at random and end (and restart) at other times."""
    task = dict(TASK, robot=robot, success_walk_s=2.0 if robot == "m2" else 3.0)
    if robot == "m2":
        task.pop("learn")
    steps = 8 if robot == "m2" else 12
    alone = FootPlacementVectorEnv(1, **task)
    mine = _actions(alone.action_space, np.random.default_rng(1), steps)
    got, _ = _run(alone, [7], mine)
    three = FootPlacementVectorEnv(3, **task)
    rng = np.random.default_rng(2)
    others = _actions(three.action_space, rng, steps)
    for a, b in zip(others, mine, strict=True):
        a[1] = b[0]
    shared, _ = _run(three, [11, 7, 12], others)
    for one, many in zip(got, shared, strict=True):
        assert all(np.array_equal(a[0], b[1]) for a, b in zip(one, many, strict=True))
    ends = np.array([s[2] | s[3] for s in shared[1:]])
    assert ends[:, [0, 2]].any()  # the others ended (and restarted) at their own times


def test_make_vec_builds_it_with_next_step_autoreset():
    envs = gymnasium.make_vec(f"biped.tasks.gym_env:{ENV_ID}", num_envs=2)
    assert isinstance(envs.unwrapped, FootPlacementVectorEnv)
    assert envs.metadata["autoreset_mode"] == gymnasium.vector.AutoresetMode.NEXT_STEP
    obs, info = envs.reset(seed=0)
    assert envs.observation_space.contains(obs) and obs.shape == (2, 3)
    assert np.array_equal(obs[0], obs[1]) and list(info["posture"]) == [0, 0]  # a fixed start
    assert envs.single_action_space == FootPlacementEnv().action_space


def test_bad_use_is_refused_naming_the_field():
    envs = FootPlacementVectorEnv(2)
    with pytest.raises(gymnasium.error.ResetNeeded):
        envs.step(np.zeros((2, 1)))
    envs.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        envs.step(np.zeros((3, 1)))
    with pytest.raises(ValueError, match="finite"):
        envs.step(np.array([[0.1], [np.nan]]))
    with pytest.raises(ValueError, match="reset_mask"):
        envs.reset(options={"reset_mask": np.zeros(2, dtype=bool)})
    with pytest.raises(ValueError, match="num_envs"):
        FootPlacementVectorEnv(0)
    with pytest.raises(ValueError, match="physics"):
        FootPlacementVectorEnv(2, physics="warp")
