"""Sweep scaling and Ray's per-trial cost: the same 4 trials three ways, side by side.

The trials are ``configs/sweeps/smoke.yaml``'s (serpenoid and sidewinding x 2 seeds, 2048
steps each, a final evaluation of 2 episodes). Each round, in alternating order:

- ``direct``: the 4 trials one after another in this process, no Ray
  (:func:`agents.sweep.run_trial`, the code a Tune trial runs);
- ``sweep x1``: ``snake sweep --max-concurrent 1`` (one trial at a time on Ray);
- ``sweep x2``: ``snake sweep --max-concurrent 2``.

Each sweep is a fresh ``snake sweep`` process into a fresh storage folder, so its time includes
starting Ray. Reported (medians over the rounds): the wall times, the speed-up ``x1 / x2``
(issue 12's target: >= 1.8x) and Ray's cost per trial ``(x1 - direct) / 4`` (start-up
included, spread over the trials).

Usage: ``python -m benchmarks.learning.sweep_overhead [--rounds N] [--out FILE]``
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from agents.sweep import load_sweep, run_trial
from benchmarks.common import REPO, RESULTS, run_meta

SWEEP = REPO / "configs" / "sweeps" / "smoke.yaml"


def time_direct(work: Path) -> float:
    """Wall time of the sweep's trials run one after another in this process."""
    sweep = load_sweep(SWEEP, check_envs=False)
    t0 = time.perf_counter()
    for t in sweep.trials:
        run_trial(t.config, str(work / "direct" / t.name), sweep.episodes)
    return time.perf_counter() - t0


def time_sweep(work: Path, concurrent: int) -> float:
    """Wall time of a fresh ``snake sweep`` process with ``--max-concurrent concurrent``."""
    storage = work / f"x{concurrent}"
    cmd = [sys.executable, "-m", "agents", "sweep", str(SWEEP), "--storage", str(storage)]
    cmd += ["--max-concurrent", str(concurrent)]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, cwd=REPO, capture_output=True)
    return time.perf_counter() - t0


def main() -> None:
    """Run the rounds and write the JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--out", type=Path, default=RESULTS / "sweep_overhead.json")
    args = ap.parse_args()
    times: dict[str, list[float]] = {"direct": [], "sweep_x1": [], "sweep_x2": []}
    order = [("direct", None), ("sweep_x1", 1), ("sweep_x2", 2)]
    for r in range(args.rounds):
        for name, k in order if r % 2 == 0 else order[::-1]:
            work = Path(tempfile.mkdtemp(prefix="sweep_bench_"))
            try:
                t = time_direct(work) if k is None else time_sweep(work, k)
            finally:
                shutil.rmtree(work, ignore_errors=True)
            times[name].append(t)
            print(f"round {r + 1}: {name} {t:.1f} s", flush=True)
    med = {k: statistics.median(v) for k, v in times.items()}
    n = len(load_sweep(SWEEP, check_envs=False).trials)
    result = {
        "meta": run_meta(sweep=str(SWEEP.relative_to(REPO)), trials=n, rounds=args.rounds),
        "wall_s": times,
        "median_s": med,
        "speedup_x1_over_x2": med["sweep_x1"] / med["sweep_x2"],
        "ray_cost_per_trial_s": (med["sweep_x1"] - med["direct"]) / n,
    }
    print(
        f"median: direct {med['direct']:.1f} s, sweep x1 {med['sweep_x1']:.1f} s, "
        f"x2 {med['sweep_x2']:.1f} s; speed-up {result['speedup_x1_over_x2']:.2f}x; "
        f"Ray's cost per trial {result['ray_cost_per_trial_s']:.1f} s"
    )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=1) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
