"""Both env checkers on one env: Gymnasium's (render check skipped) and SB3's."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env


def assert_both_checkers_pass(env_id: str, **kwargs: Any) -> None:
    """Make ``env_id`` with ``kwargs``, run both checkers on it, close it."""
    env = gym.make(env_id, **kwargs)
    try:
        gym_check_env(env.unwrapped, skip_render_check=True)
        sb3_check_env(env.unwrapped, warn=True)
    finally:
        env.close()
