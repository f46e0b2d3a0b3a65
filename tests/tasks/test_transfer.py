"""Sim-to-sim transfer: an agent learned on one engine walks, frozen, on the other.

Slow (minutes on MuJoCo): learning from the fixed start on MuJoCo succeeds (seed 0: 3 trials),
and the frozen agent walks 100 s from the fixed start on both engines; the agent learned on ours
(3 trials) walks 100 s on MuJoCo. The figures, with random starts and random slopes, are in
``docs/simulation.md`` (Sim-to-sim transfer).
"""

import pytest

from biped.tasks.evaluate import evaluate
from biped.tasks.twrl import WalkingTask, learn, new_progress
from biped.tasks.twrl_config import TWRLConfig

pytest.importorskip("mujoco")


@pytest.mark.slow
@pytest.mark.parametrize("learned_on, trials", [("ours", 3), ("mujoco", 3)])
def test_a_fixed_start_agent_walks_100_s_on_both_engines(learned_on, trials):
    config = TWRLConfig(engine=learned_on)
    progress = learn(WalkingTask(config), new_progress(config, 0))
    assert progress.succeeded and progress.trials == trials
    learner = progress.learner
    for engine in ("ours", "mujoco"):
        result = evaluate(config.replace(engine=engine), learner, episodes=1, seed=0)
        assert result["success_rate"] == 1.0, (engine, result["walk_s_per_episode"])
