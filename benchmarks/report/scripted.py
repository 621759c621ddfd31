"""Section 4: learned policies against each family's tuned scripted gait (the scripted sweep)."""

from __future__ import annotations

from pathlib import Path

from agents.formatting import format_physical
from agents.scripted import chosen
from benchmarks.report.common import FAMILIES, LABEL, RESULTS, X, fmt, read_json, rel, stats
from benchmarks.report.data import SweepResult, TrialResult


def scripted_by_family(scripted: SweepResult | None) -> dict[str, TrialResult]:
    """The chosen finished scripted-gait trial per family (:func:`agents.scripted.chosen`)."""
    out = {}
    for family, ts in searches_by_family(scripted).items():
        by_name = {t.name: t for t in ts}
        out[family] = by_name[chosen({n: t.baseline or {} for n, t in by_name.items()})]
    return out


def searches_by_family(scripted: SweepResult | None) -> dict[str, list[TrialResult]]:
    """Every finished scripted-gait search per family, in trial order."""
    out: dict[str, list[TrialResult]] = {}
    for t in sorted(scripted.done(), key=lambda t: t.name) if scripted else []:
        out.setdefault(t.family, []).append(t)
    return out


def section(scripted: SweepResult | None, families: SweepResult | None) -> list[str]:
    """Section 4 of the report."""
    out = ["## 4. RL vs scripted gait", ""]
    gaits = scripted_by_family(scripted)
    if not gaits:
        return [*out, "The scripted sweep has not been collected yet (`make results`).", ""]
    any_gait = next(iter(gaits.values())).baseline or {}
    budget = any_gait.get("budget") or {}
    first, n = any_gait.get("first_seed"), any_gait.get("episodes")
    searches = searches_by_family(scripted)

    def search(t: TrialResult) -> str:
        opt = (t.baseline or {}).get("optimizer") or {}
        mark = "*" if gaits[t.family] is t else ""
        return f"{opt.get('sigma0', 'n/a')}: {fmt(t.baseline.get('best_search_return'), 1)}{mark}"

    sigmas = sorted(
        {str((t.baseline or {}).get("optimizer", {}).get("sigma0")) for ts in searches.values()
         for t in ts}
    )  # fmt: skip
    sigma = " and ".join(sigmas)
    starts = [
        f"{LABEL[f]} (start {fmt(ts[0].baseline['optimizer'].get('x0_return'), 1)}; "
        + ", ".join(search(t) for t in ts)
        + ")"
        for f, ts in searches.items()
    ]
    out += [
        "`snake baseline` (sweep `scripted`, `run: baseline`) tunes one constant action per "
        "family with CMA-ES -- a fixed periodic gait -- on "
        f"{budget.get('episode_steps', 'n/a')}-step episodes (budget "
        f"{budget.get('max_evaluations', 'n/a')} evaluations of "
        f"{budget.get('episodes_per_candidate', 'n/a')} episodes each) from the family's "
        f"starting gait, once per first step sigma0 ({sigma}, normalized units), and keeps the "
        "search with the higher return on its own search episodes (the evaluation episodes "
        "choose nothing). Search returns, the start's and each sigma0's best (* the one kept): "
        f"{'; '.join(starts) or 'n/a'}. The kept gait is evaluated on {n} episodes from reset "
        f"seed {first}. Each learned policy (section 3) has its own "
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
    return [*out, *item4_lines()]


def item4_lines(path: Path = RESULTS / "families_vs_scripted.json") -> list[str]:
    """Issue 29 item 4's table: each seed's policy against its gait on the same episodes."""
    data = read_json(path)
    if not data:
        return []
    meta, rows, fams = data["meta"], data["trials"], data["families"]
    out = [
        "### 4b. Every family learns, against its own gait on the same episodes (issue 29, item 4)",
        "",
        f"`python -m benchmarks.learning.families_vs_scripted` (`{rel(path)}`, "
        f"{meta.get('env_id')}, {str(meta.get('date', ''))[:10]}, commit {meta.get('commit')}): "
        "each finished policy of the sweep against its family's kept scripted gait, the gait "
        "re-run on the policy's own evaluation episodes (reset seed 10000 + training seed). "
        "Bars: the serpenoid, Bézier and modes ≥ 0.5 BL/s along the heading, sidewinding and "
        f"rolling ≥ 0.3 BL/s of net travel, and the policy ≥ 1.0{X} the gait on that measure; a "
        f"family meets the item when ≥ {meta.get('seeds_needed')} of its 5 seeds clear both.",
        "",
        "| action space | measure | per seed: policy / gait (BL/s), ratio | seeds meeting both "
        "| item 4 |",
        "|---|---|---|---:|---|",
    ]
    for family in FAMILIES:
        mine = sorted((r for r in rows.values() if r["family"] == family), key=lambda r: r["seed"])
        if not mine:
            out.append(f"| {LABEL[family]} | | not run on this sweep yet | | open |")
            continue
        cells = "; ".join(
            f"s{r['seed']} {fmt(r['policy'])}"
            + (f" / {fmt(r['scripted'])}, {fmt(r['ratio'], 2)}{X}" if "scripted" in r else "")
            for r in mine
        )
        f = fams[family]
        verdict = "**met**" if f["met"] else (
            "**not met**" if f["meet"] + 5 - f["seeds"] < meta.get("seeds_needed", 4) else
            f"open ({5 - f['seeds']} seeds to run)"
        )  # fmt: skip
        out.append(
            f"| {LABEL[family]} | {mine[0]['measure']} | {cells} | {f['meet']} of {f['seeds']} "
            f"| {verdict} |"
        )
    return [*out, ""]
