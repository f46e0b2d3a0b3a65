"""Q-learning: the update rule, action selection, the configuration, and learning a known MDP."""

from __future__ import annotations

import bisect
import dataclasses

import numpy as np
import pytest

from biped.learning import QLearner, QLearningConfig, TableApproximator, make_approximator

# A "balance" chain, like walking in miniature: positions 0..6, where 0 and 6 are falls
# (reward -1, terminal) and every other step is worth 0. An action pushes by -1, 0 or +1 and a
# random drift of -2..+2 (biased to the right) adds to it, so the optimal policy leans against
# the drift and differs between states.
N_POSITIONS = 7
FALLS = (0, N_POSITIONS - 1)
PUSH = np.array([-1, 0, 1])
DRIFT = np.array([-2, -1, 0, 1, 2])
DRIFT_PROBABILITY = np.array([0.05, 0.15, 0.4, 0.25, 0.15])
GAMMA = 0.9
ALIVE = np.arange(1, N_POSITIONS - 1)
_DRIFT_CDF = list(np.cumsum(DRIFT_PROBABILITY)[:-1])


def next_position(position: int, action: int, drift: int) -> int:
    return min(max(position + int(PUSH[action]) + drift, 0), N_POSITIONS - 1)


def value_iteration(tolerance: float = 1e-12) -> np.ndarray:
    """Return Q* of the chain, shape (positions, actions), zero at the falls."""
    q = np.zeros((N_POSITIONS, len(PUSH)))
    while True:
        v = q.max(axis=1)
        v[list(FALLS)] = 0.0
        new = np.zeros_like(q)
        for s in ALIVE:
            for a in range(len(PUSH)):
                for drift, p in zip(DRIFT, DRIFT_PROBABILITY, strict=True):
                    s_next = next_position(s, a, drift)
                    reward = -1.0 if s_next in FALLS else 0.0
                    new[s, a] += p * (reward + GAMMA * v[s_next])
        if np.abs(new - q).max() < tolerance:
            return new
        q = new


def chain_table() -> TableApproximator:
    # One cell per living position: the state is the position as a float.
    return TableApproximator([0.5], [N_POSITIONS - 1.5], len(PUSH), n_cells=len(ALIVE))


def run_chain(agent: QLearner, rng: np.random.Generator, n_steps: int) -> list[int]:
    """Act and learn for ``n_steps``, restarting at a random position after each fall."""
    actions = []
    position = int(rng.integers(1, N_POSITIONS - 1))
    for _ in range(n_steps):
        action = agent.act(np.array([position], dtype=float), rng)
        drift = int(DRIFT[bisect.bisect_right(_DRIFT_CDF, rng.random())])
        s_next = next_position(position, action, drift)
        fell = s_next in FALLS
        agent.update([float(position)], action, -1.0 if fell else 0.0, [float(s_next)], fell)
        actions.append(action)
        position = int(rng.integers(1, N_POSITIONS - 1)) if fell else s_next
    return actions


def learned_q(agent: QLearner) -> np.ndarray:
    return np.array([agent.values([float(s)]) for s in ALIVE])


def test_value_iteration_gives_a_policy_that_leans_against_the_drift():
    q_star = value_iteration()[ALIVE]
    np.testing.assert_array_equal(q_star.argmax(axis=1), [2, 2, 1, 0, 0])
    gaps = np.sort(q_star, axis=1)[:, -1] - np.sort(q_star, axis=1)[:, -2]
    assert gaps.min() > 0.02  # every state's best action is clearly best


def test_q_learning_finds_the_optimal_policy_and_values_of_the_chain():
    q_star = value_iteration()[ALIVE]
    rng = np.random.default_rng(1)
    approximator = chain_table()
    run_chain(QLearner(approximator, QLearningConfig(0.1, GAMMA, epsilon=0.2)), rng, 10000)
    # Then a smaller step size to settle the noise of the stochastic targets; with a constant
    # step size the estimates keep a noise of about sqrt(alpha / 2) times the targets' spread,
    # which the tolerances allow for (seeds 0..5 all stay within half of them).
    fine = QLearner(approximator, QLearningConfig(0.005, GAMMA, epsilon=0.2), reset=False)
    run_chain(fine, rng, 50000)
    q = learned_q(fine)
    np.testing.assert_array_equal(q.argmax(axis=1), q_star.argmax(axis=1))
    np.testing.assert_allclose(q.max(axis=1), q_star.max(axis=1), atol=0.05)
    np.testing.assert_allclose(q, q_star, atol=0.1)


def test_optimistic_initial_values_explore_without_epsilon():
    # Rewards are <= 0, so Q = 0 makes every untried action look best: greedy still learns.
    q_star = value_iteration()[ALIVE]
    rng = np.random.default_rng(2)
    agent = QLearner(chain_table(), QLearningConfig(alpha=0.05, gamma=GAMMA, epsilon=0.0))
    actions = run_chain(agent, rng, 20000)
    assert set(actions) == {0, 1, 2}
    np.testing.assert_array_equal(learned_q(agent).argmax(axis=1), q_star.argmax(axis=1))


def test_the_td_target_bootstraps_except_at_a_terminal_transition():
    agent = QLearner(chain_table(), QLearningConfig(alpha=0.5, gamma=0.9, initial_value=-1.0))
    assert agent.target(0.0, [3.0], terminal=False) == pytest.approx(-0.9)
    assert agent.target(-1.0, None, terminal=True) == -1.0
    error = agent.update([2.0], 1, 0.0, [3.0], terminal=False)
    assert error == pytest.approx(-0.9 - -1.0)
    assert agent.values([2.0])[1] == pytest.approx(-1.0 + 0.5 * 0.1)
    assert agent.update([4.0], 2, -1.0, None, terminal=True) == pytest.approx(0.0)
    assert agent.n_updates == 2


def test_greedy_breaks_ties_uniformly_with_the_generator_and_only_among_the_best():
    agent = QLearner(make_approximator("table", [0.0], [1.0], 4, n_cells=1))
    agent.approximator.update([0.5], 2, -1.0, 1.0)  # action 2 is now worse than the others
    rng = np.random.default_rng(3)
    counts = np.bincount([agent.act([0.5], rng) for _ in range(3000)], minlength=4)
    assert counts[2] == 0
    np.testing.assert_allclose(counts[[0, 1, 3]] / 3000, 1 / 3, atol=0.04)


def test_a_clear_greedy_action_draws_nothing_from_the_generator():
    agent = QLearner(make_approximator("table", [0.0], [1.0], 3, n_cells=1))
    agent.approximator.update([0.5], 1, 1.0, 1.0)
    rng = np.random.default_rng(4)
    before = rng.bit_generator.state
    assert agent.act([0.5], rng) == 1
    assert rng.bit_generator.state == before


def test_epsilon_takes_uniform_random_actions():
    agent = QLearner(
        make_approximator("table", [0.0], [1.0], 4, n_cells=1), QLearningConfig(epsilon=0.5)
    )
    agent.approximator.update([0.5], 3, 1.0, 1.0)
    rng = np.random.default_rng(5)
    counts = np.bincount([agent.act([0.5], rng) for _ in range(4000)], minlength=4) / 4000
    np.testing.assert_allclose(counts, [0.125, 0.125, 0.125, 0.625], atol=0.03)
    assert all(agent.act([0.5], rng, epsilon=0.0) == 3 for _ in range(100))
    with pytest.raises(ValueError, match="epsilon"):
        agent.act([0.5], rng, epsilon=1.5)


def test_two_runs_with_one_seed_are_bit_identical_and_another_seed_differs():
    def run(seed: int, kind: str) -> tuple[list[int], np.ndarray]:
        approximator = make_approximator(kind, [0.5], [N_POSITIONS - 1.5], 3)
        agent = QLearner(approximator, QLearningConfig(0.2, GAMMA, epsilon=0.1))
        actions = run_chain(agent, np.random.default_rng(seed), 1500)
        return actions, agent.approximator.weights.copy()

    for kind in ("table", "cmac", "grbf"):
        actions, weights = run(7, kind)
        again_actions, again_weights = run(7, kind)
        assert actions == again_actions
        assert weights.tobytes() == again_weights.tobytes()
        other_actions, other_weights = run(8, kind)
        assert other_actions != actions and not np.array_equal(other_weights, weights)


@pytest.mark.parametrize(
    ("field", "bad"),
    [
        ("alpha", 0.0),
        ("alpha", 1.5),
        ("alpha", np.nan),
        ("alpha", "0.1"),
        ("gamma", -0.1),
        ("gamma", 1.01),
        ("epsilon", -0.01),
        ("epsilon", 2.0),
        ("epsilon", True),
        ("initial_value", np.inf),
        ("initial_value", None),
    ],
)
def test_a_bad_config_value_raises_value_error_naming_the_field(field, bad):
    with pytest.raises(ValueError, match=f"QLearningConfig.{field}"):
        QLearningConfig(**{field: bad})


def test_the_config_is_frozen_and_accepts_its_edges():
    config = QLearningConfig(alpha=1.0, gamma=1.0, epsilon=1.0, initial_value=-5.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        config.alpha = 0.5  # type: ignore[misc]
    assert QLearningConfig(gamma=0.0, epsilon=0.0).gamma == 0.0
    assert type(QLearningConfig(alpha=1).alpha) is float


def test_a_learner_resets_its_approximator_to_the_initial_value_unless_told_not_to():
    approximator = chain_table()
    QLearner(approximator, QLearningConfig(initial_value=-0.5))
    np.testing.assert_array_equal(approximator.values([2.0]), [-0.5] * 3)
    approximator.update([2.0], 0, 1.0, 1.0)
    QLearner(approximator, reset=False)
    assert approximator.values([2.0])[0] == 1.0
    with pytest.raises(ValueError, match="approximator"):
        QLearner("table")  # type: ignore[arg-type]
