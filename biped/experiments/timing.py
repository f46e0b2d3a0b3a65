"""The cost of one Q-learning update with each approximator, as the learning runs configure it."""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from biped.learning import QLearner
from biped.tasks.twrl import new_learner
from biped.tasks.twrl_config import TWRLConfig


def q_update_us(
    config: TWRLConfig,
    n_updates: int = 20000,
    seed: int = 0,
    make_learner: Callable[[TWRLConfig], QLearner] = new_learner,
) -> float:
    """Microseconds per :meth:`~biped.learning.QLearner.update` (best of three batches).

    Process CPU time, not wall time: other jobs on a shared machine do not inflate it.

    ``make_learner`` builds the learner from the config (a variant's, to compare). The states
    are uniform in the config's state box, the actions uniform, the rewards 0 (not
    terminal, so every update also reads the next state's best value), as in a walk.
    """
    learner = make_learner(config)
    rng = np.random.default_rng(seed)
    lower, upper = np.array(config.state_lower), np.array(config.state_upper)
    states = lower + (upper - lower) * rng.random((n_updates + 1, len(lower)))
    actions = rng.integers(learner.n_actions, size=n_updates).tolist()
    update = learner.update
    best = float("inf")
    for _ in range(3):
        start = time.process_time()
        for i in range(n_updates):
            update(states[i], actions[i], 0.0, states[i + 1], False)
        best = min(best, time.process_time() - start)
    return 1e6 * best / n_updates


def q_update_us_by_approximator(
    config: TWRLConfig | None = None, n_updates: int = 20000
) -> dict[str, float]:
    """:func:`q_update_us` for "table", "cmac" and "grbf", measured one after the other."""
    config = config if config is not None else TWRLConfig()
    return {
        kind: round(q_update_us(config.replace(approximator=kind), n_updates), 3)
        for kind in ("table", "cmac", "grbf")
    }
