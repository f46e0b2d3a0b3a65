"""The results page's data is what the code computes: seed 0 of its fixed-start run, again."""

from pathlib import Path

from biped.experiments.files import read_json
from biped.experiments.run import run_learning
from biped.tasks.twrl_config import TWRLConfig

DATA = Path(__file__).resolve().parents[2] / "docs" / "results-data"


def test_the_pages_fixed_start_run_of_seed_0_reproduces_bit_for_bit():
    variant = read_json(DATA / "ankle" / "summary.json")["variants"][0]
    assert variant["label"] == "ankle control"
    config = TWRLConfig.from_dict(variant["config"])
    summary = run_learning(config, 0)
    assert summary["walk_s_per_trial"] == variant["walk_s_per_trial"][0], (
        "the code no longer gives the runs of docs/results.md: run "
        "`biped sweep --protocol all --out DIR` and `biped report DIR` (docs/results.md says how)"
    )
