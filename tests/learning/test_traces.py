"""Watkins' Q(lambda) with replacing traces, and the value ceiling: analytic chains."""

from __future__ import annotations

import numpy as np
import pytest

from biped.learning import QLearner, QLearningConfig, make_approximator
from biped.learning.traces import ReplacingTraces

# A deterministic corridor: states 0..N-1, every action steps forward, and the step out of the
# last state is a failure (reward -1, terminal). So Q*(k, a) = -gamma ** (N - 1 - k).
N = 6
GAMMA = 0.9
ALPHA = 0.5


def corridor(kind: str, n_actions: int = 1):
    """An approximator with one feature (or one Gaussian) per state of the corridor."""
    if kind == "table":
        return make_approximator("table", [-0.5], [N - 0.5], n_actions, n_cells=N)
    if kind == "cmac":
        # Tiles one state wide: every tiling puts each integer state in a tile of its own.
        return make_approximator("cmac", [0.0], [N - 1.0], n_actions, tile_width=1.0, n_tilings=4)
    return make_approximator("grbf", [0.0], [N - 1.0], n_actions, n_centres=N, widths=0.3)


def walk_corridor(agent: QLearner, action_at=lambda k: 0) -> None:
    """One episode from state 0 to the failure, learning at every step."""
    for k in range(N):
        last = k == N - 1
        agent.update([float(k)], action_at(k), -1.0 if last else 0.0, [float(k + 1)], last)


def values(agent: QLearner, action: int = 0) -> np.ndarray:
    return np.array([agent.values([float(k)])[action] for k in range(N)])


@pytest.mark.parametrize("kind", ["table", "cmac"])
def test_one_episode_of_q_lambda_credits_every_step_by_gamma_lambda_to_the_distance(kind):
    lam = 0.8
    agent = QLearner(corridor(kind), QLearningConfig(ALPHA, GAMMA, trace_decay=lam))
    walk_corridor(agent)
    # Every TD error is 0 until the failure; then delta = -1 and each trace is (gamma lam)^d.
    expected = -ALPHA * (GAMMA * lam) ** (N - 1 - np.arange(N))
    np.testing.assert_allclose(values(agent), expected, rtol=1e-12, atol=1e-15)
    one_step = QLearner(corridor(kind), QLearningConfig(ALPHA, GAMMA))
    walk_corridor(one_step)
    np.testing.assert_array_equal(values(one_step), [0.0] * (N - 1) + [-ALPHA])


def test_one_step_q_learning_needs_one_episode_per_state_to_carry_the_failure_back():
    agent = QLearner(corridor("table"), QLearningConfig(ALPHA, GAMMA))
    for episode in range(1, N):
        walk_corridor(agent)
        reached = np.flatnonzero(values(agent) < 0.0)
        np.testing.assert_array_equal(reached, np.arange(N - episode, N))
    traced = QLearner(corridor("table"), QLearningConfig(ALPHA, GAMMA, trace_decay=0.5))
    walk_corridor(traced)
    assert np.all(values(traced) < 0.0)  # one episode reaches the start


@pytest.mark.parametrize("kind", ["table", "cmac", "grbf"])
@pytest.mark.parametrize("lam", [0.0, 0.5, 0.9, 1.0])
def test_q_lambda_converges_to_the_optimal_values_of_the_corridor(kind, lam):
    agent = QLearner(corridor(kind), QLearningConfig(ALPHA, GAMMA, trace_decay=lam))
    for _ in range(300):
        walk_corridor(agent)
    q_star = -(GAMMA ** (N - 1 - np.arange(N)))
    np.testing.assert_allclose(values(agent), q_star, atol=1e-9)


@pytest.mark.parametrize("kind", ["table", "cmac", "grbf"])
def test_q_lambda_propagates_faster_than_q_0_on_every_approximator(kind):
    def error_after(lam: float, episodes: int) -> float:
        agent = QLearner(corridor(kind), QLearningConfig(ALPHA, GAMMA, trace_decay=lam))
        for _ in range(episodes):
            walk_corridor(agent)
        return float(np.abs(values(agent) + GAMMA ** (N - 1 - np.arange(N))).max())

    for episodes in (1, 3, 6):
        assert error_after(0.9, episodes) < error_after(0.0, episodes)


def test_an_exploratory_action_cuts_the_traces_of_the_steps_before_it():
    agent = QLearner(corridor("table", n_actions=2), QLearningConfig(ALPHA, GAMMA, trace_decay=1.0))
    agent.approximator.update([2.0], 1, -0.1, 1.0)  # action 1 is now worse at state 2
    walk_corridor(agent, action_at=lambda k: 1 if k == 2 else 0)
    q0, q1 = values(agent, 0), values(agent, 1)
    # The failure's delta -1 reaches back to the exploratory step at state 2, not before it.
    np.testing.assert_array_equal(q0[:2], [0.0, 0.0])
    # Along the way, delta at state 2 was 0 + gamma * 0 - (-0.1) = +0.1 (that step only).
    assert q1[2] == pytest.approx(-0.1 + ALPHA * 0.1 - ALPHA * GAMMA**3)
    np.testing.assert_allclose(q0[3:], -ALPHA * GAMMA ** (N - 1 - np.arange(3, N)))


def test_a_tie_for_the_best_is_greedy_and_keeps_the_traces():
    agent = QLearner(corridor("table", n_actions=2), QLearningConfig(ALPHA, GAMMA, trace_decay=1.0))
    walk_corridor(agent, action_at=lambda k: k % 2)  # every action ties at 0 when taken
    np.testing.assert_allclose(
        [agent.values([float(k)])[k % 2] for k in range(N)],
        -ALPHA * GAMMA ** (N - 1 - np.arange(N)),
    )


def test_an_episode_that_ends_without_a_failure_leaves_no_trace_behind():
    agent = QLearner(corridor("table"), QLearningConfig(ALPHA, GAMMA, trace_decay=0.9))
    for k in range(3):  # three steps, then the episode is cut short (a time limit)
        agent.update([float(k)], 0, 0.0, [float(k + 1)], False)
    agent.end_episode()
    agent.update([5.0], 0, -1.0, None, True)
    np.testing.assert_array_equal(values(agent), [0.0] * 5 + [-ALPHA])


def test_lambda_0_is_the_one_step_rule_bit_for_bit():
    """The learner at lambda 0 changes the weights exactly as one approximator update does."""
    rng = np.random.default_rng(11)
    for kind in ("table", "cmac", "grbf"):
        learner = QLearner(
            make_approximator(kind, [0.0, -1.0], [1.0, 1.0], 4),
            QLearningConfig(0.3, 0.9, epsilon=0.3, trace_decay=0.0),
        )
        twin = make_approximator(kind, [0.0, -1.0], [1.0, 1.0], 4)
        state = rng.uniform([0.0, -1.0], [1.0, 1.0])
        for _ in range(500):
            action = learner.act(state, rng)
            nxt = np.clip(state + rng.normal(0.0, 0.2, 2), [0.0, -1.0], [1.0, 1.0])
            fell = bool(rng.random() < 0.1)
            r = -1.0 if fell else 0.0
            target = r if fell else r + 0.9 * twin.values(nxt).max()
            twin.update(state, action, target, 0.3)
            learner.update(state, action, r, nxt, fell)
            assert learner.approximator.weights.tobytes() == twin.weights.tobytes()
            state = rng.uniform([0.0, -1.0], [1.0, 1.0]) if fell else nxt


def test_replacing_traces_never_exceed_the_one_step_coefficient():
    traces = ReplacingTraces((3, 2))
    for _ in range(10):
        traces.decay(0.9)
        traces.visit(np.array([0, 1]), 1, np.array([0.5, 0.5]))
    np.testing.assert_array_equal(traces.e[:, 1], [0.5, 0.5, 0.0])
    traces.clear()
    assert not traces.active and not traces.e.any()


def _overshoot_cmac():
    """A CMAC where an update at s lifts its neighbour s2 above every target it has seen."""
    return make_approximator("cmac", [0.0], [1.0], 1, tile_width=0.5, n_tilings=2)


def test_a_cmac_lifts_a_neighbour_above_every_target_it_has_seen():
    """Why the ceiling is needed: the targets are all <= 0, yet Q rises above 0."""
    agent = QLearner(_overshoot_cmac(), QLearningConfig(alpha=1.0, gamma=0.9))
    agent.update([0.05], 0, -1.0, None, True)  # a failure: both tiles of 0.05 go to -0.5
    agent.update([0.30], 0, 0.0, None, True)  # 0.30 shares one of them: it rises to 0
    assert agent.values([0.55])[0] > 0.0  # and 0.55 shares the other one, now at +0.25


@pytest.mark.parametrize("lam", [0.0, 0.7])
@pytest.mark.parametrize(
    ("kind", "options"),
    [("table", {}), ("cmac", {}), ("grbf", {}), ("grbf", {"normalised": False})],
)
def test_with_max_value_0_no_q_ever_exceeds_0(kind, options, lam):
    rng = np.random.default_rng(5)
    config = QLearningConfig(alpha=0.5, gamma=0.9, trace_decay=lam, max_value=0.0)
    agent = QLearner(make_approximator(kind, [0.0, 0.0], [1.0, 1.0], 3, **options), config)
    grid = np.stack(np.meshgrid(np.linspace(0, 1, 21), np.linspace(0, 1, 21)), -1).reshape(-1, 2)
    state = rng.random(2)
    for _ in range(2000):
        action = agent.act(state, rng)
        nxt = np.clip(state + rng.normal(0.0, 0.15, 2), 0.0, 1.0)
        fell = bool(rng.random() < 0.15)
        agent.update(state, action, -1.0 if fell else 0.0, nxt, fell)
        state = rng.random(2) if fell else nxt
    assert max(agent.values(s).max() for s in grid) <= 0.0
    assert min(agent.values(s).min() for s in grid) < -0.1  # it did learn something


def test_the_ceiling_is_refused_where_no_weight_bound_can_keep_it():
    unnormalised = make_approximator("grbf", [0.0], [1.0], 2, normalised=False)
    with pytest.raises(ValueError, match="max_value"):
        QLearner(unnormalised, QLearningConfig(max_value=-0.5, initial_value=-1.0))
    with pytest.raises(ValueError, match="QLearningConfig.max_value"):
        QLearningConfig(max_value=-0.5)  # below the initial value 0
    with pytest.raises(ValueError, match="QLearningConfig.trace_decay"):
        QLearningConfig(trace_decay=1.5)
    with pytest.raises(ValueError, match="QLearningConfig.max_value"):
        QLearningConfig(max_value=np.nan)


def test_a_saved_learner_keeps_its_lambda_and_ceiling(tmp_path):
    config = QLearningConfig(alpha=0.5, gamma=0.9, trace_decay=0.6, max_value=0.0)
    agent = QLearner(corridor("cmac"), config)
    walk_corridor(agent)
    again = QLearner.load(agent.save(tmp_path / "agent.npz"))
    assert again.config == config
    walk_corridor(agent)
    walk_corridor(again)
    assert again.approximator.weights.tobytes() == agent.approximator.weights.tobytes()


def _dense_traced_update(approximator, e, config, ceiling, state, action, reward, nxt, fell):
    """The dense NumPy rule, written from the module docstring: the twin of the sparse kernel.

    Decay every trace (or cut them all), replace (s, a), move every weight by alpha delta e,
    lower every weight to the ceiling; a terminal step then cuts the traces.
    """
    target = reward if fell else reward + config.gamma * approximator.values(nxt).max()
    q = approximator.values(state)
    if q[action] == q.max():
        e *= config.gamma * config.trace_decay
    else:
        e.fill(0.0)
    rows, coefficients = approximator.update_direction(state)
    e[rows, action] = np.maximum(e[rows, action], coefficients)
    approximator.add_to_weights(e, config.alpha * (target - q[action]))
    approximator.clip_weights(ceiling)
    if fell:
        e.fill(0.0)


@pytest.mark.parametrize(
    ("kind", "options"),
    [("table", {}), ("cmac", {}), ("cmac", {"hash_size": 7}), ("grbf", {})],
)
def test_the_sparse_traces_are_the_dense_rule_bit_for_bit(kind, options):
    """Sparse traces move exactly the weights, by exactly the amounts, of dense ones, with
    greedy steps (traces kept), exploratory ones (cut), failures and the ceiling; a hashed
    CMAC, whose tilings collide in one row, included."""
    rng = np.random.default_rng(3)
    config = QLearningConfig(0.5, 0.9, epsilon=0.2, trace_decay=0.7, max_value=0.0)
    learner = QLearner(make_approximator(kind, [0.0, -1.0], [1.0, 1.0], 4, **options), config)
    twin = make_approximator(kind, [0.0, -1.0], [1.0, 1.0], 4, **options)
    twin.reset(0.0)
    e = np.zeros(twin.weights.shape)
    ceiling = twin.weight_ceiling(0.0)
    state = rng.uniform([0.0, -1.0], [1.0, 1.0])
    cuts = 0
    for _ in range(1500):
        action = learner.act(state, rng)
        nxt = np.clip(state + rng.normal(0.0, 0.1, 2), [0.0, -1.0], [1.0, 1.0])
        fell = bool(rng.random() < 0.05)
        reward = -1.0 if fell else -0.1 * rng.random()
        q = twin.values(state)
        cuts += q[action] != q.max()
        _dense_traced_update(twin, e, config, ceiling, state, action, reward, nxt, fell)
        learner.update(state, action, reward, nxt, fell)
        assert learner.approximator.weights.tobytes() == twin.weights.tobytes()
        if not fell:
            np.testing.assert_array_equal(learner._traces.e, e)
        state = rng.uniform([0.0, -1.0], [1.0, 1.0]) if fell else nxt
    assert cuts > 50  # exploratory steps happened, and they cut the traces
    assert learner._traces.n_visited > 0
    learner.end_episode()
    assert learner._traces.n_visited == 0 and not learner._traces.e.any()
