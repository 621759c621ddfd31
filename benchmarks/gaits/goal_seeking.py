"""A scripted reference for SnakeGoal: the tuned serpenoid turned toward the goal (issue 30).

The gait is the committed ``make train`` serpenoid (``benchmarks/results/scripted/
forward_serpenoid.json``); only its ``turn`` parameter is set each step, proportional to the
bearing from the body axis to the goal (:func:`benchmarks.gaits.path_steering.bearing_policy`,
the path follower's law with the goal as its target). It reads the env's state, which a policy
cannot: a yardstick for learned goal seekers, not one of them. Every gain runs the same 20
goals (reset seeds from :data:`FIRST_SEED`, which no training run resets with); metrics from
``snake_env.metrics.rollout``. The tuned gain (``"best"``) has the most successes, then the
shortest mean time to the goal.

    .venv/bin/python -m benchmarks.gaits.goal_seeking   # -> results/goal_seeking.json
    .venv/bin/python -m benchmarks.gaits.goal_seeking --family modes   # -> goal_seeking_modes.json

``--family modes`` steers the committed scripted curvature-modes gait by its constant yaw mode
(``yaw0``, :attr:`snake_env.shapes.ShapeFamily.steering`) with the same law: issue 30's second
family.
"""

from __future__ import annotations

import argparse
import json

import gymnasium as gym
import numpy as np

import snake_env  # noqa: F401
from benchmarks.common import env_id, run_meta
from benchmarks.gaits.path_steering import (
    FIRST_SEED,
    add_family_args,
    bearing_policy,
    episode_rows,
    family_gait,
    family_output,
    gain_runs,
    task_target,
)

ENV_ID = env_id("Goal")


def seeking_policy(env: gym.Env, gait: np.ndarray, gain: float, turn_index: int = 2):
    """``obs -> action``: the gait turned toward the goal."""
    return bearing_policy(env, gait, gain, task_target, turn_index)


def main() -> None:
    """Run every gain on the same goals; write the JSON and print a table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--first-seed", type=int, default=FIRST_SEED)
    add_family_args(ap, "goal_seeking")
    args = ap.parse_args()
    out_path = family_output(args, "goal_seeking")
    env = gym.make(ENV_ID, shape=args.family)
    gait, source, index = family_gait(env, args.family)
    results = {}
    try:
        seeds = range(args.first_seed, args.first_seed + args.episodes)
        runs = gain_runs(env, ENV_ID, lambda gain: seeking_policy(env, gait, gain, index), seeds)
        for gain, records, _, summary in runs:
            ct = summary["metrics"]["completion_time"]
            row = {
                "success_rate": summary["success_rate"],
                "completion_time": None if np.isnan(ct) else ct,
                "per_episode": episode_rows(records),
            }
            results[str(gain)] = row
            print(
                f"gain {gain}: success {row['success_rate']:.0%}, time to the goal "
                f"{ct if np.isnan(ct) else round(ct, 2)} s",
                flush=True,
            )
    finally:
        env.close()

    def rank(g: str) -> tuple[float, float]:
        t = results[g]["completion_time"]
        return results[g]["success_rate"], -(np.inf if t is None else t)

    best = max(results, key=rank)
    print(f"tuned gain: {best}")
    meta = run_meta(
        env_id=ENV_ID,
        episodes=args.episodes,
        first_seed=args.first_seed,
        family=args.family,
        gait=source,
        gait_action=[float(x) for x in gait],
    )
    out = {"meta": meta, "gains": results, "best": best}
    out_path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {out_path}")


if __name__ == "__main__":
    main()
