"""Friction and heading: does a gait's speed depend on which way it faces in the world?

The committed scripted serpenoid and sidewinding gaits
(:func:`benchmarks.common.scripted_gaits`) run from the same reset seeds with the whole body
turned about the vertical by 0, 15, ..., 90 deg before the first step, under both
ground-friction models of the env (``friction="coulomb"``, the env's own law, v3's default;
``friction="pybullet"``, PyBullet's anisotropic friction, v2's).
On flat ground nothing should depend on the heading. PyBullet's anisotropic friction scales
two friction directions that are fixed to the world's x and y axes (for a contact normal
along z), so it does: the table gives each model's horizontal COM speed per heading (mean
over the seeds, steps 30-100, after the start-up), the spread ``max / min - 1`` of those means,
and the largest spread of one seed's speed over the headings.

Usage: ``python -m benchmarks.physics.friction_heading [--seeds N] [--out FILE]``
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import gymnasium as gym
import numpy as np

from benchmarks.common import ENV_ID, RESULTS, gait_action, run_meta, scripted_gaits
from snake_env.robot import FRICTION_MODELS

HEADINGS_DEG = (0, 15, 30, 45, 60, 75, 90)
STEPS, SKIP = 100, 30


def speed_at(
    shape: str, gait: dict[str, float], friction: str, degrees: float, seeds: list[int]
) -> list[float]:
    """Mean horizontal COM speed (m/s) per seed over steps ``SKIP..STEPS`` at a turned start."""
    env = gym.make(ENV_ID, shape=shape, friction=friction)
    action = gait_action(env, gait)
    out = []
    for seed in seeds:
        env.reset(seed=seed)
        env.unwrapped.robot.turn(math.radians(degrees))
        speed = [env.step(action)[4]["horizontal_speed"] for _ in range(STEPS)]
        out.append(float(np.mean(speed[SKIP:])))
    env.close()
    return out


def main() -> None:
    """Run the table and write the JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--out", type=Path, default=RESULTS / "friction_heading.json")
    args = ap.parse_args()
    seeds = list(range(args.seeds))
    rows = []
    print(
        "| gait | friction | "
        + " | ".join(f"{d} deg" for d in HEADINGS_DEG)
        + " | spread | worst seed |"
    )
    print("|---|---|" + "---:|" * (len(HEADINGS_DEG) + 2))
    gaits = scripted_gaits(("serpenoid", "sidewinding"))
    for shape, gait in gaits.items():
        for friction in FRICTION_MODELS:
            per = {d: speed_at(shape, gait, friction, d, seeds) for d in HEADINGS_DEG}
            means = [float(np.mean(v)) for v in per.values()]
            spread = max(means) / min(means) - 1
            by_seed = np.array(list(per.values()))  # (headings, seeds)
            worst = float(np.max(by_seed.max(axis=0) / by_seed.min(axis=0) - 1))
            rows.append(
                {
                    "shape": shape,
                    "friction": friction,
                    "speed_by_heading_deg": {
                        str(d): m for d, m in zip(HEADINGS_DEG, means, strict=True)
                    },
                    "per_seed": {str(d): v for d, v in per.items()},
                    "spread": spread,
                    "worst_seed_spread": worst,
                }
            )
            cells = " | ".join(f"{m:.3f}" for m in means)
            print(
                f"| {shape} | {friction} | {cells} | {100 * spread:.1f} % | {100 * worst:.1f} % |",
                flush=True,
            )
    meta = run_meta(env_id=ENV_ID, seeds=seeds, steps=STEPS, averaged_from_step=SKIP, gaits=gaits)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"meta": meta, "rows": rows}, indent=1) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
