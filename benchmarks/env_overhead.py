"""Env overhead: env.step time vs raw physics (client.stepSimulation() x frame_skip).

For each snake length and shape family, one env is reset and driven with a gait; every step is
timed twice from the *same* physics state: ``env.step`` itself, then (after
``restoreState``) ``frame_skip`` bare ``stepSimulation`` calls on the same model, the motors
holding their last command; the env then continues from its own result. Physics cost depends
on the contact state, so both timings must start from the same state. The ratio of the
medians is the cost of everything that is not physics: shape -> curve -> discretizer ->
interpolated set points -> motor commands and power sampling -> observation and reward.
Target: ratio <= 1.10.

A third timing from the same state, ``floor``, is ``robot.run`` on the very set points that
``env.step`` sent (captured during the step): per substep the two PyBullet calls any env with
interpolated set points and measured power must make (``setJointMotorControlArray``,
``getJointStates``) around ``stepSimulation``, with exactly the env's physics. ``floor / raw``
is the ratio no glue code can beat in this design; ``(env - floor) / raw`` is what the shape,
curve, discretizer, interpolation, observation and reward add on top. Every timing starts
right after a ``restoreState`` of the same saved state (restoring resets solver caches, so
the env step is timed after one too).

Usage: ``python benchmarks/env_overhead.py [--quick] [--segments 6 10 16 32] [--out FILE]``
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

import snake_env

ROOT = Path(__file__).resolve().parent


def gait_action(env) -> np.ndarray:
    """A moving gait for the families with a phase, a fixed random shape otherwise."""
    u = env.unwrapped
    k = env.action_space.shape[0]
    rng = np.random.default_rng(0)
    if u.shape in ("serpenoid", "sidewinding", "rolling"):
        a = np.zeros(k, np.float32)
        a[-1] = 0.4  # frequency
        return a
    return rng.uniform(-0.5, 0.5, k).astype(np.float32)


def measure(shape: str, n_segments: int, blocks: int, steps: int) -> dict:
    """Median per-env-step times of env.step and of the bare physics."""
    env = gym.make("snake_env:SnakeForward-v0", shape=shape, n_segments=n_segments)
    env.reset(seed=0)
    u = env.unwrapped
    a = gait_action(env)
    rng = np.random.default_rng(1)
    moving = shape in ("serpenoid", "sidewinding", "rolling")
    for _ in range(5):  # warm up (first fit, caches)
        env.step(a)
    env_t, raw_t, floor_t = [], [], []
    c = u.client
    robot = u.robot
    sent: list[np.ndarray] = []
    run = robot.run

    def capture(set_points: np.ndarray) -> float:
        sent.append(set_points)
        return run(set_points)

    robot.run = capture  # instance attribute: records what env.step sends
    for _ in range(blocks * steps):
        act = a if moving else np.clip(a + rng.normal(0, 0.1, a.shape), -1, 1)
        before = c.saveState()
        c.restoreState(before)
        sent.clear()
        t0 = time.perf_counter()
        env.step(act.astype(np.float32))
        env_t.append(time.perf_counter() - t0)
        after = c.saveState()
        c.restoreState(before)
        t0 = time.perf_counter()
        for _ in range(u.frame_skip):
            c.stepSimulation()
        raw_t.append(time.perf_counter() - t0)
        c.restoreState(before)
        t0 = time.perf_counter()
        run(sent[0])
        floor_t.append(time.perf_counter() - t0)
        c.restoreState(after)
        c.removeState(before)
        c.removeState(after)
    env.close()
    e, r, f = (float(np.median(x)) for x in (env_t, raw_t, floor_t))
    return {
        "shape": shape,
        "n_segments": n_segments,
        "frame_skip": u.frame_skip,
        "env_step_ms": 1e3 * e,
        "raw_physics_ms": 1e3 * r,
        "floor_ms": 1e3 * f,
        "ratio": e / r,
        "floor_ratio": f / r,
        "glue_over_floor": (e - f) / r,
        "env_steps_per_s": 1.0 / e,
    }


def main() -> None:
    """Run the table and write the JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--segments", type=int, nargs="+", default=[6, 10, 16, 32])
    ap.add_argument("--shapes", nargs="+", default=list(snake_env.SHAPES))
    ap.add_argument("--quick", action="store_true", help="fewer, shorter blocks")
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "env_overhead.json")
    args = ap.parse_args()
    blocks, steps = (3, 10) if args.quick else (6, 25)
    rows = []
    print(
        f"{'M':>3} {'shape':<12} {'env ms':>8} {'raw ms':>8} {'floor ms':>8} {'ratio':>6} "
        f"{'floor':>6} {'glue':>6} {'steps/s':>8}"
    )
    for m in args.segments:
        for shape in args.shapes:
            row = measure(shape, m, blocks, steps)
            rows.append(row)
            print(
                f"{m:>3} {shape:<12} {row['env_step_ms']:8.2f} {row['raw_physics_ms']:8.2f} "
                f"{row['floor_ms']:8.2f} {row['ratio']:6.3f} {row['floor_ratio']:6.3f} "
                f"{row['glue_over_floor']:6.3f} {row['env_steps_per_s']:8.0f}",
                flush=True,
            )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    meta = {
        "python": platform.python_version(),
        "machine": platform.machine(),
        "blocks_x_steps": [blocks, steps],
    }
    args.out.write_text(json.dumps({"meta": meta, "rows": rows}, indent=2))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
