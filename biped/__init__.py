"""biped: simulated bipeds learn to walk (Turkey Walking + reinforcement learning, TW-RL)."""

from biped import numba_cache

__version__ = "0.1.0"

# Before any kernel is compiled: Numba's cache keyed by the kernels' sources (biped.numba_cache).
numba_cache.configure()
