"""Shared fixtures: the two robots, built once per session; the foot guard lifted."""

import math

import pytest

from biped.robots import make_robot


@pytest.fixture(scope="session")
def spring_flamingo():
    return make_robot("spring-flamingo")


@pytest.fixture(scope="session")
def m2():
    return make_robot("m2")


@pytest.fixture(scope="session", params=["spring-flamingo", "m2"])
def robot(request):
    return make_robot(request.param)


@pytest.fixture
def foot_guard_lifted(monkeypatch):
    """Simulators accept feet that rock past the explicit contact damping's bound.

    For the tests of what a diverging simulation reports: their robot of 1 g feet (which blows
    up in the air within ms) is refused by every ``Simulator`` otherwise
    (:func:`biped.dynamics.contact.check_foot_rocking_damping`)."""
    import biped.dynamics.contact as contact

    monkeypatch.setattr(contact, "MAX_FOOT_ROCKING_DAMPING", math.inf)
