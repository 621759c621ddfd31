"""How fast can the rolling arc go? Constant rolling gaits past the family's 1 Hz bound.

Lateral rolling moves the body by turning each module about its own axis, so its speed is
bounded by the modules' surface speed, ``2 pi f r`` (``r`` = 0.0255 m: 0.160 m/s at 1 Hz). The
``rolling`` family caps the roll frequency at 1 Hz; this script registers a copy of it with a
+-3 Hz bound (``wide_rolling``, same curve) and runs constant gaits over a grid of bend and
frequency on ``SnakeForward-v4`` (8 segments, 200 steps = 20 s, 3 reset seeds), recording the
speed along the task's heading (the reward's), the net speed in any direction (horizontal
displacement of the centre of mass over the episode / 20 s) and the power. An episode whose
physics blows up (truncated) is reported and its gait left out of the fastest. Issue 11
item 3 asks every family for 0.3 body lengths/s: the table shows whether rolling can get there.

    .venv/bin/python benchmarks/rolling_limit.py   # -> results/rolling_limit.json
"""

from __future__ import annotations

import argparse
import itertools
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from physics_convergence import ROOT, run_meta  # a sibling script

import snake_env
from agents.formatting import write_json
from snake_env.metrics import net_travel
from snake_env.robot import SEA_SNAKE
from snake_env.shapes import Param, Rolling

ENV_ID = "snake_env:SnakeForward-v4"
STEPS = 200
BENDS = (0.6, 0.8, 1.08, 1.5)
FREQUENCIES = (0.5, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5)
#: The wider bound of the copy (Hz).
WIDE = 3.0


class WideRolling(Rolling):
    """``rolling`` with the roll frequency bounded by +-3 Hz instead of +-1 Hz."""

    name = "wide_rolling"

    def make_params(self) -> tuple[Param, ...]:
        """Rolling's parameters with the wider frequency bound."""
        bend, freq = super().make_params()
        return (bend, Param(freq.name, -WIDE, WIDE, freq.unit, freq.doc))


def run(bend: float, frequency: float, seeds: list[int]) -> dict[str, object]:
    """Mean speeds (m/s, BL/s) and power of one constant rolling gait over ``seeds``."""
    env = gym.make(ENV_ID, shape=WideRolling.name)
    try:
        family = env.unwrapped.controller.family
        action = family.to_normalized(np.array([bend, frequency])).astype(np.float32)
        snake = env.unwrapped
        forward, net, power, blowups = [], [], [], 0
        for seed in seeds:
            env.reset(seed=seed)
            start = snake.robot.com_state()[0][:2]
            taken = 0
            for _ in range(STEPS):
                _, _, terminated, truncated, info = env.step(action)
                taken += 1
                forward.append(info["forward_velocity"])
                power.append(info["power"])
                if terminated or truncated:
                    break
            blowups += int(info["physics_blowup"])
            moved = snake.robot.com_state()[0][:2] - start
            net.append(net_travel(moved, taken * snake.dt, snake.task.heading)["net_speed"])
    finally:
        env.close()
    v = float(np.mean(forward))
    length = snake.body_length
    return {
        "bend": bend,
        "frequency": frequency,
        "forward_velocity": v,
        "body_lengths_per_s": v / length,
        "net_speed": float(np.mean(net)),
        "power": float(np.mean(power)),
        "surface_speed_bound": 2.0 * np.pi * abs(frequency) * SEA_SNAKE.radius,
        "physics_blowups": blowups,
    }


def main() -> None:
    """Run the grid, write the JSON and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "rolling_limit.json")
    args = ap.parse_args()
    snake_env.register_shape(WideRolling, overwrite=True)
    seeds = list(range(args.seeds))
    rows = []
    print("| bend rad | roll Hz | forward m/s | BL/s | any direction m/s | 2 pi f r m/s | W |")
    print("|---:|---:|---:|---:|---:|---:|---:|")
    for bend, f in itertools.product(BENDS, FREQUENCIES):
        # the task's heading is the body axis at reset; rolling goes forward with f < 0
        row = run(bend, -f, seeds)
        row["frequency"] = f
        rows.append(row)
        print(
            f"| {bend:.2f} | {f:.2f} | {row['forward_velocity']:.3f} | "
            f"{row['body_lengths_per_s']:.3f} | {row['net_speed']:.3f} | "
            f"{row['surface_speed_bound']:.3f} | {row['power']:.1f} |"
            + (
                f" physics blew up in {row['physics_blowups']} episode(s)"
                if row["physics_blowups"]
                else ""
            ),
            flush=True,
        )
    best = max((r for r in rows if not r["physics_blowups"]), key=lambda r: r["body_lengths_per_s"])
    out = {
        **run_meta(env_id=ENV_ID, steps=STEPS, seeds=seeds, family_bound_hz=1.0, wide_bound=WIDE),
        "rows": rows,
        "best": best,
    }
    write_json(out, args.out)
    print(
        f"fastest: bend {best['bend']} rad at {best['frequency']} Hz, "
        f"{best['body_lengths_per_s']:.3f} BL/s; wrote {args.out}"
    )


if __name__ == "__main__":
    main()
