"""Section 6: the goal task (the goal sweep): success, time and distance per policy."""

from __future__ import annotations

import math

from benchmarks.report.common import fmt, minutes
from benchmarks.report.data import SweepResult
from benchmarks.report.learning import setup_line


def section(goal: SweepResult | None) -> list[str]:
    """Section 6 of the report."""
    out = ["## 6. Goal task", ""]
    if goal is None:
        return [*out, "The goal sweep has not been collected yet (`make results`).", ""]
    done = sorted(goal.done(), key=lambda t: (t.family, t.seed))
    out += [setup_line(goal), ""]
    if not done:
        return [*out, "No goal trial has finished yet.", ""]
    out += [
        "Success rate with its binomial standard error over the episodes; time to goal = "
        "`completion_time` (the mean over successful episodes); distance = distance to the goal "
        "averaged over the steps.",
        "",
        "| trial | env steps | success rate | time to goal (s) | distance to goal (m) "
        "| power (W) | training wall time |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    for t in done:
        r = t.result
        p, n = r.get("success_rate") or 0.0, r["episodes"]
        se = math.sqrt(p * (1 - p) / n)
        m = r.get("metrics") or {}
        out.append(
            f"| {t.name} | {t.state.get('num_timesteps')} | {p:.2f} ± {se:.2f} "
            f"| {fmt(m.get('completion_time'), 2)} | {fmt(m.get('distance_to_goal'))} "
            f"| {fmt(r['power'])} | {minutes(t.state.get('wall_time_s'))} |"
        )
    pending = [t.name for t in goal.trials if not t.done]
    out.append("")
    if pending:
        out += [f"Not finished yet: {', '.join(pending)}.", ""]
    return out
