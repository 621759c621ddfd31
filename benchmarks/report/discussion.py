"""Section 7: statements generated from the numbers of sections 3-6 (no wording per outcome)."""

from __future__ import annotations

from benchmarks.report.common import LABEL, LEARN_BAR, RESULTS, X, fmt, read_json, rel, stats
from benchmarks.report.data import SweepResult
from benchmarks.report.learning import (
    NET_TRAVEL,
    SEEDS_NEEDED,
    one_config,
    planned,
    rerun_of,
    speed,
    start_label,
)
from benchmarks.report.scripted import scripted_by_family
from benchmarks.report.transfer import kept

#: The rolling arcs past the family's bounds (``benchmarks/gaits/rolling_frequency.py``), at the
#: default physics and on a finer timestep (``--physics-hz 480``).
ROLLING_FREQUENCY = RESULTS / "rolling_frequency.json"
ROLLING_FREQUENCY_FINE = RESULTS / "rolling_frequency_480hz.json"


def _net_travel(families: SweepResult, missed: list[str]) -> list[str]:
    """Item 3 measured along each policy's own direction of travel, for the families that miss
    the bar along the heading."""
    data = rerun_of(families)
    if not data or not missed:
        return []
    parts = []
    for f in missed:
        s = (data.get("families") or {}).get(f)
        if s:
            at_bar = f"{s['seeds_at_bar']} of {s['n']} seeds at the bar"
            parts.append(f"{LABEL[f]} {fmt(s['mean'])} BL/s ({at_bar})")
    if not parts:
        return []
    meta = data["meta"]
    return [
        "- **Along their own direction of travel** (the net travel in any direction, start to end "
        f"over the duration; `{rel(NET_TRAVEL)}`, {str(meta.get('date'))[:10]}, "
        f"{meta.get('commit')}): " + ", ".join(parts) + "."
    ]


def _learning(families: SweepResult) -> list[str]:
    names, seeds = planned(families)
    by = families.by_family()
    out = []
    met, failed, open_, missed = [], [], [], []
    for f in names:
        trials = by.get(f, [])
        ok = sum((speed(t) or 0) >= LEARN_BAR for t in trials)
        text = (
            f"{LABEL[f]} ({ok} of {len(trials)} finished seeds at the bar)"
            if trials
            else f"{LABEL[f]} (no seed finished)"
        )
        if ok >= SEEDS_NEEDED:
            met.append(text)
        elif ok + len(seeds) - len(trials) < SEEDS_NEEDED:
            failed.append(text)
            missed += [f] if f != "joint" else []
        else:
            open_.append(text)
    out.append(
        f"- **Every family learns (≥ {LEARN_BAR} BL/s on ≥ {SEEDS_NEEDED} of {len(seeds)} "
        "seeds)?** "
        + (f"Met: {', '.join(met)}. " if met else "")
        + (f"**Not met: {', '.join(failed)}.** " if failed else "")
        + (f"Still open (seeds to run): {', '.join(open_)}." if open_ else "")
    )
    out += _net_travel(families, missed)
    coarse, fine = read_json(ROLLING_FREQUENCY), read_json(ROLLING_FREQUENCY_FINE)
    if "rolling" in names and coarse and fine:
        along = max(coarse["rows"], key=lambda r: r["body_lengths_per_s"])
        travel = max(coarse["rows"], key=lambda r: r["travel_body_lengths_per_s"])
        roll = max(fine["rows"], key=lambda r: r["travel_body_lengths_per_s"])
        fine_along = max(r["body_lengths_per_s"] for r in fine["rows"])
        hz = (fine.get("env_kwargs") or {}).get("physics_hz")
        out.append(
            "- **Rolling's ceiling.** Constant rolling arcs with the bounds widened "
            f"(`{rel(ROLLING_FREQUENCY)}`): on the default physics at most "
            f"{fmt(along['body_lengths_per_s'])} BL/s along the heading (bend {along['bend']:g} "
            f"rad at {abs(along['frequency']):g} Hz) and {fmt(travel['travel_body_lengths_per_s'])}"
            f" in any direction; at {hz:g} Hz (`{rel(ROLLING_FREQUENCY_FINE)}`), where rolling "
            f"does not slip, {fmt(roll['travel_body_lengths_per_s'])} BL/s at "
            f"{abs(roll['frequency']):g} Hz but {roll['travel_angle_deg']:.0f}° off the heading, "
            f"and at most {fmt(fine_along)} along it. Along the body axis the bar is out of "
            "rolling's reach; along its roll it needs a wider frequency bound and a finer "
            "timestep (README, *Rolling's ceiling*)."
        )
    speeds = {f: stats([speed(t) for t in by[f]]) for f in names if f in by}
    if "joint" in speeds and len(speeds) > 1:
        j = speeds["joint"]
        better, worse, unclear = [], [], []
        for f, s in speeds.items():
            if f == "joint" or s is None:
                continue
            text = f"{LABEL[f]} ({fmt(s['mean'])} vs {fmt(j['mean'])} BL/s)"
            if abs(s["mean"] - j["mean"]) <= max(s["std"], j["std"]) and min(s["n"], j["n"]) > 1:
                unclear.append(text)
            elif s["mean"] > j["mean"]:
                better.append(text)
            else:
                worse.append(text)
        same = "config" if one_config(families) else "tuning effort"
        out.append(
            f"- **Shape actions against joint actions (same {same}, budget and seeds).** "
            + (f"Faster than joint space: {', '.join(better)}. " if better else "")
            + (f"**Slower than joint space: {', '.join(worse)}.** " if worse else "")
            + (f"Within the seed spread of joint space: {', '.join(unclear)}." if unclear else "")
        )
    ranked = sorted((f for f in speeds if speeds[f]), key=lambda f: -speeds[f]["mean"])
    if len(ranked) > 1:
        out.append(
            "- Ranking by mean speed: "
            + " > ".join(f"{LABEL[f]} ({fmt(speeds[f]['mean'])})" for f in ranked)
            + "."
        )
    if any(s and s["n"] < 3 for s in speeds.values()):
        out.append(
            "- **Seeds.** Fewer than 3 finished seeds for "
            + ", ".join(f"{LABEL[f]} ({s['n']})" for f, s in speeds.items() if s and s["n"] < 3)
            + ": PPO runs of this length differ a lot between seeds, so these numbers are one "
            "or two training outcomes, suggestive only."
        )
    return out


def _scripted(scripted: SweepResult | None, families: SweepResult | None) -> list[str]:
    gaits, by = scripted_by_family(scripted), families.by_family() if families else {}
    parts = []
    for f, g in gaits.items():
        s = stats([speed(t) for t in by.get(f, [])])
        ref = g.baseline["body_lengths_per_s"]
        if s and ref:
            parts.append(f"{LABEL[f]} {s['mean'] / ref:.2f}{X}")
    if not parts:
        return []
    start = start_label(families) if families else "from SB3's start"
    return [
        f"- **Learned ({start}) / tuned scripted gait, mean speed:** "
        + ", ".join(parts)
        + f". Below 1{X}, a constant gait of the same family that a short CMA-ES search found "
        "beats what PPO learned in the budget."
    ]


def _transfer(families: SweepResult | None) -> list[str]:
    out = []
    per_family: dict[str, list[float]] = {}
    for t in families.done() if families else []:
        pct = kept(t)
        if pct:
            per_family.setdefault(t.family, []).append(min(pct.values()))
    if per_family:
        out.append(
            "- **Transfer:** the worst kept speed over the other lengths, per policy: "
            + "; ".join(
                f"{LABEL[f]} {', '.join(f'{v:.0f}%' for v in vals)}"
                for f, vals in per_family.items()
            )
            + "."
        )
    return out


def _tuning_budget(families: SweepResult) -> str:
    """The ``snake tune`` studies behind the trials' tuned configs, from their records."""
    studies, failed = [], []
    for f in planned(families)[0]:
        record = read_json(RESULTS / "tuned" / f"{f}.json")
        if record:
            states = [t.get("state") for t in record.get("trials") or []]
            studies.append((sum(s in ("COMPLETE", "PRUNED") for s in states),
                            record.get("timesteps_per_trial")))  # fmt: skip
            if "FAIL" in states:
                failed.append(f"{LABEL[f]} {states.count('FAIL')}")
    if not studies:
        return "`snake tune` studies whose records are not in `benchmarks/results/tuned/`"
    text = " or ".join(
        f"{n} finished trials of {steps} env steps" for n, steps in sorted(set(studies))
    )
    if failed:
        text += "; trials that failed and were not counted: " + ", ".join(failed)
    return f"one `snake tune` study per action space ({text}; `benchmarks/results/tuned/`)"


def _fairness(families: SweepResult) -> str:
    """What the trials share and what each action space was given (config, tuning, start)."""
    cfg = families.done()[0].config
    std = (cfg.get("algo_kwargs", {}).get("policy_kwargs") or {}).get("log_std_init")
    start = start_label(families)
    if one_config(families):
        base = families.sweep.get("base")
        return (
            f"- **Fairness.** One hyperparameter set for every action space (`{base}`'s "
            f"{cfg.get('algo')} section, `log_std_init` {std}) {start}; not tuned for any "
            "family and not re-tuned after seeing results (issue 12's `snake tune` is the tool "
            "for that). Conclusions are about this budget, not asymptotic performance."
        )
    return (
        "- **Fairness.** Each action space with its own PPO settings, found by "
        f"{_tuning_budget(families)}: the same search for every action space, run before these "
        f"trials and not re-run after seeing them; the policies start {start} (joint space has "
        "none: SB3's initialisation). Conclusions are about this training budget and this "
        "tuning effort, not asymptotic performance."
    )


def section(
    scripted: SweepResult | None, families: SweepResult | None, goal: SweepResult | None
) -> list[str]:
    """Section 7 of the report."""
    out = ["## 7. Discussion", ""]
    if families is not None and families.done():
        out += _learning(families)
    out += _scripted(scripted, families)
    out += _transfer(families)
    goals = goal.done() if goal else []
    if goals:
        out.append(
            "- **Goal task:** "
            + "; ".join(f"{t.name} success {fmt(t.result.get('success_rate'), 2)}" for t in goals)
            + "."
        )
    if families is not None and families.done():
        out.append(_fairness(families))
    out += [
        "- **Physics.** Anisotropic Coulomb ground friction, 0.3 across the body and 0.03 "
        "along it at any heading (SnakeForward-v4's default, `friction_ratio` 10: like passive "
        "wheels, which makes undulation efficient); absolute speeds depend on it and are not "
        "those of a real snake on real ground.",
        "",
    ]
    return out
