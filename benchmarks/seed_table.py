"""The markdown table of a ``make_train_seeds*.json`` file (one row per training seed).

Issue 11's bars: every evaluation episode >= 0.9x and the mean >= 1.0x the scripted gait's mean
forward velocity. The README and docs/RESULTS.md paste this script's output, so the numbers
there are the file's::

    .venv/bin/python benchmarks/seed_table.py benchmarks/results/make_train_seeds_v3_warmstart.json
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

X = "\u00d7"  # the multiplication sign the tables use ("1.05x")


def seed_table(data: Mapping[str, Any]) -> list[str]:
    """Markdown lines: the table, then how many seeds meet each bar."""
    bars = data["bars"]
    ref = data["scripted"]["forward_velocity"]
    lines = [
        "| training seed | mean m/s | worst episode m/s | mean / scripted | worst / scripted "
        f"| bars (every ≥ {bars['every_episode']}{X}, mean ≥ {bars['mean']}{X}) | power W |",
        "|---:|---:|---:|---:|---:|---|---:|",
    ]
    runs = data["runs"]
    for r in runs:
        worst = min(r["per_episode"])
        every = worst / ref >= bars["every_episode"]
        mean = r["forward_velocity"] / ref >= bars["mean"]
        lines.append(
            f"| {r['seed']} | {r['forward_velocity']:.3f} | {worst:.3f} "
            f"| {r['forward_velocity'] / ref:.2f}{X} | {worst / ref:.2f}{X} "
            f"| {'yes' if every else 'no'} / {'yes' if mean else 'no'} | {r['power']:.1f} |"
        )
    n = len(runs)
    at_09 = sum(r["forward_velocity"] / ref >= 0.9 for r in runs)
    every = sum(min(r["per_episode"]) / ref >= bars["every_episode"] for r in runs)
    both = sum(
        min(r["per_episode"]) / ref >= bars["every_episode"]
        and r["forward_velocity"] / ref >= bars["mean"]
        for r in runs
    )
    lines += [
        "",
        f"{at_09} of {n} seeds reach a mean ≥ 0.9{X} the scripted gait ({ref:.3f} m/s); "
        f"{every} of {n} have every episode ≥ {bars['every_episode']}{X}; {both} of {n} meet both "
        "bars.",
    ]
    return lines


def main() -> None:
    """Print the table of the file given on the command line."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file", type=Path)
    args = ap.parse_args()
    print("\n".join(seed_table(json.loads(args.file.read_text(encoding="utf-8")))))


if __name__ == "__main__":
    main()
