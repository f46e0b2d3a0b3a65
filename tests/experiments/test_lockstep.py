"""Seeds learning in lockstep slots, in the protocols and ``biped sweep``: the serial results.

On single simulators a lockstep sweep writes the serial sweep's summaries and run files bit for
bit (wall times apart), through an interruption; on the batch simulator each run is its seed's
alone on the batch, interrupted and resumed or not, and only the batch resumes it.
"""

import pytest

from biped.experiments.files import read_json
from biped.experiments.lockstep import run_learning_lockstep
from biped.experiments.protocols import run_protocol
from biped.experiments.run import run_learning
from biped.experiments.sweep import run_sweep, sweep_tasks
from biped.experiments.sweep_spec import protocol_spec, spec_from_mapping

from .sweep_helpers import SHORT, run_files, without_wall_times


def test_a_lockstep_sweep_is_the_serial_sweep_bit_for_bit_through_an_interruption(
    tmp_path, ankle_reference
):
    """The ankle protocol's two seeds in one lockstep of two slots per variant, one variant's
    lockstep cut short after two trials and resumed by the sweep: the same protocol summary and
    the same run files (summaries, trials, checkpoints) as run_protocol's serial runs."""
    reference, reference_root = ankle_reference
    spec = protocol_spec("ankle", [0, 1], episodes=2, base=SHORT, lockstep=2)
    out = tmp_path / "sweep"
    runs = out / "ankle" / "ankle-control"
    cut = run_learning_lockstep(
        SHORT.replace(ankle_control=True), [0, 1], [runs / "seed-000", runs / "seed-001"],
        stop_after_trials=2,
    )  # fmt: skip
    assert all(s["interrupted"] for s in cut) and max(s["trials"] for s in cut) == 2
    kinds = [task.kind for _, task in sweep_tasks([spec], out)]
    assert kinds.count("lockstep") == 2 and "learn" not in kinds  # one lockstep per variant
    outcome = run_sweep([spec], out, workers=1)
    assert not outcome.errors and outcome.counts.done == outcome.counts.total
    assert without_wall_times(read_json(out / "ankle" / "summary.json")) == without_wall_times(
        reference
    )
    assert run_files(out) == run_files(reference_root)


def test_lockstep_runs_on_the_batch_are_each_seed_alone_and_resume_only_there(tmp_path):
    """Seeds 0 and 1 in lockstep on the batch, cut short and resumed: each summary (Q updates,
    every trial's walk) is that of the seed learning alone on the batch; the runs record the
    batch, and neither a lone run nor a stack resumes them."""
    config = SHORT.replace(random_start=True, max_trials=4)  # seed 0: 4 trials, seed 1: 1
    dirs = [tmp_path / "pair" / "seed-000", tmp_path / "pair" / "seed-001"]
    run_learning_lockstep(config, [0, 1], dirs, "batch", stop_after_trials=2)
    pair = run_learning_lockstep(config, [0, 1], dirs, "batch")
    for seed, summary in zip((0, 1), pair, strict=True):
        (alone,) = run_learning_lockstep(config, [seed], None, "batch")
        assert without_wall_times(summary) == without_wall_times(alone)
        assert summary["physics"] == "batch"
        assert read_json(dirs[seed] / "config.json")["physics"] == "batch"
    assert pair[0]["trials"] > 2  # it went on past the interruption
    with pytest.raises(ValueError, match="learned on batch"):
        run_learning(config, 0, dirs[0])
    with pytest.raises(ValueError, match="learned on batch"):
        run_learning_lockstep(config, [0], [dirs[0]], "stack")


def test_the_protocols_take_lockstep_and_a_sweep_file_names_it(tmp_path):
    """run_protocol's lockstep on a stack is its serial run; a sweep file's keys are checked."""
    config = SHORT.replace(max_trials=2)
    serial = run_protocol("random-start", tmp_path / "a", [0, 1], 1, base=config, episodes=None)
    lockstep = run_protocol(
        "random-start", tmp_path / "b", [0, 1], 1, base=config, episodes=None, lockstep=2
    )
    assert without_wall_times(serial) == without_wall_times(lockstep)
    spec = spec_from_mapping({"protocol": "ankle", "lockstep": 4, "lockstep_physics": "batch"})
    assert (spec.lockstep, spec.lockstep_physics) == (4, "batch")
    for bad, field in (({"lockstep": 0}, "lockstep"), ({"lockstep_physics": "gpu"}, "physics")):
        with pytest.raises(ValueError, match=field):
            spec_from_mapping({"protocol": "ankle", **bad})
