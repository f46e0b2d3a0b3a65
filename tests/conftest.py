"""Shared fixtures: the two robots, built once per session."""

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
