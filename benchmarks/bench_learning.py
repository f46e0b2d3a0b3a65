"""Speed of TW-RL learning, printed as JSON.

- One fixed-start learning run of the default config to 100 s of walking (seed 0): its wall
  seconds, the simulated seconds in it, and their ratio.
- Microseconds per Q update for the table, the CMAC and the Gaussian RBF, as the runs configure
  them, measured in the same process one after the other.
- The same Q updates with the dense eligibility traces the learner had before its sparse ones
  (:class:`DenseTracesLearner`, the same arithmetic on every weight): ``q_update_us_dense`` and
  the ratio ``q_update_dense_over_sparse``.
- A learning run on random slopes (up to 0.1 rad, drawn anew each trial, no ankle control: the
  issue's hard case), seed 0, at most :data:`SLOPES_MAX_TRIALS` trials: simulated seconds per
  wall second against the floor of :data:`SLOPES_FLOOR_SIM_OVER_WALL`, and as a ratio to the
  flat-ground run measured just before it in the same process. Its process CPU seconds are
  printed too (``sim_over_cpu``): on a machine that other work shares, wall time overstates
  the cost.
- ``biped evaluate`` of 20 held-out episodes of 100 s (Raibert's rule from random starts, so
  that the episodes differ and nearly all walk the whole 100 s) on two worker processes:
  ``evaluate_20_episodes_wall_s``, the simulated seconds and their ratio.
- An M2 learning run (issue 10: both planes by two agents, sideways pushes up to 5 N s, the
  default task of ``biped learn m2``), seed 0, at most :data:`M2_MAX_TRIALS` trials: simulated
  seconds per wall second against the bar :data:`M2_FLOOR_SIM_OVER_WALL`, and as a ratio to the
  planar run of the same process.
- M2's *frontal* and *sagittal* (``--learn-planes``: one agent, the other plane by a rule that
  follows the body through the swing, in the compiled tick), seed 0, at most
  :data:`M2_RULE_PART_TRIALS` trials each: simulated seconds per wall and per CPU second.

Run: ``python benchmarks/bench_learning.py`` (one core, two for the evaluation; the first run
compiles Numba kernels, which is done before anything is timed).
"""

from __future__ import annotations

import json
import platform
import time

import numpy as np

from biped.experiments.run import run_learning
from biped.experiments.timing import q_update_us, q_update_us_by_approximator
from biped.learning import QLearner
from biped.learning.greedy import largest
from biped.tasks import twrl
from biped.tasks.evaluate import evaluate
from biped.tasks.twrl_config import TWRLConfig, task_defaults


class DenseTracesLearner(QLearner):
    """Q(lambda) as it was before the sparse traces: decay, move and clip every weight."""

    def _traced_update(self, state, action, target):  # noqa: ANN001, ANN202 (as the base)
        q = self.approximator.values(state)
        if not hasattr(self, "_dense"):
            self._dense = np.zeros(self.approximator.weights.shape)
        if q[action] == largest(q):
            self._dense *= self.config.gamma * self.config.trace_decay
        else:
            self._dense.fill(0.0)
        rows, coefficients = self.approximator.update_direction(state)
        column = self._dense[:, action]
        column[rows] = np.maximum(column[rows], coefficients)
        error = float(target) - float(q[action])
        self.approximator.add_to_weights(self._dense, self.config.alpha * error)
        self.approximator.clip_weights(self._ceiling)
        return error

    def end_episode(self) -> None:
        """Cut the dense traces too."""
        super().end_episode()
        if hasattr(self, "_dense"):
            self._dense.fill(0.0)


def dense_trace_figures(config: TWRLConfig, sparse_us: dict[str, float]) -> dict:
    """Microseconds per update with :class:`DenseTracesLearner`, and the ratio to the sparse."""
    def dense(c: TWRLConfig) -> DenseTracesLearner:
        learner = twrl.new_learner(c)
        return DenseTracesLearner(learner.approximator, learner.config)

    dense_us = {
        kind: round(q_update_us(config.replace(approximator=kind), make_learner=dense), 3)
        for kind in sparse_us
    }
    ratios = {kind: round(dense_us[kind] / sparse_us[kind], 2) for kind in dense_us}
    return {"q_update_us_dense": dense_us, "q_update_dense_over_sparse": ratios}

#: Worker processes of the timed evaluation (the issue's bar: under a minute on 2 cores).
EVALUATION_WORKERS = 2


def evaluation_figures() -> dict:
    """Time ``biped evaluate`` of 20 episodes of 100 s on :data:`EVALUATION_WORKERS` processes."""
    config = TWRLConfig(random_start=True)
    started = time.perf_counter()
    result = evaluate(config, "raibert", episodes=20, seed=0, workers=EVALUATION_WORKERS)
    wall = time.perf_counter() - started
    sim_s = sum(result["walk_s_per_episode"])
    return {
        "wall_s": round(wall, 2),
        "policy": "raibert, random start, evaluation seed 0",
        "workers": EVALUATION_WORKERS,
        "sim_s": round(sim_s, 1),
        "sim_over_wall": round(sim_s / wall, 1),
        "success_rate": result["success_rate"],
    }


#: The random-slopes run's bar: simulated seconds per wall second (issue 8).
SLOPES_FLOOR_SIM_OVER_WALL = 25.0
#: Trials of the timed random-slopes run (a bound on the benchmark's time, not a goal).
SLOPES_MAX_TRIALS = 40


def timed_learning_figures(
    config: TWRLConfig, label: str, floor: float, baseline_key: str, baseline: float
) -> dict:
    """Time one learning run of ``config`` (seed 0): its figures, its simulated seconds per wall
    second against ``floor`` and, as ``sim_over_wall_vs_<baseline_key>``, against ``baseline``."""
    started, cpu_started = time.perf_counter(), time.process_time()
    summary = run_learning(config, 0)
    wall = time.perf_counter() - started
    cpu = time.process_time() - cpu_started
    ratio = summary["sim_s"] / wall
    return {
        "config": label,
        "success": summary["success"],
        "trials": summary["trials"],
        "wall_s": round(wall, 2),
        "sim_s": round(summary["sim_s"], 1),
        "sim_over_wall": round(ratio, 1),
        "floor_sim_over_wall": floor,
        "meets_floor": ratio >= floor,
        f"sim_over_wall_vs_{baseline_key}": round(ratio / baseline, 3),
        "cpu_s": round(cpu, 2),
        "sim_over_cpu": round(summary["sim_s"] / cpu, 1),
    }


def random_slopes_figures(flat_sim_over_wall: float) -> dict:
    """Time a learning run on random slopes (see the module)."""
    config = TWRLConfig(
        terrain="random-slopes:0.1", ankle_control=False, max_trials=SLOPES_MAX_TRIALS
    )
    label = (
        "random slopes up to 0.1 rad, no ankle control, CMAC, seed 0, at most "
        f"{SLOPES_MAX_TRIALS} trials"
    )
    return timed_learning_figures(
        config, label, SLOPES_FLOOR_SIM_OVER_WALL, "flat", flat_sim_over_wall
    )


#: The M2 run's bar: simulated seconds per wall second (issue 10).
M2_FLOOR_SIM_OVER_WALL = 15.0
#: Trials of the timed M2 run (a bound on the benchmark's time).
M2_MAX_TRIALS = 30


def m2_figures(planar_sim_over_wall: float) -> dict:
    """Time an M2 learning run of ``biped learn m2``'s default task (see the module)."""
    config = task_defaults("m2").replace(max_trials=M2_MAX_TRIALS)
    run_learning(config.replace(max_trials=1, success_walk_s=1.0), 0)  # compile the 3D kernels
    label = (
        "M2, both planes as two agents, sideways pushes up to 5 N s, CMAC, seed 0, "
        f"at most {M2_MAX_TRIALS} trials"
    )
    return timed_learning_figures(
        config, label, M2_FLOOR_SIM_OVER_WALL, "planar", planar_sim_over_wall
    )


#: Trials of each timed M2 run with a rule part.
M2_RULE_PART_TRIALS = 10


def m2_rule_part_figures() -> dict:
    """Time M2's learning of one plane with the other by a rule, followed in the kernel."""
    figures = {}
    for planes in ("frontal", "sagittal"):
        config = task_defaults("m2").replace(learn_planes=planes, max_trials=M2_RULE_PART_TRIALS)
        run_learning(config.replace(max_trials=1, success_walk_s=1.0), 0)  # compile
        started, cpu_started = time.perf_counter(), time.process_time()
        summary = run_learning(config, 0)
        wall = time.perf_counter() - started
        cpu = time.process_time() - cpu_started
        figures[planes] = {
            "config": f"M2, --learn-planes {planes}, seed 0, at most {M2_RULE_PART_TRIALS} trials",
            "trials": summary["trials"],
            "wall_s": round(wall, 2),
            "sim_s": round(summary["sim_s"], 1),
            "sim_over_wall": round(summary["sim_s"] / wall, 1),
            "cpu_s": round(cpu, 2),
            "sim_over_cpu": round(summary["sim_s"] / cpu, 1),
        }
    return figures


def main() -> None:
    """Print the benchmark's JSON."""
    config = TWRLConfig()
    run_learning(config.replace(max_trials=1, success_walk_s=1.0), 0)  # compile, warm caches
    started = time.perf_counter()
    summary = run_learning(config, 0)
    wall = time.perf_counter() - started
    slopes = random_slopes_figures(summary["sim_s"] / wall)
    evaluation = evaluation_figures()
    # Against the single-process learning run of the same run: about 2 when two cores are free.
    evaluation["sim_over_wall_vs_learning_run"] = round(
        evaluation["sim_over_wall"] * wall / summary["sim_s"], 2
    )
    report = {
        "learning_run": {
            "config": "fixed start, ankle control, CMAC, end position (defaults), seed 0",
            "success": summary["success"],
            "trials": summary["trials"],
            "wall_s": round(wall, 2),
            "sim_s": round(summary["sim_s"], 1),
            "sim_over_wall": round(summary["sim_s"] / wall, 1),
            "q_updates": summary["q_updates"],
        },
        "random_slopes_learning_run": slopes,
        "m2_learning_run": m2_figures(summary["sim_s"] / wall),
        "m2_rule_part_runs": m2_rule_part_figures(),
        "q_update_us": (costs := q_update_us_by_approximator(config)),
        **dense_trace_figures(config, costs),
        "evaluation": evaluation,
        "evaluate_20_episodes_wall_s": evaluation["wall_s"],
        "python": platform.python_version(),
        "machine": platform.machine(),
    }
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
