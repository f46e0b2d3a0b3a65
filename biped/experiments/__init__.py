"""The seed's protocols over many seeds, and their results on disk.

- :mod:`biped.experiments.run`: one resumable learning run in a run directory.
- :mod:`biped.experiments.checkpoint`: the agent, generator and records after every trial.
- :mod:`biped.experiments.seeds`: many seeds in parallel processes, the same for any count.
- :mod:`biped.experiments.protocols`: the seed's protocols (``biped sweep --protocol NAME``).
- :mod:`biped.experiments.sweep_spec`: sweep files, a base config, its variants and the seeds.
- :mod:`biped.experiments.sweep`: ``biped sweep``, a sweep's resumable tasks and summaries.
- :mod:`biped.experiments.executors`: tasks in this process, a process pool or on Dask.
- :mod:`biped.experiments.baselines`: frozen agents and baselines on held-out episodes, per
  protocol variant.
- :mod:`biped.experiments.evaluate_command`: ``biped evaluate``.
- :mod:`biped.experiments.report`: ``docs/results.md`` from the runs (``biped report
  RUNS_DIR``).
- :mod:`biped.experiments.learn_command`: ``biped learn`` and the learned controller that
  ``biped walk --controller learned`` replays.
- :mod:`biped.experiments.timing`: the cost of a Q update.
"""
