"""The figures of ``biped plot DIR``: learning curves, a trial's gait, the learned value map.

A 3D robot's run (M2) gets the same figures: its gait's strip is drawn from its own skeleton,
from the side and from behind (:mod:`biped.viz.walk_plots`), and each of its agents has a value
map: the sagittal one as for a planar robot, the frontal one over the lateral state. The joint
agent's state has five dimensions and its actions pair a sagittal with a lateral placement, so
no two-dimensional map shows it: it is skipped, with a note saying so.

``DIR`` is one run directory (it has ``trials.csv``) or any directory above run directories
(a protocol's, with a run per seed): the learning curves then have one curve per seed, a panel
per variant.
"""

from __future__ import annotations

import csv
import math
import os
from pathlib import Path

from biped.console import note
from biped.experiments.checkpoint import load_checkpoint
from biped.experiments.replay import record_trial, run_config
from biped.experiments.state_use import (
    HIP_SPEED_INDEX,
    greedy_end_positions,
    partial_placement_slope,
    placement_slope,
)
from biped.tasks.twrl import (
    action_set,
    agent_box,
    agent_names,
    frontal_action_set,
    frontal_box,
    knows_riser,
    knows_slope,
    state_box,
)
from biped.viz.learning_curves import plot_learning_curves
from biped.viz.value_map import plot_value_map

#: Axis labels of the learner's state, in its order.
STATE_LABELS = (
    "hip speed v_hip_x+ (m/s)",
    "landed ankle ahead of hip d_ha_x+ (m)",
    "step length d_step+ (m)",
    "commanded speed v_d (m/s)",  # with speed commands
)


def state_labels(config) -> tuple[str, ...]:
    """The axis labels of ``config``'s sagittal state, in :func:`~biped.tasks.twrl.state_box`'s
    order: the seed's three, the command with speed commands, then what the learner knows of
    the ground (the slope under the landed foot; the next riser's rise and distance)."""
    labels = STATE_LABELS[:3] + (STATE_LABELS[3:] if config.speed_command_mps else ())
    if knows_slope(config):
        labels += ("ground slope under the landed foot (rad)",)
    if knows_riser(config):
        labels += ("next riser's rise (m)", "distance to the next riser (m)")
    return labels
#: Axis labels of the frontal agent's state, in the order of
#: :data:`~biped.tasks.frontal.FRONTAL_STATE_NAMES`.
FRONTAL_STATE_LABELS = (
    "lateral hip speed outward v_hip_y+ (m/s)",
    "landed ankle outward of hip d_ha_y+ (m)",
    "body roll outward (rad)",  # with frontal_roll_state
)


def find_runs(root: str | os.PathLike[str]) -> list[Path]:
    """Run directories at or below ``root`` (those with a ``trials.csv``), sorted."""
    root = Path(root)
    if not root.is_dir():
        raise ValueError(f"{root} is not a directory")
    runs = sorted(p.parent for p in root.rglob("trials.csv"))
    if not runs:
        raise ValueError(f"{root} holds no run directory (no trials.csv below it)")
    return runs


def walk_times(run_dir: Path) -> list[float]:
    """The walking time of each trial of a run (s).

    Raises
    ------
    ValueError
        Naming the file, if ``trials.csv`` is not a table with a ``walk_s`` column of numbers.
    """
    path = run_dir / "trials.csv"
    try:
        with path.open(newline="", encoding="utf-8") as f:
            times = [float(row["walk_s"]) for row in csv.DictReader(f)]
    except (KeyError, ValueError, TypeError, csv.Error) as err:
        raise ValueError(f"{path}: not a run's trials.csv ({type(err).__name__}: {err})") from None
    if not all(math.isfinite(t) and t >= 0.0 for t in times):
        raise ValueError(f"{path}: walk_s holds a negative or non-finite time")
    return times


def plot_runs(
    root: str | os.PathLike[str],
    out_dir: str | os.PathLike[str],
    trial: int | None = None,
    gait: bool = True,
) -> list[Path]:
    """Draw the figures of ``root`` into ``out_dir``; return their paths.

    Always the learning curves. For a single run also the value map of its agent and, if
    ``gait``, the gait of trial ``trial`` (the last trial by default: for a successful run, the
    walk that succeeded).
    """
    root = Path(root)
    out = Path(out_dir)
    runs = find_runs(root)
    panels: dict[str, list[list[float]]] = {}
    for run in runs:
        label = str(run.parent.relative_to(root)) if run != root else run.name
        panels.setdefault(label if label != "." else root.name, []).append(walk_times(run))
    config, _ = run_config(runs[0])
    written = [
        plot_learning_curves(
            list(panels.items()),
            out / "learning_curves.png",
            success_walk_s=config.success_walk_s,
            title=f"walking time per trial ({len(runs)} run{'s' if len(runs) > 1 else ''})",
        )
    ]
    if len(runs) == 1:
        run = runs[0]
        written += plot_agent_value_maps(run, out)
        if gait:
            written += plot_trial_gait(run, out, trial)
    return written


def plot_agent_value_maps(run_dir: Path, out: Path) -> list[Path]:
    """The value map of each of the run's final agents (see the module docstring).

    The sagittal agent's, ``value_map.png``, is over hip speed and landed-ankle position (with
    speed commands, at the middle of the command's range); the frontal agent's,
    ``value_map_frontal.png``, over the lateral hip speed and ankle offset (with the roll state,
    at zero roll). A joint agent gets none, and a note on stderr.
    """
    saved = load_checkpoint(run_dir / "checkpoint.npz")
    config = saved.config
    title = f"learned Q after {saved.progress.trials} trials ({config.approximator})"
    written = []
    for name, learner in zip(agent_names(config), saved.progress.learners, strict=True):
        if name == "sagittal":
            actions = action_set(config)
            # A residual set's map is of its corrections (or caps), and so is the visited
            # states' fit.
            ends = [actions.value_m(a) for a in range(actions.n_actions)]
            lower, upper = state_box(config)
            states = saved.progress.visited_states()
            part = actions.residual
            fit = placement_slope(learner.values, actions, states, correction_only=part)
            greedy = greedy_end_positions(learner.values, actions, states, correction_only=part)
            visited = (states[:, HIP_SPEED_INDEX], greedy, fit.slope_s, fit.intercept_m)
            partial = None
            if config.speed_command_mps and len(states):
                # The command is in the state: the slope at a fixed one, drawn at the middle.
                plane = partial_placement_slope(learner.values, actions, states,
                                                correction_only=part)  # fmt: skip
                middle = sum(config.speed_command_mps) / 2.0
                partial = (plane.slope_s, plane.command_slope_s, plane.intercept_m, middle)
            # M2's corrections are its action values themselves (the rule followed under them).
            corrected = part or config.action_base != "none"
            label = (
                {"action_label": "reach cap on Raibert's end position (m)"}
                if config.action_base == "raibert-capped"
                else {"action_label": "correction of Raibert's end position (m)"}
                if corrected
                else {}
            )
            written.append(
                plot_value_map(
                    learner.values,
                    lower,
                    upper,
                    state_labels(config),
                    ends,
                    out / "value_map.png",
                    title=title,
                    visited=visited,
                    partial=partial,
                    **label,
                )
            )
        elif name == "frontal":
            lower, upper, _ = frontal_box(config)
            written.append(
                plot_value_map(
                    learner.values,
                    lower,
                    upper,
                    FRONTAL_STATE_LABELS[: len(lower)],
                    frontal_action_set(config).outward_m,
                    out / "value_map_frontal.png",
                    title=f"frontal agent: {title}",
                    action_label=(
                        "outward correction of the rule's end (m)"
                        if config.lateral_action_base != "none"
                        else "swing end outward of the hip (m)"
                    ),
                )
            )
        else:
            n_dims = len(agent_box(config, name)[0])
            note(
                f"no value map of the {name} agent: its state has {n_dims} dimensions and its "
                "actions pair a sagittal with a lateral placement"
            )
    return written


def plot_trial_gait(run_dir: Path, out: Path, trial: int | None = None) -> list[Path]:
    """Hip speed, height, pitch, gait states and foot forces of one trial, and a stick strip."""
    from biped.viz.walk_plots import save_walk_figures

    n = len(walk_times(run_dir))
    trial = n if trial is None else trial
    robot, record, walk = record_trial(run_dir, trial)
    ending = f"failed: {record.reason}" if record.failure else "no failure"
    title = f"trial {trial}: walked {record.walk_s:.1f} s, {ending}"
    paths = save_walk_figures(walk, robot, str(out), title=title, stem=f"trial_{trial:03d}")
    return [Path(p) for p in paths]
