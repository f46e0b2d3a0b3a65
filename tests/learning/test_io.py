"""Saving and loading learners: bit-exact, continuing exactly, written atomically."""

from __future__ import annotations

import os

import numpy as np
import pytest

from biped.learning import QLearner, QLearningConfig, load_npz, make_approximator, save_npz

LOWER = np.array([-0.5, -0.3, 0.0])
UPPER = np.array([1.5, 0.3, 0.6])
KINDS = {
    "table": {"n_cells": 6},
    "cmac": {"n_tilings": 8},
    "cmac-hashed": {"n_tilings": 8, "hash_size": 1021, "hash_seed": 9},
    "grbf": {"n_centres": 5, "cutoff_widths": 2.5, "normalised": False},
}


def make_agent(name: str) -> QLearner:
    approximator = make_approximator(name.split("-")[0], LOWER, UPPER, 6, **KINDS[name])
    config = QLearningConfig(alpha=0.3, gamma=0.95, epsilon=0.1, initial_value=-0.1)
    return QLearner(approximator, config)


def experience(agent: QLearner, rng: np.random.Generator, n_steps: int) -> list[float]:
    """A made-up continuous task: the state random-walks, reward -1 when it leaves the box."""
    errors = []
    state = rng.uniform(LOWER, UPPER)
    for _ in range(n_steps):
        action = agent.act(state, rng)
        s_next = state + rng.normal(0.0, 0.05, 3) + 0.01 * (action - 2.5)
        fell = bool(np.any(s_next < LOWER) or np.any(s_next > UPPER))
        errors.append(agent.update(state, action, -1.0 if fell else 0.0, s_next, fell))
        state = rng.uniform(LOWER, UPPER) if fell else s_next
    return errors


@pytest.fixture(params=list(KINDS))
def name(request) -> str:
    return request.param


def test_a_saved_agent_loads_bit_exact(name, tmp_path):
    agent = make_agent(name)
    experience(agent, np.random.default_rng(0), 400)
    path = agent.save(tmp_path / "agent.npz")
    loaded = QLearner.load(path)
    assert loaded.config == agent.config and loaded.n_updates == agent.n_updates == 400
    assert type(loaded.approximator) is type(agent.approximator)
    saved, restored = agent.state_dict(), loaded.state_dict()
    assert saved.keys() == restored.keys()
    for key in saved:
        assert saved[key].dtype == restored[key].dtype, key
        assert saved[key].tobytes() == restored[key].tobytes(), key
    rng = np.random.default_rng(1)
    for state in rng.uniform(LOWER - 0.1, UPPER + 0.1, size=(100, 3)):
        assert loaded.values(state).tobytes() == agent.values(state).tobytes()


def test_learning_continues_after_a_reload_exactly_as_without_it(name, tmp_path):
    agent = make_agent(name)
    rng = np.random.default_rng(2)
    experience(agent, rng, 300)
    agent.save(tmp_path / "agent.npz")
    rng_state = rng.bit_generator.state
    errors = experience(agent, rng, 300)

    loaded = QLearner.load(tmp_path / "agent.npz")
    rng_again = np.random.default_rng()
    rng_again.bit_generator.state = rng_state
    assert experience(loaded, rng_again, 300) == errors
    assert loaded.approximator.weights.tobytes() == agent.approximator.weights.tobytes()


def test_a_saved_file_holds_plain_arrays_that_load_without_pickles(tmp_path):
    path = make_agent("cmac-hashed").save(tmp_path / "agent.npz")
    with np.load(path, allow_pickle=False) as data:
        assert str(data["format"]) == "biped.learning.QLearner/1"
        assert str(data["approximator.kind"]) == "cmac"
        assert data["approximator.hash_table"].dtype == np.int64
        assert float(data["config.gamma"]) == 0.95


def test_saving_is_atomic_and_leaves_no_temporary_file(tmp_path, monkeypatch):
    path = tmp_path / "agent.npz"
    first = make_agent("table")
    first.save(path)
    assert sorted(os.listdir(tmp_path)) == ["agent.npz"]
    before = path.read_bytes()

    def crash(source, destination):
        raise OSError("disk gone")

    second = make_agent("table")
    experience(second, np.random.default_rng(3), 50)
    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(OSError, match="disk gone"):
        second.save(path)
    assert path.read_bytes() == before
    assert sorted(os.listdir(tmp_path)) == ["agent.npz"]


def test_the_file_is_written_at_exactly_the_given_name(tmp_path):
    written = save_npz(tmp_path / "weights.bin", {"w": np.arange(3.0)})
    assert written == tmp_path / "weights.bin" and written.exists()
    np.testing.assert_array_equal(load_npz(written)["w"], [0.0, 1.0, 2.0])
    with pytest.raises(ValueError, match="object"):
        save_npz(tmp_path / "bad.npz", {"o": np.array([None, 1], dtype=object)})
    assert not (tmp_path / "bad.npz").exists()


def test_a_file_that_is_not_a_saved_learner_is_refused(tmp_path):
    save_npz(tmp_path / "other.npz", {"weights": np.zeros(3)})
    with pytest.raises(ValueError, match="format"):
        QLearner.load(tmp_path / "other.npz")
