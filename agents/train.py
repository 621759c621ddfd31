"""``snake train``: train a stable-baselines3 agent into a run folder, or resume one.

A run folder holds the resolved config, the command, the model and VecNormalize stats,
periodic checkpoints, TensorBoard logs, the evaluation history and a learning curve. SIGINT
or SIGTERM during training saves a checkpoint and stops cleanly (exit code 130); ``snake
train --resume RUN_DIR`` continues from the newest saved model with the same timestep
counter, optimizer state, normalization statistics and TensorBoard run.
"""

from __future__ import annotations

import argparse
import json
import platform
import shlex
import sys
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from agents.arguments import apply_overrides, load_cfg, nonnegative_int, positive_int
from agents.callbacks import (
    OFF_POLICY,
    EvalHook,
    RunState,
    StopRequest,
    make_callbacks,
    save_model,
    sb3_callbacks,
    utc_now,
)
from agents.config import (
    algo_class,
    build_algo_kwargs,
    dump_config,
    evaluation_env_kwargs,
    resolve_init_action,
    resolve_init_std,
    vecnormalize_kwargs,
)
from agents.envs import check_env, make_vec_env
from agents.errors import ConfigError, SnakeCLIError
from agents.plots import plot_learning_curve
from agents.run import Checkpoint, RunDir, resolve_init_model
from agents.seeds import first_eval_seed

#: Exit code of a run stopped by SIGINT/SIGTERM after saving a checkpoint.
EXIT_INTERRUPTED = 130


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


def _make_eval_env(cfg: Mapping[str, Any], seed: int | None) -> Any:
    if cfg["eval_freq"] <= 0:
        return None
    from stable_baselines3.common.vec_env import VecNormalize

    env = make_vec_env(cfg["env_id"], evaluation_env_kwargs(cfg), 1, vec_env="dummy")
    if seed is not None:
        env.seed(first_eval_seed(seed))
    norm = vecnormalize_kwargs(cfg)
    if norm is not None:
        env = VecNormalize(env, training=False, **{**norm, "norm_reward": False})
    return env


def _learn(
    model: Any,
    cfg: Mapping[str, Any],
    run: RunDir,
    run_state: RunState,
    stop: StopRequest,
    target: int,
    resumed: bool,
    progress: bool,
    on_eval: EvalHook | None = None,
) -> int:
    """Run ``model.learn`` up to ``target`` timesteps; save; return the exit code."""
    eval_env = _make_eval_env(cfg, cfg["seed"])
    start = int(model.num_timesteps)
    callbacks = make_callbacks(cfg, run, run_state, stop, eval_env, start, on_eval)
    cb = sb3_callbacks()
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
    replay = run.replay_buffer if cfg["algo"] in OFF_POLICY else None
    save_model(model, run.model, run.vecnormalize, replay)
    if stop.requested:
        run_state.update(status="interrupted", num_timesteps=steps, model_num_timesteps=steps)
    else:
        run_state.update(status="completed", num_timesteps=steps, model_num_timesteps=steps)
    model.get_env().close()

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


def wrap_normalize(venv: Any, cfg: Mapping[str, Any], stats: Path | None) -> Any:
    """``venv`` wrapped in SB3's ``VecNormalize`` as ``cfg`` asks (as training wraps it).

    Args:
        venv: the vectorized env.
        cfg: a run config (its ``normalize`` settings, :func:`agents.config.vecnormalize_kwargs`).
        stats: a saved ``vecnormalize.pkl`` to continue from (training mode), or ``None``.

    Returns:
        ``venv`` itself when the config does not normalize, else the wrapped env.
    """
    from stable_baselines3.common.vec_env import VecNormalize

    norm = vecnormalize_kwargs(cfg)
    if norm is None:
        return venv
    if stats is not None:
        venv = VecNormalize.load(str(stats), venv)
        venv.training = True
        return venv
    return VecNormalize(venv, **norm)


def apply_init_action(model: Any, action: np.ndarray) -> None:
    """Make a freshly built policy's deterministic action ``action`` (a warm start).

    The last layer of the policy's action mean gets ``action`` as its bias (through ``atanh``
    when the policy squashes its output, as SAC, TD3 and DDPG do). That layer's weights are
    small: PPO and A2C initialise them orthogonally with gain 0.01, and for SAC, TD3 and DDPG
    they are scaled to 1 % here, so the mean action is ``action`` up to ~1 % whatever the
    observation, and exploration is centred on it. Training then changes the layer like any
    other. Used on new runs only; a resumed run keeps its weights.

    Args:
        model: A stable-baselines3 model just constructed.
        action: The action, inside the action space.
    """
    import torch

    policy = model.policy
    squash = bool(getattr(policy, "squash_output", False))
    if hasattr(policy, "action_net"):  # PPO, A2C
        layer = policy.action_net
    else:  # SAC: actor.mu is a Linear; TD3/DDPG: a Sequential ending in Linear, Tanh
        mu = model.actor.mu
        layer = (
            mu
            if isinstance(mu, torch.nn.Linear)
            else [m for m in mu.modules() if isinstance(m, torch.nn.Linear)][-1]
        )
        squash = True
        with torch.no_grad():
            layer.weight.mul_(0.01)
    target = action  # PPO and A2C act in the Box itself
    if squash:  # the policy acts in tanh's [-1, 1], which SB3 rescales to the Box
        target = np.arctanh(np.clip(model.policy.scale_action(action), -0.999, 0.999))
    with torch.no_grad():
        layer.bias.copy_(torch.as_tensor(target, dtype=layer.bias.dtype))
    target_actor = getattr(model, "actor_target", None)
    if target_actor is not None:
        target_actor.load_state_dict(model.actor.state_dict())


def apply_init_std(model: Any, std: np.ndarray) -> None:
    """Give a freshly built PPO or A2C policy the exploration std ``std`` per action dimension.

    The diagonal Gaussian's ``log_std`` parameter becomes ``log(std)``; training then changes
    it like any other. An action dimension whose effect the body integrates slowly (a turn)
    can so explore wider than one whose noise only costs speed (an amplitude), which one
    ``log_std_init`` for all cannot. Used on new runs only.

    Args:
        model: A PPO or A2C model just constructed (``use_sde`` off).
        std: The std per action dimension, > 0.
    """
    import torch

    log_std = model.policy.log_std
    with torch.no_grad():
        log_std.copy_(torch.as_tensor(np.log(std), dtype=log_std.dtype))


def _mirror_policy(cfg: Mapping[str, Any], venv: Any, algo_kwargs: dict[str, Any]) -> type:
    """The mirror-symmetric policy class for ``mirror: true``, its signs put in ``algo_kwargs``.

    The signs come from the env (:meth:`snake_env.env.SnakeEnv.mirror_signs`); the
    ``VecNormalize`` statistics become mirror-symmetric too (:func:`agents.mirror.use_mirror`).
    """
    import gymnasium as gym

    from agents.mirror import MirrorPolicy, use_mirror

    env = gym.make(cfg["env_id"], **cfg["env_kwargs"])
    try:
        obs_signs, action_signs = env.unwrapped.mirror_signs()
    except (AttributeError, ValueError) as exc:
        raise ConfigError(f"mirror: {cfg['env_id']} {cfg['env_kwargs']}: {exc}") from None
    finally:
        env.close()
    use_mirror(venv, obs_signs)
    kwargs = dict(algo_kwargs.get("policy_kwargs") or {})
    kwargs.update(obs_signs=obs_signs.tolist(), action_signs=action_signs.tolist())
    algo_kwargs["policy_kwargs"] = kwargs
    return MirrorPolicy


def _load_weights(model: Any, source: Checkpoint, cfg: Mapping[str, Any], venv: Any) -> None:
    """Give a freshly built ``model`` the policy (and optimizer) weights of ``source``."""
    try:
        model.set_parameters(str(source.model), exact_match=True, device=cfg["device"])
    except (RuntimeError, ValueError, KeyError) as exc:
        venv.close()
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise ConfigError(
            f"init_model: {source.model} does not fit {cfg['algo']} {cfg['policy']} with "
            f"this config's policy_kwargs: {first}"
        ) from None


def train(
    cfg: dict[str, Any],
    run_dir: Path,
    command: Sequence[str],
    *,
    overwrite: bool = False,
    progress: bool = True,
    verbose: int = 0,
    on_eval: EvalHook | None = None,
) -> int:
    """Start a new training run.

    Args:
        cfg: A resolved config (see :func:`agents.config.validate_config`).
        run_dir: The run folder to create.
        command: The command line, written to ``command.txt``.
        overwrite: Delete a previous run's artifacts in ``run_dir`` first.
        progress: Show the progress bar.
        verbose: stable-baselines3 verbosity (0 quiet, 1 logs).
        on_eval: Called after every periodic evaluation; ``False`` ends training there
            (see :data:`agents.callbacks.EvalHook`).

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
    init_action = resolve_init_action(cfg, action_space)
    init_std = resolve_init_std(cfg, action_space)
    source = resolve_init_model(cfg)
    if source is not None and vecnormalize_kwargs(cfg) is not None and source.vecnormalize is None:
        raise ConfigError(
            f"init_model: {source.model} has no vecnormalize.pkl beside it, and this config "
            "normalizes (the policy was trained on normalized observations)"
        )

    stop = StopRequest()
    with stop.installed():
        if overwrite and run.has_run():
            run.clear()
        _set_threads(cfg)
        venv = make_vec_env(
            cfg["env_id"], cfg["env_kwargs"], cfg["n_envs"], run.monitor, vec_env=cfg["vec_env"]
        )
        try:
            venv = wrap_normalize(venv, cfg, None if source is None else source.vecnormalize)
            policy = cfg["policy"]
            if cfg["mirror"]:
                policy = _mirror_policy(cfg, venv, algo_kwargs)
            model = cls(
                policy,
                venv,
                seed=cfg["seed"],
                device=cfg["device"],
                verbose=verbose,
                tensorboard_log=str(run.tb),
                **algo_kwargs,
            )
        except ConfigError:
            venv.close()
            raise
        except (TypeError, ValueError, AssertionError) as exc:
            venv.close()
            raise ConfigError(f"{cfg['algo']} rejected algo_kwargs: {exc}") from None
        if init_action is not None:
            apply_init_action(model, init_action)
        if init_std is not None:
            apply_init_std(model, init_std)
        if source is not None:
            _load_weights(model, source, cfg, venv)
        run.config.write_text(dump_config(cfg), encoding="utf-8")
        run.command.write_text(shlex.join(command) + "\n", encoding="utf-8")
        state = {
            "algo": cfg["algo"],
            "env_id": cfg["env_id"],
            "tb_log_name": cfg["algo"],
            "num_timesteps": 0,
            "model_num_timesteps": None,
            "created": utc_now(),
            "versions": _versions(),
        }
        if source is not None:
            state["init_model"] = str(source.model)
        run_state = RunState(run, state)
        print(
            f"snake train: {cfg['algo']} on {cfg['env_id']} {cfg['env_kwargs']}, "
            f"{cfg['total_timesteps']} timesteps, {cfg['n_envs']} env(s), seed {cfg['seed']}; "
            f"run dir {run.root}"
        )
        return _learn(
            model, cfg, run, run_state, stop, cfg["total_timesteps"], False, progress, on_eval
        )


def resume(
    run_dir: Path,
    command: Sequence[str],
    *,
    timesteps: int | None = None,
    progress: bool = True,
    verbose: int = 0,
    on_eval: EvalHook | None = None,
) -> int:
    """Continue a run from its newest saved model (final model or latest checkpoint).

    The saved model, replay buffer and VecNormalize statistics are pickles, which run code as
    they load: resume only run folders you made or trust.

    Args:
        run_dir: The run folder.
        command: The command line, appended to ``command.txt``.
        timesteps: New total timestep target (default: the config's ``total_timesteps``).
        progress: Show the progress bar.
        verbose: stable-baselines3 verbosity.
        on_eval: As for :func:`train`.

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
            cfg["env_id"],
            cfg["env_kwargs"],
            cfg["n_envs"],
            run.monitor,
            monitor_append=True,
            vec_env=cfg["vec_env"],
        )
        venv = wrap_normalize(venv, cfg, latest.vecnormalize)
        model = _load_for_resume(cls, latest, venv, cfg, run)
        if cfg["seed"] is not None:
            model.set_random_seed(cfg["seed"] + latest.num_timesteps)
        run_state = RunState(run, state)
        run_state.update(
            resumed_from=str(latest.model.relative_to(run.root)),
            num_timesteps=latest.num_timesteps,
        )
        print(
            f"snake train: resuming {run.root} from {latest.model.name} at "
            f"{latest.num_timesteps} timesteps, target {target}"
        )
        return _learn(model, cfg, run, run_state, stop, target, True, progress, on_eval)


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


# -- the snake train command ----------------------------------------------------------------------
def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``snake train`` to the ``snake`` command's subparsers ``sub``."""
    parser = sub.add_parser(
        "train",
        help="train an agent from a YAML config into a run folder, or resume a run",
        description=(
            "Train a stable-baselines3 agent. Writes RUN_DIR/config.yaml (resolved config), "
            "command.txt, model.zip, vecnormalize.pkl, checkpoints/, tb/ (TensorBoard), "
            "evaluations.npz/.csv and learning_curve.png. SIGINT/SIGTERM saves a checkpoint "
            "and exits with code 130; continue with 'snake train --resume RUN_DIR'."
        ),
    )
    parser.add_argument(
        "config",
        nargs="?",
        type=Path,
        help="YAML config (default: the embedded configs/forward_ppo.yaml)",
    )
    parser.add_argument(
        "--run-dir", type=Path, help="run folder (default: runs/<config file stem>)"
    )
    parser.add_argument(
        "--resume",
        type=Path,
        metavar="RUN_DIR",
        help="continue this run from its newest model or checkpoint (same timestep counter, "
        "optimizer state, VecNormalize stats and TensorBoard run)",
    )
    parser.add_argument(
        "--timesteps",
        type=positive_int,
        metavar="N",
        help="total timesteps (overrides total_timesteps; with --resume: the new total)",
    )
    parser.add_argument("--seed", type=nonnegative_int, help="random seed (overrides seed)")
    parser.add_argument(
        "--n-envs", type=positive_int, metavar="K", help="parallel environments (overrides n_envs)"
    )
    parser.add_argument(
        "--init-action",
        metavar="GAIT",
        help="start the policy at the tuned_action of this snake baseline JSON, or 'none' for "
        "stable-baselines3's initialisation (overrides init_action)",
    )
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        dest="settings",
        metavar="KEY=VALUE",
        help="set a config key (dotted, e.g. algo_kwargs.learning_rate=3e-4 or "
        "env_kwargs.shape=bezier; the value is YAML); repeatable, applied after CONFIG",
    )
    parser.add_argument(
        "--overwrite",
        action="store_true",
        help="delete the artifacts of a previous run in RUN_DIR and start over",
    )
    parser.add_argument(
        "--no-progress",
        action="store_true",
        help="no progress bar (it is also off when stdout is not a terminal)",
    )
    parser.add_argument(
        "-v", "--verbose", action="store_true", help="print stable-baselines3 training logs"
    )
    parser.set_defaults(run=run_command)
    return parser


def run_command(args: argparse.Namespace, command: Sequence[str]) -> int:
    """Run ``snake train`` with the parsed ``args`` (``command``: the command line)."""
    progress = not args.no_progress and sys.stdout.isatty()
    if progress and not progress_bar_available():
        progress = False
    verbose = 1 if args.verbose else 0
    if args.resume is not None:
        for flag, value in (
            ("CONFIG", args.config),
            ("--run-dir", args.run_dir),
            ("--seed", args.seed),
            ("--n-envs", args.n_envs),
            ("--init-action", args.init_action),
            ("--set", args.settings or None),
            ("--overwrite", args.overwrite or None),
        ):
            if value is not None:
                raise SnakeCLIError(
                    f"--resume continues a run with its saved config; {flag} cannot be given"
                )
        return resume(
            args.resume, command, timesteps=args.timesteps, progress=progress, verbose=verbose
        )
    settings = list(args.settings or [])
    if args.init_action is not None:  # applied with the --set values, so that together with
        # --set init_model=RUN, --init-action none is one consistent start, not a conflict
        none = args.init_action.strip().lower() == "none"
        settings.insert(0, f"init_action={'null' if none else json.dumps(args.init_action)}")
    cfg, name = load_cfg(args.config, settings)
    cfg = apply_overrides(cfg, total_timesteps=args.timesteps, seed=args.seed, n_envs=args.n_envs)
    run_dir = args.run_dir if args.run_dir is not None else Path("runs") / name
    return train(
        cfg, run_dir, command, overwrite=args.overwrite, progress=progress, verbose=verbose
    )
