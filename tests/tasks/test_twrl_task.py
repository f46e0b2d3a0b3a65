"""The walking task as a learning problem: state, reward, failures, actions, starts, config."""

import math

import numpy as np
import pytest

from biped.control.placement import TouchdownState
from biped.dynamics.terrain import flat
from biped.learning import QLearner, make_approximator
from biped.robots import make_robot
from biped.robots.build import GRAVITY_MPS2
from biped.tasks.actions import LEARN_MODES, make_action_set
from biped.tasks.failure import FailureCheck
from biped.tasks.learned import LearnedPlacement
from biped.tasks.observation import FAILURE_KINDS, STATE_NAMES, Observation, reward
from biped.tasks.scaling import scaled_turkey_parameters
from biped.tasks.starts import START_POSTURES_M, posture_start, random_posture_start
from biped.tasks.twrl import controller_parameters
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
    assert check.speed(start.v) is None
    assert check.stall(1.9, 0.0) is None


def test_failures_are_detected_by_kind(spring_flamingo, check):
    start = posture_start(spring_flamingo, 0, 0.4, 0.82)
    low = start.q.copy()
    low[1] = 0.45
    assert check.posture(low).kind == "fall"
    for vx in (-0.1, 1.3, 2.0, -1.0):
        v = start.v.copy()
        v[0] = vx
        assert check.speed(v).kind == "speed"
    assert check.speed(np.array([1.29, 0, 0])) is None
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


def test_learned_placement_learns_minus_one_on_failure():
    q = make_approximator("table", [-1, -1, -1], [1, 1, 1], 3, n_cells=2)
    learner = QLearner(q)
    actions = make_action_set("end-position", (0.0, 0.2, 0.1), (0.3, 0.3, 0.1), 0.1, 0.3)
    policy = LearnedPlacement(learner, actions, np.random.default_rng(0))
    policy.reset()
    policy.start_trial(Observation(0.4, 0.0, 0.0))
    swing = policy.choose(TouchdownState(0.0, 0.5, 0.8, 0.0, 0.0, 0.5, 0.5))
    assert swing.end_ahead_of_hip_m in actions.end_positions_m
    assert policy.fail("fall") == -1.0
    assert learner.values([0.4, 0.0, 0.0]).min() == pytest.approx(-learner.config.alpha)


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
