"""Episodes of a policy and their summary: the evaluation core every command shares.

Metrics are computed the same way for a trained policy and for the scripted baseline: each
numeric ``info`` value is averaged over the steps of an episode (NaNs ignored), then over
episodes. ``success_rate`` is the fraction of episodes whose last ``info`` has ``is_success``
true, or ``None`` for tasks that report no success.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from agents.errors import SnakeCLIError
from agents.video import draw_text, overlay_line
from snake_env.metrics import rollout

#: ``info`` keys reported at the top level of the JSON (``None`` when the env lacks them).
HEADLINE_METRICS: tuple[str, ...] = (
    "forward_velocity",
    "body_lengths_per_s",
    "slip_ratio",
    "cost_of_transport",
    "power",
)


#: Printed by ``snake evaluate`` after the headline: the episode's net travel in any direction
#: (:mod:`snake_env.metrics`), which a sideways gait needs.
TRAVEL_METRICS: tuple[str, ...] = ("net_speed", "net_body_lengths_per_s", "travel_angle_deg")

#: Task metrics shown after the headline ones when the episodes have them (per-episode values
#: averaged over episodes: ``lateral_error_max`` is the mean of the episodes' maxima).
TASK_METRICS: tuple[str, ...] = (
    "distance_to_goal",
    "path_progress",
    "lateral_error",
    "lateral_error_max",
    "completion_time",
)

Policy = Callable[[np.ndarray], np.ndarray]


def _nanmean(values: Sequence[float]) -> float:
    arr = np.asarray(values, dtype=float)
    finite = arr[~np.isnan(arr)]
    return float(finite.mean()) if finite.size else float("nan")


def _nanstd(values: Sequence[float]) -> float:
    arr = np.asarray(values, dtype=float)
    finite = arr[~np.isnan(arr)]
    if not finite.size or np.isinf(finite).any():  # the spread of an infinite value is undefined
        return float("nan")  # (numpy gives NaN too, with a RuntimeWarning from inf - inf)
    return float(finite.std())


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


@functools.cache
def cpu_name() -> str:
    """The CPU a result was computed on: its model name and LLVM's name for it.

    LLVM's name (``znver3``) is what numba compiles the kernels for. Floating point, and so a
    rollout of the contact dynamics, can differ between CPUs, so a result that does not repeat
    on another machine can be told from a code change.
    """
    model = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        import llvmlite.binding as llvm

        return f"{model} ({llvm.get_host_cpu_name()})"
    except (ImportError, RuntimeError, OSError):
        return model


def provenance() -> dict[str, Any]:
    """What made a result: date (UTC), commit, version and CPU.

    The one provenance of the project's results (training runs, sweeps, benchmarks through
    :func:`run_meta`). The commit is ``git describe --always --dirty --exclude=*`` of the
    checkout: the abbreviated commit, with ``-dirty`` when tracked files had local changes
    (tags are left out, so it is always a commit); ``"unknown"`` outside a checkout.
    """
    import datetime as dt
    import subprocess
    from importlib.metadata import PackageNotFoundError, version

    root = Path(__file__).resolve().parents[1]
    try:
        commit = subprocess.run(
            ["git", "-C", str(root), "describe", "--always", "--dirty", "--exclude=*"],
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
    return {"date": now, "commit": commit, "snake_env": pkg, "cpu": cpu_name()}


def run_meta(**fields: Any) -> dict[str, Any]:
    """A benchmark's or tuning record's ``meta``: :func:`provenance` with Python and machine.

    Args:
        **fields: what else made the result (env id, seeds, steps, ...), appended.

    Returns:
        ``commit``, ``date``, ``python``, ``machine``, ``cpu``, ``snake_env``, then ``fields``.
    """
    import platform

    made = provenance()
    return {
        "commit": made["commit"],
        "date": made["date"],
        "python": platform.python_version(),
        "machine": platform.machine(),
        "cpu": made["cpu"],
        "snake_env": made["snake_env"],
        **fields,
    }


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
