"""A stopping rule on validation courses: learning ends when the frozen policy walks them.

With ``TWRLConfig.validation_courses`` N > 0, the seed's stopping rule (``success_trials``
trials in a row that walk ``success_walk_s``) no longer ends learning by itself: it is then
the frozen greedy policy (:class:`~biped.tasks.frozen.FrozenPolicy`, what ``biped evaluate``
walks) that must walk at least ``validation_min_success`` of N fixed validation courses
(:meth:`~biped.tasks.twrl.WalkingTask.run_episode`, the walk of a trial, without learning).
If it does not, learning goes on, and the courses are walked again at the next trial that
meets the seed's rule. One lucky course can end the seed's rule; a policy that walks a whole
set of courses it never learned on is one that generalises.

The validation streams, stated. Course ``c`` draws everything (its start, terrain, pushes,
commands) from ``SeedSequence(VALIDATION_SEED, spawn_key=(VALIDATION_STREAM, c))``: the same
courses for every run and every seed, and (their spawn key's first word differing from the
evaluation's :data:`~biped.tasks.evaluate.EVALUATION_STREAM`, and learning's key being empty)
disjoint from the courses of every learning run and of every held-out evaluation, whatever
the seeds (see :mod:`biped.tasks.evaluate` for why NumPy keeps such sequences apart).

With ``TWRLConfig.validation_terrains``, course ``c`` walks the fixed ground
``validation_terrains[c]`` instead of the one its stream would draw; the rest of the course
(start, pushes, commands) is still drawn from its stream. A few drawn staircases may all miss
the ends of a range of rises and treads; named ones can sit on its corners.

The check is a pure function of the learners' weights: a run resumed from a checkpoint walks
the same courses with the same agent and comes to the same decision, so resuming stays exact.
The validation walks are not trials: they are not in the trial records, the trial count or
the run's ``sim_s``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from biped.dynamics.terrain import parse_terrain_spec
from biped.learning import QLearner

#: The first word of every validation course's spawn key (see the module).
VALIDATION_STREAM = 0x7A1D
#: The seed of the validation courses: one fixed set for every run.
VALIDATION_SEED = 0


def course_generator(course: int) -> np.random.Generator:
    """The generator of validation course ``course`` (see the module)."""
    if isinstance(course, bool) or not isinstance(course, (int, np.integer)) or course < 0:
        raise ValueError(f"course must be a non-negative integer, got {course!r}")
    sequence = np.random.SeedSequence(VALIDATION_SEED, spawn_key=(VALIDATION_STREAM, int(course)))
    return np.random.default_rng(sequence)


@dataclass(frozen=True)
class Validation:
    """The outcome of one validation.

    Attributes
    ----------
    passed : bool
        At least ``needed`` courses walked ``success_walk_s``.
    successes : int
        Courses walked, of those walked (the walk stops once the outcome is decided).
    walked : int
        Courses walked.
    needed : int
        Successes needed: ``ceil(validation_min_success * validation_courses)``.
    walk_s : float
        Simulated time of the walks (s).
    """

    passed: bool
    successes: int
    walked: int
    needed: int
    walk_s: float


def successes_needed(courses: int, min_success: float) -> int:
    """``ceil(min_success * courses)``, at least 1 (the product rounded to 1e-9 first, so that
    0.8 of 5 needs 4, not 5)."""
    return max(1, math.ceil(round(min_success * courses, 9)))


def validate(task, learners: list[QLearner]) -> Validation:
    """Walk the frozen greedy policy of ``learners`` on ``task``'s validation courses.

    The policy is :meth:`~biped.tasks.twrl.WalkingTask.frozen_policy`, the one construction
    ``biped evaluate`` walks too (once they were built apart, and a "next-step" learner's
    state was validated as one with a speed command).

    ``task`` is a :class:`~biped.tasks.twrl.WalkingTask` whose config has
    ``validation_courses`` > 0; the walk stops as soon as the outcome is decided (enough
    successes, or too few courses left to reach them).
    """
    config = task.config
    courses = config.validation_courses
    if courses < 1:
        raise ValueError(f"validation_courses must be at least 1, got {courses!r}")
    policy = task.frozen_policy(learners)
    needed = successes_needed(courses, config.validation_min_success)
    terrains = [
        parse_terrain_spec(text, "TWRLConfig.validation_terrains").make()
        for text in config.validation_terrains
    ]
    ground = task.sim.terrain
    try:
        return _walk_courses(task, policy, courses, needed, terrains)
    finally:
        # A fixed learning ground is the simulator's own (WalkingTask.conditions): put it back.
        if terrains and task.sim.terrain is not ground:
            task.sim.set_terrain(ground)
            task.check.terrain = ground


def _walk_courses(task, policy, courses: int, needed: int, terrains: list) -> Validation:
    """The walks of :func:`validate`, course by course until the outcome is decided."""
    successes, walk_s = 0, 0.0
    for course in range(courses):
        rng = course_generator(course)
        if terrains:
            conditions = replace(task.conditions(rng), terrain=terrains[course])
            episode = task.run_episode(policy, rng, conditions=conditions)
        else:
            episode = task.run_episode(policy, rng)
        walk_s += episode.walk_s
        successes += episode.failure is None
        if successes >= needed or successes + (courses - course - 1) < needed:
            return Validation(successes >= needed, successes, course + 1, needed, walk_s)
    return Validation(successes >= needed, successes, courses, needed, walk_s)
