"""Generic reinforcement learning: Q-learning over table, CMAC and Gaussian-RBF approximators.

Knows nothing about robots: a state is a 1-D float array in a box, an action an integer index.

>>> import numpy as np
>>> from biped.learning import QLearner, QLearningConfig, make_approximator
>>> q = make_approximator("cmac", lower=[-1.0, 0.0], upper=[1.0, 0.5], n_actions=5)
>>> agent = QLearner(q, QLearningConfig(alpha=0.2, gamma=0.9))
>>> rng = np.random.default_rng(0)
>>> a = agent.act([0.1, 0.2], rng)
>>> agent.update([0.1, 0.2], a, -1.0, None, terminal=True)
-1.0
"""

from biped.learning.approximator import Approximator
from biped.learning.cmac import CMAC
from biped.learning.factory import APPROXIMATORS, approximator_from_state_dict, make_approximator
from biped.learning.io import load_npz, save_npz
from biped.learning.qlearning import QLearner, QLearningConfig
from biped.learning.rbf import GaussianRBF
from biped.learning.table import TableApproximator

__all__ = [
    "APPROXIMATORS",
    "CMAC",
    "Approximator",
    "GaussianRBF",
    "QLearner",
    "QLearningConfig",
    "TableApproximator",
    "approximator_from_state_dict",
    "load_npz",
    "make_approximator",
    "save_npz",
]
