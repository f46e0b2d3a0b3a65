"""Episodes in lockstep: each episode of a batch is the episode walked alone."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from biped.dynamics.terrain import random_slopes
from biped.robots import make_robot
from biped.tasks.batch_walk import (
    BatchEpisodes,
    EpisodeJob,
    batch_physics_available,
    learn_lockstep,
)
from biped.tasks.evaluate import episode_generator, evaluate
from biped.tasks.failure import BatchMeanSpeed, FailureCheck, MeanSpeed, planar_periodic_failed
from biped.tasks.twrl import WalkingTask, learn, new_learners, new_progress
from biped.tasks.twrl_config import TWRLConfig, task_defaults

#: Spring Flamingo episodes that differ in everything an episode draws: start, ground, pushes,
#: speed commands; one of seed 3's falls.
PLANAR = TWRLConfig(
    random_start=True,
    random_speed_range_mps=(0.3, 0.7),
    terrain="random-slopes:0.05",
    pushes_max_ns=8.0,
    speed_command_mps=(0.3, 0.7),
    speed_command_interval_s=(0.5, 1.5),
    success_walk_s=3.0,
)
#: M2 episodes from random starts.
SPATIAL = task_defaults("m2").replace(random_start=True, success_walk_s=2.0)


def _same_walks(a: dict, b: dict) -> None:
    assert a["walk_s_per_episode"] == b["walk_s_per_episode"]
    assert [r["failure"] for r in a["rows"]] == [r["failure"] for r in b["rows"]]
    assert [r["steps"] for r in a["rows"]] == [r["steps"] for r in b["rows"]]
    assert a["success_rate"] == b["success_rate"]


def test_batched_mean_speeds_are_the_single_ones_bit_for_bit():
    rng = np.random.default_rng(4)
    batch = BatchMeanSpeed(3, 0.1, 1e-3)
    singles = [MeanSpeed(0.1, 1e-3) for _ in range(3)]
    for r, single in enumerate(singles):
        x, speed = rng.normal(), rng.uniform(0.2, 0.8)
        single.reset(x, speed)
        batch.reset(r, x, speed)
    x = rng.normal(size=3)
    for tick in range(250):
        x = x + rng.uniform(0.0, 1e-3, size=3)
        if tick == 120:  # a slot restarts mid-window
            singles[1].reset(float(x[1]), 0.5)
            batch.reset(1, float(x[1]), 0.5)
        means = batch.update(x)
        assert means.tolist() == [s.update(float(xi)) for s, xi in zip(singles, x, strict=True)]


def test_the_compiled_periodic_check_fails_exactly_where_the_python_one_does():
    """The batch's planar periodic checks (body contact, posture, stall, compiled) against
    :meth:`FailureCheck.periodic`, at seeded states around every threshold on rough ground."""
    robot = make_robot("spring-flamingo")
    terrain = random_slopes(np.random.default_rng(0), max_angle_rad=0.2)
    check = FailureCheck(robot, terrain, min_hip_height_m=0.5, max_step_interval_s=2.0)
    rng = np.random.default_rng(1)
    q0 = robot.neutral_configuration()
    failed = 0
    for _ in range(3000):
        q = q0.copy()
        q[0] = rng.uniform(-1.0, 8.0)
        q[1] = terrain.height_m(q[0]) + rng.uniform(0.3, 1.0)
        q[2] = rng.uniform(-2.0, 2.0)
        q[check.hip_q] = rng.uniform(-2.5, 2.5, size=2)
        body, t_s, last_s = int(rng.random() < 0.05), rng.uniform(0, 10), rng.uniform(0, 10)
        sensors = SimpleNamespace(q=q, body_contact=np.array([body]))
        expected = check.periodic(sensors, t_s, last_s) is not None
        got = planar_periodic_failed(
            body, q, terrain.x_m, terrain.z_m, np.array(check.hip_q), check.periodic_limits,
            t_s, last_s,
        )  # fmt: skip
        assert got == expected
        failed += expected
    assert 300 < failed < 2700  # both outcomes, many times


def test_batched_evaluation_on_single_simulators_is_the_unbatched_one_exactly(monkeypatch):
    """On a stack of single simulators the lockstep changes nothing: every row (walk time,
    failure and its reason, steps, distance) of 5 Spring Flamingo episodes in 2 slots (slots
    refilled as episodes end) equals the unbatched evaluation's, pushes, slopes and speed
    commands included; so does a frozen learner's on M2 in 2 slots."""
    import biped.tasks.evaluate as evaluation

    monkeypatch.setattr(evaluation, "batch_physics", lambda config: "stack")
    alone = evaluate(PLANAR, "constant:0.1", episodes=5, seed=3)
    batched = evaluate(PLANAR, "constant:0.1", episodes=5, seed=3, batch=2)
    assert batched == alone
    assert alone["distinct_episodes"] == 5
    assert {r["failure"] for r in alone["rows"]} > {""}  # some fall: slots refill mid-batch
    learners = new_learners(SPATIAL)
    assert evaluate(SPATIAL, learners, episodes=3, seed=1, batch=2) == evaluate(
        SPATIAL, learners, episodes=3, seed=1
    )


@pytest.mark.skipif(not batch_physics_available(), reason="no BatchSimulator")
@pytest.mark.parametrize(
    "config",
    [PLANAR.replace(pushes_max_ns=0.0), PLANAR, SPATIAL],
    ids=["sf", "sf-pushed", "m2"],
)
def test_batched_evaluation_walks_the_same_episodes(config):
    """On the batch simulator each episode walks as long, fails the same way and steps as often
    as alone (the batch's physics agrees with the single simulator's to round-off), pushed
    episodes too (their pushes on the batch's slots)."""
    policy = "raibert"
    alone = evaluate(config, policy, episodes=4, seed=5)
    batched = evaluate(config, policy, episodes=4, seed=5, batch=3)
    _same_walks(batched, alone)


@pytest.mark.slow
@pytest.mark.skipif(not batch_physics_available(), reason="no BatchSimulator")
@pytest.mark.parametrize("robot", ["spring-flamingo", "m2"])
def test_100_s_walks_on_the_batch_are_the_walks_alone(robot):
    """The issue's 100 s: each of 4 random starts of the robot's default task (M2's with its
    sideways pushes), walked 100 s by Raibert's rule in 4 slots, walks as long, fails the same
    way (or not at all) and steps as often as alone."""
    config = task_defaults(robot).replace(random_start=True, success_walk_s=100.0)
    alone = evaluate(config, "raibert", episodes=4, seed=5)
    batched = evaluate(config, "raibert", episodes=4, seed=5, batch=4)
    _same_walks(batched, alone)
    assert max(alone["walk_s_per_episode"]) == 100.0  # at least one walks the whole 100 s


def test_a_batch_refuses_what_it_cannot_walk():
    with pytest.raises(ValueError, match="engine"):
        BatchEpisodes(WalkingTask(TWRLConfig(engine="mujoco")), 2)
    with pytest.raises(ValueError, match="physics"):
        BatchEpisodes(WalkingTask(TWRLConfig()), 2, physics="gpu")
    with pytest.raises(ValueError, match="batch"):
        evaluate(TWRLConfig(), "raibert", episodes=2, batch=0)
    with pytest.raises(ValueError, match="n_slots"):
        BatchEpisodes(WalkingTask(TWRLConfig()), 0)


@pytest.mark.skipif(not batch_physics_available(), reason="no BatchSimulator")
def test_a_torque_that_is_not_finite_is_refused_as_the_simulator_refuses_it():
    """The one-call tick checks the torques before the physics, as ``BatchSimulator.step``
    does, and raises the simulator's own error (a controller whose height gain is NaN)."""
    from biped.control import turkey_kernel
    from biped.tasks.evaluate import baseline_policy

    task = WalkingTask(TWRLConfig(success_walk_s=0.5))
    episodes = BatchEpisodes(task, 2)
    jobs = iter([EpisodeJob(0, baseline_policy("raibert", task.config), np.random.default_rng(0))])

    def next_job():
        job = next(jobs, None)
        if job is None:  # slot 0 is attached: spoil its gain
            episodes.controllers.controllers[0].kernel_arrays()[0][turkey_kernel.F_KZ] = np.nan
        return job

    with pytest.raises(ValueError, match="tau_nm must be finite for every active robot; row 0"):
        episodes.run_source(next_job, lambda key, episode: None)


def test_a_batch_returns_each_job_under_its_key():
    task = WalkingTask(TWRLConfig(success_walk_s=0.5))
    jobs = [EpisodeJob(f"e{i}", _fixed(task), episode_generator(0, i)) for i in range(3)]
    seen = []
    done = BatchEpisodes(task, 2, physics="stack").run(jobs, lambda key, ep: seen.append(key))
    assert sorted(done) == sorted(seen) == ["e0", "e1", "e2"]
    alone = task.run_episode(_fixed(task), episode_generator(0, 1))
    batched = done["e1"]
    assert (batched.walk_s, batched.failure, batched.steps, batched.distance_m) == (
        alone.walk_s,
        alone.failure,
        alone.steps,
        alone.distance_m,
    )


def _fixed(task):
    from biped.tasks.evaluate import baseline_policy

    return baseline_policy("raibert", task.config)


@pytest.mark.parametrize("physics", ["stack", "batch"])
def test_diverging_episodes_end_in_their_slot_alone(monkeypatch, physics, foot_guard_lifted):
    """A robot too light for the time step diverges in every episode; in a batch each ends as
    a fall at its own tick, as alone, and its slot takes the next episode."""
    import biped.tasks.evaluate as evaluation

    if physics == "batch" and not batch_physics_available():
        pytest.skip("no BatchSimulator")
    monkeypatch.setattr(evaluation, "batch_physics", lambda config: physics)
    light = TWRLConfig(
        random_start=True,
        robot_params=("foot_mass_kg=0.001", "foot_inertia_kgm2=1e-7"),
        success_walk_s=1.0,
    )
    alone = evaluate(light, "raibert", episodes=3, seed=0)
    batched = evaluate(light, "raibert", episodes=3, seed=0, batch=2)
    assert len(alone["diverged_episodes"]) == 3
    _same_walks(batched, alone)
    assert batched["diverged_episodes"] == alone["diverged_episodes"]
    if physics == "stack":
        assert batched == alone


#: Short learning runs: a few trials of 2 s from random starts.
LEARNING = TWRLConfig(random_start=True, success_walk_s=2.0, max_trials=6)


def _records(progress):
    return [(r.walk_s, r.failure, r.steps, r.distance_m, r.posture) for r in progress.records]


def test_lockstep_learning_of_two_seeds_is_each_seed_alone():
    """Two seeds learning in lockstep: on single simulators each run is bit for bit
    ``learn``'s; on the batch simulator each is bit for bit the same seed learning alone in
    a batch of one, and the two runs' Q tables too."""
    task = WalkingTask(LEARNING)
    stacked = learn_lockstep(task, [new_progress(LEARNING, s) for s in (0, 1)], physics="stack")
    for seed, run in zip((0, 1), stacked, strict=True):
        alone = learn(task, new_progress(LEARNING, seed))
        assert _records(run) == _records(alone)
        assert run.trials >= 2
    if not batch_physics_available():
        return
    together = learn_lockstep(task, [new_progress(LEARNING, s) for s in (0, 1)])
    for seed, run in zip((0, 1), together, strict=True):
        (alone,) = learn_lockstep(task, [new_progress(LEARNING, seed)])
        assert _records(run) == _records(alone)
        assert np.array_equal(
            run.learner.state_dict()["approximator.weights"],
            alone.learner.state_dict()["approximator.weights"],
        )
