"""Section 0: the default config (``make train``'s) over 10 training seeds, issue 11 items 1-2.

From the ``default_seeds`` sweep (``configs/sweeps/default_seeds.yaml``) and the committed
scripted gait; before that sweep is collected, from a ``make_train_seeds*.json`` file. Also a
command, so the README can paste the table::

    .venv/bin/python -m benchmarks.report.default_seeds            # the committed sweep
    .venv/bin/python -m benchmarks.report.default_seeds FILE.json  # a seed file
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from agents.report import EPISODE_BAR, MEAN_BAR, bar_check
from benchmarks.report import data as sweeps
from benchmarks.report.common import RESULTS, SWEEP_RESULTS, X, episode_velocities, read_json, rel

#: Issue 11 item 2: a training seed counts when its mean reaches this fraction of the scripted mean.
SEED_BAR = 0.9
#: The seed file the report shows when the sweep has not been collected.
SEEDS_FILE = RESULTS / "make_train_seeds_v4.json"
#: The scripted gait the default config starts at and is compared with.
SCRIPTED_FILE = RESULTS / "scripted" / "forward_serpenoid.json"


def from_sweep(source: Path = SWEEP_RESULTS, scripted: Path = SCRIPTED_FILE) -> dict | None:
    """The seed table's data from the committed ``default_seeds`` sweep (``None`` if absent).

    The same fields as a ``make_train_seeds*.json`` file, taken from each trial's ``eval.json``
    and ``config.yaml`` and the scripted gait's own evaluation; only finished trials count.
    """
    sweep = sweeps.load("default_seeds", source)
    gait = read_json(scripted)
    if sweep is None or gait is None or not sweep.done():
        return None
    done = sorted(sweep.done(), key=lambda t: t.seed)
    ref = float(gait["forward_velocity"])
    runs = []
    for t in done:
        res = t.result
        assert res is not None
        per = episode_velocities(res)
        runs.append(
            {
                "seed": t.seed,
                "timesteps": int(t.state.get("num_timesteps", 0)),
                "forward_velocity": float(res["forward_velocity"]),
                "per_episode": per,
                "power": float(res["power"]),
                **bar_check(per, ref),
            }
        )
    env_ids = sorted({str(t.config.get("env_id")) for t in done})
    made = [(t.result or {}).get("provenance") or {} for t in done]
    commits = sorted({str(p.get("commit", "n/a")) for p in made})
    dates = sorted(str(p.get("date", "n/a"))[:10] for p in made)
    return {
        "env_id": ", ".join(env_ids),
        "config": f"`{sweep.sweep.get('base', 'configs/forward_ppo.yaml')}` "
        f"({done[0].config.get('total_timesteps')} steps), sweep `default_seeds` "
        f"({len(done)} of {len(sweep.trials)} trials finished)",
        "scripted": {
            "file": rel(scripted),
            "forward_velocity": ref,
            "per_episode": episode_velocities(gait),
            "env_id": gait.get("env_id"),
        },
        "bars": {"every_episode": EPISODE_BAR, "mean": MEAN_BAR},
        "provenance": {
            "date": dates[0] if dates[0] == dates[-1] else f"{dates[0]} to {dates[-1]}",
            "commits": ", ".join(commits),
        },
        "runs": runs,
    }


def seed_table(data: Mapping[str, Any]) -> list[str]:
    """Markdown lines: the table, then how many seeds meet each bar.

    The bars are ``make train``'s (:func:`agents.report.bar_check`), which the file records.
    """
    if (data["bars"]["every_episode"], data["bars"]["mean"]) != (EPISODE_BAR, MEAN_BAR):
        raise ValueError(f"the file's bars {data['bars']} are not make train's")
    ref = data["scripted"]["forward_velocity"]
    lines = [
        "| training seed | mean m/s | worst episode m/s | mean / scripted | worst / scripted "
        f"| bars (every ≥ {EPISODE_BAR}{X}, mean ≥ {MEAN_BAR}{X}) | power W |",
        "|---:|---:|---:|---:|---:|---|---:|",
    ]
    checks = [(r, bar_check(r["per_episode"], ref)) for r in data["runs"]]
    for r, v in checks:
        lines.append(
            f"| {r['seed']} | {r['forward_velocity']:.3f} | {min(r['per_episode']):.3f} "
            f"| {v['mean_ratio']:.2f}{X} | {v['min_ratio']:.2f}{X} "
            f"| {'yes' if v['every_episode_ok'] else 'no'} / {'yes' if v['mean_ok'] else 'no'} "
            f"| {r['power']:.1f} |"
        )
    n = len(checks)
    at_09 = sum(v["mean_ratio"] >= SEED_BAR for _, v in checks)
    every = sum(v["every_episode_ok"] for _, v in checks)
    both = sum(v["every_episode_ok"] and v["mean_ok"] for _, v in checks)
    lines += [
        "",
        f"{at_09} of {n} seeds reach a mean ≥ {SEED_BAR}{X} the scripted gait ({ref:.3f} m/s); "
        f"{every} of {n} have every episode ≥ {EPISODE_BAR}{X}; {both} of {n} meet both bars.",
    ]
    return lines


def section(path: Path = SEEDS_FILE, source: Path = SWEEP_RESULTS) -> list[str]:
    """Section 0 of the report: the sweep's seeds, else the seed file's."""
    out = ["## 0. The default config over 10 training seeds (issue 11, items 1\u20132)", ""]
    data = from_sweep(source)
    if data is not None:
        path = source / "default_seeds" / "results.json"
    else:
        data = read_json(path)
    if data is None:
        return [*out, f"`{rel(path)}` is not there.", ""]
    prov = data.get("provenance") or {}
    made = f"{prov.get('date', 'n/a')}, {prov.get('commits') or prov.get('commit', 'n/a')}"
    note = f" {prov['vec_env_note']}." if prov.get("vec_env_note") else ""
    out += [
        f"`{data['env_id']}`, {data['config']}; each policy on 10 deterministic episodes "
        "(reset seeds 10000 + training seed onwards) against the committed scripted gait's "
        f"mean forward velocity ({data['scripted']['forward_velocity']:.3f} m/s, "
        f"`{data['scripted']['file']}`). Made {made}.{note} From `{rel(path)}`:",
        "",
        *seed_table(data),
        "",
    ]
    return out


def main() -> None:
    """Print the table of the file given on the command line."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file", type=Path, nargs="?", help="a seed file (default: the sweep)")
    args = ap.parse_args()
    data = json.loads(args.file.read_text(encoding="utf-8")) if args.file else from_sweep()
    if data is None:
        raise SystemExit("default_seeds: the sweep has not been collected; give a seed file")
    print("\n".join(seed_table(data)))


if __name__ == "__main__":
    main()
