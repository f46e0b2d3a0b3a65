"""Local control at the stance ankle, bounded by the foot.

``tau = B_a (v - v_d)``: a hip moving too fast is pushed back by pressing the toe down (a positive
ankle torque turns the foot toe-down and the shin, by reaction, backwards). The foot cannot take
any torque: with normal force ``F_n`` the centre of pressure sits ``tau / F_n`` ahead of the ankle,
and it must stay between the heel and the toe. So ``tau`` is clipped to
``[-F_n (heel - margin), F_n (toe - margin)]``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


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
    """

    gain_nms_per_m: float
    toe_ahead_of_ankle_m: float
    heel_behind_ankle_m: float
    margin_m: float = 0.02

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

    def limits_nm(self, normal_force_n: float) -> tuple[float, float]:
        """(lowest, highest) ankle torque (N m) that keeps the centre of pressure on the sole."""
        fn = normal_force_n if normal_force_n > 0.0 else 0.0
        return (
            -fn * (self.heel_behind_ankle_m - self.margin_m),
            fn * (self.toe_ahead_of_ankle_m - self.margin_m),
        )

    def clip_nm(self, tau_nm: float, normal_force_n: float) -> float:
        """``tau_nm`` clipped to :meth:`limits_nm`."""
        low, high = self.limits_nm(normal_force_n)
        if tau_nm < low:
            return low
        if tau_nm > high:
            return high
        return tau_nm

    def torque_nm(self, v_mps: float, v_desired_mps: float, normal_force_n: float) -> float:
        """``B_a (v - v_d)``, clipped to the foot."""
        return self.clip_nm(self.gain_nms_per_m * (v_mps - v_desired_mps), normal_force_n)
