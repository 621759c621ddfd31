"""What a warm-started policy's exploration noise does to each family's scripted gait.

A PPO policy warm-started at a scripted gait (``init_action``) is evaluated on its mean action,
but it *learns* from rollouts of its stochastic policy: the mean plus Gaussian noise of std
``exp(log_std_init)``, drawn afresh at every 0.1 s step (``forward_ppo.yaml``: ``log_std_init``
-2, std 0.135 in the normalised action box). PPO improves the return of those noisy rollouts.
This script runs each family's committed scripted gait
(``benchmarks/results/sweeps/scripted/``) on ``SnakeForward-v4`` with that noise, for several
noise levels, in two forms: drawn at every step (what PPO's rollouts do) and drawn once per
episode (a constant offset of the same size), and records return, speed along the heading and
power (the metrics of :mod:`snake_env.metrics`). When the noisy gait is much worse than the
gait itself, the rollouts PPO learns from are of a different gait, and it tends to lose the one
it started at.

    .venv/bin/python -m benchmarks.learning.exploration_noise   # -> results/exploration_noise.json
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import gymnasium as gym
import numpy as np

import snake_env  # noqa: F401  (registers the ids)
from agents.formatting import write_json
from benchmarks.common import (
    ENV_ID,
    FAMILIES,
    REPO,
    RESULTS,
    SCRIPTED,
    run_meta,
    scripted_gait,
)
from snake_env.metrics import rollout

#: ``log_std_init`` values; ``None`` is the gait itself (no noise).
LOG_STDS = (None, -4.0, -3.0, -2.0, -1.0)


def noisy_runs(
    family: str, gait: np.ndarray, std: float, per_step: bool, seeds: list[int]
) -> dict[str, float]:
    """Mean return, BL/s and power of ``gait`` plus Gaussian noise over ``seeds``."""
    env = gym.make(ENV_ID, shape=family)
    returns, speeds, powers = [], [], []
    try:
        for seed in seeds:
            rng = np.random.default_rng(seed)
            offset = std * rng.standard_normal(gait.shape)

            def policy(_obs: np.ndarray, rng: np.random.Generator = rng) -> np.ndarray:
                nonlocal offset
                if per_step:
                    offset = std * rng.standard_normal(gait.shape)
                return np.clip(gait + offset, -1.0, 1.0).astype(np.float32)  # as SB3 clips

            record = rollout(env, policy, seed)
            returns.append(record["return"])
            speeds.append(record["metrics"]["body_lengths_per_s"])
            powers.append(record["metrics"]["power"])
    finally:
        env.close()
    return {
        "return": float(np.mean(returns)),
        "return_min": float(np.min(returns)),
        "body_lengths_per_s": float(np.mean(speeds)),
        "body_lengths_per_s_min": float(np.min(speeds)),
        "power": float(np.mean(powers)),
    }


def main() -> None:
    """Run every family at every noise level, write the JSON and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3, help="reset seeds 10000.. per cell")
    ap.add_argument("--families", nargs="+", choices=FAMILIES, default=list(FAMILIES))
    ap.add_argument("--out", type=Path, default=RESULTS / "exploration_noise.json")
    args = ap.parse_args()
    seeds = [10000 + i for i in range(args.seeds)]
    rows = []
    print("| family | log_std_init | std | noise drawn | return (min) | BL/s (min) | W |")
    print("|---|---:|---:|---|---:|---:|---:|")
    for family in args.families:
        gait = np.asarray(scripted_gait(family), dtype=np.float32)
        for log_std in LOG_STDS:
            std = 0.0 if log_std is None else math.exp(log_std)
            for per_step in (True,) if log_std is None else (True, False):
                cell = noisy_runs(family, gait, std, per_step, seeds)
                drawn = "none" if log_std is None else ("every step" if per_step else "per episode")
                rows.append(
                    {
                        "family": family,
                        "log_std_init": log_std,
                        "std": std,
                        "noise": drawn,
                        **cell,
                    }
                )
                print(
                    f"| {family} | {'' if log_std is None else log_std} | {std:.3f} | {drawn} | "
                    f"{cell['return']:.1f} ({cell['return_min']:.1f}) | "
                    f"{cell['body_lengths_per_s']:.3f} ({cell['body_lengths_per_s_min']:.3f}) | "
                    f"{cell['power']:.1f} |",
                    flush=True,
                )
    out = {
        **run_meta(
            env_id=ENV_ID,
            seeds=seeds,
            log_stds=list(LOG_STDS),
            gaits=str(SCRIPTED.relative_to(REPO)),
        ),
        "rows": rows,
    }
    write_json(out, args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
