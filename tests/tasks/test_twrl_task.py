"""The walking task as a learning problem: state, reward, failures, actions, starts, config."""

import math

import numpy as np
import pytest

from biped.control.placement import FixedPlacement, TouchdownState
from biped.control.turkey import TurkeyWalking
from biped.dynamics.terrain import flat
from biped.learning import QLearner, make_approximator
from biped.robots import make_robot
from biped.robots.build import GRAVITY_MPS2
from biped.tasks.actions import LEARN_MODES, make_action_set
from biped.tasks.failure import FailureCheck, MeanSpeed
from biped.tasks.learned import LearnedPlacement
from biped.tasks.observation import FAILURE_KINDS, STATE_NAMES, Observation, reward
from biped.tasks.scaling import scaled_turkey_parameters
from biped.tasks.starts import START_POSTURES_M, posture_start, random_posture_start
from biped.tasks.twrl import Progress, WalkingTask, controller_parameters, new_learner
from biped.tasks.twrl_config import TWRLConfig


@pytest.mark.parametrize("kind", [None, *FAILURE_KINDS])
def test_reward_terms_sum_to_the_reward(kind):
    r, terms = reward(kind)
    assert set(terms) == set(FAILURE_KINDS)
    assert sum(terms.values()) == r
    assert r == (0.0 if kind is None else -1.0)


def test_reward_refuses_an_unknown_failure():
    with pytest.raises(ValueError, match="failure_kind"):
        reward("tripped")


def test_observation_order_and_units():
    td = TouchdownState(1.0, 0.61, 0.8, 0.12, 0.33, 0.4, 0.5)
    obs = Observation.from_touchdown(td)
    assert STATE_NAMES == ("hip_speed_mps", "landed_ankle_ahead_of_hip_m", "step_length_m")
    np.testing.assert_array_equal(obs.vector(), [0.61, 0.12, 0.33])


@pytest.fixture(scope="module")
def check(spring_flamingo):
    return FailureCheck(spring_flamingo, flat())


def test_the_start_is_no_failure(spring_flamingo, check):
    start = posture_start(spring_flamingo, 0, 0.4, 0.82)
    assert check.posture(start.q) is None
    assert check.speed(start.v[0]) is None
    assert check.stall(1.9, 0.0) is None


def test_failures_are_detected_by_kind(spring_flamingo, check):
    start = posture_start(spring_flamingo, 0, 0.4, 0.82)
    low = start.q.copy()
    low[1] = 0.45
    assert check.posture(low).kind == "fall"
    for vx in (-0.1, 1.3, 2.0, -1.0):
        assert check.speed(vx).kind == "speed"
    assert check.speed(1.29) is None
    assert check.stall(2.5, 0.0).kind == "stall"


def test_a_knee_or_the_trunk_on_the_ground_is_body_contact(spring_flamingo):
    # With Spring Flamingo's 0.42 m thighs a knee reaches the flat ground only below the usual
    # fall height, so test the contact checks with a lower one.
    check = FailureCheck(spring_flamingo, flat(), min_hip_height_m=0.3)
    q = posture_start(spring_flamingo, 0, 0.4, 0.82).q
    q[1] = 0.43  # thighs vertical: the knees 1 cm above the ground
    for side in ("left", "right"):
        q[spring_flamingo.joint_q_index(f"{side}_hip")] = 0.0
    assert check.posture(q).kind == "body_contact"
    assert check.posture(q).reason == "knee on the ground"
    q[1] = 0.46
    assert check.posture(q) is None
    q[2] = 2.5  # the trunk pitched over, its top 3 cm above the ground
    q[1] = 0.35
    for side in ("left", "right"):
        q[spring_flamingo.joint_q_index(f"{side}_hip")] = -2.5
    assert check.posture(q).reason == "trunk on the ground"


@pytest.mark.parametrize("mode", LEARN_MODES)
def test_action_sets(mode):
    actions = make_action_set(mode, (-0.05, 0.35, 0.02), (0.25, 0.45, 0.05), 0.12, 0.35)
    n_end, n_time = {"end-position": (21, 1), "swing-time": (1, 5), "both": (21, 5)}[mode]
    assert actions.n_actions == n_end * n_time
    first, last = actions.swing(0), actions.swing(actions.n_actions - 1)
    assert first.end_ahead_of_hip_m == (-0.05 if n_end > 1 else 0.12)
    assert last.end_ahead_of_hip_m == (0.35 if n_end > 1 else 0.12)
    assert first.swing_time_s == (0.25 if n_time > 1 else 0.35)
    assert last.swing_time_s == (0.45 if n_time > 1 else 0.35)


def test_random_starts_come_from_the_generator(spring_flamingo):
    def draw(seed):
        rng = np.random.default_rng(seed)
        return [random_posture_start(spring_flamingo, rng, (0.2, 0.6), 0.82) for _ in range(20)]

    a, b = draw(3), draw(3)
    assert [(s.posture, s.speed_mps) for s in a] == [(s.posture, s.speed_mps) for s in b]
    assert {s.posture for s in a} == set(range(len(START_POSTURES_M)))
    assert all(0.2 <= s.speed_mps <= 0.6 for s in a)


def test_start_postures_stand_on_flat_feet(spring_flamingo):
    import pinocchio as pin

    robot = spring_flamingo
    for posture in range(len(START_POSTURES_M)):
        start = posture_start(robot, posture, 0.4, 0.82)
        data = robot.model.createData()
        pin.forwardKinematics(robot.model, data, start.q)
        pin.updateFramePlacements(robot.model, data)
        for c in robot.contact_points:
            z = (data.oMi[c.joint_id].act(c.local_position_m))[2]
            assert abs(z) < 1e-9, (posture, c.name, z)
        obs = start.observation()
        behind = min(start.left_ahead_of_hip_m, start.right_ahead_of_hip_m)
        assert obs.step_length_m == pytest.approx(obs.landed_ankle_ahead_of_hip_m - behind)


def _table_policy():
    q = make_approximator("table", [-1, -1, -1], [1, 1, 1], 3, n_cells=2)
    learner = QLearner(q)
    actions = make_action_set("end-position", (0.0, 0.2, 0.1), (0.3, 0.3, 0.1), 0.1, 0.3)
    return learner, actions, LearnedPlacement(learner, actions, np.random.default_rng(0))


def test_learned_placement_learns_minus_one_on_failure():
    learner, actions, policy = _table_policy()
    policy.reset()
    policy.start_trial(Observation(0.4, 0.0, 0.0))
    swing = policy.choose(TouchdownState(0.0, 0.5, 0.8, 0.0, 0.0, 0.5, 0.5))
    assert swing.end_ahead_of_hip_m in actions.end_positions_m
    landed = TouchdownState(0.4, -0.5, 0.8, 0.1, 0.3, 0.5, 0.5)
    policy.choose(landed)  # the first step landed: reward 0 for the start's action
    assert policy.fail("fall") == -1.0
    assert learner.values([-0.5, 0.1, 0.3]).min() == pytest.approx(-learner.config.alpha)
    assert learner.values([0.4, 0.0, 0.0]).min() == 0.0


def test_a_start_that_fails_before_any_touchdown_blames_no_action():
    learner, _, policy = _table_policy()
    policy.reset()
    policy.start_trial(Observation(0.2, 0.2, 0.3))
    policy.choose(TouchdownState(0.0, 0.5, 0.8, 0.0, 0.0, 0.5, 0.5))  # the start's decision
    assert policy.fail("speed") == -1.0
    assert not learner.approximator.weights.any()
    assert learner.n_updates == 0


def test_controller_set_points_scale_with_the_robot(spring_flamingo):
    sf = controller_parameters(TWRLConfig(), spring_flamingo)
    assert sf.hip_height_m == 0.82
    heavy = make_robot(
        "spring-flamingo",
        ["thigh_mass_kg=1.3794", "shin_mass_kg=0.918", "foot_mass_kg=1.0398"]
        + ["thigh_length_m=0.483", "shin_length_m=0.483"],
    )
    p = scaled_turkey_parameters(heavy, sf)
    assert p.hip_height_m == pytest.approx(0.82 * (0.966 + 0.04) / 0.88)
    assert p.height.feedforward_n == pytest.approx(heavy.total_mass_kg * GRAVITY_MPS2)
    assert p.swing.hip_kp_nm_per_rad > sf.swing.hip_kp_nm_per_rad
    assert controller_parameters(TWRLConfig(ankle_control=False), heavy).ankle_gain_nms_per_m == 0


@pytest.mark.parametrize(
    "field, value",
    [
        ("approximator", "svm"),
        ("learn", "stride"),
        ("alpha", 0.0),
        ("alpha", 1.5),
        ("gamma", 1.1),
        ("epsilon", -0.1),
        ("max_trials", 0),
        ("max_trials", 2.5),
        ("success_trials", 0),
        ("success_trials", True),
        ("success_trials", 201),
        ("success_walk_s", -1.0),
        ("end_range_m", (0.3, 0.1, 0.02)),
        ("end_range_m", (0.0, 0.3)),
        ("swing_time_range_s", (0.0, 0.4, 0.05)),
        ("state_upper", (1.3, -0.2, 0.7)),
        ("table_cells", (7, 0, 5)),
        ("cmac_tile_width", (0.4, 0.0, 0.3)),
        ("grbf_centres", (8, 6, 1.5)),
        ("ankle_control", "yes"),
        ("random_speed_range_mps", (0.6, 0.2)),
        ("ankle_gain_nms_per_m", -1.0),
        ("start_speed_mps", math.nan),
        ("speed_window_mps", (0.1, 1.3)),
        ("speed_window_mps", (-0.1, 2.5)),
        ("speed_window_mps", (-0.1,)),
    ],
)
def test_bad_config_values_name_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        TWRLConfig(**{field: value})


def test_config_round_trips_through_a_dict():
    config = TWRLConfig(approximator="grbf", robot_params=("thigh_mass_kg=1.0",))
    assert TWRLConfig.from_dict(config.to_dict()) == config
    with pytest.raises(ValueError, match="colour"):
        TWRLConfig.from_dict({**config.to_dict(), "colour": "red"})


def test_the_simulators_body_contact_flag_is_a_failure(check):
    assert check.body_contact(np.array([0.0])) is None
    assert check.body_contact(np.array([1.0])).kind == "body_contact"


def test_the_mean_speed_is_the_distance_over_the_window():
    mean = MeanSpeed(0.1, 1e-3)
    mean.reset(2.0, 0.4)
    x = 2.0
    for _ in range(250):
        x += 0.7e-3  # 0.7 m/s from the first tick on
        speed = mean.update(x)
    assert speed == pytest.approx(0.7, rel=1e-9)
    mean.reset(0.0, 0.4)
    # Half a window in: half of it at the start speed, half at 0.7 m/s.
    assert [mean.update(0.7e-3 * (k + 1)) for k in range(50)][-1] == pytest.approx(0.55)


def test_a_one_millisecond_foot_strike_spike_is_no_speed_failure(check):
    """At a foot strike the hip's velocity jumps by -0.34 m/s for 1 ms: no failure."""
    mean = MeanSpeed(0.1, 1e-3)
    mean.reset(0.0, 0.2)
    x, speeds = 0.0, []
    for tick in range(300):
        v = 0.2 - (0.34 if tick == 150 else 0.0)  # the spike takes v to -0.14 m/s
        x += v * 1e-3
        speeds.append(mean.update(x))
        assert check.speed(speeds[-1]) is None
    assert min(speeds) == pytest.approx(0.2 - 0.34 * 1e-3 / 0.1)
    for _ in range(80):  # rolling back at -0.2 m/s: the mean passes -0.1 m/s after 75 ms
        x -= 0.2e-3
        speeds.append(mean.update(x))
    assert check.speed(speeds[-6]) is None and check.speed(speeds[-1]).kind == "speed"


def _learner_preferring(task: WalkingTask, end_m: float) -> QLearner:
    """A learner of ``task`` whose greedy action everywhere is the end position ``end_m``."""
    learner = new_learner(task.config)
    best = task.actions.end_positions_m.index(end_m)
    state = np.array(task.config.state_lower) + 0.5 * (
        np.array(task.config.state_upper) - np.array(task.config.state_lower)
    )
    for a in range(task.actions.n_actions):
        if a != best:
            learner.approximator.update(state, a, -1.0, 1.0)
    return learner


def test_a_foot_strike_does_not_end_a_walk_as_a_speed_failure():
    """Posture 1 at 0.2 m/s, the swing aimed 0.35 m ahead: the foot strike at 0.29 s jumps the
    hip's velocity to -0.18 m/s for a millisecond; the walk goes on to its touchdown."""
    config = TWRLConfig(random_start=True, random_speed_range_mps=(0.2, 0.2), max_trials=1)
    task = WalkingTask(config)
    seed = next(s for s in range(100) if task.start(np.random.default_rng(s)).posture == 1)
    progress = Progress(_learner_preferring(task, 0.35), np.random.default_rng(seed))
    record = task.run_trial(progress)
    assert record.posture == 1
    assert record.steps >= 1 and record.walk_s > 0.3, record


def test_the_six_start_postures_are_six_distinct_trials(spring_flamingo):
    task = WalkingTask(TWRLConfig(random_start=True))
    observations = {
        tuple(posture_start(spring_flamingo, p, 0.4, 0.82).observation().vector())
        for p in range(len(START_POSTURES_M))
    }
    assert len(observations) == len(START_POSTURES_M) == 6
    ends = []
    for posture in range(len(START_POSTURES_M)):
        start = posture_start(spring_flamingo, posture, 0.4, task.params.hip_height_m)
        controller = TurkeyWalking(spring_flamingo, task.params, FixedPlacement(0.11, 0.35))
        sensors = task.sim.reset(start.q, start.v)
        controller.reset(0.0, first_swing=start.first_swing)
        for tick in range(300):
            tau = controller.control(tick * 1e-3, sensors.q, sensors.v, sensors.point_force_n)
            sensors = task.sim.step(tau)
        ends.append(sensors.q[:3].copy())
    gaps = [np.abs(a - b).max() for i, a in enumerate(ends) for b in ends[i + 1 :]]
    assert min(gaps) > 1e-3  # no two postures walk alike (mirror images would: gap 0)


def test_the_walking_learner_never_values_a_state_above_0():
    """Rewards are 0 or -1, so no return exceeds 0. With the CMAC's wide tiles, a failure at
    0.2 m/s and then a step at 0.6 m/s toward the target 0 used to lift Q at 1.25 m/s to
    +0.008 (it shares the tiles of 0.6 m/s that 0.2 m/s does not); learning runs reached +0.15."""
    learner = new_learner(TWRLConfig())
    assert learner.config.max_value == 0.0
    learner.update([0.2, 0.1, 0.2], 0, -1.0, None, True)
    learner.update([0.6, 0.1, 0.2], 0, 0.0, [0.6, 0.1, 0.3], False)
    speeds = np.linspace(-0.1, 1.3, 29)
    q = np.array([learner.values([v, 0.1, 0.2])[0] for v in speeds])
    assert q.max() <= 0.0 and q.min() < -0.3
