"""``snake train``: train a stable-baselines3 agent into a run folder, or resume one.

A run folder holds the resolved config, the command, the model and VecNormalize stats,
periodic checkpoints, TensorBoard logs, the evaluation history and a learning curve. SIGINT
or SIGTERM during training saves a checkpoint and stops cleanly (exit code 130); ``snake
train --resume RUN_DIR`` continues from the newest saved model with the same timestep
counter, optimizer state, normalization statistics and TensorBoard run.
"""

from __future__ import annotations

import csv
import datetime as _dt
import platform
import shlex
import signal
import sys
import time
import warnings
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from types import FrameType
from typing import Any

import numpy as np

from agents.config import algo_class, build_algo_kwargs, dump_config, vecnormalize_kwargs
from agents.envs import EnvFactory, check_env, make_vec_env
from agents.errors import ConfigError, SnakeCLIError
from agents.run import CHECKPOINT_PREFIX, Checkpoint, RunDir

#: Exit code of a run stopped by SIGINT/SIGTERM after saving a checkpoint.
EXIT_INTERRUPTED = 130

#: Offset added to the seed for the evaluation environment (so it sees other episodes).
EVAL_SEED_OFFSET = 10_000

_OFF_POLICY = ("SAC", "TD3", "DDPG")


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
        """Install the handler for SIGINT and SIGTERM, restoring the previous ones after."""
        previous = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}
        for sig in previous:
            signal.signal(sig, self._handle)
        try:
            yield self
        finally:
            for sig, handler in previous.items():
                signal.signal(sig, handler)


def _now() -> str:
    return _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")


def _versions() -> dict[str, str]:
    import gymnasium
    import stable_baselines3
    import torch

    return {
        "python": platform.python_version(),
        "stable_baselines3": stable_baselines3.__version__,
        "torch": torch.__version__,
        "gymnasium": gymnasium.__version__,
    }


def progress_bar_available() -> bool:
    """True if SB3's progress bar can be shown (needs tqdm and rich)."""
    try:
        import rich  # noqa: F401
        import tqdm  # noqa: F401
    except ImportError:
        return False
    return True


def _callbacks_module() -> Any:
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


class _RunState:
    """Keeps ``state.json`` current during one training session."""

    def __init__(self, run: RunDir, state: dict[str, Any]) -> None:
        self.run = run
        self.state = state
        self.session_start = time.monotonic()
        self.wall_before = float(state.get("wall_time_s", 0.0))

    def update(self, **fields: Any) -> None:
        self.state.update(fields)
        self.state["wall_time_s"] = round(
            self.wall_before + time.monotonic() - self.session_start, 3
        )
        self.state["updated"] = _now()
        self.run.write_state(self.state)


def _make_callbacks(
    cfg: Mapping[str, Any],
    run: RunDir,
    run_state: _RunState,
    stop: StopRequest,
    eval_env: Any,
    start_timesteps: int,
) -> list[Any]:
    cb = _callbacks_module()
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

    class HistoryEvalCallback(cb.EvalCallback):
        """SB3's EvalCallback that keeps the history across resumes and mirrors it to CSV."""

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
            if prior["timesteps"]:
                self.best_mean_reward = max(float(np.mean(r)) for r in prior["results"])
            write_eval_history(run, self)

        def _on_step(self) -> bool:
            before = len(self.evaluations_timesteps)
            result = super()._on_step()
            if len(self.evaluations_timesteps) > before:
                write_eval_history(run, self)
            return result

    class StopOnSignalCallback(cb.BaseCallback):
        """Saves a checkpoint and ends training when a stop signal has arrived."""

        def _on_step(self) -> bool:
            if not stop.requested:
                return True
            ckpt = run.checkpoint_paths(self.num_timesteps)
            ckpt.model.parent.mkdir(parents=True, exist_ok=True)
            replay = ckpt.replay_buffer if cfg["algo"] in _OFF_POLICY else None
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
                save_replay_buffer=cfg["algo"] in _OFF_POLICY,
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


def load_eval_history(path: Path, max_timesteps: int | None = None) -> dict[str, list[Any]]:
    """Read an ``evaluations.npz``; keep entries up to ``max_timesteps`` if given.

    Args:
        path: The ``evaluations.npz`` written by ``EvalCallback``.
        max_timesteps: Drop evaluations made after this timestep (they belong to a part of the
            run that a resume from an older checkpoint discards).

    Returns:
        Lists ``timesteps``, ``results``, ``ep_lengths`` and ``successes`` (may be empty).
    """
    empty: dict[str, list[Any]] = {
        "timesteps": [],
        "results": [],
        "ep_lengths": [],
        "successes": [],
    }
    if not path.is_file():
        return empty
    with np.load(path) as data:
        timesteps = [int(t) for t in data["timesteps"]]
        keep = [i for i, t in enumerate(timesteps) if max_timesteps is None or t <= max_timesteps]
        out = {
            "timesteps": [timesteps[i] for i in keep],
            "results": [[float(x) for x in data["results"][i]] for i in keep],
            "ep_lengths": [[int(x) for x in data["ep_lengths"][i]] for i in keep],
            "successes": [],
        }
        if "successes" in data and len(data["successes"]) == len(timesteps):
            out["successes"] = [[bool(x) for x in data["successes"][i]] for i in keep]
    return out


def write_eval_history(run: RunDir, callback: Any) -> None:
    """Write the callback's evaluation history to ``evaluations.npz`` and ``evaluations.csv``."""
    timesteps = callback.evaluations_timesteps
    results = callback.evaluations_results
    lengths = callback.evaluations_length
    successes = callback.evaluations_successes
    has_success = len(successes) == len(timesteps) and len(timesteps) > 0
    extra = {"successes": successes} if has_success else {}
    np.savez(run.evaluations_npz, timesteps=timesteps, results=results, ep_lengths=lengths, **extra)
    header = [
        "timesteps",
        "mean_return",
        "std_return",
        "min_return",
        "max_return",
        "mean_ep_length",
    ]
    if has_success:
        header.append("success_rate")
    with run.evaluations_csv.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        for i, step in enumerate(timesteps):
            returns = np.asarray(results[i], dtype=float)
            row: list[Any] = [
                step,
                f"{returns.mean():.6g}",
                f"{returns.std():.6g}",
                f"{returns.min():.6g}",
                f"{returns.max():.6g}",
                f"{np.mean(lengths[i]):.6g}",
            ]
            if has_success:
                row.append(f"{np.mean(successes[i]):.6g}")
            writer.writerow(row)


def _make_eval_env(cfg: Mapping[str, Any], seed: int | None) -> Any:
    if cfg["eval_freq"] <= 0:
        return None
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    env = DummyVecEnv([EnvFactory(cfg["env_id"], dict(cfg["env_kwargs"]))])
    if seed is not None:
        env.seed(seed + EVAL_SEED_OFFSET)
    norm = vecnormalize_kwargs(cfg)
    if norm is not None:
        env = VecNormalize(env, training=False, **{**norm, "norm_reward": False})
    return env


def _learn(
    model: Any,
    cfg: Mapping[str, Any],
    run: RunDir,
    run_state: _RunState,
    stop: StopRequest,
    target: int,
    resumed: bool,
    progress: bool,
) -> int:
    """Run ``model.learn`` up to ``target`` timesteps; save; return the exit code."""
    eval_env = _make_eval_env(cfg, cfg["seed"])
    start = int(model.num_timesteps)
    callbacks = _make_callbacks(cfg, run, run_state, stop, eval_env, start)
    cb = _callbacks_module()
    tb_log_name = run_state.state["tb_log_name"]
    run_state.update(status="running", total_timesteps=target)
    t0 = time.monotonic()
    try:
        if not stop.requested:
            model.learn(
                total_timesteps=target - start,
                callback=cb.CallbackList(callbacks),
                reset_num_timesteps=not resumed,
                tb_log_name=tb_log_name,
                progress_bar=progress,
            )
    finally:
        if eval_env is not None:
            eval_env.close()
    elapsed = time.monotonic() - t0
    steps = int(model.num_timesteps)
    replay = run.replay_buffer if cfg["algo"] in _OFF_POLICY else None
    save_model(model, run.model, run.vecnormalize, replay)
    if stop.requested:
        run_state.update(status="interrupted", num_timesteps=steps, model_num_timesteps=steps)
    else:
        run_state.update(status="completed", num_timesteps=steps, model_num_timesteps=steps)
    model.get_env().close()

    from agents.report import plot_learning_curve

    plot_learning_curve(run)
    rate = (steps - start) / elapsed if elapsed > 0 else float("nan")
    print(
        f"snake train: {steps - start} timesteps in {elapsed:.1f} s ({rate:.0f} steps/s); "
        f"total {steps}/{target}; model: {run.model}"
    )
    if stop.requested:
        print(
            f"snake train: stopped early at {steps} timesteps; continue with: "
            f"snake train --resume {shlex.quote(str(run.root))}"
        )
        return EXIT_INTERRUPTED
    return 0


def _set_threads(cfg: Mapping[str, Any]) -> None:
    if cfg.get("torch_threads"):
        import torch

        torch.set_num_threads(int(cfg["torch_threads"]))


def _wrap_normalize(venv: Any, cfg: Mapping[str, Any], stats: Path | None) -> Any:
    from stable_baselines3.common.vec_env import VecNormalize

    norm = vecnormalize_kwargs(cfg)
    if norm is None:
        return venv
    if stats is not None:
        venv = VecNormalize.load(str(stats), venv)
        venv.training = True
        return venv
    return VecNormalize(venv, **norm)


def train(
    cfg: dict[str, Any],
    run_dir: Path,
    command: Sequence[str],
    *,
    overwrite: bool = False,
    progress: bool = True,
    verbose: int = 0,
) -> int:
    """Start a new training run.

    Args:
        cfg: A resolved config (see :func:`agents.config.validate_config`).
        run_dir: The run folder to create.
        command: The command line, written to ``command.txt``.
        overwrite: Delete a previous run's artifacts in ``run_dir`` first.
        progress: Show the progress bar.
        verbose: stable-baselines3 verbosity (0 quiet, 1 logs).

    Returns:
        0 when training finished, 130 when it was stopped by a signal after saving.
    """
    run = RunDir(run_dir)
    if run.root.exists() and not run.root.is_dir():
        raise SnakeCLIError(f"--run-dir {run.root} exists and is not a folder")
    if run.has_run():
        if not overwrite:
            raise SnakeCLIError(
                f"{run.root} already holds a run; continue it with 'snake train --resume "
                f"{run.root}' or start over with --overwrite"
            )
    cls = algo_class(cfg["algo"])
    _, action_space = check_env(cfg["env_id"], cfg["env_kwargs"])
    algo_kwargs = build_algo_kwargs(cfg, int(np.prod(action_space.shape)))

    stop = StopRequest()
    with stop.installed():
        if overwrite and run.has_run():
            run.clear()
        _set_threads(cfg)
        venv = make_vec_env(cfg["env_id"], cfg["env_kwargs"], cfg["n_envs"], run.monitor)
        try:
            venv = _wrap_normalize(venv, cfg, None)
            model = cls(
                cfg["policy"],
                venv,
                seed=cfg["seed"],
                device=cfg["device"],
                verbose=verbose,
                tensorboard_log=str(run.tb),
                **algo_kwargs,
            )
        except (TypeError, ValueError, AssertionError) as exc:
            venv.close()
            raise ConfigError(f"{cfg['algo']} rejected algo_kwargs: {exc}") from None
        run.config.write_text(dump_config(cfg), encoding="utf-8")
        run.command.write_text(shlex.join(command) + "\n", encoding="utf-8")
        state = {
            "algo": cfg["algo"],
            "env_id": cfg["env_id"],
            "tb_log_name": cfg["algo"],
            "num_timesteps": 0,
            "model_num_timesteps": None,
            "created": _now(),
            "versions": _versions(),
        }
        run_state = _RunState(run, state)
        print(
            f"snake train: {cfg['algo']} on {cfg['env_id']} {cfg['env_kwargs']}, "
            f"{cfg['total_timesteps']} timesteps, {cfg['n_envs']} env(s), seed {cfg['seed']}; "
            f"run dir {run.root}"
        )
        return _learn(model, cfg, run, run_state, stop, cfg["total_timesteps"], False, progress)


def resume(
    run_dir: Path,
    command: Sequence[str],
    *,
    timesteps: int | None = None,
    progress: bool = True,
    verbose: int = 0,
) -> int:
    """Continue a run from its newest saved model (final model or latest checkpoint).

    Args:
        run_dir: The run folder.
        command: The command line, appended to ``command.txt``.
        timesteps: New total timestep target (default: the config's ``total_timesteps``).
        progress: Show the progress bar.
        verbose: stable-baselines3 verbosity.

    Returns:
        0 when training finished, 130 when it was stopped by a signal after saving.
    """
    run = RunDir(run_dir).require()
    cfg = run.load_config()
    state = run.read_state()
    if not state:
        raise SnakeCLIError(f"{run.root}: no readable state.json, cannot resume")
    latest = run.latest()
    if latest is None:
        raise SnakeCLIError(f"{run.root}: no saved model or checkpoint to resume from")
    target = cfg["total_timesteps"] if timesteps is None else timesteps
    if latest.num_timesteps >= target:
        raise SnakeCLIError(
            f"{run.root} already has {latest.num_timesteps} of {target} timesteps; "
            f"pass --timesteps N with N > {latest.num_timesteps} to train longer"
        )
    if vecnormalize_kwargs(cfg) is not None and latest.vecnormalize is None:
        raise SnakeCLIError(f"{latest.model}: VecNormalize statistics are missing, cannot resume")
    cls = algo_class(cfg["algo"])
    check_env(cfg["env_id"], cfg["env_kwargs"])

    stop = StopRequest()
    with stop.installed():
        cfg["total_timesteps"] = target
        run.config.write_text(dump_config(cfg), encoding="utf-8")
        with run.command.open("a", encoding="utf-8") as handle:
            handle.write(shlex.join(command) + "\n")
        _set_threads(cfg)
        venv = make_vec_env(
            cfg["env_id"], cfg["env_kwargs"], cfg["n_envs"], run.monitor, monitor_append=True
        )
        venv = _wrap_normalize(venv, cfg, latest.vecnormalize)
        model = _load_for_resume(cls, latest, venv, cfg, run)
        if cfg["seed"] is not None:
            model.set_random_seed(cfg["seed"] + latest.num_timesteps)
        run_state = _RunState(run, state)
        run_state.update(
            resumed_from=str(latest.model.relative_to(run.root)),
            num_timesteps=latest.num_timesteps,
        )
        print(
            f"snake train: resuming {run.root} from {latest.model.name} at "
            f"{latest.num_timesteps} timesteps, target {target}"
        )
        return _learn(model, cfg, run, run_state, stop, target, True, progress)


def _load_for_resume(
    cls: type, latest: Checkpoint, venv: Any, cfg: Mapping[str, Any], run: RunDir
) -> Any:
    model = cls.load(
        str(latest.model),
        env=venv,
        device=cfg["device"],
        tensorboard_log=str(run.tb),
    )
    if latest.replay_buffer is not None and hasattr(model, "load_replay_buffer"):
        model.load_replay_buffer(str(latest.replay_buffer))
    if int(model.num_timesteps) != latest.num_timesteps:
        raise SnakeCLIError(
            f"{latest.model}: holds {model.num_timesteps} timesteps, "
            f"expected {latest.num_timesteps}"
        )
    return model
