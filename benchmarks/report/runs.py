"""Section 9: every trial of every sweep, with its status, budget, wall time and provenance."""

from __future__ import annotations

from benchmarks.report.common import fmt, minutes
from benchmarks.report.data import SweepResult


def section(sweeps: list[SweepResult]) -> list[str]:
    """Section 9 of the report."""
    out = [
        "## 9. Runs, wall times and what has not been run",
        "",
        "| sweep | trial | status | env steps | wall time | commit | finished |",
        "|---|---|---|---:|---:|---|---|",
    ]
    totals = {}
    for s in sweeps:
        for t in s.trials:
            prov = (t.result or {}).get("provenance") or {}
            wall = t.row.get("wall_time_s")
            if t.done and wall:
                totals[s.name] = totals.get(s.name, 0.0) + float(wall)
            out.append(
                f"| {s.name} | {t.name} | {t.row.get('status')} | {fmt(t.row.get('timesteps'))} "
                f"| {minutes(wall)} | {prov.get('commit', '')} | {str(prov.get('date', ''))[:16]} |"
            )
    out += [
        "",
        "Wall time of the finished trials, summed per sweep (two trials ran at a time on a "
        "2-core machine): " + (", ".join(f"{k} {minutes(v)}" for k, v in totals.items()) or "none")
        + ".",
        "",
    ]  # fmt: skip
    pending = [f"{s.name}/{t.name}" for s in sweeps for t in s.trials if not t.done]
    out += [
        f"**Not run yet:** {len(pending)} trial(s)"
        + (f": {', '.join(pending)}." if pending else "."),
        "",
        "Reproduce: `make results` runs the sweeps (`snake sweep configs/sweeps/NAME.yaml`, "
        "finished trials are skipped, interrupted ones resume from their newest checkpoint), "
        "collects them into `benchmarks/results/sweeps/` and writes this file "
        "(`python -m benchmarks.report collect|write`).",
        "",
    ]
    return out
