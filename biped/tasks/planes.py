"""A 3D robot's foot placement in two planes, each by a learned agent or by a rule.

:class:`PlanePlacement` is the :class:`~biped.control.placement.FootPlacementPolicy` that a 3D
learning task hands to :class:`~biped.control.turkey3d.TurkeyWalking3D`. At each touchdown it
asks its sagittal part for the end position ahead of the hip and the swing time, and its frontal
part for the lateral end position, each part reading its own plane of the
:class:`~biped.control.placement.TouchdownState` (the planes decoupled, as the seed assumes), or
one joint agent for both. What is learned is ``TWRLConfig.learn_planes``:

==============  =================================  ==========================================
learn_planes    sagittal part                      frontal part
==============  =================================  ==========================================
``sagittal``    agent (the planar robot's task)    the reference M2 rule, followed
``frontal``     Raibert's rule, followed           agent (:mod:`biped.tasks.frontal`)
``both``        agent                              a second agent
``joint``       one agent over both states and the product of both action sets
==============  =================================  ==========================================

An agent decides once per touchdown and its decision holds through the swing; a rule is the
3D preset's (:func:`~biped.control.presets.placement_policy_3d`), which follows the body through
the swing: decided once at a touchdown, the presets fell within 2 to 4 s (see there). When a part
is a rule, the placement is a :class:`FollowingPlanePlacement`, whose rule part follows the body
at every tick: inside the compiled tick of :mod:`biped.control.turkey3d_kernel` (its
:meth:`~FollowingPlanePlacement.followed_rules`), which holds the agent's part of the last
decision, so that Python is asked only at touchdowns, as for ``both``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

import numpy as np

from biped.control.lateral_placement import LateralRule
from biped.control.placement import (
    FootPlacementPolicy,
    RaibertPlacement,
    SwingParameters,
    TouchdownState,
)
from biped.control.presets import placement_policy_3d
from biped.tasks.actions import ActionSet
from biped.tasks.frontal import LateralActions, frontal_vector, swing_side
from biped.tasks.observation import Observation

#: The agents each ``learn_planes`` learns, in the order of a run's learners.
PLANE_AGENTS = {
    "sagittal": ("sagittal",),
    "frontal": ("frontal",),
    "both": ("sagittal", "frontal"),
    "joint": ("joint",),
}


def sagittal_rule() -> FootPlacementPolicy:
    """Raibert's sagittal rule of the 3D preset ``raibert`` (a fresh one: it sums step errors)."""
    return placement_policy_3d("raibert").sagittal


def lateral_rule() -> LateralRule:
    """The reference M2 lateral rule of the 3D preset ``m2-reference``."""
    return placement_policy_3d("m2-reference").lateral


def sagittal_vector(state: TouchdownState, ground: bool = False) -> np.ndarray:
    """The sagittal agent's state: the seed's three numbers (:class:`Observation`); with
    ``ground``, then the ground the robot is told of (the touchdown's ``ground_slope_rad``:
    ``TWRLConfig.terrain_knowledge``, as the planar robot's state)."""
    return Observation.from_touchdown(state, ground_slope=ground).vector()


def sagittal_observer(ground: bool) -> Callable[[TouchdownState], np.ndarray]:
    """The sagittal agent's state (:func:`sagittal_vector`), with the ground or without."""

    def observe(state: TouchdownState) -> np.ndarray:
        return sagittal_vector(state, ground)

    return observe


def joint_observer(roll: bool, ground: bool = False) -> Callable[[TouchdownState], np.ndarray]:
    """The joint agent's state: the sagittal numbers (with ``ground``, the ground's last of
    them), then the frontal ones."""

    def observe(state: TouchdownState) -> np.ndarray:
        return np.concatenate((sagittal_vector(state, ground), frontal_vector(state, roll)))

    return observe


def frontal_observer(roll: bool) -> Callable[[TouchdownState], np.ndarray]:
    """The frontal agent's state (:func:`~biped.tasks.frontal.frontal_vector`)."""

    def observe(state: TouchdownState) -> np.ndarray:
        return frontal_vector(state, roll)

    return observe


def joint_swing(
    sagittal: ActionSet, lateral: LateralActions
) -> Callable[[int, TouchdownState], SwingParameters]:
    """The swing of a joint action: index ``i_sagittal * n_lateral + i_lateral``."""
    n_lateral = lateral.n_actions

    def swing_of(action: int, state: TouchdownState) -> SwingParameters:
        i_sagittal, i_lateral = divmod(int(action), n_lateral)
        swing = sagittal.swing(i_sagittal)
        return replace(swing, end_left_of_hip_m=lateral.end_left_of_hip_m(i_lateral, state))

    return swing_of


class PlanePlacement:
    """The sagittal part's swing with the frontal part's lateral end (see the module).

    Parameters
    ----------
    sagittal : FootPlacementPolicy
        Gives the end position ahead of the hip and the swing time (and, with no frontal part,
        the lateral end too: a joint agent).
    frontal : FootPlacementPolicy, optional
        An agent whose swing's ``end_left_of_hip_m`` is the lateral end.
    lateral_rule : LateralRule, optional
        A rule for the lateral end instead (not with ``frontal``).
    blame_by_plane : bool
        :meth:`fail` tells each plane's part only the failures of its plane and of both
        (``TWRLConfig.blame_by_plane``); a joint agent (no frontal part, no lateral rule) is
        told every failure.
    sagittal_learns_frontal_failures : bool
        With ``blame_by_plane``, the sagittal part is told the frontal plane's failures too
        (``TWRLConfig.sagittal_learns_frontal_failures``): only the frontal part is spared the
        other plane's.
    """

    def __init__(
        self,
        sagittal: FootPlacementPolicy,
        frontal: FootPlacementPolicy | None = None,
        lateral_rule: LateralRule | None = None,
        blame_by_plane: bool = False,
        sagittal_learns_frontal_failures: bool = False,
    ) -> None:
        if frontal is not None and lateral_rule is not None:
            raise ValueError("PlanePlacement takes a frontal agent or a lateral rule, not both")
        self.sagittal = sagittal
        self.frontal = frontal
        self.lateral_rule = lateral_rule
        self.blame_by_plane = bool(blame_by_plane)
        self.sagittal_learns_frontal_failures = bool(sagittal_learns_frontal_failures)
        self._held: SwingParameters | None = None

    @property
    def parts(self) -> tuple:
        """The sagittal part, then the frontal one if there is one."""
        return (self.sagittal,) if self.frontal is None else (self.sagittal, self.frontal)

    def start_trial(self, state: TouchdownState) -> None:
        """The start of a walk as a touchdown: each agent's first state is its view of it."""
        for part in self.parts:
            start_state = getattr(part, "start_state", None)
            if start_state is not None:
                observe = getattr(part, "observe", None) or sagittal_vector
                start_state(observe(state))

    def reset(self) -> None:
        """A new walk: every part forgets its pending step."""
        for part in self.parts:
            reset = getattr(part, "reset", None)
            if reset is not None:
                reset()
        self._held = None

    def choose(self, state: TouchdownState) -> SwingParameters:
        """The next swing: each plane's part decides from the touchdown."""
        swing = self.sagittal.choose(state)
        if self.frontal is not None:
            y = self.frontal.choose(state).end_left_of_hip_m
            swing = replace(swing, end_left_of_hip_m=y)
        elif self.lateral_rule is not None:
            swing = replace(swing, end_left_of_hip_m=self.lateral_rule.end_left_of_hip_m(state))
        self._held = swing
        return swing

    @property
    def part_planes(self) -> tuple[str, ...]:
        """The plane of each of :attr:`parts`: "sagittal", then "frontal"; a joint agent's is
        "" (both)."""
        joint = self.frontal is None and self.lateral_rule is None
        return ("",) if joint else ("sagittal", "frontal")[: len(self.parts)]

    def fail(self, kind: str, plane: str = "") -> float:
        """The walk failed, of kind ``kind`` in the plane ``plane`` ("" for both: see
        :attr:`~biped.tasks.failure.Failure.plane`): every learning part makes its terminal
        update, but with :attr:`blame_by_plane` a part of the other plane only ends its walk
        (``truncate``), unless it is the sagittal part, the failure the frontal plane's and
        :attr:`sagittal_learns_frontal_failures` on; return the reward."""
        reward = 0.0
        for part, own in zip(self.parts, self.part_planes, strict=True):
            told = self.sagittal_learns_frontal_failures and (own, plane) == ("sagittal", "frontal")
            if self.blame_by_plane and plane and own and plane != own and not told:
                truncate = getattr(part, "truncate", None)
                if truncate is not None:
                    truncate()
                continue
            fail = getattr(part, "fail", None)
            if fail is not None:
                reward = fail(kind)
        return reward


class FollowingPlanePlacement(PlanePlacement):
    """A :class:`PlanePlacement` whose rule part follows the body through the swing.

    :meth:`update` (asked at every tick for each leg in the air) keeps the agent's decision of
    the last touchdown and redoes the rule's part for the state now: Raibert's ``follow`` for the
    sagittal rule, the lateral rule for the frontal one. A
    :class:`~biped.control.turkey3d.TurkeyWalking3D` runs the rules it knows inside its compiled
    tick instead (:meth:`followed_rules`), with the same arithmetic.

    With a ``sagittal_base`` (a :class:`~biped.control.placement.RaibertPlacement`:
    ``TWRLConfig.action_base`` "raibert") the sagittal agent's end position is a correction
    ``c_x``: the foot lands at the base's end, followed through the swing (its summed step error
    added at each touchdown, as the ``raibert`` preset's), plus ``c_x``, clipped to the base's
    reach, with the base's swing time. With a ``lateral_base`` (a lateral rule:
    ``TWRLConfig.lateral_action_base`` "m2-reference") the frontal agent's lateral end is an
    outward correction ``c_y`` (``side * end_left_of_hip_m``): the rule's end, followed, plus
    ``c_y`` outward, kept in the rule's width band. A zero correction is the base rule itself.
    """

    def __init__(
        self,
        sagittal: FootPlacementPolicy,
        frontal: FootPlacementPolicy | None = None,
        lateral_rule: LateralRule | None = None,
        blame_by_plane: bool = False,
        sagittal_learns_frontal_failures: bool = False,
        sagittal_base: RaibertPlacement | None = None,
        lateral_base: LateralRule | None = None,
    ) -> None:
        super().__init__(
            sagittal, frontal, lateral_rule, blame_by_plane, sagittal_learns_frontal_failures
        )
        if sagittal_base is not None and type(sagittal_base) is not RaibertPlacement:
            raise ValueError(
                "FollowingPlanePlacement.sagittal_base must be a RaibertPlacement, got "
                f"{type(sagittal_base).__name__}"
            )
        if lateral_base is not None and (frontal is None or lateral_rule is not None):
            raise ValueError(
                "FollowingPlanePlacement.lateral_base corrects a frontal agent's lateral end: "
                "it needs a frontal agent and no lateral rule"
            )
        self.sagittal_base = sagittal_base
        self.lateral_base = lateral_base
        #: The last decision's corrections (ahead, outward; m), 0 for a plane without a base.
        self.corrections = (0.0, 0.0)

    def corrected_planes(self) -> tuple[bool, bool]:
        """Whether the (sagittal, frontal) agent's decision is a correction of a base rule."""
        return self.sagittal_base is not None, self.lateral_base is not None

    def reset(self) -> None:
        """A new walk: every part forgets its pending step, the sagittal base its summed
        speed error."""
        super().reset()
        if self.sagittal_base is not None:
            self.sagittal_base.reset()
        self.corrections = (0.0, 0.0)

    def choose(self, state: TouchdownState) -> SwingParameters:
        """The next swing; with a base, the agents' corrections held and the base's end plus
        them returned (the sagittal base sums this step's speed error)."""
        swing = super().choose(state)
        if self.sagittal_base is None and self.lateral_base is None:
            return swing
        self._hold_corrections(swing, state)
        if self.sagittal_base is not None:
            self.sagittal_base.integral.update(state)
        return self.update(state)

    def revise(self, state: TouchdownState) -> SwingParameters:
        """:meth:`choose` at the same ``state`` once more, the agents' answers changed (an agent
        outside that acts only after it has seen the touchdown: :mod:`biped.tasks.gym_env`);
        the sagittal base's summed step error is not added again."""
        swing = PlanePlacement.choose(self, state)
        if self.sagittal_base is None and self.lateral_base is None:
            return swing
        self._hold_corrections(swing, state)
        return self.update(state)

    def _hold_corrections(self, swing: SwingParameters, state: TouchdownState) -> None:
        """The agents' corrections in ``swing`` (their decision at ``state``), held."""
        c_x = swing.end_ahead_of_hip_m if self.sagittal_base is not None else 0.0
        c_y = swing_side(state) * swing.end_left_of_hip_m if self.lateral_base is not None else 0.0
        self.corrections = (c_x, c_y)

    def followed_rules(self) -> tuple[FootPlacementPolicy | None, LateralRule | None] | None:
        """The rules :meth:`update` follows, (sagittal, lateral), None for a plane whose part
        of the last decision it holds (an agent's), for a controller that follows them itself
        and holds the rest of its last decision (the swing it was handed by :meth:`choose`, and
        with a base the :attr:`corrections`); None when :meth:`update` is not this class's
        own (a subclass's)."""
        if type(self).update is not FollowingPlanePlacement.update:
            return None
        sagittal = self.sagittal if getattr(self.sagittal, "follow", None) is not None else None
        if self.sagittal_base is not None:
            sagittal = self.sagittal_base
        lateral = self.lateral_base if self.lateral_base is not None else self.lateral_rule
        return sagittal, lateral

    def update(self, state: TouchdownState) -> SwingParameters:
        """The swing for the state now: the agent's part held, the rule's part followed (with
        a base, the rule's part plus the agent's held correction)."""
        swing = self._held if self._held is not None else self.choose(state)
        follow = getattr(self.sagittal, "follow", None)
        if self.sagittal_base is not None:
            base = self.sagittal_base
            x = base.follow(state).end_ahead_of_hip_m + self.corrections[0]
            low, high = base.min_end_m, base.max_end_m
            x = low if x < low else high if x > high else x
            swing = replace(swing, end_ahead_of_hip_m=x, swing_time_s=base.swing_time_s)
        elif follow is not None:
            x = follow(state)
            swing = replace(
                swing, end_ahead_of_hip_m=x.end_ahead_of_hip_m, swing_time_s=x.swing_time_s
            )
        if self.lateral_base is not None:
            rule = self.lateral_base
            side = swing_side(state)
            out = side * rule.end_left_of_hip_m(state) + self.corrections[1]
            low, high = rule.min_outward_m, rule.max_outward_m
            out = low if out < low else high if out > high else out
            swing = replace(swing, end_left_of_hip_m=side * out)
        elif self.lateral_rule is not None:
            swing = replace(swing, end_left_of_hip_m=self.lateral_rule.end_left_of_hip_m(state))
        return swing


def plane_placement(
    learn_planes: str,
    parts: Sequence[FootPlacementPolicy],
    blame_by_plane: bool = False,
    sagittal_learns_frontal_failures: bool = False,
    action_base: str = "none",
    lateral_action_base: str = "none",
) -> PlanePlacement:
    """The placement of ``learn_planes`` from its agents' policies ``parts`` (learning or
    frozen, in the order of :data:`PLANE_AGENTS`), with the rules it needs; ``blame_by_plane``
    and ``sagittal_learns_frontal_failures`` as :class:`PlanePlacement`'s. With
    ``action_base`` "raibert" the sagittal agent's actions correct :func:`sagittal_rule`, with
    ``lateral_action_base`` "m2-reference" the frontal agent's correct :func:`lateral_rule`
    (:class:`FollowingPlanePlacement`)."""
    names = PLANE_AGENTS.get(learn_planes)
    if names is None:
        raise ValueError(
            f"learn_planes must be one of {', '.join(PLANE_AGENTS)}; got {learn_planes!r}"
        )
    if len(parts) != len(names):
        raise ValueError(f"learn_planes {learn_planes!r} has {len(names)} agents, got {len(parts)}")
    blame = {
        "blame_by_plane": blame_by_plane,
        "sagittal_learns_frontal_failures": sagittal_learns_frontal_failures,
    }
    sagittal_agent = learn_planes in ("sagittal", "both")
    frontal_agent = learn_planes in ("frontal", "both")
    if action_base not in ("none", "raibert") or (action_base != "none" and not sagittal_agent):
        raise ValueError(
            f"action_base {action_base!r} with learn_planes {learn_planes!r}: a sagittal agent's "
            "actions correct Raibert's rule ('raibert', learn_planes 'sagittal' or 'both') or "
            "are end positions ('none')"
        )
    if lateral_action_base not in ("none", "m2-reference") or (
        lateral_action_base != "none" and not frontal_agent
    ):
        raise ValueError(
            f"lateral_action_base {lateral_action_base!r} with learn_planes {learn_planes!r}: a "
            "frontal agent's actions correct the reference rule ('m2-reference', learn_planes "
            "'frontal' or 'both') or are lateral end positions ('none')"
        )
    if action_base != "none":
        blame["sagittal_base"] = sagittal_rule()
    if lateral_action_base != "none":
        blame["lateral_base"] = lateral_rule()
    if learn_planes == "both" and (action_base != "none" or lateral_action_base != "none"):
        return FollowingPlanePlacement(parts[0], frontal=parts[1], **blame)
    if learn_planes == "sagittal":
        return FollowingPlanePlacement(parts[0], lateral_rule=lateral_rule(), **blame)
    if learn_planes == "frontal":
        return FollowingPlanePlacement(sagittal_rule(), frontal=parts[0], **blame)
    if learn_planes == "both":
        return PlanePlacement(parts[0], frontal=parts[1], **blame)
    return PlanePlacement(parts[0])


__all__ = [
    "PLANE_AGENTS",
    "FollowingPlanePlacement",
    "PlanePlacement",
    "frontal_observer",
    "joint_observer",
    "joint_swing",
    "lateral_rule",
    "plane_placement",
    "sagittal_rule",
    "sagittal_vector",
]
