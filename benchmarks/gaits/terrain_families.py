"""Which shape families move on which terrain: scripted constant-action gaits, every terrain.

Each family runs one constant action (a gait: every family has a phase) from 3 reset seeds for
200 steps (20 s) on ``SnakeForward-v4`` with each terrain; the table gives the forward
velocity (along the body axis at reset: uphill on the slopes, up the stairs) and the
horizontal speed (any direction: sidewinding moves sideways), averaged from the 3rd second on.
The gaits are each family's scripted gait, tuned on flat ground by CMA-ES in the committed
``scripted`` sweep (``benchmarks/results/sweeps/scripted/``, v4), and are not re-tuned per
terrain, so a low number says "this gait does not carry over", not "this family cannot".

    .venv/bin/python -m benchmarks.gaits.terrain_families   # -> results/terrain_families.json
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import gymnasium as gym
import numpy as np

import snake_env  # noqa: F401
from benchmarks.common import ENV_ID, RESULTS, run_meta, scripted_gait

STEPS, SKIP = 200, 20
#: The families run: those of :data:`benchmarks.common.FAMILIES`, in the committed table's order.
FAMILIES = ("serpenoid", "sidewinding", "rolling", "modes", "bezier")

#: name -> (env kwargs, physical parameters or None, normalized action or None).
TERRAINS = {
    "flat": {},
    "rough 2 cm": {"terrain": "rough", "terrain_kwargs": {"amplitude": 0.02}},
    "rough 5 cm": {"terrain": "rough", "terrain_kwargs": {"amplitude": 0.05}},
    "slope 5 deg": {"terrain": "slope", "terrain_kwargs": {"angle": 5.0}},
    "slope 10 deg": {"terrain": "slope", "terrain_kwargs": {"angle": 10.0}},
    "stairs 2 cm": {"terrain": "stairs", "terrain_kwargs": {"rise": 0.02}},
    "stairs 4 cm": {"terrain": "stairs", "terrain_kwargs": {"rise": 0.04}},
    "pegs": {"terrain": "pegs"},
}


def gaits() -> dict[str, dict[str, object]]:
    """Family -> ``{"normalized": [...], "source": ...}``: its committed scripted gait."""
    return {
        family: {"normalized": scripted_gait(family), "source": "scripted sweep (flat, v4)"}
        for family in FAMILIES
    }


def run(shape: str, gait: dict[str, object], kwargs: dict, seeds: list[int]) -> dict[str, float]:
    """Mean forward velocity, horizontal speed and power over ``seeds``; blow-ups counted."""
    env = gym.make(ENV_ID, shape=shape, **kwargs)
    action = np.asarray(gait["normalized"], dtype=np.float32)
    fwd, speed, power, blowups = [], [], [], 0
    try:
        for seed in seeds:
            env.reset(seed=seed)
            for i in range(STEPS):
                _, _, term, trunc, info = env.step(action)
                if i >= SKIP:
                    fwd.append(info["forward_velocity"])
                    speed.append(info["horizontal_speed"])
                    power.append(info["power"])
                if info["physics_blowup"]:
                    blowups += 1
                if term or trunc:
                    break
    finally:
        env.close()
    return {
        "forward_velocity": float(np.mean(fwd)),
        "horizontal_speed": float(np.mean(speed)),
        "power": float(np.mean(power)),
        "blowups": blowups,
    }


def main() -> None:
    """Run every family on every terrain and write the JSON and a table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--out", type=Path, default=RESULTS / "terrain_families.json")
    args = ap.parse_args()
    seeds = list(range(args.seeds))
    families = gaits()
    rows: dict[str, dict[str, dict[str, float]]] = {}
    for shape, gait in families.items():
        rows[shape] = {}
        for name, kwargs in TERRAINS.items():
            rows[shape][name] = run(shape, gait, kwargs, seeds)
            r = rows[shape][name]
            print(
                f"{shape:12s} {name:13s} fwd {r['forward_velocity']:+.3f} m/s  "
                f"speed {r['horizontal_speed']:.3f} m/s  {r['power']:.1f} W",
                flush=True,
            )
    meta = run_meta(env_id=ENV_ID, seeds=seeds, steps=STEPS, averaged_from_step=SKIP)
    out = {"meta": meta, "terrains": TERRAINS, "gaits": families, "results": rows}
    args.out.write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
