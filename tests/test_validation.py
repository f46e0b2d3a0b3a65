"""The shared field checks: finite, non-negative numbers, some strictly positive, no bools."""

from dataclasses import dataclass

import pytest

from biped.validation import check_non_negative_fields, is_number


@dataclass
class Gains:
    kp_nm_per_rad: float = 1.0
    kd_nms_per_rad: float = 0.0


def test_is_number():
    assert is_number(1) and is_number(0.5)
    assert not is_number(True) and not is_number(float("nan")) and not is_number("1")


@pytest.mark.parametrize(
    "gains, positive, message",
    [
        (Gains(kp_nm_per_rad=-1.0), (), "Gains.kp_nm_per_rad must be a non-negative"),
        (Gains(kd_nms_per_rad=float("inf")), (), "Gains.kd_nms_per_rad"),
        (Gains(kp_nm_per_rad=True), (), "Gains.kp_nm_per_rad"),
        (Gains(kp_nm_per_rad=0.0), ("kp_nm_per_rad",), "must be a positive"),
    ],
)
def test_bad_fields_are_named(gains, positive, message):
    with pytest.raises(ValueError, match=message):
        check_non_negative_fields(gains, positive)


def test_good_fields_pass():
    check_non_negative_fields(Gains(), positive=("kp_nm_per_rad",))
