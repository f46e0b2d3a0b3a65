"""What a learner's numbers are compared with: baselines and frozen agents on held-out episodes.

For one config (a protocol variant) and the seeds its learning runs used:

- ``held_out``: each seed's final agent, frozen (:class:`~biped.tasks.frozen.FrozenPolicy`),
  on the same held-out episodes (:func:`~biped.tasks.evaluate.evaluate`);
- ``constants``: every action of the config's action set held every step, on the same episodes;
  the best of them and how many walk every episode;
- ``constant_dropping``: a learner that needs no learning. Its run of seed ``s`` draws a random
  order of the actions (``numpy.random.default_rng(s).permutation``), then, from the same
  generator, one start per trial as TW-RL does; trial ``k`` holds the next constant of the order
  every step, and a constant is dropped when its trial fails. Its success criterion is TW-RL's:
  ``success_trials`` trials in a row (one by default) that walk ``success_walk_s``, all of one
  constant. With every constant dropped, or ``max_trials`` used up, it has failed;
- ``raibert`` and ``capture_point``: the analytic placements, on the same episodes.

Every evaluation is written to a cache directory keyed by what determines it (the config, the
policy or the agent's weights, the episodes and the evaluation seed), so protocols that share
a variant (the default config is in five of them) evaluate it once.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from biped.control.placement import FixedPlacement, FootPlacementPolicy
from biped.experiments.checkpoint import load_checkpoint
from biped.experiments.files import read_json, write_json
from biped.tasks.actions import ConstantAction
from biped.tasks.evaluate import evaluate
from biped.tasks.frontal import ConstantLateralAction, OutwardLateral
from biped.tasks.planes import PlanePlacement, plane_placement
from biped.tasks.twrl import WalkingTask
from biped.tasks.twrl_config import TWRLConfig

#: What a summary keeps of an evaluation (the per-episode rows stay in the cache).
EVALUATION_KEYS = (
    "episodes",
    "seed",
    "success_rate",
    "successes",
    "walk_s_per_episode",
    "mean_walk_s",
    "mean_speed_mps",
    "mean_speed_error_mps",
    "speed_error_steps",
    "failures",
    "distinct_episodes",
)


def constant_dropping(config: TWRLConfig, seed: int) -> dict:
    """The constant-dropping baseline's run of ``seed`` (see the module).

    A 3D robot's constants are in both planes: every pair of a sagittal end (the config's
    action set) and a lateral end outward of the body (its lateral actions), held every step
    (the baseline ``constant:END_M:OUT_M``); constant ``a`` is the pair
    ``divmod(a, n_lateral)``, the order a permutation of all of them.

    Returns
    -------
    dict
        ``success``, ``trials_to_success`` (None if every constant failed), ``trials``,
        ``order`` (action indices in the order tried), ``final_action`` (the one that walked,
        or None), ``walk_s_per_trial`` and ``sim_s``; for a 3D robot also ``n_constants`` and
        ``final_constant`` (its ``end_ahead_of_hip_m`` and ``outward_m``, or None; with an
        action base, ``correction_ahead_m`` or ``correction_outward_m`` in that plane: the
        constants are then corrections of the rules, held as learning holds an action).
    """
    task = WalkingTask(config)
    constants = _constants(task)
    rng = np.random.default_rng(seed)
    order = [int(a) for a in rng.permutation(len(constants))]
    walks: list[float] = []
    final = None
    for action in order:
        policy = constants[action][0]
        in_a_row = 0
        while final is None and len(walks) < config.max_trials:
            episode = task.run_episode(policy, rng)
            walks.append(episode.walk_s)
            if episode.failure is not None:
                break
            in_a_row += 1
            if in_a_row == config.success_trials:
                final = action
        if final is not None or len(walks) >= config.max_trials:
            break
    result = {
        "seed": seed,
        "success": final is not None,
        "trials_to_success": len(walks) if final is not None else None,
        "trials": len(walks),
        "order": order,
        "final_action": final,
        "walk_s_per_trial": walks,
        "sim_s": sum(walks),
    }
    if task.spatial:
        result["n_constants"] = len(constants)
        result["final_constant"] = None if final is None else constants[final][1]
    return result


def _constants(task: WalkingTask) -> list[tuple[FootPlacementPolicy, dict]]:
    """Constant dropping's constants, by action index: each a policy and what it holds."""
    actions = task.actions
    if actions.residual:  # a constant correction of the base (planar only)
        return [(ConstantAction(actions, a), {}) for a in range(actions.n_actions)]
    sagittal = [actions.swing(a) for a in range(actions.n_actions)]
    if not task.spatial:
        return [(FixedPlacement(s.end_ahead_of_hip_m, s.swing_time_s), {}) for s in sagittal]
    c = task.config
    if (c.action_base, c.lateral_action_base) != ("none", "none"):
        return _corrections_3d(task)
    constants = []
    for s in sagittal:
        for outward_m in task.frontal_actions.outward_m:
            policy = PlanePlacement(
                FixedPlacement(s.end_ahead_of_hip_m, s.swing_time_s),
                lateral_rule=OutwardLateral(outward_m),
            )
            held = {"end_ahead_of_hip_m": s.end_ahead_of_hip_m, "outward_m": outward_m}
            constants.append((policy, held))
    return constants


def _corrections_3d(task: WalkingTask) -> list[tuple[FootPlacementPolicy, dict]]:
    """A 3D robot's constants when its actions are corrections of the rules (an action base in
    either plane): every pair of a sagittal and a frontal action held every step, made swings
    as learning makes them (:func:`~biped.tasks.planes.plane_placement` of "both", each part a
    constant action), so that a correction is added to its rule's end, followed through the
    swing; what a pair holds is named by what its numbers are."""
    c = task.config
    lateral = task.frontal_actions
    x_name = "correction_ahead_m" if c.action_base != "none" else "end_ahead_of_hip_m"
    y_name = "correction_outward_m" if c.lateral_action_base != "none" else "outward_m"
    constants = []
    for i in range(task.actions.n_actions):
        for j in range(lateral.n_actions):
            parts = (ConstantAction(task.actions, i), ConstantLateralAction(lateral, j))
            policy = plane_placement(
                "both",
                parts,
                action_base=c.action_base,
                lateral_action_base=c.lateral_action_base,
            )
            held = {x_name: task.actions.value_m(i), y_name: lateral.outward_m[j]}
            constants.append((policy, held))
    return constants


def _key(*parts: object) -> str:
    return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()[:20]


#: Fields added to :class:`TWRLConfig` after evaluations were first cached, with the default
#: that they had implicitly before: left out of a cache key at that value, so that the caches
#: of earlier runs still hold.
_LATER_FIELDS = {
    "success_trials": 1,
    "validation_courses": 0,
    "validation_min_success": 1.0,
    "initial_value": 0.0,
}


def _cache_dict(config: TWRLConfig, learning: bool = True) -> dict:
    """``config.to_dict()`` as cache keys see it; without ``learning``, with no field that only
    decides how learning goes or when it stops (a baseline's walks do not depend on them)."""
    data = config.to_dict()
    for name, default in _LATER_FIELDS.items():
        if data[name] == default or not learning:
            del data[name]
    if not learning:
        data.pop("validation_terrains", None)
    return data


def _agent_digest(state: dict[str, np.ndarray]) -> str:
    digest = hashlib.sha256()
    for name in sorted(state):
        digest.update(name.encode())
        digest.update(np.ascontiguousarray(state[name]).tobytes())
    return digest.hexdigest()[:20]


def run_job(job: tuple) -> dict:
    """One cached piece of work: an evaluation or a constant-dropping run.

    ``(kind, cache, key, config, *arguments)`` as :func:`agent_job`, :func:`baseline_job` and
    :func:`drop_job` make them; a result already in the cache is read, not recomputed. An
    evaluation's arguments may end in a ``batch`` (episodes walked in lockstep, default 1).
    """
    kind, cache, key, config, *rest = job
    path = Path(cache) / f"{key}.json" if cache is not None else None
    if path is not None and path.exists():
        return read_json(path)["result"]
    config = TWRLConfig.from_dict(config)
    if kind == "drop":
        result = constant_dropping(config, rest[0])
    else:
        policy, episodes, seed, *more = rest
        batch = int(more[0]) if more else 1
        if kind == "agent":
            policy = load_checkpoint(policy).progress.learner
        full = evaluate(config, policy, episodes=episodes, seed=seed, batch=batch)
        result = {k: full[k] for k in EVALUATION_KEYS}
    if path is not None:
        write_json(path, {"job": [kind, key], "result": result})
    return result


def agent_job(
    config: TWRLConfig,
    run_dir: str | os.PathLike[str],
    episodes: int,
    evaluation_seed: int,
    cache: str | None,
    batch: int = 1,
) -> tuple:
    """The held-out evaluation of the agent in ``run_dir`` (its ``checkpoint.npz``), as a job;
    ``batch`` > 1 walks its episodes in lockstep (a key of its own: the batch simulator's
    round-off may change a walk)."""
    data = config.to_dict()
    path = Path(run_dir) / "checkpoint.npz"
    digest = _agent_digest(load_checkpoint(path).progress.learner.state_dict())
    key = _key("evaluate", _cache_dict(config), digest, episodes, evaluation_seed, *_batched(batch))
    return ("agent", cache, key, data, str(path), episodes, evaluation_seed, *_batched(batch))


def _batched(batch: int) -> tuple[int, ...]:
    """What a job and its cache key add for ``batch``: nothing at 1 (the keys of every run
    before it), else the batch."""
    return () if batch == 1 else (int(batch),)


def baseline_names(config: TWRLConfig) -> list[str]:
    """The baselines beside a config: every action held constant, Raibert, the capture point."""
    n_actions = WalkingTask(config).actions.n_actions
    return [f"action:{a}" for a in range(n_actions)] + ["raibert", "capture-point"]


def baseline_job(
    config: TWRLConfig,
    name: str,
    episodes: int,
    evaluation_seed: int,
    cache: str | None,
    batch: int = 1,
) -> tuple:
    """The held-out evaluation of the baseline ``name`` (of :func:`baseline_names`), as a job
    (``batch`` as :func:`agent_job`'s)."""
    data = config.to_dict()
    key = _key(
        "evaluate",
        _cache_dict(config, learning=False),
        name,
        episodes,
        evaluation_seed,
        *_batched(batch),
    )
    return ("baseline", cache, key, data, name, episodes, evaluation_seed, *_batched(batch))


def drop_job(config: TWRLConfig, seed: int, cache: str | None) -> tuple:
    """Constant dropping's run of ``seed``, as a job."""
    data = config.to_dict()
    return ("drop", cache, _key("drop", _cache_dict(config), int(seed)), data, int(seed))


def variant_baselines(
    config: TWRLConfig,
    seeds: Sequence[int],
    run_dirs: Sequence[str | os.PathLike[str]],
    episodes: int = 20,
    evaluation_seed: int = 0,
    max_workers: int | None = None,
    cache_dir: str | os.PathLike[str] | None = None,
    batch: int = 1,
) -> tuple[dict, dict]:
    """The held-out evaluation of each seed's agent, and the baselines, of one config.

    Parameters
    ----------
    config : TWRLConfig
        The variant.
    seeds, run_dirs : sequence
        The learning runs (one directory with a ``checkpoint.npz`` per seed).
    episodes, evaluation_seed : int
        The held-out episodes (:func:`~biped.tasks.evaluate.evaluate`).
    max_workers : int, optional
        Processes (the cpu count by default); the results are the same for any number.
    cache_dir : path, optional
        Where each evaluation is cached (see the module).
    batch : int
        Episodes each evaluation walks in lockstep on the batch simulator
        (:func:`~biped.tasks.evaluate.evaluate`); 1 (the default) one at a time.

    Returns
    -------
    held_out, baselines : dict
        See :func:`held_out_summary` and :func:`baseline_summary`.
    """
    cache = None if cache_dir is None else str(cache_dir)
    if cache is not None:
        Path(cache).mkdir(parents=True, exist_ok=True)
    jobs = [agent_job(config, d, episodes, evaluation_seed, cache, batch) for d in run_dirs]
    names = baseline_names(config)
    jobs += [baseline_job(config, name, episodes, evaluation_seed, cache, batch) for name in names]
    jobs += [drop_job(config, seed, cache) for seed in seeds]
    workers = max_workers if max_workers is not None else os.cpu_count() or 1
    if workers == 1:
        results = [run_job(job) for job in jobs]
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            results = list(pool.map(run_job, jobs))
    agents = results[: len(run_dirs)]
    named = dict(zip(names, results[len(run_dirs) : len(run_dirs) + len(names)], strict=True))
    drops = results[len(run_dirs) + len(names) :]
    return held_out_summary(agents), baseline_summary(config, named, drops)


def held_out_summary(agents: Sequence[dict]) -> dict:
    """Per seed and over seeds: the frozen agents' held-out success rates and walks."""
    rates = [a["success_rate"] for a in agents]
    return {
        "episodes": agents[0]["episodes"] if agents else 0,
        "seed": agents[0]["seed"] if agents else None,
        "distinct_episodes": agents[0]["distinct_episodes"] if agents else 0,
        "success_rate": rates,
        "success_rate_median": _median(rates),
        "mean_walk_s": [a["mean_walk_s"] for a in agents],
        "mean_speed_mps": [a["mean_speed_mps"] for a in agents],
        **_speed_errors(agents),
        "failures": [a["failures"] for a in agents],
    }


def _speed_errors(agents: Sequence[dict]) -> dict:
    """``mean_speed_error_mps`` per seed (:func:`~biped.tasks.evaluate.evaluate`'s, with speed
    commands) and its median; nothing when no evaluation measured one."""
    errors = [a.get("mean_speed_error_mps") for a in agents]
    if all(e is None for e in errors):
        return {}
    known = [e for e in errors if e is not None]
    return {"mean_speed_error_mps": errors, "mean_speed_error_mps_median": _median(known)}


def baseline_summary(config: TWRLConfig, named: dict, drops: Sequence[dict]) -> dict:
    """The constants, the best of them, constant dropping, Raibert and the capture point.

    ``drops`` are :func:`constant_dropping`'s runs, one per seed.
    """
    actions = WalkingTask(config).actions
    constants = []
    for name, result in named.items():
        if not name.startswith("action:"):
            continue
        a = int(name.partition(":")[2])
        held = (
            {"cap_m": actions.value_m(a), "base": actions.base}
            if actions.base == "raibert-capped"
            else {"correction_m": actions.value_m(a), "base": actions.base}
            if actions.residual
            else {"end_ahead_of_hip_m": actions.swing(a).end_ahead_of_hip_m}
        )
        constants.append(
            {
                "action": a,
                **held,
                "swing_time_s": actions.swing_times_s[a % len(actions.swing_times_s)],
                **{k: result[k] for k in ("success_rate", "mean_walk_s", "mean_speed_mps")},
                **(
                    {"mean_speed_error_mps": result["mean_speed_error_mps"]}
                    if result.get("mean_speed_error_mps") is not None
                    else {}
                ),
            }
        )
    best = max(constants, key=lambda c: (c["success_rate"], c["mean_walk_s"], -c["action"]))
    rates = {c["action"]: c["success_rate"] for c in constants}
    finals = [d["final_action"] for d in drops]
    return {
        "constants": constants,
        "best_constant": best,
        "constants_walking_every_episode": sum(1 for c in constants if c["success_rate"] == 1.0),
        "n_constants": len(constants),
        "constant_dropping": {
            "runs": len(drops),
            "successes": sum(1 for d in drops if d["success"]),
            "trials_to_success": [d["trials_to_success"] for d in drops],
            "final_action": finals,
            "final_constant_success_rate": [None if a is None else rates[a] for a in finals],
        },
        "raibert": named["raibert"],
        "capture_point": named["capture-point"],
    }


def _median(values: Sequence[float]) -> float:
    ordered = sorted(values)
    if not ordered:
        return math.nan
    mid = len(ordered) // 2
    return ordered[mid] if len(ordered) % 2 else (ordered[mid - 1] + ordered[mid]) / 2.0
