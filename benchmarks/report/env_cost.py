"""Section 2: what an env step costs -- training throughput of the sweep and the benchmarks."""

from __future__ import annotations

from benchmarks.report.common import LABEL, RESULTS, fmt, read_json, stats
from benchmarks.report.data import SweepResult


def _throughput(families: SweepResult | None) -> list[str]:
    if families is None:
        return []
    rates = {}
    for family, trials in families.by_family().items():
        s = stats([
            t.state["num_timesteps"] / t.state["wall_time_s"]
            for t in trials
            if t.state.get("wall_time_s") and t.state.get("num_timesteps")
        ])  # fmt: skip
        if s:
            rates[family] = s
    if not rates:
        return []
    return [
        "Training throughput of section 3's runs (8 segments, PPO updates and the periodic "
        "evaluation included; one trial per core, two at a time on this 2-core machine; env "
        "steps per second of wall time, mean over seeds): "
        + ", ".join(f"{LABEL[f]} {s['mean']:.0f}" for f, s in rates.items())
        + ".",
        "",
    ]


def _benchmark(name: str, what: str) -> tuple[dict | None, str]:
    data = read_json(RESULTS / name)
    if data is None:
        return None, f"`benchmarks/results/{name}` is not there ({what})."
    meta = data.get("meta") or {}
    made = f"`{meta.get('env_id', 'env id not recorded')}`, {str(meta.get('date', ''))[:10]}"
    return data, made


def section(families: SweepResult | None) -> list[str]:
    """Section 2 of the report."""
    out = ["## 2. Env cost", "", *_throughput(families)]
    data, made = _benchmark("env_throughput.json", "python -m benchmarks.physics.env_throughput")
    if data is not None:
        ref = data["meta"].get("reference") or {}
        out += [
            f"Env steps per second, one process, default physics against "
            f"{ref.get('physics_hz')} Hz / {ref.get('solver')} (the settings before issue 6), "
            f"medians of {data['meta'].get('blocks')} alternating blocks "
            f"(`benchmarks/results/env_throughput.json`, {made}):",
            "",
            "| action space | default steps/s | reference steps/s | ratio |",
            "|---|---:|---:|---:|",
        ]
        for r in data.get("env") or []:
            out.append(
                f"| {LABEL.get(r['shape'], r['shape'])} | {r['default_steps_per_s']:.0f} | "
                f"{r['reference_steps_per_s']:.0f} | {fmt(r['ratio'], 2)} |"
            )
        out.append("")
    else:
        out += [made, ""]
    data, made = _benchmark("env_overhead.json", "python -m benchmarks.physics.env_overhead")
    if data is not None:
        out += [
            "Where an env step's time goes (`benchmarks/results/env_overhead.json`, "
            f"{made}; medians per step; physics = the stepSimulation calls inside the steps, "
            "floor = the physics plus the per-substep motor command and power sample):",
            "",
            "| segments | shape | env step (ms) | physics (ms) | floor (ms) | env step / physics "
            "| env steps/s |",
            "|---:|---|---:|---:|---:|---:|---:|",
        ]
        for r in data.get("rows") or []:
            out.append(
                f"| {r.get('n_segments')} | {r.get('shape')} | {fmt(r.get('env_step_ms'))} | "
                f"{fmt(r.get('physics_ms'))} | {fmt(r.get('floor_ms'))} | {fmt(r.get('ratio'))} "
                f"| {float(r.get('env_steps_per_s') or 'nan'):.0f} |"
            )
        out.append("")
    else:
        out += [made, ""]
    return out
