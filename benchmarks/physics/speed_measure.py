"""Which speed is the snake's? The COM's travel per step against the solver's velocity sample.

v4 measures every speed as the centre of mass's travel over the control step divided by its
duration, so an episode's mean speed is its distance over its time. v3 read the instantaneous
COM velocity after the step's last physics substep. This script runs the committed tuned
serpenoid and the scripted rolling gait (bend 1.08 rad, 1 Hz: v3's tuned one) on
``SnakeForward-v4``, 200 steps from 3 reset seeds, and compares, along the task's heading:

- ``travel``: the env's ``forward_velocity`` (v4), whose mean is the distance per second;
- ``sample``: the instantaneous velocity after each step (v3's ``forward_velocity``);

rolling also at 20 and 40 Hz control (a sampling artefact would change with the rate), and
the instantaneous velocity after each of the 12 substeps of a step, averaged over an episode
(the solver's velocities alternate from substep to substep).

    .venv/bin/python -m benchmarks.physics.speed_measure   # -> results/speed_measure.json
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import snake_env.robot as robot_module
from agents.formatting import write_json
from benchmarks.common import ENV_ID, FORWARD_GAIT, REPO, RESULTS, forward_gait, run_meta

SECONDS = 20.0
SERPENOID = FORWARD_GAIT
#: v3's tuned rolling gait (physical: bend rad, frequency Hz).
ROLLING = (1.08, -0.998)


def run(shape: str, action: np.ndarray, seeds: list[int], control_hz: float) -> dict[str, Any]:
    """Mean travel, mean sample and their ratio over ``seeds`` (m/s along the heading)."""
    steps = round(SECONDS * control_hz)
    env = gym.make(ENV_ID, shape=shape, control_hz=control_hz, max_episode_steps=steps)
    snake = env.unwrapped
    travel, sample, distance = [], [], []
    try:
        for seed in seeds:
            env.reset(seed=seed)
            start, _ = snake.robot.com_state()
            heading = snake.task.heading.copy()
            for _ in range(steps):
                info = env.step(action)[4]
                travel.append(info["forward_velocity"])
                sample.append(float(snake.robot.com_state()[1] @ heading))
            distance.append(float((snake.robot.com_state()[0] - start) @ heading))
    finally:
        env.close()
    return {
        "shape": shape,
        "control_hz": control_hz,
        "travel": float(np.mean(travel)),
        "sample": float(np.mean(sample)),
        "distance_per_s": float(np.mean(distance)) / SECONDS,
        "sample_over_travel": float(np.mean(sample) / np.mean(travel)),
    }


def substep_profile(action: np.ndarray, seed: int) -> list[float]:
    """Rolling: the instantaneous forward velocity after each substep, averaged over steps."""
    env = gym.make(ENV_ID, shape="rolling")
    snake = env.unwrapped
    real = robot_module.pybullet.stepSimulation
    after: list[float] = []

    def stepped(*args: Any, **kwargs: Any) -> Any:
        out = real(*args, **kwargs)
        after.append(float(snake.robot.com_state()[1] @ snake.task.heading))
        return out

    rows = []
    try:
        env.reset(seed=seed)
        robot_module.pybullet.stepSimulation = stepped
        for _ in range(int(SECONDS * snake.control_hz)):
            after.clear()
            env.step(action)
            rows.append(list(after))
    finally:
        robot_module.pybullet.stepSimulation = real
        env.close()
    return [float(v) for v in np.mean(rows, axis=0)]


def main() -> None:
    """Run both gaits, write the JSON and print a table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--out", type=Path, default=RESULTS / "speed_measure.json")
    args = ap.parse_args()
    seeds = list(range(args.seeds))
    serp = forward_gait()
    probe = gym.make(ENV_ID, shape="rolling")
    roll = probe.unwrapped.controller.family.to_normalized(np.array(ROLLING)).astype(np.float32)
    probe.close()
    rows = [run("serpenoid", serp, seeds, 10.0)]
    rows += [run("rolling", roll, seeds, hz) for hz in (10.0, 20.0, 40.0)]
    print("| gait | control Hz | travel m/s (v4) | sample m/s (v3) | distance/s | ratio |")
    print("|---|---:|---:|---:|---:|---:|")
    for r in rows:
        print(
            f"| {r['shape']} | {r['control_hz']:.0f} | {r['travel']:.4f} | {r['sample']:.4f} | "
            f"{r['distance_per_s']:.4f} | {r['sample_over_travel']:.3f} |"
        )
    profile = substep_profile(roll, seeds[0])
    print("rolling, velocity after each substep (m/s):", " ".join(f"{v:.3f}" for v in profile))
    out = {
        **run_meta(env_id=ENV_ID, seconds=SECONDS, seeds=seeds, rolling_gait=list(ROLLING)),
        "serpenoid_gait": str(SERPENOID.relative_to(REPO)),
        "rows": rows,
        "rolling_substep_profile": profile,
    }
    write_json(out, args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
