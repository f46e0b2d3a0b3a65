"""The ``biped`` command.

Sub-commands: ``info`` (a robot's parameters and model sizes), ``export`` (URDF or MJCF),
``simulate`` (a short standing-then-collapsing run that reports what happened), ``learn``
(TW-RL: learn foot placement from zero knowledge), ``evaluate`` (a learned agent or a
baseline on held-out episodes), ``sweep`` (many runs, on a Dask cluster or a process pool),
``report`` (the results page), ``walk``, ``check-vmc``, ``animate``, ``plot``. Every robot
command takes ``--param NAME=VALUE`` (repeatable) to vary the robot's parameters.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import signal
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from biped.interruption import on_interrupt
from biped.robots import Robot, build_robot, get_spec, parse_params, robot_names, vary
from biped.validation import parse_speed_range


def _robot_from_args(args: argparse.Namespace) -> Robot:
    spec = get_spec(args.robot)
    return build_robot(vary(spec, **parse_params(spec, args.param)))


#: The most random configurations ``check-vmc`` may draw, and episodes ``evaluate`` may walk.
MAX_COUNT = 1_000_000
#: The most resubmissions ``sweep`` may make of a failed task.
MAX_RETRIES = 100


def _check_speed(value: float, name: str = "--speed") -> None:
    if not 0.0 < value <= MAX_SPEED_MPS:  # nan fails too
        raise ValueError(f"{name} must be in (0, {MAX_SPEED_MPS:g}] m/s, got {value}")


def _check_count(value: int | None, name: str, high: int | None = None) -> None:
    if value is not None and (value < 1 or (high is not None and value > high)):
        bound = f"between 1 and {high}" if high is not None else "at least 1"
        raise ValueError(f"{name} must be {bound}, got {value}")


def check_options(args: argparse.Namespace) -> None:
    """The range checks the commands share, on whichever of these options a command has.

    Run by :func:`main` before any work, so a bad number is refused before anything is
    simulated or written. A new option with a range belongs here too.
    """
    from biped.validation import check_duration_s, check_seed

    given = vars(args)
    for name in ("duration", "success_s"):
        if given.get(name) is not None:
            check_duration_s(given[name], "--" + name.replace("_", "-"))
    if given.get("hold") is not None and not (0.0 <= args.hold <= args.duration):  # nan fails
        raise ValueError(f"--hold must be between 0 and --duration, got {args.hold}")
    if given.get("speed") is not None:
        _check_speed(args.speed)
    if given.get("seed") is not None:
        check_seed(args.seed, "--seed")
    _check_count(given.get("trial"), "--trial")
    _check_count(given.get("max_trials"), "--max-trials")
    _check_count(given.get("success_trials"), "--success-trials")
    _check_count(given.get("workers"), "--workers")
    _check_count(given.get("configurations"), "--configurations", MAX_COUNT)
    _check_count(given.get("episodes"), "--episodes", MAX_COUNT)
    _check_count(given.get("seeds"), "--seeds", MAX_COUNT)
    if given.get("evaluation_seed") is not None:
        check_seed(args.evaluation_seed, "--evaluation-seed")
    if given.get("retries") is not None and not 0 <= args.retries <= MAX_RETRIES:
        raise ValueError(f"--retries must be between 0 and {MAX_RETRIES}, got {args.retries}")


def _add_robot_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("robot", choices=robot_names(), help="which robot")
    parser.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="change one parameter of the robot (repeatable), e.g. thigh_mass_kg=0.9; "
        "inertias take three comma-separated numbers; `biped info ROBOT` lists the names",
    )


def _compile_note(quiet: bool = False) -> None:
    """Say that the first run compiles, instead of sitting silent for several seconds."""
    from biped.console import note
    from biped.dynamics.simulator import kernels_compiled

    if not kernels_compiled():
        note(
            "compiling the physics kernels with Numba (once: later runs load them from the "
            "cache)...",
            quiet,
        )


def robot_info(robot: Robot) -> dict:
    """What ``biped info`` reports, as a JSON-ready dict."""
    params = {}
    for f in dataclasses.fields(robot.spec):
        value = getattr(robot.spec, f.name)
        params[f.name] = list(value) if isinstance(value, tuple) else value
    return {
        "robot": robot.name,
        "planar": robot.planar,
        "total_mass_kg": round(robot.total_mass_kg, 6),
        "nq": robot.nq,
        "nv": robot.nv,
        "joints": list(robot.joint_names),
        "actuated_joints": list(robot.actuated_joints),
        "torque_limits_nm": dict(
            zip(robot.actuated_joints, robot.torque_limit_nm.tolist(), strict=True)
        ),
        "contact_points": {
            c.name: {
                "foot": c.foot,
                "joint": robot.model.names[c.joint_id],
                "position_m": c.local_position_m.tolist(),
            }
            for c in robot.contact_points
        },
        "parameters": params,
    }


def _info(args: argparse.Namespace) -> int:
    info = robot_info(_robot_from_args(args))
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    print(
        f"{info['robot']}: {'planar' if info['planar'] else '3D'}, "
        f"total mass {info['total_mass_kg']:.2f} kg, nq = {info['nq']}, nv = {info['nv']}"
    )
    print("joints:   " + ", ".join(info["joints"]))
    print(
        "torque limits (N m): "
        + ", ".join(f"{k} {v:g}" for k, v in info["torque_limits_nm"].items())
    )
    print("contact points: " + ", ".join(info["contact_points"]))
    print("parameters:")
    for name, value in info["parameters"].items():
        print(f"  {name} = {value}")
    return 0


#: The file name endings of each export format.
EXPORT_SUFFIXES = {"urdf": (".urdf",), "mjcf": (".xml", ".mjcf")}


def _export(args: argparse.Namespace) -> int:
    from biped.robots.export import export

    suffixes = EXPORT_SUFFIXES[args.format]
    if not args.output.lower().endswith(suffixes):
        raise ValueError(
            f"--output {args.output!r}: a {args.format.upper()} file must end in "
            f"{' or '.join(suffixes)}"
        )
    robot = _robot_from_args(args)
    if args.floor:
        if args.format != "mjcf":
            raise ValueError("--floor goes with --format mjcf (MuJoCo's contact)")
        from biped.dynamics.mujoco_export import mjcf_with_ground
        from biped.tasks.walking import start_state
        from biped.tasks.walking3d import start_state_3d

        q, _ = start_state(robot) if robot.planar else start_state_3d(robot, 0.0)
        path = Path(args.output)
        path.write_text(mjcf_with_ground(robot, q), encoding="utf-8")
        print(f"wrote MJCF of {args.robot} with our ground as MuJoCo contact to {path}")
        return 0
    path = export(robot, args.format, args.output)
    print(f"wrote {args.format.upper()} of {args.robot} to {path}")
    return 0


def _simulate(args: argparse.Namespace) -> int:
    from biped.dynamics import Simulator

    robot = _robot_from_args(args)
    _compile_note()
    sim = Simulator(robot)
    q_ref = robot.neutral_configuration()
    sim.reset(q_ref)
    iq = np.array([robot.joint_q_index(j) for j in robot.actuated_joints])
    kp = np.where(["ankle" in j for j in robot.actuated_joints], 100.0, 300.0)
    kd = np.where(["ankle" in j for j in robot.actuated_joints], 0.5, 5.0)
    iz = 1 if robot.planar else 2
    s = sim.sensors
    n_periods = int(round(args.duration / sim.control_period_s))
    n_hold = int(round(args.hold / sim.control_period_s))
    heights = np.empty(n_periods)
    t0 = time.perf_counter()
    # A divergence raises SimulationDiverged (time, state, reason): main() reports it; there is
    # no posture or height to report after it.
    for i in range(n_periods):
        tau = kp * (q_ref[iq] - s.q[iq]) - kd * s.v[robot.actuated_v_index]
        sim.step(tau if i < n_hold else np.zeros_like(tau))
        heights[i] = s.q[iz]
    wall = time.perf_counter() - t0
    report = {
        "robot": robot.name,
        "sim_s": round(sim.t_s, 6),
        "wall_s": round(wall, 3),
        "real_time_factor": round(sim.t_s / wall, 1) if wall > 0 else None,
        "dt_s": sim.dt_s,
        "hip_height_start_m": round(float(q_ref[iz]), 4),
        "hip_height_end_of_hold_m": round(float(heights[max(min(n_hold, len(heights)) - 1, 0)]), 4),
        "hip_height_end_m": round(float(heights[-1]), 4) if len(heights) else None,
        "foot_force_n": s.foot_force_n[:, 2].round(1).tolist(),
    }
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print(
            f"{robot.name}: held its posture for {args.hold:g} s, then went limp; "
            f"simulated {report['sim_s']:g} s in {report['wall_s']:g} s "
            f"({report['real_time_factor']}x real time)"
        )
        print(
            f"hip height {report['hip_height_start_m']} m at the start, "
            f"{report['hip_height_end_of_hold_m']} m at the end of the hold, "
            f"{report['hip_height_end_m']} m at the end"
        )
    return 0


#: The fastest walk a command may ask for (m/s); Turkey Walking tracks 0.1 to 1.6 m/s.
MAX_SPEED_MPS = 2.0


def _print_report(report: dict, as_json: bool) -> None:
    if as_json:
        print(json.dumps(report, indent=2))
        return
    for key, value in report.items():
        print(f"{key}: {value}")


def _walk(args: argparse.Namespace) -> int:
    from biped.tasks.walking import run_walk_command

    robot = _robot_from_args(args)
    if args.controller is None:
        # M2: the capture point (raibert and m2-reference walk 100 s too; fixed falls)
        args.controller = "double-support" if robot.planar else "capture-point"
    if not robot.planar and args.controller == "double-support":
        raise ValueError(
            f"--controller {args.controller} is for planar robots; {robot.name!r} is 3D: "
            "give fixed, raibert, capture-point, m2-reference or learned"
        )
    if robot.planar and args.controller == "m2-reference":
        raise ValueError("--controller m2-reference is the frontal rule of a 3D robot")
    _terrain_of(args.terrain, args.seed)  # refuses a bad --terrain or --seed before any work
    pushes = _pushes_of(args.push, robot)
    if args.push_search is not None:
        return _push_search(args, robot)
    _compile_note()
    controller = None
    if args.controller == "learned":
        robot, controller = _learned_walker(args, robot)
    elif args.agent is not None:
        raise ValueError("--agent goes with --controller learned")
    t0 = time.perf_counter()
    report = run_walk_command(
        robot,
        args.controller,
        args.speed,
        args.duration,
        args.plot,
        controller=controller,
        terrain=args.terrain,
        seed=args.seed,
        pushes=pushes,
        engine=args.engine,
        controller_terrain_knowledge=args.controller_terrain_knowledge,
    )
    report["wall_s"] = round(time.perf_counter() - t0, 3)
    _print_report(report, args.json)
    return 0


def _push_search(args: argparse.Namespace, robot: Robot) -> int:
    """``walk --push-search DIRECTION``: larger pushes, per direction, until the robot falls."""
    from biped.console import note
    from biped.tasks.push_search import PUSH_AT_S, STEP_NS, directions_of, push_search

    others = [flag for flag, given in (("--push", args.push), ("--plot", args.plot),
              ("--agent", args.agent)) if given]  # fmt: skip
    if others or args.controller == "learned" or args.terrain != "flat":
        given = others + (["--controller learned"] if args.controller == "learned" else [])
        given += [] if args.terrain == "flat" else ["--terrain"]
        raise ValueError(
            f"--push-search walks a preset controller on flat ground; drop {', '.join(given)}"
        )
    directions = directions_of(robot, args.push_search, "--push-search")
    if not args.duration > PUSH_AT_S:
        raise ValueError(
            f"--duration must be longer than the push's time {PUSH_AT_S:g} s, got {args.duration}"
        )
    _compile_note()

    def progress(trial: dict) -> None:
        outcome = f"fell at {trial['walked_s']:g} s" if trial["fell"] else "walked on"
        note(f"{trial['direction']} {trial['impulse_ns']:g} N s: {outcome}")

    t0 = time.perf_counter()
    searches = [
        push_search(robot, args.controller, args.speed, d, args.duration, on_trial=progress,
                    engine=args.engine)  # fmt: skip
        for d in directions
    ]
    report = {
        "robot": robot.name,
        "controller": args.controller,
        "engine": args.engine,
        "desired_speed_mps": float(args.speed),
        "duration_s": float(args.duration),
        "push_at_s": PUSH_AT_S,
        "step_ns": STEP_NS,
        "largest_survived_ns": {s["direction"]: s["largest_survived_ns"] for s in searches},
        "fell_at_ns": {s["direction"]: s["fell_at_ns"] for s in searches},
        "trials": {s["direction"]: s["trials"] for s in searches},
        "wall_s": round(time.perf_counter() - t0, 3),
    }
    _print_report(report, args.json)
    return 0


def _learned_walker(args: argparse.Namespace, robot: Robot):
    """The robot and controller of ``walk --controller learned --agent PATH``.

    The agent learned on its run's robot: without ``--param`` that robot walks (its parameters
    come from the checkpoint); with ``--param`` the given robot walks, and a note says how it
    differs from the agent's.
    """
    from biped.console import note
    from biped.experiments.checkpoint import load_checkpoint
    from biped.experiments.learn_command import learned_controller
    from biped.robots import make_robot

    if args.agent is None:
        raise ValueError("--controller learned needs --agent PATH (a run's checkpoint.npz)")
    agent = Path(args.agent)
    agent = agent / "checkpoint.npz" if agent.is_dir() else agent
    if not agent.exists():
        raise ValueError(f"--agent {args.agent}: no such checkpoint")
    saved = load_checkpoint(agent)
    learned = saved.config
    if learned.robot != robot.name:
        raise ValueError(
            f"--agent {args.agent}: the agent learned on {learned.robot!r}, not {robot.name!r}"
        )
    if not args.param:
        if learned.robot_params:
            robot = make_robot(learned.robot, learned.robot_params)
            note(f"walking the agent's robot: {', '.join(learned.robot_params)} (from {agent})")
    elif sorted(args.param) != sorted(learned.robot_params):
        note(
            f"note: the agent learned on {learned.robot} with "
            f"{', '.join(learned.robot_params) or 'the default parameters'}; "
            f"walking it with {', '.join(args.param)}"
        )
    # An agent that knows the slope under its feet is told that of the ground it walks on
    # (the one run_walk_command builds from the same --terrain and --seed).
    from biped.tasks.twrl import known_ground_rad, known_riser

    ground = _terrain_of(args.terrain, args.seed)
    known = known_ground_rad(learned, ground)
    riser = known_riser(learned, ground)
    return robot, learned_controller(robot, saved, args.speed, known, riser)


def _check_seed(seed: int) -> None:
    if seed < 0:
        raise ValueError(f"--seed must be a non-negative integer, got {seed}")


def _terrain_of(text: str, seed: int):
    """The terrain of ``--terrain`` (random slopes drawn from ``--seed``)."""
    from biped.dynamics.terrain import parse_terrain_spec

    _check_seed(seed)
    return parse_terrain_spec(text, "--terrain").make(np.random.default_rng(seed))


def _pushes_of(texts: list[str], robot: Robot) -> list:
    """The pushes of ``--push T_S:IMPULSE_X_NS[:IMPULSE_Y_NS]`` (repeatable), in time order."""
    from biped.tasks.conditions import parse_push

    pushes = sorted((parse_push(text) for text in texts), key=lambda p: p.start_s)
    if robot.planar and any(p.impulse_y_ns != 0.0 for p in pushes):
        raise ValueError(
            f"--push: {robot.name!r} is planar (x-z); a sideways IMPULSE_Y_NS needs a 3D robot"
        )
    return pushes


def _check_vmc(args: argparse.Namespace) -> int:
    from biped.tasks.vmc_check import check_vmc

    report = check_vmc(n_configurations=args.configurations, seed=args.seed)
    _print_report(report, args.json)
    return 0


def record_motion(
    robot: Robot,
    controller: str,
    speed_mps: float,
    duration_s: float,
    terrain=None,
    engine: str = "ours",
):
    """A motion to animate: ``robot`` walking under the named controller, until it falls.

    ``terrain`` (a :class:`~biped.dynamics.terrain.Terrain`) is the ground; flat by default.
    ``engine`` is the physics, "ours" or "mujoco". Returns the times (n,), configurations
    (n, nq), and a title.

    Raises
    ------
    SimulationDiverged
        If the simulation diverges: a divergence is not a motion to show.
    """
    from biped.control.presets import make_controller, make_controller_3d
    from biped.dynamics.mujoco_engine import make_simulator
    from biped.tasks.walking import walk

    make = make_controller if robot.planar else make_controller_3d
    result = walk(
        robot,
        make(robot, controller, speed_mps),
        duration_s,
        record=True,
        record_every=10,
        simulator=make_simulator(engine, robot, terrain=terrain),
    )
    if result.divergence is not None:
        raise result.divergence
    title = f"{controller} at {speed_mps:g} m/s"
    if engine != "ours":
        title += f" on {engine}"
    if result.fell:
        title += f" (fell at {result.walked_s:.1f} s)"
    return result.record.t_s, result.record.q, title


def _animate(args: argparse.Namespace) -> int:
    from biped.viz.animate import animate

    if (args.run_dir is None) == (args.robot is None):
        raise ValueError("give either a run directory or --robot ROBOT, not both or neither")
    if not args.output.lower().endswith((".gif", ".mp4")):
        raise ValueError(f"animation path must end in .gif or .mp4, got {args.output!r}")
    if args.run_dir is not None and args.param:
        raise ValueError("--param goes with --robot; a run directory has its own robot")
    if args.run_dir is not None and args.terrain is not None:
        raise ValueError("--terrain goes with --robot; a run's trial is shown on the run's terrain")
    if args.run_dir is not None and args.engine is not None:
        raise ValueError(
            "--engine goes with --robot; a run's trial is replayed on the run's engine"
        )
    _compile_note()
    if args.run_dir is not None:
        from biped.experiments.plots import walk_times
        from biped.experiments.replay import record_trial, run_config

        run_config(args.run_dir)  # not a run directory: refused by name, before anything else
        trial = args.trial if args.trial is not None else len(walk_times(Path(args.run_dir)))
        robot, record, walk = record_trial(args.run_dir, trial, every=10)
        keep = walk.t_s <= args.duration
        t, q, terrain = walk.t_s[keep], walk.q[keep], walk.terrain
        title = f"trial {trial} ({record.walk_s:.1f} s walked)"
        if record.reason.startswith("simulation diverged"):
            from biped.console import note

            note(f"trial {trial} ended in a {record.reason} (at {record.walk_s:.4f} s)")
    else:
        robot = _robot_from_args(args)
        terrain = _terrain_of(args.terrain or "flat", args.seed)
        if args.controller is None:
            args.controller = "raibert" if robot.planar else "capture-point"
        t, q, title = record_motion(
            robot, args.controller, args.speed, args.duration, terrain, args.engine or "ours"
        )
    path = animate(robot, t, q, args.output, title=title, terrain=terrain)
    print(f"wrote {path} ({len(t)} recorded states, {t[-1]:.1f} s)")
    return 0


def _plot(args: argparse.Namespace) -> int:
    from biped.experiments.plots import plot_runs

    out = args.out if args.out is not None else str(Path(args.run_dir) / "figures")
    _compile_note()
    for path in plot_runs(args.run_dir, out, trial=args.trial, gait=not args.no_gait):
        print(f"wrote {path}")
    return 0


def _learn_config(args: argparse.Namespace):
    """The run's config and seed: a config file (or the defaults), then the options given."""
    from biped.experiments.config_file import read_config_file
    from biped.experiments.replay import run_config
    from biped.tasks.twrl_config import TWRLConfig
    from biped.validation import check_seed

    if args.resume is not None:
        given = [flag for flag, value in _learn_overrides(args).items() if value is not None]
        if args.config is not None or args.robot is not None or given or args.param:
            raise ValueError("--resume DIR continues a run as it was: give no other settings")
        return run_config(args.resume)
    from biped.tasks.twrl_config import task_defaults

    config, seed = read_config_file(args.config) if args.config else (TWRLConfig(), None)
    changes = {k: v for k, v in _learn_overrides(args).items() if v is not None}
    if args.robot is not None and args.config is None:
        config = task_defaults(args.robot)
    if args.robot is not None:
        changes["robot"] = args.robot
    elif args.config is None:
        raise ValueError("give a ROBOT, a --config FILE, or --resume DIR")
    if args.param:
        from biped.robots.registry import merge_params

        changes["robot_params"] = merge_params(config.robot_params, args.param)
    if "seed" in changes:
        seed = changes.pop("seed")
    seed = check_seed(0 if seed is None else seed, "--seed")
    return config.replace(**changes), seed


def _learn_overrides(args: argparse.Namespace) -> dict:
    return {
        "approximator": args.approximator,
        "learn": args.learn,
        "ankle_control": False if args.no_ankle_control else None,
        "random_start": True if args.random_start else None,
        "max_trials": args.max_trials,
        "success_trials": args.success_trials,
        "validation_courses": args.validation_courses,
        "validation_min_success": args.validation_min_success,
        "terrain": args.terrain,
        "pushes_max_ns": args.pushes,
        "speed_window_mps": parse_speed_range(args.speed_window, "--speed-window"),
        "speed_command_mps": parse_speed_range(args.speed_command, "--speed-command"),
        "reward": args.reward,
        "trace_decay": args.trace_decay,
        "initial_value": args.initial_value,
        "terrain_knowledge": args.terrain_knowledge,
        "controller_terrain_knowledge": args.controller_terrain_knowledge,
        "engine": args.engine,
        "init_agent": args.init_agent,
        "learn_planes": args.learn_planes,
        "lateral_pushes_max_ns": args.lateral_pushes,
        **_action_base_overrides(args),
        "seed": args.seed,
    }


def _run_in_a_free_dir(args: argparse.Namespace, config, seed: int, on_trial, where: dict):
    """Run in ``--resume`` / ``--out`` DIR, or the first default directory that may be used.

    Returns the directory and the summary; ``where["out"]`` is the directory being tried.
    """
    from biped.experiments.run import run_learning
    from biped.experiments.run_dir import RunDirRefused, default_run_dirs

    if args.resume or args.out:
        out = where["out"] = Path(args.resume or args.out)
        return out, run_learning(config, seed, out, on_trial=on_trial)
    refusals = []
    for out in default_run_dirs(config, seed):
        where["out"] = out
        try:
            return out, run_learning(config, seed, out, on_trial=on_trial)
        except RunDirRefused as refused:  # raised before anything is written: try the next
            refusals.append(str(refused))
    raise ValueError(f"no free run directory; the last refusal: {refusals[-1]}; give --out DIR")


def _learn(args: argparse.Namespace) -> int:
    from biped.console import TrialProgress
    from biped.experiments.plots import plot_runs
    from biped.robots import get_spec, parse_params, vary

    config, seed = _learn_config(args)
    robot_check = get_spec(config.robot)  # an unknown robot is refused before any work
    vary(robot_check, **parse_params(robot_check, config.robot_params))
    _compile_note(args.quiet)
    label = f"{config.robot} {config.approximator} seed {seed}"
    progress = TrialProgress(config.max_trials, config.success_walk_s, label, quiet=args.quiet)
    where = {"out": None}

    def on_trial(p) -> None:
        progress.update(p.trials, p.records[-1].walk_s)

    try:
        out, summary = _run_in_a_free_dir(args, config, seed, on_trial, where)
    except KeyboardInterrupt:
        out = where["out"]
        progress.finish(
            f"interrupted: every finished trial is saved in {out}; "
            f"`biped learn --resume {out}` continues exactly where it stopped"
        )
        return 130
    figures = plot_runs(out, out / "figures", gait=False)
    goal = f"{config.success_walk_s:g} s"
    if config.success_trials > 1:
        goal = f"{goal} in {config.success_trials} trials in a row"
    outcome = (
        f"walked {goal} without failure at trial {summary['trials_to_success']}"
        if summary["success"]
        else f"did not walk {goal} in {summary['trials']} trials"
    )
    if summary.get("validation"):
        v = summary["validation"]
        outcome += (
            f" (its frozen policy then walked {v['successes']} of {v['walked']} validation "
            f"courses, {v['needed']} needed)"
        )
    diverged = summary["diverged_trials"]
    if diverged:
        outcome += (
            f" ({len(diverged)} of them ended in a simulation divergence, the first "
            f"trial {diverged[0]}: see the reason column of {out / 'trials.csv'})"
        )
    progress.finish(
        f"{label}: {outcome}; simulated {summary['sim_s']:.0f} s in {summary['wall_s']:.1f} s; "
        f"results in {out}"
    )
    report = {
        key: summary[key]
        for key in ("success", "trials_to_success", "trials", "walk_s_per_trial", "sim_s", "wall_s")
    }
    report.update(seed=seed, out_dir=str(out), figures=[str(f) for f in figures])
    report["diverged_trials"] = diverged
    report["config"] = summary["config"]
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        curve = ", ".join(f"{w:.1f}" for w in report["walk_s_per_trial"])
        print(f"{config.robot}: {outcome}")
        print(f"walking time per trial (s): {curve}")
        print(f"run directory: {out} (figures in {out / 'figures'})")
    return 0


def _evaluate(args: argparse.Namespace) -> int:
    from biped.experiments.evaluate_command import evaluate_target

    changes = {k: v for k, v in _evaluate_overrides(args).items() if v is not None}
    if args.param:
        changes["robot_params"] = tuple(args.param)
    if args.policy is None:
        run_dir, robot = args.target, None
        if not (Path(run_dir) / "config.json").exists():
            hint = ""
            if run_dir in robot_names():
                hint = "; to evaluate a baseline, give --policy POLICY ROBOT"
            raise ValueError(f"{run_dir} is not a run directory: it has no config.json{hint}")
    else:
        run_dir, robot = None, args.target
        if robot not in robot_names():
            raise ValueError(
                f"--policy walks a ROBOT, one of {', '.join(robot_names())}; got {robot!r}"
            )
    if args.workers is not None and args.workers < 1:
        raise ValueError(f"--workers must be a positive integer, got {args.workers}")
    workers = args.workers if args.workers is not None else os.cpu_count() or 1
    _compile_note(quiet=args.json)
    if args.batch is not None and args.batch < 1:
        raise ValueError(f"--batch must be a positive integer, got {args.batch}")
    report = evaluate_target(
        run_dir, args.policy, robot, changes, args.episodes, args.seed, workers, args.batch
    )
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    print(
        f"{report['policy']}: {report['successes']} of {report['episodes']} episodes walked "
        f"{report['success_walk_s']:g} s (success rate {report['success_rate']:.2f}); "
        f"mean {report['mean_walk_s']:.1f} s walked, {report['mean_speed_mps']:.3f} m/s"
    )
    print("walked per episode (s): " + ", ".join(f"{w:.1f}" for w in report["walk_s_per_episode"]))
    if report["mean_speed_error_mps"] is not None:
        print(
            f"speed error against the command: {report['mean_speed_error_mps']:.4f} m/s, the "
            f"mean over {report['speed_error_steps']} touchdowns of |step mean hip speed - "
            "command in force|"
        )
    print("failures: " + ", ".join(f"{k} {n}" for k, n in report["failures"].items()))
    if report["diverged_episodes"]:
        print(
            f"{len(report['diverged_episodes'])} episode(s) ended in a simulation divergence "
            f"(counted as falls): {', '.join(map(str, report['diverged_episodes']))}"
        )
    return 0


ACTION_BASE_HELP = (
    "what an end-position action is: the end position itself (none, default) or a correction "
    "added to the raibert preset's end position at the touchdown (raibert: v T_st / 2 + k (v - "
    "v_d) + k_i sum(v_step - v_d), k 0.3 s, T_st 0.2 s, k_i 0.05 m per m/s), the sum clipped "
    "to the config's end_range_m low..high (config key action_base; the preset's own reach is "
    "-0.05..0.25 m); raibert-clipped: the correction added to the preset's end position "
    "already clipped to that reach (so that it moves the foot at every speed), the sum clipped "
    "to end_range_m; raibert-capped: each action a reach cap of end_range_m's grid, the "
    "preset's end position clipped to -0.05 m..the cap (the cap 0.25 m is the preset); for m2 "
    "(learn-planes sagittal or both, raibert only) the correction is added "
    "to the 3D raibert preset's sagittal end followed through the swing, clipped to its reach "
    "-0.1..0.4 m"
)


def _add_action_base_options(parser: argparse.ArgumentParser) -> None:
    """``--action-base`` and ``--correction-range`` (``biped learn``, ``biped evaluate``)."""
    parser.add_argument(
        "--action-base", default=None,
        choices=("none", "raibert", "raibert-clipped", "raibert-capped"),
        help=ACTION_BASE_HELP,
    )
    parser.add_argument(
        "--correction-range", default=None, metavar="LOW:HIGH:STEP",
        help="with --action-base raibert: the corrections, LOW..HIGH every STEP m (default "
        "-0.08:0.08:0.02; config key correction_range_m)",
    )  # fmt: skip
    parser.add_argument(
        "--lateral-action-base", default=None, choices=("none", "m2-reference"),
        help="m2: what a frontal action is: the lateral end position (none, default) or an "
        "outward correction added to the m2-reference preset's lateral end, followed through "
        "the swing and kept 0.03..0.35 m outward (m2-reference; learn-planes frontal or both; "
        "config key lateral_action_base)",
    )
    parser.add_argument(
        "--lateral-correction-range", default=None, metavar="LOW:HIGH:STEP",
        help="with --lateral-action-base m2-reference: the outward corrections, LOW..HIGH every "
        "STEP m (default -0.06:0.06:0.02; config key lateral_correction_range_m)",
    )  # fmt: skip


def parse_grid_range(text: str | None, option: str) -> tuple[float, float, float] | None:
    """The (low, high, step) of ``option``'s ``LOW:HIGH:STEP``; None if not given."""
    if text is None:
        return None
    try:
        low, high, step = (float(x) for x in text.split(":"))
    except ValueError:
        raise ValueError(f"{option} must be LOW:HIGH:STEP in m, got {text!r}") from None
    return (low, high, step)


def _action_base_overrides(args: argparse.Namespace) -> dict:
    return {
        "action_base": args.action_base,
        "correction_range_m": parse_grid_range(args.correction_range, "--correction-range"),
        "lateral_action_base": args.lateral_action_base,
        "lateral_correction_range_m": parse_grid_range(
            args.lateral_correction_range, "--lateral-correction-range"
        ),
    }


def _evaluate_overrides(args: argparse.Namespace) -> dict:
    """The config keys the options of ``biped evaluate`` change (None: keep the config's)."""
    return {
        "ankle_control": False if args.no_ankle_control else None,
        "random_start": True if args.random_start else None,
        "success_walk_s": args.success_s,
        "terrain": args.terrain,
        "pushes_max_ns": args.pushes,
        "lateral_pushes_max_ns": args.lateral_pushes,
        "speed_window_mps": parse_speed_range(args.speed_window, "--speed-window"),
        "speed_command_mps": parse_speed_range(args.speed_command, "--speed-command"),
        "engine": args.engine,
        "controller_terrain_knowledge": args.controller_terrain_knowledge,
        **_action_base_overrides(args),
    }


def _sweep_specs(args: argparse.Namespace) -> list:
    """The sweeps of ``biped sweep``: a sweep file's, or the named protocols'."""
    from biped.experiments.protocols import PROTOCOLS
    from biped.experiments.sweep_spec import (
        DEFAULT_SEEDS,
        check_spec,
        protocol_spec,
        read_sweep_spec,
    )

    if (args.spec is None) == (not args.protocol):
        raise ValueError("give a SPEC.toml sweep file or --protocol NAME, not both or neither")
    if args.no_evaluation and args.episodes is not None:
        raise ValueError("--episodes goes without --no-evaluation")
    if args.spec is not None:
        spec = read_sweep_spec(args.spec)
        changes = {}
        if args.seeds is not None:
            changes["seeds"] = tuple(range(args.seeds))
        if args.episodes is not None or args.no_evaluation:
            changes["episodes"] = args.episodes
        if args.evaluation_seed is not None:
            changes["evaluation_seed"] = args.evaluation_seed
        if args.lockstep is not None:
            changes["lockstep"] = args.lockstep
        if args.lockstep_physics is not None:
            changes["lockstep_physics"] = args.lockstep_physics
        return [check_spec(dataclasses.replace(spec, **changes), "--lockstep")]
    names = [n for name in args.protocol for n in (PROTOCOLS if name == "all" else (name,))]
    episodes = None if args.no_evaluation else args.episodes if args.episodes is not None else 20
    seeds = range(args.seeds if args.seeds is not None else DEFAULT_SEEDS)
    lockstep = (args.lockstep or 1, args.lockstep_physics or "stack")
    return [
        protocol_spec(name, seeds, episodes, args.evaluation_seed or 0, None, *lockstep)
        for name in dict.fromkeys(names)
    ]


def _sweep(args: argparse.Namespace) -> int:
    from biped.experiments.sweep import SweepProgress, run_sweep

    specs = _sweep_specs(args)
    progress = SweepProgress(quiet=args.quiet)
    _compile_note(args.quiet)
    try:
        outcome = run_sweep(specs, args.out, args.workers, args.scheduler, args.retries, progress)
    except KeyboardInterrupt:
        progress.finish(
            f"interrupted: every finished run and trial is saved under {args.out}; the same "
            "command resumes where it stopped"
        )
        return 130
    done = f"{outcome.counts.done} of {outcome.counts.total} tasks done"
    progress.finish(f"sweep: {done}; summaries under {args.out}")
    for name, summary in outcome.summaries.items():
        for v in summary["variants"]:
            s = v["statistics"]
            print(
                f"{name} / {v['label']}: {s['successes']} of {s['runs']} runs learned; "
                f"trials to success median {s['trials_median']:g} (worst {s['trials_max']:g}); "
                f"{Path(args.out) / name / 'summary.json'}"
            )
    if outcome.errors:
        for key, error in outcome.errors.items():
            print(f"failed: {key}: {error}", file=sys.stderr)
        print(
            f"biped: {len(outcome.errors)} tasks failed after their retries; run the same command "
            "again to resume them",
            file=sys.stderr,
        )
        return 1
    return 0


def _report(args: argparse.Namespace) -> int:
    from biped.experiments.report import write_report

    if not Path(args.runs_dir).is_dir():
        raise ValueError(f"{args.runs_dir} is not a directory of runs (`biped sweep --out DIR`)")
    if args.time_q_updates is not None and args.time_q_updates < 1:
        raise ValueError(f"--time-q-updates must be at least 1 update, got {args.time_q_updates}")
    print(f"wrote {write_report(args.runs_dir, args.docs, n_updates=args.time_q_updates)}")
    return 0


#: The ``--engine`` choices: :data:`biped.dynamics.mujoco_engine.ENGINES`, spelt out so that the
#: parser is built without importing the physics (a test checks that the two agree).
ENGINE_CHOICES = ("ours", "mujoco")

#: What Turkey Walking's tick may know of the ground (biped.control.terrain_sense's
#: TERRAIN_KNOWLEDGE, spelt out so that the parser is built without importing the physics).
CONTROLLER_KNOWLEDGE_CHOICES = ("none", "local-slope", "next-step")
CONTROLLER_KNOWLEDGE_HELP = (
    "what Turkey Walking's tick knows of every trial's ground (config key "
    "controller_terrain_knowledge): nothing (default), the slope under each foot (local-slope), "
    "or also the ground where the swing lands (next-step); the learner's state is unchanged"
)

#: The ``--terrain`` forms, for the help of every command that takes it.
TERRAIN_HELP = (
    "the ground: flat (default), slope:RAD (uphill for RAD > 0, |RAD| <= 0.5, from x = 1 m), "
    "stairs:RISE_M:TREAD_M (from x = 1 m; a negative rise steps down), "
    "random-stairs:RISE_M:TREAD_M (flights of 3 to 8 steps up or down, 1 m landings, from "
    "x = 2 m), "
    "mixed:MAX_RAD:RISE_M:TREAD_M (flights and stretches of random slope), a stair's RISE_M and "
    "TREAD_M each a number or a range LO..HI drawn per course, or random-slopes:MAX_RAD "
    "(1 m segments of random slope in [-MAX_RAD, MAX_RAD] from x = 2 m"
)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``biped`` command."""
    parser = argparse.ArgumentParser(
        prog="biped",
        description="Simulated bipeds learn to walk: virtual model control + Q-learning (TW-RL).",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    info = sub.add_parser("info", help="a robot's parameters, mass, nq, nv, joints, contacts")
    _add_robot_arguments(info)
    info.add_argument("--json", action="store_true", help="print one JSON object")
    info.set_defaults(func=_info)

    export = sub.add_parser("export", help="write the robot as URDF or MJCF")
    _add_robot_arguments(export)
    export.add_argument("--format", required=True, choices=("urdf", "mjcf"), help="file format")
    export.add_argument("--output", "-o", required=True, help="path of the file to write")
    export.add_argument(
        "--floor", action="store_true",
        help="MJCF only: add our ground as MuJoCo contact (the floor, contact spheres on the "
        "feet, knees and trunk, parameters derived from our ground, elliptic cone) and a "
        "keyframe 'stand', so that MuJoCo's own viewer simulates the file as is",
    )  # fmt: skip
    export.set_defaults(func=_export)

    simulate = sub.add_parser(
        "simulate", help="stand under a posture PD, then go limp: a short physics run"
    )
    _add_robot_arguments(simulate)
    simulate.add_argument("--duration", type=float, default=2.0, help="simulated seconds (s)")
    simulate.add_argument(
        "--hold",
        type=float,
        default=1.5,
        help="seconds of posture hold before the torques go to zero (s)",
    )
    simulate.add_argument("--json", action="store_true", help="print one JSON object")
    simulate.set_defaults(func=_simulate)

    learn = sub.add_parser(
        "learn",
        help="learn foot placement from zero knowledge (or --init-agent DIR) (TW-RL): trials "
        "until 100 s of walking",
        description="Q-learning of the swing foot's placement under Turkey Walking. Options "
        "given here override a --config file; --resume continues an interrupted run.",
    )
    learn.add_argument("robot", nargs="?", choices=robot_names(), help="which robot")
    learn.add_argument(
        "--param", action="append", default=[], metavar="NAME=VALUE",
        help="change one parameter of the robot (repeatable), e.g. thigh_mass_kg=0.9",
    )  # fmt: skip
    learn.add_argument(
        "--config", metavar="FILE",
        help="a TOML file of the run's settings (see examples/configs/)",
    )  # fmt: skip
    learn.add_argument(
        "--resume", metavar="DIR", help="continue the run saved in DIR exactly where it stopped"
    )
    learn.add_argument(
        "--approximator", default=None, choices=("table", "cmac", "grbf"),
        help="Q function approximator (default cmac)",
    )  # fmt: skip
    learn.add_argument(
        "--learn", default=None, choices=("end-position", "swing-time", "both"),
        help="what is learned: the swing end position (default), the swing time, or both",
    )  # fmt: skip
    learn.add_argument(
        "--learn-planes", default=None, choices=("sagittal", "frontal", "both", "joint"),
        help="3D robots: what is learned: the sagittal placement (the lateral by the reference "
        "M2 rule), the frontal one (the sagittal by Raibert's rule), both as two agents "
        "(default), or both by one joint agent",
    )  # fmt: skip
    _add_action_base_options(learn)
    learn.add_argument(
        "--lateral-pushes", type=float, default=None, metavar="MAX_NS",
        help="3D robots: push the trunk sideways during every trial, impulses uniform in "
        "[-MAX_NS, MAX_NS] N s over 0.1 s, every 2 to 6 s (M2's default: see docs/learning.md)",
    )  # fmt: skip
    learn.add_argument(
        "--no-ankle-control", action="store_true", help="switch the stance-ankle speed control off"
    )
    learn.add_argument(
        "--random-start", action="store_true",
        help="start each trial in one of six postures at a random speed",
    )  # fmt: skip
    learn.add_argument(
        "--terrain", default=None, metavar="SPEC", help=TERRAIN_HELP + "; drawn anew each trial)"
    )
    learn.add_argument(
        "--pushes", type=float, default=None, metavar="MAX_NS",
        help="push the trunk during every trial, forward or backward, impulses uniform in "
        "[-MAX_NS, MAX_NS] N s over 0.1 s, every 2 to 6 s (config push_interval_s); default none",
    )  # fmt: skip
    learn.add_argument(
        "--speed-window", default=None, metavar="LOW:HIGH",
        help="the open interval of the hip's mean speed (m/s) outside which a trial fails "
        "(config speed_window_mps); default the seed's -0.1:1.3",
    )  # fmt: skip
    learn.add_argument(
        "--speed-command", default=None, metavar="LOW:HIGH",
        help="command a speed uniform in [LOW, HIGH] m/s each trial, changed every 20 to 40 s "
        "(config speed_command_interval_s): the controller's set point and a 4th state "
        "component; default none (0 < LOW <= HIGH < 1.3)",
    )  # fmt: skip
    learn.add_argument(
        "--reward", default=None, choices=("seed", "speed"),
        help="the seed's 0 / -1 (default), or with a speed-error term -w |v_step - v_d| per step "
        "(config speed_error_weight_per_mps, default 1)",
    )  # fmt: skip
    learn.add_argument(
        "--seed", type=int, default=None, help="seeds the run's only generator (default 0)"
    )
    learn.add_argument(
        "--max-trials", type=int, default=None, help="give up after N trials (default 200)"
    )
    learn.add_argument(
        "--success-trials", type=int, default=None, metavar="K",
        help="learning ends when K trials in a row walk 100 s without failure (default 1, the "
        "seed's: the first such trial ends it)",
    )  # fmt: skip
    learn.add_argument(
        "--validation-courses", type=int, default=None, metavar="N",
        help="learning ends only when, after the trials of --success-trials, the frozen greedy "
        "policy also walks 100 s on N fixed validation courses (streams no learning run or "
        "evaluation uses), else it goes on; default 0: no validation, the seed's rule",
    )  # fmt: skip
    learn.add_argument(
        "--validation-min-success", type=float, default=None, metavar="FRACTION",
        help="the fraction of the validation courses that must walk, in (0, 1] (default 1)",
    )  # fmt: skip
    learn.add_argument(
        "--trace-decay", type=float, default=None, metavar="LAMBDA",
        help="lambda of Watkins' Q(lambda) eligibility traces, in [0, 1] (default 0.5; 0 is "
        "one-step Q-learning)",
    )  # fmt: skip
    learn.add_argument(
        "--initial-value", type=float, default=None, metavar="Q0",
        help="Q everywhere before learning, in [-10, 0] (default 0: every untried action looks "
        "best); with --reward speed, -w e / (1 - gamma) prefers an action holding the speed "
        "within e m/s to an untried one",
    )  # fmt: skip
    learn.add_argument(
        "--terrain-knowledge", default=None,
        choices=("none", "local-slope", "next-step", "next-riser"),
        help="what the learner knows of the ground: nothing (default), the slope under the "
        "landed foot at every touchdown, a last state component, or in it the grade of the "
        "ground from the landed foot to 0.3 m ahead (next-step: the next step's rise), or in "
        "two last components the first riser ahead of the landed foot, its rise and its "
        "distance (next-riser; planar robots)",
    )  # fmt: skip
    learn.add_argument(
        "--controller-terrain-knowledge", default=None, choices=CONTROLLER_KNOWLEDGE_CHOICES,
        help=CONTROLLER_KNOWLEDGE_HELP,
    )  # fmt: skip
    learn.add_argument(
        "--engine", choices=ENGINE_CHOICES, default=None,
        help="the physics engine the trials walk on: ours (default) or mujoco (MuJoCo's own "
        "contact, parameters derived from our ground; config key engine)",
    )  # fmt: skip
    learn.add_argument(
        "--init-agent", default=None, metavar="DIR",
        help="start from the agents of the run in DIR (or its checkpoint.npz), learned before "
        "(on flat ground, say), instead of zero knowledge: the same robot, approximator, state "
        "and action set (config key init_agent); read once, when the run starts",
    )  # fmt: skip
    learn.add_argument(
        "--out", default=None, metavar="DIR",
        help="run directory: new, empty, or a run of this config and seed (resumed); default "
        "runs/ROBOT_APPROXIMATOR_LEARN_seedN, plus a hash of the config if it differs from the "
        "defaults",
    )  # fmt: skip
    learn.add_argument("--quiet", action="store_true", help="no progress line")
    learn.add_argument("--json", action="store_true", help="print one JSON object")
    learn.set_defaults(func=_learn)

    evaluate = sub.add_parser(
        "evaluate",
        help="a learned agent, frozen, or a baseline on held-out episodes: how often it walks "
        "100 s",
        description="Walk a run directory's agent greedily (ties broken toward the middle of the "
        "action set) or a baseline placement on episodes drawn from an evaluation seed that no "
        "learning run uses. A run is evaluated under its own config; the options override it.",
    )
    evaluate.add_argument(
        "target", metavar="RUN_DIR|ROBOT",
        help="a run directory of `biped learn --out DIR`, or with --policy the robot to walk",
    )  # fmt: skip
    evaluate.add_argument(
        "--policy", default=None, metavar="raibert|capture-point|constant:END_M|action:I",
        help="evaluate a baseline instead of a learned agent: Raibert's rule, the capture "
        "point, a constant swing end END_M (m ahead of the hip), or action I of the action set "
        "held every step; for m2 also m2-reference, constant:END_M:OUT_M (both planes constant, "
        "OUT_M outward of the body) and lateral:OUT_M (Raibert sagittal, constant lateral)",
    )  # fmt: skip
    evaluate.add_argument(
        "--param", action="append", default=[], metavar="NAME=VALUE",
        help="change one parameter of the robot (repeatable)",
    )  # fmt: skip
    evaluate.add_argument("--episodes", type=int, default=20, help="held-out episodes (default 20)")
    evaluate.add_argument(
        "--seed", type=int, default=0,
        help="the evaluation seed (default 0); its streams are disjoint from every learning seed's",
    )  # fmt: skip
    evaluate.add_argument(
        "--no-ankle-control", action="store_true", help="switch the stance-ankle speed control off"
    )
    _add_action_base_options(evaluate)
    evaluate.add_argument(
        "--random-start", action="store_true",
        help="start each episode in one of six postures at a random speed",
    )  # fmt: skip
    evaluate.add_argument(
        "--terrain", default=None, metavar="SPEC",
        help=TERRAIN_HELP + "; drawn for each episode from the evaluation seed); default the "
        "config's",
    )  # fmt: skip
    evaluate.add_argument(
        "--controller-terrain-knowledge", default=None, choices=CONTROLLER_KNOWLEDGE_CHOICES,
        help="what Turkey Walking's tick knows of every episode's ground: nothing, local-slope "
        "or next-step (see biped learn); default the config's",
    )  # fmt: skip
    evaluate.add_argument(
        "--pushes", type=float, default=None, metavar="MAX_NS",
        help="push the trunk during every episode, forward or backward, impulses uniform in "
        "[-MAX_NS, MAX_NS] N s at random times drawn from the episode's stream; default the "
        "config's",
    )  # fmt: skip
    evaluate.add_argument(
        "--lateral-pushes", type=float, default=None, metavar="MAX_NS",
        help="3D robots: push the trunk sideways during every episode, impulses uniform in "
        "[-MAX_NS, MAX_NS] N s at random times drawn from the episode's stream; default the "
        "config's",
    )  # fmt: skip
    evaluate.add_argument(
        "--speed-window", default=None, metavar="LOW:HIGH",
        help="the open interval of the hip's mean speed (m/s) outside which an episode fails; "
        "default the config's (the seed's -0.1:1.3)",
    )  # fmt: skip
    evaluate.add_argument(
        "--speed-command", default=None, metavar="LOW:HIGH",
        help="command a speed uniform in [LOW, HIGH] m/s each episode (changing within it), "
        "drawn from the episode's stream; default the config's",
    )  # fmt: skip
    evaluate.add_argument(
        "--success-s", type=float, default=None, metavar="S",
        help="an episode that walks S seconds succeeds (default the config's, 100 s)",
    )  # fmt: skip
    evaluate.add_argument(
        "--engine", choices=ENGINE_CHOICES, default=None,
        help="the physics engine of the episodes (default the config's): a run learned on one "
        "engine and walked on the other is the sim-to-sim transfer",
    )  # fmt: skip
    evaluate.add_argument(
        "--workers", type=int, default=None,
        help="processes (default the cpu count); the result is the same for any number",
    )  # fmt: skip
    evaluate.add_argument(
        "--batch", type=int, default=None, metavar="N",
        help="episodes each process walks in lockstep on the batch simulator (default 32 on "
        "engine 'ours', 1 otherwise); 1 walks them one at a time; each episode's success, "
        "walk time and steps are the same for any N",
    )  # fmt: skip
    evaluate.add_argument("--json", action="store_true", help="print one JSON object")
    evaluate.set_defaults(func=_evaluate)

    sweep = sub.add_parser(
        "sweep",
        help="many learning runs (variants x seeds) as tasks on this machine or a Dask cluster; "
        "resumes where it stopped",
        description="Run a sweep file's variants (a protocol or a grid over config keys) over "
        "its seeds, or the named protocols, each (variant, seed) a task in its own run "
        "directory, then write OUT/NAME/summary.json. Run again, it skips finished runs, resumes "
        "cut-short ones from their checkpoints and reads finished evaluations from their cache.",
    )
    sweep.add_argument(
        "spec", nargs="?", metavar="SPEC.toml",
        help="a sweep file: base config, variants (protocol or [grid]), seeds (examples/sweeps/)",
    )  # fmt: skip
    sweep.add_argument(
        "--protocol", action="append", default=[], metavar="NAME",
        help="run a named protocol instead (repeatable; 'all' for every protocol of the results "
        "page)",
    )  # fmt: skip
    sweep.add_argument(
        "--seeds", type=int, default=None, help="seeds 0..N-1 (default 10, or the sweep file's)"
    )
    sweep.add_argument(
        "--episodes", type=int, default=None,
        help="held-out episodes of each agent and baseline (default 20, or the file's)",
    )  # fmt: skip
    sweep.add_argument(
        "--no-evaluation", action="store_true",
        help="learning only: no held-out evaluation of the agents, no baselines",
    )  # fmt: skip
    sweep.add_argument(
        "--evaluation-seed", type=int, default=None, help="the held-out episodes' seed (default 0)"
    )
    sweep.add_argument(
        "--scheduler", default=None, metavar="ADDRESS",
        help="a running Dask scheduler, tcp://HOST:PORT (`dask scheduler`, `dask worker ADDRESS`; "
        "OUT must be on a filesystem every worker sees); default a local cluster",
    )  # fmt: skip
    sweep.add_argument(
        "--workers", type=int, default=None,
        help="worker processes on this machine (default the cpu count; 1 runs in this process); "
        "without Dask installed, a process pool",
    )  # fmt: skip
    sweep.add_argument(
        "--lockstep", type=int, default=None, metavar="N",
        help="learn each variant's seeds in groups of N, each group's trials walked together in "
        "N slots (default 1: each seed alone, or the sweep file's lockstep)",
    )  # fmt: skip
    sweep.add_argument(
        "--lockstep-physics", choices=("stack", "batch"), default=None,
        help="the slots' physics: stack (single simulators, every run bit for bit the run alone; "
        "default) or batch (the batch simulator, faster: each run its seed's alone on the batch)",
    )  # fmt: skip
    sweep.add_argument(
        "--retries", type=int, default=2,
        help="resubmissions of a failed task (its worker died, or it raised), at most (default 2); "
        "a refused input or a diverged simulation is not retried: it would fail again",
    )  # fmt: skip
    sweep.add_argument("--out", default="runs", metavar="DIR", help="where it goes (default runs)")
    sweep.add_argument("--quiet", action="store_true", help="no progress line")
    sweep.set_defaults(func=_sweep)

    report = sub.add_parser(
        "report", help="the results page (results.md and its figures) from a sweep's summaries"
    )
    report.add_argument("runs_dir", metavar="DIR", help="a `biped sweep --out DIR` directory")
    report.add_argument(
        "--docs", default="docs", help="where results.md and figures/ go (default docs)"
    )
    report.add_argument(
        "--time-q-updates", type=int, nargs="?", const=20000, default=None, metavar="N",
        help="first time N Q updates per approximator (default 20000), one after the other in "
        "this process, and store them in DIR/q-update-cost.json; without it the page shows the "
        "stored timings, so the same DIR gives the same page",
    )
    report.set_defaults(func=_report)

    from biped.control.presets import CONTROLLER_NAMES, CONTROLLER_NAMES_3D

    walk = sub.add_parser("walk", help="Turkey Walking on flat ground with a speed controller")
    _add_robot_arguments(walk)
    walk.add_argument(
        "--controller",
        choices=(*CONTROLLER_NAMES, "m2-reference", "learned"),
        default=None,
        help="speed control: the original horizontal damper in double support (planar default), "
        "or foot placement by a fixed swing, Raibert's rule (3D default), the capture point, a "
        "learned agent (--agent), or for 3D robots the reference M2 frontal rule",
    )
    walk.add_argument(
        "--agent", metavar="PATH",
        help="with --controller learned: a run directory or its checkpoint.npz",
    )  # fmt: skip
    walk.add_argument(
        "--speed", type=float, default=0.5,
        help="desired speed (m/s); to an agent that learned with speed commands, the command",
    )  # fmt: skip
    walk.add_argument("--duration", type=float, default=20.0, help="simulated seconds (s)")
    walk.add_argument(
        "--terrain", default="flat", metavar="SPEC", help=TERRAIN_HELP + ", drawn from --seed)"
    )
    walk.add_argument("--seed", type=int, default=0, help="seeds the random terrain (default 0)")
    walk.add_argument(
        "--controller-terrain-knowledge", default="none", choices=CONTROLLER_KNOWLEDGE_CHOICES,
        help="what the controller's tick knows of the ground (as for learn and evaluate): "
        "nothing (default: heights from the stance sole, the foot lands level), the slope under "
        "each foot (local-slope), or also the ground where the swing foot lands and under its "
        "way (next-step)",
    )  # fmt: skip
    walk.add_argument(
        "--push", action="append", default=[], metavar="T_S:IMPULSE_X_NS[:IMPULSE_Y_NS]",
        help="push the trunk at T_S s with an impulse of IMPULSE_X_NS N s forward (negative: "
        "backward) and IMPULSE_Y_NS sideways (3D robots), over 0.1 s; repeatable",
    )  # fmt: skip
    walk.add_argument(
        "--push-search", metavar="DIRECTION",
        help="forward, backward, left, right (3D robots) or all: walk --duration S again and "
        "again with one push at 5 s, 5 N s and then 1 N s more each time until the robot falls; "
        "prints each trial, and the largest impulse survived per direction (N s)",
    )  # fmt: skip
    walk.add_argument(
        "--engine", choices=ENGINE_CHOICES, default="ours",
        help="the physics: ours (default) or MuJoCo with its own contact, parameters derived "
        "from our ground (the bench extra; the terrain as boxes)",
    )  # fmt: skip
    walk.add_argument("--plot", metavar="DIR", help="write time-series and stick-figure figures")
    walk.add_argument("--json", action="store_true", help="print one JSON object")
    walk.set_defaults(func=_walk)

    check = sub.add_parser(
        "check-vmc",
        help="the VMC transform (closed form vs Pinocchio) and the virtual-spring illusion",
    )
    check.add_argument(
        "--configurations",
        type=int,
        default=1000,
        help="random leg configurations for the transform check",
    )
    check.add_argument("--seed", type=int, default=0, help="seed of the configurations")
    check.add_argument("--json", action="store_true", help="print one JSON object")
    check.set_defaults(func=_check_vmc)

    anim = sub.add_parser(
        "animate",
        help="a stick-figure animation (GIF; MP4 where ffmpeg exists) of a learning run's "
        "trial, or of a robot walking",
    )
    anim.add_argument(
        "run_dir", nargs="?", metavar="DIR", help="a run directory of `biped learn --out DIR`"
    )
    anim.add_argument("--robot", choices=robot_names(), help="animate this robot instead")
    anim.add_argument(
        "--param", action="append", default=[], metavar="NAME=VALUE",
        help="with --robot: change one parameter of the robot (repeatable)",
    )  # fmt: skip
    anim.add_argument(
        "--trial", type=int, default=None,
        help="with DIR: which trial (1-based; default the last, for a successful run the walk "
        "that succeeded)",
    )  # fmt: skip
    anim.add_argument("--output", "-o", required=True, help="walk.gif or walk.mp4")
    anim.add_argument(
        "--controller",
        choices=tuple(dict.fromkeys((*CONTROLLER_NAMES, *CONTROLLER_NAMES_3D))),
        default=None,
        help="with --robot: walk with this controller (default raibert for a planar robot, "
        "capture-point for a 3D one; m2-reference: 3D robots only)",
    )
    anim.add_argument("--speed", type=float, default=0.7, help="with --robot: desired speed (m/s)")
    anim.add_argument(
        "--terrain", default=None, metavar="SPEC",
        help="with --robot: " + TERRAIN_HELP + ", drawn from --seed); with DIR the run's own",
    )  # fmt: skip
    anim.add_argument(
        "--seed", type=int, default=0, help="with --robot: seeds the random terrain (default 0)"
    )
    anim.add_argument(
        "--engine", choices=ENGINE_CHOICES, default=None,
        help="with --robot: the physics engine, ours (default) or mujoco; with DIR the run's own",
    )  # fmt: skip
    anim.add_argument(
        "--duration", type=float, default=6.0,
        help="simulated seconds to show (s); with DIR, the first seconds of the trial",
    )  # fmt: skip
    anim.set_defaults(func=_animate)

    plot = sub.add_parser(
        "plot",
        help="figures of learning runs: learning curves, the learned value map, a trial's gait",
    )
    plot.add_argument(
        "run_dir", metavar="DIR",
        help="a run directory (`biped learn --out DIR`) or a directory of runs (one per seed)",
    )  # fmt: skip
    plot.add_argument(
        "--trial", type=int, default=None,
        help="whose gait to draw (1-based; default the last trial); single runs only",
    )  # fmt: skip
    plot.add_argument("--no-gait", action="store_true", help="skip the gait (it re-runs the run)")
    plot.add_argument(
        "--out", default=None, help="where to write the figures (default DIR/figures)"
    )
    plot.set_defaults(func=_plot)
    return parser


def _fail(code: int, message: str) -> None:
    print(f"biped: {message}", file=sys.stderr, flush=True)
    raise SystemExit(code)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``biped`` command.

    Bad input prints one clear line and exits with status 2, and so does a simulation that
    diverges (its time, reason and state); a file that cannot be read or written, status 1;
    Ctrl-C or SIGTERM, status 130, at any moment, start-up included. None of them prints a
    traceback.
    """
    # A SIGTERM (``kill``) stops a run as Ctrl-C does: saved, resumable; see biped.interruption.
    try:
        signals = (signal.SIGINT, signal.SIGTERM)
        previous = {sig: signal.signal(sig, on_interrupt) for sig in signals}
    except ValueError:  # not the main thread: leave the signals alone
        previous = {}
    try:
        parser = build_parser()  # imports the robots (Pinocchio), inside the try
        args = parser.parse_args(argv)
        check_options(args)
        func: Callable[[argparse.Namespace], int] = args.func
        return func(args)
    except ValueError as err:
        _fail(2, f"error: {err}")
    except OSError as err:
        if isinstance(err, BrokenPipeError):  # `biped ... | head`: the reader has gone
            sys.stderr.close()
            return 0
        _fail(1, f"error: {err}")
    except MemoryError:
        _fail(1, "error: not enough memory for what was asked")
    except KeyboardInterrupt:
        _fail(130, "interrupted")
    except RuntimeError as err:
        from biped.dynamics.simulator import SimulationDiverged

        if not isinstance(err, SimulationDiverged):
            raise
        _fail(2, f"error: {err}")
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return 0


if __name__ == "__main__":
    sys.exit(main())
