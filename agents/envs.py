"""Environment construction shared by training, evaluation and the scripted baseline."""

from __future__ import annotations

import multiprocessing
import signal
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from agents.errors import ConfigError


def _ignore_termination_signals() -> None:
    """In a worker process, leave SIGINT/SIGTERM to the parent.

    A Ctrl-C reaches the whole process group; the parent handles it by saving a checkpoint and
    closing its workers, which then exit when their pipe closes. Workers that died on the
    signal themselves would break the parent's pipes before it can save.
    """
    if multiprocessing.parent_process() is not None:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_IGN)


def make_env(
    env_id: str,
    env_kwargs: Mapping[str, Any] | None = None,
    max_episode_steps: int | None = None,
) -> gym.Env:
    """Create one environment, turning registry and keyword errors into :class:`ConfigError`.

    Args:
        env_id: A Gymnasium id, e.g. ``"snake_env:SnakeForward-v7"`` (the ``module:`` prefix
            imports the module that registers it, also inside subprocess workers).
        env_kwargs: Keyword arguments for the environment constructor.
        max_episode_steps: Override of the registered episode length, or ``None``.

    Returns:
        The environment.
    """
    kwargs = dict(env_kwargs or {})
    if max_episode_steps is not None:
        kwargs["max_episode_steps"] = max_episode_steps
    try:
        return gym.make(env_id, **kwargs)
    except gym.error.Error as exc:
        raise ConfigError(f"env_id {env_id!r}: {exc}") from None
    except ModuleNotFoundError as exc:
        raise ConfigError(f"env_id {env_id!r}: cannot import module {exc.name!r}") from None
    except (TypeError, ValueError, KeyError, AssertionError) as exc:
        raise ConfigError(
            f"env_kwargs {dict(env_kwargs or {})} rejected by {env_id}: {exc}"
        ) from None


@dataclass
class EnvFactory:
    """Picklable zero-argument callable that builds one (optionally monitored) environment."""

    env_id: str
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    monitor_file: str | None = None
    monitor_append: bool = False
    monitor: bool = True

    def __call__(self) -> gym.Env:
        """Build the environment (called in the worker process for ``SubprocVecEnv``)."""
        from stable_baselines3.common.monitor import Monitor

        _ignore_termination_signals()
        env = make_env(self.env_id, self.env_kwargs)
        if self.monitor:
            env = Monitor(
                env, filename=self.monitor_file, override_existing=not self.monitor_append
            )
        return env


def check_env(env_id: str, env_kwargs: Mapping[str, Any]) -> tuple[gym.Space, gym.Space]:
    """Build and reset the environment once in this process to validate id and kwargs.

    Args:
        env_id: Gymnasium id.
        env_kwargs: Constructor keyword arguments.

    Returns:
        The observation and action spaces.
    """
    env = make_env(env_id, env_kwargs)
    try:
        if not isinstance(env.action_space, gym.spaces.Box):
            raise ConfigError(
                f"env_id {env_id!r}: only continuous (Box) action spaces are supported, "
                f"got {env.action_space}"
            )
        try:
            env.reset(seed=0)
        except (TypeError, ValueError, KeyError, AssertionError) as exc:
            raise ConfigError(f"env_kwargs rejected by {env_id} at reset: {exc}") from None
        return env.observation_space, env.action_space
    finally:
        env.close()


def make_vec_env(
    env_id: str,
    env_kwargs: Mapping[str, Any],
    n_envs: int,
    monitor_dir: Path | None = None,
    monitor_append: bool = False,
    vec_env: str = "auto",
) -> Any:
    """Build ``n_envs`` monitored environments.

    Args:
        env_id: Gymnasium id.
        env_kwargs: Constructor keyword arguments.
        n_envs: Number of parallel environments.
        monitor_dir: Folder for ``<rank>.monitor.csv`` episode logs, or ``None``.
        monitor_append: Append to existing monitor files (when resuming a run).
        vec_env: ``"subproc"`` (one process per env), ``"dummy"`` (all in this process: one
            CPU, as a sweep trial gets) or ``"auto"`` (subproc when ``n_envs > 1``). The
            rollouts, and so the trained models, are the same either way: the dummy env keeps
            the env's float64 rewards as the subproc one does (SB3's ``DummyVecEnv`` stores
            them as float32, which changed the first rewards at 1e-9 and made runs diverge).

    Returns:
        A stable-baselines3 ``VecEnv``.
    """
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    factories = []
    for rank in range(n_envs):
        monitor_file = None
        if monitor_dir is not None:
            monitor_dir.mkdir(parents=True, exist_ok=True)
            monitor_file = str(monitor_dir / str(rank))
        factories.append(EnvFactory(env_id, dict(env_kwargs), monitor_file, monitor_append))
    if vec_env == "dummy" or (vec_env == "auto" and n_envs == 1):
        venv = DummyVecEnv(factories)
        venv.buf_rews = np.zeros(n_envs, dtype=np.float64)  # as SubprocVecEnv returns them
        return venv
    return SubprocVecEnv(factories)
