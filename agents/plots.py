"""Plots of a run folder: the learning curve."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from agents.run import RunDir, load_eval_history


def plot_learning_curve(run: RunDir, baseline_return: float | None = None) -> Path:
    """Draw the evaluation history (mean ± std return vs timesteps) to ``learning_curve.png``.

    Args:
        run: The run folder.
        baseline_return: Mean return of the scripted baseline, drawn as a dashed line.

    Returns:
        The PNG path.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    history = load_eval_history(run.evaluations_npz)
    fig = Figure(figsize=(7, 4.2), dpi=110)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    if history["timesteps"]:
        steps = np.asarray(history["timesteps"])
        returns = [np.asarray(r, dtype=float) for r in history["results"]]
        mean = np.array([r.mean() for r in returns])
        std = np.array([r.std() for r in returns])
        ax.plot(steps, mean, marker="o", label="trained policy (deterministic eval)")
        ax.fill_between(steps, mean - std, mean + std, alpha=0.25, label="± 1 std")
    else:
        ax.text(
            0.5, 0.5, "no evaluations recorded\n(eval_freq = 0 or run too short)",
            ha="center", va="center", transform=ax.transAxes,
        )  # fmt: skip
    if baseline_return is not None and math.isfinite(baseline_return):
        ax.axhline(baseline_return, color="tab:red", linestyle="--", label="scripted baseline")
    ax.set_xlabel("timesteps")
    ax.set_ylabel("episode return")
    ax.set_title(f"Learning curve: {run.root.name}")
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="best")
    fig.tight_layout()
    fig.savefig(run.learning_curve)
    return run.learning_curve
