"""biped: simulated bipeds learn to walk (Turkey Walking + reinforcement learning, TW-RL)."""

__version__ = "0.1.0"
