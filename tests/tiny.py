"""The tiny training config the agents, sweep, tune and plugin tests share (runs in seconds)."""

from __future__ import annotations

from typing import Any

ENV_ID = "snake_env:SnakeForward-v7"


def tiny_config(n_segments: int = 4, episode_steps: int = 32, **overrides: Any) -> dict:
    """A PPO config of 256 steps on a short snake; ``overrides`` replace top-level keys."""
    cfg: dict[str, Any] = {
        "env_id": ENV_ID,
        "env_kwargs": {
            "shape": "serpenoid",
            "n_segments": n_segments,
            "max_episode_steps": episode_steps,
        },
        "algo": "PPO",
        "algo_kwargs": {
            "n_steps": 64,
            "batch_size": 32,
            "n_epochs": 1,
            "policy_kwargs": {"net_arch": [16, 16]},
        },
        "n_envs": 1,
        "total_timesteps": 256,
        "seed": 3,
        "eval_freq": 128,
        "eval_episodes": 1,
        "checkpoint_freq": 128,
        "normalize": True,
    }
    cfg.update(overrides)
    return cfg


#: The default tiny config (4 segments, 32-step episodes).
TINY = tiny_config()
