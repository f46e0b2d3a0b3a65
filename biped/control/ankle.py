"""Local control at the stance ankle, bounded by the foot.

``tau = B_a (v - v_d)``: a hip moving too fast is pushed back by pressing the toe down (a positive
ankle torque turns the foot toe-down and the shin, by reaction, backwards). The foot cannot take
any torque: with normal force ``F_n`` the centre of pressure sits ``tau / F_n`` ahead of the ankle,
and it must stay between the heel and the toe. So ``tau`` is clipped to
``[-F_n (heel - margin), F_n (toe - margin)]``.

More exactly, the moments on a flat foot about its ankle balance when
``tau + W_f x_f = d F_n + h F_x``: the sole lies ``h`` below the ankle, so the ground's horizontal
force ``F_x`` has a lever too, and the foot's own weight ``W_f`` acts ``x_f`` ahead of the ankle.
With ``h`` and ``W_f x_f`` given, the bounds shift by ``h F_x - W_f x_f``; both default to zero.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba

from biped.control.turkey_laws import python as law


@numba.njit(cache=True)
def sole_interval_nm(
    normal_force_n: float,
    horizontal_force_n: float,
    toe_ahead_of_ankle_m: float,
    heel_behind_ankle_m: float,
    margin_m: float,
    sole_below_ankle_m: float,
    foot_weight_moment_nm: float,
) -> tuple[float, float]:
    """(lowest, highest) ankle torque (N m) that keeps a planar foot's centre of pressure
    ``margin_m`` inside its sole: the planar robot's bound of the centre of pressure (the 3D
    robot's is :func:`biped.control.spatial_leg.ankle_torque_bounds_into`). Both 0 without
    load; the parameters as :class:`AnkleControl`'s fields."""
    if normal_force_n <= 0.0:
        return 0.0, 0.0
    fn = normal_force_n
    shift = sole_below_ankle_m * horizontal_force_n - foot_weight_moment_nm
    low = shift - fn * (heel_behind_ankle_m - margin_m)
    high = shift + fn * (toe_ahead_of_ankle_m - margin_m)
    # The shift may not turn the window inside out or away from zero.
    return (low if low < 0.0 else 0.0), (high if high > 0.0 else 0.0)


#: The planar bound in plain Python (the Numba tick runs it compiled; one source for both).
_sole_interval = sole_interval_nm.py_func


@dataclass(frozen=True)
class AnkleControl:
    """Stance-ankle speed control and its centre-of-pressure bound.

    Attributes
    ----------
    gain_nms_per_m : float
        B_a (N m per m/s).
    toe_ahead_of_ankle_m, heel_behind_ankle_m : float
        Where the sole ends (m).
    margin_m : float
        The centre of pressure stays this far inside the sole (m).
    sole_below_ankle_m : float
        h, the lever of the ground's horizontal force about the ankle (m).
    foot_weight_moment_nm : float
        W_f x_f, the moment of the foot's weight about the ankle, toe-down positive (N m).
    """

    gain_nms_per_m: float
    toe_ahead_of_ankle_m: float
    heel_behind_ankle_m: float
    margin_m: float = 0.02
    sole_below_ankle_m: float = 0.0
    foot_weight_moment_nm: float = 0.0

    def __post_init__(self) -> None:
        for name in ("gain_nms_per_m", "toe_ahead_of_ankle_m", "heel_behind_ankle_m", "margin_m"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
                raise ValueError(
                    f"AnkleControl.{name} must be non-negative and finite, got {value!r}"
                )
        if self.margin_m >= min(self.toe_ahead_of_ankle_m, self.heel_behind_ankle_m):
            raise ValueError(
                f"AnkleControl.margin_m = {self.margin_m} m leaves no room on the sole "
                f"(toe {self.toe_ahead_of_ankle_m} m, heel {self.heel_behind_ankle_m} m)"
            )

    def limits_nm(
        self, normal_force_n: float, horizontal_force_n: float = 0.0
    ) -> tuple[float, float]:
        """(lowest, highest) ankle torque (N m) that keeps the centre of pressure on the sole.

        ``horizontal_force_n`` is the ground's horizontal force on the foot (N, + forward).
        Without load there is no room: both bounds are 0.
        """
        return _sole_interval(
            normal_force_n,
            horizontal_force_n,
            self.toe_ahead_of_ankle_m,
            self.heel_behind_ankle_m,
            self.margin_m,
            self.sole_below_ankle_m,
            self.foot_weight_moment_nm,
        )

    def clip_nm(
        self, tau_nm: float, normal_force_n: float, horizontal_force_n: float = 0.0
    ) -> float:
        """``tau_nm`` clipped to :meth:`limits_nm`."""
        low, high = self.limits_nm(normal_force_n, horizontal_force_n)
        return law.clip_to(tau_nm, low, high)

    def torque_nm(
        self,
        v_mps: float,
        v_desired_mps: float,
        normal_force_n: float,
        horizontal_force_n: float = 0.0,
    ) -> float:
        """``B_a (v - v_d)``, clipped to the foot
        (:func:`~biped.control.turkey_laws.ankle_speed_torque_nm`)."""
        low, high = self.limits_nm(normal_force_n, horizontal_force_n)
        return law.ankle_speed_torque_nm(self.gain_nms_per_m, v_mps, v_desired_mps, low, high)
