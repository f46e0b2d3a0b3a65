"""The push-level table: each row is the evaluation of its policy under its level and window."""

from biped.experiments.push_levels import push_level_rows
from biped.tasks.evaluate import evaluate
from biped.tasks.twrl_config import TWRLConfig


def test_each_row_is_the_evaluation_under_its_level_and_window():
    base = TWRLConfig(success_walk_s=3.0)
    rows = push_level_rows([1.0], ["raibert"], (-0.1, 0.42), episodes=2, batch=2, base=base)
    assert [(r["pushes_max_ns"], r["policy"], r["speed_window_mps"]) for r in rows] == [
        (1.0, "raibert", [-0.1, 0.42])
    ]
    alone = evaluate(
        base.replace(pushes_max_ns=1.0, speed_window_mps=(-0.1, 0.42)), "raibert", episodes=2,
        batch=2,
    )  # fmt: skip
    assert rows[0]["walk_s_per_episode"] == alone["walk_s_per_episode"]
    assert rows[0]["failures"]["speed"] == 2  # the fixed start's walk crosses 0.42 m/s


def test_the_desired_speed_is_the_rows_set_point():
    base = TWRLConfig(success_walk_s=3.0)
    rows = push_level_rows([1.0], ["raibert"], None, episodes=2, batch=2, base=base,
                           desired_speed_mps=0.8)  # fmt: skip
    assert rows[0]["desired_speed_mps"] == 0.8
    alone = evaluate(
        base.replace(pushes_max_ns=1.0, desired_speed_mps=0.8), "raibert", episodes=2, batch=2
    )
    assert rows[0]["walk_s_per_episode"] == alone["walk_s_per_episode"]


def _one_push(end_m: float, impulse_ns: float, window: tuple[float, float], push_s: float):
    """A 6 s walk from the fixed start holding ``end_m`` with one push at ``push_s``."""
    import numpy as np

    from biped.control.placement import FixedPlacement
    from biped.tasks.conditions import Push, TrialConditions
    from biped.tasks.twrl import WalkingTask

    task = WalkingTask(TWRLConfig(success_walk_s=6.0, speed_window_mps=window))
    conditions = TrialConditions(task.start(None), task.sim.terrain, (Push(push_s, impulse_ns),))
    policy = FixedPlacement(end_m, 0.35)
    return task.run_episode(policy, np.random.default_rng(0), conditions=conditions)


def test_a_10_ns_push_leaves_the_seeds_speed_window_by_itself():
    # 10 N s on 14.2 kg is 0.70 m/s: a walk at 0.72 m/s (0.15 m held) pushed forward leaves
    # -0.1..1.3 m/s within the push's own 0.1 s and the next 0.1 s of the mean, and walks on
    # through it when only -1..2 m/s is a failure.
    seed_window = _one_push(0.15, 10.0, (-0.1, 1.3), push_s=4.2)
    assert seed_window.failure is not None and seed_window.failure.kind == "speed"
    assert 4.2 < seed_window.walk_s < 4.45
    wide = _one_push(0.15, 10.0, (-1.0, 2.0), push_s=4.2)
    assert wide.failure is None and wide.walk_s == 6.0


def test_after_a_10_ns_backward_push_only_a_short_step_vaults_its_stance_foot():
    # The inverted pendulum vaults its foot, d ahead of the hip, only if v > d sqrt(g / z):
    # 0.19 m held lands 0.23 m ahead at 0.67 m/s, pushed to about 0 it rolls back and falls;
    # 0.03 m held lands 0.06 m ahead at 1.03 m/s, pushed to about 0.3 m/s it walks on.
    long_step = _one_push(0.19, -10.0, (-2.0, 2.0), push_s=4.0)
    assert long_step.failure is not None and long_step.failure.kind == "fall"
    short_step = _one_push(0.03, -10.0, (-2.0, 2.0), push_s=4.0)
    assert short_step.failure is None and short_step.walk_s == 6.0
