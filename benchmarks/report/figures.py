"""The report's figures (matplotlib, no display): learning curves, final metrics, transfer."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from benchmarks.report.common import COLOR, LABEL
from benchmarks.report.data import TrialResult


def _figure(size: tuple[float, float]):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, dpi=110)
    FigureCanvasAgg(fig)
    return fig


def learning_curves(
    by_family: Mapping[str, Sequence[TrialResult]], out: Path, title: str, bar: float
) -> bool:
    """Evaluation return and speed (BL/s) against env steps: mean over seeds, min-max band."""
    fig = _figure((11, 4.3))
    panels = [(fig.add_subplot(1, 2, 1), None), (fig.add_subplot(1, 2, 2), "body_lengths_per_s")]
    drawn = False
    for ax, metric in panels:
        for family, trials in by_family.items():
            curves = []
            for t in trials:
                values = t.history.get("results") if metric is None else (
                    (t.history.get("metrics") or {}).get(metric))  # fmt: skip
                if t.history.get("timesteps") and values:
                    curves.append((t.history["timesteps"], [float(np.mean(v)) for v in values]))
            if not curves:
                continue
            n = min(len(c[0]) for c in curves)
            steps = np.asarray(curves[0][0][:n])
            vals = np.asarray([c[1][:n] for c in curves])
            label = f"{LABEL[family]} ({len(curves)} seed{'s' if len(curves) > 1 else ''})"
            ax.plot(steps, vals.mean(axis=0), color=COLOR[family], marker="o", ms=3, label=label)
            if len(curves) > 1:
                ax.fill_between(steps, vals.min(axis=0), vals.max(axis=0), color=COLOR[family],
                                alpha=0.2)  # fmt: skip
            drawn = True
        ax.set_xlabel("env steps")
        ax.grid(True, alpha=0.3)
    if not drawn:
        return False
    panels[0][0].set_ylabel("evaluation return (deterministic)")
    panels[1][0].set_ylabel("evaluation speed (body lengths/s)")
    panels[1][0].axhline(bar, color="gray", ls="--", lw=1)
    panels[0][0].legend(fontsize=8, loc="upper left")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out)
    return True


def final_bars(rows: Sequence[tuple[str, Sequence[float], str]], out: Path) -> bool:
    """Speed per action space: one bar (mean) per row of (label, per-seed values, colour)."""
    rows = [r for r in rows if len(r[1])]
    if not rows:
        return False
    fig = _figure((7.5, 4.0))
    ax = fig.add_subplot(1, 1, 1)
    x = np.arange(len(rows))
    means = [float(np.mean(v)) for _, v, _ in rows]
    ax.bar(x, means, color=[c for *_, c in rows], alpha=0.85)
    for i, (_, values, _) in enumerate(rows):  # every seed as a dot
        ax.plot(np.full(len(values), x[i]), values, "k.", ms=4)
    ax.set_xticks(x)
    ax.set_xticklabels([label for label, *_ in rows], rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("body lengths / s")
    ax.grid(True, axis="y", alpha=0.3)
    ax.set_title("Final evaluation (10 episodes per seed); dots = seeds", fontsize=10)
    fig.tight_layout()
    fig.savefig(out)
    return True


def transfer_lines(series: Sequence[tuple[str, str, dict[int, float]]], trained: int,
                   out: Path) -> bool:  # fmt: skip
    """Speed against snake length per policy: (label, family, {segments: BL/s})."""
    if not series:
        return False
    fig = _figure((6.5, 4.0))
    ax = fig.add_subplot(1, 1, 1)
    for label, family, speeds in series:
        segs = sorted(speeds)
        ax.plot(segs, [speeds[m] for m in segs], marker="o", color=COLOR[family], label=label,
                alpha=0.8)  # fmt: skip
    ax.axvline(trained, color="gray", ls=":", lw=1)
    ax.axhline(0, color="black", lw=0.5)
    ax.set_xlabel(f"segments (policy trained on {trained})")
    ax.set_ylabel("body lengths / s")
    ax.set_title("Transfer to other snake lengths without retraining", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(out)
    return True
