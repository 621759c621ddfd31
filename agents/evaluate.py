"""``snake evaluate``: deterministic episodes of a trained policy, metrics, table, JSON, video.

Metrics are computed the same way for a trained policy and for the scripted baseline: each
numeric ``info`` value is averaged over the steps of an episode (NaNs ignored), then over
episodes. ``success_rate`` is the fraction of episodes whose last ``info`` has ``is_success``
true, or ``None`` for tasks that report no success.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from agents.config import algo_class
from agents.envs import make_env
from agents.errors import SnakeCLIError
from agents.run import RunDir
from agents.train import EVAL_SEED_OFFSET
from agents.video import check_video_path, draw_text, overlay_line, write_video
from snake_env.metrics import rollout

#: ``info`` keys reported at the top level of the JSON (``None`` when the env lacks them).
HEADLINE_METRICS: tuple[str, ...] = (
    "forward_velocity",
    "body_lengths_per_s",
    "slip_ratio",
    "cost_of_transport",
    "power",
)

#: Shape families whose action dimension depends on ``n_segments``.
LENGTH_DEPENDENT_SHAPES = ("joint",)

Policy = Callable[[np.ndarray], np.ndarray]


def _nanmean(values: Sequence[float]) -> float:
    arr = np.asarray(values, dtype=float)
    finite = arr[~np.isnan(arr)]
    return float(finite.mean()) if finite.size else float("nan")


def _nanstd(values: Sequence[float]) -> float:
    arr = np.asarray(values, dtype=float)
    finite = arr[~np.isnan(arr)]
    return float(finite.std()) if finite.size else float("nan")


def run_episodes(
    env: gym.Env,
    policy: Policy,
    episodes: int,
    seed: int,
    record_first: bool = False,
) -> tuple[list[dict[str, Any]], list[np.ndarray]]:
    """Run ``episodes`` episodes with :func:`snake_env.metrics.rollout` (seeds ``seed + i``).

    Args:
        env: The environment (created with ``render_mode="rgb_array"`` if recording).
        policy: Maps an observation to an action.
        episodes: Number of episodes.
        seed: Seed of the first episode.
        record_first: Collect ``env.render()`` frames of the first episode, each with a line
            of its numbers drawn in (time, forward speed in BL/s, power).

    Returns:
        Per-episode records (seed, return, length, is_success, metrics as defined in
        :mod:`snake_env.metrics`) and the frames of the first episode (empty unless
        ``record_first``).
    """
    records: list[dict[str, Any]] = []
    frames: list[np.ndarray] = []
    dt = float(getattr(env.unwrapped, "dt", 0.0))

    def first_frame(e: gym.Env) -> None:
        frames.append(draw_text(_frame(e), overlay_line(0.0, {})))

    def frame(e: gym.Env, i: int, info: Mapping[str, Any]) -> None:
        frames.append(draw_text(_frame(e), overlay_line((i + 1) * dt, info)))

    for episode in range(episodes):
        recording = record_first and episode == 0
        record = rollout(
            env,
            policy,
            seed + episode,
            on_reset=first_frame if recording else None,
            on_step=frame if recording else None,
        )
        record.pop("final_info")
        records.append(record)
    return records, frames


def _frame(env: gym.Env) -> np.ndarray:
    try:
        frame = env.render()
    except gym.error.Error as exc:
        raise SnakeCLIError(f"--video: the environment cannot render: {exc}") from None
    if not isinstance(frame, np.ndarray) or frame.ndim != 3:
        raise SnakeCLIError("--video: the environment returned no rgb_array frame from render()")
    return frame


def provenance() -> dict[str, Any]:
    """What made a result: date (UTC), snake_env's commit (``git``, if a checkout) and version."""
    import datetime as dt
    import subprocess
    from importlib.metadata import PackageNotFoundError, version

    root = Path(__file__).resolve().parents[1]
    try:
        commit = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        commit = "unknown"
    try:
        pkg = version("snake_env")
    except PackageNotFoundError:
        pkg = "unknown"
    now = dt.datetime.now(dt.UTC).isoformat(timespec="seconds")
    return {"date": now, "commit": commit, "snake_env": pkg}


def summarize(
    records: Sequence[Mapping[str, Any]], env_id: str, env_kwargs: Mapping[str, Any]
) -> dict[str, Any]:
    """Aggregate per-episode records into the evaluation JSON schema.

    Args:
        records: Output of :func:`run_episodes`.
        env_id: The environment id.
        env_kwargs: The environment keyword arguments used.

    Returns:
        A JSON-ready dict (NaN values become ``None`` when written by :func:`write_json`).
    """
    returns = [float(r["return"]) for r in records]
    lengths = [int(r["length"]) for r in records]
    keys = sorted({key for r in records for key in r["metrics"]})
    metrics = {k: _nanmean([r["metrics"].get(k, math.nan) for r in records]) for k in keys}
    metrics_std = {k: _nanstd([r["metrics"].get(k, math.nan) for r in records]) for k in keys}
    successes = [r["is_success"] for r in records if r["is_success"] is not None]
    out: dict[str, Any] = {
        "env_id": env_id,
        "env_kwargs": dict(env_kwargs),
        "episodes": len(records),
        "deterministic": True,
        "mean_return": float(np.mean(returns)),
        "std_return": float(np.std(returns)),
        "returns": returns,
        "mean_episode_length": float(np.mean(lengths)),
        "episode_lengths": lengths,
    }
    for key in HEADLINE_METRICS:
        out[key] = metrics.get(key)
    out["success_rate"] = float(np.mean(successes)) if successes else None
    out["metrics"] = metrics
    out["metrics_std"] = metrics_std
    out["per_episode"] = [dict(r) for r in records]
    out["provenance"] = provenance()
    return out


def json_ready(value: Any) -> Any:
    """``value`` as plain JSON types; NaN and inf become ``None`` (strict JSON)."""
    if isinstance(value, Mapping):
        return {str(k): json_ready(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_ready(v) for v in value]
    if isinstance(value, np.ndarray):
        return json_ready(value.tolist())
    if isinstance(value, bool | np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        return None if not math.isfinite(float(value)) else float(value)
    return value


def write_json(data: Mapping[str, Any], path: Path) -> None:
    """Write ``data`` as strict JSON (NaN/inf become ``null``), creating parent folders."""
    path.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(json_ready(data), indent=2, allow_nan=False)
    path.write_text(text + "\n", encoding="utf-8")


def _fmt(value: Any) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "n/a"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def format_table(result: Mapping[str, Any], title: str) -> str:
    """Plain-text table of the headline metrics and per-episode returns."""
    rows: list[tuple[str, str, str]] = [
        ("return", _fmt(result["mean_return"]), _fmt(result["std_return"])),
        ("episode length", _fmt(result["mean_episode_length"]), ""),
    ]
    for key in HEADLINE_METRICS:
        std = result.get("metrics_std", {}).get(key)
        rows.append((key, _fmt(result.get(key)), _fmt(std) if key in result["metrics"] else ""))
    if result.get("success_rate") is not None:
        rows.append(("success_rate", _fmt(result["success_rate"]), ""))
    width = max(len(r[0]) for r in rows)
    lines = [title, f"{'metric':<{width}}  {'mean':>10}  {'std':>10}"]
    lines += [f"{name:<{width}}  {mean:>10}  {std:>10}" for name, mean, std in rows]
    lines.append("")
    lines.append(f"{'episode':>7}  {'seed':>6}  {'return':>10}  {'length':>6}  forward_velocity")
    for i, rec in enumerate(result["per_episode"]):
        fwd = rec["metrics"].get("forward_velocity")
        lines.append(
            f"{i:>7}  {rec['seed']:>6}  {_fmt(rec['return']):>10}  {rec['length']:>6}  {_fmt(fwd)}"
        )
    return "\n".join(lines)


def video_fps(env: gym.Env, env_kwargs: Mapping[str, Any]) -> float:
    """Playback rate: the env's ``render_fps`` metadata, else its ``control_hz``, else 30."""
    fps = env.metadata.get("render_fps") or env_kwargs.get("control_hz") or 30
    return float(fps)


def _env_attr(env_id: str, env_kwargs: Mapping[str, Any], name: str) -> Any:
    env = make_env(env_id, env_kwargs)
    try:
        return getattr(env.unwrapped, name, None)
    finally:
        env.close()


def eval_env_kwargs(
    cfg: Mapping[str, Any], n_segments: int | None, shape: str | None
) -> dict[str, Any]:
    """The training env kwargs with ``--n-segments`` / ``--shape`` applied.

    For another snake length the env gets ``fixed_obs_segments`` equal to the trained number
    of segments, so the observation keeps the size the policy was trained on.
    """
    kwargs = dict(cfg["env_kwargs"])
    if shape is not None:
        kwargs["shape"] = shape
    if n_segments is not None:
        family = kwargs.get("shape") or _env_attr(cfg["env_id"], kwargs, "shape")
        if family in LENGTH_DEPENDENT_SHAPES:
            raise SnakeCLIError(
                f"--n-segments cannot be used with shape {family!r}: its action has "
                "2*(n_segments-1) joint targets, so the policy cannot drive another length"
            )
        trained = cfg["env_kwargs"].get("n_segments")
        if trained is None:
            trained = _env_attr(cfg["env_id"], cfg["env_kwargs"], "n_segments")
        if trained is None:
            raise SnakeCLIError(
                f"--n-segments: {cfg['env_id']} does not tell its number of segments"
            )
        trained = int(trained)
        if n_segments != trained:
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


def load_model(run: RunDir, cfg: Mapping[str, Any]) -> Any:
    """Load the run's final ``model.zip`` on the CPU."""
    if not run.model.is_file():
        raise SnakeCLIError(f"{run.root}: no model.zip (has training finished or been stopped?)")
    return algo_class(cfg["algo"]).load(str(run.model), device="cpu")


def make_policy(run: RunDir, model: Any, env: gym.Env) -> Policy:
    """Deterministic policy on raw observations of ``env``.

    If the run has ``vecnormalize.pkl``, observations are normalized with those statistics,
    loaded with ``training=False`` and ``norm_reward=False`` so evaluation never changes them.
    """
    vec_normalize = None
    if run.vecnormalize.is_file():
        from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

        vec_normalize = VecNormalize.load(str(run.vecnormalize), DummyVecEnv([lambda: env]))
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
) -> dict[str, Any]:
    """Evaluate a run's final model on deterministic episodes.

    Args:
        run_dir: The run folder.
        episodes: Number of episodes.
        seed: Seed of the first episode (default: config seed + 10000, as during training).
        n_segments: Run the policy on a snake with this many segments.
        shape: Override the shape family.
        video: Write the first episode to this ``.gif`` / ``.mp4`` file.
        camera: The video's camera (``"follow"``, ``"top"``, ``"side"``; env default).
        fps: The video's frames per second (default: real time, the env's control rate).

    Returns:
        The evaluation result (see :func:`summarize`) plus run information.
    """
    if video is not None:
        check_video_path(video)
    if fps is not None and not (math.isfinite(fps) and fps > 0):
        raise SnakeCLIError(f"--fps must be a positive number, got {fps!r}")
    run = RunDir(run_dir).require()
    cfg = run.load_config()
    kwargs = eval_env_kwargs(cfg, n_segments, shape)
    model = load_model(run, cfg)
    if video is not None:
        kwargs_env = {**kwargs, "render_mode": "rgb_array"}
        if camera is not None:
            kwargs_env["camera"] = camera
    else:
        kwargs_env = kwargs
    env = make_env(cfg["env_id"], kwargs_env)
    try:
        _check_spaces(env, model, kwargs)
        policy = make_policy(run, model, env)
        first_seed = seed if seed is not None else (cfg["seed"] or 0) + EVAL_SEED_OFFSET
        t0 = time.monotonic()
        records, frames = run_episodes(env, policy, episodes, first_seed, video is not None)
        elapsed = time.monotonic() - t0
        result = summarize(records, cfg["env_id"], kwargs)
        result.update(
            {
                "policy": f"{cfg['algo']} {run.model}",
                "run_dir": str(run.root),
                "algo": cfg["algo"],
                "model_num_timesteps": int(model.num_timesteps),
                "trained_env_kwargs": dict(cfg["env_kwargs"]),
                "first_seed": first_seed,
                "time_s": round(elapsed, 3),
            }
        )
        if video is not None:
            writer = write_video(frames, video, fps or video_fps(env, kwargs))
            result["video"] = {"path": str(video), "frames": len(frames), "writer": writer}
    finally:
        env.close()
    return result
