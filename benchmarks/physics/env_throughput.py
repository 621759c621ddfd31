"""Throughput: env steps/s at the defaults vs ``physics_hz=240, solver_iterations=50``, and SB3
training steps/s with ``n_envs=2`` vs ``n_envs=1``.

Part 1 (env): for each shape family, one env at the defaults and one at v0's physics setting
(240 Hz, 50 iterations of PyBullet's sequential-impulse solver, ``solver="pgs"``; everything
else equal), both 8 segments, driven with the same actions. The reference keeps v0's solver on
purpose: with the same solver, halving the rate cannot double the throughput (the per-step
work -- controller, observation, Python per substep -- does not halve), and the solver change
is part of what this benchmark measures. They are timed in
alternating blocks of ``--block`` steps (episode resets included, as in training), so both see
the same machine state; the ratio is the median over blocks of default / reference steps/s.
Target (issue 10): >= 2.0.

Part 2 (SB3): PPO with the default config (``configs/forward_ppo.yaml``'s algorithm settings),
``n_envs`` = 1 (``DummyVecEnv``) and 2 (``SubprocVecEnv``), each learning ``--sb3-steps``
timesteps after a short warm-up; rounds alternate, the ratio is the median over rounds of the
two wall-clock throughputs. Target: >= 1.8 on 2 cores. torch runs 1 thread.

Usage: ``python -m benchmarks.physics.env_throughput [--quick] [--out FILE]``
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

import snake_env
from benchmarks.common import ENV_ID, RESULTS, run_meta
from benchmarks.physics.convergence import env_defaults

#: v0's physics setting: 240 Hz, 50 sequential-impulse iterations.
REFERENCE = {"physics_hz": 240.0, "solver_iterations": 50, "solver": "pgs"}


def _actions(env: gym.Env, n: int, seed: int = 0) -> np.ndarray:
    """A slowly varying action sequence (a policy's rather than white noise)."""
    rng = np.random.default_rng(seed)
    k = env.action_space.shape[0]
    walk = np.cumsum(rng.normal(0.0, 0.1, (n, k)), axis=0)
    return np.clip(0.3 * np.tanh(walk), -1, 1).astype(np.float32)


class Stepper:
    """An env stepped in blocks through a fixed action sequence, resetting on episode end."""

    def __init__(self, shape: str, **kwargs: float) -> None:
        self.env = gym.make(ENV_ID, shape=shape, **kwargs)
        self.actions = _actions(self.env, 4000)
        self.i = 0
        self.episode = 0
        self.env.reset(seed=0)

    def block(self, n: int) -> float:
        """Steps per second over the next ``n`` steps."""
        env, acts = self.env, self.actions
        t0 = time.perf_counter()
        for _ in range(n):
            _, _, term, trunc, _ = env.step(acts[self.i % len(acts)])
            self.i += 1
            if term or trunc:
                self.episode += 1
                env.reset(seed=self.episode)
        return n / (time.perf_counter() - t0)


def env_part(shapes: list[str], blocks: int, block: int) -> list[dict]:
    """Per family: median steps/s at the defaults and at the reference, and their ratio."""
    rows = []
    for shape in shapes:
        default, ref = Stepper(shape), Stepper(shape, **REFERENCE)
        default.block(20)
        ref.block(20)
        d, r = [], []
        for _ in range(blocks):
            d.append(default.block(block))
            r.append(ref.block(block))
        ratios = np.divide(d, r)
        row = {
            "shape": shape,
            "default_steps_per_s": float(np.median(d)),
            "reference_steps_per_s": float(np.median(r)),
            "ratio": float(np.median(ratios)),
            "ratio_min": float(ratios.min()),
            "ratio_max": float(ratios.max()),
        }
        rows.append(row)
        print(
            f"{shape:<12} default {row['default_steps_per_s']:6.0f} steps/s   v0 240 Hz/50 it "
            f"{row['reference_steps_per_s']:6.0f} steps/s   ratio {row['ratio']:.2f} "
            f"({row['ratio_min']:.2f}-{row['ratio_max']:.2f})",
            flush=True,
        )
        default.env.close()
        ref.env.close()
    return rows


def _sb3_throughput(n_envs: int, steps: int) -> float:
    """Wall-clock training steps/s of PPO (default config) with ``n_envs`` envs."""
    import torch
    from stable_baselines3 import PPO

    from agents.config import build_algo_kwargs, default_config
    from agents.envs import make_vec_env
    from agents.train import wrap_normalize

    torch.set_num_threads(1)
    cfg = default_config()
    venv = wrap_normalize(make_vec_env(cfg["env_id"], cfg["env_kwargs"], n_envs, None), cfg, None)
    kwargs = build_algo_kwargs(cfg, venv.action_space.shape[0])
    kwargs["n_steps"] = max(64, kwargs["n_steps"] * cfg["n_envs"] // n_envs)  # same rollout
    model = PPO(cfg["policy"], venv, seed=0, device="cpu", verbose=0, **kwargs)
    model.learn(256)  # warm-up: worker start, first fits, torch init
    t0 = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    rate = steps / (time.perf_counter() - t0)
    venv.close()
    return rate


def sb3_part(rounds: int, steps: int) -> dict:
    """Median over rounds of the n_envs=2 / n_envs=1 training throughput."""
    one, two = [], []
    for _ in range(rounds):
        one.append(_sb3_throughput(1, steps))
        two.append(_sb3_throughput(2, steps))
        print(f"  n_envs=1 {one[-1]:6.0f} steps/s   n_envs=2 {two[-1]:6.0f} steps/s", flush=True)
    ratios = np.divide(two, one)
    out = {
        "n_envs_1_steps_per_s": float(np.median(one)),
        "n_envs_2_steps_per_s": float(np.median(two)),
        "ratio": float(np.median(ratios)),
        "rounds": rounds,
        "steps": steps,
    }
    print(f"SB3 PPO: n_envs=2 / n_envs=1 = {out['ratio']:.2f} (median of {rounds})")
    return out


def main() -> None:
    """Run both parts and write the JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer blocks and rounds")
    ap.add_argument("--shapes", nargs="+", default=list(snake_env.SHAPES))
    ap.add_argument("--skip-sb3", action="store_true")
    ap.add_argument("--out", type=Path, default=RESULTS / "env_throughput.json")
    args = ap.parse_args()
    blocks, block = (3, 100) if args.quick else (7, 200)
    rounds, steps = (1, 2048) if args.quick else (3, 4096)
    defaults = env_defaults(*REFERENCE)
    print(f"defaults {defaults} vs reference {REFERENCE}, 8 segments")
    env_rows = env_part(args.shapes, blocks, block)
    ratios = [r["ratio"] for r in env_rows]
    print(f"env steps/s ratio: min {min(ratios):.2f}, median {np.median(ratios):.2f} (target 2.0)")
    result = {
        "meta": run_meta(
            env_id=ENV_ID,
            cpus=os.cpu_count(),
            defaults=defaults,
            reference=REFERENCE,
            blocks=blocks,
            block_steps=block,
        ),
        "env": env_rows,
    }
    if not args.skip_sb3:
        result["sb3"] = sb3_part(rounds, steps)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
