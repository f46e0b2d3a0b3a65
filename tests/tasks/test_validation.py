"""The validation stopping rule: learning ends only when the frozen policy walks fixed courses
that no learning run or evaluation draws; the run is the seed's up to the seed's stopping point
(validation draws nothing from the run's generator), and it resumes exactly."""

import numpy as np
import pytest

from biped.control.placement import TouchdownState
from biped.experiments.checkpoint import load_checkpoint
from biped.experiments.run import run_learning
from biped.learning import QLearner
from biped.tasks.evaluate import episode_generator, policy_maker
from biped.tasks.frozen import FrozenPolicy, frozen_action
from biped.tasks.twrl import WalkingTask, new_learner
from biped.tasks.twrl_config import TWRLConfig
from biped.tasks.validation import course_generator, successes_needed, validate

#: Random slopes without the ankle control, the slope known, 10 s walks: with seed 1 the seed's
#: rule stops at trial 6 (a lucky course), and the frozen policy of then fails a validation
#: course (measured), so learning goes on.
SLOPES = TWRLConfig(
    ankle_control=False,
    terrain="random-slopes:0.1",
    end_range_m=(0.15, 0.31, 0.02),
    terrain_knowledge="local-slope",
    success_walk_s=10.0,
    max_trials=60,
)


def test_the_validation_courses_are_fixed_and_apart_from_learning_and_evaluation():
    draws = [course_generator(c).random(4) for c in range(3)]
    assert np.array_equal(draws[0], course_generator(0).random(4))
    assert not np.array_equal(draws[0], draws[1])
    for other in (np.random.default_rng(0), episode_generator(0, 0), episode_generator(0, 1)):
        assert not np.array_equal(draws[0], other.random(4))
    with pytest.raises(ValueError, match="course"):
        course_generator(-1)


def test_the_successes_needed_round_up_without_round_off():
    assert successes_needed(5, 0.8) == 4
    assert successes_needed(5, 1.0) == 5
    assert successes_needed(10, 0.7) == 7
    assert successes_needed(3, 0.01) == 1


@pytest.mark.parametrize(
    ("field", "value"),
    [("validation_courses", -1), ("validation_courses", 101), ("validation_courses", 1.5),
     ("validation_min_success", 0.0), ("validation_min_success", 1.5),
     ("validation_min_success", float("nan"))],
)  # fmt: skip
def test_bad_validation_settings_are_refused_by_name(field, value):
    with pytest.raises(ValueError, match=field):
        TWRLConfig(**{field: value})


def test_learning_goes_on_until_the_frozen_policy_walks_every_validation_course(tmp_path):
    seed_rule = run_learning(SLOPES, 1, tmp_path / "seed")
    validated = run_learning(SLOPES.replace(validation_courses=5), 1)
    assert seed_rule["success"] and "validation" not in seed_rule
    assert validated["success"]
    assert validated["validation"] == {
        "passed": True, "successes": 5, "walked": 5, "needed": 5, "walk_s": 50.0,
    }  # fmt: skip
    n = seed_rule["trials"]
    # The same draws up to the seed's stopping point: validation uses its own streams.
    assert validated["walk_s_per_trial"][:n] == seed_rule["walk_s_per_trial"]
    assert validated["trials"] > n
    # The seed's agent, frozen at its first success, fails a course: that success was luck.
    learner = load_checkpoint(tmp_path / "seed" / "checkpoint.npz").progress.learner
    early = validate(WalkingTask(SLOPES.replace(validation_courses=5)), [learner])
    assert not early.passed and early.successes < 5


def test_a_validated_run_resumes_exactly_and_its_final_agent_walks_the_courses(tmp_path):
    config = SLOPES.replace(validation_courses=5)
    whole = run_learning(config, 1)
    cut = run_learning(config, 1, tmp_path / "run", stop_after_trials=7)
    assert cut["interrupted"] and cut["trials"] == 7
    resumed = run_learning(config, 1, tmp_path / "run")
    for key in ("trials", "walk_s_per_trial", "failures", "q_updates", "validation"):
        assert resumed[key] == whole[key]
    learner = load_checkpoint(tmp_path / "run" / "checkpoint.npz").progress.learner
    task = WalkingTask(config)
    assert validate(task, [learner]).passed
    # Walked as `biped evaluate` walks it, course by course: every course 10 s, no failure.
    policy = FrozenPolicy(learner, task.actions, ground_slope=True)
    for course in range(5):
        assert task.run_episode(policy, course_generator(course)).failure is None


def test_a_learner_knowing_the_next_step_is_validated_as_it_is_evaluated():
    # The validation policy (validate walks task.frozen_policy) of a "next-step" learner reads
    # the grade ahead as its last state component, as `biped evaluate` does, not the commanded
    # speed (the 4th component of a speed-command learner's state).
    config = TWRLConfig(
        terrain="stairs:0.05:0.3",
        terrain_knowledge="next-step",
        controller_terrain_knowledge="next-step",
        validation_courses=1,
    )
    task = WalkingTask(config)
    state = new_learner(config).state_dict()
    rng = np.random.default_rng(0)
    for name in state:
        if name.endswith("weights"):
            state[name] = rng.normal(0.0, 1.0, state[name].shape)
    learner = QLearner.from_state_dict(state)
    validating = task.frozen_policy([learner])
    evaluating = policy_maker(state, task)()
    chosen = []
    for grade_rad in np.linspace(-0.2, 0.2, 9):
        td = TouchdownState(
            t_s=1.0, hip_speed_mps=0.5, hip_height_m=0.8, landed_ankle_ahead_of_hip_m=0.1,
            step_length_m=0.3, last_stance_time_s=0.6, desired_speed_mps=0.5,
            ground_slope_rad=float(grade_rad),
        )  # fmt: skip
        s = np.array([0.5, 0.1, 0.3, grade_rad])
        swing = validating.choose(td)
        assert swing == evaluating.choose(td)
        assert swing == task.actions.swing(frozen_action(learner.values(s)))
        chosen.append(swing.end_ahead_of_hip_m)
    assert len(set(chosen)) > 1  # the grade decides: a policy blind to it would not pass


@pytest.mark.parametrize(
    ("terrains", "match"),
    [(("stairs:0.03:0.25",), "one terrain per validation course"),
     (("stairs:0.03:0.25", "stairs:0.03..0.08:0.4"), "fixed ground"),
     (("stairs:0.03:0.25", "random-slopes:0.1"), "fixed ground"),
     (("stairs:0.03:0.25", "steps"), "validation_terrains")],
)  # fmt: skip
def test_bad_validation_terrains_are_refused_by_name(terrains, match):
    with pytest.raises(ValueError, match=match):
        TWRLConfig(validation_courses=2, validation_terrains=terrains)


def test_named_validation_terrains_are_walked_course_by_course_the_rest_drawn_as_before():
    corners = ("stairs:0.03:0.4", "stairs:0.08:0.25", "flat")
    config = TWRLConfig(
        terrain="stairs:0.05:0.3",
        terrain_knowledge="next-step",
        controller_terrain_knowledge="next-step",
        success_walk_s=2.0,
        validation_courses=3,
        validation_min_success=1.0,
        validation_terrains=corners,
    )
    assert config.to_dict()["validation_terrains"] == list(corners)
    assert "validation_terrains" not in TWRLConfig().to_dict()
    assert TWRLConfig.from_dict(config.to_dict()) == config
    task = WalkingTask(config)
    learning_ground = task.sim.terrain  # a fixed ground: the simulator's own
    walked = []
    run_episode = task.run_episode

    def recording(policy, rng, conditions=None):
        walked.append(conditions)
        return run_episode(policy, rng, conditions=conditions)

    task.run_episode = recording
    outcome = validate(task, [new_learner(config)])
    assert outcome.walked == len(walked) >= 1
    plain = WalkingTask(config.replace(validation_terrains=()))
    for course, conditions in enumerate(walked):
        rise, tread = (
            (0.0, None) if corners[course] == "flat" else map(float, corners[course].split(":")[1:])
        )
        # Risers every tread from x = 1 m, of the named rise.
        if tread is not None:
            assert conditions.terrain.height_m(1.0 + 2.5 * tread) == pytest.approx(3 * rise)
        # The start is the course's own draw, as without named terrains.
        drawn = plain.conditions(course_generator(course))
        assert np.array_equal(conditions.start.q, drawn.start.q)
    # The learning ground is back in the simulator and the failure checks.
    assert task.sim.terrain is learning_ground and task.check.terrain is learning_ground
