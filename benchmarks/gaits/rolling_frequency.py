"""How fast can the rolling arc go? Its speed against its roll frequency, past the family's bound.

Issue 11 item 3 asks every family for 0.3 body lengths/s; the rolling family's scripted gait
(``benchmarks/results/sweeps/scripted/``) makes about 0.2, with its roll frequency at the
family's bound (1.5 Hz), and PPO from it about 0.22. A body that rolled without slipping
would travel ``2 pi f r`` (r = 0.0255 m, the module's radius): 0.24 m/s at 1.5 Hz, 0.32 m/s
(0.31 BL/s) at 2 Hz. This script widens the bounds (:data:`BOUNDS`, through
``shape_kwargs={"bounds": ...}``) and runs constant arcs of a few bends (the scripted gait's
among them) at roll frequencies up to 3 Hz on ``SnakeForward-v4``, 3 reset seeds each,
recording speed along the heading and power (:mod:`snake_env.metrics`), to see whether a faster
roll is a faster gait. ``--physics-hz`` runs it on another timestep (the default 120 Hz is not
converged for rolling: README "Timestep convergence").

This supersedes ``rolling_limit.py`` (removed; its table, made on v3 with the family's former
1 Hz bound, is kept in ``benchmarks/results/rolling_limit.json``): the same question on the
current family, through ``shape_kwargs={"bounds": ...}`` instead of a registered copy of it.

    .venv/bin/python -m benchmarks.gaits.rolling_frequency   # -> results/rolling_frequency.json
    .venv/bin/python -m benchmarks.gaits.rolling_frequency --physics-hz 480 \
        --out benchmarks/results/rolling_frequency_480hz.json
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping, Sequence
from pathlib import Path

import gymnasium as gym
import numpy as np

import snake_env  # noqa: F401  (registers the ids)
from agents.formatting import write_json
from benchmarks.common import ENV_ID, RESULTS, run_meta, scripted_shape
from snake_env.metrics import net_travel, rollout

#: The widened ranges: roll frequency (Hz; the family's own is (-1.5, 1.5)) and bend (rad; its own
#: is (0.5, 3.0), so 0.3 is a gentler arc than the family allows).
BOUNDS = {"frequency": (-3.0, 3.0), "bend": (0.3, 3.0)}
#: Roll frequencies (Hz), in the sense the scripted gait rolls.
FREQUENCIES = (0.75, 1.0, 1.25, 1.5, 1.6, 1.7, 1.8, 2.0, 2.5, 3.0)
#: Bends (rad over the body) besides the scripted gait's.
BENDS = (0.3, 1.0)


def gait_runs(
    shape: str,
    params: Sequence[float],
    seeds: list[int],
    bounds: Mapping[str, tuple],
    **env_kwargs: float,
) -> dict[str, float]:
    """The constant gait ``params`` (physical values, in the family's parameter order) of
    ``shape`` with the parameter ranges ``bounds``, over ``seeds``: BL/s along the heading (mean,
    worst), power, and the net travel in any direction (BL/s of the COM's start-to-end
    displacement; its angle from the episode's heading in degrees, the mean of the absolute
    angles). ``env_kwargs`` go to the env (e.g. ``physics_hz``)."""
    env = gym.make(ENV_ID, shape=shape, shape_kwargs={"bounds": dict(bounds)}, **env_kwargs)
    base = env.unwrapped
    family = base.controller.family
    action = family.to_normalized(np.asarray(params, dtype=float)).astype(np.float32)
    speeds, powers, travels, angles = [], [], [], []
    start: list[np.ndarray] = []
    try:
        if np.any(np.abs(action) > 1.0 + 1e-6):  # the env would clip it: another gait than asked
            outside = [p.name for p, u in zip(family.params, action, strict=True) if abs(u) > 1.0]
            raise ValueError(f"{shape}: {params} is outside the bounds of {', '.join(outside)}")
        for seed in seeds:
            start.clear()
            record = rollout(
                env,
                lambda _obs: action,
                seed,
                on_reset=lambda e: start.append(e.unwrapped.robot.com_state()[0][:2].copy()),
            )
            moved = base.robot.com_state()[0][:2] - start[0]
            travel = net_travel(moved, record["length"] / base.control_hz, base.task.heading)
            speeds.append(record["metrics"]["body_lengths_per_s"])
            powers.append(record["metrics"]["power"])
            travels.append(travel["net_speed"] / base.robot.body_length)
            angles.append(abs(travel["travel_angle_deg"]))
    finally:
        env.close()
    return {
        "body_lengths_per_s": float(np.mean(speeds)),
        "body_lengths_per_s_min": float(np.min(speeds)),
        "power": float(np.mean(powers)),
        "travel_body_lengths_per_s": float(np.mean(travels)),
        "travel_angle_deg": float(np.mean(angles)),
    }


def arc_runs(
    bend: float, frequency: float, seeds: list[int], **env_kwargs: float
) -> dict[str, float]:
    """The constant rolling arc ``(bend, frequency)`` with :data:`BOUNDS` (:func:`gait_runs`)."""
    return gait_runs("rolling", (bend, frequency), seeds, BOUNDS, **env_kwargs)


def main() -> None:
    """Run every (bend, frequency), write the JSON and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3, help="reset seeds 10000.. per cell")
    ap.add_argument(
        "--physics-hz", type=float, default=None, help="physics rate (default: the env's)"
    )
    ap.add_argument("--out", type=Path, default=RESULTS / "rolling_frequency.json")
    args = ap.parse_args()
    physics = {} if args.physics_hz is None else {"physics_hz": args.physics_hz}
    seeds = [10000 + i for i in range(args.seeds)]
    bend, f_gait = scripted_shape("rolling")
    sense = 1.0 if f_gait >= 0 else -1.0
    rows = []
    print("| bend (rad) | roll frequency (Hz) | BL/s (worst) | W | travel BL/s | its angle (deg) |")
    print("|---:|---:|---:|---:|---:|---:|")
    for b in (round(bend, 3), *BENDS):
        for f in FREQUENCIES:
            cell = arc_runs(b, sense * f, seeds, **physics)
            rows.append({"bend": b, "frequency": sense * f, **cell})
            print(
                f"| {b} | {sense * f} | {cell['body_lengths_per_s']:.3f} "
                f"({cell['body_lengths_per_s_min']:.3f}) | {cell['power']:.1f} "
                f"| {cell['travel_body_lengths_per_s']:.3f} | {cell['travel_angle_deg']:.0f} |",
                flush=True,
            )
    out = {
        **run_meta(
            env_id=ENV_ID,
            seeds=seeds,
            bounds=BOUNDS,
            scripted_gait={"bend": bend, "frequency": f_gait},
            env_kwargs=physics,
        ),
        "rows": rows,
    }
    write_json(out, args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
