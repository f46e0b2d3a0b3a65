"""The results page: ``biped report RUNS_DIR [--docs DIR]``.

Reads the protocol summaries that ``biped sweep --protocol`` (:mod:`biped.experiments.sweep`)
or :func:`biped.experiments.protocols.run_protocol` wrote under ``RUNS_DIR``, draws one
learning-curve figure per protocol (``DOCS/figures/learning-*.png``), and writes
``DOCS/results.md``. The page is made from stored data only, so the same ``RUNS_DIR`` gives the
same page to the byte: the cost of a Q update of each approximator is read from
``RUNS_DIR/q-update-cost.json``, which ``biped report RUNS_DIR --time-q-updates`` (or
:func:`time_q_updates`) measures and writes (the updates timed one approximator after the other
in one process, each also as a ratio to the table's).
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import statistics
from pathlib import Path

from biped.experiments.files import read_json, same_config_fields, write_json, write_text
from biped.experiments.m2_dropping import FILE_NAME as DROPPING_FILE
from biped.experiments.m2_dropping import same_dropping_task
from biped.experiments.m2_evaluation import FILE_NAME as HELD_OUT_FILE
from biped.experiments.m2_pushes import FILE_NAME as PUSHES_FILE
from biped.experiments.m2_pushes import same_push_task
from biped.experiments.protocols import M2_STUDIES, PROTOCOLS, STUDIES, protocol_variants
from biped.experiments.speed_tracking import FILE_NAME as SPEED_TRACKING_FILE
from biped.experiments.speed_tracking import SPEED_STUDIES, tracks
from biped.experiments.state_use import FLAT_SLOPE_S
from biped.experiments.timing import q_update_us_by_approximator
from biped.tasks.twrl import action_set
from biped.tasks.twrl_config import TWRLConfig
from biped.viz.learning_curves import plot_learning_curves

#: What the seed reports for each protocol variant, where it reports something.
SEED_BARS = {
    ("ankle", "ankle control"): "100 s in fewer than 30 trials",
    ("ankle", "no ankle control"): "much slower",
    ("random-start", "random start"): "6 runs, all within 120 trials; best at 12",
}

TITLES = {
    "ankle": "Fixed start, with and without the stance-ankle local control (seed's Fig. 4)",
    "random-start": "Random start: one of six postures, a random initial speed (seed's Fig. 5)",
    "approximators": "Table, CMAC and Gaussian RBF, fixed start",
    "learn": "Learning the end position, the swing time, or both, fixed start",
    "resolution": "The resolution of the action set: end positions every 0.04 m or 0.02 m",
    "generality": "The same learning config on a second biped: legs 3x heavier, 15 % longer",
    "state-use-no-ankle": "What makes the learner use its state: one change at a time from Q(0), "
    "fixed start, no ankle control, at most 100 trials",
    "state-use-random": "What makes the learner use its state: one change at a time from Q(0), "
    "random start, ankle control, at most 100 trials",
    "state-use-slopes": "What makes the learner use its state: random slopes up to 0.1 rad, "
    "fixed start, no ankle control, at most 100 trials",
    "terrain-knowledge-slopes": "What the robot knows of the ground: the slope under its landed "
    "foot, or nothing; random slopes up to 0.1 rad, fixed start, no ankle control, end positions "
    "0.15..0.31 m every 0.02 m",
    "pushes": "Pushes on the trunk up to 10 N s, forward or backward, every 2 to 6 s; fixed start, "
    "ankle control",
    "pushes-5": "Pushes on the trunk up to 5 N s, forward or backward, every 2 to 6 s; fixed "
    "start, ankle control",
    "pushes-8": "Pushes on the trunk up to 8 N s, forward or backward, every 2 to 6 s; fixed "
    "start, ankle control",
    "pushes-10-fast": "Pushes on the trunk up to 10 N s, forward or backward, every 2 to 6 s, "
    "on a walk commanded at 1.0 m/s, failing outside -1..1.8 m/s (the hip-speed state over the "
    "same range); fixed start, ankle control",
    "residual-pushes-10-fast": "A correction of Raibert's rule under pushes: pushes-10-fast "
    "(pushes up to 10 N s on a walk commanded at 1.0 m/s, failing outside -1..1.8 m/s; fixed "
    "start, ankle control) with speed tiles 0.6 m/s and each action a correction of "
    "-0.08..0.08 m every 0.02 m added to the `raibert` preset's end position (its summed speed "
    "error included), clipped to the preset's reach -0.05..0.25 m",
    "speed-commands": "Speed commands: a command drawn per trial from 0.3..0.9 m/s (changed every "
    "20 to 40 s), the speed reward; fixed start, ankle control",
    "validation-slopes": "Stopping on validation courses: learning ends when, after a trial "
    "that walks 100 s, the frozen policy also walks 4 of 5 fixed validation courses; random "
    "slopes up to 0.1 rad, no ankle control, the slope under the landed foot known, end "
    "positions 0.15..0.31 m every 0.02 m",
    "speed-tiles-slopes": "Speed tiles half as wide: validation-slopes with CMAC tiles 0.6 m/s "
    "wide along the hip speed (1.2 m/s before); random slopes up to 0.1 rad, no ankle control, "
    "the slope under the landed foot known, end positions 0.15..0.31 m every 0.02 m, learning "
    "ends when the frozen policy also walks 4 of 5 validation courses",
    "speed-reward-slopes": "A reward that sees the speed: speed-tiles-slopes with the speed "
    "reward, -0.1 |v_step - 0.5 m/s| per step (w = 0.1 per m/s) and -1 on a failure, and Q0 = "
    "-0.3 (an untried action looks worse than one holding the speed within 0.3 m/s); random "
    "slopes up to 0.1 rad, no ankle control, the slope under the landed foot known, end "
    "positions 0.15..0.31 m every 0.02 m, CMAC tiles 0.6 m/s wide along the hip speed, learning "
    "ends when the frozen policy also walks 4 of 5 validation courses",
    "strict-validation-slopes": "Stricter validation: speed-reward-slopes with learning ended "
    "only when the frozen policy walks 9 of 10 validation courses (4 of 5 before); random "
    "slopes up to 0.1 rad, no ankle control, the slope under the landed foot known, end "
    "positions 0.15..0.31 m every 0.02 m, CMAC tiles 0.6 m/s wide along the hip speed, the "
    "speed reward (w = 0.1 per m/s, v_d = 0.5 m/s), Q0 = -0.3",
    "residual-slopes": "Learning a correction of Raibert's rule: speed-reward-slopes with each "
    "action a correction of -0.08..0.08 m every 0.02 m added to the `raibert` preset's end "
    "position at the touchdown (its summed speed error included; `action_base = \"raibert\"`), "
    "clipped to the preset's reach -0.05..0.25 m; random slopes up to 0.1 rad, no ankle "
    "control, the slope under the landed foot known, CMAC tiles 0.6 m/s wide along the hip "
    "speed, the speed reward (w = 0.1 per m/s, v_d = 0.5 m/s), Q0 = -0.3, learning ended when "
    "the frozen policy walks 4 of 5 validation courses",
    "residual-clipped-slopes": "A correction of Raibert's clipped end position: residual-slopes "
    "with each correction added to the `raibert` preset's end position after the preset's own "
    "clip to -0.05..0.25 m (`action_base = \"raibert-clipped\"`), so that it moves the foot at "
    "every speed (with `raibert` every correction ends at 0.25 m from about 0.8 m/s), the sum "
    "clipped to -0.05..0.29 m; random slopes up to 0.1 rad, no ankle control, the slope under "
    "the landed foot known, CMAC tiles 0.6 m/s wide along the hip speed, the speed reward "
    "(w = 0.1 per m/s, v_d = 0.5 m/s), Q0 = -0.3, learning ended when the frozen policy walks 4 "
    "of 5 validation courses",
    "capped-slopes": "A learned reach cap on Raibert's end position: residual-slopes with "
    "each action the most the `raibert` preset's end position may be ahead of the hip "
    "(`action_base = \"raibert-capped\"`: the preset's rule with its summed speed error clipped "
    "to -0.05 m..the cap), the caps 0.19..0.31 m every 0.02 m (0.25 m is the preset, 0.23 m the "
    "cap of the best hand rule); random slopes up to 0.1 rad, no ankle control, the slope under "
    "the landed foot known, CMAC tiles 0.6 m/s wide along the hip speed, the speed reward "
    "(w = 0.1 per m/s, v_d = 0.5 m/s), Q0 = -0.3, learning ended when the frozen policy walks 4 "
    "of 5 validation courses",
    "residual-strict-slopes": "A correction of Raibert's rule, stricter validation: "
    "residual-slopes with learning ended only when the frozen policy walks 9 of 10 validation "
    "courses (strict-validation-slopes' rule)",
    "speed-commands-q0": "Speed commands with a pessimistic start: Q0 = -1 (an untried action "
    "looks worse than one that tracks within 0.1 m/s), three successes in a row; otherwise as "
    "the study speed-commands",
    "residual-speed-commands": "A correction of Raibert's rule under speed commands: "
    "speed-commands-q0 (a command drawn per trial from 0.3..0.9 m/s, changed every 20 to 40 s, "
    "the speed reward, Q0 = -1, three successes in a row; fixed start, ankle control) with each "
    "action a correction of -0.08..0.08 m every 0.02 m added to the `raibert` preset's end "
    "position (its v_d the command, its summed speed error included), clipped to the preset's "
    "reach -0.05..0.25 m",
    "stopping-slopes": "When learning stops: the first 100 s success, or three in a row; random "
    "slopes up to 0.1 rad, no ankle control, the slope under the landed foot known, end "
    "positions 0.15..0.31 m every 0.02 m",
    "terrain-slopes": "Random slopes up to 0.15 rad (issue 12): blind, or Turkey Walking's tick "
    "knowing the slope under each foot; fixed start, ankle control",
    "terrain-stairs": "Stairs (issue 12), Turkey Walking's tick knowing the next step (one tread "
    "a step): stairs up and stairs down (a rise of 3 to 8 cm and a tread of 0.25 to 0.4 m drawn "
    "per course), the learner's state blind to the ground or knowing the next step's grade; "
    "fixed start, ankle control",
    "terrain-stairs-q0": "Stairs with a pessimistic start (issue 12): Q0 = -0.5 (an untried "
    "action looks worse than one that survived, better than one that failed); otherwise "
    "terrain-stairs' variants up (the learner knowing the next step's grade or blind) and down; "
    "fixed start, ankle control",
    "terrain-stairs-validation": "Stairs with speed-reward-slopes' recipe (issue 12): the "
    "speed reward (w 0.1) from Q0 = -0.3, speed tiles 0.6 m/s, learning ended only when the "
    "frozen policy also walks 4 of 5 validation staircases; otherwise terrain-stairs' stairs up "
    "and down, the tick and the learner knowing the next step; fixed start, ankle control",
    "init-agent-slopes": "Learning from a flat-ground agent (`--init-agent`) or from zero "
    "knowledge, random slopes up to 0.15 rad; fixed start, ankle control",
    "m2-planes": "M2 in 3D: what is learned (frontal, sagittal, both planes as two agents, one "
    "joint agent); fixed start, sideways pushes up to 5 N s",
    "m2-random-start": "M2 in 3D, both planes: random start (first stance foot, forward speed, "
    "sway); sideways pushes up to 5 N s",
    "m2-approximators": "M2 in 3D, both planes: CMAC and Gaussian RBF",
    "m2-ankle": "M2 in 3D, both planes: the stance ankle's local controls on and off",
    "m2-generality": "M2 in 3D, both planes: the same config on M2 with feet 1.5x wider and with "
    "legs twice as heavy",
    "m2-terrain-slopes": "M2 in 3D, both planes, on random slopes up to 0.1 rad, the tick knowing "
    "the slope under each foot: from zero knowledge and from the flat agent; and from zero "
    "knowledge with the tick knowing the next step, the actions end positions or corrections "
    "of the reference rules (learning ended at the first 100 s trial or only once the frozen "
    "policy also walks 4 of 5 validation courses)",
    "m2-terrain-stairs": "M2 in 3D, both planes, on 3 cm stairs up and down (a tread of 0.25 to "
    "0.4 m drawn per course), the tick knowing the next step: from zero knowledge and from the "
    "flat agent",
}


def _number(x: float | None, digits: int = 0) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    if math.isinf(x):
        return "never"
    return f"{x:.{digits}f}"


def _table(protocol: str, summary: dict) -> list[str]:
    lines = [
        "| variant | runs | succeeded | trials to 100 s: median [q1, q3] | best | worst "
        "| sim s (median) | wall s (median) | the seed |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for v in summary["variants"]:
        s = v["statistics"]
        quartiles = (
            f"{_number(s['trials_median'], 1)} [{_number(s['trials_q1'], 1)}, "
            f"{_number(s['trials_q3'], 1)}]"
        )
        lines.append(
            f"| {v['label']} | {s['runs']} | {s['successes']} | {quartiles} "
            f"| {_number(s['trials_min'])} | {_number(s['trials_max'])} "
            f"| {_number(s['sim_s_median'])} | {_number(s['wall_s_median'], 1)} "
            f"| {SEED_BARS.get((protocol, v['label']), '-')} |"
        )
    return lines


_REGENERATE_LINES = [
    "To regenerate the runs and this page:",
    "",
    "```bash",
    "biped sweep --protocol all --out runs/results    # seeds 0..9; --seeds N for more",
    "biped report runs/results --docs docs --time-q-updates   # times the Q updates once",
    "```",
    "",
    "Each (variant, seed) is a task in its own run directory, on a local Dask cluster of one",
    "worker per core (`--workers N`), or on a running Dask scheduler (`--scheduler",
    "tcp://HOST:8786`, after `dask scheduler` and `dask worker tcp://HOST:8786` on each machine;",
    "the output directory must be on a filesystem every worker sees); without Dask installed, a",
    "process pool. Interrupted, or with a worker lost, the same command resumes: finished runs",
    "are skipped, runs cut short continue from their checkpoints, finished evaluations are read",
    "from their cache, and the summaries come out bit for bit as from an uninterrupted serial",
    "run, wall times apart. `python -m biped.experiments.protocols DIR` is the older spelling",
    "of the first command. The page is made from stored files alone (the same directory gives",
    "the same page to the byte): the summaries in `docs/results-data` are each",
    "`runs/results/NAME/summary.json`, copied to `docs/results-data/NAME/`, the cost of a Q",
    "update is what `--time-q-updates` stored in `q-update-cost.json` (the option times them",
    "anew), and `biped report docs/results-data --docs docs` wrote it.",
    "",
    "With `--lockstep N` (a sweep file's `lockstep = N`) each variant's seeds learn N at a time",
    "in one task, their trials walked together in N slots, each seed's next trial started as",
    "its last ends (`biped.experiments.lockstep`): on single simulators (`--lockstep-physics",
    "stack`, the default) every run, checkpoint and summary is bit for bit the serial one, so",
    "this page's summaries come back the same, and a lockstep cut short resumes as exactly; with",
    "`--lockstep-physics batch` the slots walk on the batch simulator, each run then its seed's",
    'alone on the batch (whatever the other seeds do), recorded as `"physics": "batch"` in',
    "its `config.json` and summary and resumed only on the batch: not this page's runs to the",
    "last digit (the batch's round-off, amplified over a run's contacts).",
    "",
]


_BASELINE_LINES = [
    "Beside each learner, on the same held-out episodes (`biped evaluate`; episodes drawn from",
    "`SeedSequence(S, spawn_key=(0xE7A1, episode))`, streams no learning run uses): each seed's",
    "final agent frozen (greedy; ties, mostly untried actions still at Q = 0, broken toward the",
    "middle of the action set); every action of the action set held constant every step (the",
    "best of them, and how many walk every episode); Raibert's rule and the capture point (the",
    "presets of `biped walk`). And *constant dropping*, a learner that learns nothing: seed s",
    "tries the actions in the order `default_rng(s).permutation`, one per trial, each held every",
    "step, drawing its starts from the same generator, and drops a constant when its trial",
    "fails; it succeeds as TW-RL does, with one trial of 100 s without failure (with",
    "`success_trials` K, K in a row of one constant). A protocol",
    "whose summary holds no such evaluation (run before it existed, or with `--no-evaluation`)",
    "shows none.",
    "",
]


def _rate(x: float | None) -> str:
    return "-" if x is None else f"{x:.2f}"


def _swing_label(constant: dict, learn: str) -> str:
    if "cap_m" in constant:  # a reach cap on the raibert preset's end position
        return f"{constant['base'].capitalize()}, cap {constant['cap_m']:g} m"
    if "correction_m" in constant:  # a residual set's constant: a correction of its base
        return f"{constant['base'].capitalize()} {constant['correction_m']:+g} m"
    end = f"{constant['end_ahead_of_hip_m']:g} m"
    time = f"{constant['swing_time_s']:g} s"
    return {"end-position": end, "swing-time": time}.get(learn, f"{end}, {time}")


def _evaluation_table(summary: dict) -> list[str]:
    """TW-RL's trials and its frozen agents' held-out success beside the baselines'."""
    variants = [v for v in summary["variants"] if "held_out" in v]
    if not variants:
        return []
    first = variants[0]["held_out"]
    success_s = _number(variants[0]["config"]["success_walk_s"])
    lines = [
        f"Held out: every agent and baseline walks the same {first['episodes']} episodes of "
        f"evaluation seed {first['seed']} (a success: {success_s} s without failure).",
        "",
        "| variant | TW-RL trials (median) | frozen TW-RL: held-out success, median [min, max] "
        "| agents walking every episode | best constant (success) | constants walking every "
        "episode | constant dropping: trials median [q1, q3] | Raibert | capture point |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for v in variants:
        held, base = v["held_out"], v["baselines"]
        rates = held["success_rate"]
        best = base["best_constant"]
        drop = base["constant_dropping"]["statistics"]
        lines.append(
            f"| {v['label']} | {_number(v['statistics']['trials_median'], 1)} "
            f"| {_rate(held['success_rate_median'])} [{_rate(min(rates))}, {_rate(max(rates))}] "
            f"| {sum(1 for r in rates if r == 1.0)}/{len(rates)} "
            f"| {_swing_label(best, v['config']['learn'])} ({_rate(best['success_rate'])}) "
            f"| {base['constants_walking_every_episode']}/{base['n_constants']} "
            f"| {_number(drop['trials_median'], 1)} [{_number(drop['trials_q1'], 1)}, "
            f"{_number(drop['trials_q3'], 1)}] "
            f"| {_rate(base['raibert']['success_rate'])} "
            f"| {_rate(base['capture_point']['success_rate'])} |"
        )
    if all(v["held_out"]["distinct_episodes"] == 1 for v in variants):
        lines += [
            "",
            "From the fixed start nothing is random: every held-out episode is the same walk, so "
            "each agent's and each constant's success is 0 or 1.",
        ]
    return [*lines, ""]


def _speed_error_lines(summary: dict) -> list[str]:
    """A speed-command study's per-step speed error on the held-out episodes (``biped
    evaluate``'s ``mean_speed_error_mps``): the frozen agents seed by seed beside the
    baselines."""
    variants = [v for v in summary["variants"] if "mean_speed_error_mps" in v.get("held_out", {})]
    if not variants:
        return []
    seeds = summary["seeds"]
    lines = [
        "Speed error on the same held-out episodes (`mean_speed_error_mps` of `biped evaluate`, "
        "the commands drawn and changed within each walk as in learning): the mean over every "
        "touchdown of every episode of |v_step - v_d|, v_step the hip's mean forward speed over "
        "the step that ended there (at a walk's first touchdown, the hip speed there), v_d the "
        "command in force at the touchdown, the quantity the speed reward weighs; a walk that "
        "fails counts its touchdowns until it fails. The best constant is the one of the table "
        "above (the most successful); the best-tracking one has the least error of those walking "
        "every episode; constant dropping's is the median over its seeds of the error of the "
        "constant each ended with.",
        "",
        "| variant | frozen TW-RL: speed error (m/s), median [min, max] | agents at or below "
        "Raibert's | Raibert | capture point | best constant | best-tracking constant "
        "| constant dropping's final constants |",
        "|---|---|---|---|---|---|---|---|",
    ]
    per_seed = []
    for v in variants:
        held, base = v["held_out"], v["baselines"]
        errors = held["mean_speed_error_mps"]
        known = [e for e in errors if e is not None]
        learn = v["config"]["learn"]
        raibert = base["raibert"].get("mean_speed_error_mps")
        point = base["capture_point"].get("mean_speed_error_mps")
        tracked = [c for c in base["constants"] if "mean_speed_error_mps" in c]
        walking = [c for c in tracked if c["success_rate"] == 1.0]
        best = base["best_constant"]
        tracking = min(
            walking, key=lambda c: (c["mean_speed_error_mps"], c["action"]), default=None
        )
        by_action = {c["action"]: c.get("mean_speed_error_mps") for c in base["constants"]}
        finals = [by_action.get(a) for a in base["constant_dropping"]["final_action"]]
        finals = [e for e in finals if e is not None]
        error = _speed_error
        at_most = "-"
        if raibert is not None:
            at_most = f"{sum(1 for e in known if e <= raibert)}/{len(known)}"
        drop = f"{statistics.median(finals):.4f} ({len(finals)} seeds)" if finals else "-"
        lines.append(
            f"| {v['label']} | {error(_median_of(known))} [{error(min(known, default=None))}, "
            f"{error(max(known, default=None))}] | {at_most} | {error(raibert)} | {error(point)} "
            f"| {_tracking_constant(best, learn)} | {_tracking_constant(tracking, learn)} "
            f"| {drop} |"
        )
        episodes = held["episodes"]
        cells = [
            "-" if e is None else f"{e:.4f} ({round(r * episodes)}/{episodes})"
            for e, r in zip(errors, held["success_rate"], strict=True)
        ]
        per_seed.append(f"| {v['label']} | " + " | ".join(cells) + " |")
    lines += [
        "",
        "Seed by seed: the frozen agent's speed error (m/s) (held-out episodes it walked 100 s).",
        "",
        "| variant | " + " | ".join(f"seed {s}" for s in seeds) + " |",
        "|---|" + "---|" * len(seeds),
        *per_seed,
    ]
    return [*lines, ""]


def _speed_error(x: float | None) -> str:
    return "-" if x is None else f"{x:.4f}"


def _tracking_constant(c: dict | None, learn: str) -> str:
    """A constant's label, speed error (m/s) and held-out success."""
    if c is None or "mean_speed_error_mps" not in c:
        return "-"
    label = _swing_label(c, learn)
    return f"{label}: {_speed_error(c['mean_speed_error_mps'])} ({_rate(c['success_rate'])})"


def _median_of(values: list[float]) -> float | None:
    return statistics.median(values) if values else None


def _per_seed_lines(summary: dict) -> list[str]:
    """Each variant's trials to 100 s and its frozen agent's held-out success, seed by seed."""
    variants = [v for v in summary["variants"] if "held_out" in v]
    if not variants:
        return []
    seeds = summary["seeds"]
    lines = [
        "Seed by seed: trials to 100 s (never: not within the trial limit) / held-out success "
        "of the frozen agent.",
        "",
        "| variant | " + " | ".join(f"seed {s}" for s in seeds) + " |",
        "|---|" + "---|" * len(seeds),
    ]
    for v in variants:
        cells = [
            f"{'never' if t is None else t} / {_rate(r)}"
            for t, r in zip(v["trials_to_success"], v["held_out"]["success_rate"], strict=True)
        ]
        lines.append(f"| {v['label']} | " + " | ".join(cells) + " |")
    return [*lines, ""]


#: The studies on random slopes up to 0.1 rad without the ankle control, checked against the
#: held-out bar.
SLOPE_STUDIES = (
    "terrain-knowledge-slopes", "stopping-slopes", "validation-slopes", "speed-tiles-slopes",
    "speed-reward-slopes", "strict-validation-slopes", "residual-slopes", "residual-strict-slopes",
    "residual-clipped-slopes", "capped-slopes",
)


#: The push studies, checked against the bar "the held-out success at least Raibert's".
PUSH_STUDIES = ("pushes", "pushes-5", "pushes-8", "pushes-10-fast", "residual-pushes-10-fast")
#: Issue 8's tasks (random slopes, pushes, speed commands), checked against the bar "the learned
#: greedy end position rises with the hip speed over the visited states".
TASK_STUDIES = (
    *SLOPE_STUDIES, *PUSH_STUDIES, "speed-commands", "speed-commands-q0", "residual-speed-commands",
)  # fmt: skip
#: The issue's seeds per bar.
MIN_SEEDS = 10


def _push_verdict(rate: float, raibert: float) -> str:
    """The push bar: the learned median at least Raibert's; vacuous when both are 0."""
    if rate < raibert:
        return "no"
    if raibert == 0:
        return "only as 0 >= 0" if rate == 0 else "yes, but Raibert's rule walks none"
    return "yes"


def _slope_verdicts(runs: Path) -> list[str]:
    """Per task study and variant: the fitted greedy slope of every seed. Met if it is > 0 on
    every seed, every seed learned, and there are the issue's 10 seeds at least."""
    lines = []
    for protocol in TASK_STUDIES:
        path = runs / protocol / "summary.json"
        if not path.exists():
            continue
        summary = read_json(path)
        for v in summary["variants"]:
            slopes = v.get("greedy_slope_s")
            if not slopes:
                continue
            per_seed = ", ".join(
                f"{seed}: " + ("-" if x is None else f"{x:+.3f}")
                for seed, x in zip(summary["seeds"], slopes, strict=True)
            )
            rising = sum(1 for x in slopes if x is not None and x > FLAT_SLOPE_S)
            learned = sum(1 for t in v["trials_to_success"] if t is not None)
            met = rising == len(slopes) == learned and len(slopes) >= MIN_SEEDS
            residual = _correction_slopes(summary["seeds"], v)
            partial = _partial_slopes(summary["seeds"], v)
            verdict = _slope_met(met, v)
            if partial is not None:
                verdict = _partial_met(summary["seeds"], v, learned)
            lines.append(
                "| the learned greedy end position rises with the hip speed over the visited "
                f"states (a fitted slope > 0 on every seed; {MIN_SEEDS} seeds, each learned): "
                f"*{protocol}, {v['label']}*{residual[0]}{partial[0] if partial else ''} "
                f"| {rising} of {len(slopes)} > 0, "
                f"{learned} of {len(slopes)} learned (s, per seed {per_seed}){residual[1]}"
                f"{partial[1] if partial else ''} | {verdict} |"
            )
    return lines


#: Why a speed-command study's slope bar judges the partial slope (one sentence).
PARTIAL_SLOPE_REASON = (
    "with the command in the state the bar judges the partial slope b of the fit "
    "end = a + b v + c v_d, the rise with the hip speed at a fixed command, because the hip "
    "speed follows the command across trials and a sensible placement falls with the command "
    "(Raibert's rule: b = T_st / 2 + k = 0.4 s, c = -k), and the pooled slope is b plus c "
    "times the regression of the command on the speed"
)


def _partial_slopes(seeds: list, variant: dict) -> tuple[str, str] | None:
    """A speed-command variant's (``greedy_partial_slope_s``) words for its slope row: why the
    partial slope is judged, and its slopes per seed (n/a where the seed's agent was not kept,
    ``greedy_partial_slope_unavailable_seeds``); None for any other variant."""
    parts = variant.get("greedy_partial_slope_s")
    if parts is None:
        return None
    missing, measured, rising = _partial_counts(seeds, variant)
    cells = [
        f"{seed}: " + ("n/a" if seed in missing else "-" if x is None else f"{x:+.3f}")
        for seed, x in zip(seeds, parts, strict=True)
    ]
    not_kept = (
        "; n/a: the seed's agent was not kept, so its partial slope cannot be computed "
        "(`biped sweep` records it in new runs)"
        if missing
        else ""
    )
    counted = f"{rising} of {len(measured)} computed > 0" if measured else "none computed"
    return (
        f" ({PARTIAL_SLOPE_REASON}; the pooled slope is shown first)",
        f"; the partial slope at a fixed command (judged): {counted} "
        f"(s, per seed {', '.join(cells)}{not_kept})",
    )


def _partial_counts(seeds: list, variant: dict) -> tuple[set, list, int]:
    """A speed-command variant's seeds whose agent was not kept, the partial slopes of the
    others (None where a fit had none), and how many of those rise (> 0)."""
    missing = set(variant.get("greedy_partial_slope_unavailable_seeds") or ())
    parts = variant["greedy_partial_slope_s"]
    measured = [x for seed, x in zip(seeds, parts, strict=True) if seed not in missing]
    return missing, measured, sum(1 for x in measured if x is not None and x > FLAT_SLOPE_S)


def _partial_met(seeds: list, variant: dict, learned: int) -> str:
    """The slope bar judged by the partial slope: > 0 on every one of at least the issue's 10
    seeds, each learned; "not shown" while seeds lack it and none that has it fails."""
    parts = variant["greedy_partial_slope_s"]
    missing, measured, rising = _partial_counts(seeds, variant)
    if learned < len(parts) or rising < len(measured) or len(parts) < MIN_SEEDS:
        return "no"
    if missing:
        return (
            f"not shown: the partial slope of {len(measured)} of {len(parts)} seeds (the "
            "others' agents not kept)"
        )
    own = variant.get("greedy_correction_partial_slope_s")
    if not own:
        return "yes"
    if all(x is not None and x > FLAT_SLOPE_S for x in own):
        return "yes (the correction alone too)"
    return "yes by Raibert's term; the correction alone: no"


def _action_word(variant: dict) -> str:
    """What a residual variant's action is: "the cap" (``action_base`` "raibert-capped", its
    greedy cap's slope in ``greedy_correction_slope_s``) or "the correction"."""
    capped = variant.get("config", {}).get("action_base") == "raibert-capped"
    return "the cap" if capped else "the correction"


def _slope_met(met: bool, variant: dict) -> str:
    """The slope bar's verdict; a residual variant's says whether its correction rises too."""
    parts = variant.get("greedy_correction_slope_s")
    if not met or not parts:
        return "yes" if met else "no"
    word = _action_word(variant)
    if all(x is not None and x > FLAT_SLOPE_S for x in parts):
        return f"yes ({word} alone too)"
    return f"yes by Raibert's term; {word} alone: no"


def _correction_slopes(seeds: list, variant: dict) -> tuple[str, str]:
    """A residual variant's (``greedy_correction_slope_s``) words for its slope row: what the
    row's slope is, and the correction's own slopes; ("", "") for any other."""
    parts = variant.get("greedy_correction_slope_s")
    if not parts or all(x is None for x in parts):
        return "", ""
    per_seed = ", ".join(
        f"{seed}: " + ("-" if x is None else f"{x:+.3f}")
        for seed, x in zip(seeds, parts, strict=True)
    )
    rising = sum(1 for x in parts if x is not None and x > FLAT_SLOPE_S)
    if _action_word(variant) == "the cap":
        return (
            " (the row's slope is the total end position's, Raibert's rule clipped to the "
            "greedy cap: the rule alone supplies T_st / 2 + k = 0.4 s where no cap clips it; "
            "the summed speed error, a history, is left out of the fit)",
            f"; the cap alone: {rising} of {len(parts)} > 0 ({per_seed})",
        )
    own = variant.get("greedy_correction_partial_slope_s")
    own_text = ""
    if own:
        own_seeds = ", ".join(
            f"{seed}: " + ("-" if x is None else f"{x:+.3f}")
            for seed, x in zip(seeds, own, strict=True)
        )
        own_rising = sum(1 for x in own if x is not None and x > FLAT_SLOPE_S)
        own_text = (
            f"; the correction alone at a fixed command (its partial slope): {own_rising} of "
            f"{len(own)} > 0 ({own_seeds})"
        )
    return (
        " (the row's slope is the total end position's, Raibert's rule plus the correction: "
        "the rule alone supplies T_st / 2 + k = 0.4 s where the reach does not clip it; the "
        "summed speed error, a history, is left out of the fit)",
        f"; the correction alone: {rising} of {len(parts)} > 0 ({per_seed}){own_text}",
    )


def _nine_of_ten(s: dict) -> str:
    """The bar "9 of 10 seeds within 200 trials", or why it is not shown."""
    if s["successes"] >= 9:
        return "yes"
    if s["successes"] + 10 - s["runs"] >= 9:
        return f"not shown: {s['runs']} of the 10 seeds run"
    return "no"


#: Files beside a slope study's summary: its frozen agents and baselines on 100 held-out
#: terrains, one at a time (session s25 on; ``policies``: name -> ``success_rate``,
#: ``episodes``, ``rows``; ``variant``: the label of the agents' variant, the study's first
#: when absent).
HUNDRED_TERRAIN_FILES = "heldout-100*.json"
#: What the baselines of those files are.
HUNDRED_TERRAIN_BASELINES = {
    "raibert": "Raibert's rule",
    "capture-point": "the capture point",
    "hand": "the hand rule (the preset's reach 0.23 m below 1.1 m/s hip speed, 0.25 m above)",
}


def _hundred_terrains(runs: Path, protocol: str, summary: dict) -> tuple[list, dict, set]:
    """A study's 100-terrain files (:data:`HUNDRED_TERRAIN_FILES`): (variant label, seeds,
    rates, trials to success, baselines) per file with agents, the baselines' rates by name
    (the first file's), and the episode counts. An agent's trials are its file's
    (``trials_to_success``, None: not learned within the trial limit), else its variant's in
    the summary, else unknown (absent). A variant's baselines are the first file's, each
    replaced by its own file's where that file walked it again (with the variant's code), and
    those walked again."""
    variants, baselines, episodes = [], {}, set()
    summary_trials = {  # an older summary without its seeds: unknown
        v["label"]: dict(zip(summary["seeds"], v["trials_to_success"], strict=True))
        for v in summary["variants"]
        if "seeds" in summary
    }
    # The study's own agents' file (``heldout-100.json``) first, then the variants' by name.
    paths = sorted(
        (runs / protocol).glob(HUNDRED_TERRAIN_FILES),
        key=lambda p: (p.stem != "heldout-100", p.name),
    )
    for path in paths:
        data = read_json(path)
        label = data.get("variant", summary["variants"][0]["label"])
        agents = sorted(
            (int(name.split(":")[1]), p)
            for name, p in data["policies"].items()
            if name.startswith("agent:")
        )
        if agents:
            known = summary_trials.get(label, {})
            trials = {
                s: p["trials_to_success"] if "trials_to_success" in p else known.get(s, "?")
                for s, p in agents
            }
            seeds = [s for s, _ in agents]
            own = {  # baselines an earlier file walked too: walked again with these agents
                name: p["success_rate"]
                for name, p in data["policies"].items()
                if not name.startswith("agent:") and name in baselines
            }
            variants.append((label, seeds, [p["success_rate"] for _, p in agents], trials, own))
        for name, p in data["policies"].items():
            episodes.add(p["episodes"])
            if not name.startswith("agent:"):
                baselines.setdefault(name, p["success_rate"])
    variants = [(*v[:4], {**baselines, **v[4]}, v[4]) for v in variants]
    return variants, baselines, episodes


def _hundred_terrain_lines(runs: Path, protocol: str, summary: dict) -> list[str]:
    """The frozen agents of each variant and the baselines on the same 100 held-out terrains;
    a variant of fewer than the issue's seeds is a pilot (no median)."""
    variants, baselines, episodes = _hundred_terrains(runs, protocol, summary)
    if not variants:
        return []
    n = "/".join(str(e) for e in sorted(episodes))
    lines = [
        f"On {n} held-out terrains (episodes 0..{max(episodes) - 1} of evaluation seed 0, one at "
        "a time: a less noisy measure than 20), every agent and baseline on the same terrains; "
        "per seed: trials to the stopping rule (never: not within the trial limit) / the frozen "
        "agent's success:",
        "",
        "| policy | per seed | median |",
        "|---|---|---|",
    ]
    again = []
    for label, seeds, rates, trials, _, own in variants:
        again += [(label, name, rate) for name, rate in own.items()]
        cells = ", ".join(
            f"{s}: {'never' if trials[s] is None else trials[s]} / {_rate(r)}"
            for s, r in zip(seeds, rates, strict=True)
        )
        median = (
            _rate(statistics.median(rates))
            if len(rates) >= MIN_SEEDS
            else f"pilot, {len(rates)} seed{'s' if len(rates) > 1 else ''}"
        )
        lines.append(f"| frozen agents, *{label}* | {cells} | {median} |")
    for name, rate in baselines.items():
        what = HUNDRED_TERRAIN_BASELINES.get(name, f"`{name}`")
        lines.append(f"| {what} | | {_rate(rate)} |")
    for label, name, rate in again:
        what = HUNDRED_TERRAIN_BASELINES.get(name, f"`{name}`")
        lines.append(f"| {what}, walked again with *{label}*'s agents | | {_rate(rate)} |")
    return [*lines, ""]


def _held_out_verdict(rate: float, runs: int) -> str:
    """The slopes' held-out bar: a median of at least 0.80 over the issue's 10 seeds."""
    if rate < 0.8:
        return "no"
    return "yes" if runs >= MIN_SEEDS else f"not shown: {runs} of the {MIN_SEEDS} seeds run"


def _capped_slopes_bar(variant: str, how: str) -> tuple:
    """The learning bar's row of a *capped-slopes* variant: its key (the study and the label
    ``"Raibert with a learned reach cap, speed reward, " + variant``), its text (the study's
    words, then ``how`` it differs and learning ended) and its test."""
    return (
        ("capped-slopes", f"Raibert with a learned reach cap, speed reward, {variant}"),
        "random slopes up to 0.1 rad, no ankle control: 9 of 10 seeds within 200 trials "
        "(*capped-slopes*, a learned reach cap on Raibert's end position, the speed reward, "
        f"{how})",
        _nine_of_ten,
    )


def _verdicts(runs: Path) -> list[str]:
    """The issue's bars, each checked against the runs that exist."""
    found = {}
    held_out = {}
    for protocol in (*PROTOCOLS, *STUDIES):
        path = runs / protocol / "summary.json"
        if path.exists():
            for v in read_json(path)["variants"]:
                found[(protocol, v["label"])] = v["statistics"]
                if "held_out" in v:
                    held_out[(protocol, v["label"])] = {
                        "median": v["held_out"]["success_rate_median"],
                        "runs": len(v["held_out"]["success_rate"]),
                        "raibert": v["baselines"]["raibert"]["success_rate"],
                        "capture_point": v["baselines"]["capture_point"]["success_rate"],
                        "best_constant": v["baselines"]["best_constant"]["success_rate"],
                        "episodes": v["held_out"]["episodes"],
                        "seed": v["held_out"]["seed"],
                    }
    bars = [
        (
            ("ankle", "ankle control"),
            "fixed start, ankle control: median <= 30, every seed <= 60",
            lambda s: s["trials_median"] <= 30 and s["trials_max"] <= 60,
        ),
        (
            ("random-start", "random start"),
            "random start: every seed within 120 trials",
            lambda s: s["trials_max"] <= 120,
        ),
        (
            ("generality", "heavy legs x3, 15 % longer"),
            "the heavy-legged biped: every seed learns",
            lambda s: s["successes"] == s["runs"],
        ),
        (
            ("terrain-knowledge-slopes", "local slope"),
            "random slopes up to 0.1 rad, no ankle control: 9 of 10 seeds within 200 trials",
            lambda s: s["successes"] >= 0.9 * s["runs"],
        ),
        (
            ("speed-tiles-slopes", "speed tiles 0.6 m/s, 5 validation courses, 4 needed"),
            "random slopes up to 0.1 rad, no ankle control: 9 of 10 seeds within 200 trials "
            "(*speed-tiles-slopes*, learning ended by the validation courses)",
            lambda s: s["successes"] >= 0.9 * s["runs"],
        ),
        (
            ("speed-reward-slopes", "speed reward w 0.1, Q0 -0.3"),
            "random slopes up to 0.1 rad, no ankle control: 9 of 10 seeds within 200 trials "
            "(*speed-reward-slopes*, the speed reward, learning ended by the validation courses)",
            _nine_of_ten,
        ),
        (
            ("strict-validation-slopes", "speed reward, 10 validation courses, 9 needed"),
            "random slopes up to 0.1 rad, no ankle control: 9 of 10 seeds within 200 trials "
            "(*strict-validation-slopes*, the speed reward, learning ended by 9 of 10 "
            "validation courses)",
            _nine_of_ten,
        ),
        (
            ("residual-slopes",
             "Raibert + correction, speed reward, 5 validation courses, 4 needed"),
            "random slopes up to 0.1 rad, no ankle control: 9 of 10 seeds within 200 trials "
            "(*residual-slopes*, a learned correction of Raibert's end position, the speed "
            "reward, learning ended by 4 of 5 validation courses)",
            _nine_of_ten,
        ),
        (
            ("residual-strict-slopes",
             "Raibert + correction, speed reward, 10 validation courses, 9 needed"),
            "random slopes up to 0.1 rad, no ankle control: 9 of 10 seeds within 200 trials "
            "(*residual-strict-slopes*, a learned correction of Raibert's end position, the "
            "speed reward, learning ended by 9 of 10 validation courses)",
            _nine_of_ten,
        ),
        (
            ("residual-clipped-slopes",
             "clipped Raibert + correction, speed reward, 5 validation courses, 4 needed"),
            "random slopes up to 0.1 rad, no ankle control: 9 of 10 seeds within 200 trials "
            "(*residual-clipped-slopes*, a learned correction of Raibert's end position after "
            "the preset's clip, the speed reward, learning ended by 4 of 5 validation courses)",
            _nine_of_ten,
        ),
        *(
            _capped_slopes_bar(variant, how)
            for variant, how in (
                ("5 validation courses, 4 needed", "learning ended by 4 of 5 validation courses"),
                ("10 in a row, 4 of 5",
                 "learning ended by ten trials in a row that walk 100 s and then 4 of 5 "
                 "validation courses"),
                ("10 in a row, 4 of 5, trace decay 0.9",
                 "trace decay 0.9, learning ended by ten trials in a row that walk 100 s and "
                 "then 4 of 5 validation courses"),
                ("5 in a row, 4 of 5, trace decay 0.9",
                 "trace decay 0.9, learning ended by five trials in a row that walk 100 s and "
                 "then 4 of 5 validation courses"),
                ("5 in a row, 8 of 10, trace decay 0.9",
                 "trace decay 0.9, learning ended by five trials in a row that walk 100 s and "
                 "then 8 of 10 validation courses"),
                ("10 in a row, no validation",
                 "learning ended by ten trials in a row that walk 100 s"),
            )
        ),
    ]  # fmt: skip
    lines = ["## Against the bars", "", "| bar | measured | met |", "|---|---|---|"]
    for key, text, test in bars:
        if key in found:
            s = found[key]
            measured = (
                f"median {_number(s['trials_median'], 1)}, worst {_number(s['trials_max'])}, "
                f"{s['successes']}/{s['runs']} succeeded"
            )
            verdict = test(s)
            met = verdict if isinstance(verdict, str) else ("yes" if verdict else "no")
            lines.append(f"| {text} | {measured} | {met} |")
    slope_bar = (
        "random slopes up to 0.1 rad, no ankle control: the frozen policies walk 100 s on at "
        "least 80 % of held-out terrains (median over seeds)"
    )
    for key in held_out:
        slopes = key[0] in SLOPE_STUDIES
        if slopes and key[1] != "no terrain knowledge":
            rate = held_out[key]["median"]
            lines.append(
                f"| {slope_bar}: *{key[0]}, {key[1]}* | median {_rate(rate)} over "
                f"{held_out[key]['runs']} seeds (Raibert {_rate(held_out[key]['raibert'])}, "
                f"capture point {_rate(held_out[key]['capture_point'])}, best constant "
                f"{_rate(held_out[key]['best_constant'])}) "
                f"| {_held_out_verdict(rate, held_out[key]['runs'])} |"
            )
    for protocol in SLOPE_STUDIES:
        path = runs / protocol / "summary.json"
        if not path.exists():
            continue
        variants, _, episodes = _hundred_terrains(runs, protocol, read_json(path))
        for label, _, rates, _, baselines, _ in variants:
            if len(rates) < MIN_SEEDS:  # a pilot: in the study's table, not against the bar
                continue
            others = ", ".join(
                f"{HUNDRED_TERRAIN_BASELINES.get(name, name)} {_rate(rate)}"
                for name, rate in baselines.items()
            )
            rate = statistics.median(rates)
            below = ", below a baseline" if any(r > rate for r in baselines.values()) else ""
            lines.append(
                f"| {slope_bar}, on {max(episodes)} held-out terrains: *{protocol}, {label}* "
                f"| median {_rate(rate)} over {len(rates)} seeds ({others}) "
                f"| {_held_out_verdict(rate, len(rates))}{below} |"
            )
    for key in held_out:
        if key[0] in PUSH_STUDIES:
            rate, raibert = held_out[key]["median"], held_out[key]["raibert"]
            lines.append(
                f"| {key[1]}, ankle control: the frozen policies' held-out success "
                f"(median over seeds) at least Raibert's (*{key[0]}*) | {_rate(rate)} over "
                f"{held_out[key]['runs']} seeds, Raibert {_rate(raibert)} "
                f"| {_push_verdict(rate, raibert)} |"
            )
    lines += _slope_verdicts(runs)
    lines += _m2_verdicts(runs, found)
    lines += _terrain_verdicts(runs, found, held_out)
    for study in SPEED_STUDIES:
        tracking = runs / study / SPEED_TRACKING_FILE
        if not tracking.exists():
            continue
        result = read_json(tracking)
        rows, met = [], True
        for v, row in result["by_command"].items():
            n = len(row["agents"])
            met = met and 2 * row["within"] >= n
            raibert = row["raibert"]
            within = "" if tracks(raibert, float(v)) else ", not within"
            rule = f"{raibert['mean_speed_mps']:.2f}{within}"
            rows.append(
                f"{v} m/s: {row['within']}/{n} (median {row['median_speed_mps']:.2f}; "
                f"Raibert's rule {rule})"
            )
        which = "" if study == "speed-commands" else f": *{study}, {result['variant']}*"
        rows += _held_out_speed_text(runs, study, result["variant"])
        lines.append(
            "| speed commands 0.3..0.9 m/s: the learned policy's mean speed within 0.1 m/s of the "
            "command at 0.3, 0.6 and 0.9 m/s (seeds whose agent walks 100 s within it; met if "
            f"at least half at each){which} "
            f"| {'; '.join(rows)} | {'yes' if met else 'no'} |"
        )
    return [*lines, ""]


def _held_out_speed_text(runs: Path, study: str, label: str) -> list[str]:
    """The speed bar's note of a study's held-out walks (commands changing within each walk):
    success and speed error of the frozen agents, medians over seeds, beside Raibert's."""
    path = runs / study / "summary.json"
    if not path.exists():
        return []
    variant = next((v for v in read_json(path)["variants"] if v["label"] == label), None)
    if variant is None or "mean_speed_error_mps" not in variant.get("held_out", {}):
        return []
    held, raibert = variant["held_out"], variant["baselines"]["raibert"]
    return [
        f"held out ({held['episodes']} episodes, commands changing within each walk): success "
        f"median {_rate(held['success_rate_median'])}, speed error median "
        f"{_speed_error(held['mean_speed_error_mps_median'])} m/s (Raibert "
        f"{_rate(raibert['success_rate'])}, {_speed_error(raibert.get('mean_speed_error_mps'))} "
        "m/s)"
    ]


#: Issue 10's learning bars for M2: (study, variant), the bar, its test on the statistics.
M2_LEARNING_BARS = (
    (
        ("m2-planes", "both"),
        "M2, both planes (two agents), fixed start: median <= 50 trials, every seed within 150",
        lambda s: s["trials_median"] <= 50 and s["trials_max"] <= 150,
    ),
    (
        ("m2-random-start", "random start"),
        "M2, both planes, random start: every seed within 200 trials",
        lambda s: s["trials_max"] <= 200,
    ),
)

#: What makes two M2 held-out files walk the same episodes (with their seed and count): the
#: robot's parameters and the ankle's control too, or the generality study's wide-footed M2
#: would be shown M2's baselines.
_M2_EPISODE_FIELDS = (
    "random_start",
    "success_walk_s",
    "lateral_pushes_max_ns",
    "robot",
    "robot_params",
    "ankle_control",
    "terrain",
    "controller_terrain_knowledge",
)
#: M2's studies on terrain (issue 12), whose held-out courses are not issue 10's episodes.
M2_TERRAIN_STUDIES = ("m2-terrain-slopes", "m2-terrain-stairs")


def _same_episodes(a: dict, b: dict) -> bool:
    return (a["episodes"], a["seed"]) == (b["episodes"], b["seed"]) and same_config_fields(
        a["config"], b["config"], _M2_EPISODE_FIELDS
    )


def _m2_baselines_on(h: dict, files: dict[tuple[str, str], dict]) -> dict[str, dict]:
    """The baselines walked on ``h``'s episodes, in any M2 held-out file (the same episodes:
    the same seed, count, start, length and pushes)."""
    pooled = {}
    for other in files.values():
        if _same_episodes(h, other):
            pooled.update(other["baselines"])
    return pooled


def _m2_verdicts(runs: Path, found: dict) -> list[str]:
    """Issue 10's bars: M2's trials to 100 s, and its frozen agents on 20 held-out random
    starts of 100 s with sideways pushes up to 5 N s, against the best baseline there."""
    lines = []
    for key, text, test in M2_LEARNING_BARS:
        if key in found:
            s = found[key]
            measured = (
                f"median {_number(s['trials_median'], 1)}, worst {_number(s['trials_max'])}, "
                f"{s['successes']}/{s['runs']} succeeded"
            )
            lines.append(f"| {text} | {measured} | {'yes' if test(s) else 'no'} |")
    files = _m2_variant_files(runs, HELD_OUT_FILE)
    for (protocol, label), h in files.items():
        if protocol in M2_TERRAIN_STUDIES:
            continue  # issue 12's bar, in _terrain_verdicts
        c = h["config"]
        full = (
            h["episodes"] >= 20
            and c["success_walk_s"] >= 100.0
            and c["random_start"]
            and c["lateral_pushes_max_ns"] >= 5.0
        )
        pooled = _m2_baselines_on(h, files)
        if not pooled:
            continue
        best = max(pooled, key=lambda n: (pooled[n]["success_rate"], pooled[n]["mean_walk_s"]))
        rate, best_rate = h["success_rate_median"], pooled[best]["success_rate"]
        size = (
            f"{h['episodes']} held-out random starts of {_number(c['success_walk_s'])} s"
            if c["random_start"]
            else f"{h['episodes']} held-out episodes from the fixed start"
        )
        met = rate >= 0.8 and rate >= best_rate
        lines.append(
            "| M2: the frozen greedy agents walk 100 s on at least 80 % of 20 held-out random "
            "starts with sideways pushes up to 5 N s (median over seeds), and at least as often "
            f"as the best baseline: *{protocol}, {label}* | median {_rate(rate)} over "
            f"{len(h['agents'])} seeds on {size}, evaluation seed {h['seed']} (best baseline "
            f"`{best}` {_rate(best_rate)} of {len(pooled)} walked) "
            f"| {('yes' if met else 'no') if full else 'not at full size'} |"
        )
    return lines


#: Issue 12's terrain studies, each with what its bar asks.
TERRAIN_BARS = {
    "terrain-slopes": "Spring Flamingo on random slopes up to 0.15 rad",
    "terrain-stairs": "Spring Flamingo on stairs (rises 3 to 8 cm, treads 0.25 to 0.4 m)",
    "terrain-stairs-q0": "Spring Flamingo on stairs (rises 3 to 8 cm, treads 0.25 to 0.4 m)",
    "terrain-stairs-validation": (
        "Spring Flamingo on stairs (rises 3 to 8 cm, treads 0.25 to 0.4 m)"
    ),
}

#: Studies whose held-out success the page also gives seed by seed.
PER_SEED_STUDIES = ("terrain-stairs", "terrain-stairs-q0", "terrain-stairs-validation")


#: Issue 12's studies that learn from zero knowledge and from a flat-ground agent, each with
#: its ground: does the flat agent save trials there.
INIT_AGENT_BARS = {
    "init-agent-slopes": "0.15 rad slopes",
    "m2-terrain-slopes": "M2's random slopes up to 0.1 rad (the tick knowing the local slope)",
}


def _m2_terrain_verdicts(runs: Path) -> list[str]:
    """Issue 12's bar for M2: the frozen agents of ``m2-terrain-slopes`` on held-out random
    slopes and of ``m2-terrain-stairs`` on held-out 3 cm stairs (median over the seeds)
    beside the baselines on the same courses; each not run where its study's files are
    missing."""
    bar = (
        "M2 on random slopes up to 0.1 rad and on 3 cm stairs: the learned policies walk 100 s "
        "on at least 80 % of held-out courses"
    )
    files = _m2_variant_files(runs, HELD_OUT_FILE)
    lines = []
    terrains = {"m2-terrain-slopes": "random slopes", "m2-terrain-stairs": "3 cm stairs"}
    for (protocol, label), h in files.items():
        if protocol not in M2_TERRAIN_STUDIES:
            continue
        pooled = _m2_baselines_on(h, files)
        rates = ", ".join(f"`{n}` {_rate(b['success_rate'])}" for n, b in sorted(pooled.items()))
        best = max((b["success_rate"] for b in pooled.values()), default=0.0)
        rate = h["success_rate_median"]
        lines.append(
            f"| {bar}: *{terrains[protocol]}, {label}* | median {_rate(rate)} over "
            f"{len(h['agents'])} "
            f"seeds on {h['episodes']} held-out courses, evaluation seed {h['seed']} "
            f"({rates or 'no baseline walked'}) | {_held_out_verdict(rate, len(h['agents']))}"
            f"{'' if rate >= best else ', below a baseline'} |"
        )
    if not any(p == "m2-terrain-slopes" for p, _ in files):
        lines.append(f"| {bar}: *random slopes* | not run | - |")
    if any(p == "m2-terrain-stairs" for p, _ in files):
        return lines
    lines.append(
        f"| {bar}: *3 cm stairs* | not run (M2's Raibert placement, `next-step`, walks 3 cm "
        "stairs with its stair footholds and the swing leg's inertia fed forward: 5 and 7 of "
        "two sets of 10 drawn courses up (treads 0.25-0.4 m) and 8 of 10 down for 100 s, and "
        "under 19 s on 5 and 8 cm rises; docs/turkey-walking-3d.md) | - |"
    )
    return lines


def _terrain_verdicts(runs: Path, found: dict, held_out: dict) -> list[str]:
    """Issue 12's bars: the learned policies walk 100 s on at least 80 % of held-out courses
    (median over seeds), beside the baselines on the same courses; and what a flat agent saves.
    A study that has not been run is listed as not run."""
    lines = []
    for study, text in TERRAIN_BARS.items():
        bar = f"{text}: the learned policies walk 100 s on at least 80 % of held-out courses"
        keys = [key for key in held_out if key[0] == study]
        if not keys:
            lines.append(f"| {bar} | not run | - |")
        for key in keys:
            h = held_out[key]
            best = max(h["raibert"], h["capture_point"], h["best_constant"])
            lines.append(
                f"| {bar}: *{key[1]}* | median {_rate(h['median'])} over {h['runs']} seeds on "
                f"{h['episodes']} held-out courses, evaluation seed {h['seed']} "
                f"(Raibert {_rate(h['raibert'])}, capture point {_rate(h['capture_point'])}, best "
                f"constant {_rate(h['best_constant'])}) | {'yes' if h['median'] >= 0.8 else 'no'}"
                f"{'' if h['median'] >= best else ', below a baseline'} |"
            )
    lines += _m2_terrain_verdicts(runs)
    for study, ground in INIT_AGENT_BARS.items():
        zero = found.get((study, "from zero knowledge"))
        flat = found.get((study, "from the flat agent"))
        bar = f"learning from the flat agent (`--init-agent`) needs fewer trials on {ground}"
        if zero is None or flat is None:
            lines.append(f"| {bar} | not run | - |")
            continue
        saved = flat["trials_median"] < zero["trials_median"]
        lines.append(
            f"| {bar} | median {_number(flat['trials_median'], 1)} trials (worst "
            f"{_number(flat['trials_max'])}) against {_number(zero['trials_median'], 1)} "
            f"(worst {_number(zero['trials_max'])}) from zero knowledge, {flat['runs']} seeds "
            f"| {'yes' if saved else 'no'} |"
        )
    return lines


def _speed_tracking_lines(runs: Path, study: str = "speed-commands") -> list[str]:
    """A speed-command study's agents and baselines walking at each command held."""
    path = runs / study / SPEED_TRACKING_FILE
    if not path.exists():
        return []
    result = read_json(path)
    option = "" if study == "speed-commands" else f" --study {study}"
    has_constants = all("constants" in row for row in result["by_command"].values())
    key = "end_m"
    if has_constants and all("correction_m" in c for row in result["by_command"].values()
                             for c in row["constants"]):  # fmt: skip
        key = "correction_m"
    what = "corrections of Raibert's end position" if key == "correction_m" else "end positions"
    constants_header = f" constants walking 100 s within it ({what}) |" * has_constants
    lines = [
        "Each seed's final agent, frozen, and the baselines walk from the fixed start with one "
        "command held for the whole walk (`python -m biped.experiments.speed_tracking "
        f"RUNS_DIR{option}`): mean speed, distance over time, the start at 0.4 m/s included; "
        "a walk that "
        "falls counts with the distance it made, and an agent tracks the command only if it "
        "walks the whole 100 s within the tolerance. Nothing is random, so each is one walk.",
        "",
        "| command | agents: mean speed, median [min, max] | agents walking 100 s within "
        f"{result['tolerance_mps']:g} m/s | agents walking 100 s | Raibert | capture point |"
        + constants_header,
        "|---|---|---|---|---|---|" + "---|" * bool(constants_header),
    ]
    for v, row in result["by_command"].items():
        speeds = [a["mean_speed_mps"] for a in row["agents"]]
        walked = sum(1 for a in row["agents"] if a["success_rate"] == 1.0)

        def baseline(b: dict) -> str:
            fell = "" if b["success_rate"] == 1.0 else " (fell)"
            return f"{b['mean_speed_mps']:.2f} m/s{fell}"

        constants = ""
        if has_constants:
            tracking = [c for c in row["constants"] if tracks(c, float(v))]
            ends = ", ".join(f"{c[key]:+.2f}" if key == "correction_m" else f"{c[key]:.2f}"
                             for c in tracking) or "none"  # fmt: skip
            constants = f" {len(tracking)}/{len(row['constants'])} ({ends} m) |"
        lines.append(
            f"| {v} m/s | {row['median_speed_mps']:.2f} [{min(speeds):.2f}, {max(speeds):.2f}] "
            f"| {row['within']}/{len(speeds)} | {walked}/{len(speeds)} "
            f"| {baseline(row['raibert'])} | {baseline(row['capture_point'])} |{constants}"
        )
    return [*lines, ""]


def _slope_text(slopes: list) -> str:
    measured = [x for x in slopes if x is not None]
    if not measured:
        return "-"
    rising = sum(1 for x in measured if x > FLAT_SLOPE_S)
    return f"{statistics.median(measured):+.3f} ({rising} of {len(measured)} > 0)"


def _state_use(summaries: dict[str, dict]) -> list[str]:
    """Per variant: does the learned agent's greedy end position rise with the hip speed?"""
    rows = []
    for protocol, summary in summaries.items():
        for v in summary["variants"]:
            if "greedy_slope_s" not in v:
                continue
            q_max = [x for x in v["q_max_visited"] if x is not None]
            c = v.get("config", {})
            # A 3D robot's corrections are the agent's actions themselves: its slope is theirs.
            what = (
                " (the sagittal correction's slope: the rule under it, followed through the "
                "swing, is not in the fit)"
                if c.get("action_base", "none") != "none" and "learn_planes" in c
                else ""
            )
            rows.append(
                f"| {protocol} | {v['label']}{what} | {_slope_text(v['greedy_slope_s'])} "
                f"| {_number(max(q_max, default=None), 3)} |"
            )
            if any(x is not None for x in v.get("greedy_correction_slope_s") or ()):
                under = "under" if _action_word(v) == "the cap" else "plus"
                rows.append(
                    f"| {protocol} | {v['label']}: {_action_word(v)} alone (the row above: "
                    f"Raibert's rule {under} it) | {_slope_text(v['greedy_correction_slope_s'])} "
                    "| |"
                )
            if v.get("greedy_partial_slope_s") is not None:
                rows.append(_partial_state_use_row(protocol, summary, v))
            if any(x is not None for x in v.get("greedy_correction_partial_slope_s") or ()):
                rows.append(
                    f"| {protocol} | {v['label']}: the correction alone at a fixed command (its "
                    "partial slope; the row above it: Raibert's rule plus it) | "
                    f"{_slope_text(v['greedy_correction_partial_slope_s'])} | |"
                )
    if not rows:
        return []
    return [
        "## Does the learned agent use its state?",
        "",
        "Over the touchdown states each run visited, the least-squares slope of the final",
        "agent's greedy end position (ties averaged) against the hip speed, in m per m/s",
        "(`biped.experiments.state_use`): positive is the physically sensible direction, 0 a",
        "constant. Q max is the highest value at those states over all runs; no return",
        "exceeds 0. For M2 both are the sagittal agent's; a frontal or a joint agent has no",
        "end position of its own to fit (-), and its Q max is its own.",
        "",
        "| protocol | variant | slope (s): median (runs > 0) | Q max |",
        "|---|---|---|---|",
        *rows,
        "",
    ]


def _partial_state_use_row(protocol: str, summary: dict, variant: dict) -> str:
    """A speed-command variant's partial slope (at a fixed command) in the state-use table."""
    seeds = summary.get("seeds", range(len(variant["greedy_partial_slope_s"])))
    missing, measured, _ = _partial_counts(seeds, variant)
    kept = f"; {len(missing)} seeds' agents not kept" if missing else ""
    return (
        f"| {protocol} | {variant['label']}: the partial slope at a fixed command (b of "
        f"end = a + b v + c v_d{kept}) | {_slope_text(measured)} | |"
    )


#: A config key the runs made since issue 8's honest-learning fixes record (and older runs lack).
CURRENT_CONFIG_KEY = "speed_averaging_s"


def _stale_note(protocol: str, summary: dict) -> list[str]:
    """A warning under a table whose runs were made by the learning code before the fixes."""
    if all(CURRENT_CONFIG_KEY in v["config"] for v in summary["variants"]):
        return []
    return [
        "**Stale:** these runs were made by the learning code before issue 8's fixes (Q kept "
        "at or below 0, no blame before the first touchdown, the failure's speed the mean over "
        "0.1 s, six distinct start postures, lambda 0.5 by default); today's code learns "
        f"differently. `biped sweep --protocol {protocol} --out DIR` reruns them.",
        "",
    ]


def _no_evaluation_note(protocol: str) -> list[str]:
    return [
        "No held-out evaluation or baselines in these runs; "
        f"`biped sweep --protocol {protocol} --out DIR` (without `--no-evaluation`) adds them.",
        "",
    ]


def _notes(summary: dict) -> list[str]:
    lines = []
    ran = {v["label"] for v in summary["variants"]}
    missing = []
    if summary["protocol"] in M2_STUDIES:  # run a variant at a time (the planar: all at once)
        missing = [label for label, _ in protocol_variants(summary["protocol"]) if label not in ran]
    if missing:
        lines.append("Not run: " + ", ".join(f"*{label}*" for label in missing) + ".")
    runs = {v["label"]: v["statistics"]["runs"] for v in summary["variants"]}
    if len(set(runs.values())) > 1:
        lines.append(
            "The variants ran over different numbers of seeds (0..N-1 each): "
            + ", ".join(f"*{label}* {n}" for label, n in runs.items())
            + "; a variant's table rows are of its own seeds."
        )
    for v in summary["variants"]:
        if all(t == 1 for t in v["trials_to_success"]):
            lines.append(
                f"*{v['label']}*: every run walked 100 s at its first trial, so there was nothing "
                "to learn with this action set: every action of it walks."
            )
    return [*lines, ""] if lines else []


#: What was run of issue 12's studies, and when: the page says it under each one's table.
RUN_NOTES = {
    "pushes": "Seed 0 only. At 10 N s every baseline walks almost none of the held-out episodes, "
    "with the seed's speed window or one widened to -1..2 m/s: each of Raibert's failures "
    "follows a backward push of 4 to 10 N s, which stops the robot or tips it over backwards "
    "(`docs/results-data/pushes/push_levels.json`, docs/learning.md). The study *pushes-5* is "
    "the push study that tests the foot placement.",
    "pushes-8": "Run over seeds 0..2 only (CPU; seeds 3 and 4 of a longer run, cut short, "
    "learned in 41 and 4 trials, not held out), on the code of commit 0b95807. At 8 N s "
    "Raibert's rule and the capture point walk none of the held-out episodes and no constant "
    "walks every one (0.11 m: 0.45, 0.15 m: 0.40); constant dropping finds a constant that "
    "walks 100 s within 200 trials on 1 of 3 seeds, the learner on 3 of 3, and its frozen "
    "agents walk as many episodes as the best constant.",
    "pushes-10-fast": "Run over seeds 0..9 on the code of commit f173c71 (the third variant at "
    "8ee103a; `biped sweep --protocol "
    "pushes-10-fast --seeds 10 --workers 1`). Its task is chosen from the physics of "
    "docs/learning.md (Pushes: which level tests the foot placement): at the seed's 0.5 m/s "
    "and window no walk survives both a forward and a backward 10 N s push; with the window "
    "at -1..2 m/s the constant 0.03 m walks every episode and the rules none, at 1.0 m/s the "
    "constant 0.11 m every one; at 1.0 m/s and -1..1.8 m/s no constant walks every episode "
    "and the rules walk half (`docs/results-data/pushes-10-fast/push_levels.json`). The second "
    "and third variants' baselines are the first's, copied in the evaluation cache rather than "
    "walked again (no baseline reads the CMAC's tiles or the stopping rule: the same walks), and "
    "so is the second's constant dropping; the third's, held to three in a row, is its own.",
    "pushes-5": "Run over seeds 0..9 on the code of commit 0b95807. 5 N s is the largest "
    "push level at which Raibert's rule walks some held-out episodes (`python -m "
    "biped.experiments.push_levels`: 4 N s 0.80, 5 N s 0.30, 6 N s 0.05, batched). The "
    "learned agents are constants (greedy slopes 0 on 5 seeds, 2 of 10 above 0), as are the 4 "
    "constants that walk every episode.",
    "init-agent-slopes": "Run over seeds 0..9, learning only (`biped sweep --protocol "
    "init-agent-slopes --seeds 10 --no-evaluation`), at commit 763e274. The flat agent "
    "(`docs/results-data/agents/spring-flamingo-flat-seed0`, seed 0 of the defaults) took 3 "
    "trials on flat ground (103 s of walking) before: counted in, learning through it takes a "
    "median of 3 + 1 trials, as many as from zero knowledge; what it saves is the trials on the "
    "slopes, for every run that follows it. With the ankle control the flat agent already walks "
    "these slopes (by hand: 10 of 10 held-out courses of evaluation seed 1000).",
    "terrain-slopes": "Run over seeds 0..9, learning, the held-out evaluation and the baselines "
    "all afresh, one run at a time (`biped sweep --protocol terrain-slopes --seeds 10 --episodes "
    "20 --evaluation-seed 1 --workers 1`), on the code of commit f95977b. The 20 held-out "
    "episodes of evaluation seed 1 begin with the 10 of the earlier run over seeds 0..2 (session "
    "90d7656, the tick before caadf87), whose blind learning runs these repeat trial for trial; "
    "there the agents knowing the slope walked 0.80, 0.90, 1.00 of those 10 and Raibert and the "
    "capture point none, where today's tick gives those seeds 0.55, 0.55, 0.80 of the 20 and the "
    "rules 0.25 each. Raibert, the capture point and the constants are the task's placements "
    "(placement mode, swing time 0.35 s), blind in the blind variant, knowing the slope in the "
    "other.",
    "terrain-stairs": "Run over seeds 0..9, 10 held-out courses of evaluation seed 1 walked in "
    "lockstep on the batch simulator (`run_protocol('terrain-stairs', ..., max_workers=1, "
    "episodes=10, evaluation_seed=1, batch=32)`, four of the study's variants, one run after "
    "another, 23 min), on the code of commit 5a5f216 (session s23: the tick's stair path no "
    "longer skips a tread, keeps a foot carrying 1 N in the wrench and no longer holds a swing "
    "above its tread at the tread's far end; docs/turkey-walking.md). Raibert, the capture "
    "point and the constants are the task's placements (placement mode, swing time 0.35 s), "
    "the tick knowing the next step. On the tick before (commit 08fd4ac, session s22) the "
    "held-out medians were 0.05, 0.15, 0.55 and 0.65 (Raibert 0.30 up, 0.60 down; best "
    "constant 0.50 up, 0.90 down). Not rerun: the flights up and down (at 17179e9, seed 0, "
    "every learner and baseline walked none of 10 held-out courses); the stairs down with the "
    "learner's state blind. Which courses the tick can walk at all, by rise and tread, and "
    "why the learners fall short of the best constant: docs/learning.md.",
    "terrain-stairs-q0": "Run over seeds 0..9, the same 10 held-out courses of evaluation seed "
    "1 in lockstep on the batch simulator (`run_protocol('terrain-stairs-q0', ..., "
    "max_workers=1, episodes=10, evaluation_seed=1, batch=32)`, 14 min, seeds 0..2 of the first "
    "and third variants from the pilot), on the code of commit ed1ffb0 (the tick of 5a5f216); the "
    "baselines' walks are terrain-stairs' (its evaluation cache copied: no baseline reads Q0), "
    "constant dropping rerun. At Q0 = 0 (*terrain-stairs*) the medians were 0.60 and 0.45 up "
    "(knowing, blind) and 0.50 and 0.70 down: the pessimistic start lifts stairs down to 0.80 "
    "(no seed walks none; three did), still below Raibert (0.90) and the best constant (1.00); "
    "up it does not help, and the best constant (0.27 m, 0.80) beats every learner. Q0 = -1 "
    "(the failure's own value) never learned: a failed action no worse than an untried one. "
    "Down, residual actions (`action_base = \"raibert\"`, corrections -0.08..0.08 m every "
    "0.02 m on the `raibert` preset, clipped to -0.05..0.35 m; run after the others, on main "
    "at d01b812) do worse: 0.70, their zero correction itself 0.70 (the preset with its "
    "summed speed error, not the task's Raibert baseline, 0.90). "
    "Piloted over seeds 0..2 and not run on ten: up, three in a row (held out 0.1, 0.5, 0.5); up, "
    "residual actions (`action_base = \"raibert\"`, corrections -0.08..0.08 m: 0.5, 0.3, 0.5, "
    "its best constant correction 0.6); up, 5 validation courses, 4 needed (seed 0 not passed "
    "after 29 trials). docs/learning.md.",
    "terrain-stairs-validation": "Session s27, after s26's riser contact (51afdaf) and s27's "
    "feature-tracking contact (c82723b), which change every walk on stairs, and the tick's heel "
    "hold going up (313becc: without it Raibert's rule walked 0.20 of these courses up): "
    "the variants *up, speed reward, 10 in a row, 4 of 5* and its down twin run again over seeds "
    "0..9 on main at 1b49b7e (up, then down), learning one seed at a time under nice, then every "
    "frozen agent and baseline on "
    "the 20 held-out courses of evaluation seed 1 walked one at a time "
    "(`run_protocol('terrain-stairs-validation', ..., max_workers=1, episodes=20, "
    "evaluation_seed=1, variants=[LABEL], batch=1)`). The study's older variants (sessions s24 "
    "and s25, on the old height-field contact; docs/learning.md) are in "
    "summary-before-s26-riser.json beside this summary, with down-ten-in-a-row-s25.json, "
    "residual-down-seeds-0-4.json and s25-pilots.json, none of them on this page.",
    "speed-tiles-slopes": "Run over seeds 0..6 (of *validation-slopes*' 0..7, whose agents "
    "they are to be compared with seed for seed; seed 7's run was cut short: CPU was scarce, "
    "not the issue's ten), learning only, one run at a time on the shared machine (each seed's "
    "`run_learning`, what `biped sweep --protocol speed-tiles-slopes --seeds 7 "
    "--no-evaluation` runs), at commit 6243b4e. Each frozen "
    "agent then walked the 20 held-out episodes of evaluation seed 0 (`biped.tasks.evaluate."
    "evaluate`, one at a time, as the baselines did: in lockstep on the batch simulator the "
    "round-off changes some of these walks, and seeds 3 and 4 walked 0.75 and 0.15 there, not "
    "0.65 and 0.10), the episodes of the tables "
    "above; the baselines are *terrain-knowledge-slopes*' *local slope*'s (the same config but "
    "for the stopping rule and the tiles, which no baseline reads), constant dropping over "
    "seeds 0..6 of it and with the seed's stopping rule (no validation courses).",
    "speed-reward-slopes": "Run over seeds 0..9, "
    "learning only, one run at a time on the shared machine (each seed's `run_learning`, what "
    "`biped sweep --protocol speed-reward-slopes --no-evaluation` runs), at commit "
    "5f2e826 (the same code as 548500e, where it ran, before a rebase). Each frozen agent "
    "then walked the 20 held-out episodes of evaluation seed 0 one "
    "at a time (`biped evaluate RUN --batch 1`), the episodes of the tables above; the "
    "baselines are *terrain-knowledge-slopes*' *local slope*'s (the same task: no baseline "
    "reads the reward, the start, the tiles or the stopping rule), constant dropping over "
    "its ten seeds and with the seed's stopping rule. The variant from Q0 = 0 (seeds 0..2, "
    "screened) is in docs/learning.md.",
    "speed-commands": "Learning run over seeds 0..9 in session s24 on 241751a (`biped sweep "
    "--protocol speed-commands --seeds 10 --workers 1 --no-evaluation`); in s25 each frozen "
    "agent of those run directories and every baseline walked the 20 held-out episodes of "
    "evaluation seed 0, the episodes of *residual-speed-commands* (the commands drawn and "
    "changed within each walk as in learning), in lockstep on the batch simulator "
    "(`biped.experiments.baselines.variant_baselines(config, seeds, run_dirs, episodes=20, "
    "evaluation_seed=0, batch=20)`, an agent's walks those of `biped evaluate RUN_DIR --episodes "
    "20 --seed 0 --workers 1 --batch 20`), constant dropping over the ten seeds. Walked one at "
    "a time, as *residual-speed-commands* was, Raibert's speed error is 0.0385 m/s, not 0.0382, "
    "and the capture point's 0.0360, not 0.0359: the batch simulator's round-off changes these "
    "walks a little, no episode's success (of speed-commands-q0's ten agents, one at a time "
    "against in lockstep: the same success on every seed, the speed error the same to 1e-11 "
    "m/s on nine, 0.0413 against 0.0412 on seed 3). The baselines are speed-commands-q0's "
    "(the same task: no baseline reads Q0 or the stopping rule).",
    "speed-commands-q0": "Learning rerun over seeds 0..9 in session s24 on d0465ca (`biped "
    "sweep --protocol speed-commands-q0 --seeds 10 --workers 1 --no-evaluation`); its held-out "
    "evaluation and baselines were walked in s25 as *speed-commands*' (in lockstep, 20 "
    "episodes of evaluation seed 0, the episodes of *residual-speed-commands*; the same "
    "baselines).",
    "residual-speed-commands": "Run over seeds 0..9 on the code of 775f9b8 with the study "
    "added (9bec368 on main; `biped sweep "
    "--protocol residual-speed-commands --workers 1`: learning one run at a time, each frozen "
    "agent and every baseline on the 20 held-out episodes of evaluation seed 0, their commands "
    "drawn and changed within each walk as in learning, one at a time), then `python -m "
    "biped.experiments.speed_tracking RUNS_DIR --study residual-speed-commands`. Every run "
    "learned in 3 trials, the fewest its rule (three 100 s walks in a row) allows: the zero "
    "correction, Raibert's rule, never fails, and neither does any correction held every step "
    "(the base's summed speed error takes a constant correction back out). The agents are "
    "constant corrections or two of them (seed 0: +0.06 m at 143 of its 511 visited states, "
    "below about 0.8 m/s, 0 elsewhere; seeds 3, 4, 7, 8 one correction everywhere), so the "
    "total end position's partial slope is Raibert's 0.4 s less a little, and the "
    "correction's own is at most +0.016 s. Raibert's rule alone tracks every command within "
    "0.1 m/s (0.33, 0.62, 0.91 m/s). On the held-out episodes the mean per-step speed error "
    "|v_step - v_d| is Raibert's 0.0385 m/s, the agents' 0.0297 to 0.0482 (median 0.0349), the "
    "best correction held every step, +0.08 m, 0.0297 (the speed-error table below; measured "
    "one at a time on b07d1d7 by a script of the results data, since replaced by `biped "
    "evaluate`'s `mean_speed_error_mps`, the same quantity: it reproduces the script's value of "
    "speed-commands-q0's seeds 0 and 1 to 1e-16 m/s walked one at a time; docs/learning.md).",
    "residual-pushes-10-fast": "Run over seeds 0..9 on the code of commit ce8a1f7, learning one "
    "run at a time and each frozen agent and every baseline on the 20 held-out episodes of "
    "evaluation seed 0 one at a time (`run_protocol('residual-pushes-10-fast', ..., "
    "episodes=20, evaluation_seed=0, batch=1)`). Its counterpart without the base is "
    "*pushes-10-fast*'s *the same, speed tiles 0.6 m/s* (held out 0.45; its first variant "
    "0.80, its best constant, 0.19 m, 0.90). Five of the ten runs walked 100 s at their first "
    "trial and were never corrected: their agents are the zero correction everywhere (every Q "
    "tied, the middle action), Raibert's rule itself (0.55); the greedy correction's slope is 0 "
    "on those five. The constants are the corrections held every step (-0.08..0.08 m: 0.35, "
    "0.65, 0.55, 0.70, 0.55, 0.55, 0.45, 0.60, 0.50).",
    "capped-slopes": "Run over seeds 0..9 in session s25, learning one run at a time on the "
    "shared machine (`run_seeds(config, [seed], ..., max_workers=1)` seed by seed), then "
    "`run_protocol('capped-slopes', ..., episodes=20, evaluation_seed=0, batch=1)`: each frozen "
    "agent and every baseline walked the 20 held-out episodes of evaluation seed 0 one at a "
    "time, the episodes of *residual-slopes*. The constants are the 7 caps 0.19..0.31 m held "
    "every step (the cap 0.25 m is the preset, Raibert's row itself). The greedy correction's "
    "slope column is here the greedy cap's. On the same 20 terrains the hand rule of "
    "*residual-clipped-slopes*' ceiling (the reach 0.23 m below 1.1 m/s, 0.25 m above, a "
    "policy of this action set) walks 0.90, above every agent but seed 3's (0.95). On 100 "
    "held-out terrains (episodes 0..99 of evaluation seed 0, one at a time; "
    "`heldout-100.json` beside this summary, a less noisy measure than 20 terrains, where one "
    "policy's rate spans 0.40..0.70 under round-off) the agents walk 0.66, 0.46, 0.51, 0.87, "
    "0.59, 0.64, 0.62, 0.85, 0.84, 0.56 (median 0.63), Raibert 0.63, the capture point 0.70, "
    "the hand rule 0.72: Raibert ties the median agent, the capture point and the hand rule "
    "beat it. The second variant (*10 in a row, 4 of 5*, learning on until ten trials in a row "
    "walk 100 s, then the same validation) was learned in session s27 on main at 09a0ed8, one "
    "seed at a time under nice (`/tmp/s27-capped/seed.py`), with no 20-terrain evaluation: "
    "its frozen agents (a seed that never stops: its agent after 200 trials) walked only the "
    "100 terrains (`heldout-100-10-in-a-row-4-of-5.json`); s26's pilot of it did not "
    "reproduce (`s26-pilots.json`, docs/learning.md). The third (*..., trace decay 0.9*, the "
    "second with lambda 0.9) was learned the same way, seeds 0..6 in session s27 on main at "
    "1b49b7e (the worst seeds of the second variant, 6, 2, 1, first), seeds 7, 8, 9 in s28 on "
    "main at fc7779a (`heldout-100-10-in-a-row-4-of-5-trace-decay-0-9.json`). The fourth "
    "(*5 in a row, 4 of 5, trace decay 0.9*) in s28 on fc7779a, seeds 0..9 in order; each run "
    "is a prefix of the third's of its seed (the validation draws nothing from learning), and "
    "seeds 7 and 9, which stop in neither, have the third's agents bit for bit and its "
    "held-out rows (`heldout-100-5-in-a-row-4-of-5-trace-decay-0-9.json`). The fifth "
    "(*5 in a row, 8 of 10, trace decay 0.9*, validation courses 0..9) the same way, its "
    "held-out rows reused where its trials and agent are the third's or fourth's bit for bit "
    "(`heldout-100-5-in-a-row-8-of-10-trace-decay-0-9.json`).",
    "residual-clipped-slopes": "Run over seeds 0..9 in session s24, learning one run at a time "
    "on the shared machine (`run_seeds(config, [seed], ..., max_workers=1)` seed by seed), then "
    "`run_protocol('residual-clipped-slopes', ..., episodes=20, evaluation_seed=0, batch=1, "
    "variants=[its first])`: each frozen agent and every baseline walked the 20 held-out "
    "episodes of evaluation seed 0 one at a time, the episodes of *residual-slopes*. The "
    "constants are the 9 corrections of the clipped preset held every step (the zero "
    "correction is Raibert's row itself). Its second variant, Q0 = -1, was run on seed 0 only "
    "(never within 200 trials, held out 0.00) and is not in this summary. Why the base: a "
    "ceiling of hand policies on the same terrains (`ceiling.json` beside this summary, "
    "docs/learning.md): the preset with its reach cut to 0.23 m below 1.1 m/s walks 0.90 "
    "(0.80, 0.85, 0.60 and 0.75 with its rule shifted by +1e-4, -1e-4, +1e-7 and -1e-7 m: 0.78 "
    "on average; the preset 0.60, 0.40, 0.70, 0.45, 0.40), and with the base `raibert` no "
    "correction can express it (all end at 0.25 m from about 0.8 m/s); this base expresses it "
    "only roughly (-0.02 m after the clip at 0.8..1.1 m/s walks 0.50).",
    "residual-slopes": "Run over seeds 0..9, learning one run at a time on the shared machine "
    "(`run_seeds(config, [seed], ..., max_workers=1)` seed by seed), then "
    "`run_protocol('residual-slopes', ..., episodes=20, evaluation_seed=0, batch=1)`: each "
    "frozen agent and every baseline walked the 20 held-out episodes of evaluation seed 0 one "
    "at a time, the episodes of *strict-validation-slopes* (its Raibert row is the same 0.60), on "
    "the code of commit f95977b. The constants are the 9 corrections held every step on top of "
    "the preset (the best constant is a correction, the zero correction is Raibert's row "
    "itself); constant dropping drops corrections. The same evaluation in lockstep on the batch "
    "simulator (`batch=20`) gave other numbers, on the agents and on the baselines alike "
    "(Raibert 0.80, the zero correction 0.80, capture point 0.40, the agents' median 0.575): on "
    "these slopes without the ankle control the batch is not the one-at-a-time walk episode for "
    "episode (Raibert's 100 s walks on 16 courses batched, 12 one at a time), so this page keeps "
    "the one-at-a-time walks, as *strict-validation-slopes*' evaluation did. Chosen over 9 of 10 "
    "validation courses by a pilot: with 9 of 10 seed 0 walked 100 s on 33 of its first 62 "
    "trials without passing (13 min of wall time); ten such seeds did not fit the session.",
    "strict-validation-slopes": "Run over seeds 0..9, learning one run at a time on the shared "
    "machine (`biped sweep --protocol strict-validation-slopes --seeds 10 --workers 1`): seeds "
    "0..6 at commit e118575 and seed 9 at fe11184; seeds 7 and 8, cut short at trials 29 and 8, "
    "resumed from their checkpoints at 0aa919c (the same learning code: seed 5 rerun there from "
    "scratch gives its trials, agent and validation bit for bit). With seeds 0, 7 and 9 never "
    "passing, 9 of 10 within 200 trials is not met. Each frozen agent walked the 20 held-out "
    "episodes of evaluation seed 0 one at a time (`agent_job`, what `biped evaluate RUN --batch "
    "1` walks; seeds 0..6 and 9 in session s22, read from the sweep's cache; seed 1's, walked "
    "again on the code of 30fc923, gives the same 20 walks). The baselines (no baseline reads the "
    "stopping rule) and constant dropping were walked afresh at 0aa919c: against those shown "
    "before (*terrain-knowledge-slopes*' of commit 3cc9e7c, which *speed-reward-slopes* shows "
    "too) the capture point walks one episode fewer (0.45, not 0.50: its episode 17, from 0, "
    "falls at 89.7 s), Raibert and the constants the same rates, and constant dropping's seed 6 "
    "no longer walks its 0.23 m at trial 7 (82.2 s): the code has changed since 3cc9e7c and a few "
    "walks end a little differently (Raibert's episode 17 at 68.3 s, not 67.8). Up to its first "
    "pass each run is *speed-reward-slopes*' of its seed, trial for trial: seeds 2 and 5 are the "
    "same agents. The variant with 20 courses, 17 needed (seed 0: no pass in 140 trials, stopped) "
    "is in docs/learning.md.",
    "m2-planes": "Run over seeds 0..9, learning only, one variant at a time (`biped sweep "
    "--protocol m2-planes --no-evaluation` runs all four). *frontal* with M2's default of "
    "session s22 (`alpha` 0.25) on the code of commit 240c23a, its ten seeds in lockstep on "
    "the batch simulator (`run_protocol('m2-planes', ..., variants=['frontal'], "
    "episodes=None, lockstep=10, lockstep_physics='batch')`); its agent is told the frontal "
    "plane's failures and both planes'. At 0.5 (commit 17619ca): 88, 19, 40, 139, 70, 71, "
    "105, 42, 35, 14, held out on the first 10 of these episodes 0.00 (median), the push "
    "searches of those agents 3 to 5 N s (not repeated for these). Held out by `python -m "
    "biped.experiments.m2_evaluation RUNS/m2-planes/frontal --episodes 20 --success-s 100 "
    "--random-start --seed 1000 --no-baselines --batch 32` (*both*'s 20 episodes): "
    "0.15, 0.00, 0.05, 0.10, 0.40, 0.05, 0.10, 0.05, 0.05, 0.40 (median 0.075; every failure "
    "a speed window's), against the capture point's 0.75 and Raibert's 0.70: the learned "
    "lateral placement, decided once per touchdown, is far below Raibert's own lateral rule "
    "followed through the swing. "
    "*sagittal* with M2's default of session s22 (`alpha` 0.25) on the code of commit "
    "240c23a, its ten seeds in lockstep on the batch simulator: 2, 3, 3, 4, 2, 3, 4, 2, 4, 3, "
    "every trial's walk the same to the millisecond as at 0.5 (commit be5edd0; Q differs). "
    "Told only the sagittal plane's failures (commit 17619ca, 0.5): 6, 7, 4, 5, 2, 3, 6, "
    "never, 6, 75, seeds 7 and 9 repeating one trial that the lateral speed window ended. Held "
    "out by `python -m biped.experiments.m2_evaluation RUNS/m2-planes/sagittal --episodes 20 "
    "--success-s 100 --random-start --seed 1000 --no-baselines --batch 32` (*both*'s 20 "
    "episodes): 0.25, 0.75, 0.75, 0.40, 0.75, 0.75, 0.40, 0.75, 0.80, 0.35 (median 0.75, the "
    "capture point's and `constant:0.08`'s 0.75; seeds 1, 2, 4, 5 and 7 walk `constant:0.08`'s row "
    "to the last digit, seeds 3 and 6 `constant:0.05`'s: constants). At 0.5, on the first "
    "10 of these episodes, a median of 0.80, and the push "
    "searches of those agents (not repeated for these) found one sagittal end at every "
    "touchdown in nine of ten: a constant. The baselines on those 10 "
    "(baselines-first-10-episodes.json): `capture-point` 0.80, `m2-reference` 0.80, "
    "`constant:0.08` 0.80, `raibert` 0.70. "
    "*joint* with M2's default of session s22 (`alpha` 0.25) on the code of commit 240c23a, "
    "its ten seeds in lockstep on the batch simulator (`run_protocol('m2-planes', ..., "
    "variants=['joint'], episodes=None, lockstep=10, lockstep_physics='batch')`): seeds 3 and "
    "6 not within 150 (longest trials 92.7 s and 21.4 s; 82 of the last 100 trials of each "
    "ended by the lateral speed window). At 0.5 (commit 9a7412d, before `blame_by_plane`, "
    "which a joint agent does not read): 43, 124, 37, 110, 132, 95, 133, 130, 47, 71, every "
    "seed within 150; those agents' push searches (5, 5, 6, 5, 4, 4, <1, 5, <1, 5 N s) are "
    "not repeated for these. Held out by `python -m biped.experiments.m2_evaluation "
    "RUNS/m2-planes/joint --episodes 20 --success-s 100 --random-start --seed 1000 "
    "--no-baselines --batch 32` (*both*'s 20 episodes): a median of 0.60 against the capture "
    "point's 0.75 (seeds 5, 7: 1.00; 0, 4: 0.85; 9: 0.70; 2: 0.50; 1: 0.45; 8: 0.20; 3, 6, "
    "not learned: 0.00). "
    "*both* with M2's default of session s22 (`run_protocol('m2-planes', ..., "
    "variants=['both'], episodes=None)`, what `biped sweep --protocol m2-planes "
    "--no-evaluation` runs for it): the frontal agent told only its "
    "own plane's failures, the sagittal agent every failure (`sagittal_learns_frontal_failures`"
    ", since be5edd0), step size `alpha` 0.25 (the planar 0.5; *frontal*, *sagittal* "
    "and *joint* above too). With 0.5 (commit be5edd0): trials 36, 63, 6, 21, 12, 41, "
    "16, 3, 6, 26, held out median 0.80. Held out by `python -m "
    "biped.experiments.m2_evaluation RUNS/m2-planes/both --episodes "
    "20 --success-s 100 --random-start --seed 1000 --no-baselines --batch 32` (in lockstep on "
    "the batch simulator; the baselines' rows, in *m2-random-start*'s file, walked one at a "
    "time). The rules before it, on the same episodes (docs/learning.md): each agent told "
    "only its own plane's failures (`blame_by_plane` alone, commit 410cada): trials 22, 37, "
    "32, 66, 18, 39, 118, 13, 27, 24, held out median 0.17; every failure to both agents "
    "(commit ec3aa98): trials 21, 9, 4, 67, 29, 28, never, 3, 39, 37, held out median 0.90 "
    "(batched).",
    "m2-random-start": "Run over seeds 0..9 with M2's default of session s22 (the frontal "
    "agent told only its own plane's failures, the sagittal agent every failure, step size "
    "`alpha` 0.25; with 0.5, commit be5edd0: 15, 43, 6, never, 5, 7, 7, 50, 6, 69, held out "
    "median 0.65, seed 3 walking 89 s at trial 29, then 1 to 3 s trials to trial 200 from "
    "starts the capture point walks; "
    "`blame_by_plane` alone, commit 410cada: 22, 44, 13, 7, 9, 5, 79, 42, 11, 11; told every "
    "failure, at commit 0ce7862: 15, 4, 47, 8, 5, 7, 6, 13, 15, 28) with this study's "
    "200 trials, learning only (`biped sweep --protocol m2-random-start --no-evaluation`). Held "
    "out by `python -m biped.experiments.m2_evaluation RUNS/m2-random-start/random-start "
    "--episodes 20 --success-s 100 --random-start --seed 1000 --no-baselines --batch 32`: the "
    "same 20 episodes as *m2-planes*' (the same task, evaluation seed and draws), in lockstep "
    "on the batch simulator. The baselines walked "
    "them one at a time at commit bca210c (`raibert`, `capture-point`, `m2-reference`, "
    "`constant:0.08` beside *m2-planes*' agents then; `constant:0.05`, `constant:0.11` beside "
    "this study's), their rows copied from then into this file: the blame rule and the step "
    "size change learning, not a baseline's walk; the rest of `M2_BASELINES` not (at most "
    "0.80 on the 10 "
    "starts of 30 s of this page at commit 091d897).",
    "m2-approximators": "Run over seeds 0..9 on M2's default since b7eddec (alpha 0.25, the "
    "frontal agent told its own plane's failures, the sagittal agent every failure; `biped sweep "
    "--protocol m2-approximators --no-evaluation`). *cmac* is *m2-planes*' *both* (the same "
    "runs to the trial; held out there). *grbf* learned in a median of 7.5 trials (9 of 10 "
    "within 150; seed 7 not), fewer than CMAC's 22.5; held out on the issue's 20 random starts "
    "of 100 s with sideways pushes up to 5 N s (evaluation seed 1000): a median of 0.85 "
    "(seeds 6 and 7 0.20 and 0.00; several seeds' rows alike to the digit), beside the capture "
    "point's 0.75 and CMAC's 0.90 on the same episodes. At alpha 0.5 (commit 42aeeea): grbf 15, 9, "
    "5, 5, 8, 4, 6, 26, 6, never, its frozen agents held out on the issue's 20 random starts of "
    "100 s with sideways pushes up to 5 N s (evaluation seed 1000) 0.20, 1.00, 0.95, 0.85, "
    "0.75, 0.85, 0.20, 0.00, 0.85, 0.00 (median 0.80, the capture point 0.75, CMAC then 0.80). "
    "Before (commit 410cada, `blame_by_plane` alone): CMAC 22, 37, 32, 66, 18, 39, 118, 13, 27, "
    "24, GRBF 5, never, 32, 103, 82, 91, never, 40, 15, 149.",
    "m2-ankle": "*no ankle control* run over seeds 0..9 with M2's default of session s22 (step "
    "size `alpha` 0.25), on the code of commit 240c23a, learning only, its ten seeds in "
    "lockstep on the batch simulator (`run_protocol('m2-ankle', ..., variants=['no ankle "
    "control'], episodes=None, lockstep=10, lockstep_physics='batch')`; seed 0 alone on the "
    "single simulator walked the same 150 trials to the millisecond): no seed walked 100 s "
    "within 150 trials, each seed's longest trial 2.2 to 3.9 s; 31 to 124 of each seed's "
    "trials ended by the forward speed above 1.3 m/s, 25 to 106 by the lateral window (seed "
    "6: 79 walking backwards). At `alpha` 0.5 (commit be5edd0) the same: none within 150, "
    "longest trials 1.9 to 3.0 s, 79 to 137 of each seed's above 1.3 m/s. Without the "
    "ankle's pitch control a placement decided once per touchdown does not hold the speed: by "
    "hand (4 episodes of 20 s from the fixed start with the task's pushes, evaluation seed 0) "
    "the constants 0.02 m and 0.08 m ahead fell within 1 s, while the rules followed through "
    "the swing walked (Raibert and the reference M2 rule 2 of 4, the capture point 4 of 4). "
    "*ankle control* is *m2-planes*' *both* (the same config, M2's default: its runs, "
    "`alpha` 0.25, are this variant's: its summary copied; at 0.5, commit be5edd0: 36, 63, "
    "6, 21, 12, 41, 16, 3, 6, 26), held out there. *no ankle control*'s frozen agents held out by "
    "`python -m biped.experiments.m2_evaluation RUNS/m2-ankle/no-ankle-control --episodes 20 "
    "--success-s 100 --random-start --seed 1000 --no-baselines --batch 32` (the issue's 20 "
    "random starts of 100 s with sideways pushes up to 5 N s): 0.00 each, mean walks 1.1 to "
    "1.4 s. The baselines' rows on the same episodes, without the ankle's controls, walked at "
    "commit be5edd0 and copied into this file (no baseline reads the step size): Raibert "
    "0.00 (mean walk 11.2 s), the capture point 0.05 (25.4 s), the reference rule 0.00 "
    "(7.7 s), the constant 0.08 m ahead 0.00 (1.0 s), nearly every failure a speed window's: "
    "without the ankle's controls the rules too fail this task, the learner only sooner.",
    "m2-terrain-stairs": "Run over seeds 0..4 (not the issue's ten: the session's CPU was "
    "shared by five helpers) at commit 7ac629e (the swing leg's inertia fed forward on stairs "
    "going up) with the study added, M2's task (alpha 0.25, sideways pushes up to 5 N s, at "
    "most 150 trials), the tick knowing the next step, the learner's state blind to the "
    "ground, learned in lockstep on the batch "
    "simulator (`biped sweep --protocol m2-terrain-stairs --seeds 5 --workers 1 --lockstep 5 "
    "--lockstep-physics batch --no-evaluation`). Held out by `python -m "
    "biped.experiments.m2_evaluation RUNS/m2-terrain-stairs/VARIANT --episodes 20 --success-s "
    "100 --seed 1000 --batch 32`, the baselines (`raibert`, `capture-point`, `m2-reference`, "
    "`constant:0.08`) walked with each direction's *from zero knowledge* variant (the same "
    "courses as its *from the flat agent*). Session s24: the variants with M2's sagittal agent "
    "knowing the next step's grade (`terrain_knowledge`), as corrections of the rules "
    "(`action_base` raibert, `lateral_action_base` m2-reference) and both, from zero knowledge, "
    "learned the same way over seeds 0..4 (both corrections variants down 0..9), down on "
    "00532c5, up on 829fca3 (after e657350, the trailing foot's push-off going up, which "
    "changes every walk up: the up baselines were walked again there with *up, corrections of "
    "the rules*, `--baselines raibert,m2-reference,capture-point`, and the s23 up rows of the "
    "other variants are of the tick before it); held out the same way on the same courses "
    "(`--no-baselines`, *down, corrections of the rules, the learner knowing the next step* "
    "with `--baselines raibert,m2-reference`: 0.60 and 0.45 again). Session s25: *up, "
    "corrections of the rules* over seeds 0..9 (0..4 learned again on 20dd21e with the same "
    "trials to the digit, 5..9 there too), held out the same way with `--baselines "
    "raibert,m2-reference,capture-point`; one at a time (`--batch 1`) in docs/learning.md. "
    "Session s26, after the riser contact (51afdaf, which changes every walk on stairs): the "
    "held-out files of before it are kept beside, renamed `*-before-s26-riser.json`, and are "
    "not on this page; the table's trials of every variant but *down, corrections of the "
    "rules* (and, since s28, *up, corrections of the rules*) are of before it. *down, "
    "corrections of the rules* was learned again (s26) over seeds "
    "0..9 on 51afdaf (stairs down walk the same there and on e7df58c) and held out one at a "
    "time (`--batch 1 --baselines raibert,m2-reference,capture-point`) on the same 20 "
    "courses; its run directories were lost with the machine's reset: its row of the summary "
    "and its held-out file are what is left of them. Session s27, on the feature-tracking "
    "contact (185496b; main at eec98f3): *up, corrections of the rules, 10 in a row* over "
    "seeds 0..9, in two lockstep groups of 5 on the batch simulator in one process "
    "(`run_protocol('m2-terrain-stairs', ..., variants=[LABEL], lockstep=5, "
    "lockstep_physics='batch')`, `NUMBA_NUM_THREADS=1`): no seed walked 100 s ten trials in a "
    "row within 150; each seed's agent after its 150th trial held out one at a time (`--batch "
    "1 --baselines raibert,m2-reference,capture-point`) on the same 20 courses. *down, "
    "corrections of the rules* learned again on it over seeds 0..9 (33c36e2, one seed at a "
    "time, `run_protocol('m2-terrain-stairs', ..., variants=[LABEL])`) and held out the same "
    "way: its row and table here are s27's; 51afdaf's are kept beside as "
    "`*-s26-riser-contact.json`. Session s28, after the swing's hip yaw holds the foot's yaw in "
    "the world on stairs going up (b14924e) and the toe rule asks the toe edge's rearmost corner "
    "(both change every walk up and none down): *up, corrections of the rules, 10 in a row* not "
    "learned again; s27's frozen agents (each after its 150th trial on s27's tick) and the "
    "baselines held out again one at a time on the same 20 courses (`--batch 1 --baselines "
    "raibert,m2-reference,capture-point`): its held-out file here is s28's, its trials s27's; "
    "s27's held-out file is kept beside as `held-out-s27-before-swing-yaw.json`, the yaw hold's "
    "alone as `held-out-s28-yaw-hold-alone.json`. The down baselines walk the same there to the "
    "digit. *down, corrections of the rules, 10 in a row* over seeds 0..9 (s28, fc7779a; the "
    "down walks the same on b14924e and c09c514), one seed at a time "
    "(`run_protocol('m2-terrain-stairs', ..., variants=[LABEL])`), each seed's agent frozen "
    "after its stop or its 150th trial and held out one at a time on the same 20 courses with "
    "the baselines walked again beside it (as `--batch 1 --baselines "
    "raibert,m2-reference,capture-point`); every course's walk and failure of these "
    "evaluations in `held-out-episodes.json` beside its held-out file. *up, corrections of the "
    "rules* learned again on today's tick going up (s28, after b14924e and c09c514; main at "
    "5c5f11f) over seeds 0..9, one seed at a time (`run_protocol('m2-terrain-stairs', ..., "
    "variants=[LABEL])`), each frozen agent held out one at a time on the same 20 courses and "
    "the baselines walked again beside them (as `--batch 1 --baselines "
    "raibert,m2-reference,capture-point`): its row and held-out file here are s28's; s25's row "
    "(learned before the s26 riser contact) is kept beside as "
    "`summary-row-s25-before-s26-riser.json`, with its `*-before-s26-riser.json` held-out "
    "files; every course's walk and failure in its `held-out-episodes.json`.",
    "m2-terrain-slopes": "Run over seeds 0..9 in session s23 (main at 0aa919c) at M2's "
    "defaults (alpha 0.25 since b7eddec), each variant learned in lockstep on the batch "
    "simulator (`run_protocol('m2-terrain-slopes', ..., lockstep=5, lockstep_physics='batch', "
    "variants=[LABEL])`; seed 0 of the next-step variant first alone, as a timing pilot: 150 "
    "trials, 160 s wall, then resumed, its wall time counting both), *from the flat agent* from "
    "the flat agent relearned at 0.25 (21 trials). *from zero knowledge, the tick knowing the "
    "next step*: the swing ending on the ground where the foot lands, which takes Raibert's rule "
    "from 0.70 to 0.95 of these courses (docs/learning.md). Held out by `python -m "
    "biped.experiments.m2_evaluation RUNS/m2-terrain-slopes/VARIANT --episodes 20 --success-s "
    "100 --seed 1000 --batch 32 --baselines raibert,capture-point,m2-reference` (*from the flat "
    "agent* with `--no-baselines`: its courses and tick are *from zero knowledge*'s), each "
    "variant's baselines with its own tick knowledge; they walk as they did in s21/s22, which no "
    "step size touches. At alpha 0.5 over seeds 0..4 (commits fd0d8d8, c87649d) the held-out "
    "medians were 0.60, 0.50 and 0.95 (next step: 0.00, 0.00, 1.00, 0.95, 1.00); at 0.25 seeds "
    "0..4 knowing the next step hold out 0.00, 0.30, 1.00, 0.95, 0.95, median 0.95 again, "
    "seeds 5..9 0.50, 0.90, 0.70, 0.30, 0.00: the ten's median is 0.60. Seeds 5..9 at 0.5 (not "
    "stored): 30, 29, 4, -, - trials, held out 0.95, 0.80, 0.70, 0.00, 0.00, a median of 0.75 "
    "over the ten at 0.5. *corrections of the rules, the tick knowing the next step* (session "
    "s23, commit cd71365, the same way: seeds 0..4 then 5..9 in lockstep, 173 s and 27 s of "
    "wall): each sagittal action a correction (-0.08..0.08 m) of the 3D `raibert` preset's "
    "end, each frontal one an outward correction (-0.06..0.06 m) of the `m2-reference` "
    "preset's lateral end, the rules followed through the swing, so that the zero correction "
    "is `m2-reference` itself (bit for bit: tests/tasks/test_m2_residual_actions.py); held out "
    "with `--baselines m2-reference`, which walks its 1.00 again (the other baselines are the "
    "next-step variant's, on the same courses). Learning subtracts from the base: a median of "
    "0.80 against the zero correction's 1.00 (and Raibert's 0.95), every failure but one a "
    "speed window's. *corrections of the rules, 5 validation courses, 4 needed* (session "
    "s23, the same way: seeds 0, 1 in lockstep then 2..9 in one lockstep of 8, 471 s and "
    "609 s of wall; held out with `--no-baselines` on the same courses): learning ends "
    "only when the frozen policy also walks 4 of 5 validation courses. Seeds 0 and 3..9 pass "
    "them at their first 100 s trial, the same agents as the corrections variant's (the same "
    "weights); seed 1 goes on to 72 trials (0.35 -> 0.80), seed 2 to 89 (0.00 -> 0.90): the "
    "median stays 0.80, below the zero correction's 1.00. *corrections of the rules, the tick "
    "and the learner knowing the next step* (session s24, "
    "main at 829fca3, seeds 0..9 in one lockstep of 10, 184 s of wall; held out with "
    "`--baselines m2-reference`, 1.00 again): the sagittal agent's state ends with the grade of "
    "the 0.3 m ahead of its stance ankle (`terrain_knowledge` next-step); a median of 0.775 "
    "against 0.80 blind. *the tick and the learner knowing the next step* (the same way, 290 s "
    "of wall, `--no-baselines`): end positions with that component, a median of 0.30 against "
    "0.60 blind. *the learner knowing the local slope* (the same way, 188 s of wall, "
    "`--no-baselines`, the courses and tick of *from zero knowledge*): a median of 0.325 "
    "against 0.475 blind.",
    "m2-generality": "Run over seeds 0..9 on main after b7eddec (M2's default: alpha 0.25, "
    "the frontal agent told its own plane's failures, the sagittal agent every failure), the "
    "config untouched, learning only (`biped sweep --protocol m2-generality --no-evaluation`); "
    "*m2* is *m2-planes*' *both* (the same config, the same runs to the trial: held out there). "
    "*feet 1.5x wider* has the wider sole's inertia (a uniform box, as M2's own foot; the mass "
    "kept): with the narrow foot's inertia, as before commit 42aeeea (no seed learned then), "
    "the foot's roll under the explicit contact damping was past its stability bound "
    "(`dt b_n sum(y^2) / I` 2.11, M2's own 0.94), the stance foot chattered from edge to edge "
    "and Raibert, the capture point and the reference rule fell within 2.2 to 2.9 s of the "
    "task's start. Its frozen agents on the issue's 20 held-out random starts of 100 s with "
    "sideways pushes up to 5 N s (evaluation seed 1000): a median of 1.00, equal to the capture "
    "point's 1.00 (Raibert 0.90, the reference rule 0.65, constants 0.55 to 0.70; the baselines "
    "walked at commit 42aeeea, which alpha does not change), seeds 2 and 6 0.10 and 0.40, "
    "drifting 0.5 to 2.2 m per 100 s against the rules' 0.22 to 0.25. Constant dropping found "
    "a constant that walks 100 s in a median of 2.5 trials (every seed within 5), fewer than "
    "the learners' 7. At alpha 0.5 (commit 42aeeea): 5, 5, 6, 4, 13, 14, 3, 7, 5, 26 trials, "
    "held out median 0.93. *legs 2x heavier* (masses doubled, the inertias M2's): the "
    "controller does not carry over, the learner is not at fault: from the task's start "
    "without pushes Raibert, the capture point and the reference rule leave the lateral speed "
    "window within 1.7, 4.3 and 2.3 s (the same with the inertias doubled too, or the height "
    "spring's feed-forward the heavier robot's weight), and on the held-out episodes every "
    "baseline walks 0 of 20 (mean walks 1.4 to 7.9 s), as do the agents (longest learning "
    "trial 2.3 to 14.2 s).",
}


def _m2_variant_files(runs: Path, name: str) -> dict[tuple[str, str], dict]:
    """Every M2 study variant's file ``name`` (beside its runs), by (study, variant label)."""
    files = {}
    for protocol in M2_STUDIES:
        path = runs / protocol / "summary.json"
        if not path.exists():
            continue
        for v in read_json(path)["variants"]:
            found = runs / protocol / v["dir"] / name
            if found.exists():
                files[(protocol, v["label"])] = read_json(found)
    return files


def _m2_pushes(runs: Path, protocol: str, v: dict) -> tuple[dict, dict]:
    """A variant's lateral push searches (:mod:`biped.experiments.m2_pushes`): its agents' by
    run directory name, and the baselines' of any variant with the same push task."""
    files = _m2_variant_files(runs, PUSHES_FILE)
    own = files.get((protocol, v["label"]), {})
    agents = {Path(a["run_dir"]).name: a for a in own.get("agents", [])}
    baselines: dict = {}
    for key, other in files.items():
        if key != (protocol, v["label"]) and same_push_task(other["config"], v["config"]):
            baselines.update(other["baselines"])
    baselines.update(own.get("baselines", {}))
    return agents, baselines


def _push_cell(r: dict | None) -> str:
    """Both ways [left, right]; "<1" where the search's first push (1 N s) already fells it."""
    if r is None:
        return "-"
    cells = [
        "<1" if r[k] is None else _number(r[k])
        for k in ("largest_lateral_push_ns", "left_ns", "right_ns")
    ]
    return f"{cells[0]} [{cells[1]}, {cells[2]}]"


def _m2_held_out_lines(runs: Path, protocol: str, summary: dict) -> list[str]:
    """An M2 study's held-out tables (``VARIANT/held-out.json`` of
    :mod:`biped.experiments.m2_evaluation`, the pushes of ``VARIANT/lateral-pushes.json``),
    where they were run."""
    lines = []
    files = _m2_variant_files(runs, HELD_OUT_FILE)
    for v in summary["variants"]:
        path = runs / protocol / v["dir"] / HELD_OUT_FILE
        pushed_agents, pushed = _m2_pushes(runs, protocol, v)
        if not path.exists() and not pushed_agents:
            lines += [f"*{v['label']}*: no held-out evaluation run.", ""]
            continue
        h = read_json(path) if path.exists() else None
        if h is not None:
            c = h["config"]
            start = "random starts" if c["random_start"] else "the fixed start"
            lines += [
                f"*{v['label']}*, held out: {h['episodes']} episodes of evaluation seed "
                f"{h['seed']}, {_number(c['success_walk_s'])} s each, from {start}, sideways "
                f"pushes up to {c['lateral_pushes_max_ns']:g} N s; the frozen agent of every "
                "seed, learned or not (learned: walked 100 s within the trial limit).",
            ]
        else:
            lines += [
                f"*{v['label']}*: no held-out evaluation run; the lateral push searches only."
            ]
        lines += [
            "",
            "| policy | walked the whole episode | mean walk (s) | mean lateral drift (m) "
            "| mean roll RMS (rad) | largest lateral push survived, both ways [left, right] "
            "(N s) |",
            "|---|---|---|---|---|---|",
        ]
        trials = v["trials_to_success"]
        # A variant run over more seeds than the study's first (0..N-1 each, _notes).
        seeds = summary["seeds"] if len(trials) <= len(summary["seeds"]) else range(len(trials))
        held_agents = {
            Path(a["run_dir"]).name if "run_dir" in a else f"seed-{seeds[i]:03d}": a
            for i, a in enumerate(h["agents"] if h else [])
        }
        for i, seed in enumerate(seeds[: len(trials)]):
            name = f"seed-{seed:03d}"
            if name not in held_agents and name not in pushed_agents:
                continue
            learned = "learned" if trials[i] is not None else "not"
            push = pushed_agents.get(name)
            if push is not None and push.get("placements_chosen") == 1:
                learned += ", only a constant"
            label = f"agent, seed {seed} ({learned})"
            lines.append(_m2_row(label, held_agents.get(name), push))
        if h is not None:
            lines.append(f"| **agents: median** | {_rate(h['success_rate_median'])} | | | | |")
        names = list(h["baselines"]) if h else []
        names += [n for n in pushed if n not in names]
        for name in names:
            best = " (best)" if h is not None and name == h["best_baseline"] else ""
            held = h["baselines"].get(name) if h else None
            lines.append(_m2_row(f"`{name}`{best}", held, pushed.get(name)))
        if pushed_agents or pushed:
            lines += ["", *_M2_PUSH_LINES]
        if h is None:
            lines += [""]
            continue
        pooled = _m2_baselines_on(h, files)
        elsewhere = [
            f"*{TITLES[p]}* (*{label}*)"
            for (p, label), other in files.items()
            if (p, label) != (protocol, v["label"])
            and _same_episodes(h, other)
            and set(other["baselines"]) - set(h["baselines"])
        ]
        if elsewhere and pooled:
            best = max(pooled, key=lambda n: (pooled[n]["success_rate"], pooled[n]["mean_walk_s"]))
            lines += [
                "",
                "More baselines walked these same episodes (the same evaluation seed, starts, "
                "length and pushes) in the held-out table of " + "; ".join(elsewhere) + f"; the "
                f"best of all {len(pooled)}: `{best}`, {_rate(pooled[best]['success_rate'])}.",
            ]
        if h["baselines"]:
            lines += ["", *_M2_BASELINE_LINES]
        elif not elsewhere:
            lines += ["", "No baselines were walked with this table (`--no-baselines`).", ""]
        else:
            lines += [""]
    return lines


_M2_PUSH_LINES = [
    "The pushes (`python -m biped.experiments.m2_pushes RUNS/STUDY/VARIANT`): from the task's "
    "fixed start with no other push, one push sideways at 5 s, 1 N s, 2 N s, ... until the walk "
    "fails (any of the task's failures) within 10 s; the largest walked through, left and "
    "right, and the smaller of the two. One push time is one phase of each policy's gait. An "
    "agent that chose one placement (in the planes it learns) at every touchdown of all these "
    "walks is marked *only a constant*.",
]


def _dropping_constants(config: dict) -> str:
    """What M2's constant dropping holds in each plane on the task of ``config``
    (``to_dict()``): the ends themselves, or with an action base in a plane, corrections of
    that plane's rule (:func:`~biped.experiments.baselines.constant_dropping`)."""
    if config.get("action_base", "none") == "none":
        sagittal = "a sagittal end of M2's action set"
    else:
        sagittal = "a sagittal correction of M2's action set added to Raibert's end"
    if config.get("lateral_action_base", "none") == "none":
        lateral = "a lateral end outward of the body"
    else:
        lateral = "an outward correction of its lateral actions added to the m2-reference end"
    return f"{sagittal} and {lateral}"


def _m2_dropping_lines(runs: Path, protocol: str, summary: dict) -> list[str]:
    """Each seed's trials to 100 s: TW-RL's per variant, and constant dropping's
    (:mod:`biped.experiments.m2_dropping`) on each variant's task where it was run."""
    files = _m2_variant_files(runs, DROPPING_FILE)
    # A file is named after the variant whose runs it was run beside, when that one is here.
    owners = {id(f): label for (p, label), f in files.items() if p == protocol}
    seeds = summary["seeds"]
    rows, tasks = [], []
    for v in summary["variants"]:
        cells = [_number(math.inf if t is None else t) for t in v["trials_to_success"]]
        rows.append(f"| TW-RL, *{v['label']}* | " + " | ".join(cells) + " |")
        own = files.get((protocol, v["label"]))
        found = own or next(
            (f for f in files.values() if same_dropping_task(f["config"], v["config"])), None
        )
        if found is not None and not any(found is t for _, t in tasks):
            tasks.append((owners.get(id(found), v["label"]), found))
    if not tasks:
        return []
    header = "| trials to 100 s | " + " | ".join(f"seed {s}" for s in seeds) + " |"
    held = [(label, _dropping_constants(data["config"])) for label, data in tasks]
    if len({text for _, text in held}) == 1:
        what = held[0][1]
    else:
        what = "; ".join(f"on *{label}*'s task {text}" for label, text in held)
    lines = [
        "Trials to 100 s, seed by seed, and constant dropping's on the same task and seeds "
        "(`python -m biped.experiments.m2_dropping RUNS/STUDY/VARIANT`: one constant in both "
        f"planes per trial, {what}, held every step, in the seed's order of all of them, "
        "dropped when its trial fails; never = not within the trial limit):",
        "",
        header,
        "|---|" + "---|" * len(seeds),
        *rows,
    ]
    notes = []
    for label, data in tasks:
        by_seed = {r["seed"]: r for r in data["runs"]}
        cells = [
            _number(math.inf if r["trials_to_success"] is None else r["trials_to_success"])
            if (r := by_seed.get(s)) is not None
            else "-"
            for s in seeds
        ]
        n = data["runs"][0].get("n_constants", "?") if data["runs"] else "?"
        lines.append(
            f"| constant dropping ({n} constants), *{label}*'s task | " + " | ".join(cells) + " |"
        )
        st = data["statistics"]
        notes.append(
            f"Constant dropping on *{label}*'s task: {st['successes']}/{st['runs']} succeeded, "
            f"median {_number(st['trials_median'], 1)} [{_number(st['trials_q1'], 1)}, "
            f"{_number(st['trials_q3'], 1)}] trials, worst {_number(st['trials_max'])}."
        )
    return [*lines, "", *notes, ""]


_M2_BASELINE_LINES = [
    "The baselines (`biped evaluate --policy NAME m2`): `raibert` and `capture-point` in both "
    "planes and `m2-reference` (the reference M2 lateral rule, Raibert sagittal), each asked "
    "again at every tick of a swing; `constant:END_M`, the swing end held END_M ahead of the "
    "hip with the reference lateral rule; `lateral:OUT_M`, the lateral end held OUT_M outward "
    "of the body with Raibert's sagittal rule; `constant:END_M:OUT_M`, both held. An agent "
    "decides once per touchdown in both planes (an agent of corrections, `action_base` "
    "`raibert` and `lateral_action_base` `m2-reference`, decides its corrections there, added "
    "to the rules of `m2-reference` followed through the swing).",
    "",
]


def _m2_row(label: str, r: dict | None, push: dict | None = None) -> str:
    if r is None:
        return f"| {label} | - | - | - | - | {_push_cell(push)} |"
    return (
        f"| {label} | {_rate(r['success_rate'])} | {_number(r['mean_walk_s'], 1)} "
        f"| {_number(r['mean_lateral_drift_m'], 2)} | {_number(r['mean_roll_rms_rad'], 3)} "
        f"| {_push_cell(push)} |"
    )


def _figure(protocol: str, summary: dict, docs: Path) -> str:
    name = f"figures/learning-{protocol}.png"
    panels = [(v["label"], v["walk_s_per_trial"]) for v in summary["variants"]]
    success_s = summary["variants"][0]["config"]["success_walk_s"]
    plot_learning_curves(panels, docs / name, success_s, TITLES[protocol])
    return name


#: The stored cost of a Q update under ``RUNS_DIR`` (:func:`time_q_updates`).
Q_UPDATE_COST_FILE = "q-update-cost.json"


def time_q_updates(runs_dir: str | os.PathLike[str], n_updates: int = 20000) -> Path:
    """Time ``n_updates`` Q updates of each approximator now and store them in
    ``runs_dir/``:data:`Q_UPDATE_COST_FILE`, for the page's table.

    The approximators are timed one after the other in this process
    (:func:`~biped.experiments.timing.q_update_us_by_approximator`: process CPU time, best of
    three batches), each also as its ratio to the table's, the baseline of the same process;
    the machine, Python, load average and cores are stored beside them. Returns the file.

    Raises
    ------
    ValueError
        If ``n_updates`` is not a positive integer.
    """
    if isinstance(n_updates, bool) or not isinstance(n_updates, int) or n_updates < 1:
        raise ValueError(f"n_updates must be a positive integer, got {n_updates!r}")
    costs = q_update_us_by_approximator(n_updates=n_updates)
    load = round(os.getloadavg()[0], 1) if hasattr(os, "getloadavg") else None
    data = {
        "n_updates": n_updates,
        "q_update_us": costs,
        "over_table": {kind: round(us / costs["table"], 3) for kind, us in costs.items()},
        "machine": platform.machine(),
        "python": platform.python_version(),
        "load_average": load,
        "cores": os.cpu_count(),
    }
    return write_json(Path(runs_dir) / Q_UPDATE_COST_FILE, data)


def _update_cost_lines(runs: Path) -> list[str]:
    """The section of the stored cost of a Q update (:func:`time_q_updates`), if stored."""
    lines = ["## Cost of one Q update", ""]
    path = runs / Q_UPDATE_COST_FILE
    if not path.exists():
        return [
            *lines,
            f"Not measured: `biped report {runs.as_posix()} --time-q-updates` times the updates "
            f"and stores them in `{Q_UPDATE_COST_FILE}` there.",
            "",
        ]
    data = read_json(path)
    lines += ["| approximator | us per Q update | ratio to the table |", "|---|---|---|"]
    lines += [
        f"| {kind} | {us:.2f} | {data['over_table'][kind]:.2f} |"
        for kind, us in data["q_update_us"].items()
    ]
    load = data.get("load_average")
    where = f"{data['machine']}, Python {data['python']}"
    if load is not None:
        where += f", load average {load:.1f} on {data['cores']} cores"
    lines += [
        "",
        f"Stored in `{Q_UPDATE_COST_FILE}` by `biped report RUNS_DIR --time-q-updates`: "
        f"{data['n_updates']} updates of each approximator, best of three batches of process "
        f"CPU time, one approximator after the other in one process (the ratios are to the "
        f"table's of that process), on {where}.",
        "",
    ]
    bench_us = _bench_q_update_us(runs)
    if bench_us is not None:
        timed = ", ".join(f"{kind} {us:.2f}" for kind, us in bench_us.items())
        lines += [
            f"These are the page's cost of a Q update. The benchmark above timed the same "
            f"updates in its own run ({timed} us: `q_update_us` in `{BENCH_FILE}`), a separate "
            "measurement on the machine as loaded then; it is there for its dense traces' "
            "ratios.",
            "",
        ]
    return lines


def _config_lines() -> list[str]:
    c = TWRLConfig()
    n_end = len(action_set(c).end_positions_m)
    return [
        "## The learning configuration (the defaults of `TWRLConfig`)",
        "",
        f"- Actions: swing end position {c.end_range_m[0]}..{c.end_range_m[1]} m ahead of the "
        f"hip at {c.end_range_m[2]} m ({n_end} actions), swing time {c.fixed_swing_time_s} s; "
        f"learning the swing time: {c.swing_time_range_s[0]}..{c.swing_time_range_s[1]} s at "
        f"{c.swing_time_range_s[2]} s with the end fixed at {c.fixed_end_m} m.",
        f"- State box: hip speed {c.state_lower[0]}..{c.state_upper[0]} m/s, landed ankle ahead "
        f"of the hip {c.state_lower[1]}..{c.state_upper[1]} m, step length "
        f"{c.state_lower[2]}..{c.state_upper[2]} m.",
        f"- CMAC: {c.cmac_tilings} tilings of tiles {tuple(c.cmac_tile_width)} wide; table: "
        f"{tuple(c.table_cells)} cells; GRBF: {tuple(c.grbf_centres)} normalised Gaussians, "
        "widths the spacing.",
        f"- Q-learning: alpha {c.alpha}, gamma {c.gamma}, epsilon {c.epsilon}, lambda "
        f"{c.trace_decay}, Q = 0 at the start and never above 0.",
        f"- Failures test the hip's mean speed over the last {c.speed_averaging_s} s.",
        f"- Ankle control B_a = {c.ankle_gain_nms_per_m} N m s/m toward {c.desired_speed_mps} m/s.",
        "",
        "These were tuned over seeds 0..5 or 0..7, one change at a time (action step 0.02, 0.04,",
        "0.05 m; CMAC tiles from (0.4, 0.2, 0.3) to (1.2, 0.5, 0.8); gamma 0.8, 0.9, 0.95;",
        "alpha 0.25, 0.5, 1; table 2x2x2 and 3x3x3 cells; GRBF 3x3x3 and 4x3x3 centres). Coarse",
        "actions and wide tiles won: with optimistic zero values every untried action looks",
        "best, so each action must fail somewhere before it is avoided, and wide features let one",
        "failure teach a whole region of states. The tables' seeds 0..9 include the tuning",
        "seeds.",
        "",
    ]


#: The stored output of ``python benchmarks/bench_learning.py`` under ``RUNS_DIR``.
BENCH_FILE = "bench_learning.json"


def _bench_q_update_us(runs: Path) -> dict[str, float] | None:
    """The benchmark's own timing of a Q update per approximator (us), if it stored one."""
    path = runs / BENCH_FILE
    return read_json(path).get("q_update_us") if path.exists() else None


def _bench_lines(runs: Path) -> list[str]:
    """The section of the stored benchmark (:data:`BENCH_FILE`), shown whole, if stored."""
    path = runs / BENCH_FILE
    if not path.exists():
        return []
    text = path.read_text(encoding="utf-8").strip()
    lines = ["## Benchmark (`python benchmarks/bench_learning.py`)", ""]
    if _bench_q_update_us(runs) is not None:
        lines += [
            "Its `q_update_us` are the benchmark's own timing of the Q updates, in its run, for "
            "the ratios of the dense traces (`q_update_us_dense`, `q_update_dense_over_sparse`, "
            f"timed in the same process); the page's cost of a Q update is the next section's "
            f"(`{Q_UPDATE_COST_FILE}`), timed apart.",
            "",
        ]
    return [*lines, "```json", text, "```", ""]


def write_report(
    runs_dir: str | os.PathLike[str],
    docs_dir: str | os.PathLike[str],
    n_updates: int | None = None,
) -> Path:
    """Write ``docs_dir/results.md`` and its figures from the runs under ``runs_dir``.

    The page is made from what is stored there only: the same ``runs_dir`` gives the same page.
    With ``n_updates``, that many Q updates per approximator are timed first and stored for the
    table of their cost (:func:`time_q_updates`, replacing the stored timings); without, the
    stored ones are shown.
    """
    runs, docs = Path(runs_dir), Path(docs_dir)
    if n_updates is not None:
        time_q_updates(runs, n_updates)
    (docs / "figures").mkdir(parents=True, exist_ok=True)
    lines = [
        "# Results: TW-RL learns foot placement from zero knowledge",
        "",
        "Generated by `biped report RUNS_DIR` from the runs of",
        "`biped sweep --protocol all --out RUNS_DIR` (each variant over the same seeds, every run",
        "seeded from its own seed). A trial runs until a failure (a fall, the hip's mean speed",
        "over the last 0.1 s outside (-0.1, 1.3) m/s, a knee or the trunk on the ground, or no",
        "step for 2 s) and learning ends when a trial walks 100 s without failure (the default",
        "`success_trials = 1`; the study `stopping-slopes` also asks for three in a row). Q starts",
        "at 0 everywhere and is kept at or below 0 (no return exceeds it); epsilon is 0. A trial",
        "that fails before its first touchdown updates nothing (its start, not an action, failed).",
        "A run that did not succeed within its trial limit counts as 'never' (+inf) in the",
        "quartiles. Wall times in the tables are of runs two at a time on a 2-core machine",
        "shared with other jobs; the benchmark below times one run alone.",
        "",
        f"The protocol summaries this page was made from are in `{runs.as_posix()}`; the runs",
        "themselves come back, bit for bit, from `biped sweep --protocol all --out DIR`.",
        "",
        *_REGENERATE_LINES,
        *_BASELINE_LINES,
    ]
    summaries = {}
    m2_not_run = []
    for protocol in (*PROTOCOLS, *STUDIES):
        path = runs / protocol / "summary.json"
        if not path.exists():
            if protocol in M2_STUDIES:
                m2_not_run.append(protocol)
            continue
        summary = summaries[protocol] = read_json(path)
        figure = _figure(protocol, summary, docs)
        lines += [f"## {TITLES[protocol]}", "", *_table(protocol, summary), ""]
        lines += _stale_note(protocol, summary) + _notes(summary)
        lines += [RUN_NOTES[protocol], ""] if protocol in RUN_NOTES else []
        if protocol in M2_STUDIES:
            lines += _m2_dropping_lines(runs, protocol, summary)
            lines += _m2_held_out_lines(runs, protocol, summary)
        else:
            lines += _evaluation_table(summary) or _no_evaluation_note(protocol)
            lines += _speed_error_lines(summary)
            lines += _per_seed_lines(summary) if protocol in PER_SEED_STUDIES else []
            lines += _hundred_terrain_lines(runs, protocol, summary)
        if protocol in SPEED_STUDIES:
            lines += _speed_tracking_lines(runs, protocol)
        lines += [f"![learning curves, {protocol}]({figure})", ""]
    if m2_not_run and len(m2_not_run) < len(M2_STUDIES):
        lines += [
            "M2's studies not run: " + "; ".join(f"*{TITLES[p]}* (`{p}`)" for p in m2_not_run),
            "",
        ]
    lines += _state_use(summaries) + _verdicts(runs) + _config_lines() + _bench_lines(runs)
    lines += _update_cost_lines(runs)
    return write_text(docs / "results.md", "\n".join(lines))


def main(argv: list[str] | None = None) -> int:
    """The command line of the report."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs_dir", help="where the protocols' runs are")
    parser.add_argument("--docs", default="docs", help="where results.md and figures/ go")
    parser.add_argument(
        "--time-q-updates", type=int, nargs="?", const=20000, default=None, metavar="N",
        help="time N Q updates per approximator first (default 20000) and store them in "
        f"DIR/{Q_UPDATE_COST_FILE}; without, the page shows the stored timings",
    )
    args = parser.parse_args(argv)
    print(write_report(args.runs_dir, args.docs, n_updates=args.time_q_updates))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
