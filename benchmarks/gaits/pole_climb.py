"""Can a scripted helix climb SnakePole's pole? A grid of constant helix gaits, with and without it.

Each gait is one constant action of the ``helix`` family (coil radius, rise per turn, roll
frequency) on ``SnakePole-v4`` (12 segments round a pole of radius 0.05 m) for 150 steps
(15 s) from 3 reset seeds. ``climbed`` is the COM's height above its height at reset (the
task's ``info``); a gait climbs if it keeps gaining height, so the table gives the height at the
end and the most reached on the way. The best gaits by their peak are run again on flat ground
with no pole (``terrain="flat"``): a coil with a rise stands up by itself, so the peak with the
pole is only a climb where it exceeds the peak without it.

    .venv/bin/python -m benchmarks.gaits.pole_climb   # -> results/pole_climb.json
"""

from __future__ import annotations

import argparse
import itertools
import json
from pathlib import Path

import gymnasium as gym
import numpy as np

import snake_env  # noqa: F401
from benchmarks.common import POLE_ENV_ID, RESULTS, run_meta

ENV_ID = POLE_ENV_ID
STEPS = 150
#: Normalized actions: radius from the tightest coil up, rise per turn, roll frequency.
RADIUS = (-1.0, -0.9, -0.75)
RISE = (-1.0, -0.7, -0.4)
FREQUENCY = (-0.5, -0.2, 0.2, 0.5)


def run(action: np.ndarray, seeds: list[int], **kwargs: object) -> dict[str, object]:
    """Height at the end and peak height (m, COM above reset) per seed; successes counted."""
    env = gym.make(ENV_ID, **kwargs)
    finals, peaks, successes, failed_fits = [], [], 0, 0
    try:
        for seed in seeds:
            env.reset(seed=seed)
            heights = []
            for _ in range(STEPS):
                _, _, term, trunc, info = env.step(action)
                heights.append(info["climbed"])
                failed_fits += int(info["fit_failed"])
                if term or trunc:
                    break
            finals.append(heights[-1])
            peaks.append(max(heights))
            successes += int(info["is_success"])
        family = env.unwrapped.controller.family
        names = [p.name for p in family.params]
        physical = dict(zip(names, family.from_normalized(action), strict=True))
    finally:
        env.close()
    return {
        "action": [float(a) for a in action],
        "physical": {k: float(v) for k, v in physical.items()},
        "final_climbed": float(np.mean(finals)),
        "peak_climbed": float(np.mean(peaks)),
        "final_per_seed": finals,
        "peak_per_seed": peaks,
        "successes": successes,
        "fit_failed_steps": failed_fits,
    }


def main() -> None:
    """Run the grid, then the best gaits without the pole; write the JSON and print a table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--out", type=Path, default=RESULTS / "pole_climb.json")
    args = ap.parse_args()
    seeds = list(range(args.seeds))
    grid = []
    for a in itertools.product(RADIUS, RISE, FREQUENCY):
        r = run(np.array(a, dtype=np.float32), seeds)
        grid.append(r)
        phys = ", ".join(f"{k} {v:.3f}" for k, v in r["physical"].items())
        print(f"{phys}: end {r['final_climbed']:+.3f} m, peak {r['peak_climbed']:+.3f} m, "
              f"success {r['successes']}/{len(seeds)}", flush=True)  # fmt: skip
    best = sorted(grid, key=lambda r: -r["peak_climbed"])[:3]
    no_pole = []
    for r in best:
        flat = run(np.array(r["action"], dtype=np.float32), seeds, terrain="flat")
        no_pole.append(flat)
        print(f"no pole, {r['physical']}: end {flat['final_climbed']:+.3f} m, peak "
              f"{flat['peak_climbed']:+.3f} m (pole: {r['peak_climbed']:+.3f})")  # fmt: skip
    meta = run_meta(env_id=ENV_ID, seeds=seeds, steps=STEPS)
    out = {"meta": meta, "grid": grid, "best_without_pole": no_pole}
    args.out.write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
