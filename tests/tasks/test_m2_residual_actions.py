"""M2's actions as corrections of the rules (``action_base = "raibert"``,
``lateral_action_base = "m2-reference"``): each sagittal action added to the 3D ``raibert``
preset's end, each frontal one added outward to the reference lateral rule's, both followed
through the swing. A zero correction is the ``m2-reference`` preset itself, by formula at a
touchdown and bit for bit in a walk; nonzero corrections in the compiled tick are the Python
tick's; the config refuses what it cannot mean; learning with it is deterministic."""

import math
from dataclasses import replace

import numpy as np
import pytest

from biped.control.placement import FixedPlacement, SwingParameters, TouchdownState
from biped.control.presets import placement_policy_3d
from biped.experiments.run import run_learning
from biped.tasks.planes import FollowingPlanePlacement, lateral_rule, sagittal_rule
from biped.tasks.twrl import WalkingTask, new_learners
from biped.tasks.twrl_config import TASK_DEFAULTS_3D, TWRLConfig

#: M2's task with both planes' actions corrections, 3 s walks on random slopes, the tick knowing
#: the next step.
M2_CORRECTED = TWRLConfig(
    robot="m2",
    **{
        **TASK_DEFAULTS_3D,
        "terrain": "random-slopes:0.1",
        "controller_terrain_knowledge": "next-step",
        "action_base": "raibert",
        "lateral_action_base": "m2-reference",
        "success_walk_s": 3.0,
        "max_trials": 2,
    },
)


class _Held:
    """An agent that hands out the same swing at every touchdown (here: a correction)."""

    def __init__(self, x_m: float, y_m: float) -> None:
        self.x_m, self.y_m = x_m, y_m

    def choose(self, state: TouchdownState) -> SwingParameters:
        return SwingParameters(self.x_m, 0.35, self.y_m)


def _states() -> list[TouchdownState]:
    """Touchdowns by hand, alternating the swing side, with sway and speeds of both signs."""
    rows = (
        (0.4, 0.35, 0.0, 0.10, -0.09, 0.092),
        (0.9, 0.8, 0.25, -0.12, 0.11, -0.092),
        (0.1, 0.3, -0.3, 0.02, -0.20, 0.092),
        (1.4, 1.2, 0.5, -0.30, 0.05, -0.092),
        (0.5, 0.5, -0.05, 0.0, -0.10, 0.092),
    )
    return [
        TouchdownState(0.4 * i, v, 0.76, 0.05, 0.0 if i == 0 else 0.3, 0.4, 0.5,
                       step_mean_speed_mps=m, hip_lateral_speed_mps=vy,
                       com_left_of_hip_m=c, landed_ankle_left_of_hip_m=a,
                       swing_hip_left_of_hip_m=h)
        for i, (v, m, vy, c, a, h) in enumerate(rows)
    ]  # fmt: skip


def _by_hand(state: TouchdownState, total_mps: float, c_x: float, c_y: float) -> tuple:
    """The preset's two rules by their formulas, plus the corrections: x = clip(clip(v T/2 +
    k (v - v_d) + k_i S, -0.1, 0.4) + c_x, -0.1, 0.4) (T = 0.4 s, k = 0.15 s, k_i = 0.05 m
    per m/s); the reference's leg angle side (-0.047 + 1.0 d) + 0.359 v_y, d the body's
    distance from the stance foot's inner heel (0.0445 m inward of its ankle), the foot
    y_hip + z sin(angle), kept 0.03..0.35 m outward, then c_y outward and kept again."""
    v, vd = state.hip_speed_mps, state.desired_speed_mps
    x = min(max(v * 0.4 / 2.0 + 0.15 * (v - vd) + 0.05 * total_mps, -0.1), 0.4)
    x = min(max(x + c_x, -0.1), 0.4)
    side = 1.0 if state.swing_hip_left_of_hip_m >= 0.0 else -1.0
    d = -side * state.landed_ankle_left_of_hip_m - 0.0445
    angle = side * (-0.047 + 1.0 * d) + 0.359 * state.hip_lateral_speed_mps
    y = state.swing_hip_left_of_hip_m + state.hip_height_m * math.sin(angle)
    out = min(max(side * y, 0.03), 0.35)
    return x, side * min(max(out + c_y, 0.03), 0.35)


@pytest.mark.parametrize("c_x, c_y", [(0.0, 0.0), (0.06, -0.04), (-0.08, 0.06)])
def test_touchdowns_are_the_rules_plus_the_corrections_by_hand(c_x, c_y):
    """At each touchdown both feet go where the rules' formulas put them, moved by the
    correction (the lateral one outward, whichever leg swings); zero: the rules themselves."""
    states = _states()
    placement = FollowingPlanePlacement(
        FixedPlacement(c_x, 0.35), frontal=_Held(0.0, 0.0), sagittal_base=sagittal_rule(),
        lateral_base=lateral_rule(),
    )  # fmt: skip
    # The frontal agent's outward correction in the world's frame, side * c_y.
    total = 0.0
    for i, s in enumerate(states):
        side = 1.0 if s.swing_hip_left_of_hip_m >= 0.0 else -1.0
        placement.frontal.y_m = side * c_y
        if i > 0:
            total += s.step_mean_speed_mps - s.desired_speed_mps
        swing = placement.choose(s)
        x, y = _by_hand(s, total, c_x, c_y)
        assert swing.end_ahead_of_hip_m == pytest.approx(x, abs=1e-12)
        assert swing.end_left_of_hip_m == pytest.approx(y, abs=1e-12)
        assert swing.swing_time_s == 0.35
        # Followed through the swing: the same formulas for a later state, the corrections held.
        later = replace(s, hip_speed_mps=s.hip_speed_mps + 0.1, hip_lateral_speed_mps=0.05)
        followed = placement.update(later)
        x, y = _by_hand(later, total, c_x, c_y)
        assert followed.end_ahead_of_hip_m == pytest.approx(x, abs=1e-12)
        assert followed.end_left_of_hip_m == pytest.approx(y, abs=1e-12)


def test_zero_corrections_walk_the_reference_preset_bit_for_bit():
    """Fresh frozen agents choose the middle action, the zero correction: through the config,
    the task's plane policy and the compiled tick, the walk is the ``m2-reference`` preset's to
    the bit; a nonzero correction walks otherwise."""
    task = WalkingTask(M2_CORRECTED)
    learners = new_learners(M2_CORRECTED)
    walks = []
    for policy in (task.plane_policy(learners), placement_policy_3d("m2-reference")):
        episode = task.run_episode(policy, np.random.default_rng(4))
        walks.append((episode.walk_s, episode.steps, task.sim.sensors.q.copy()))
    assert walks[0][0] == walks[1][0] == 3.0
    assert walks[0][1] == walks[1][1] > 5
    assert np.array_equal(walks[0][2], walks[1][2])
    moved = FollowingPlanePlacement(
        FixedPlacement(0.04, 0.35), frontal=_Held(0.0, 0.0), sagittal_base=sagittal_rule(),
        lateral_base=lateral_rule(),
    )  # fmt: skip
    task.run_episode(moved, np.random.default_rng(4))
    assert not np.array_equal(task.sim.sensors.q, walks[1][2])


def test_learning_with_corrections_is_deterministic():
    """One seed, twice: the same trials and the same weights, bit for bit."""
    runs = [run_learning(M2_CORRECTED, seed=7) for _ in range(2)]
    kept = [{k: v for k, v in run.items() if "wall" not in k} for run in runs]
    assert kept[0] == kept[1]
    assert len(runs[0]["walk_s_per_trial"]) == 2


@pytest.mark.parametrize(
    "changes, field",
    [
        ({"lateral_action_base": "capture"}, "lateral_action_base"),
        ({"lateral_action_base": "m2-reference", "learn_planes": "sagittal"},
         "lateral_action_base"),
        ({"action_base": "raibert", "learn_planes": "frontal"}, "action_base"),
        ({"action_base": "raibert", "learn_planes": "joint"}, "action_base"),
        ({"lateral_correction_range_m": (0.06, -0.06, 0.02)}, "lateral_correction_range_m"),
    ],
)  # fmt: skip
def test_bad_bases_are_refused_by_name(changes, field):
    with pytest.raises(ValueError, match=field):
        TWRLConfig(robot="m2", **{**TASK_DEFAULTS_3D, **changes})


def test_planar_robot_refuses_a_lateral_base_and_defaults_record_nothing_new():
    with pytest.raises(ValueError, match="lateral_action_base"):
        TWRLConfig(lateral_action_base="m2-reference")
    record = TWRLConfig(robot="m2", **TASK_DEFAULTS_3D).to_dict()
    assert "lateral_action_base" not in record and "action_base" not in record
    assert TWRLConfig.from_dict(M2_CORRECTED.to_dict()) == M2_CORRECTED


def test_the_compiled_tick_adds_the_corrections_as_the_python_tick_does():
    """Nonzero corrections in both planes: the kernel (``fast``) equals the readable Python tick,
    which asks :meth:`FollowingPlanePlacement.update` at every tick, on every tick of a walk."""
    from biped.control.turkey3d import Turkey3DParameters, TurkeyWalking3D
    from biped.robots import make_robot
    from tests.control.test_turkey3d_kernel import _record, _replay_both

    m2 = make_robot("m2")

    def controller() -> TurkeyWalking3D:
        placement = FollowingPlanePlacement(
            FixedPlacement(0.03, 0.35), frontal=_Corrected(0.02), sagittal_base=sagittal_rule(),
            lateral_base=lateral_rule(),
        )  # fmt: skip
        return TurkeyWalking3D(m2, replace(Turkey3DParameters(), desired_speed_mps=0.5), placement)

    slow = controller()
    slow.fast = False
    readings = _record(m2, slow, 2.0)
    fast = controller()
    assert fast.fast and fast.ticks_in_one_call  # the kernel follows the rules itself
    assert _replay_both(slow, fast, readings) > 1500
    assert fast.steps >= 3


class _Corrected:
    """A frontal agent that asks for ``outward_m`` outward of the rule at every touchdown."""

    def __init__(self, outward_m: float) -> None:
        self.outward_m = outward_m

    def choose(self, state: TouchdownState) -> SwingParameters:
        side = 1.0 if state.swing_hip_left_of_hip_m >= 0.0 else -1.0
        return SwingParameters(0.0, 0.35, side * self.outward_m)
