"""``snake evaluate``: deterministic episodes of a trained policy, metrics, table, JSON, video.

Metrics are computed the same way for a trained policy and for the scripted baseline: each
numeric ``info`` value is averaged over the steps of an episode (NaNs ignored), then over
episodes. ``success_rate`` is the fraction of episodes whose last ``info`` has ``is_success``
true, or ``None`` for tasks that report no success.

A run folder is code: ``model.zip`` and ``vecnormalize.pkl`` are pickles, which run code as they
load. Evaluate only run folders you made or trust.
"""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from agents.arguments import frame_size, nonnegative_int, positive_int
from agents.config import algo_class, evaluation_env_kwargs
from agents.envs import make_env
from agents.episodes import Policy, run_episodes, summarize
from agents.errors import LengthTransferError, SnakeCLIError
from agents.formatting import format_table, write_json
from agents.run import Checkpoint, RunDir
from agents.seeds import first_eval_seed
from agents.video import check_video_path, write_video


def video_fps(env: gym.Env, env_kwargs: Mapping[str, Any]) -> float:
    """Playback rate: the env's ``render_fps`` metadata, else its ``control_hz``, else 30."""
    fps = env.metadata.get("render_fps") or env_kwargs.get("control_hz") or 30
    return float(fps)


def _env_attrs(env_id: str, env_kwargs: Mapping[str, Any], *names: str) -> tuple[Any, ...]:
    """Attributes of one env built with ``env_kwargs`` (None where it has none)."""
    env = make_env(env_id, env_kwargs)
    try:
        return tuple(getattr(env.unwrapped, name, None) for name in names)
    finally:
        env.close()


def eval_env_kwargs(
    cfg: Mapping[str, Any], n_segments: int | None, shape: str | None
) -> dict[str, Any]:
    """The training env kwargs with ``eval_env_kwargs`` and ``--n-segments`` / ``--shape`` applied.

    For another snake length the env gets ``fixed_obs_segments`` equal to the trained number
    of segments, so the observation keeps the size the policy was trained on.

    Raises:
        LengthTransferError: The action space changes with the length (joint space).
    """
    kwargs = evaluation_env_kwargs(cfg)
    if shape is not None:
        kwargs["shape"] = shape
    if n_segments is not None:
        trained = cfg["env_kwargs"].get("n_segments")
        if trained is None:
            (trained,) = _env_attrs(cfg["env_id"], cfg["env_kwargs"], "n_segments")
        if trained is None:
            raise SnakeCLIError(
                f"--n-segments: {cfg['env_id']} does not tell its number of segments"
            )
        trained = int(trained)
        if n_segments != trained:
            # whether the action depends on the length is the family's business: compare
            action, family = _env_attrs(cfg["env_id"], kwargs, "action_space", "shape")
            (other,) = _env_attrs(
                cfg["env_id"], {**kwargs, "n_segments": n_segments}, "action_space"
            )
            if action.shape != other.shape:
                raise LengthTransferError(
                    f"--n-segments cannot be used with shape {family!r}: its action has "
                    f"{action.shape[0]} entries at {trained} segments and {other.shape[0]} at "
                    f"{n_segments}, so the policy cannot drive another length"
                )
            kwargs["n_segments"] = n_segments
            kwargs["fixed_obs_segments"] = trained
    return kwargs


def _check_spaces(env: gym.Env, model: Any, env_kwargs: Mapping[str, Any]) -> None:
    for what, env_space, model_space in (
        ("observation", env.observation_space, model.observation_space),
        ("action", env.action_space, model.action_space),
    ):
        if env_space.shape != model_space.shape:
            raise SnakeCLIError(
                f"with env_kwargs {dict(env_kwargs)} the {what} space has shape {env_space.shape}, "
                f"but the policy was trained on {model_space.shape}"
            )


def saved_model(run: RunDir, checkpoint: int | None = None) -> Checkpoint:
    """The run's final model, or its checkpoint at ``checkpoint`` timesteps.

    Raises:
        SnakeCLIError: the model is not there (a checkpoint's message lists the saved ones).
    """
    if checkpoint is None:
        if not run.model.is_file():
            raise SnakeCLIError(
                f"{run.root}: no model.zip (has training finished or been stopped?)"
            )
        return Checkpoint(0, run.model, run.vecnormalize, None)
    ckpt = run.checkpoint_paths(checkpoint)
    if not ckpt.model.is_file():
        saved = [c.num_timesteps for c in run.saved_models() if c.model != run.model]
        raise SnakeCLIError(
            f"{run.root}: no checkpoint at {checkpoint} timesteps (saved: {saved or 'none'})"
        )
    return ckpt


def load_model(run: RunDir, cfg: Mapping[str, Any], saved: Checkpoint | None = None) -> Any:
    """Load the run's final ``model.zip`` (or ``saved``'s model) on the CPU.

    ``saved`` comes from :func:`saved_model`. A pickle: load only your own runs.
    """
    path = (saved or saved_model(run)).model
    return algo_class(cfg["algo"]).load(str(path), device="cpu")


def make_policy(run: RunDir, model: Any, env: gym.Env, saved: Checkpoint | None = None) -> Policy:
    """Deterministic policy on raw observations of ``env``.

    If the run has ``vecnormalize.pkl`` (``saved``'s own statistics when given),
    observations are normalized with those statistics, loaded with ``training=False`` and
    ``norm_reward=False`` so evaluation never changes them.
    """
    vec_normalize = None
    stats = saved.vecnormalize if saved is not None else run.vecnormalize
    if stats is not None and stats.is_file():
        from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

        vec_normalize = VecNormalize.load(str(stats), DummyVecEnv([lambda: env]))
        vec_normalize.training = False
        vec_normalize.norm_reward = False

    def policy(obs: np.ndarray) -> np.ndarray:
        if vec_normalize is not None:
            obs = vec_normalize.normalize_obs(obs)
        action, _ = model.predict(obs, deterministic=True)
        return action

    return policy


def evaluate_run(
    run_dir: Path,
    *,
    episodes: int = 5,
    seed: int | None = None,
    n_segments: int | None = None,
    shape: str | None = None,
    video: Path | None = None,
    camera: str | None = None,
    fps: float | None = None,
    size: tuple[int, int] | None = None,
    stride: int = 1,
    checkpoint: int | None = None,
) -> dict[str, Any]:
    """Evaluate a run's final model (or a checkpoint) on deterministic episodes.

    The run's ``model.zip`` and ``vecnormalize.pkl`` are pickles, which run code as they load:
    evaluate only run folders you made or trust.

    Args:
        run_dir: The run folder.
        episodes: Number of episodes.
        seed: Seed of the first episode (default: config seed + 10000, as during training).
        n_segments: Run the policy on a snake with this many segments.
        shape: Override the shape family.
        video: Write the first episode to this ``.gif`` / ``.mp4`` file.
        camera: The video's camera (``"follow"``, ``"top"``, ``"side"``; env default).
        fps: The video's frames per second (default: real time, the env's control rate).
        size: The video's frame size ``(width, height)`` in pixels (default: the env's).
        stride: Keep every ``stride``-th frame of the video (the default fps stays real time).
        checkpoint: Evaluate the checkpoint saved at this many timesteps (with its own
            VecNormalize statistics) instead of the final model.

    Returns:
        The evaluation result (see :func:`summarize`) plus run information.
    """
    if video is not None:
        check_video_path(video)
    if fps is not None and not (math.isfinite(fps) and fps > 0):
        raise SnakeCLIError(f"--fps must be a positive number, got {fps!r}")
    if stride < 1:
        raise SnakeCLIError(f"--stride must be >= 1, got {stride}")
    run = RunDir(run_dir).require()
    cfg = run.load_config()
    kwargs = eval_env_kwargs(cfg, n_segments, shape)
    saved = saved_model(run, checkpoint)
    model = load_model(run, cfg, saved)
    if video is not None:
        kwargs_env = {**kwargs, "render_mode": "rgb_array"}
        if camera is not None:
            kwargs_env["camera"] = camera
        if size is not None:
            kwargs_env["render_width"], kwargs_env["render_height"] = size
    else:
        kwargs_env = kwargs
    env = make_env(cfg["env_id"], kwargs_env)
    try:
        _check_spaces(env, model, kwargs)
        policy = make_policy(run, model, env, saved)
        first_seed = seed if seed is not None else first_eval_seed(cfg["seed"])
        t0 = time.monotonic()
        records, frames = run_episodes(env, policy, episodes, first_seed, video is not None)
        elapsed = time.monotonic() - t0
        result = summarize(records, cfg["env_id"], kwargs)
        result.update(
            {
                "policy": f"{cfg['algo']} {saved.model}",
                "run_dir": str(run.root),
                "algo": cfg["algo"],
                "model_num_timesteps": int(model.num_timesteps),
                "trained_env_kwargs": dict(cfg["env_kwargs"]),
                "first_seed": first_seed,
                "time_s": round(elapsed, 3),
            }
        )
        if video is not None:
            frames = frames[::stride]
            writer = write_video(frames, video, fps or video_fps(env, kwargs) / stride)
            result["video"] = {"path": str(video), "frames": len(frames), "writer": writer}
    finally:
        env.close()
    return result


# -- the snake evaluate command -------------------------------------------------------------------
def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``snake evaluate`` to the ``snake`` command's subparsers ``sub``."""
    parser = sub.add_parser(
        "evaluate",
        help="run deterministic episodes of a trained policy and report metrics",
        description=(
            "Load RUN_DIR/model.zip and RUN_DIR/vecnormalize.pkl (training=False, "
            "norm_reward=False), run deterministic episodes and print a table. Metrics are "
            "per-episode means of the env's info values, then means over episodes. "
            "A run folder is code: model.zip and vecnormalize.pkl are pickles, which run code "
            "as they load; evaluate only run folders you made or trust."
        ),
    )
    parser.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="run folder")
    parser.add_argument(
        "--episodes", type=positive_int, default=5, metavar="K", help="episodes (default 5)"
    )
    parser.add_argument("--json", type=Path, metavar="OUT", help="write the results as JSON")
    parser.add_argument(
        "--video",
        type=Path,
        metavar="OUT",
        help="record the first episode to OUT (.gif with Pillow, .mp4 with imageio-ffmpeg)",
    )
    parser.add_argument(
        "--camera",
        choices=("follow", "top", "side"),
        help="camera of the video (default: the env's, 'follow')",
    )
    parser.add_argument(
        "--fps",
        type=float,
        help="frames per second of the video (default: real time, the env's control rate)",
    )
    parser.add_argument(
        "--size",
        type=frame_size,
        metavar="WxH",
        help="frame size of the video (default: the env's)",
    )
    parser.add_argument(
        "--stride",
        type=positive_int,
        default=1,
        metavar="K",
        help="keep every K-th frame of the video (still real time; a smaller file)",
    )
    parser.add_argument(
        "--n-segments",
        type=positive_int,
        metavar="M",
        help="run the policy on a snake with M segments (shape families only, not 'joint')",
    )
    parser.add_argument("--shape", help="override the shape family of the env")
    parser.add_argument(
        "--seed",
        type=nonnegative_int,
        help="seed of the first episode (default: config seed + 10000)",
    )
    parser.add_argument(
        "--checkpoint",
        type=nonnegative_int,
        metavar="STEPS",
        help="evaluate the checkpoint saved at STEPS timesteps (checkpoints/) instead of model.zip",
    )
    parser.set_defaults(run=run_command)
    return parser


def run_command(args: argparse.Namespace, command: Sequence[str]) -> int:
    """Run ``snake evaluate`` with the parsed ``args`` (``command``: the command line)."""
    result = evaluate_run(
        args.run_dir,
        episodes=args.episodes,
        seed=args.seed,
        n_segments=args.n_segments,
        shape=args.shape,
        video=args.video,
        camera=args.camera,
        fps=args.fps,
        size=args.size,
        stride=args.stride,
        checkpoint=args.checkpoint,
    )
    title = (
        f"{result['algo']} policy of {args.run_dir} on {result['env_id']} "
        f"{result['env_kwargs']}, {result['episodes']} deterministic episodes"
    )
    print(format_table(result, title))
    if args.json is not None:
        write_json(result, args.json)
        print(f"snake evaluate: wrote {args.json}")
    if args.video is not None:
        print(f"snake evaluate: wrote {args.video} ({result['video']['frames']} frames)")
    return 0
