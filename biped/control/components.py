"""Virtual components: the imaginary springs and dampers of virtual model control.

Each component is a frozen parameter set with a method that returns its force (or moment) as the
sum of named parts, so a controller can report what each spring, damper and feed-forward term
contributed. The parts are plain floats: these run every control tick and allocate nothing.

Sign convention: a component pulls its coordinate towards the desired value,
``F = k (x_d - x) + b (v_d - v) + F_ff``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from biped.control.turkey_laws import python as law


def _check(owner: str, name: str, value: float) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
        raise ValueError(f"{owner}.{name} must be a non-negative finite number, got {value!r}")


@dataclass(frozen=True)
class LinearSpringDamper:
    """A linear spring and damper in parallel, with a constant feed-forward force.

    Attributes
    ----------
    stiffness_n_per_m : float
        k (N/m).
    damping_ns_per_m : float
        b (N s/m).
    feedforward_n : float
        Constant force added to the spring and damper (N), for example the robot's weight.
    """

    stiffness_n_per_m: float
    damping_ns_per_m: float
    feedforward_n: float = 0.0

    def __post_init__(self) -> None:
        _check("LinearSpringDamper", "stiffness_n_per_m", self.stiffness_n_per_m)
        _check("LinearSpringDamper", "damping_ns_per_m", self.damping_ns_per_m)
        if not math.isfinite(self.feedforward_n):
            raise ValueError(
                f"LinearSpringDamper.feedforward_n must be finite, got {self.feedforward_n!r}"
            )

    def parts(
        self, x_m: float, v_mps: float, x_desired_m: float, v_desired_mps: float = 0.0
    ) -> tuple[float, float, float]:
        """(spring, damper, feed-forward) forces (N); their sum is :meth:`force`
        (:func:`~biped.control.turkey_laws.spring_damper_parts`)."""
        return law.spring_damper_parts(
            self.stiffness_n_per_m,
            self.damping_ns_per_m,
            self.feedforward_n,
            x_m,
            v_mps,
            x_desired_m,
            v_desired_mps,
        )

    def force(
        self, x_m: float, v_mps: float, x_desired_m: float, v_desired_mps: float = 0.0
    ) -> float:
        """Total force (N)."""
        spring, damper, feedforward = self.parts(x_m, v_mps, x_desired_m, v_desired_mps)
        return spring + damper + feedforward


@dataclass(frozen=True)
class RotationalSpringDamper:
    """A torsional spring and damper in parallel, with a constant feed-forward moment.

    Attributes
    ----------
    stiffness_nm_per_rad : float
        k (N m / rad).
    damping_nms_per_rad : float
        b (N m s / rad).
    feedforward_nm : float
        Constant moment (N m).
    """

    stiffness_nm_per_rad: float
    damping_nms_per_rad: float
    feedforward_nm: float = 0.0

    def __post_init__(self) -> None:
        _check("RotationalSpringDamper", "stiffness_nm_per_rad", self.stiffness_nm_per_rad)
        _check("RotationalSpringDamper", "damping_nms_per_rad", self.damping_nms_per_rad)
        if not math.isfinite(self.feedforward_nm):
            raise ValueError(
                f"RotationalSpringDamper.feedforward_nm must be finite, got {self.feedforward_nm!r}"
            )

    def parts(
        self,
        angle_rad: float,
        rate_radps: float,
        angle_desired_rad: float,
        rate_desired_radps: float = 0.0,
    ) -> tuple[float, float, float]:
        """(spring, damper, feed-forward) moments (N m); their sum is :meth:`moment`
        (:func:`~biped.control.turkey_laws.spring_damper_parts`)."""
        return law.spring_damper_parts(
            self.stiffness_nm_per_rad,
            self.damping_nms_per_rad,
            self.feedforward_nm,
            angle_rad,
            rate_radps,
            angle_desired_rad,
            rate_desired_radps,
        )

    def moment(
        self,
        angle_rad: float,
        rate_radps: float,
        angle_desired_rad: float,
        rate_desired_radps: float = 0.0,
    ) -> float:
        """Total moment (N m)."""
        spring, damper, feedforward = self.parts(
            angle_rad, rate_radps, angle_desired_rad, rate_desired_radps
        )
        return spring + damper + feedforward


@dataclass(frozen=True)
class LinearDamper:
    """A linear damper towards a desired velocity, ``F = b (v_d - v)``.

    Attributes
    ----------
    damping_ns_per_m : float
        b (N s/m).
    """

    damping_ns_per_m: float

    def __post_init__(self) -> None:
        _check("LinearDamper", "damping_ns_per_m", self.damping_ns_per_m)

    def force(self, v_mps: float, v_desired_mps: float) -> float:
        """Force (N)."""
        return self.damping_ns_per_m * (v_desired_mps - v_mps)
