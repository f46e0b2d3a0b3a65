"""The compiled kernels are cached on disk, and the commands can tell whether they are."""

from biped.dynamics import Simulator
from biped.dynamics.simulator import kernels_compiled


def test_kernels_are_cached_after_a_first_simulator(spring_flamingo):
    Simulator(spring_flamingo)  # compiles (or loads) the kernels
    assert kernels_compiled()
