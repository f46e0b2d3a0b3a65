"""Learning from an agent learned before (``init_agent``): the weights it starts from, the
checks that the agent fits, bit-for-bit runs, resumes that do not read it again, and the trials
it saves on a slope."""

import json
from pathlib import Path

import numpy as np
import pytest

from biped.cli import main
from biped.experiments.checkpoint import Checkpoint, load_checkpoint, save_checkpoint
from biped.experiments.init_agent import initial_learners, start_progress
from biped.experiments.protocols import FLAT_AGENT
from biped.experiments.run import run_learning
from biped.experiments.run_dir import config_hash
from biped.learning import QLearner
from biped.tasks.twrl import new_progress
from biped.tasks.twrl_config import TWRLConfig, task_defaults

#: A flat agent's run and the slope it goes on to: 30 s walks make a short test.
FLAT = TWRLConfig(success_walk_s=30.0, max_trials=20)
SLOPES = FLAT.replace(terrain="random-slopes:0.15")


def _saved(config: TWRLConfig, seed: int = 0, fill: float = -0.25) -> Checkpoint:
    """A checkpoint of ``config`` whose every agent's weights are ``fill`` plus their index."""
    progress = new_progress(config, seed)
    learners = []
    for learner in progress.learners:
        state = learner.state_dict()
        weights = state["approximator.weights"]
        state["approximator.weights"] = fill - 1e-6 * np.arange(weights.size).reshape(weights.shape)
        learners.append(QLearner.from_state_dict(state))
    progress.learner = learners[0]
    progress.frontal_learner = learners[1] if len(learners) > 1 else None
    return Checkpoint(progress, config, seed, 0.0)


@pytest.mark.parametrize(
    "config",
    [TWRLConfig(), TWRLConfig(approximator="table"), task_defaults("m2"),
     task_defaults("m2").replace(learn_planes="joint", approximator="grbf")],
    ids=["spring-flamingo cmac", "spring-flamingo table", "m2 two agents", "m2 joint grbf"],
)  # fmt: skip
def test_every_agent_starts_from_the_saved_weights_with_this_runs_settings(tmp_path, config):
    saved = _saved(config.replace(alpha=0.2, trace_decay=0.0))
    path = save_checkpoint(tmp_path / "checkpoint.npz", saved.progress, saved.config, 0)
    progress = start_progress(config.replace(init_agent=str(tmp_path)), 5)
    assert len(progress.learners) == len(saved.progress.learners)
    for new, old in zip(progress.learners, saved.progress.learners, strict=True):
        assert np.array_equal(new.approximator.weights, old.approximator.weights)
        assert new.approximator is not old.approximator
        assert new.config.alpha == config.alpha and new.config.trace_decay == config.trace_decay
        assert new.n_updates == 0
    # The run's generator and records are its own, fresh.
    fresh = new_progress(config, 5)
    assert progress.rng.bit_generator.state == fresh.rng.bit_generator.state
    assert progress.records == [] and progress.touchdown_states == []
    # A checkpoint file works as well as its directory.
    again = start_progress(config.replace(init_agent=str(path)), 5)
    assert np.array_equal(again.learner.approximator.weights, progress.learner.approximator.weights)


@pytest.mark.parametrize(
    ("theirs", "mine", "match"),
    [
        (TWRLConfig(approximator="table"), TWRLConfig(), "its approximator is 'table', this "
         "run's 'cmac'"),
        (TWRLConfig(), TWRLConfig(terrain_knowledge="local-slope"), r"its state box \(state_lower"),
        (TWRLConfig(), TWRLConfig(speed_command_mps=(0.3, 0.9)), "its state box"),
        (TWRLConfig(), TWRLConfig(cmac_tile_width=(0.4, 0.5, 0.8)), r"CMAC tile widths"),
        (TWRLConfig(), TWRLConfig(cmac_tilings=4), r"CMAC tilings"),
        (TWRLConfig(approximator="table"), TWRLConfig(approximator="table", table_cells=(3, 2, 2)),
         r"table cells"),
        (TWRLConfig(), TWRLConfig(end_range_m=(0.15, 0.31, 0.02)), "its action set"),
        (TWRLConfig(), TWRLConfig(learn="both"), "its action set"),
        (TWRLConfig(), task_defaults("m2").replace(learn_planes="sagittal"), "learned on robot "
         "'spring-flamingo', this run is 'm2'"),
        (task_defaults("m2"), task_defaults("m2").replace(learn_planes="joint"), r"has the agents "
         r"sagittal, frontal \(learn_planes 'both'\), this run joint \('joint'\)"),
        (task_defaults("m2"), task_defaults("m2").replace(lateral_range_m=(0.04, 0.16, 0.04)),
         r"lateral end positions"),
        (task_defaults("m2"), task_defaults("m2").replace(frontal_roll_state=True),
         "agent frontal: its state box"),
        # The same grid of values, corrections of the rule in one run and ends in the other.
        (task_defaults("m2").replace(end_range_m=(-0.08, 0.08, 0.02)),
         task_defaults("m2").replace(action_base="raibert"), r"TWRLConfig.action_base 'none'"),
        (task_defaults("m2").replace(lateral_range_m=(-0.06, 0.06, 0.02)),
         task_defaults("m2").replace(lateral_action_base="m2-reference"),
         r"TWRLConfig.lateral_action_base 'none', this run's of 'm2-reference'"),
        (TWRLConfig(action_base="raibert"), TWRLConfig(), "TWRLConfig.action_base 'raibert'"),
    ],
)  # fmt: skip
def test_an_agent_that_does_not_fit_is_refused_naming_what_differs(theirs, mine, match):
    with pytest.raises(ValueError, match=match) as refused:
        initial_learners(mine, _saved(theirs), "runs/flat")
    assert "TWRLConfig.init_agent 'runs/flat'" in str(refused.value)


def test_what_fits_needs_not_be_the_same_task():
    """Terrain, pushes, learning settings and the ankle may all change: the agent still fits."""
    mine = TWRLConfig(terrain="stairs:0.05:0.3", pushes_max_ns=5.0, alpha=0.3, ankle_control=False)
    assert len(initial_learners(mine, _saved(TWRLConfig()), "flat")) == 1


def test_a_missing_or_bad_init_agent_is_refused(tmp_path):
    with pytest.raises(ValueError, match="init_agent '.*nowhere': no checkpoint there"):
        start_progress(TWRLConfig(init_agent=str(tmp_path / "nowhere")), 0)
    with pytest.raises(ValueError, match="TWRLConfig.init_agent must be a path"):
        TWRLConfig(init_agent=3)
    (tmp_path / "checkpoint.npz").write_text("not a checkpoint")
    with pytest.raises(ValueError, match="checkpoint.npz"):
        start_progress(TWRLConfig(init_agent=str(tmp_path)), 0)


def test_a_run_without_init_agent_records_what_it_always_did():
    assert "init_agent" not in TWRLConfig().to_dict()
    assert config_hash(TWRLConfig()) == ""
    config = TWRLConfig(init_agent="runs/flat")
    assert config.to_dict()["init_agent"] == "runs/flat"
    assert TWRLConfig.from_dict(config.to_dict()) == config
    assert config_hash(config) != ""


@pytest.fixture(scope="module")
def flat_agent(tmp_path_factory):
    """A flat-ground agent of FLAT, seed 0 (learned in 3 trials)."""
    out = tmp_path_factory.mktemp("flat") / "run"
    summary = run_learning(FLAT, 0, out)
    assert summary["success"]
    return out


def test_an_init_agent_run_reproduces_bit_for_bit_and_resumes_without_reading_it(
    tmp_path, flat_agent
):
    init = tmp_path / "init"
    init.mkdir()
    (init / "checkpoint.npz").write_bytes((flat_agent / "checkpoint.npz").read_bytes())
    config = SLOPES.replace(init_agent=str(init))
    a = run_learning(config, 4, tmp_path / "a")
    b = run_learning(config, 4, tmp_path / "b")
    assert a["trials"] == 2  # seed 4 takes two trials: the resume below resumes the second
    assert a["walk_s_per_trial"] == b["walk_s_per_trial"]
    wa = load_checkpoint(tmp_path / "a" / "checkpoint.npz").progress.learner.approximator.weights
    wb = load_checkpoint(tmp_path / "b" / "checkpoint.npz").progress.learner.approximator.weights
    assert np.array_equal(wa, wb)
    # Interrupted after a trial, the init agent then gone: the resume reads its own checkpoint.
    part = run_learning(config, 4, tmp_path / "resumed", stop_after_trials=1)
    assert part["interrupted"]
    (init / "checkpoint.npz").unlink()
    rest = run_learning(config, 4, tmp_path / "resumed")
    assert rest["walk_s_per_trial"] == a["walk_s_per_trial"]
    resumed = load_checkpoint(tmp_path / "resumed" / "checkpoint.npz").progress
    assert np.array_equal(resumed.learner.approximator.weights, wa)
    # A fresh run of it now has nothing to start from.
    with pytest.raises(ValueError, match="no checkpoint there"):
        run_learning(config, 4, tmp_path / "c")


def test_a_flat_agent_saves_trials_on_random_slopes(flat_agent):
    """Seed 0 of the 0.15 rad random slopes, 30 s walks: from zero knowledge it takes 3 trials,
    from the flat agent 1 (the flat agent already walks these slopes with the ankle control;
    over seeds 0-5 the flat agent needs 1, 1, 1, 1, 2, 1 trials, zero knowledge 3, 3, 4, 4, 2,
    3)."""
    zero = run_learning(SLOPES, 0)
    started = run_learning(SLOPES.replace(init_agent=str(flat_agent)), 0)
    assert zero["success"] and started["success"]
    assert started["trials_to_success"] < zero["trials_to_success"]


def test_learn_takes_init_agent_from_the_command_line(tmp_path, flat_agent, capsys):
    out = tmp_path / "run"
    args = ["learn", "spring-flamingo", "--init-agent", str(flat_agent), "--terrain",
            "random-slopes:0.15", "--max-trials", "1", "--out", str(out), "--quiet",
            "--json"]  # fmt: skip
    assert main(args) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["config"]["init_agent"] == str(flat_agent)
    with pytest.raises(SystemExit):
        main(["learn", "--resume", str(out), "--init-agent", str(flat_agent)])
    assert "give no other settings" in capsys.readouterr().err


def test_the_flat_agent_of_the_init_agent_study_is_seed_0_of_the_defaults(tmp_path):
    """``init-agent-slopes`` starts from a file in the repository: it must be what the code
    learns, so that the study's runs come back bit for bit."""
    run_learning(TWRLConfig(), 0, tmp_path / "flat")
    fresh = load_checkpoint(tmp_path / "flat" / "checkpoint.npz")
    stored = load_checkpoint(Path(__file__).resolve().parents[2] / FLAT_AGENT)
    assert stored.config == TWRLConfig() and stored.seed == 0
    assert [r.walk_s for r in stored.progress.records] == [r.walk_s for r in fresh.progress.records]
    assert np.array_equal(
        stored.progress.learner.approximator.weights, fresh.progress.learner.approximator.weights
    )


def test_m2s_flat_agent_of_the_terrain_study_is_seed_0_of_m2s_task():
    """``m2-terrain-slopes`` starts from M2's flat agent in the repository: seed 0 of M2's task
    (:data:`~biped.experiments.protocols.M2_TASK`) on flat ground, learned in 21 trials."""
    from biped.experiments.protocols import M2_FLAT_AGENT, M2_TASK

    stored = load_checkpoint(Path(__file__).resolve().parents[2] / M2_FLAT_AGENT)
    assert stored.config == TWRLConfig().replace(**M2_TASK) and stored.seed == 0
    assert stored.config.terrain == "flat"
    assert len(stored.progress.records) == 21 and stored.progress.records[-1].walk_s == 100.0


@pytest.mark.slow
def test_m2s_flat_agent_is_what_the_code_learns(tmp_path):
    """The stored M2 agent is what M2's task learns from seed 0 today, bit for bit (about 260
    simulated seconds)."""
    from biped.experiments.protocols import M2_FLAT_AGENT, M2_TASK

    run_learning(TWRLConfig().replace(**M2_TASK), 0, tmp_path / "flat")
    fresh = load_checkpoint(tmp_path / "flat" / "checkpoint.npz")
    stored = load_checkpoint(Path(__file__).resolve().parents[2] / M2_FLAT_AGENT)
    assert [r.walk_s for r in stored.progress.records] == [r.walk_s for r in fresh.progress.records]
    for a, b in zip(stored.progress.learners, fresh.progress.learners, strict=True):
        assert np.array_equal(a.approximator.weights, b.approximator.weights)
