"""TW-RL on a 3D robot: the frontal state and actions, the two-plane placement, the 3D failure
checks, the config's 3D fields, and seeded learning on M2."""

import math

import numpy as np
import pytest

from biped.control.placement import FixedPlacement, RaibertPlacement, TouchdownState
from biped.dynamics.terrain import flat
from biped.tasks.failure import FailureCheck3D
from biped.tasks.frontal import OutwardLateral, frontal_vector, lateral_actions, swing_side
from biped.tasks.planes import FollowingPlanePlacement, PlanePlacement, plane_placement
from biped.tasks.starts import start_3d
from biped.tasks.twrl import (
    WalkingTask,
    agent_names,
    learn,
    new_learners,
    new_progress,
    plane_policy,
)
from biped.tasks.twrl_config import FIELDS_3D, FIELDS_3D_AT_A_BASE, TWRLConfig, task_defaults


def _touchdown(side: float, vy: float, stance_y: float, roll: float = 0.0) -> TouchdownState:
    """A touchdown before a swing of ``side`` (+1 left), mirrored by ``side``."""
    return TouchdownState(
        t_s=1.0,
        hip_speed_mps=0.5,
        hip_height_m=0.92,
        landed_ankle_ahead_of_hip_m=0.05,
        step_length_m=0.2,
        last_stance_time_s=0.4,
        desired_speed_mps=0.5,
        hip_lateral_speed_mps=side * vy,
        landed_ankle_left_of_hip_m=side * stance_y,
        swing_hip_left_of_hip_m=side * 0.092,
        body_roll_rad=side * roll,
    )


def test_the_frontal_state_of_mirror_touchdowns_is_one_state():
    left, right = _touchdown(1.0, -0.2, -0.11, 0.03), _touchdown(-1.0, -0.2, -0.11, 0.03)
    assert swing_side(left) == 1.0 and swing_side(right) == -1.0
    np.testing.assert_array_equal(frontal_vector(left, roll=True), [-0.2, -0.11, 0.03])
    np.testing.assert_array_equal(frontal_vector(right, roll=True), frontal_vector(left, True))
    assert frontal_vector(left).shape == (2,)


def test_a_lateral_action_lands_outward_on_the_swing_side():
    actions = lateral_actions((0.0, 0.24, 0.02), 0.35)
    assert actions.n_actions == 13
    i = actions.outward_m.index(0.1)
    assert actions.swing(i, _touchdown(1.0, 0.0, -0.1)).end_left_of_hip_m == 0.1
    assert actions.swing(i, _touchdown(-1.0, 0.0, -0.1)).end_left_of_hip_m == -0.1
    assert OutwardLateral(0.1).end_left_of_hip_m(_touchdown(-1.0, 0.0, -0.1)) == -0.1


def test_the_plane_placement_takes_each_plane_from_its_part():
    td = _touchdown(1.0, 0.1, -0.1)
    placement = PlanePlacement(FixedPlacement(0.17, 0.3), lateral_rule=OutwardLateral(0.12))
    swing = placement.choose(td)
    assert (swing.end_ahead_of_hip_m, swing.swing_time_s, swing.end_left_of_hip_m) == (
        0.17,
        0.3,
        0.12,
    )
    with pytest.raises(ValueError, match="not both"):
        PlanePlacement(FixedPlacement(), FixedPlacement(), OutwardLateral(0.1))


def test_a_following_placement_holds_the_agent_and_follows_the_rule():
    """The sagittal rule is Raibert's ``follow`` for the state now; the lateral end is the one
    decided at the touchdown, whatever the state does after it."""
    rule = RaibertPlacement(gain_s=0.15, stance_time_s=0.4, min_end_m=-0.1, max_end_m=0.4)
    frontal = PlanePlacement(FixedPlacement(0.0, 0.35), lateral_rule=OutwardLateral(0.14))
    placement = FollowingPlanePlacement(rule, frontal=frontal)
    placement.choose(_touchdown(1.0, 0.1, -0.1))
    later = _touchdown(1.0, -0.3, -0.05)
    later = TouchdownState(**{**later.__dict__, "hip_speed_mps": 0.8})
    swing = placement.update(later)
    assert swing.end_left_of_hip_m == 0.14
    assert swing.end_ahead_of_hip_m == rule.follow(later).end_ahead_of_hip_m
    assert swing.end_ahead_of_hip_m == pytest.approx(0.8 * 0.4 / 2 + 0.15 * 0.3)


def test_each_learn_planes_has_its_agents_and_partners():
    m2 = task_defaults("m2")
    assert m2.learn_planes == "both" and m2.lateral_pushes_max_ns > 0.0
    assert m2.end_range_m == (-0.04, 0.20, 0.03)  # M2's own 9 sagittal actions
    expected = {
        "sagittal": (("sagittal",), FollowingPlanePlacement, 9),
        "frontal": (("frontal",), FollowingPlanePlacement, 7),
        "both": (("sagittal", "frontal"), PlanePlacement, 9),
        "joint": (("joint",), PlanePlacement, 9 * 7),
    }
    for planes, (names, kind, n_first) in expected.items():
        config = m2.replace(learn_planes=planes)
        assert agent_names(config) == names
        learners = new_learners(config)
        assert learners[0].n_actions == n_first
        assert type(plane_policy(config, learners)) is kind
    joint = new_learners(m2.replace(learn_planes="joint"))[0]
    assert joint.approximator.dim == 5
    with pytest.raises(ValueError, match="agents"):
        plane_placement("both", [FixedPlacement()])


def test_the_config_refuses_bad_3d_fields_by_name():
    with pytest.raises(ValueError, match="learn_planes"):
        TWRLConfig(robot="m2", learn_planes="diagonal")
    with pytest.raises(ValueError, match="learn_planes.*planar"):
        TWRLConfig(learn_planes="frontal")
    with pytest.raises(ValueError, match="lateral_speed_window_mps"):
        TWRLConfig(robot="m2", lateral_speed_window_mps=(0.1, 0.6))
    with pytest.raises(ValueError, match="max_tilt_rad"):
        TWRLConfig(robot="m2", max_tilt_rad=2.0)
    with pytest.raises(ValueError, match="lateral_pushes_max_ns"):
        TWRLConfig(robot="m2", lateral_pushes_max_ns=-1.0)
    with pytest.raises(ValueError, match="sagittal_learns_frontal_failures"):
        TWRLConfig(robot="m2", sagittal_learns_frontal_failures=1)


def test_a_planar_record_has_no_3d_fields_and_a_3d_one_round_trips():
    planar = TWRLConfig().to_dict()
    assert not set(FIELDS_3D) & set(planar)
    assert TWRLConfig.from_dict(planar) == TWRLConfig()
    m2 = task_defaults("m2").replace(learn_planes="joint", frontal_roll_state=True)
    assert set(FIELDS_3D) - set(FIELDS_3D_AT_A_BASE) <= set(m2.to_dict())
    assert not set(FIELDS_3D_AT_A_BASE) & set(m2.to_dict())  # the lateral base "none"
    assert TWRLConfig.from_dict(m2.to_dict()) == m2
    based = task_defaults("m2").replace(lateral_action_base="m2-reference")
    assert set(FIELDS_3D) <= set(based.to_dict())
    assert TWRLConfig.from_dict(based.to_dict()) == based


def test_the_3d_failure_checks(m2):
    check = FailureCheck3D(flat(), min_hip_height_m=0.5, max_tilt_rad=0.5)
    start = start_3d(m2, 0.4, 0.15, "left", 0.92)
    assert check.posture(start.q) is None
    low = start.q.copy()
    low[2] = 0.45
    assert check.posture(low).kind == "fall"
    tipped = start.q.copy()
    # A roll of 0.6 rad about x: quaternion (x, y, z, w) = (sin 0.3, 0, 0, cos 0.3).
    tipped[3:7] = [math.sin(0.3), 0.0, 0.0, math.cos(0.3)]
    assert check.posture(tipped).kind == "fall"
    assert "roll 0.60" in check.posture(tipped).reason
    assert check.lateral_speed(0.59) is None
    assert check.lateral_speed(-0.61).kind == "speed"
    assert check.speed(1.31).kind == "speed"
    # Whose failure each is: a roll and the lateral speed the frontal plane's, a pitch and the
    # forward speed the sagittal plane's, the hip too low both planes'.
    pitched = start.q.copy()
    pitched[3:7] = [0.0, math.sin(0.3), 0.0, math.cos(0.3)]
    assert "pitch 0.60" in check.posture(pitched).reason
    planes = [check.posture(tipped), check.lateral_speed(-0.61), check.posture(pitched)]
    planes += [check.speed(1.31), check.posture(low)]
    assert [f.plane for f in planes] == ["frontal", "frontal", "sagittal", "sagittal", ""]


def _weights(learners) -> list[np.ndarray]:
    return [learner.approximator.weights.copy() for learner in learners]


#: (blame_by_plane, sagittal_learns_frontal_failures): M2's default, each agent its own
#: plane's, every agent every failure.
BLAME_RULES = [(True, True), (True, False), (False, False)]


@pytest.mark.parametrize(("blame_by_plane", "sagittal_learns"), BLAME_RULES)
@pytest.mark.parametrize("plane", ["frontal", "sagittal", ""])
def test_a_failure_teaches_the_agents_of_its_plane(blame_by_plane, sagittal_learns, plane):
    """M2's default: a failure of the sagittal plane lowers the sagittal agent's Q only (the
    frontal agent's last step is dropped, as at the end of a walk that succeeded); one of the
    frontal plane teaches both agents. With ``blame_by_plane`` alone each plane's failure
    teaches its own agent only; without it, or for a failure of both planes, both learn. An
    agent that learns a failure learns it as the terminal -1 of its own traced Q(lambda)
    update."""
    config = task_defaults("m2").replace(
        blame_by_plane=blame_by_plane, sagittal_learns_frontal_failures=sagittal_learns
    )
    m2, planar = task_defaults("m2"), TWRLConfig()
    assert m2.blame_by_plane and m2.sagittal_learns_frontal_failures
    assert not planar.blame_by_plane and not planar.sagittal_learns_frontal_failures
    learners = new_learners(config)
    policy = plane_policy(config, learners, np.random.default_rng(0))
    policy.reset()
    policy.start_trial(_touchdown(1.0, -0.15, -0.092))
    policy.choose(_touchdown(1.0, -0.15, -0.092))
    steps = [[part._previous] for part in policy.parts]
    policy.choose(_touchdown(-1.0, -0.2, -0.1))  # a step landed: reward 0 for both agents
    for part, taken in zip(policy.parts, steps, strict=True):
        taken.append(part._previous)
    before = _weights(learners)
    assert all((b == 0.0).all() for b in before)  # Q(0) = 0, and the step's reward was 0
    # The -1 of a failure, learned: Q(s2, a2) moves by alpha (-1 - 0) along the replacing
    # traces, those of the first step (s1, a1) decayed by gamma lambda (a1 was greedy: a tie).
    expected = []
    for learner, ((s1, a1), (s2, a2)) in zip(learners, steps, strict=True):
        traces = np.zeros_like(before[0] if learner is learners[0] else before[1])
        rows, coefficients = learner.approximator.update_direction(s1)
        traces[rows, a1] = config.gamma * config.trace_decay * coefficients
        rows, coefficients = learner.approximator.update_direction(s2)
        traces[rows, a2] = np.maximum(traces[rows, a2], coefficients)
        expected.append(config.alpha * -1.0 * traces)
    assert policy.fail("speed", plane) == -1.0
    after = _weights(learners)
    taught = [not np.array_equal(b, a) for b, a in zip(before, after, strict=True)]
    if not blame_by_plane or not plane:
        assert taught == [True, True]
    elif plane == "sagittal":
        assert taught == [True, False]
    else:
        assert taught == [sagittal_learns, True]
    for learnt, a, b, e in zip(taught, after, before, expected, strict=True):
        np.testing.assert_array_equal(a, e if learnt else b)
    assert all((a <= 0.0).all() for a in after)
    # The dropped step is gone: a second failure teaches nobody.
    policy.fail("speed", "")
    assert all(np.array_equal(a, b) for a, b in zip(after, _weights(learners), strict=True))


def test_a_joint_agent_learns_every_failure():
    config = task_defaults("m2").replace(learn_planes="joint")
    learners = new_learners(config)
    policy = plane_policy(config, learners, np.random.default_rng(0))
    assert policy.part_planes == ("",)
    policy.reset()
    policy.start_trial(_touchdown(1.0, -0.15, -0.092))
    policy.choose(_touchdown(1.0, -0.15, -0.092))
    policy.choose(_touchdown(-1.0, -0.2, -0.1))
    before = _weights(learners)
    policy.fail("speed", "frontal")
    assert not np.array_equal(before[0], learners[0].approximator.weights)


def test_the_3d_start_moves_towards_its_first_stance_foot(m2):
    start = start_3d(m2, 0.4, 0.15, "right", 0.92)
    assert start.first_swing == "left"
    assert start.v[0] == 0.4 and start.v[1] == -0.15 and start.sway_mps == 0.15


#: M2's default task with a shorter success time: two agents from zero knowledge, through
#: sideways pushes up to 5 N s.
QUICK = task_defaults("m2").replace(success_walk_s=20.0, max_trials=30)


def test_m2_learns_both_planes_from_zero_knowledge_seeded():
    """Seed 0: the two agents walk 20 s, through the pushes, within 30 trials (measured: 5;
    3 at step size 0.5; 22 with Spring Flamingo's sagittal actions); the first trial fails
    (zero knowledge is no walking)."""
    task = WalkingTask(QUICK)
    progress = learn(task, new_progress(QUICK, 0))
    assert progress.succeeded
    assert progress.records[0].failure != ""
    assert progress.frontal_learner is not None and progress.frontal_learner.n_updates > 0
    assert progress.learner.n_updates > 0


def test_an_interrupted_m2_run_resumes_to_the_same_agents(tmp_path):
    """Both agents, the generator and the records are in the checkpoint: 2 trials, stopped,
    then resumed to 4, end as 4 trials without a stop, bit for bit."""
    from biped.experiments.checkpoint import load_checkpoint
    from biped.experiments.run import run_learning

    config = QUICK.replace(max_trials=4)
    whole = run_learning(config, 3, tmp_path / "whole")
    run_learning(config, 3, tmp_path / "cut", stop_after_trials=2)
    resumed = run_learning(config, 3, tmp_path / "cut")
    assert resumed["walk_s_per_trial"] == whole["walk_s_per_trial"]
    a = load_checkpoint(tmp_path / "whole" / "checkpoint.npz").progress
    b = load_checkpoint(tmp_path / "cut" / "checkpoint.npz").progress
    assert len(a.learners) == len(b.learners) == 2
    for x, y in zip(a.learners, b.learners, strict=True):
        for key, value in x.state_dict().items():
            np.testing.assert_array_equal(value, y.state_dict()[key])


def test_a_saved_m2_agent_walks_frozen(tmp_path, m2):
    """``biped walk m2 --controller learned``'s controller: the run's agents, frozen, in 3D."""
    from biped.control.turkey3d import TurkeyWalking3D
    from biped.experiments.learn_command import learned_controller
    from biped.experiments.run import run_learning
    from biped.tasks.walking import walk

    run_learning(QUICK.replace(max_trials=1), 0, tmp_path / "run")
    controller = learned_controller(m2, tmp_path / "run" / "checkpoint.npz", 0.5)
    assert isinstance(controller, TurkeyWalking3D)
    assert type(controller.placement) is PlanePlacement
    result = walk(m2, controller, 0.5)
    assert result.walked_s == 0.5 and result.steps >= 1


@pytest.mark.slow
def test_m2_learns_both_planes_over_ten_seeds_within_the_issues_bar():
    """Issue 10: two agents from zero knowledge walk 100 s through the sideways pushes in a
    median of at most 50 trials over 10 seeds, every seed within 150 (measured, M2's default,
    the frontal agent told only its plane's failures, the sagittal agent every failure, step
    size 0.25: 21, 24, 6, 39, 13, 35, 42, 3, 43, 13; with step size 0.5 36, 63, 6, 21, 12,
    41, 16, 3, 6, 26; told every failure, seed 6 did not learn within 150; docs/learning.md,
    study m2-planes)."""
    config = task_defaults("m2").replace(max_trials=150)
    task = WalkingTask(config)
    trials = []
    for seed in range(10):
        progress = learn(task, new_progress(config, seed))
        trials.append(progress.trials if progress.succeeded else math.inf)
    assert max(trials) <= 150
    assert float(np.median(trials)) <= 50


@pytest.mark.slow
def test_m2_learns_both_planes_from_random_starts_within_the_issues_bar():
    """Issue 10: from random starts (first stance foot, forward speed and sway drawn each
    trial), every seed of 10 walks 100 s within 200 trials. Measured with M2's default (step
    size 0.25): 8, 30, 6, 40, 5, 7, 3, 26, 6, 68. With step size 0.5 15, 43, 6, never, 5, 7,
    7, 50, 6, 69: seed 3 walked 89 s at trial 29, then 1 to 3 s trials to the end, from starts
    the capture point walks (docs/learning.md, study m2-random-start)."""
    config = task_defaults("m2").replace(random_start=True, max_trials=200)
    task = WalkingTask(config)
    trials = []
    for seed in range(10):
        progress = learn(task, new_progress(config, seed))
        trials.append(progress.trials if progress.succeeded else math.inf)
    assert max(trials) <= 200


def _walk_trials(config: TWRLConfig, seed: int, n_trials: int) -> tuple[list, list, list, bool]:
    """The first ``n_trials`` learning trials of ``config``: each trial's record, the touchdowns
    its controller saw, the body's end state (q, v), and whether the kernel followed the rule."""
    task = WalkingTask(config)
    progress = new_progress(config, seed)
    records, touchdowns, ends = [], [], []
    for _ in range(n_trials):
        records.append(task.run_trial(progress))
        touchdowns.append(list(task.controller_3d.touchdowns))
        ends.append(np.concatenate((task.sim.sensors.q, task.sim.sensors.v)))
    return records, touchdowns, ends, task.controller_3d.ticks_in_one_call


@pytest.mark.parametrize("learn_planes", ["frontal", "sagittal"])
def test_the_kernel_follows_the_rule_part_as_the_python_update_does(learn_planes, monkeypatch):
    """*frontal* (Raibert's sagittal rule followed) and *sagittal* (the reference M2 lateral
    rule followed): with the rule part followed in the compiled tick, the first learning trials
    (zero knowledge, exploring: several seconds of walking and falling, trials cut at 5 s) land
    the same touchdowns and end in the same state as with the rule asked from Python at every
    tick, to round-off."""
    config = task_defaults("m2").replace(learn_planes=learn_planes, success_walk_s=5.0)
    records, touchdowns, ends, one_call = _walk_trials(config, 4, 3)
    assert one_call  # the kernel follows: Python only at touchdowns
    monkeypatch.setattr(FollowingPlanePlacement, "followed_rules", lambda self: None)
    records_py, touchdowns_py, ends_py, one_call_py = _walk_trials(config, 4, 3)
    assert not one_call_py  # the rule asked from Python every tick, as before
    assert sum(len(t) for t in touchdowns) >= 6 and sum(r.walk_s for r in records) > 3.0
    for a, b in zip(records, records_py, strict=True):
        assert (a.walk_s, a.steps, a.failure) == (b.walk_s, b.steps, b.failure)
    for a, b in zip(touchdowns, touchdowns_py, strict=True):
        assert len(a) == len(b)
        for x, y in zip(a, b, strict=True):
            np.testing.assert_allclose(
                np.array(list(x.__dict__.values()), dtype=float),
                np.array(list(y.__dict__.values()), dtype=float),
                rtol=0.0,
                atol=1e-9,
            )
    for a, b in zip(ends, ends_py, strict=True):
        np.testing.assert_allclose(a, b, rtol=0.0, atol=1e-9)
