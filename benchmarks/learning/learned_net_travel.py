"""Where do the learned policies go? Each committed learning trial's net travel in any direction.

Issue 11 item 3 measures a family by its speed along the task's heading (the body axis at
reset). A gait whose travel is not along the body -- sidewinding, rolling -- moves faster than
that speed says. This script re-runs every finished trial of a committed learning sweep
(default ``families_tuned``) on its own evaluation episodes (reset seed 10000 + training seed
onwards, the sweep's ``episodes``) through ``snake evaluate``'s code, and records, per trial,
the speed along the heading (which must equal the committed ``eval.json``: the evaluation is
deterministic) and the episode's net travel: the start-to-end displacement over the duration,
in body lengths/s, and its angle from the heading (:func:`snake_env.metrics.episode_metrics`).

    .venv/bin/python -m benchmarks.learning.learned_net_travel
        # -> results/learned_net_travel.json
    (``--families rolling`` for a shorter run)
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from agents.evaluate import evaluate_run
from agents.formatting import write_json
from benchmarks.common import RESULTS, run_meta
from benchmarks.report.data import TrialResult, load

#: Issue 11 item 3's bar (body lengths/s).
BAR = 0.3


def _trial(t: TrialResult, episodes: int) -> dict:
    """The trial's policy on its evaluation episodes: along the heading and net, per episode."""
    result = evaluate_run(t.folder, episodes=episodes)
    per = [e["metrics"] for e in result["per_episode"]]
    return {
        "body_lengths_per_s": result["body_lengths_per_s"],
        "committed_body_lengths_per_s": t.eval["body_lengths_per_s"],
        "net_body_lengths_per_s": result["metrics"]["net_body_lengths_per_s"],
        "net_body_lengths_per_s_min": float(min(m["net_body_lengths_per_s"] for m in per)),
        "travel_angle_deg": [float(m["travel_angle_deg"]) for m in per],
        "first_seed": result["first_seed"],
        "env_id": result["env_id"],
    }


def main() -> None:
    """Evaluate every finished trial, write the JSON and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sweep", default="families_tuned", help="a committed sweep's name")
    ap.add_argument("--families", nargs="*", help="only these action spaces (default: all)")
    ap.add_argument("--out", type=Path, default=RESULTS / "learned_net_travel.json")
    args = ap.parse_args()
    sweep = load(args.sweep)
    if sweep is None:
        raise SystemExit(f"learned_net_travel: the sweep {args.sweep!r} has not been collected")
    episodes = int(sweep.sweep.get("episodes") or 10)
    trials = {}
    print("| trial | along the heading BL/s | net BL/s (worst episode) | angle deg (mean, range) |")
    print("|---|---:|---:|---|")
    for t in sorted(sweep.done(), key=lambda t: (t.family, t.seed)):
        if args.families and t.family not in args.families:
            continue
        r = {"family": t.family, "seed": t.seed, **_trial(t, episodes)}
        trials[t.name] = r
        a = r["travel_angle_deg"]
        print(
            f"| {t.name} | {r['body_lengths_per_s']:.3f} | {r['net_body_lengths_per_s']:.3f} "
            f"({r['net_body_lengths_per_s_min']:.3f}) | {np.mean(a):+.0f} ({min(a):+.0f} to "
            f"{max(a):+.0f}) |"
        )
    families: dict[str, list[float]] = {}
    for r in trials.values():
        families.setdefault(r["family"], []).append(r["net_body_lengths_per_s"])
    summary = {
        f: {"mean": float(np.mean(v)), "seeds_at_bar": int(sum(x >= BAR for x in v)), "n": len(v)}
        for f, v in families.items()
    }
    for f, s in summary.items():
        print(f"{f}: net {s['mean']:.3f} BL/s, {s['seeds_at_bar']} of {s['n']} seeds >= {BAR}")
    env_ids = sorted({r["env_id"] for r in trials.values()})
    meta = run_meta(env_id=", ".join(env_ids), sweep=args.sweep, episodes=episodes, bar=BAR)
    write_json({"meta": meta, "trials": trials, "families": summary}, args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
