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
