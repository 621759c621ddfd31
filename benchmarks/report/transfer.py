"""Section 5: the forward policies on other snake lengths (each trial's ``transfer.json``)."""

from __future__ import annotations

from pathlib import Path

from benchmarks.report import figures
from benchmarks.report.common import FAMILIES, LABEL, MIN_REF_SPEED, fmt
from benchmarks.report.data import SweepResult, TrialResult


def kept(t: TrialResult) -> dict[int, float]:
    """Speed on each other length as a percentage of the trained length's (empty if n/m)."""
    ref = t.result["body_lengths_per_s"]
    if not t.transfer or not ref or ref < MIN_REF_SPEED:
        return {}
    by = t.transfer.get("by_segments") or {}
    return {int(m): 100 * by[m]["body_lengths_per_s"] / ref for m in by}


def section(families: SweepResult | None, fig_dir: Path) -> list[str]:
    """Section 5 of the report."""
    out = ["## 5. Transfer to other snake lengths", ""]
    trials = [t for t in (families.done() if families else []) if t.transfer]
    moved = [t for t in trials if t.transfer.get("by_segments")]
    if not moved:
        return [*out, "No transfer evaluation has been collected yet.", ""]
    segments = sorted({int(m) for t in moved for m in t.transfer["by_segments"]})
    trained = int(moved[0].config["env_kwargs"]["n_segments"])
    out += [
        f"Each policy trained on {trained} segments, run without retraining on M segments "
        "(what `snake evaluate RUN --n-segments M` does: the env resamples the joint "
        f"observation to {trained} segments), on the same episodes as its final evaluation. "
        f"Kept = speed in body lengths/s on M segments / on {trained} (n/m: slower than "
        f"{MIN_REF_SPEED} BL/s on {trained} segments).",
        "",
        f"| policy | M={trained} (BL/s) | "
        + " | ".join(f"M={m}: BL/s (kept)" for m in segments) + " |",
        "|---|---:|" + "---:|" * len(segments),
    ]  # fmt: skip
    series = []
    order = {f: i for i, f in enumerate(FAMILIES)}
    for t in sorted(moved, key=lambda t: (order.get(t.family, 99), t.seed)):
        by, pct = t.transfer["by_segments"], kept(t)
        cells = []
        for m in segments:
            e = by.get(str(m))
            share = f"{pct[m]:.0f}%" if m in pct else "n/m"
            cells.append(f"{fmt(e['body_lengths_per_s'])} ({share})" if e else "not run")
        out.append(f"| {t.name} | {fmt(t.result['body_lengths_per_s'])} | " + " | ".join(cells)
                   + " |")  # fmt: skip
        speeds = {trained: t.result["body_lengths_per_s"]}
        speeds.update({int(m): e["body_lengths_per_s"] for m, e in by.items()})
        series.append((f"{LABEL[t.family]} s{t.seed}", t.family, speeds))
    refused = sorted({t.family for t in trials if t.transfer.get("not_transferable")})
    out.append("")
    if refused:
        why = next(t.transfer["not_transferable"] for t in trials if t.family == refused[0])
        out += [f"Not transferable: {', '.join(LABEL[f] for f in refused)} ({why}).", ""]
    fig = fig_dir / "results_transfer.png"
    if figures.transfer_lines(series, trained, fig):
        out += [f"![transfer](figures/{fig.name})", ""]
    return out
