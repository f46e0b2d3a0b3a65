"""``initial_value``: Q before learning. 0 (the default) is the seed's optimism; with the speed
reward, whose every step costs, a pessimistic start (-1) learns to walk where 0 does not."""

import numpy as np
import pytest

from biped.tasks.twrl import WalkingTask, learn, new_learner, new_progress
from biped.tasks.twrl_config import TWRLConfig

#: Speed commands 0.3..0.9 m/s, changed every 5 to 10 s, the speed reward, 20 s walks.
COMMANDS = TWRLConfig(
    speed_command_mps=(0.3, 0.9),
    reward="speed",
    success_walk_s=20.0,
    speed_command_interval_s=(5.0, 10.0),
    max_trials=30,
)


@pytest.mark.parametrize("approximator", ["table", "cmac", "grbf"])
def test_every_value_starts_at_the_initial_value(approximator):
    config = TWRLConfig(approximator=approximator, initial_value=-0.75)
    learner = new_learner(config)
    rng = np.random.default_rng(3)
    for _ in range(20):
        state = rng.uniform(config.state_lower, config.state_upper)
        assert np.allclose(learner.values(state), -0.75, rtol=0.0, atol=1e-12)
    assert learner.config.initial_value == -0.75 and learner.config.max_value == 0.0
    assert np.all(new_learner(TWRLConfig(approximator=approximator)).approximator.weights == 0.0)


@pytest.mark.parametrize("value", [0.1, -10.5, float("nan"), True])
def test_an_initial_value_out_of_range_is_refused_by_name(value):
    with pytest.raises(ValueError, match=r"initial_value.*\[-10, 0\]"):
        TWRLConfig(initial_value=value)


def test_with_the_speed_reward_a_pessimistic_start_learns_where_the_optimistic_does_not():
    """Seed 0 (measured): Q0 = -1 walks 20 s at its 5th trial; Q0 = 0 keeps trying the actions
    whose value still looks best, untried ones, and walks at most 11.1 s in 30 trials."""
    runs = {}
    for q0 in (0.0, -1.0):
        config = COMMANDS.replace(initial_value=q0)
        runs[q0] = (config, learn(WalkingTask(config), new_progress(config, 0)))
    config, pessimistic = runs[-1.0]
    assert pessimistic.learned(config) and pessimistic.trials <= 10
    config, optimistic = runs[0.0]
    assert not optimistic.learned(config) and optimistic.trials == 30
    assert max(r.walk_s for r in optimistic.records) < 15.0
    # One seed, one run: the same again, bit for bit.
    config = COMMANDS.replace(initial_value=-1.0)
    again = learn(WalkingTask(config), new_progress(config, 0))
    assert [r.walk_s for r in again.records] == [r.walk_s for r in pessimistic.records]
    weights = again.learner.approximator.weights
    assert np.array_equal(weights, pessimistic.learner.approximator.weights)
