"""The protocols: their variants, their statistics, and (slow) the seed's figures over seeds."""

import math
import statistics

import pytest

from biped.experiments.protocols import (
    PROTOCOLS,
    heavy_legged_params,
    protocol_variants,
    quantile,
    trial_statistics,
)
from biped.experiments.seeds import run_seeds
from biped.robots import make_robot
from biped.tasks.twrl_config import TWRLConfig
from biped.tasks.validation import successes_needed


def test_every_protocol_has_its_variants():
    for name in PROTOCOLS:
        variants = protocol_variants(name)
        assert len({label for label, _ in variants}) == len(variants) >= 1
    ankle = dict(protocol_variants("ankle"))
    assert ankle["ankle control"].ankle_control and not ankle["no ankle control"].ankle_control
    assert {c.approximator for _, c in protocol_variants("approximators")} == {
        "table",
        "cmac",
        "grbf",
    }
    with pytest.raises(ValueError, match="protocol"):
        protocol_variants("stairs")


def test_the_second_biped_has_heavier_longer_legs(spring_flamingo):
    heavy = make_robot("spring-flamingo", list(heavy_legged_params()))
    a, b = spring_flamingo.spec, heavy.spec
    assert b.thigh_mass_kg == pytest.approx(3 * a.thigh_mass_kg, rel=1e-5)
    assert b.shin_mass_kg == pytest.approx(3 * a.shin_mass_kg, rel=1e-5)
    assert b.foot_mass_kg == pytest.approx(3 * a.foot_mass_kg, rel=1e-5)
    assert b.thigh_length_m == pytest.approx(1.15 * a.thigh_length_m, rel=1e-5)
    assert b.shin_length_m == pytest.approx(1.15 * a.shin_length_m, rel=1e-5)


def test_statistics_count_a_failed_run_as_never():
    runs = [
        {"success": True, "trials_to_success": t, "wall_s": 1.0, "sim_s": 2.0} for t in (10, 20, 30)
    ]
    runs.append({"success": False, "trials_to_success": None, "wall_s": 1.0, "sim_s": 2.0})
    s = trial_statistics(runs)
    assert s["successes"] == 3 and s["runs"] == 4
    assert s["trials_median"] == 25.0 and s["trials_q1"] == 17.5 and math.isinf(s["trials_max"])
    assert quantile([1, 2, 3, 4, 5], 0.5) == statistics.median([1, 2, 3, 4, 5])


def _trials(summaries):
    return [s["trials_to_success"] if s["success"] else math.inf for s in summaries]


@pytest.mark.slow
def test_fixed_start_with_ankle_control_learns_within_the_seeds_figure():
    """The seed: 100 s of walking in fewer than 30 trials. Ten seeds: median <= 30, all <= 60."""
    trials = _trials(run_seeds(TWRLConfig(), range(10)))
    assert statistics.median(trials) <= 30, trials
    assert max(trials) <= 60, trials


@pytest.mark.slow
def test_random_start_learns_within_120_trials():
    """The seed: six runs from random starts all reached 100 s within 120 trials. Ten here."""
    trials = _trials(run_seeds(TWRLConfig(random_start=True), range(10)))
    assert max(trials) <= 120, trials


@pytest.mark.slow
def test_the_same_learning_config_learns_on_a_heavy_legged_biped():
    config = TWRLConfig(robot_params=heavy_legged_params())
    trials = _trials(run_seeds(config, range(10)))
    assert max(trials) <= config.max_trials, trials


def test_the_protocols_command_refuses_an_unknown_protocol(capsys):
    from biped.experiments.protocols import main

    with pytest.raises(SystemExit) as info:
        main(["runs", "stairs"])
    assert info.value.code == 2 and "protocol must be one of ankle" in capsys.readouterr().err


def test_the_state_use_studies_change_one_thing_at_a_time_from_q_0():
    from biped.experiments.protocols import STATE_USE_CHANGES, STUDIES, STUDY_CHANGES

    for name in set(STUDIES) - set(STUDY_CHANGES):
        variants = dict(protocol_variants(name))
        base = variants["Q(0)"]
        assert base.trace_decay == 0.0 and base.epsilon == 0.0 and base.max_trials == 100
        assert base.ankle_control == (name == "state-use-random")
        assert base.random_start == (name == "state-use-random")
        assert base.terrain == ("random-slopes:0.1" if name == "state-use-slopes" else "flat")
        for label, changes in STATE_USE_CHANGES:
            if label in variants:
                assert variants[label] == base.replace(**changes)
        assert len(variants) == (4 if name == "state-use-slopes" else len(STATE_USE_CHANGES))


def test_the_terrain_knowledge_study_changes_only_what_the_robot_knows_from_the_defaults():
    variants = protocol_variants("terrain-knowledge-slopes")
    assert [label for label, _ in variants] == ["local slope", "no terrain knowledge"]
    knowing, blind = (config for _, config in variants)
    assert blind == TWRLConfig(
        ankle_control=False, terrain="random-slopes:0.1", end_range_m=(0.15, 0.31, 0.02)
    )
    assert blind.trace_decay == 0.5 and blind.max_trials == 200
    assert knowing == blind.replace(terrain_knowledge="local-slope")


def test_the_stopping_study_changes_only_when_learning_stops():
    variants = dict(protocol_variants("stopping-slopes"))
    first = variants["first success"]
    assert first == dict(protocol_variants("terrain-knowledge-slopes"))["local slope"]
    assert first.success_trials == 1
    assert variants["3 in a row"] == first.replace(success_trials=3)
    assert len(variants) == 2


def test_the_push_and_speed_studies_are_the_defaults_with_the_issues_conditions():
    (_, pushes), = protocol_variants("pushes")
    assert pushes == TWRLConfig(pushes_max_ns=10.0) and pushes.ankle_control
    (_, commands), = protocol_variants("speed-commands")
    assert commands == TWRLConfig(speed_command_mps=(0.3, 0.9), reward="speed")


def test_the_10_ns_push_study_widens_the_window_and_the_state_to_what_a_push_does():
    (_, task), (_, tiles), (_, tiles_in_a_row) = protocol_variants("pushes-10-fast")
    assert task == TWRLConfig(
        pushes_max_ns=10.0, desired_speed_mps=1.0, speed_window_mps=(-1.0, 1.8),
        state_lower=(-1.0, -0.1, -0.1), state_upper=(1.8, 0.4, 0.7),
    )  # fmt: skip
    # 10 N s moves 14.2 kg by 0.70 m/s: a walk at the command stays inside the window, and the
    # learner's state box holds every speed the window lets a walk reach.
    mass_kg = 14.2
    low, high = task.speed_window_mps
    assert low < task.desired_speed_mps - 10.0 / mass_kg
    assert task.desired_speed_mps + 10.0 / mass_kg < high
    assert (task.state_lower[0], task.state_upper[0]) == task.speed_window_mps
    assert tiles == task.replace(cmac_tile_width=(0.6, 0.5, 0.8))
    assert tiles_in_a_row == tiles.replace(success_trials=3)


def test_the_pessimistic_speed_study_changes_the_start_and_the_stopping_rule_only():
    (_, commands), = protocol_variants("speed-commands")
    (label, pessimistic), = protocol_variants("speed-commands-q0")
    assert pessimistic == commands.replace(initial_value=-1.0, success_trials=3)
    assert label == "Q0 = -1, 3 in a row"
    # The residual study: that task, each action a correction of the raibert preset's end
    # position within the preset's own reach.
    (_, residual), = protocol_variants("residual-speed-commands")
    assert residual == pessimistic.replace(
        action_base="raibert", correction_range_m=(-0.08, 0.08, 0.02),
        end_range_m=(-0.05, 0.25, 0.04),
    )  # fmt: skip


def test_the_validation_study_changes_only_when_learning_stops():
    first = dict(protocol_variants("stopping-slopes"))["first success"]
    (_, validated), = protocol_variants("validation-slopes")
    assert validated == first.replace(validation_courses=5, validation_min_success=0.8)


def test_the_speed_tile_study_changes_only_the_tiles_along_the_hip_speed():
    (_, validated), = protocol_variants("validation-slopes")
    (_, narrow), = protocol_variants("speed-tiles-slopes")
    assert validated.cmac_tile_width == (1.2, 0.5, 0.8)
    assert narrow == validated.replace(cmac_tile_width=(0.6, 0.5, 0.8))


def test_the_speed_reward_study_changes_the_reward_and_the_start_of_the_speed_tile_study():
    (_, narrow), = protocol_variants("speed-tiles-slopes")
    (label, rewarded), = protocol_variants("speed-reward-slopes")
    assert narrow.reward == "seed" and narrow.initial_value == 0.0
    assert label == "speed reward w 0.1, Q0 -0.3"
    assert rewarded == narrow.replace(
        reward="speed", speed_error_weight_per_mps=0.1, initial_value=-0.3
    )


def test_the_strict_validation_study_changes_only_the_validation_of_the_speed_reward_study():
    (_, rewarded), = protocol_variants("speed-reward-slopes")
    (label, strict), = protocol_variants("strict-validation-slopes")
    assert label == "speed reward, 10 validation courses, 9 needed"
    assert (rewarded.validation_courses, rewarded.validation_min_success) == (5, 0.8)
    assert strict == rewarded.replace(validation_courses=10, validation_min_success=0.9)


def test_m2_studies_are_m2s_task_with_one_change_each():
    from biped.experiments.protocols import (
        M2_STUDIES,
        heavy_legged_m2_params,
        run_protocol,
        wide_footed_m2_params,
    )
    from biped.robots.specs import M2Spec
    from biped.tasks.twrl_config import task_defaults

    m2 = task_defaults("m2").replace(max_trials=150)  # the issue's bar: every seed within 150
    assert set(M2_STUDIES) == {
        "m2-planes", "m2-random-start", "m2-approximators", "m2-ankle", "m2-generality",
        "m2-terrain-slopes", "m2-terrain-stairs",
    }  # fmt: skip
    from biped.experiments.protocols import M2_FLAT_AGENT, M2_TERRAIN_MAX_SLOPE_RAD

    terrain = dict(protocol_variants("m2-terrain-slopes"))
    assert terrain["from zero knowledge"] == m2.replace(
        terrain=f"random-slopes:{M2_TERRAIN_MAX_SLOPE_RAD}",
        controller_terrain_knowledge="local-slope",
    )
    assert terrain["from the flat agent"] == terrain["from zero knowledge"].replace(
        init_agent=M2_FLAT_AGENT
    )
    next_step = terrain["from zero knowledge, the tick knowing the next step"]
    assert next_step == terrain["from zero knowledge"].replace(
        controller_terrain_knowledge="next-step"
    )
    assert terrain["corrections of the rules, the tick knowing the next step"] == next_step.replace(
        action_base="raibert", lateral_action_base="m2-reference"
    )
    assert terrain["corrections of the rules, 5 validation courses, 4 needed"] == terrain[
        "corrections of the rules, the tick knowing the next step"
    ].replace(validation_courses=5, validation_min_success=0.8)
    from biped.experiments.protocols import M2_STAIRS_DOWN, M2_STAIRS_UP

    stairs = dict(protocol_variants("m2-terrain-stairs"))
    up = m2.replace(terrain=M2_STAIRS_UP, controller_terrain_knowledge="next-step")
    assert stairs["up, from zero knowledge"] == up
    assert stairs["up, from the flat agent"] == up.replace(init_agent=M2_FLAT_AGENT)
    assert stairs["down, from zero knowledge"] == up.replace(terrain=M2_STAIRS_DOWN)
    assert stairs["down, from the flat agent"] == up.replace(
        terrain=M2_STAIRS_DOWN, init_agent=M2_FLAT_AGENT
    )
    # The learner told the ground (its sagittal agent), and the rules' corrections.
    rules = {"action_base": "raibert", "lateral_action_base": "m2-reference"}
    for way, base in (("up", up), ("down", up.replace(terrain=M2_STAIRS_DOWN))):
        assert stairs[f"{way}, the learner knowing the next step"] == base.replace(
            terrain_knowledge="next-step"
        )
        assert stairs[f"{way}, corrections of the rules"] == base.replace(**rules)
        assert stairs[
            f"{way}, corrections of the rules, the learner knowing the next step"
        ] == base.replace(**rules, terrain_knowledge="next-step")
    for way, base in (("up", up), ("down", up.replace(terrain=M2_STAIRS_DOWN))):
        assert stairs[f"{way}, corrections of the rules, 10 in a row"] == base.replace(
            **rules, success_trials=10
        )
    zero = terrain["from zero knowledge"]
    assert terrain["the tick and the learner knowing the next step"] == next_step.replace(
        terrain_knowledge="next-step"
    )
    assert terrain["the learner knowing the local slope"] == zero.replace(
        terrain_knowledge="local-slope"
    )
    assert terrain[
        "corrections of the rules, the tick and the learner knowing the next step"
    ] == next_step.replace(**rules, terrain_knowledge="next-step")
    assert terrain[
        "corrections of the rules, the learner knowing the local slope"
    ] == zero.replace(**rules, terrain_knowledge="local-slope")
    planes = dict(protocol_variants("m2-planes"))
    assert planes["both"] == m2
    assert {c.learn_planes for c in planes.values()} == {"frontal", "sagittal", "both", "joint"}
    assert dict(protocol_variants("m2-random-start"))["random start"] == m2.replace(
        random_start=True, max_trials=200
    )
    assert dict(protocol_variants("m2-approximators"))["grbf"] == m2.replace(approximator="grbf")
    assert dict(protocol_variants("m2-ankle"))["no ankle control"] == m2.replace(
        ankle_control=False
    )
    wide = make_robot("m2", list(wide_footed_m2_params())).spec
    heavy = make_robot("m2", list(heavy_legged_m2_params())).spec
    assert wide.foot_width_m == pytest.approx(1.5 * M2Spec().foot_width_m)
    assert heavy.shin_mass_kg == pytest.approx(2.0 * M2Spec().shin_mass_kg)
    assert heavy.foot_width_m == M2Spec().foot_width_m
    # Their evaluation is M2's own (biped.experiments.m2_evaluation), and a variant is by label.
    with pytest.raises(ValueError, match="episodes=None"):
        run_protocol("m2-planes", "unused", [0], max_workers=1, episodes=20)
    with pytest.raises(ValueError, match="variants of 'm2-planes' are frontal"):
        run_protocol("m2-planes", "unused", [0], episodes=None, variants=["both planes"])
    from biped.experiments.sweep_spec import protocol_spec

    assert [v[0] for v in protocol_spec("m2-planes", range(2), None).variants] == list(planes)
    with pytest.raises(ValueError, match="--no-evaluation"):
        protocol_spec("m2-planes", range(2), 20)


def test_a_rule_walks_the_wide_footed_m2_from_the_learning_tasks_start():
    """The generality study's M2 with feet 1.5x wider: Raibert's rule walks 5 s from the learning
    task's fixed start (its 0.15 m/s sway, no pushes). With the narrow foot's inertia it fell by
    the lateral speed window at 2.2 s: the foot chattered on its edges (the explicit contact
    damping of its roll past its stability bound, ``foot_rocking_damping`` 2.11)."""
    import numpy as np

    from biped.experiments.protocols import wide_footed_m2_params
    from biped.tasks.evaluate import baseline_policy
    from biped.tasks.twrl import WalkingTask
    from biped.tasks.twrl_config import task_defaults

    config = task_defaults("m2").replace(
        robot_params=wide_footed_m2_params(), lateral_pushes_max_ns=0.0, success_walk_s=5.0
    )
    task = WalkingTask(config)
    episode = task.run_episode(baseline_policy("raibert", config), np.random.default_rng(0))
    assert episode.failure is None and episode.walk_s == pytest.approx(5.0)
    assert episode.steps >= 10


def test_the_pessimistic_stairs_study_changes_only_the_initial_value_of_terrain_stairs():
    stairs = dict(protocol_variants("terrain-stairs"))
    pessimistic = dict(protocol_variants("terrain-stairs-q0"))
    assert list(pessimistic) == [
        "up, Q0 -0.5", "up, the learner blind, Q0 -0.5", "down, Q0 -0.5",
        "down, Q0 -0.5, 3 in a row", "down, Raibert + correction, Q0 -0.5",
    ]  # fmt: skip
    pairs = {
        "up, Q0 -0.5": "up, the tick and the learner know the next step",
        "up, the learner blind, Q0 -0.5": "up, the tick knows the next step",
        "down, Q0 -0.5": "down, the tick and the learner know the next step",
        "down, Q0 -0.5, 3 in a row": (
            "down, the tick and the learner know the next step, 3 in a row"
        ),
    }
    for label, before in pairs.items():
        assert stairs[before].initial_value == 0.0
        assert pessimistic[label] == stairs[before].replace(initial_value=-0.5)
    residual = pessimistic["down, Raibert + correction, Q0 -0.5"]
    assert residual == pessimistic["down, Q0 -0.5"].replace(
        action_base="raibert", correction_range_m=(-0.08, 0.08, 0.02)
    )


def test_the_stairs_validation_study_is_the_speed_reward_recipe_on_the_knowing_stairs():
    knowing = dict(protocol_variants("terrain-stairs"))
    pessimistic = dict(protocol_variants("terrain-stairs-q0"))
    study = dict(protocol_variants("terrain-stairs-validation"))
    up = knowing["up, the tick and the learner know the next step"]
    down = knowing["down, the tick and the learner know the next step"]
    recipe = {
        "validation_courses": 5, "validation_min_success": 0.8,
        "cmac_tile_width": (0.6, 0.5, 0.8), "reward": "speed",
        "speed_error_weight_per_mps": 0.1, "initial_value": -0.3,
    }  # fmt: skip
    assert study["up, speed reward, 5 validation courses, 4 needed"] == up.replace(**recipe)
    assert study["down, speed reward, 5 validation courses, 4 needed"] == down.replace(**recipe)
    assert study["down, Q0 -0.5, 5 validation courses, 4 needed"] == pessimistic[
        "down, Q0 -0.5"
    ].replace(validation_courses=5, validation_min_success=0.8)
    assert study["down, Q0 -0.5, 10 validation courses, 9 needed"] == pessimistic[
        "down, Q0 -0.5"
    ].replace(validation_courses=10, validation_min_success=0.9)
    for q0 in (-0.6, -1):
        assert study[f"up, speed reward, Q0 {q0}, 4 of 5"] == up.replace(
            **{**recipe, "initial_value": float(q0)}
        )
    assert study["up, the learner blind, speed reward, 4 of 5"] == up.replace(
        **recipe, terrain_knowledge="none"
    )
    assert study["up, speed reward, 10 validation courses, 9 needed"] == up.replace(
        **{**recipe, "validation_courses": 10, "validation_min_success": 0.9}
    )
    residual = {"action_base": "raibert", "correction_range_m": (-0.08, 0.08, 0.02)}
    assert study["up, Raibert + correction, speed reward, 4 of 5"] == up.replace(
        **recipe, **residual
    )
    assert study["down, Raibert + correction, speed reward, 4 of 5"] == down.replace(
        **recipe, **residual
    )
    # Session s25: nine stratified validation staircases (every pair of three rises and three
    # treads inside the range, 8 needed), and the learner told the next riser.
    for label, base, sign in (("up", up, ""), ("down", down, "-")):
        stratified = study[f"{label}, speed reward, 9 stratified validation staircases, 8 needed"]
        terrains = stratified.validation_terrains
        assert stratified == base.replace(
            **{**recipe, "validation_courses": 9, "validation_min_success": 0.85},
            validation_terrains=terrains,
        )
        assert len(set(terrains)) == 9
        for text in terrains:
            kind, rise, tread = text.split(":")
            assert kind == "stairs" and rise.startswith(sign)
            assert 0.03 < abs(float(rise)) < 0.08 and 0.25 < float(tread) < 0.4
        assert study[f"{label}, the learner knowing the next riser, speed reward, 4 of 5"] == (
            base.replace(**recipe, terrain_knowledge="next-riser")
        )
        seven = study[f"{label}, speed reward, 9 stratified validation staircases, 7 needed"]
        assert seven == stratified.replace(validation_min_success=0.75)
        assert successes_needed(9, 0.75) == 7 and successes_needed(9, 0.85) == 8
        in_a_row = study[f"{label}, speed reward, 10 in a row, 4 of 5"]
        assert in_a_row == base.replace(**recipe, success_trials=10)
    assert len(study) == 18
