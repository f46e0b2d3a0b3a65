"""Draw the README's figures from one default learning run: `python docs/make_readme_figures.py`.

Learns with the defaults of ``biped learn spring-flamingo`` (seed 0), then writes into
docs/figures: the learning curve, a stick-figure strip of the successful walk and an animation
of its first seconds.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from biped.experiments.plots import walk_times  # noqa: E402
from biped.experiments.replay import record_trial  # noqa: E402
from biped.experiments.run import run_learning  # noqa: E402
from biped.tasks.twrl_config import TWRLConfig  # noqa: E402
from biped.viz.animate import animate  # noqa: E402
from biped.viz.walk_plots import plot_stick_strip  # noqa: E402

FIGURES = Path(__file__).parent / "figures"


def main() -> None:
    config = TWRLConfig()
    with tempfile.TemporaryDirectory() as tmp:
        run = Path(tmp) / "run"
        summary = run_learning(config, 0, run)
        times = walk_times(run)
        fig, ax = plt.subplots(figsize=(6, 2.6))
        ax.plot(range(1, len(times) + 1), times, marker=".", lw=1)
        ax.axhline(config.success_walk_s, color="k", ls="--", lw=0.7)
        ax.set(xlabel="trial", ylabel="walking time (s)")
        ax.set_title(
            f"Spring Flamingo learns foot placement ({config.approximator}, seed 0): "
            f"100 s at trial {summary['trials_to_success']}",
            fontsize=10,
        )
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(FIGURES / "readme_learning_curve.png", dpi=90)
        plt.close(fig)

        robot, record, walk = record_trial(run, len(times), every=5)
        keep = (walk.t_s >= 10.0) & (walk.t_s <= 13.0)
        def cut(value):  # the time series are cut to the window, the rest (the ground) kept
            return value[keep] if getattr(value, "shape", ())[:1] == keep.shape else value

        sub = type(walk)(**{k: cut(getattr(walk, k)) for k in walk.__dataclass_fields__})
        fig = plot_stick_strip(sub, robot, n_frames=9, title="the learned walk, 10 s to 13 s")
        fig.set_size_inches(11, 3.0)
        fig.savefig(FIGURES / "readme_walk_strip.png", dpi=80)
        plt.close(fig)
        shown = walk.t_s <= 3.0
        animate(
            robot, walk.t_s[shown], walk.q[shown], FIGURES / "readme_walk.gif", fps=12,
            title="learned walk",
        )  # fmt: skip
    print(f"wrote the README's figures into {FIGURES}")


if __name__ == "__main__":
    main()
