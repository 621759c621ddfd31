"""One definition of every locomotion metric, and the one episode runner.

The env reports per-step values in ``info``; tools (``snake evaluate``, ``snake baseline``,
``snake compare``, the experiments) summarize episodes with :func:`rollout` and
:func:`episode_metrics`, so every number has one definition:

- **Step means.** Every numeric ``info`` value is averaged over the steps of an episode, NaN
  ignored; booleans (``fit_failed``, ``physics_blowup``, ...) count as 0/1, so their mean is
  the fraction of steps. ``is_success`` is the last step's value.
- **Ratios** (:func:`ratio`): ``num / den``; when ``den`` vanishes, ``inf`` (``0`` for
  ``0 / 0``). A snake that does not move has an infinite cost of transport, everywhere.
- **Cost of transport** (:func:`cost_of_transport`): ``P / (m g |v|)`` with the mechanical
  power ``P`` (W) and the forward velocity ``v`` (m/s). Per step in ``info``; per episode
  from the episode means (``mean(P) / (m g |mean(v)|)``), because the per-step value is
  infinite whenever the snake stands still for a step.
- **Slip ratio** (:func:`slip_ratio`): horizontal COM speed / body-wave speed; per episode
  ``mean(horizontal_speed) / mean(wave_speed)`` for the same reason. Only for actions with a
  travelling wave (the env omits the keys otherwise).
- **Net travel** (:func:`net_travel`): the COM's horizontal start-to-end displacement over the
  episode's duration (m/s), and its signed angle from the task's heading (deg, counter-clockwise
  positive). Unlike the forward velocity it counts travel in any direction, which is what a
  gait that goes sideways (sidewinding, rolling) or turns makes. Per episode (``net_speed``,
  ``net_body_lengths_per_s``, ``travel_angle_deg``) from the means of the env's
  ``forward_velocity`` and ``lateral_velocity``: each step's value is its COM displacement along
  (across) the heading / dt, so their means are the episode's displacement over its duration.
- **Episode maxima**: for the keys in :data:`MAX_KEYS` (``lateral_error`` of the path task)
  the episode also reports ``<key>_max``, the largest step value.
- **Completion time** (``completion_time``, s): for a task that reports ``is_success``, the
  time of the step that succeeded (``length * dt``), NaN when the episode did not succeed.

No PyBullet and no SB3 here: the runner takes any Gymnasium env and any ``obs -> action``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

GRAVITY = 9.81  # m/s^2
#: Below this (m/s) a speed counts as standing still.
STILL = 1e-9

#: Keys whose episode maximum is reported too (as ``<key>_max``).
MAX_KEYS: tuple[str, ...] = ("lateral_error",)

Policy = Callable[[np.ndarray], np.ndarray]
#: ``on_step(env, step_index, info)`` after every env step (extra measurements, frames).
StepHook = Callable[[Any, int, Mapping[str, Any]], None]


def ratio(num: float, den: float) -> float:
    """``num / den``; ``inf`` when ``den`` vanishes (``0`` for ``0 / 0``)."""
    if abs(den) > STILL:
        return float(num / den)
    return 0.0 if abs(num) < STILL else math.inf


def cost_of_transport(power: float, mass: float, velocity: float) -> float:
    """``power / (mass g |velocity|)`` (dimensionless; ``inf`` when not moving)."""
    return ratio(power, mass * GRAVITY * abs(velocity))


def slip_ratio(speed: float, wave_speed: float) -> float:
    """Horizontal COM speed over the body-wave speed (``inf`` when the wave stands still)."""
    return ratio(speed, abs(wave_speed))


def net_travel(displacement: Any, seconds: float, heading: Any) -> dict[str, float]:
    """Net speed and direction of an episode's horizontal start-to-end COM displacement.

    Args:
        displacement: the COM's (x, y) displacement from the reset to the end (m).
        seconds: the episode's duration (s).
        heading: the (x, y) direction the task rewards (any length).

    Returns:
        ``net_speed``, ``|displacement| / seconds`` (m/s; :func:`ratio`'s convention for a
        zero duration), and ``travel_angle_deg``, the signed angle from ``heading`` to the
        displacement (deg in (-180, 180], counter-clockwise positive; 0 when it did not move).
    """
    d = np.asarray(displacement, dtype=float)[:2]
    h = np.asarray(heading, dtype=float)[:2]
    cross = h[0] * d[1] - h[1] * d[0]
    return {
        "net_speed": ratio(float(np.hypot(d[0], d[1])), seconds),
        "travel_angle_deg": math.degrees(math.atan2(cross, float(h @ d))),
    }


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float | np.integer | np.floating)


def step_means(steps: Mapping[str, list[float]]) -> dict[str, float]:
    """Mean of each key over the steps, NaN ignored (NaN when every value is NaN)."""
    out = {}
    for key, values in steps.items():
        arr = np.asarray(values, dtype=float)
        finite = arr[~np.isnan(arr)]
        out[key] = float(finite.mean()) if finite.size else math.nan
    return out


def episode_metrics(
    steps: Mapping[str, list[float]], mass: float | None, body_length: float | None = None
) -> dict[str, float]:
    """Step means; the cost of transport, slip ratio and net travel from the episode means.

    Args:
        steps: per-step values of each ``info`` key (booleans as 0/1).
        mass: the robot's mass (kg); without it the cost of transport stays the step mean.
        body_length: the snake's length (m), for ``net_body_lengths_per_s``.
    """
    metrics = step_means(steps)
    for key in MAX_KEYS:
        if key in steps:
            values = np.asarray(steps[key], dtype=float)
            metrics[f"{key}_max"] = (
                float(np.nanmax(values)) if np.isfinite(values).any() else math.nan
            )
    if "wave_speed" in metrics and "horizontal_speed" in metrics:
        metrics["slip_ratio"] = slip_ratio(metrics["horizontal_speed"], metrics["wave_speed"])
    if "forward_velocity" in metrics and "lateral_velocity" in metrics:
        along = (metrics["forward_velocity"], metrics["lateral_velocity"])
        metrics.update(net_travel(along, 1.0, (1.0, 0.0)))  # per second, in the heading frame
        if body_length:
            metrics["net_body_lengths_per_s"] = metrics["net_speed"] / body_length
    if mass is not None and "power" in metrics and "forward_velocity" in metrics:
        metrics["cost_of_transport"] = cost_of_transport(
            metrics["power"], mass, metrics["forward_velocity"]
        )
    return metrics


def rollout(
    env: Any,
    policy: Policy,
    seed: int,
    *,
    on_reset: Callable[[Any], None] | None = None,
    on_step: StepHook | None = None,
) -> dict[str, Any]:
    """Run one episode from ``env.reset(seed=seed)`` until it terminates or is truncated.

    Args:
        env: a Gymnasium env (the snake env's ``info`` conventions, above).
        policy: maps an observation to an action.
        seed: reset seed.
        on_reset: called with the env after the reset (e.g. to grab the first frame).
        on_step: called after every step with the env, the step index and its ``info``.

    Returns:
        ``{"seed", "return", "length", "is_success" (None if the task reports none),
        "metrics" (:func:`episode_metrics`), "final_info"}``.
    """
    obs, _ = env.reset(seed=int(seed))
    if on_reset is not None:
        on_reset(env)
    total, length, success = 0.0, 0, None
    steps: dict[str, list[float]] = {}
    info: Mapping[str, Any] = {}
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += float(reward)
        for key, value in info.items():
            if key == "is_success":
                success = bool(value)
            elif isinstance(value, bool | np.bool_) or _is_number(value):
                steps.setdefault(key, []).append(float(value))
        if on_step is not None:
            on_step(env, length, info)
        length += 1
        if terminated or truncated:
            break
    base = getattr(env, "unwrapped", env)
    robot = getattr(base, "robot", None)
    metrics = episode_metrics(
        steps, getattr(robot, "mass", None), getattr(robot, "body_length", None)
    )
    if success is not None:
        dt = float(getattr(base, "dt", math.nan))
        metrics["completion_time"] = length * dt if success else math.nan
    return {
        "seed": int(seed),
        "return": total,
        "length": length,
        "is_success": success,
        "metrics": metrics,
        "final_info": {k: v for k, v in info.items() if _is_number(v) or isinstance(v, bool)},
    }
