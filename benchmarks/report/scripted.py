"""Section 4: learned policies against each family's tuned scripted gait (the scripted sweep)."""

from __future__ import annotations

from agents.formatting import format_physical
from benchmarks.report.common import LABEL, X, fmt, stats
from benchmarks.report.data import SweepResult, TrialResult


def scripted_by_family(scripted: SweepResult | None) -> dict[str, TrialResult]:
    """The finished scripted-gait trials, one per family."""
    return {t.family: t for t in scripted.done()} if scripted else {}


def section(scripted: SweepResult | None, families: SweepResult | None) -> list[str]:
    """Section 4 of the report."""
    out = ["## 4. RL vs scripted gait", ""]
    gaits = scripted_by_family(scripted)
    if not gaits:
        return [*out, "The scripted sweep has not been collected yet (`make results`).", ""]
    any_gait = next(iter(gaits.values())).baseline or {}
    budget = any_gait.get("budget") or {}
    first, n = any_gait.get("first_seed"), any_gait.get("episodes")
    out += [
        "`snake baseline` (sweep `scripted`, `run: baseline`) tunes one constant action per "
        "family with CMA-ES -- a fixed periodic gait -- on "
        f"{budget.get('episode_steps', 'n/a')}-step episodes (budget "
        f"{budget.get('max_evaluations', 'n/a')} evaluations of "
        f"{budget.get('episodes_per_candidate', 'n/a')} episodes each), then evaluates it on "
        f"{n} episodes from reset seed {first}. Each learned policy (section 3) has its own "
        "evaluation episodes, from reset seed 10000 + its training seed (the same episodes as "
        f"the gait's for the seed whose start matches). Ratios are learned / scripted (speed > "
        f"1{X}: the policy is faster).",
        "",
        "| action space | scripted speed (BL/s) | scripted power (W) | tuned gait | learned "
        "speed, mean over seeds (BL/s) | best seed (BL/s) | mean / scripted | best / scripted |",
        "|---|---:|---:|---|---:|---:|---:|---:|",
    ]
    learned = families.by_family() if families else {}
    for family, gait in gaits.items():
        g = gait.baseline
        phys = format_physical(g.get("tuned_physical_parameters") or {}) or "(unit action)"
        trials = learned.get(family, [])
        speeds = [t.result["body_lengths_per_s"] for t in trials]
        s = stats(speeds)
        ref = g["body_lengths_per_s"]
        if s:
            best = max(trials, key=lambda t: t.result["body_lengths_per_s"])
            cells = (
                f"{fmt(s['mean'])} (n={s['n']}) | {fmt(s['max'])} (s{best.seed}) | "
                f"{fmt(s['mean'] / ref if ref else None, 2)}{X} | "
                f"{fmt(s['max'] / ref if ref else None, 2)}{X}"
            )
        else:
            cells = "not run | | |"
        out.append(f"| {LABEL[family]} | {fmt(ref)} | {fmt(g['power'])} | {phys} | {cells} |")
    out.append("")
    return out
