"""Issue 29 item 4: does every family's policy learn, and beat its own scripted gait?

The bars (issue 29, item 4, restating issue 11's item 3): the serpenoid, Bezier and curvature
modes reach >= 0.5 body lengths/s along the heading; sidewinding and rolling >= 0.3 BL/s of
net travel in any direction (a gait whose travel is not along its body, see
``learned_net_travel``); and each family's policy is >= 1.0x its own tuned scripted gait on
the same measure **and the same episodes** -- each on >= 4 of 5 training seeds.

A policy of training seed ``s`` is evaluated (the sweep's final evaluation, its ``eval.json``)
on the episodes from reset seed 10000 + ``s``. The family's committed scripted gait
(:func:`agents.scripted.scripted_trial`) is re-run here on those same episodes for every seed
(``snake baseline --from``'s code, :func:`agents.baseline.evaluate_tuned`), so each ratio
compares a policy and the gait on identical starts. Joint space has no scripted gait; its rows
give the measure alone.

    .venv/bin/python -m benchmarks.learning.families_vs_scripted
        # -> results/families_vs_scripted.json (``--families modes`` for a shorter run)
"""

from __future__ import annotations

import argparse
import functools
import json
from pathlib import Path

import yaml

from agents.baseline import evaluate_tuned
from agents.formatting import write_json
from agents.scripted import scripted_trial
from benchmarks.common import RESULTS, run_meta
from benchmarks.report.common import SWEEP_RESULTS
from benchmarks.report.data import load

#: The measure each family is judged on and its bar (BL/s): along the heading, or net travel.
BARS = {
    "serpenoid": ("heading", 0.5),
    "bezier": ("heading", 0.5),
    "modes": ("heading", 0.5),
    "joint": ("heading", 0.5),
    "sidewinding": ("net", 0.3),
    "rolling": ("net", 0.3),
}
#: A family meets the item when this many of its seeds clear both bars.
SEEDS_NEEDED = 4


def measure(evaluation: dict, kind: str) -> float:
    """The evaluation's mean speed along the heading or of net travel (BL/s)."""
    if kind == "heading":
        return float(evaluation["body_lengths_per_s"])
    return float(evaluation["metrics"]["net_body_lengths_per_s"])


@functools.cache
def _scripted(family: str) -> tuple[str, dict, dict]:
    """The family's chosen scripted search: its folder's name, config and record (read once)."""
    folder = scripted_trial(family)
    cfg = yaml.safe_load((folder / "config.yaml").read_text(encoding="utf-8"))
    tuned = json.loads((folder / "baseline.json").read_text(encoding="utf-8"))
    return folder.name, cfg, tuned


def scripted_on(family: str, seed: int, episodes: int) -> dict:
    """The family's committed scripted gait on training seed ``seed``'s evaluation episodes."""
    name, cfg, tuned = _scripted(family)
    return evaluate_tuned({**cfg, "seed": seed}, tuned, episodes=episodes) | {"gait": name}


def main() -> None:
    """Evaluate the scripted gaits on every finished trial's episodes; write and print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sweep", default="families_tuned", help="a committed sweep's name")
    ap.add_argument("--families", nargs="*", help="only these action spaces (default: all)")
    ap.add_argument("--out", type=Path, default=RESULTS / "families_vs_scripted.json")
    ap.add_argument("--source", type=Path, default=SWEEP_RESULTS, help="the collected sweeps")
    args = ap.parse_args()
    sweep = load(args.sweep, args.source)
    if sweep is None:
        raise SystemExit(f"families_vs_scripted: the sweep {args.sweep!r} has not been collected")
    episodes = int(sweep.sweep.get("episodes") or 10)
    rows: dict[str, dict] = {}
    print("| trial | measure | policy BL/s | scripted BL/s (same episodes) | ratio | bars |")
    print("|---|---|---:|---:|---:|---|")
    for t in sorted(sweep.done(), key=lambda t: (t.family, t.seed)):
        if args.families and t.family not in args.families:
            continue
        kind, bar = BARS[t.family]
        policy = measure(t.eval, kind)
        row = {"family": t.family, "seed": t.seed, "measure": kind, "bar": bar,
               "policy": policy, "first_seed": t.eval.get("first_seed"),
               "env_id": t.eval.get("env_id")}  # fmt: skip
        if t.family != "joint":
            gait = scripted_on(t.family, t.seed, episodes)
            if gait["first_seed"] != t.eval.get("first_seed"):
                raise SystemExit(f"{t.name}: the gait ran other episodes than the policy")
            row.update(scripted=measure(gait, kind), gait=gait["gait"])
            row["ratio"] = policy / row["scripted"] if row["scripted"] > 0 else None
        row["meets"] = policy >= bar and (t.family == "joint" or (row["ratio"] or 0) >= 1.0)
        rows[t.name] = row
        ratio = "" if row.get("ratio") is None else f"{row['ratio']:.2f}x"
        print(
            f"| {t.name} | {kind} | {policy:.3f} | {row.get('scripted', float('nan')):.3f} "
            f"| {ratio} | {'met' if row['meets'] else 'not met'} |",
            flush=True,
        )
    families: dict[str, dict] = {}
    for r in rows.values():
        f = families.setdefault(r["family"], {"seeds": 0, "meet": 0})
        f["seeds"] += 1
        f["meet"] += int(r["meets"])
    for name, f in families.items():
        f["met"] = f["meet"] >= SEEDS_NEEDED
        print(f"{name}: {f['meet']} of {f['seeds']} seeds meet both bars")
    env_ids = sorted({str(r["env_id"]) for r in rows.values()})
    meta = run_meta(env_id=", ".join(env_ids), sweep=args.sweep, episodes=episodes,
                    seeds_needed=SEEDS_NEEDED, bars={k: v[1] for k, v in BARS.items()})  # fmt: skip
    write_json({"meta": meta, "trials": rows, "families": families}, args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
