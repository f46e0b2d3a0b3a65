"""Learning under trial conditions (terrain, pushes, speed commands): a seed reproduces a run bit
for bit, a resumed run ends as an uninterrupted one, and each condition is what was asked."""

import csv

import numpy as np
import pytest

from biped.experiments.checkpoint import load_checkpoint
from biped.experiments.learn_command import learned_controller
from biped.experiments.run import run_learning
from biped.tasks.twrl import WalkingTask
from biped.tasks.twrl_config import TWRLConfig
from biped.tasks.walking import walk

#: Short runs: few trials, a 4 s criterion.
SHORT = TWRLConfig(success_walk_s=4.0, max_trials=4)

#: Each new condition, in a short run.
CONDITIONS = {
    "random slopes": SHORT.replace(terrain="random-slopes:0.1", ankle_control=False),
    "pushes": SHORT.replace(pushes_max_ns=10.0, push_interval_s=(0.5, 1.5)),
    "speed commands": SHORT.replace(
        speed_command_mps=(0.3, 0.9), speed_command_interval_s=(1.0, 2.0), reward="speed"
    ),
}


def _records(out):
    with open(out / "trials.csv") as file:
        return list(csv.DictReader(file))


def _weights(out):
    return load_checkpoint(out / "checkpoint.npz").progress.learner.approximator.weights


@pytest.mark.parametrize("name", list(CONDITIONS))
def test_one_seed_reproduces_and_a_resumed_run_ends_as_an_uninterrupted_one(tmp_path, name):
    config = CONDITIONS[name]
    whole = run_learning(config, 5, tmp_path / "whole")
    again = run_learning(config, 5, tmp_path / "again")
    assert again["walk_s_per_trial"] == whole["walk_s_per_trial"]
    assert _records(tmp_path / "again") == _records(tmp_path / "whole")
    assert np.array_equal(_weights(tmp_path / "again"), _weights(tmp_path / "whole"))
    part = run_learning(config, 5, tmp_path / "resumed", stop_after_trials=2)
    assert part["interrupted"] and part["trials"] == 2
    rest = run_learning(config, 5, tmp_path / "resumed")
    assert rest["walk_s_per_trial"] == whole["walk_s_per_trial"]
    assert _records(tmp_path / "resumed") == _records(tmp_path / "whole")
    assert np.array_equal(_weights(tmp_path / "resumed"), _weights(tmp_path / "whole"))
    default = run_learning(SHORT.replace(ankle_control=config.ankle_control), 5)
    assert default["walk_s_per_trial"] != whole["walk_s_per_trial"]  # the condition mattered


def test_random_slopes_are_a_new_ground_every_trial():
    task = WalkingTask(SHORT.replace(terrain="random-slopes:0.1"))
    rng = np.random.default_rng(0)
    first, second = task.conditions(rng), task.conditions(rng)
    assert not np.array_equal(first.terrain.z_m, second.terrain.z_m)
    task.begin(second)
    assert task.sim.terrain is second.terrain and task.check.terrain is second.terrain
    again = task.conditions(np.random.default_rng(0))
    assert np.array_equal(again.terrain.z_m, first.terrain.z_m)


def test_fixed_conditions_draw_nothing():
    """A default trial draws nothing but what it drew before conditions existed (nothing, for
    the fixed start), so every default run is bit for bit what it was."""
    for terrain in ("flat", "slope:0.05", "stairs:0.03:0.5"):
        task = WalkingTask(SHORT.replace(terrain=terrain))
        rng = np.random.default_rng(0)
        before = rng.bit_generator.state
        conditions = task.conditions(rng)
        assert rng.bit_generator.state == before
        assert conditions.terrain is task.sim.terrain


def test_an_agent_of_speed_commands_is_commanded_by_walk_speed(tmp_path, spring_flamingo):
    """``biped walk --controller learned --speed V``: the frozen agent's state holds V."""
    config = CONDITIONS["speed commands"].replace(max_trials=1)
    run_learning(config, 0, tmp_path / "run")
    controller = learned_controller(spring_flamingo, tmp_path / "run" / "checkpoint.npz", 0.7)
    seen = []
    values = controller.placement.learner.values
    controller.placement.learner.values = lambda s: seen.append(s.copy()) or values(s)
    walk(spring_flamingo, controller, 1.5)
    assert seen and all(s.shape == (4,) and s[3] == 0.7 for s in seen)


def test_the_conditions_round_trip_through_toml(tmp_path):
    from biped.experiments.config_file import config_to_toml, read_config_file

    config = TWRLConfig(
        terrain="stairs:-0.03:0.5", pushes_max_ns=7.5, push_interval_s=(1.0, 3.0),
        speed_command_mps=(0.4, 0.8), speed_command_interval_s=(10.0, 12.0), reward="speed",
        speed_error_weight_per_mps=0.5,
    )  # fmt: skip
    path = tmp_path / "run.toml"
    for c in (config, TWRLConfig()):
        path.write_text(config_to_toml(c, seed=3))
        assert read_config_file(path) == (c, 3)
