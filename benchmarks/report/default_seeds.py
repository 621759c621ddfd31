"""Section 0: the default config (``make train``'s) over 10 training seeds, issue 11 items 1-2.

The table of a ``make_train_seeds*.json`` file; also a command, so the README can paste it::

    .venv/bin/python -m benchmarks.report.default_seeds \
        benchmarks/results/make_train_seeds_v3_warmstart.json
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from agents.report import EPISODE_BAR, MEAN_BAR, bar_check
from benchmarks.report.common import RESULTS, X, read_json, rel

#: Issue 11 item 2: a training seed counts when its mean reaches this fraction of the scripted mean.
SEED_BAR = 0.9
#: The seed file the report shows.
SEEDS_FILE = RESULTS / "make_train_seeds_v3_warmstart.json"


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


def section(path: Path = SEEDS_FILE) -> list[str]:
    """Section 0 of the report."""
    out = ["## 0. The default config over 10 training seeds (issue 11, items 1\u20132)", ""]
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
    ap.add_argument("file", type=Path)
    args = ap.parse_args()
    print("\n".join(seed_table(json.loads(args.file.read_text(encoding="utf-8")))))


if __name__ == "__main__":
    main()
