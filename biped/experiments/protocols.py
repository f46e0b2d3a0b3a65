"""The seed's protocols and our extensions: named groups of configs, each run over many seeds.

Every protocol is a list of (label, config) variants of one base config, run over the same seeds
and written to ``root/PROTOCOL/LABEL/seed-NNN`` with a ``root/PROTOCOL/summary.json`` that the
results page (:mod:`biped.experiments.report`) reads.

=================  ==========================================================================
protocol           variants
=================  ==========================================================================
``ankle``          fixed start, the stance-ankle local control on / off (the seed's Fig. 4)
``random-start``   one of six start postures and a random initial speed (the seed's Fig. 5)
``approximators``  table / CMAC / Gaussian RBF, fixed start
``learn``          learn the end position / the swing time / both, fixed start
``resolution``     end positions every 0.04 m (11 actions) / every 0.02 m (21 actions)
``generality``     the same learning config on Spring Flamingo and on a biped with legs three
                   times heavier and 15 % longer
=================  ==========================================================================

And three studies of what makes the learner use its state (:data:`STUDIES`, run by name, not
by default): one change at a time from one-step Q-learning (:data:`STATE_USE_CHANGES`: lambda,
epsilon, the CMAC's tile width along the hip speed, the action step), each over the seeds, at
most 100 trials a run; ``state-use-no-ankle`` from the fixed start without the ankle control,
``state-use-random`` from random starts with it, ``state-use-slopes`` (the lambdas and the tiles
only) from the fixed start without the ankle control on random slopes of up to 0.1 rad.
``terrain-knowledge-slopes`` (:data:`STUDY_CHANGES`) compares, on those slopes without the ankle
control, from the defaults (lambda 0.5, at most 200 trials) but with end positions 0.15..0.31 m
every 0.02 m, a robot that knows the slope under its landed foot (``terrain_knowledge =
"local-slope"``) with one that knows nothing of the ground. ``stopping-slopes`` holds that
study's knowing robot and changes when learning stops: at the first trial that walks 100 s
(``success_trials = 1``, the seed's rule) or at three in a row.

Issue 12's terrain studies, from the defaults (fixed start, ankle control): ``terrain-slopes``
on random slopes up to 0.15 rad, blind or with Turkey Walking's tick knowing the slope under
each foot (``controller_terrain_knowledge``); ``terrain-stairs`` with the tick knowing the next
step, on stairs up and on stairs down (a rise of 3 to 8 cm and a tread of 0.25 to 0.4 m drawn
per course), each with the learner's state blind to the ground or knowing the next step's grade
too (``terrain_knowledge``), down knowing it and learning until three trials in a row walk
100 s, and on courses of flights up and down (drawn per flight); ``terrain-stairs-q0`` its
stairs up and down, the tick and the learner knowing the next step, from a pessimistic start
(``initial_value = -0.5``, :data:`STAIRS_Q0`: the frozen agent no longer picks actions that
learning never tried); ``terrain-stairs-validation`` its stairs up and down, the tick and the
learner knowing the next step, with ``speed-reward-slopes``' recipe (the speed reward from
Q0 = -0.3, speed tiles 0.6 m/s, learning ended only when the frozen policy also walks 4 of 5
validation staircases), and the pilots that lost to it (Q0 -0.5 with the seed's reward and
4 of 5 or 9 of 10 validation courses down; Q0 -0.6 and -1 with the speed reward up; the
learner blind up);
``init-agent-slopes`` on the 0.15 rad slopes from zero knowledge or from the flat-ground agent
:data:`FLAT_AGENT` (``init_agent``).

Two studies measure the issue's other bars with the defaults: ``pushes`` (pushes on the trunk of
up to 10 N s, every 2 to 6 s) and ``speed-commands`` (a command drawn per trial from 0.3..0.9 m/s,
the speed reward), both from the fixed start with the ankle control; ``pushes-5`` is the push
study at up to 5 N s, where Raibert's rule walks 0.30 of the held-out episodes (at 10 N s every
baseline walks almost none: a backward push of 5 to 10 N s stops the robot or topples it
backwards, whatever the speed window; docs/learning.md); ``pushes-8`` at up to 8 N s, where
Raibert's rule and the capture point walk none of the held-out episodes and the best constant
(0.11 m) 0.45; ``pushes-10-fast`` at up to 10 N s on a walk commanded at 1.0 m/s, failing
only outside -1..1.8 m/s, with the hip-speed state over that range (:data:`PUSHES_10_FAST`: at
the seed's 0.5 m/s and window no walk survives a 10 N s push both ways), by the default CMAC
and by tiles 0.6 m/s wide along the speed;
:mod:`biped.experiments.speed_tracking` then walks each agent at 0.3, 0.6 and 0.9 m/s.
``speed-commands-q0`` is that study with a pessimistic start (``initial_value = -1``: an
untried action looks worse than one that tracks within 0.1 m/s) and three successes in a row;
``residual-speed-commands`` is ``speed-commands-q0`` with each action a correction of the
``raibert`` preset's end position (:data:`RESIDUAL_SPEED_COMMANDS`; the preset's v_d is the
command).
``validation-slopes`` holds ``stopping-slopes``' base and stops learning only when, after a
trial that walks 100 s, the frozen policy also walks 4 of 5 fixed validation courses
(:mod:`biped.tasks.validation`). ``speed-tiles-slopes`` is ``validation-slopes`` with CMAC
tiles half as wide along the hip speed (0.6 m/s, not 1.2): tiles as wide as the whole speed
range let one failure at one speed lower the action at every speed, so the greedy end position
hardly changes with the speed, and the robot without its ankle control has nothing else to
hold its speed with on the slopes. ``speed-reward-slopes`` is ``speed-tiles-slopes`` learning
from the speed reward (``reward = "speed"``, ``-0.1 |v_step - v_d|`` per step, -1 on a failure:
the seed's 0/-1 ranks every action that survives equal, so the frozen policy's choice among them
is a tie-break; this term ranks them by how well they hold the speed) from Q0 = -0.3 (an untried
action looks worse than one holding the speed within 0.3 m/s; from Q0 = 0 every action tried
looks worse than every untried one, and learning kept exploring: see docs/learning.md).

M2's studies (issue 10), each from M2's own learning task (:func:`~biped.tasks.twrl_config.
task_defaults`: both planes by two agents, sideways pushes up to 5 N s, M2's actions), at most
150 trials a run:

=====================  ==================================================================
study                  variants
=====================  ==================================================================
``m2-planes``          what is learned: frontal only, sagittal only, both (two agents),
                       joint (one agent)
``m2-random-start``    the first stance foot, a forward speed and a sway drawn each trial (at
                       most 200 trials: the issue's bar for a random start)
``m2-approximators``   CMAC / Gaussian RBF
``m2-ankle``           the stance ankle's pitch and roll controls on / off
``m2-generality``      the same config, untouched, on M2, on M2 with feet 1.5x wider, and on
                       M2 with legs twice as heavy
``m2-terrain-slopes``  issue 12: random slopes up to 0.1 rad, the tick knowing the slope
                       under each foot (``controller_terrain_knowledge = "local-slope"``),
                       from zero knowledge or from the flat agent :data:`M2_FLAT_AGENT`;
                       and from zero knowledge with the tick knowing the next step (the
                       swing ending on the ground where the foot lands), with end
                       positions or as corrections of the reference rules; and with the
                       sagittal agent told the ground (``terrain_knowledge``: the next
                       step's grade or the local slope), with end positions or corrections
``m2-terrain-stairs``  issue 12: 3 cm stairs up and down (a tread of 0.25 to 0.4 m drawn
                       per course), the tick knowing the next step (its stair path), from
                       zero knowledge or from the flat agent, the learner's state blind to
                       the ground; and from zero knowledge with the sagittal agent knowing
                       the next step (``terrain_knowledge``), as corrections of the rules
                       (:data:`M2_RULE_CORRECTIONS`), and both; and the corrections
                       learned until 10 trials in a row walk 100 s (session s26)
=====================  ==================================================================

Their held-out evaluation (``biped evaluate``) is 3D: :func:`run_protocol` runs them with
``episodes=None``, and ``variants`` picks which of their variants run.
"""

from __future__ import annotations

import math
import os
import statistics
from collections.abc import Sequence
from pathlib import Path

from biped.experiments.baselines import variant_baselines
from biped.experiments.files import write_json
from biped.experiments.seeds import run_seeds, seed_dir
from biped.robots.specs import M2Spec, SpringFlamingoSpec
from biped.tasks.twrl_config import TASK_DEFAULTS_3D, TWRLConfig, is_3d


def heavy_legged_params() -> tuple[str, ...]:
    """Spring Flamingo's legs three times heavier and 15 % longer (thigh and shin)."""
    s = SpringFlamingoSpec()
    return (
        f"thigh_mass_kg={3.0 * s.thigh_mass_kg:.6g}",
        f"shin_mass_kg={3.0 * s.shin_mass_kg:.6g}",
        f"foot_mass_kg={3.0 * s.foot_mass_kg:.6g}",
        f"thigh_length_m={1.15 * s.thigh_length_m:.6g}",
        f"shin_length_m={1.15 * s.shin_length_m:.6g}",
    )


def sole_box_inertia_kgm2(spec: M2Spec, foot_width_m: float) -> tuple[float, float, float]:
    """The principal inertia of a uniform box of M2's foot mass, its sole's length and depth and
    ``foot_width_m`` wide (kg m^2): M2's own ``foot_inertia_kgm2`` is this box's at its own
    width, to the 6 digits it is given with."""
    m, length, depth = spec.foot_mass_kg, spec.foot_length_m, spec.sole_below_ankle_m
    w = foot_width_m
    return (
        m * (w * w + depth * depth) / 12.0,
        m * (length * length + depth * depth) / 12.0,
        m * (length * length + w * w) / 12.0,
    )


def wide_footed_m2_params() -> tuple[str, ...]:
    """M2's feet 1.5 times wider, their inertia that of the wider sole (the mass kept).

    With the narrow foot's inertia (the study before commit of this line) the wide foot's roll
    about the ankle was a mode the simulator's explicit contact damping cannot hold: ``dt b_n
    sum(y_i^2) / I_roll`` = 2.11 at dt = 0.5 ms, b_n = 150 N s/m (0.94 on M2's own feet; 2 is
    the explicit damper's stability bound, :func:`biped.dynamics.contact.foot_rocking_damping`):
    the stance foot chattered from edge to edge, its centre of pressure nowhere near the one
    the ankle torques asked for, and every rule fell within 3 s of the learning task's start.
    """
    s = M2Spec()
    width = 1.5 * s.foot_width_m
    inertia = ",".join(f"{x:.6g}" for x in sole_box_inertia_kgm2(s, width))
    return (f"foot_width_m={width:.6g}", f"foot_inertia_kgm2={inertia}")


def heavy_legged_m2_params() -> tuple[str, ...]:
    """M2's legs twice as heavy (thigh, shin, ankle link and foot)."""
    s = M2Spec()
    names = ("thigh_mass_kg", "shin_mass_kg", "ankle_link_mass_kg", "foot_mass_kg")
    return tuple(f"{name}={2.0 * getattr(s, name):.6g}" for name in names)


def protocol_variants(name: str, base: TWRLConfig | None = None) -> list[tuple[str, TWRLConfig]]:
    """The (label, config) variants of protocol ``name`` (see the module's table)."""
    base = base if base is not None else TWRLConfig()
    if name == "ankle":
        return [
            ("ankle control", base.replace(ankle_control=True)),
            ("no ankle control", base.replace(ankle_control=False)),
        ]
    if name == "random-start":
        return [("random start", base.replace(random_start=True))]
    if name == "approximators":
        return [(kind, base.replace(approximator=kind)) for kind in ("table", "cmac", "grbf")]
    if name == "learn":
        return [(mode, base.replace(learn=mode)) for mode in ("end-position", "swing-time", "both")]
    if name == "resolution":
        low, high, _ = base.end_range_m
        return [
            (f"{step} m steps", base.replace(end_range_m=(low, high, step)))
            for step in (0.04, 0.02)
        ]
    if name == "generality":
        return [
            ("spring-flamingo", base),
            ("heavy legs x3, 15 % longer", base.replace(robot_params=heavy_legged_params())),
        ]
    if name in STUDY_CHANGES:
        study = base.replace(**STUDIES[name])
        return [(label, study.replace(**changes)) for label, changes in STUDY_CHANGES[name]]
    if name in STUDIES:
        study = base.replace(trace_decay=0.0, epsilon=0.0, max_trials=100, **STUDIES[name])
        labels = STUDY_LABELS.get(name, [label for label, _ in STATE_USE_CHANGES])
        changes = dict(STATE_USE_CHANGES)
        return [(label, study.replace(**changes[label])) for label in labels]
    known = ", ".join((*PROTOCOLS, *STUDIES))
    raise ValueError(f"protocol must be one of {known}; got {name!r}")


PROTOCOLS = ("ankle", "random-start", "approximators", "learn", "resolution", "generality")

#: Issue 12's random slopes (rad) and stairs: rises 3 to 8 cm, treads 0.25 to 0.4 m, drawn per
#: flight of a course of flights up and down, or per staircase up.
TERRAIN_MAX_SLOPE_RAD = 0.15
STAIRS_UP_AND_DOWN = "random-stairs:0.03..0.08:0.25..0.4"
STAIRS_UP = "stairs:0.03..0.08:0.25..0.4"
STAIRS_DOWN = "stairs:-0.08..-0.03:0.25..0.4"
#: The next step as Turkey Walking's tick and the learner's state both know it.
KNOWS_NEXT_STEP = {"controller_terrain_knowledge": "next-step", "terrain_knowledge": "next-step"}
#: ``terrain-stairs-q0``'s change of ``terrain-stairs``: a pessimistic start, Q0 = -0.5 with the
#: seed's 0/-1 reward: an untried action looks worse than one that survived (whose value the
#: 0 rewards pull up towards 0) and better than one that failed (pulled down to -1). At Q0 = -1,
#: the failure's own value, a failed action is no worse than an untried one and the greedy
#: choice never moves off its first tie.
STAIRS_Q0 = {"initial_value": -0.5}
#: ``terrain-stairs-q0``'s residual actions: corrections -0.08..0.08 m every 0.02 m added to
#: the ``raibert`` preset's end position, clipped to the default reach -0.05..0.35 m.
STAIRS_RESIDUAL = {"action_base": "raibert", "correction_range_m": (-0.08, 0.08, 0.02)}
#: ``terrain-stairs-validation``'s stopping rule: learning ends when, after a trial that walks
#: 100 s, the frozen policy also walks 4 of 5 validation courses (each a staircase of its own).
STAIRS_VALIDATION = {"validation_courses": 5, "validation_min_success": 0.8}
#: Its stricter rule: 9 of 10 validation courses.
STAIRS_STRICT_VALIDATION = {"validation_courses": 10, "validation_min_success": 0.9}
#: Nine validation staircases that stratify the range (session s25): the rise and the tread each
#: at the middles of the thirds of 0.03..0.08 m and 0.25..0.4 m, every pair, 8 of 9 needed. The
#: range's own corners are out of reach: on (0.08 m, 0.25 m) none of s24's ten frozen agents up
#: nor the best constant walks 100 s, on (0.03 m, 0.4 m) two agents do (docs/learning.md).
STRATIFIED_RISES_M = (0.0383, 0.055, 0.0717)
STRATIFIED_TREADS_M = (0.275, 0.325, 0.375)


def stratified_validation(sign: float, min_success: float = 0.85) -> dict:
    """The stopping rule on the nine stratified staircases, up (``sign`` 1) or down (-1), 8 of
    them needed (``min_success`` 0.85; 0.75: 7)."""
    terrains = tuple(
        f"stairs:{sign * rise!r}:{tread!r}"
        for rise in STRATIFIED_RISES_M
        for tread in STRATIFIED_TREADS_M
    )
    return {
        "validation_courses": len(terrains),
        "validation_min_success": min_success,
        "validation_terrains": terrains,
    }


#: The learner told the next riser's rise and distance instead of the next step's grade.
KNOWS_NEXT_RISER = {"terrain_knowledge": "next-riser"}
#: The flat-ground agent ``init-agent-slopes`` starts from, relative to the repository (where
#: ``biped sweep`` runs): seed 0 of the defaults on flat ground, what ``biped learn
#: spring-flamingo --out DIR`` writes (a test checks that it still does).
FLAT_AGENT = "docs/results-data/agents/spring-flamingo-flat-seed0/checkpoint.npz"

#: M2's learning task, as changes of :class:`TWRLConfig` (``task_defaults("m2")``), at most
#: 150 trials a run: issue 10's bar is every seed within 150.
M2_TASK = {"robot": "m2", **TASK_DEFAULTS_3D, "max_trials": 150}
#: Issue 12's random slopes for M2 (rad).
M2_TERRAIN_MAX_SLOPE_RAD = 0.1
#: Issue 12's stairs for M2: 3 cm rises up or down, a tread of 0.25 to 0.4 m drawn per course.
M2_STAIRS_UP = "stairs:0.03:0.25..0.4"
M2_STAIRS_DOWN = "stairs:-0.03:0.25..0.4"
#: ``m2-terrain-slopes``' corrections variant: each sagittal action a correction
#: (-0.08..0.08 m every 0.02) of the 3D ``raibert`` preset's end position, each frontal action
#: an outward correction (-0.06..0.06 m every 0.02) of the ``m2-reference`` preset's lateral
#: end, both rules followed through the swing (a zero correction is the ``m2-reference``
#: preset itself: :class:`~biped.tasks.planes.FollowingPlanePlacement`).
M2_RULE_CORRECTIONS = {"action_base": "raibert", "lateral_action_base": "m2-reference"}
#: The flat-ground agent ``m2-terrain-slopes`` starts from, relative to the repository: seed 0
#: of M2's task on flat ground (:data:`M2_TASK`), what ``biped learn m2 --max-trials 150 --out
#: DIR`` writes.
M2_FLAT_AGENT = "docs/results-data/agents/m2-flat-seed0/checkpoint.npz"

#: ``pushes-10-fast``'s task: pushes up to 10 N s (0.70 m/s of Spring Flamingo's 14.2 kg) on a
#: walk commanded at 1.0 m/s (the ankle control's set point and the rules' v_d), failing only
#: outside -1..1.8 m/s (a 10 N s push alone takes a walk at 1.0 m/s to 0.3 or 1.7 m/s), with the
#: learner's hip-speed state over the same window (the default box, -0.1..1.3 m/s, would clip
#: the speeds a push leaves). At the seed's 0.5 m/s and window no walk survives a 10 N s push:
#: the window is 1.4 m/s wide, a push moves the speed by 0.7 m/s either way (docs/learning.md).
PUSHES_10_FAST = {
    "pushes_max_ns": 10.0,
    "desired_speed_mps": 1.0,
    "speed_window_mps": (-1.0, 1.8),
    "state_lower": (-1.0, -0.1, -0.1),
    "state_upper": (1.8, 0.4, 0.7),
}

#: The studies of what makes the learner use its state: the base of each.
#: The task of the slope studies that differ only in their variants (stopping rule, tiles, reward):
#: random slopes up to 0.1 rad, no ankle control, the tick and the learner knowing the local
#: slope, end positions 0.15..0.31 m every 0.02 m.
SLOPES_KNOWING_FINE_ACTIONS = {
    "ankle_control": False,
    "terrain": "random-slopes:0.1",
    "end_range_m": (0.15, 0.31, 0.02),
    "terrain_knowledge": "local-slope",
}

#: ``residual-slopes``' task: that of the slope studies with the actions corrections of
#: Raibert's end position (``action_base`` "raibert", the ``raibert`` preset with its summed
#: speed error; -0.08..0.08 m every 0.02 m), the end position clipped to the preset's own reach
#: -0.05..0.25 m, so that the zero correction is the Raibert baseline itself. The reach
#: matters: on 10 courses of evaluation seed 0 the zero correction walked 9 with 0.25 m, 0 with
#: 0.29 m (at 1 m/s Raibert's rule asks for 0.3 m, which there brakes the robot backwards).
RESIDUAL_SLOPES = {
    **SLOPES_KNOWING_FINE_ACTIONS,
    "end_range_m": (-0.05, 0.25, 0.04),
    "action_base": "raibert",
    "correction_range_m": (-0.08, 0.08, 0.02),
}

#: ``residual-clipped-slopes``' task: ``residual-slopes``' with each correction added to the
#: preset's end position *after* the preset's own clip to -0.05..0.25 m (``action_base``
#: "raibert-clipped"), the sum clipped to -0.05..0.29 m. Why, measured (20 held-out terrains of
#: evaluation seed 0, one at a time, docs/learning.md): from about 0.8 m/s Raibert's rule with
#: its summed error asks for more than 0.25 m, so with the base "raibert" every correction of
#: -0.08..0.08 m ends at 0.25 m there (no action differs where the walks fail); the preset with
#: its reach cut to 0.23 m below 1.1 m/s walks 18 of 20 terrains (16 with the rule shifted by
#: 1e-4 m), the preset 12.
RESIDUAL_CLIPPED_SLOPES = {
    **RESIDUAL_SLOPES,
    "action_base": "raibert-clipped",
    "end_range_m": (-0.05, 0.29, 0.04),
}

#: ``capped-slopes``' task: ``residual-slopes``' with each action a reach cap on the ``raibert``
#: preset's end position (``action_base`` "raibert-capped": the preset's rule with its summed
#: speed error, clipped to -0.05 m .. the cap), the caps 0.19..0.31 m every 0.02 m: the middle
#: one, 0.25 m, is the preset (what a frozen agent that learned nothing walks), and 0.23 m the
#: cap of the hand rule s24 measured best (the reach 0.23 m below 1.1 m/s, 0.25 m above: 0.90 of
#: the 20 held-out terrains, 0.78 on average over five round-off shifts, the preset 0.60 and
#: 0.51), which no correction could express.
CAPPED_SLOPES = {
    **{k: v for k, v in RESIDUAL_SLOPES.items() if k != "correction_range_m"},
    "action_base": "raibert-capped",
    "end_range_m": (0.19, 0.31, 0.02),
}

#: ``residual-speed-commands``' task: ``speed-commands-q0``'s (commands drawn per trial from
#: 0.3..0.9 m/s and changed every 20 to 40 s, the speed reward, Q0 = -1, three successes in a
#: row) with each action a correction of -0.08..0.08 m every 0.02 m added to the ``raibert``
#: preset's end position (its summed speed error included), whose v_d is the command, clipped
#: to the preset's own reach -0.05..0.25 m (the zero correction is the Raibert baseline). The
#: reach is enough, measured (docs/learning.md): with 0.3, 0.6 or 0.9 m/s held, the zero
#: correction asks for more than 0.25 m at 5 of 104, 18 of 167 and 2 of 210 touchdowns, at most
#: 0.258 m; on 4 walks of changing commands at 7 to 23 of 149 to 188, at most 0.281 m, at the
#: steps where the speed overshoots a raised command. Held every step, 0.27 m and beyond fall
#: at 0.6 and 0.9 m/s: a wider reach would let corrections brake into a fall.
RESIDUAL_SPEED_COMMANDS = {
    "speed_command_mps": (0.3, 0.9),
    "reward": "speed",
    "initial_value": -1.0,
    "end_range_m": (-0.05, 0.25, 0.04),
    "action_base": "raibert",
    "correction_range_m": (-0.08, 0.08, 0.02),
}

STUDIES = {
    "state-use-no-ankle": {"ankle_control": False},
    "state-use-random": {"random_start": True},
    "state-use-slopes": {"ankle_control": False, "terrain": "random-slopes:0.1"},
    "terrain-knowledge-slopes": {
        "ankle_control": False,
        "terrain": "random-slopes:0.1",
        "end_range_m": (0.15, 0.31, 0.02),
    },
    "pushes": {"pushes_max_ns": 10.0},
    "pushes-5": {"pushes_max_ns": 5.0},
    "pushes-8": {"pushes_max_ns": 8.0},
    "pushes-10-fast": PUSHES_10_FAST,
    "speed-commands": {"speed_command_mps": (0.3, 0.9), "reward": "speed"},
    "speed-commands-q0": {
        "speed_command_mps": (0.3, 0.9),
        "reward": "speed",
        "initial_value": -1.0,
    },
    "residual-speed-commands": RESIDUAL_SPEED_COMMANDS,
    "stopping-slopes": SLOPES_KNOWING_FINE_ACTIONS,
    "validation-slopes": SLOPES_KNOWING_FINE_ACTIONS,
    "speed-tiles-slopes": SLOPES_KNOWING_FINE_ACTIONS,
    "speed-reward-slopes": SLOPES_KNOWING_FINE_ACTIONS,
    "strict-validation-slopes": SLOPES_KNOWING_FINE_ACTIONS,
    "residual-slopes": RESIDUAL_SLOPES,
    "residual-strict-slopes": RESIDUAL_SLOPES,
    "residual-clipped-slopes": RESIDUAL_CLIPPED_SLOPES,
    "capped-slopes": CAPPED_SLOPES,
    "residual-pushes-10-fast": {
        **PUSHES_10_FAST,
        "end_range_m": (-0.05, 0.25, 0.04),
        "action_base": "raibert",
        "correction_range_m": (-0.08, 0.08, 0.02),
    },
    "terrain-slopes": {"terrain": f"random-slopes:{TERRAIN_MAX_SLOPE_RAD}"},
    "terrain-stairs": {"terrain": STAIRS_UP_AND_DOWN},
    "terrain-stairs-q0": {"terrain": STAIRS_UP_AND_DOWN, **STAIRS_Q0},
    "terrain-stairs-validation": {"terrain": STAIRS_UP, **KNOWS_NEXT_STEP},
    "init-agent-slopes": {"terrain": f"random-slopes:{TERRAIN_MAX_SLOPE_RAD}"},
    "m2-planes": M2_TASK,
    "m2-random-start": {**M2_TASK, "random_start": True, "max_trials": 200},  # its bar: 200
    "m2-approximators": M2_TASK,
    "m2-ankle": M2_TASK,
    "m2-generality": M2_TASK,
    "m2-terrain-slopes": {
        **M2_TASK,
        "terrain": f"random-slopes:{M2_TERRAIN_MAX_SLOPE_RAD}",
        "controller_terrain_knowledge": "local-slope",
    },
    "m2-terrain-stairs": {
        **M2_TASK,
        "terrain": M2_STAIRS_UP,
        "controller_terrain_knowledge": "next-step",
    },
}

#: ``speed-tiles-slopes``' changes: CMAC tiles 0.6 m/s wide along the hip speed, learning ended
#: by 4 of 5 validation courses.
SPEED_TILES_VALIDATION = {
    "validation_courses": 5,
    "validation_min_success": 0.8,
    "cmac_tile_width": (0.6, 0.5, 0.8),
}

#: ``speed-reward-slopes``' changes: those of ``speed-tiles-slopes`` and the speed reward,
#: ``-0.1 |v_step - 0.5 m/s|`` per step, from Q0 = -0.3.
SPEED_REWARD_SLOPES = {
    **SPEED_TILES_VALIDATION,
    "reward": "speed",
    "speed_error_weight_per_mps": 0.1,
    "initial_value": -0.3,
}

#: Studies whose variants are their own changes from the defaults (lambda 0.5, 200 trials),
#: not :data:`STATE_USE_CHANGES` from Q(0).
STUDY_CHANGES = {
    "terrain-knowledge-slopes": (
        ("local slope", {"terrain_knowledge": "local-slope"}),
        ("no terrain knowledge", {}),
    ),
    "pushes": (("pushes up to 10 N s", {}),),
    "pushes-5": (("pushes up to 5 N s", {}),),
    "pushes-8": (("pushes up to 8 N s", {}),),
    "pushes-10-fast": (
        ("pushes up to 10 N s, 1.0 m/s, window -1..1.8 m/s", {}),
        ("the same, speed tiles 0.6 m/s", {"cmac_tile_width": (0.6, 0.5, 0.8)}),
        (
            "speed tiles 0.6 m/s, 3 in a row",
            {"cmac_tile_width": (0.6, 0.5, 0.8), "success_trials": 3},
        ),
    ),
    "speed-commands": (("commands 0.3..0.9 m/s, speed reward", {}),),
    "speed-commands-q0": (("Q0 = -1, 3 in a row", {"success_trials": 3}),),
    "residual-speed-commands": (
        ("Raibert + correction, Q0 = -1, 3 in a row", {"success_trials": 3}),
    ),
    "stopping-slopes": (
        ("first success", {}),
        ("3 in a row", {"success_trials": 3}),
    ),
    "validation-slopes": (
        (
            "5 validation courses, 4 needed",
            {"validation_courses": 5, "validation_min_success": 0.8},
        ),
    ),
    "speed-tiles-slopes": (
        (
            "speed tiles 0.6 m/s, 5 validation courses, 4 needed",
            {
                "validation_courses": 5,
                "validation_min_success": 0.8,
                "cmac_tile_width": (0.6, 0.5, 0.8),
            },
        ),
    ),
    "speed-reward-slopes": (("speed reward w 0.1, Q0 -0.3", SPEED_REWARD_SLOPES),),
    "strict-validation-slopes": (
        (
            "speed reward, 10 validation courses, 9 needed",
            {**SPEED_REWARD_SLOPES, "validation_courses": 10, "validation_min_success": 0.9},
        ),
    ),
    "residual-slopes": (
        ("Raibert + correction, speed reward, 5 validation courses, 4 needed",
         SPEED_REWARD_SLOPES),
    ),
    "residual-strict-slopes": (
        ("Raibert + correction, speed reward, 10 validation courses, 9 needed",
         {**SPEED_REWARD_SLOPES, "validation_courses": 10, "validation_min_success": 0.9}),
    ),  # fmt: skip
    "residual-clipped-slopes": (
        ("clipped Raibert + correction, speed reward, 5 validation courses, 4 needed",
         SPEED_REWARD_SLOPES),
        # Q0 -1: an untried correction looks no better than a failure, so the learner keeps
        # the zero correction (the middle action, tried first) wherever it has not failed, and
        # the frozen policy does not pick untried corrections.
        ("clipped Raibert + correction, speed reward, Q0 -1, 5 validation courses, 4 needed",
         {**SPEED_REWARD_SLOPES, "initial_value": -1.0}),
    ),  # fmt: skip
    "capped-slopes": (
        ("Raibert with a learned reach cap, speed reward, 5 validation courses, 4 needed",
         SPEED_REWARD_SLOPES),
        # Session s26, learning longer (terrain-stairs-validation's mechanism): N trials in a
        # row that walk 100 s, then the same validation.
        ("Raibert with a learned reach cap, speed reward, 10 in a row, 4 of 5",
         {**SPEED_REWARD_SLOPES, "success_trials": 10}),
        ("Raibert with a learned reach cap, speed reward, 3 in a row, 4 of 5",
         {**SPEED_REWARD_SLOPES, "success_trials": 3}),
        ("Raibert with a learned reach cap, speed reward, 5 in a row, 4 of 5",
         {**SPEED_REWARD_SLOPES, "success_trials": 5}),
        # Session s27: the 10-in-a-row variant with uniformly random actions on 5 % of steps.
        ("Raibert with a learned reach cap, speed reward, 10 in a row, 4 of 5, epsilon 0.05",
         {**SPEED_REWARD_SLOPES, "success_trials": 10, "epsilon": 0.05}),
        # Session s27: the 10-in-a-row variant with credit over more steps (lambda 0.9, not 0.5).
        ("Raibert with a learned reach cap, speed reward, 10 in a row, 4 of 5, trace decay 0.9",
         {**SPEED_REWARD_SLOPES, "success_trials": 10, "trace_decay": 0.9}),
        # Session s28: the same credit with the validation asked after 5 in a row, not 10 (with
        # 10, three of the four seeds 0..6 that never stopped had walked ten in a row, and every
        # validation then failed: more validations, the same 4 of 5 courses as the filter).
        ("Raibert with a learned reach cap, speed reward, 5 in a row, 4 of 5, trace decay 0.9",
         {**SPEED_REWARD_SLOPES, "success_trials": 5, "trace_decay": 0.9}),
        # Session s28: that, with a stricter filter: 8 of 10 validation courses (the first five
        # the same courses; the preset walks 6 of the 10).
        ("Raibert with a learned reach cap, speed reward, 5 in a row, 8 of 10, trace decay 0.9",
         {**SPEED_REWARD_SLOPES, "success_trials": 5, "trace_decay": 0.9,
          "validation_courses": 10}),
    ),  # fmt: skip
    "residual-pushes-10-fast": (
        ("Raibert + correction, speed tiles 0.6 m/s", {"cmac_tile_width": (0.6, 0.5, 0.8)}),
    ),
    "terrain-slopes": (
        ("blind", {}),
        ("the tick knows the slope", {"controller_terrain_knowledge": "local-slope"}),
    ),
    "terrain-stairs": (
        ("up, the tick knows the next step",
         {"terrain": STAIRS_UP, "controller_terrain_knowledge": "next-step"}),
        ("up, the tick and the learner know the next step",
         {"terrain": STAIRS_UP, **KNOWS_NEXT_STEP}),
        ("down, the tick knows the next step",
         {"terrain": STAIRS_DOWN, "controller_terrain_knowledge": "next-step"}),
        ("down, the tick and the learner know the next step",
         {"terrain": STAIRS_DOWN, **KNOWS_NEXT_STEP}),
        ("down, the tick and the learner know the next step, 3 in a row",
         {"terrain": STAIRS_DOWN, **KNOWS_NEXT_STEP, "success_trials": 3}),
        ("up and down, the tick knows the next step",
         {"controller_terrain_knowledge": "next-step"}),
    ),  # fmt: skip
    "terrain-stairs-q0": (
        ("up, Q0 -0.5", {"terrain": STAIRS_UP, **KNOWS_NEXT_STEP}),
        ("up, the learner blind, Q0 -0.5",
         {"terrain": STAIRS_UP, "controller_terrain_knowledge": "next-step"}),
        ("down, Q0 -0.5", {"terrain": STAIRS_DOWN, **KNOWS_NEXT_STEP}),
        ("down, Q0 -0.5, 3 in a row",
         {"terrain": STAIRS_DOWN, **KNOWS_NEXT_STEP, "success_trials": 3}),
        ("down, Raibert + correction, Q0 -0.5",
         {"terrain": STAIRS_DOWN, **KNOWS_NEXT_STEP, **STAIRS_RESIDUAL}),
    ),  # fmt: skip
    "terrain-stairs-validation": (
        ("up, speed reward, 5 validation courses, 4 needed", SPEED_REWARD_SLOPES),
        ("down, speed reward, 5 validation courses, 4 needed",
         {"terrain": STAIRS_DOWN, **SPEED_REWARD_SLOPES}),
        ("down, Q0 -0.5, 5 validation courses, 4 needed",
         {"terrain": STAIRS_DOWN, **STAIRS_Q0, **STAIRS_VALIDATION}),
        ("down, Q0 -0.5, 10 validation courses, 9 needed",
         {"terrain": STAIRS_DOWN, **STAIRS_Q0, **STAIRS_STRICT_VALIDATION}),
        ("up, speed reward, Q0 -0.6, 4 of 5", {**SPEED_REWARD_SLOPES, "initial_value": -0.6}),
        ("up, speed reward, Q0 -1, 4 of 5", {**SPEED_REWARD_SLOPES, "initial_value": -1.0}),
        ("up, speed reward, 10 validation courses, 9 needed",
         {**SPEED_REWARD_SLOPES, **STAIRS_STRICT_VALIDATION}),
        ("up, the learner blind, speed reward, 4 of 5",
         {**SPEED_REWARD_SLOPES, "terrain_knowledge": "none"}),
        # Residual actions: corrections of the raibert preset's end position (STAIRS_RESIDUAL).
        ("up, Raibert + correction, speed reward, 4 of 5",
         {**SPEED_REWARD_SLOPES, **STAIRS_RESIDUAL}),
        ("down, Raibert + correction, speed reward, 4 of 5",
         {"terrain": STAIRS_DOWN, **SPEED_REWARD_SLOPES, **STAIRS_RESIDUAL}),
        # Session s25: the validation set stratified over the range, and the learner told the
        # next riser's rise and distance (terrain knowledge "next-riser").
        ("up, speed reward, 9 stratified validation staircases, 8 needed",
         {**SPEED_REWARD_SLOPES, **stratified_validation(1.0)}),
        ("down, speed reward, 9 stratified validation staircases, 8 needed",
         {"terrain": STAIRS_DOWN, **SPEED_REWARD_SLOPES, **stratified_validation(-1.0)}),
        ("up, the learner knowing the next riser, speed reward, 4 of 5",
         {**SPEED_REWARD_SLOPES, **KNOWS_NEXT_RISER}),
        ("down, the learner knowing the next riser, speed reward, 4 of 5",
         {"terrain": STAIRS_DOWN, **SPEED_REWARD_SLOPES, **KNOWS_NEXT_RISER}),
        ("up, speed reward, 9 stratified validation staircases, 7 needed",
         {**SPEED_REWARD_SLOPES, **stratified_validation(1.0, 0.75)}),
        ("down, speed reward, 9 stratified validation staircases, 7 needed",
         {"terrain": STAIRS_DOWN, **SPEED_REWARD_SLOPES, **stratified_validation(-1.0, 0.75)}),
        # Learning longer: 10 trials in a row that walk 100 s before the validation.
        ("up, speed reward, 10 in a row, 4 of 5", {**SPEED_REWARD_SLOPES, "success_trials": 10}),
        ("down, speed reward, 10 in a row, 4 of 5",
         {"terrain": STAIRS_DOWN, **SPEED_REWARD_SLOPES, "success_trials": 10}),
    ),  # fmt: skip
    "init-agent-slopes": (
        ("from zero knowledge", {}),
        ("from the flat agent", {"init_agent": FLAT_AGENT}),
    ),
    "m2-planes": (
        ("frontal", {"learn_planes": "frontal"}),
        ("sagittal", {"learn_planes": "sagittal"}),
        ("both", {}),
        ("joint", {"learn_planes": "joint"}),
    ),
    "m2-random-start": (("random start", {}),),
    "m2-approximators": (("cmac", {}), ("grbf", {"approximator": "grbf"})),
    "m2-ankle": (("ankle control", {}), ("no ankle control", {"ankle_control": False})),
    "m2-terrain-slopes": (
        ("from zero knowledge", {}),
        ("from the flat agent", {"init_agent": M2_FLAT_AGENT}),
        (
            "from zero knowledge, the tick knowing the next step",
            {"controller_terrain_knowledge": "next-step"},
        ),
        (
            "corrections of the rules, the tick knowing the next step",
            {"controller_terrain_knowledge": "next-step", **M2_RULE_CORRECTIONS},
        ),
        (
            "corrections of the rules, 5 validation courses, 4 needed",
            {
                "controller_terrain_knowledge": "next-step",
                **M2_RULE_CORRECTIONS,
                "validation_courses": 5,
                "validation_min_success": 0.8,
            },
        ),
        (
            "the tick and the learner knowing the next step",
            {"controller_terrain_knowledge": "next-step", "terrain_knowledge": "next-step"},
        ),
        ("the learner knowing the local slope", {"terrain_knowledge": "local-slope"}),
        (
            "corrections of the rules, the tick and the learner knowing the next step",
            {
                "controller_terrain_knowledge": "next-step",
                **M2_RULE_CORRECTIONS,
                "terrain_knowledge": "next-step",
            },
        ),
        (
            "corrections of the rules, the learner knowing the local slope",
            {**M2_RULE_CORRECTIONS, "terrain_knowledge": "local-slope"},
        ),
    ),
    "m2-terrain-stairs": (
        ("up, from zero knowledge", {}),
        ("up, from the flat agent", {"init_agent": M2_FLAT_AGENT}),
        ("down, from zero knowledge", {"terrain": M2_STAIRS_DOWN}),
        ("down, from the flat agent", {"terrain": M2_STAIRS_DOWN, "init_agent": M2_FLAT_AGENT}),
        ("up, the learner knowing the next step", {"terrain_knowledge": "next-step"}),
        ("up, corrections of the rules", M2_RULE_CORRECTIONS),
        (
            "up, corrections of the rules, the learner knowing the next step",
            {**M2_RULE_CORRECTIONS, "terrain_knowledge": "next-step"},
        ),
        (
            "down, the learner knowing the next step",
            {"terrain": M2_STAIRS_DOWN, "terrain_knowledge": "next-step"},
        ),
        ("down, corrections of the rules", {"terrain": M2_STAIRS_DOWN, **M2_RULE_CORRECTIONS}),
        (
            "down, corrections of the rules, the learner knowing the next step",
            {"terrain": M2_STAIRS_DOWN, **M2_RULE_CORRECTIONS, "terrain_knowledge": "next-step"},
        ),
        # Learning longer, as Spring Flamingo's stairs did: 10 trials in a row that walk 100 s.
        (
            "up, corrections of the rules, 10 in a row",
            {**M2_RULE_CORRECTIONS, "success_trials": 10},
        ),
        (
            "down, corrections of the rules, 10 in a row",
            {"terrain": M2_STAIRS_DOWN, **M2_RULE_CORRECTIONS, "success_trials": 10},
        ),
    ),
    "m2-generality": (
        ("m2", {}),
        ("feet 1.5x wider", {"robot_params": wide_footed_m2_params()}),
        ("legs 2x heavier", {"robot_params": heavy_legged_m2_params()}),
    ),
}

#: M2's studies (issue 10); their held-out evaluation is not the planar baselines'.
M2_STUDIES = tuple(name for name in STUDIES if name.startswith("m2-"))

#: The variants of a study that runs only some of :data:`STATE_USE_CHANGES` (the others: all).
STUDY_LABELS = {
    "state-use-slopes": ["Q(0)", "lambda 0.5", "lambda 0.9", "speed tiles 0.4 m/s"],
}

#: One change at a time from one-step Q-learning (lambda 0, epsilon 0, the default tiles and
#: actions): the variants of every study.
STATE_USE_CHANGES = (
    ("Q(0)", {}),
    ("lambda 0.5", {"trace_decay": 0.5}),
    ("lambda 0.9", {"trace_decay": 0.9}),
    ("epsilon 0.05", {"epsilon": 0.05}),
    ("speed tiles 0.4 m/s", {"cmac_tile_width": (0.4, 0.5, 0.8)}),
    ("0.02 m actions", {"end_range_m": (-0.05, 0.35, 0.02)}),
    ("lambda 0.9, speed tiles 0.4 m/s", {"trace_decay": 0.9, "cmac_tile_width": (0.4, 0.5, 0.8)}),
)


def quantile(values: Sequence[float], p: float) -> float:
    """The ``p`` quantile, linear between order statistics; +inf (a failed run) stays +inf."""
    ordered = sorted(values)
    if not ordered:
        return math.nan
    x = p * (len(ordered) - 1)
    i = math.floor(x)
    j = min(i + 1, len(ordered) - 1)
    low, high = ordered[i], ordered[j]
    if math.isinf(low) or math.isinf(high):
        return high if x > i else low
    return low + (high - low) * (x - i)


def trial_quantiles(summaries: Sequence[dict]) -> dict:
    """Runs, successes, median, quartiles and range of trials to success (a failure is +inf)."""
    trials = [s["trials_to_success"] if s["success"] else math.inf for s in summaries]
    return {
        "runs": len(summaries),
        "successes": sum(1 for s in summaries if s["success"]),
        "trials_median": quantile(trials, 0.5),
        "trials_q1": quantile(trials, 0.25),
        "trials_q3": quantile(trials, 0.75),
        "trials_min": min(trials, default=math.nan),
        "trials_max": max(trials, default=math.nan),
    }


def trial_statistics(summaries: Sequence[dict]) -> dict:
    """:func:`trial_quantiles`, and the median wall and simulated seconds of the runs."""
    return {
        **trial_quantiles(summaries),
        "wall_s_median": statistics.median(s["wall_s"] for s in summaries),
        "sim_s_median": statistics.median(s["sim_s"] for s in summaries),
    }


def run_protocol(
    name: str,
    root: str | os.PathLike[str],
    seeds: Sequence[int],
    max_workers: int | None = None,
    base: TWRLConfig | None = None,
    episodes: int | None = 20,
    evaluation_seed: int = 0,
    variants: Sequence[str] | None = None,
    lockstep: int = 1,
    lockstep_physics: str = "stack",
    batch: int = 1,
) -> dict:
    """Run every variant of protocol ``name`` over ``seeds``; write and return its summary.

    ``lockstep`` > 1 learns each variant's seeds in groups of that many in lockstep slots on
    ``lockstep_physics`` (:func:`~biped.experiments.seeds.run_seeds`).

    With ``episodes`` (None: no evaluation), each variant's summary also holds ``held_out``,
    its seeds' frozen agents on ``episodes`` held-out episodes of ``evaluation_seed``, and
    ``baselines`` on the same episodes (:mod:`biped.experiments.baselines`), cached under
    ``root/evaluations``; M2's studies (:data:`M2_STUDIES`) take ``episodes=None``.
    ``variants`` (labels) runs only those; the summary then holds only them. ``batch`` > 1
    walks each evaluation's episodes that many in lockstep on the batch simulator.
    """
    chosen = protocol_variants(name, base)
    labels = [label for label, _ in chosen]
    if variants is not None:
        unknown = [v for v in variants if v not in labels]
        if unknown:
            raise ValueError(
                f"variants of {name!r} are {', '.join(labels)}; got {', '.join(unknown)}"
            )
        chosen = [(label, config) for label, config in chosen if label in variants]
    if name in M2_STUDIES and episodes is not None:
        raise ValueError(
            f"protocol {name!r} is M2's: run it with episodes=None and evaluate its agents "
            "with `biped evaluate` (the planar baselines are not M2's)"
        )
    out = Path(root) / name
    result = {"protocol": name, "seeds": list(seeds), "variants": []}
    for label, config in chosen:
        summaries = run_seeds(
            config, seeds, out / _slug(label), max_workers, lockstep, lockstep_physics
        )
        evaluation = None
        if episodes is not None:
            run_dirs = [seed_dir(out / _slug(label), s) for s in seeds]
            evaluation = variant_baselines(
                config, seeds, run_dirs, episodes, evaluation_seed, max_workers,
                Path(root) / "evaluations", batch,
            )  # fmt: skip
        result["variants"].append(variant_summary(label, config, summaries, evaluation))
        write_json(out / "summary.json", result)
    return result


def variant_summary(
    label: str,
    config: TWRLConfig,
    summaries: Sequence[dict],
    evaluation: tuple[dict, dict] | None = None,
    folder: str | None = None,
) -> dict:
    """One variant of a protocol summary: its runs' statistics and curves, and its evaluation.

    ``summaries`` are its runs' (:func:`~biped.experiments.run.run_learning`), in seed order;
    ``evaluation`` is what :func:`~biped.experiments.baselines.variant_baselines` returns for
    them (``held_out`` and ``baselines``), or None; ``folder`` is the runs' directory (by
    default the label's slug).
    """
    variant = {
        "label": label,
        "dir": folder if folder is not None else _slug(label),
        "config": config.to_dict(),
        "statistics": trial_statistics(summaries),
        "trials_to_success": [s["trials_to_success"] for s in summaries],
        "walk_s_per_trial": [s["walk_s_per_trial"] for s in summaries],
        "wall_s": [s["wall_s"] for s in summaries],
        "greedy_slope_s": [s.get("greedy_slope_s") for s in summaries],
        **(
            {"greedy_correction_slope_s": [s.get("greedy_correction_slope_s") for s in summaries]}
            if config.action_base != "none" and not is_3d(config.robot)
            else {}
        ),
        **(
            {"greedy_partial_slope_s": [s.get("greedy_partial_slope_s") for s in summaries]}
            if config.speed_command_mps and not is_3d(config.robot)
            else {}
        ),
        **(
            {
                "greedy_correction_partial_slope_s": [
                    s.get("greedy_correction_partial_slope_s") for s in summaries
                ]
            }
            if config.speed_command_mps and config.action_base != "none"
            and not is_3d(config.robot)
            else {}
        ),
        "q_max_visited": [s.get("q_max_visited") for s in summaries],
    }
    if evaluation is not None:
        held_out, baselines = evaluation
        drops = baselines["constant_dropping"]
        drops["statistics"] = trial_quantiles(
            [{"success": t is not None, "trials_to_success": t} for t in drops["trials_to_success"]]
        )
        variant.update(held_out=held_out, baselines=baselines)
    return variant


def _slug(label: str) -> str:
    return "".join(c if c.isalnum() else "-" for c in label.lower()).strip("-").replace("--", "-")


def main(argv: list[str] | None = None) -> int:
    """``python -m biped.experiments.protocols RUNS_DIR [PROTOCOL ...] [--seeds N]``.

    The older spelling of ``biped sweep --protocol NAME --out RUNS_DIR`` (which it runs).
    """
    import argparse

    from biped.experiments.sweep import run_sweep
    from biped.experiments.sweep_spec import protocol_spec

    parser = argparse.ArgumentParser(
        description="Run the seed's protocols over many seeds (as `biped sweep --protocol`)."
    )
    parser.add_argument("runs_dir")
    # Checked below, not by argparse's choices, which refuse an empty list for nargs="*".
    parser.add_argument(
        "protocols",
        nargs="*",
        help=f"of {', '.join(PROTOCOLS)} (default: all), or a study: {', '.join(STUDIES)}",
    )
    parser.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1")
    parser.add_argument("--workers", type=int, default=None, help="processes (cpu count)")
    parser.add_argument(
        "--episodes", type=int, default=20, help="held-out episodes of each agent and baseline"
    )
    parser.add_argument("--evaluation-seed", type=int, default=0, help="their seed")
    parser.add_argument(
        "--no-evaluation", action="store_true", help="learning only: no held-out evaluation"
    )
    args = parser.parse_args(argv)
    unknown = [name for name in args.protocols if name not in (*PROTOCOLS, *STUDIES)]
    if unknown:
        known = ", ".join((*PROTOCOLS, *STUDIES))
        parser.error(f"protocol must be one of {known}; got {', '.join(unknown)}")
    episodes = None if args.no_evaluation else args.episodes
    specs = [
        protocol_spec(name, range(args.seeds), episodes, args.evaluation_seed)
        for name in args.protocols or PROTOCOLS
    ]
    outcome = run_sweep(specs, args.runs_dir, args.workers)
    for name, result in outcome.summaries.items():
        for v in result["variants"]:
            print(name, v["label"], v["statistics"], flush=True)
    return 1 if outcome.errors else 0


if __name__ == "__main__":
    raise SystemExit(main())
