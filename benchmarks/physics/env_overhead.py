"""Env overhead: env.step time vs the physics it runs (client.stepSimulation() x frame_skip).

For each snake length and shape family one env is driven with a gait for a run of consecutive
steps, as in training. Each step is timed three ways at once:

* ``env``: the whole ``env.step`` (through ``gym.make``'s wrappers);
* ``physics``: the ``frame_skip`` ``stepSimulation`` calls inside that step, timed in place
  (``snake_env.robot``'s ``pybullet`` is swapped, for the measurement only, for a copy of the
  module whose ``stepSimulation`` adds its own duration to a counter) — the same model, the
  same states, the same motor commands;
* ``floor``: ``robot.run``, i.e. the physics plus, per substep, the two PyBullet calls any env
  with interpolated set points and measured power must make (``setJointMotorControlArray``,
  ``getJointStates``).

``ratio = env / physics`` (medians) is the cost of everything that is not physics: shape ->
curve -> discretizer -> interpolated set points -> motor commands and power sampling ->
observation and reward. ``floor = floor / physics`` is what no glue code can beat in this
design, ``glue = (env - floor) / physics`` what the Python and discretizer add on top. Target
(issue 10, replacing issue 3's ``ratio <= 1.10``): ``glue <= 0.10`` at every M and family.
The timing hook itself costs one Python call per substep (measured and
printed; it is counted in ``env`` and ``floor``, so it only makes the ratios worse).

An earlier version divided by ``frame_skip`` bare ``stepSimulation`` calls from the same state
(``saveState`` / ``restoreState``) with the motors *holding* their last command. That
denominator is not the physics the env runs: held targets let the solver settle sooner than
moving ones (sidewinding, M = 6, same states: 2.54 ms held vs 2.80 ms moving per step), and a
``restoreState`` before each timing evicts caches (M = 6 serpenoid env step 3.9 ms right after
one vs 3.4 ms in a consecutive run), so it overstated the overhead by a few per cent.

Usage: ``python -m benchmarks.physics.env_overhead [--quick] [--segments 6 10 16 32] [--out FILE]``
"""

from __future__ import annotations

import argparse
import json
import time
import types
from pathlib import Path

import gymnasium as gym
import numpy as np
import pybullet

import snake_env
import snake_env.robot as robot_module
from benchmarks.common import ENV_ID, RESULTS, run_meta

MOVING = ("serpenoid", "sidewinding", "rolling")


def gait_action(env) -> np.ndarray:
    """A moving gait for the families with a phase, a fixed random shape otherwise."""
    u = env.unwrapped
    k = env.action_space.shape[0]
    rng = np.random.default_rng(0)
    if u.shape in MOVING:
        a = np.zeros(k, np.float32)
        a[-1] = 0.4  # frequency
        return a
    return rng.uniform(-0.5, 0.5, k).astype(np.float32)


class PhysicsTimer:
    """A stand-in for the ``pybullet`` module whose ``stepSimulation`` times itself.

    Args:
        step: the function to time in place of ``pybullet.stepSimulation`` (for calibration).
    """

    def __init__(self, step=pybullet.stepSimulation) -> None:
        self.module = types.SimpleNamespace(
            **{k: getattr(pybullet, k) for k in dir(pybullet) if not k.startswith("__")}
        )
        self.seconds = 0.0
        clock = time.perf_counter

        def timed_step(**kwargs) -> None:
            t0 = clock()
            step(**kwargs)
            self.seconds += clock() - t0

        self.module.stepSimulation = timed_step

    def __enter__(self) -> PhysicsTimer:
        robot_module.pybullet = self.module
        return self

    def __exit__(self, *exc) -> None:
        robot_module.pybullet = pybullet


def hook_cost(n: int = 50000) -> float:
    """Seconds the timing hook adds to one call: hooked minus bare, around a cheap builtin."""
    hooked = PhysicsTimer(step=dict).module.stepSimulation
    clock = time.perf_counter
    timings = []
    for f in (dict, hooked):
        t0 = clock()
        for _ in range(n):
            f(physicsClientId=0)
        timings.append((clock() - t0) / n)
    return max(timings[1] - timings[0], 0.0)


def measure(shape: str, n_segments: int, steps: int) -> dict:
    """Median per-env-step times of env.step, of its physics and of its robot.run."""
    env = gym.make(ENV_ID, shape=shape, n_segments=n_segments)
    env.reset(seed=0)
    u = env.unwrapped
    a = gait_action(env)
    rng = np.random.default_rng(1)
    for _ in range(5):  # warm up (first fit, caches)
        env.step(a)
    clock = time.perf_counter
    last_run = [0.0]

    def time_runs(robot) -> None:
        """Time ``robot.run`` (an instance attribute, for this measurement only)."""
        run = robot.run

        def timed_run(
            set_points: np.ndarray, rates: np.ndarray
        ) -> tuple[float, np.ndarray, np.ndarray]:
            t0 = clock()
            out = run(set_points, rates)
            last_run[0] = clock() - t0
            return out

        robot.run = timed_run

    time_runs(u.robot)
    resets = 0
    env_t, phys_t, floor_t = [], [], []
    timer = PhysicsTimer()
    with timer:
        for i in range(steps):
            act = a if shape in MOVING else np.clip(a + rng.normal(0, 0.1, a.shape), -1, 1)
            timer.seconds = 0.0
            t0 = clock()
            _, _, terminated, truncated, _ = env.step(act.astype(np.float32))
            env_t.append(clock() - t0)
            phys_t.append(timer.seconds)
            floor_t.append(last_run[0])
            if terminated or truncated:
                env.reset(seed=i + 1)  # builds a new robot: time its runs too
                time_runs(u.robot)
                resets += 1
    hook = hook_cost() * u.frame_skip
    env.close()
    e, p, f = (float(np.median(x)) for x in (env_t, phys_t, floor_t))
    glue = float(np.median(np.subtract(env_t, floor_t)))
    return {
        "shape": shape,
        "n_segments": n_segments,
        "frame_skip": u.frame_skip,
        "env_step_ms": 1e3 * e,
        "physics_ms": 1e3 * p,
        "floor_ms": 1e3 * f,
        "ratio": e / p,
        "floor_ratio": f / p,
        "glue_over_floor": glue / p,
        "hook_us_per_step": 1e6 * hook,
        "episode_resets": resets,
        "env_steps_per_s": 1.0 / e,
    }


def main() -> None:
    """Run the table and write the JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--segments", type=int, nargs="+", default=[6, 10, 16, 32])
    ap.add_argument("--shapes", nargs="+", default=list(snake_env.SHAPES))
    ap.add_argument("--quick", action="store_true", help="fewer steps")
    ap.add_argument("--out", type=Path, default=RESULTS / "env_overhead.json")
    args = ap.parse_args()
    steps = 60 if args.quick else 200
    rows = []
    print(
        f"{'M':>3} {'shape':<12} {'env ms':>8} {'phys ms':>8} {'floor ms':>8} {'ratio':>6} "
        f"{'floor':>6} {'glue':>6} {'steps/s':>8}"
    )
    for m in args.segments:
        for shape in args.shapes:
            row = measure(shape, m, steps)
            rows.append(row)
            print(
                f"{m:>3} {shape:<12} {row['env_step_ms']:8.2f} {row['physics_ms']:8.2f} "
                f"{row['floor_ms']:8.2f} {row['ratio']:6.3f} {row['floor_ratio']:6.3f} "
                f"{row['glue_over_floor']:6.3f} "
                f"{row['env_steps_per_s']:8.0f}",
                flush=True,
            )
    hook = float(np.median([r["hook_us_per_step"] for r in rows]))
    met = sum(r["glue_over_floor"] <= 0.10 for r in rows)
    print(f"timing hook: {hook:.1f} us per env step (inside env and floor)")
    print(f"target glue <= 0.10 met in {met} of {len(rows)} rows")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    meta = run_meta(
        env_id=ENV_ID,
        steps=steps,
        method="in situ: the physics timed inside each env step of a consecutive run",
    )
    args.out.write_text(json.dumps({"meta": meta, "rows": rows}, indent=2))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
