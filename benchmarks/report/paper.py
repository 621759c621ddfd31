"""Section 1: the paper's figures reproduced (Andersson 2008): Fig. 2 and the Fig. 3 timing."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from benchmarks.report.common import FIGURES, RESULTS, fmt, read_json


def _timing_table(disc: Mapping[str, Any]) -> list[str]:
    """Selected rows of ``benchmarks/geometry/discretization.py``'s JSON (all are in the file)."""
    rows = disc.get("rows") or []
    meta = disc.get("meta") or {}
    if not rows or not isinstance(rows[0], Mapping) or "joints" not in rows[0]:
        return ["(format not recognized; see the JSON file)"]
    pick = {4, 20, 30, 52, 76, 100, max(r["joints"] for r in rows)}
    out = [
        f"Curve: {meta.get('curve', 'the paper curve')}, odd links {meta.get('odd_link')}; "
        "medians per curve on this machine "
        f"(Python {meta.get('python')}, numpy {meta.get('numpy')}, {meta.get('machine')}).",
        "",
        "| joints | bisection (ms) | fast (µs) | bisection / fast | fast, batched (µs/curve) "
        "| max abs(t_fast - t_bisection) |",
        "|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        if r["joints"] in pick:
            out.append(
                f"| {r['joints']} | {fmt(r.get('bisection_ms'))} | {fmt(r.get('fast_us'), 1)} "
                f"| {fmt(r.get('ratio'), 3)} | {fmt(r.get('batch_us_per_curve'), 1)} "
                f"| {fmt(r.get('max_abs_dt_fast_vs_bisection'), 2)} |"
            )
    return out


def section() -> list[str]:
    """Section 1 of the report."""
    out = ["## 1. Paper reproduction (Andersson 2008)", ""]
    if (FIGURES / "fig2_bezier_chain.png").is_file():
        out += ["Fig. 2 (a Bézier curve and the fitted chain):", "",
                "![Fig. 2](figures/fig2_bezier_chain.png)", ""]  # fmt: skip
    else:
        out += ["Fig. 2: `docs/figures/fig2_bezier_chain.png` is not there (`make fig2`).", ""]
    disc = read_json(RESULTS / "discretization.json")
    if disc is None:
        return [*out, "Fig. 3 timing: `benchmarks/results/discretization.json` is not there "
                "(`make bench`).", ""]  # fmt: skip
    out += ["Fig. 3 timing (discretization time vs number of joints), from "
            "`benchmarks/results/discretization.json`:", "", *_timing_table(disc), "",
            "Context only: the paper reports under 35 ms for 100 joints (Matlab 7.1 on a 2008 "
            "Mac Pro); different language and machine, so no speed-up is claimed.", ""]  # fmt: skip
    if (FIGURES / "fig3_timing.png").is_file():
        out += ["![Fig. 3](figures/fig3_timing.png)", ""]
    return out
