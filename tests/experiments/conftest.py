"""Shared fixtures of the experiment tests."""

import pytest

from biped.experiments.protocols import run_protocol

from .sweep_helpers import SHORT


@pytest.fixture(scope="session")
def ankle_reference(tmp_path_factory):
    """The ankle protocol on SHORT, seeds 0 and 1, two held-out episodes, by run_protocol serially.

    Returns the summary and the root it was written under (``ROOT/ankle/...``).
    """
    root = tmp_path_factory.mktemp("ankle-reference")
    return run_protocol("ankle", root, [0, 1], 1, base=SHORT, episodes=2), root
