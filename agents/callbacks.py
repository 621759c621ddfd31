"""Training callbacks and the state a training session keeps in its run folder.

Checkpoints that ``state.json`` records, the evaluation history kept across resumes (with an
optional hook that sees every new evaluation, as a sweep reports it), and a clean stop on
SIGINT/SIGTERM.
"""

from __future__ import annotations

import datetime as _dt
import math
import signal
import sys
import threading
import time
import warnings
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from types import FrameType
from typing import Any

import numpy as np

from agents.run import (
    CHECKPOINT_PREFIX,
    EVAL_CURVE_METRICS,
    RunDir,
    load_eval_history,
    write_eval_history,
)
from snake_env.metrics import step_means

#: Algorithms with a replay buffer (saved beside their checkpoints).
OFF_POLICY = ("SAC", "TD3", "DDPG")

#: ``on_eval(timesteps, returns)`` after every periodic evaluation (the episode returns of it);
#: returning ``False`` ends training there (a sweep's scheduler or a pruner decided so).
EvalHook = Callable[[int, list[float]], bool | None]


class StopRequest:
    """Set by SIGINT/SIGTERM; a second signal aborts at once with ``KeyboardInterrupt``."""

    def __init__(self) -> None:
        self.signum: int | None = None

    @property
    def requested(self) -> bool:
        """Whether a stop signal arrived."""
        return self.signum is not None

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        if self.signum is not None:
            raise KeyboardInterrupt
        self.signum = signum
        name = signal.Signals(signum).name
        print(
            f"\nsnake train: {name} received, saving a checkpoint and stopping "
            "(send it again to abort without saving)",
            file=sys.stderr,
            flush=True,
        )

    @contextmanager
    def installed(self) -> Iterator[StopRequest]:
        """Install the handler for SIGINT and SIGTERM, restoring the previous ones after.

        Off the main thread (a Ray Tune trial runs its function in a thread) signals cannot
        be caught: nothing is installed, and the trial's own runner stops it.
        """
        if threading.current_thread() is not threading.main_thread():
            yield self
            return
        previous = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}
        for sig in previous:
            signal.signal(sig, self._handle)
        try:
            yield self
        finally:
            for sig, handler in previous.items():
                signal.signal(sig, handler)


def utc_now() -> str:
    """The current UTC time, ISO 8601 to the second."""
    return _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")


def sb3_callbacks() -> Any:
    """stable-baselines3's callbacks module (imported on first use: SB3 loads torch)."""
    from stable_baselines3.common import callbacks

    return callbacks


def save_model(
    model: Any, model_path: Path, vecnorm_path: Path | None, replay: Path | None
) -> None:
    """Save model, VecNormalize statistics and (off-policy) replay buffer."""
    model.save(model_path)
    vec_normalize = model.get_vec_normalize_env()
    if vec_normalize is not None and vecnorm_path is not None:
        vec_normalize.save(vecnorm_path)
    if replay is not None and getattr(model, "replay_buffer", None) is not None:
        model.save_replay_buffer(replay)


class RunState:
    """Keeps ``state.json`` current during one training session."""

    def __init__(self, run: RunDir, state: dict[str, Any]) -> None:
        self.run = run
        self.state = state
        self.session_start = time.monotonic()
        self.wall_before = float(state.get("wall_time_s", 0.0))

    def update(self, **fields: Any) -> None:
        """Merge ``fields`` into the state, stamp wall time and update time, write it."""
        self.state.update(fields)
        self.state["wall_time_s"] = round(
            self.wall_before + time.monotonic() - self.session_start, 3
        )
        self.state["updated"] = utc_now()
        self.run.write_state(self.state)


def make_callbacks(
    cfg: Mapping[str, Any],
    run: RunDir,
    run_state: RunState,
    stop: StopRequest,
    eval_env: Any,
    start_timesteps: int,
    on_eval: EvalHook | None = None,
) -> list[Any]:
    """The callbacks of one training session.

    Args:
        cfg: The resolved config (``n_envs``, ``checkpoint_freq``, ``eval_freq``, ...).
        run: The run folder.
        run_state: Its ``state.json`` keeper.
        stop: Set by a stop signal; the session then saves a checkpoint and ends.
        eval_env: The evaluation env, or ``None`` for no periodic evaluation.
        start_timesteps: Timesteps already done (a resume keeps the history up to here).
        on_eval: Called after every evaluation (see :data:`EvalHook`).

    Returns:
        Checkpoints (recorded in ``state.json``), the evaluation history (kept across
        resumes, mirrored to CSV) and the stop-on-signal callback, in that order.
    """
    cb = sb3_callbacks()
    n_envs = cfg["n_envs"]
    callbacks: list[Any] = []

    class RunCheckpointCallback(cb.CheckpointCallback):
        """SB3's checkpoint callback that also records the checkpoint in ``state.json``.

        Off-policy runs also save the replay buffer, so that a run killed without a chance to
        save (SIGKILL, power loss) resumes with its experience; only the newest buffer is kept
        (one is as large as ``buffer_size`` transitions), the model checkpoints all stay.
        """

        def _on_step(self) -> bool:
            result = super()._on_step()
            if self.n_calls % self.save_freq == 0:
                ckpt = run.checkpoint_paths(self.num_timesteps)
                run_state.update(
                    num_timesteps=self.num_timesteps,
                    latest_checkpoint=str(ckpt.model.relative_to(run.root)),
                )
                if self.save_replay_buffer:
                    for old in run.checkpoints.glob(f"{CHECKPOINT_PREFIX}_replay_buffer_*.pkl"):
                        if old != ckpt.replay_buffer:
                            old.unlink()
            return result

    class CriticWarmupCallback(cb.BaseCallback):
        """For the first ``steps`` env steps only the value function learns (PPO, A2C).

        A policy warm-started at a tuned gait is otherwise moved by advantages from a critic
        that has not seen a return yet. The actor's parameters (its own layers, the action
        mean and ``log_std``) stop requiring gradients, so the optimizer leaves them as they
        are, until the first rollout that ends past ``steps``.
        """

        def __init__(self, steps: int) -> None:
            super().__init__()
            self.steps = int(steps)

        def _actor(self) -> list[Any]:
            policy = self.model.policy
            params = [*policy.mlp_extractor.policy_net.parameters()]
            params += [*policy.action_net.parameters()]
            return [*params, policy.log_std] if hasattr(policy, "log_std") else params

        def _update(self) -> None:
            train_actor = self.model.num_timesteps > self.steps  # this rollout ends past it
            for param in self._actor():
                param.requires_grad_(train_actor)

        def _on_training_start(self) -> None:
            self._update()

        def _on_rollout_end(self) -> None:
            self._update()  # before this rollout's update

        def _on_step(self) -> bool:
            return True

    if cfg.get("critic_warmup"):
        callbacks.append(CriticWarmupCallback(cfg["critic_warmup"]))

    class HistoryEvalCallback(cb.EvalCallback):
        """SB3's EvalCallback that keeps the history across resumes and mirrors it to CSV.

        Each evaluation also records, per episode, the step means of the
        :data:`~agents.run.EVAL_CURVE_METRICS` ``info`` values (speed, power), so the curve
        says when a policy first reached a given speed.
        """

        def _init_callback(self) -> None:
            with warnings.catch_warnings():
                # SubprocVecEnv for training vs DummyVecEnv for evaluation is intended.
                warnings.filterwarnings("ignore", message="Training and eval env are not of")
                super()._init_callback()
            prior = load_eval_history(run.evaluations_npz, max_timesteps=start_timesteps)
            self.evaluations_timesteps = prior["timesteps"]
            self.evaluations_results = prior["results"]
            self.evaluations_length = prior["ep_lengths"]
            self.evaluations_successes = prior["successes"]
            self.evaluations_metrics = {
                k: prior["metrics"].get(k, [[math.nan] * len(r) for r in prior["results"]])
                for k in EVAL_CURVE_METRICS
            }
            self._episode_steps: dict[int, dict[str, list[float]]] = {}
            self._episode_means: list[dict[str, float]] = []
            if prior["timesteps"]:
                self.best_mean_reward = max(float(np.mean(r)) for r in prior["results"])
            write_eval_history(run, self)

        def _log_success_callback(self, locals_: dict[str, Any], globals_: dict[str, Any]) -> None:
            super()._log_success_callback(locals_, globals_)
            steps = self._episode_steps.setdefault(int(locals_["i"]), {})
            for key in EVAL_CURVE_METRICS:
                value = locals_["info"].get(key)
                steps.setdefault(key, []).append(math.nan if value is None else float(value))
            if locals_["done"]:
                self._episode_means.append(step_means(self._episode_steps.pop(int(locals_["i"]))))

        def _on_step(self) -> bool:
            before = len(self.evaluations_timesteps)
            if self.eval_freq > 0 and self.n_calls % self.eval_freq == 0:  # an evaluation now
                self._episode_steps, self._episode_means = {}, []
            result = super()._on_step()
            if len(self.evaluations_timesteps) > before:
                for key in EVAL_CURVE_METRICS:
                    values = [m[key] for m in self._episode_means] or [math.nan]
                    self.evaluations_metrics[key].append(values)
                write_eval_history(run, self)
                if on_eval is not None:
                    returns = [float(x) for x in self.evaluations_results[-1]]
                    if on_eval(int(self.num_timesteps), returns) is False:
                        run_state.update(stopped_by="on_eval", num_timesteps=self.num_timesteps)
                        return False
            return result

    class StopOnSignalCallback(cb.BaseCallback):
        """Saves a checkpoint and ends training when a stop signal has arrived."""

        def _on_step(self) -> bool:
            if not stop.requested:
                return True
            ckpt = run.checkpoint_paths(self.num_timesteps)
            ckpt.model.parent.mkdir(parents=True, exist_ok=True)
            replay = ckpt.replay_buffer if cfg["algo"] in OFF_POLICY else None
            save_model(self.model, ckpt.model, ckpt.vecnormalize, replay)
            run_state.update(
                status="interrupted",
                num_timesteps=self.num_timesteps,
                latest_checkpoint=str(ckpt.model.relative_to(run.root)),
            )
            return False

    if cfg["checkpoint_freq"] > 0:
        callbacks.append(
            RunCheckpointCallback(
                save_freq=max(1, cfg["checkpoint_freq"] // n_envs),
                save_path=str(run.checkpoints),
                name_prefix=CHECKPOINT_PREFIX,
                save_vecnormalize=True,
                save_replay_buffer=cfg["algo"] in OFF_POLICY,
            )
        )
    if eval_env is not None:
        callbacks.append(
            HistoryEvalCallback(
                eval_env,
                n_eval_episodes=cfg["eval_episodes"],
                eval_freq=max(1, cfg["eval_freq"] // n_envs),
                log_path=str(run.root),
                deterministic=True,
                verbose=0,
            )
        )
    callbacks.append(StopOnSignalCallback())
    return callbacks
