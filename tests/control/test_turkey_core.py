"""One Turkey Walking for both robots: the shared laws, the shared skeleton, the per-robot part."""

from __future__ import annotations

import numpy as np
import pytest

from biped.control import turkey_laws
from biped.control.ankle import AnkleControl, sole_interval_nm
from biped.control.turkey import TurkeyWalking
from biped.control.turkey3d import TurkeyWalking3D
from biped.control.turkey_core import TurkeyRobot, TurkeyWalkingCore
from biped.robots import make_robot

#: Each law's arguments, drawn from a seeded generator: floats, bools (b), leg states (i).
_ARGUMENT_KINDS = {
    "ankle_speed_torque_nm": "fffff",
    "clip_symmetric": "ff",
    "clip_to": "fff",
    "joint_damping_nm": "ff",
    "joint_pd_nm": "ffffff",
    "leading_leg": "ff",
    "leg_supports": "iff",
    "spring_damper_parts": "fffffff",
    "stance_load_n": "ff",
    "support_height_m": "bbff",
    "support_weight_left": "ff",
}


def _arguments(rng: np.random.Generator, kinds: str) -> list:
    draw = {
        "b": lambda: bool(rng.integers(2)),
        "i": lambda: int(rng.integers(4)),
        "f": lambda: float(rng.normal(0.0, 50.0)),
    }
    args = [draw[k]() for k in kinds]
    if kinds == "bbff" and not (args[0] or args[1]):
        args[0] = True  # at least one leg supports
    return args


def test_the_python_namespace_holds_every_law():
    assert set(vars(turkey_laws.python)) == set(_ARGUMENT_KINDS)


@pytest.mark.parametrize("name", sorted(_ARGUMENT_KINDS))
def test_each_compiled_law_is_its_python_source_bit_for_bit(name):
    """The kernels run the compiled law, the Python ticks its source: the two must agree to
    the last bit, or the kernel-equals-Python tests of both robots could not hold."""
    rng = np.random.default_rng(9)
    compiled = getattr(turkey_laws, name)
    python = getattr(turkey_laws.python, name)
    for _ in range(200):
        args = _arguments(rng, _ARGUMENT_KINDS[name])
        assert compiled(*args) == python(*args), args


def test_the_swing_ends_with_the_sole_just_below_the_ground_it_stands_on():
    """The ankle, ``z_d`` below the hip when the hip stands at its set point above the sole,
    stands ``ankle_above_sole_m`` above the ground: the swing ends ``end_below_sole_m`` lower;
    compiled and source agree."""
    from biped.control.swing import swing_end_height_m

    z_end = swing_end_height_m(0.82, 0.04, 0.01)
    assert z_end == pytest.approx(-(0.82 - 0.04) - 0.01)
    sole_height_m = 0.82 + z_end - 0.04  # hip at its set point, ankle z_end from it
    assert sole_height_m == pytest.approx(-0.01)
    rng = np.random.default_rng(5)
    for _ in range(100):
        args = [float(x) for x in rng.uniform(0.0, 1.0, 3)]
        assert swing_end_height_m(*args) == swing_end_height_m.py_func(*args)


def test_the_ankle_speed_torque_keeps_the_centre_of_pressure_on_the_planar_sole():
    """tau = B_a (v - v_d) within the planar interval puts the centre of pressure, from the
    foot's moment balance ``tau + W_f x_f = d F_n + h F_x``, on the sole inside the margin."""
    toe, heel, margin, depth, weight_moment = 0.17, 0.06, 0.02, 0.03, 0.05
    rng = np.random.default_rng(3)
    for _ in range(500):
        fn = float(rng.uniform(1.0, 300.0))
        fx = float(rng.uniform(-0.2, 0.2)) * fn
        v = float(rng.uniform(-2.0, 2.0))
        low, high = sole_interval_nm(fn, fx, toe, heel, margin, depth, weight_moment)
        tau = turkey_laws.ankle_speed_torque_nm(400.0, v, 0.5, low, high)
        cop = (tau + weight_moment - depth * fx) / fn
        if low < 0.0 < high:  # the window was not pinned to zero by the shift
            assert -(heel - margin) - 1e-12 <= cop <= toe - margin + 1e-12


def test_entering_a_state_restarts_its_clocks_and_reports_the_stance():
    """Leaving SUPPORT starts the swing clock and returns how long the leg stood; landing
    starts the support clock; the compiled and the Python twin agree (lists and arrays)."""
    from biped.control.gait import LegState, enter_leg_state

    for clocks in (np.zeros((3, 2)), [[0.0, 0.0], [0.0, 0.0], [0.0, 0.0]]):
        run = enter_leg_state if isinstance(clocks, np.ndarray) else enter_leg_state.py_func
        entered, left_support, support_since = clocks
        assert run(1, LegState.SUPPORT, 0.4, entered, left_support, support_since) == -1.0
        assert support_since[1] == 0.4 and entered[1] == 0.4
        stood = run(1, LegState.TOE_OFF, 1.0, entered, left_support, support_since)
        assert stood == pytest.approx(0.6) and left_support[1] == 1.0 and entered[1] == 1.0
        assert run(1, LegState.SWING, 1.1, entered, left_support, support_since) == -1.0
        assert (left_support[1], support_since[1], entered[0]) == (1.0, 0.4, 0.0)


def test_ankle_control_is_the_shared_law_with_the_planar_bound():
    a = AnkleControl(40.0, 0.17, 0.06, 0.02, 0.03, 0.05)
    low, high = sole_interval_nm(120.0, 8.0, 0.17, 0.06, 0.02, 0.03, 0.05)
    assert a.limits_nm(120.0, 8.0) == (low, high)
    assert a.torque_nm(0.9, 0.5, 120.0, 8.0) == turkey_laws.ankle_speed_torque_nm(
        40.0, 0.9, 0.5, low, high
    )


@pytest.mark.parametrize(
    ("robot_name", "cls"), [("spring-flamingo", TurkeyWalking), ("m2", TurkeyWalking3D)]
)
def test_both_robots_are_one_skeleton_with_their_own_leg(robot_name, cls):
    """Both controllers step the gait and ask the policy through the one core; each supplies
    the per-robot protocol (stance transform, swing IK, sole bound, gait signals, touchdown)."""
    controller = cls(make_robot(robot_name))
    assert isinstance(controller, TurkeyWalkingCore)
    assert isinstance(controller, TurkeyRobot)
    for shared in (
        "_step_states",
        "decide",
        "_supports",
        "_support_load_n",  # the lighter support load on known stairs, for both robots
        "_reset_gait",
        "_step_means",
    ):
        assert getattr(cls, shared) is getattr(TurkeyWalkingCore, shared)
    for own in ("gait_signals", "touchdown", "stance_leg_torques", "swing_joint_targets"):
        assert getattr(cls, own) is not getattr(TurkeyRobot, own)
