"""The results page is made from protocol summaries: tables, figures, update costs."""

import statistics

import pytest

from biped.experiments.files import read_json, write_json
from biped.experiments.report import write_report
from biped.tasks.twrl_config import TWRLConfig


def _variant(label, trials):
    return {
        "label": label,
        "dir": label,
        "config": TWRLConfig().to_dict(),
        "statistics": {
            "runs": len(trials),
            "successes": sum(t is not None for t in trials),
            "trials_median": 3.0,
            "trials_q1": 2.0,
            "trials_q3": float("inf"),
            "trials_min": 2,
            "trials_max": float("inf"),
            "wall_s_median": 1.5,
            "sim_s_median": 120.0,
        },
        "trials_to_success": trials,
        "walk_s_per_trial": [[1.0, 100.0], [2.0, 3.0, 100.0], [1.0, 2.0]],
        "wall_s": [1.0, 1.5, 2.0],
        "greedy_slope_s": [0.1, -0.05, None],
        "q_max_visited": [0.0, -0.25, None],
    }


def test_report_has_tables_figures_and_update_costs(tmp_path):
    runs = tmp_path / "runs"
    _write_summary(runs, "ankle", [_variant("ankle control", [2, 3, None])])
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    assert "| ankle control | 3 | 2 | 3.0 [2.0, never] | 2 | never |" in page
    assert "100 s in fewer than 30 trials" in page
    assert "| ankle | ankle control | +0.025 (1 of 2 > 0) | 0.000 |" in page
    assert (tmp_path / "docs" / "figures" / "learning-ankle.png").stat().st_size > 1000
    for kind in ("table", "cmac", "grbf"):
        assert f"| {kind} |" in page
    assert "Stale" not in page


def test_the_same_runs_give_the_same_page_with_the_stored_q_update_costs(tmp_path):
    """The Q updates are timed only when asked (``n_updates``, ``--time-q-updates``) and stored
    beside the runs; regenerating from the same directory then gives the same page to the byte,
    the stored figures shown with their ratios to the table's (an altered file shows altered
    figures: the page reads it, it does not time again)."""
    from biped.experiments.report import Q_UPDATE_COST_FILE, main

    runs = tmp_path / "runs"
    _write_summary(runs, "ankle", [_variant("ankle control", [2, 3, None])])
    page = write_report(runs, tmp_path / "docs").read_text()
    assert f"Not measured: `biped report {runs.as_posix()} --time-q-updates`" in page
    assert not (runs / Q_UPDATE_COST_FILE).exists()
    assert main([str(runs), "--docs", str(tmp_path / "docs"), "--time-q-updates", "200"]) == 0
    stored = read_json(runs / Q_UPDATE_COST_FILE)
    assert stored["n_updates"] == 200 and stored["over_table"]["table"] == 1.0
    costs = stored["q_update_us"]
    assert stored["over_table"]["grbf"] == round(costs["grbf"] / costs["table"], 3)
    first = (tmp_path / "docs" / "results.md").read_bytes()
    again = write_report(runs, tmp_path / "docs-again").read_bytes()
    assert again == first
    stored["q_update_us"]["cmac"], stored["over_table"]["cmac"] = 123.456, 7.891
    write_json(runs / Q_UPDATE_COST_FILE, stored)
    page = write_report(runs, tmp_path / "docs").read_text()
    assert "| cmac | 123.46 | 7.89 |" in page
    assert f"| table | {costs['table']:.2f} | 1.00 |" in page
    assert "200 updates of each approximator" in page


def test_the_page_says_which_q_update_cost_is_the_benchmarks(tmp_path):
    """The benchmark's JSON carries its own Q-update timings beside the stored cost the page's
    table shows: the page names each, and shows the benchmark's as measured."""
    from biped.experiments.report import BENCH_FILE, Q_UPDATE_COST_FILE

    runs = tmp_path / "runs"
    _write_summary(runs, "ankle", [_variant("ankle control", [2, 3, None])])
    bench = {"q_update_us": {"table": 9.572, "cmac": 9.938, "grbf": 12.29}}
    write_json(runs / BENCH_FILE, bench)
    write_json(
        runs / Q_UPDATE_COST_FILE,
        {
            "n_updates": 200, "q_update_us": {"table": 9.332, "cmac": 9.456, "grbf": 11.588},
            "over_table": {"table": 1.0, "cmac": 1.013, "grbf": 1.242},
            "machine": "x86_64", "python": "3.11.7", "load_average": 5.4, "cores": 2,
        },
    )  # fmt: skip
    page = write_report(runs, tmp_path / "docs").read_text()
    bench_at = page.index("## Benchmark")
    cost_at = page.index("## Cost of one Q update")
    assert bench_at < page.index("the page's cost of a Q update is the next section's") < cost_at
    assert "| cmac | 9.46 | 1.01 |" in page[cost_at:]
    timed = "(table 9.57, cmac 9.94, grbf 12.29 us: `q_update_us` in `bench_learning.json`)"
    assert timed in page[cost_at:]
    # Without the benchmark's timings (an older benchmark file), neither note.
    write_json(runs / BENCH_FILE, {"evaluate_20_episodes_wall_s": 14.85})
    page = write_report(runs, tmp_path / "docs").read_text()
    assert "## Benchmark" in page and "timed apart" not in page
    assert "The benchmark above timed" not in page


def test_report_flags_runs_made_before_the_honest_learning_fixes(tmp_path):
    runs = tmp_path / "runs"
    (runs / "learn").mkdir(parents=True)
    old = _variant("end-position", [2, 3, None])
    del old["config"]["speed_averaging_s"]  # what a run of the older code recorded
    write_json(runs / "learn" / "summary.json", {"protocol": "learn", "variants": [old]})
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    assert "**Stale:**" in page and "--protocol learn --out DIR" in page
    assert "No held-out evaluation" in page


def test_report_puts_the_frozen_agents_beside_the_baselines(tmp_path):
    runs = tmp_path / "runs"
    variant = _variant("random start", [2, 3, None])
    constant = {"end_ahead_of_hip_m": 0.11, "swing_time_s": 0.35, "success_rate": 0.9}
    variant["held_out"] = {
        "episodes": 20, "seed": 0, "distinct_episodes": 20,
        "success_rate": [0.5, 1.0, 0.75], "success_rate_median": 0.75,
    }  # fmt: skip
    variant["baselines"] = {
        "best_constant": constant,
        "constants_walking_every_episode": 0,
        "n_constants": 11,
        "constant_dropping": {
            "statistics": {"trials_median": 2.0, "trials_q1": 1.5, "trials_q3": float("inf")}
        },
        "raibert": {"success_rate": 0.95},
        "capture_point": {"success_rate": 0.8},
    }
    _write_summary(runs, "random-start", [variant])
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    assert "the same 20 episodes of evaluation seed 0" in page
    assert (
        "| random start | 3.0 | 0.75 [0.50, 1.00] | 1/3 | 0.11 m (0.90) | 0/11 "
        "| 2.0 [1.5, never] | 0.95 | 0.80 |" in page
    )


def _held_out_beside_baselines(
    variant: dict, rates: list[float], best_constant: tuple[float, float],
    walking_every_episode: int, n_constants: int, raibert: float, capture_point: float,
) -> None:
    """Give a planar variant of the summary its held-out rates (20 episodes of seed 0) and the
    baselines' rows as ``biped sweep`` writes them; ``best_constant`` is (end m, success)."""
    variant["held_out"] = {
        "episodes": 20, "seed": 0, "distinct_episodes": 20,
        "success_rate": rates, "success_rate_median": statistics.median(rates),
    }  # fmt: skip
    end_m, success = best_constant
    variant["baselines"] = {
        "best_constant": {"end_ahead_of_hip_m": end_m, "swing_time_s": 0.35,
                          "success_rate": success},
        "constants_walking_every_episode": walking_every_episode,
        "n_constants": n_constants,
        "constant_dropping": {"statistics": {"trials_median": 2.0, "trials_q1": 1.5,
                                             "trials_q3": 3.0}},
        "raibert": {"success_rate": raibert},
        "capture_point": {"success_rate": capture_point},
    }  # fmt: skip


def _write_summary(runs, study, variants):
    """Write study ``study``'s summary of ``variants`` over seeds 0..2 under ``runs``."""
    (runs / study).mkdir(parents=True, exist_ok=True)
    summary = {"protocol": study, "seeds": [0, 1, 2], "variants": variants}
    write_json(runs / study / "summary.json", summary)


def test_report_checks_a_push_study_against_raibert_and_every_seeds_greedy_slope(tmp_path):
    runs = tmp_path / "runs"
    variant = _variant("pushes up to 5 N s", [2, 3, None])
    variant["config"] = TWRLConfig(pushes_max_ns=5.0).to_dict()
    _held_out_beside_baselines(
        variant, [0.5, 1.0, 0.25], best_constant=(0.15, 1.0), walking_every_episode=1,
        n_constants=11, raibert=0.3, capture_point=0.25,
    )  # fmt: skip
    _write_summary(runs, "pushes-5", [variant])
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    assert (
        "| pushes up to 5 N s, ankle control: the frozen policies' held-out success (median over "
        "seeds) at least Raibert's (*pushes-5*) | 0.50 over 3 seeds, Raibert 0.30 | yes |" in page
    )
    assert (
        "each learned): *pushes-5, pushes up to 5 N s* | 1 of 3 > 0, 2 of 3 learned (s, per "
        "seed 0: +0.100, 1: -0.050, 2: -) | no |" in page
    )


def test_report_shows_an_m2_study_its_held_out_table_and_what_was_not_run(tmp_path):
    from biped.tasks.twrl_config import task_defaults

    runs = tmp_path / "runs"
    variant = _variant("both", [12, None, 30])
    variant["config"] = task_defaults("m2").to_dict()
    summary = {"protocol": "m2-planes", "seeds": [0, 1, 2], "variants": [variant]}
    (runs / "m2-planes" / "both").mkdir(parents=True)
    write_json(runs / "m2-planes" / "summary.json", summary)
    row = {
        "success_rate": 0.8, "mean_walk_s": 27.5, "mean_speed_mps": 0.5,
        "mean_lateral_drift_m": 0.61, "mean_roll_rms_rad": 0.0213, "failures": {},
    }  # fmt: skip
    config = task_defaults("m2").replace(success_walk_s=30.0, random_start=True).to_dict()
    held_out = {
        "episodes": 10, "seed": 0, "config": config,
        "agents": [row, {**row, "success_rate": 0.4}, row], "success_rate_median": 0.8,
        "baselines": {"raibert": {**row, "success_rate": 1.0}, "lateral:0.08": row},
        "best_baseline": "raibert",
    }  # fmt: skip
    write_json(runs / "m2-planes" / "both" / "held-out.json", held_out)
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    assert "## M2 in 3D: what is learned" in page
    assert "| both | 3 | 2 |" in page
    assert "Not run: *frontal*, *sagittal*, *joint*." in page
    assert "10 episodes of evaluation seed 0, 30 s each, from random starts" in page
    assert "| agent, seed 1 (not) | 0.40 | 27.5 | 0.61 | 0.021 |" in page
    assert "| agent, seed 2 (learned) | 0.80 |" in page
    assert "| **agents: median** | 0.80 |" in page
    assert "| `raibert` (best) | 1.00 |" in page


def test_report_shows_every_seed_of_an_m2_variant_run_over_more_seeds_than_the_study(tmp_path):
    """A variant run over seeds 0..4 in a study whose first variants ran 0..2 (the summary's
    ``seeds``): its held-out table has a row for each of its five agents, not the first three."""
    from biped.tasks.twrl_config import task_defaults

    runs = tmp_path / "runs"
    variant = _variant("both", [12, None, 30, 4, 5])
    variant["statistics"] = {**variant["statistics"], "runs": 5, "successes": 4}
    variant["config"] = task_defaults("m2").to_dict()
    _write_summary(runs, "m2-planes", [variant])
    (runs / "m2-planes" / "both").mkdir(parents=True)
    row = {
        "success_rate": 0.8, "mean_walk_s": 27.5, "mean_speed_mps": 0.5,
        "mean_lateral_drift_m": 0.61, "mean_roll_rms_rad": 0.0213, "failures": {},
    }  # fmt: skip
    rates = [0.8, 0.4, 0.8, 0.15, 0.25]
    held_out = {
        "episodes": 10, "seed": 0, "config": task_defaults("m2").to_dict(),
        "agents": [
            {**row, "success_rate": r, "run_dir": f"/x/both/seed-{i:03d}"}
            for i, r in enumerate(rates)
        ],
        "success_rate_median": 0.4, "baselines": {}, "best_baseline": None,
    }  # fmt: skip
    write_json(runs / "m2-planes" / "both" / "held-out.json", held_out)
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    assert "| agent, seed 1 (not) | 0.40 |" in page
    assert "| agent, seed 3 (learned) | 0.15 |" in page
    assert "| agent, seed 4 (learned) | 0.25 |" in page


def test_report_checks_m2s_held_out_bar_against_every_baseline_on_the_same_episodes(tmp_path):
    """Two M2 studies' agents walked the same 20 random starts of 100 s, each table with some
    of the baselines: the bar compares each study's median with the best baseline of both
    tables, and each table names the other's baselines."""
    from biped.tasks.twrl_config import task_defaults

    runs = tmp_path / "runs"
    config = task_defaults("m2").replace(success_walk_s=100.0, random_start=True).to_dict()
    row = {
        "success_rate": 0.85, "mean_walk_s": 90.0, "mean_speed_mps": 0.5,
        "mean_lateral_drift_m": 0.61, "mean_roll_rms_rad": 0.0213, "failures": {},
    }  # fmt: skip
    studies = (
        ("m2-planes", "both", 0.85, {"raibert": {**row, "success_rate": 0.7}}),
        ("m2-random-start", "random start", 0.8, {"constant:0.08": {**row, "success_rate": 0.9}}),
    )
    for study, label, median, baselines in studies:
        variant = _variant(label, [12, 20, 30])
        variant["config"] = task_defaults("m2").to_dict()
        variant["statistics"] = {**variant["statistics"], "trials_median": 20.0, "trials_max": 30}
        _write_summary(runs, study, [variant])
        (runs / study / label).mkdir(parents=True)
        held_out = {
            "episodes": 20, "seed": 1000, "config": config,
            "agents": [row, row, row], "success_rate_median": median,
            "baselines": baselines, "best_baseline": next(iter(baselines)),
        }  # fmt: skip
        write_json(runs / study / label / "held-out.json", held_out)
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    bar = "as often as the best baseline: *{}* | median {} over 3 seeds on 20 held-out random "
    assert bar.format("m2-planes, both", "0.85") in page
    # Both medians clear 80 %, neither clears the other table's best constant (0.90).
    assert "(best baseline `constant:0.08` 0.90 of 2 walked) | no |" in page
    assert "| M2, both planes (two agents), fixed start: median <= 50 trials, every seed " in page
    assert "median 20.0, worst 30, 3/3 succeeded | yes |" in page
    assert "the best of all 2: `constant:0.08`, 0.90." in page


def test_report_keeps_m2s_terrain_courses_apart_from_its_flat_episodes(tmp_path):
    """M2's agents on held-out random slopes (issue 12) and on flat ground (issue 10), the same
    evaluation seed, count, start and pushes: each is compared with the baselines of its own
    ground only, and the terrain study's agents are issue 12's bar, not issue 10's."""
    from biped.tasks.twrl_config import task_defaults

    runs = tmp_path / "runs"
    row = {
        "success_rate": 0.9, "mean_walk_s": 95.0, "mean_speed_mps": 0.5,
        "mean_lateral_drift_m": 0.3, "mean_roll_rms_rad": 0.02, "failures": {},
    }  # fmt: skip
    slopes = {"terrain": "random-slopes:0.1", "controller_terrain_knowledge": "local-slope"}
    studies = (
        ("m2-planes", "both", {}, 0.85, {"raibert": {**row, "success_rate": 0.95}}),
        ("m2-terrain-slopes", "from zero knowledge", slopes, 0.9,
         {"capture-point": {**row, "success_rate": 0.6}}),
    )  # fmt: skip
    for study, label, ground, median, baselines in studies:
        variant = _variant(label, [12, 20, 30])
        variant["config"] = task_defaults("m2").replace(**ground).to_dict()
        _write_summary(runs, study, [variant])
        (runs / study / variant["dir"]).mkdir(parents=True)
        config = task_defaults("m2").replace(success_walk_s=100.0, **ground).to_dict()
        held_out = {
            "episodes": 20, "seed": 1000, "config": config,
            "agents": [row, row, row], "success_rate_median": median,
            "baselines": baselines, "best_baseline": next(iter(baselines)),
        }  # fmt: skip
        write_json(runs / study / variant["dir"] / "held-out.json", held_out)
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    bar = (
        "and on 3 cm stairs: the learned policies walk 100 s on at least 80 % of held-out "
        "courses: *random slopes, from zero knowledge* | median 0.90 over {} seeds on 20 held-out "
        "courses, evaluation seed 1000 (`capture-point` 0.60) | {} |"
    )
    # The issue asks for 10 seeds: a median over 3 clears 80 % but does not show the bar.
    assert bar.format(3, "not shown: 3 of the 10 seeds run") in page
    study = runs / "m2-terrain-slopes"
    summary = read_json(study / "summary.json")
    write_json(study / "summary.json", {**summary, "seeds": list(range(10))})
    terrain = study / "from zero knowledge" / "held-out.json"
    write_json(terrain, {**read_json(terrain), "agents": [row] * 10})
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    assert bar.format(10, "yes") in page
    assert "*3 cm stairs* | not run (M2's Raibert placement, `next-step`, walks 3 cm" in page
    # Issue 10's bar: the flat agents against the flat baseline alone; no terrain row there.
    assert "(best baseline `raibert` 0.95 of 1 walked)" in page
    assert "as the best baseline: *m2-terrain-slopes" not in page
    # A flat variant's push searches are not the slopes' baselines.
    push = {"left_ns": 5.0, "right_ns": 7.0, "largest_lateral_push_ns": 5.0}
    flat = read_json(runs / "m2-planes" / "summary.json")["variants"][0]["config"]
    write_json(
        runs / "m2-planes" / "both" / "lateral-pushes.json",
        {"config": flat, "agents": [], "baselines": {"constant:0.05": push}},
    )
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    assert page.count("| `constant:0.05` | - | - | - | - | 5 [5, 7] |") == 1


def test_report_puts_m2s_push_searches_and_constant_dropping_beside_the_agents(tmp_path):
    """A variant with no held-out evaluation shows its agents' push searches; the baselines'
    come from another variant of the same push task; constant dropping's trials sit under the
    learners' seed by seed; an agent that chose one placement is marked a constant."""
    from biped.tasks.twrl_config import task_defaults

    runs = tmp_path / "runs"
    variants = [_variant("frontal", [12, None, 30]), _variant("both", [5, 6, 7])]
    for v in variants:
        v["config"] = task_defaults("m2").replace(max_trials=150).to_dict()
        (runs / "m2-planes" / v["dir"]).mkdir(parents=True)
    variants[0]["config"]["learn_planes"] = "frontal"
    summary = {"protocol": "m2-planes", "seeds": [0, 1, 2], "variants": variants}
    write_json(runs / "m2-planes" / "summary.json", summary)
    push = {"left_ns": 5.0, "right_ns": 7.0, "largest_lateral_push_ns": 5.0}
    write_json(
        runs / "m2-planes" / "frontal" / "lateral-pushes.json",
        {
            "config": variants[0]["config"],
            "agents": [
                {"run_dir": f"x/seed-00{s}", **push, "placements_chosen": n}
                for s, n in ((0, 3), (2, 1))
            ],
            "baselines": {},
        },
    )
    nothing = {"left_ns": None, "right_ns": 2.0, "largest_lateral_push_ns": None}
    write_json(
        runs / "m2-planes" / "both" / "lateral-pushes.json",
        {"config": variants[1]["config"], "agents": [], "baselines": {"raibert": nothing}},
    )
    runs_of = [
        {"seed": 0, "success": True, "trials_to_success": 20, "n_constants": 63},
        {"seed": 1, "success": False, "trials_to_success": None, "n_constants": 63},
    ]
    stats = {"runs": 2, "successes": 1, "trials_median": float("inf"), "trials_q1": 20.0,
             "trials_q3": float("inf"), "trials_min": 20, "trials_max": float("inf")}  # fmt: skip
    write_json(
        runs / "m2-planes" / "both" / "constant-dropping.json",
        {"config": variants[1]["config"], "runs": runs_of, "statistics": stats},
    )
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    assert "| TW-RL, *frontal* | 12 | never | 30 |" in page
    assert "| TW-RL, *both* | 5 | 6 | 7 |" in page
    # One dropping file serves both variants (the same task but for what is learned): once,
    # named after the variant it was run beside.
    dropping = "| constant dropping (63 constants), *both*'s task | 20 | never | - |"
    assert page.count(dropping) == 1
    assert "*frontal*: no held-out evaluation run; the lateral push searches only." in page
    assert "| agent, seed 0 (learned) | - | - | - | - | 5 [5, 7] |" in page
    assert "| agent, seed 2 (learned, only a constant) | - | - | - | - | 5 [5, 7] |" in page
    assert "| `raibert` | - | - | - | - | <1 [<1, 2] |" in page


def test_report_says_m2s_constant_dropping_holds_corrections_on_a_task_with_bases(tmp_path):
    """M2's constant dropping with action bases holds corrections of the rules, without them
    the ends (:func:`~biped.experiments.baselines.constant_dropping`): the text says which,
    for one task and for two tasks that differ."""
    from biped.tasks.twrl_config import task_defaults

    bases = {"action_base": "raibert", "lateral_action_base": "m2-reference"}
    corrections = (
        "a sagittal correction of M2's action set added to Raibert's end and an outward "
        "correction of its lateral actions added to the m2-reference end"
    )
    ends = "a sagittal end of M2's action set and a lateral end outward of the body"
    stats = {"runs": 1, "successes": 1, "trials_median": 4.0, "trials_q1": 4.0,
             "trials_q3": 4.0, "trials_min": 4, "trials_max": 4}  # fmt: skip
    pages = []
    for labels in (["corrections"], ["corrections", "ends"]):
        runs = tmp_path / "-".join(labels)
        variants = [_variant(label, [5, 6, 7]) for label in labels]
        for v in variants:
            changes = bases if v["label"] == "corrections" else {}
            v["config"] = task_defaults("m2").replace(**changes).to_dict()
            (runs / "m2-planes" / v["dir"]).mkdir(parents=True)
            write_json(
                runs / "m2-planes" / v["dir"] / "constant-dropping.json",
                {
                    "config": v["config"],
                    "runs": [{"seed": 0, "trials_to_success": 4, "n_constants": 63}],
                    "statistics": stats,
                },
            )
        summary = {"protocol": "m2-planes", "seeds": [0, 1, 2], "variants": variants}
        write_json(runs / "m2-planes" / "summary.json", summary)
        pages.append(write_report(runs, runs / "docs", n_updates=200).read_text())
    assert f"one constant in both planes per trial, {corrections}, held every step" in pages[0]
    assert ends not in pages[0]
    assert (
        f"per trial, on *corrections*'s task {corrections}; on *ends*'s task {ends}, held "
        "every step" in pages[1]
    )


def test_report_keeps_another_robots_baselines_apart_from_m2s_on_the_same_episodes(tmp_path):
    """M2's agents and the generality study's wide-footed M2's walked the same 20 random starts
    (the same seed, count, start and pushes) on two robots: each is compared with its own
    robot's baselines only."""
    from biped.experiments.protocols import wide_footed_m2_params
    from biped.tasks.twrl_config import task_defaults

    runs = tmp_path / "runs"
    row = {
        "success_rate": 0.9, "mean_walk_s": 95.0, "mean_speed_mps": 0.5,
        "mean_lateral_drift_m": 0.3, "mean_roll_rms_rad": 0.02, "failures": {},
    }  # fmt: skip
    wide = {"robot_params": wide_footed_m2_params()}
    studies = (
        ("m2-planes", "both", {}, {"raibert": {**row, "success_rate": 0.7}}),
        ("m2-generality", "feet 1.5x wider", wide, {"capture-point": {**row, "success_rate": 1.0}}),
    )  # fmt: skip
    for study, label, robot, baselines in studies:
        variant = _variant(label, [12, 20, 30])
        variant["config"] = task_defaults("m2").replace(**robot).to_dict()
        _write_summary(runs, study, [variant])
        (runs / study / variant["dir"]).mkdir(parents=True)
        config = task_defaults("m2").replace(success_walk_s=100.0, random_start=True, **robot)
        held_out = {
            "episodes": 20, "seed": 1000, "config": config.to_dict(),
            "agents": [row, row, row], "success_rate_median": 0.9,
            "baselines": baselines, "best_baseline": next(iter(baselines)),
        }  # fmt: skip
        write_json(runs / study / variant["dir"] / "held-out.json", held_out)
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    assert "*m2-planes, both* | median 0.90 over 3 seeds" in page
    assert "(best baseline `raibert` 0.70 of 1 walked) | yes |" in page
    assert "(best baseline `capture-point` 1.00 of 1 walked) | no |" in page


def test_report_shows_the_slopes_held_out_bar_only_over_ten_seeds(tmp_path):
    runs = tmp_path / "runs"
    variant = _variant("speed reward, 10 validation courses, 9 needed", [2, 3, None])
    _held_out_beside_baselines(
        variant, [0.9, 1.0, 0.0], best_constant=(0.23, 0.2), walking_every_episode=0,
        n_constants=9, raibert=0.6, capture_point=0.5,
    )  # fmt: skip
    _write_summary(runs, "strict-validation-slopes", [variant])
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    assert (
        "9 needed* | median 0.90 over 3 seeds (Raibert 0.60, capture point 0.50, best constant "
        "0.20) | not shown: 3 of the 10 seeds run |" in page
    )
    assert "learning ended by 9 of 10 validation courses) | median 3.0, worst never, 2/3 " \
        "succeeded | not shown: 3 of the 10 seeds run |" in page


def test_report_shows_m2s_stairs_up_and_down_each_against_its_own_courses_baselines(tmp_path):
    """M2's agents on held-out 3 cm stairs (issue 12): a row per variant in place of the
    stairs' 'not run', each beside the baselines walked on its own direction's courses."""
    from biped.tasks.twrl_config import task_defaults

    runs = tmp_path / "runs"
    row = {
        "success_rate": 0.9, "mean_walk_s": 95.0, "mean_speed_mps": 0.5,
        "mean_lateral_drift_m": 0.3, "mean_roll_rms_rad": 0.02, "failures": {},
    }  # fmt: skip
    study = "m2-terrain-stairs"
    variants, held = [], []
    for label, terrain, median, baselines in (
        ("up, from zero knowledge", "stairs:0.03:0.25..0.4", 0.1,
         {"raibert": {**row, "success_rate": 0.5}}),
        ("down, from zero knowledge", "stairs:-0.03:0.25..0.4", 0.85,
         {"raibert": {**row, "success_rate": 0.6}}),
    ):  # fmt: skip
        variant = _variant(label, [12, 20, 30])
        ground = {"terrain": terrain, "controller_terrain_knowledge": "next-step"}
        variant["config"] = task_defaults("m2").replace(**ground).to_dict()
        variants.append(variant)
        config = task_defaults("m2").replace(success_walk_s=100.0, **ground).to_dict()
        held.append(
            {
                "episodes": 20, "seed": 1000, "config": config,
                "agents": [row, row, row], "success_rate_median": median,
                "baselines": baselines, "best_baseline": "raibert",
            }  # fmt: skip
        )
    for variant, h in zip(variants, held, strict=True):
        (runs / study / variant["dir"]).mkdir(parents=True)
        write_json(runs / study / variant["dir"] / "held-out.json", h)
    summary = {"protocol": study, "seeds": [0, 1, 2], "variants": variants}
    write_json(runs / study / "summary.json", summary)
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    assert "*3 cm stairs* | not run" not in page
    assert (
        "*3 cm stairs, up, from zero knowledge* | median 0.10 over 3 seeds on 20 held-out "
        "courses, evaluation seed 1000 (`raibert` 0.50) | no, below a baseline |" in page
    )
    assert (
        "*3 cm stairs, down, from zero knowledge* | median 0.85 over 3 seeds on 20 held-out "
        "courses, evaluation seed 1000 (`raibert` 0.60) | not shown: 3 of the 10 seeds run |"
        in page
    )


def test_report_checks_the_terrain_bar_beside_every_baseline_on_the_same_courses(tmp_path):
    runs = tmp_path / "runs"
    blind = _variant("blind", [4, 3, 4])
    _held_out_beside_baselines(
        blind, [1.0, 0.95, 0.9], best_constant=(0.07, 1.0), walking_every_episode=2,
        n_constants=11, raibert=0.0, capture_point=0.05,
    )  # fmt: skip
    knowing = _variant("the tick knows the slope", [26, 7, 36])
    _held_out_beside_baselines(
        knowing, [0.55, 0.8, 0.2], best_constant=(0.15, 0.55), walking_every_episode=0,
        n_constants=11, raibert=0.25, capture_point=0.25,
    )  # fmt: skip
    _write_summary(runs, "terrain-slopes", [blind, knowing])
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    bar = "Spring Flamingo on random slopes up to 0.15 rad: the learned policies walk 100 s"
    assert (
        f"{bar} on at least 80 % of held-out courses: *blind* | median 0.95 over 3 seeds on 20 "
        "held-out courses, evaluation seed 0 (Raibert 0.00, capture point 0.05, best constant "
        "1.00) | yes, below a baseline |" in page
    )
    assert (
        "*the tick knows the slope* | median 0.55 over 3 seeds on 20 held-out courses, "
        "evaluation seed 0 (Raibert 0.25, capture point 0.25, best constant 0.55) | no |" in page
    )


@pytest.mark.parametrize("study", ["terrain-stairs-q0", "terrain-stairs-validation"])
def test_report_gives_the_stairs_studies_seed_by_seed_and_against_their_bar(tmp_path, study):
    runs = tmp_path / "runs"
    variant = _variant("down, Q0 -0.5", [2, None, 4])
    _held_out_beside_baselines(variant, [0.8, 0.0, 1.0], (-0.01, 1.0), 1, 11, 0.9, 0.2)
    _write_summary(runs, study, [variant])
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    assert "| variant | seed 0 | seed 1 | seed 2 |" in page
    assert "| down, Q0 -0.5 | 2 / 0.80 | never / 0.00 | 4 / 1.00 |" in page
    assert (
        "walk 100 s on at least 80 % of held-out courses: *down, Q0 -0.5* | median 0.80 over 3 "
        "seeds on 20 held-out courses, evaluation seed 0 (Raibert 0.90, capture point 0.20, best "
        "constant 1.00) | yes, below a baseline |"
    ) in page


def test_report_judges_a_speed_command_studys_slope_by_the_partial_slope(tmp_path):
    """With the command in the state the bar judges the slope at a fixed command; the pooled
    slopes stay on the row, and seeds without an agent are n/a, not a number."""
    runs = tmp_path / "runs"
    seeds = list(range(10))
    variant = _variant("commands", [5] * 10)
    variant.update(
        config=TWRLConfig(speed_command_mps=(0.3, 0.9), reward="speed").to_dict(),
        walk_s_per_trial=[[1.0, 100.0]] * 10, wall_s=[1.0] * 10, q_max_visited=[-0.1] * 10,
        greedy_slope_s=[-0.2, *[0.05] * 9], greedy_partial_slope_s=[0.04, *[0.1] * 9],
    )  # fmt: skip
    variant["statistics"] = {**variant["statistics"], "runs": 10, "successes": 10}
    (runs / "speed-commands").mkdir(parents=True)

    def page_with(partial, missing):
        variant.update(
            greedy_partial_slope_s=partial, greedy_partial_slope_unavailable_seeds=missing
        )
        summary = {"protocol": "speed-commands", "seeds": seeds, "variants": [variant]}
        write_json(runs / "speed-commands" / "summary.json", summary)
        page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
        (row,) = [x for x in page.splitlines() if "*speed-commands, commands*" in x]
        return page, row

    page, row = page_with([0.04, *[0.1] * 9], [])
    assert "the bar judges the partial slope b of the fit end = a + b v + c v_d" in row
    assert "| 9 of 10 > 0, 10 of 10 learned (s, per seed 0: -0.200, 1: +0.050," in row
    assert "(judged): 10 of 10 computed > 0 (s, per seed 0: +0.040, 1: +0.100," in row
    assert row.endswith("| yes |")
    assert "| speed-commands | commands: the partial slope at a fixed command (b of " in page
    # One seed's partial slope at or below 0: not met, whatever the pooled ones.
    _, row = page_with([0.04, -0.01, *[0.1] * 8], [])
    assert "9 of 10 computed > 0" in row and row.endswith("| no |")
    # Seeds whose agents were not kept are n/a and leave the bar not shown.
    page, row = page_with([0.04, *[None] * 9], seeds[1:])
    assert "1 of 1 computed > 0 (s, per seed 0: +0.040, 1: n/a, 2: n/a," in row
    assert "n/a: the seed's agent was not kept" in row
    assert row.endswith("| not shown: the partial slope of 1 of 10 seeds (the others' agents "
                        "not kept) |")  # fmt: skip
    assert "(b of end = a + b v + c v_d; 9 seeds' agents not kept) | +0.040 (1 of 1 > 0) |" in page


def test_report_gives_a_residual_speed_studys_correction_slopes_and_raibert_beside_the_bar(
    tmp_path,
):
    """residual-speed-commands: the bar judges the total end position's partial slope and says
    whether the correction alone rises at a fixed command; the speed rows show Raibert's rule
    (the zero correction) beside the agents, and the constants are corrections."""
    from biped.experiments.speed_tracking import FILE_NAME

    runs = tmp_path / "runs"
    seeds = list(range(10))
    study = "residual-speed-commands"
    variant = _variant("Raibert + correction", [3] * 10)
    variant.update(
        config=TWRLConfig(speed_command_mps=(0.3, 0.9), reward="speed", action_base="raibert",
                          end_range_m=(-0.05, 0.25, 0.04),
                          correction_range_m=(-0.08, 0.08, 0.02)).to_dict(),
        walk_s_per_trial=[[100.0] * 3] * 10, wall_s=[1.0] * 10, q_max_visited=[-0.2] * 10,
        greedy_slope_s=[0.01] * 10, greedy_partial_slope_s=[0.35] * 10,
        greedy_correction_slope_s=[-0.1] * 10,
        greedy_correction_partial_slope_s=[0.02, -0.03, *[0.0] * 8],
    )  # fmt: skip
    variant["statistics"] = {**variant["statistics"], "runs": 10, "successes": 10}
    (runs / study).mkdir(parents=True)
    write_json(runs / study / "summary.json",
               {"protocol": study, "seeds": seeds, "variants": [variant]})  # fmt: skip
    walk = {"success_rate": 1.0, "mean_walk_s": 100.0}
    tracking = {
        "commands_mps": [0.3], "tolerance_mps": 0.1, "episodes": 1, "seed": 0,
        "variant": "Raibert + correction", "seeds": seeds,
        "by_command": {"0.3": {
            "agents": [{**walk, "mean_speed_mps": 0.33}] * 10, "within": 10,
            "median_speed_mps": 0.33, "raibert": {**walk, "mean_speed_mps": 0.329},
            "capture_point": {**walk, "mean_speed_mps": 0.326},
            "constants": [{**walk, "correction_m": c, "mean_speed_mps": m}
                          for c, m in ((-0.02, 0.35), (0.0, 0.329), (0.02, 0.5))],
        }},
    }  # fmt: skip
    write_json(runs / study / FILE_NAME, tracking)
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    (row,) = [x for x in page.splitlines() if f"*{study}, Raibert + correction*" in x
              and "rises with the hip speed" in x]  # fmt: skip
    assert "the row's slope is the total end position's" in row
    assert "(judged): 10 of 10 computed > 0" in row
    assert "the correction alone at a fixed command (its partial slope): 1 of 10 > 0 " in row
    assert row.endswith("| yes by Raibert's term; the correction alone: no |")
    assert (f"| {study} | Raibert + correction: the correction alone at a fixed command (its "
            "partial slope; the row above it: Raibert's rule plus it) | +0.000 (1 of 10 > 0) |"
            ) in page  # fmt: skip
    (bar,) = [x for x in page.splitlines() if x.startswith("| speed commands 0.3..0.9 m/s")]
    assert f"*{study}, Raibert + correction* | 0.3 m/s: 10/10 (median 0.33; Raibert's rule " \
        "0.33) | yes |" in bar
    assert "constants walking 100 s within it (corrections of Raibert's end position) |" in page
    assert "| 0.33 m/s | 0.33 m/s | 2/3 (-0.02, +0.00 m) |" in page


def test_report_shows_a_speed_studys_held_out_speed_error_beside_the_baselines(tmp_path):
    runs = tmp_path / "runs"
    variant = _variant("commands", [2, 3, None])
    variant["config"] = TWRLConfig(speed_command_mps=(0.3, 0.9), reward="speed").to_dict()
    _held_out_beside_baselines(
        variant, [1.0, 0.5, 0.9], best_constant=(0.15, 1.0), walking_every_episode=2,
        n_constants=3, raibert=1.0, capture_point=1.0,
    )  # fmt: skip
    held, base = variant["held_out"], variant["baselines"]
    held["mean_speed_error_mps"] = [0.035, 0.09, 0.04]
    held["mean_speed_error_mps_median"] = 0.04
    base["raibert"]["mean_speed_error_mps"] = 0.0385
    base["capture_point"]["mean_speed_error_mps"] = 0.036
    base["constants"] = [
        {"action": a, "end_ahead_of_hip_m": end, "swing_time_s": 0.35, "success_rate": rate,
         "mean_speed_error_mps": error}
        for a, (end, rate, error) in enumerate(
            [(0.11, 1.0, 0.05), (0.15, 1.0, 0.045), (0.19, 0.4, 0.01)]
        )
    ]  # fmt: skip
    base["best_constant"] = base["constants"][1]
    base["constant_dropping"]["final_action"] = [0, 1, None]
    _write_summary(runs, "speed-commands", [variant])
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    assert (
        "| commands | 0.0400 [0.0350, 0.0900] | 1/3 | 0.0385 | 0.0360 | 0.15 m: 0.0450 (1.00) "
        "| 0.15 m: 0.0450 (1.00) | 0.0475 (2 seeds) |" in page
    )  # the constant 0.19 m tracks best but does not walk every episode
    assert "| commands | 0.0350 (20/20) | 0.0900 (10/20) | 0.0400 (18/20) |" in page
    # The speed bar's row says it too, beside Raibert's.
    from biped.experiments.speed_tracking import FILE_NAME

    walk = {"success_rate": 1.0, "mean_walk_s": 100.0}
    tracking = {
        "commands_mps": [0.3], "tolerance_mps": 0.1, "episodes": 1, "seed": 0,
        "variant": "commands", "seeds": [0, 1, 2],
        "by_command": {"0.3": {
            "agents": [{**walk, "mean_speed_mps": 0.33}] * 3, "within": 3,
            "median_speed_mps": 0.33, "raibert": {**walk, "mean_speed_mps": 0.329},
            "capture_point": {**walk, "mean_speed_mps": 0.326},
        }},
    }  # fmt: skip
    write_json(runs / "speed-commands" / FILE_NAME, tracking)
    page = write_report(runs, tmp_path / "docs", n_updates=200).read_text()
    (bar,) = [x for x in page.splitlines() if x.startswith("| speed commands 0.3..0.9 m/s")]
    assert bar.endswith(
        "0.3 m/s: 3/3 (median 0.33; Raibert's rule 0.33); held out (20 episodes, commands "
        "changing within each walk): success median 0.90, speed error median 0.0400 m/s "
        "(Raibert 1.00, 0.0385 m/s) | yes |"
    )


def test_report_shows_a_slope_studys_agents_on_100_terrains_beside_the_baselines(tmp_path):
    """``heldout-100*.json`` beside a slope study's summary: each file's agents (of the study's
    first variant unless the file names one) and the baselines on the same terrains, in the
    study's section; the held-out bar judged on them over ten seeds, not over a pilot's three."""
    runs = tmp_path / "runs"
    first, second = "first success, 4 of 5", "3 in a row, 4 of 5"
    _write_summary(runs, "capped-slopes", [_variant(first, [2, 3, None])])

    def policy(rate):
        return {"episodes": 100, "success_rate": rate, "rows": {}}

    write_json(
        runs / "capped-slopes" / "heldout-100.json",
        {"policies": {"agent:0": policy(0.5), "agent:1": policy(0.7), "agent:2": policy(0.6),
                      "raibert": policy(0.63), "hand": policy(0.72)}},
    )  # fmt: skip
    ten = [0.9, 0.8, 0.85, 0.7, 0.95, 0.8, 0.75, 0.9, 0.85, 0.6]  # median 0.825
    write_json(
        runs / "capped-slopes" / "heldout-100-3-in-a-row.json",
        {"variant": second, "policies": {f"agent:{s}": policy(r) for s, r in enumerate(ten)}
         | {"agent:0": {**policy(0.9), "trials_to_success": 7},
            "agent:1": {**policy(0.8), "trials_to_success": None},
            "raibert": policy(0.62)}},  # Raibert walked again with this variant's code
    )
    page = write_report(runs, tmp_path / "docs").read_text()
    # Trials from the summary (the first variant's file has none), or from the file.
    assert f"| frozen agents, *{first}* | 0: 2 / 0.50, 1: 3 / 0.70, 2: never / 0.60 | pilot, 3 " \
        "seeds |" in page
    assert f"| frozen agents, *{second}* | 0: 7 / 0.90, 1: never / 0.80, 2: ? / 0.85, " in page
    # The study's own agents (heldout-100.json) first, though "-3-..." sorts before ".json".
    assert page.index(f"| frozen agents, *{first}*") < page.index(f"| frozen agents, *{second}*")
    assert "| Raibert's rule | | 0.63 |" in page
    assert f"| Raibert's rule, walked again with *{second}*'s agents | | 0.62 |" in page
    assert f"walked again with *{first}*" not in page  # the first file's are the baselines
    assert "0.23 m below 1.1 m/s hip speed, 0.25 m above) | | 0.72 |" in page
    bar = "on 100 held-out terrains: *capped-slopes, "
    assert (
        f"{bar}{second}* | median {statistics.median(ten):.2f} over 10 seeds (Raibert's rule "
        "0.62, the hand rule" in page  # its own file's Raibert, the first file's hand rule
    )
    assert "| yes |" in page.split(f"{bar}{second}*")[1].split("\n")[0]
    assert f"{bar}{first}*" not in page  # three seeds: a pilot
