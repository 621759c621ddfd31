"""Section 3: every action space learning SnakeForward (the families sweeps).

The main table is the learning sweep the report is built on, the first collected of
:data:`~benchmarks.report.data.LEARNING_SWEEPS` (``families_tuned``: each family with its tuned
config from its scripted gait; ``families_warm``: the default config from the scripted gait;
``families``: SB3's start); the other collected ones follow as tables with the same columns.
"""

from __future__ import annotations

import json
from pathlib import Path

from benchmarks.report import figures
from benchmarks.report.common import (
    FAMILIES,
    LABEL,
    LEARN_BAR,
    RESULTS,
    fmt,
    fmt_stats,
    minutes,
    read_json,
    rel,
    stats,
)
from benchmarks.report.data import SweepResult, TrialResult

#: Issue 11 item 3: a family learns when this many of its 5 seeds reach LEARN_BAR.
SEEDS_NEEDED = 4


def planned(sweep: SweepResult) -> tuple[list[str], list[int]]:
    """The action spaces and seeds the sweep file lists (a case axis may set the shape)."""
    grid = sweep.sweep.get("grid") or {}
    families = list(grid.get("env_kwargs.shape") or [])
    for values in grid.values():
        families += [v["env_kwargs.shape"] for v in values if isinstance(v, dict) and
                     "env_kwargs.shape" in v]  # fmt: skip
    families = families or sorted({t.family for t in sweep.trials})
    return [f for f in FAMILIES if f in families], list(grid.get("seed") or [])


def start_label(sweep: SweepResult) -> str:
    """Where the sweep's policies start: SB3's initialisation or the family's scripted gait."""
    warm = any(c.get("init_action") is not None for c in cases(sweep.sweep))
    warm = warm or (sweep.sweep.get("overrides") or {}).get("init_action") is not None
    if warm or any((t.config or {}).get("init_action") is not None for t in sweep.done()):
        return "from each family's scripted gait where it has one"
    return "from SB3's start"


def cases(spec: dict) -> list[dict]:
    """Every case of the sweep file ``spec``'s case axes (grid values that are mappings)."""
    grid = spec.get("grid") or {}
    return [v for values in grid.values() for v in values if isinstance(v, dict)]


def one_config(sweep: SweepResult) -> bool:
    """Whether every trial of the sweep trains with the sweep's one base config."""
    return _own_bases(sweep.sweep) is None


def config_label(sweep: SweepResult) -> str:
    """Which PPO settings the sweep's trials use: one config, or each action space's own."""
    bases = _own_bases(sweep.sweep)
    if bases is None:
        return "one config for every action space"
    if all(b is not None for b in bases):
        return "each with its own tuned config"
    return "some with their own base config"


def _own_bases(spec: dict) -> list[str | None] | None:
    """The ``base`` of every case (``None``: the sweep's), all of a plain ``base`` axis, or
    ``None`` when no trial names its own base."""
    grid = spec.get("grid") or {}
    if isinstance(grid.get("base"), list):
        return [str(b) for b in grid["base"]]
    own = [c.get("base") for c in cases(spec)]
    return own if any(b is not None for b in own) else None


def speed(t: TrialResult) -> float | None:
    """A finished trial's final speed in body lengths per second."""
    return (t.result or {}).get("body_lengths_per_s")


def first_reached(t: TrialResult, bar: float = LEARN_BAR) -> int | None:
    """Env steps of the first periodic evaluation whose mean speed reached ``bar`` BL/s."""
    speeds = (t.history.get("metrics") or {}).get("body_lengths_per_s") or []
    for step, values in zip(t.history.get("timesteps") or [], speeds, strict=False):
        if values and sum(values) / len(values) >= bar:
            return int(step)
    return None


def _budget_cell(t: TrialResult) -> str:
    if not (t.history.get("metrics") or {}).get("body_lengths_per_s"):
        return "not recorded"
    step = first_reached(t)
    return "never" if step is None else str(step)


def _gif_table(fig_dir: Path) -> list[str]:
    """The learned gaits as GIFs (``python -m benchmarks.report gifs``), when they are there."""
    index = read_json(fig_dir / "learned_gifs.json")
    if not index:
        return []
    out = [
        "The fastest seed of each action space on reset seed 10000 (top view, real time; "
        "`python -m benchmarks.report gifs`, i.e. `snake evaluate --video`):",
        "",
        "| " + " | ".join(LABEL.get(f, f) for f in index) + " |",
        "|" + "---|" * len(index),
        "| " + " | ".join(f"![{f}](figures/{g['gif']})" for f, g in index.items()) + " |",
        "| " + " | ".join(
            f"{g['trial']}: {fmt(g['body_lengths_per_s'])} BL/s, {fmt(g['power'])} W"
            for g in index.values()
        ) + " |",
    ]  # fmt: skip
    return out


#: The learning sweep's policies re-run for their net travel
#: (``benchmarks/learning/learned_net_travel.py``).
NET_TRAVEL = RESULTS / "learned_net_travel.json"


def rerun_of(sweep: SweepResult) -> dict | None:
    """``learned_net_travel.json`` when it re-ran ``sweep``'s policies, else ``None``."""
    data = read_json(NET_TRAVEL)
    return data if data and data["meta"].get("sweep") == sweep.name else None


def _reproduced(families: SweepResult, rerun: dict | None) -> list[str]:
    """What the per-seed table is, and how far a later re-run of its policies reproduced it."""
    text = (
        "Per seed (every policy is committed: `snake evaluate FOLDER --episodes 10` runs its "
        "evaluation again; s.e. = standard error of the mean forward velocity over the episodes)."
    )
    if rerun is None:
        return [text]
    same, diffs = 0, []
    for t in families.done():
        again = (rerun.get("trials") or {}).get(t.name)
        if again is None:
            continue
        if again["body_lengths_per_s"] == t.result["body_lengths_per_s"]:
            same += 1
        else:
            diffs.append((abs(again["body_lengths_per_s"] - t.result["body_lengths_per_s"]), t))
    meta = rerun["meta"]
    text += (
        f" Re-run by `benchmarks/learning/learned_net_travel.py` ({str(meta.get('date'))[:10]}, "
        f"{meta.get('commit')}, `{rel(NET_TRAVEL)}`), which also "
        "measures each policy's net travel in any direction (start to end over the duration; "
        "angle from the heading, counter-clockwise positive): "
        f"{same} of {same + len(diffs)} policies give their row to the last digit."
    )
    if diffs:
        worst = max(diffs, key=lambda d: d[0])

        def when(trials: list[TrialResult]) -> str:
            dates = sorted(str((t.result.get("provenance") or {}).get("date", "?")) for t in trials)
            return f"{dates[0][:16]} to {dates[-1][:16]} UTC"

        differing = {d[1].name for d in diffs}
        same_trials = [
            t for t in families.done() if t.name not in differing and t.name in rerun["trials"]
        ]
        text += (
            f" The other {len(diffs)} differ by up to {fmt(worst[0])} BL/s ({worst[1].name}); "
            f"they were evaluated from {when([d[1] for d in diffs])}"
            + (f", the identical ones from {when(same_trials)}" if same_trials else "")
            + ". Repeated runs on one machine agree to the last digit; the likely cause is "
            "another CPU's floating point (the compiled kernels are built for the host CPU), "
            "which the contact dynamics amplify."
        )
    return [text]


def setup_line(sweep: SweepResult) -> str:
    """What the sweep ran: base config, overrides, evaluation episodes."""
    s = sweep.sweep
    over = ", ".join(f"`{k}: {json.dumps(v)}`" for k, v in (s.get("overrides") or {}).items())
    own = _own_bases(s)
    names = sorted({str(s.get("base")) if b is None else b for b in own or []})
    bases = f"bases {', '.join(f'`{b}`' for b in names)}" if own else f"base `{s.get('base')}`"
    return (
        f"Sweep `{sweep.name}` (`configs/sweeps/{sweep.name}.yaml`): {bases}, "
        f"grid {', '.join(f'`{k}`' for k in s.get('grid') or {})}, overrides {over or 'none'}; "
        f"each finished policy evaluated on {s.get('episodes')} deterministic episodes from "
        + (
            f"reset seed {s['eval_seed']} (every seed on the same episodes)."
            if s.get("eval_seed") is not None
            else "reset seed 10000 + training seed."
        )
    )


def section(
    families: SweepResult | None,
    fig_dir: Path,
    heading: str | None = None,
    fig_name: str = "results_learning_curves.png",
) -> list[str]:
    """Section 3 of the report (``heading`` for a second learning sweep's table)."""
    if families is None:
        out = ["## 3. Learning: every action space (issue 11, item 3)", ""]
        return [*out, "The families sweep has not been collected yet (`make results`).", ""]
    start = start_label(families)
    settings = config_label(families)
    out = [
        heading or f"## 3. Learning: every action space {start}, {settings} (issue 11, item 3)",
        "",
    ]
    names, seeds = planned(families)
    by_family = families.by_family()
    out += [setup_line(families), ""]
    fig = fig_dir / fig_name
    title = (
        f"PPO on SnakeForward, {settings}, {start}: mean over seeds, "
        f"band min-max (dashed: {LEARN_BAR} BL/s)"
    )
    if figures.learning_curves(by_family, fig, title, LEARN_BAR):
        out += [f"![learning curves](figures/{fig.name})", ""]
    out += [
        f"Item 3's bar: a family learns when ≥ {SEEDS_NEEDED} of its {len(seeds)} seeds reach "
        f"≥ {LEARN_BAR} body lengths/s at the sweep's budget. Mean ± population std over the "
        "finished seeds; each seed's value is the mean of its final evaluation episodes. The "
        "budget a seed needed is the first periodic evaluation during training (the config's "
        "`eval_episodes`, deterministic) whose mean speed reached the bar.",
        "",
        "| action space | seeds finished | env steps | return | speed (BL/s) | speed (m/s) "
        f"| power (W) | cost of transport | seeds ≥ {LEARN_BAR} BL/s | first ≥ {LEARN_BAR} BL/s at "
        "(env steps, per seed) | item 3 |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---|---|",
    ]
    for family in names:
        trials = by_family.get(family, [])
        if not trials:
            out.append(f"| {LABEL[family]} | none of {len(seeds)} | | | | | | | | | not run |")
            continue
        res = [t.result for t in trials]
        ok = sum((speed(t) or 0) >= LEARN_BAR for t in trials)
        if ok >= SEEDS_NEEDED:
            verdict = "**met**"
        elif ok + len(seeds) - len(trials) < SEEDS_NEEDED:
            verdict = "**not met**"
        else:
            verdict = f"open ({len(seeds) - len(trials)} seeds to run)"
        steps = sorted({int(t.state.get("num_timesteps") or 0) for t in trials})
        out.append(
            f"| {LABEL[family]} | {len(trials)} of {len(seeds)} "
            f"(seed{'s' if len(trials) > 1 else ''} {', '.join(str(t.seed) for t in trials)}) "
            f"| {', '.join(map(str, steps))} | {fmt_stats(stats([r['mean_return'] for r in res]))} "
            f"| {fmt_stats(stats([r['body_lengths_per_s'] for r in res]))} "
            f"| {fmt_stats(stats([r['forward_velocity'] for r in res]))} "
            f"| {fmt_stats(stats([r['power'] for r in res]))} "
            f"| {fmt_stats(stats([r['cost_of_transport'] for r in res]))} "
            f"| {ok} of {len(trials)} | {', '.join(_budget_cell(t) for t in trials)} | {verdict} |"
        )
    if not by_family:
        return [*out, "", "No trial has finished yet.", ""]
    out += ["", *_gif_table(fig_dir)]
    rerun = rerun_of(families)
    runs = (rerun or {}).get("trials") or {}
    out += ["", *_reproduced(families, rerun), ""]
    out += [
        "| trial | return | speed (BL/s) | speed (m/s) | s.e. (m/s) | worst episode (m/s) "
        "| power (W) | slip ratio | training wall time | policy folder |"
        + (" re-run: speed (BL/s) | re-run: net travel (BL/s, angle) |" if rerun else ""),
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|" + ("---:|---:|" if rerun else ""),
    ]
    for family in names:
        for t in by_family.get(family, []):
            r = t.result
            per_ep = [e["metrics"].get("forward_velocity") for e in r.get("per_episode") or []]
            se = stats(per_ep)
            se_val = se["std"] / max(se["n"] - 1, 1) ** 0.5 if se else None
            again = runs.get(t.name)
            extra = ""
            if rerun:
                extra = (
                    f" {fmt(again['body_lengths_per_s'])} | {fmt(again['net_body_lengths_per_s'])}"
                    f" ({sum(again['travel_angle_deg']) / len(again['travel_angle_deg']):+.0f}°) |"
                    if again
                    else " not run | not run |"
                )
            out.append(
                f"| {t.name} | {fmt(r['mean_return'])} | {fmt(r['body_lengths_per_s'])} "
                f"| {fmt(r['forward_velocity'])} | {fmt(se_val)} | {fmt(se and se['min'])} "
                f"| {fmt(r['power'])} | {fmt(r.get('slip_ratio'))} "
                f"| {minutes(t.state.get('wall_time_s'))} | `{rel(t.folder)}` |" + extra
            )
    out.append("")
    pending = [t.name for t in families.trials if not t.done]
    if pending:
        out += [
            f"Not finished yet ({len(pending)} of {len(families.trials)} trials; the sweep "
            f"resumes where it stopped): {', '.join(pending)}.",
            "",
        ]
    return out
