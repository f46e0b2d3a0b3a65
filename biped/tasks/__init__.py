"""The walking task, and the walking task as a learning problem (TW-RL).

- :mod:`biped.tasks.walking`: closed-loop walks of a controller, the standard start.
- :mod:`biped.tasks.observation`: the learner's state at a touchdown and the reward's terms.
- :mod:`biped.tasks.failure`: falls, speeds out of the window, body contact, stalls.
- :mod:`biped.tasks.actions`: the discrete swing end positions and swing times.
- :mod:`biped.tasks.learned`: :class:`~biped.tasks.learned.LearnedPlacement`, a Q-learning
  foot-placement policy.
- :mod:`biped.tasks.starts`: the fixed start and the six start postures.
- :mod:`biped.tasks.scaling`: Turkey Walking's set points scaled to another biped.
- :mod:`biped.tasks.twrl_config` and :mod:`biped.tasks.twrl`: a learning run's config, its
  trials and the learning loop.
- :mod:`biped.tasks.frozen`: a learned agent frozen, its ties broken deterministically.
- :mod:`biped.tasks.evaluate`: a policy on held-out episodes from streams learning never uses.
"""
