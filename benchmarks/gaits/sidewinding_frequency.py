"""Where does sidewinding go, and how fast? Its gaits past the family's frequency bound.

Issue 11 item 3 asks every family for 0.3 body lengths/s along the task's heading (the body
axis at reset). The sidewinding policies of ``families_tuned`` (seeds 0-4) make 0.21-0.24
along it, with their wave frequency near the family's bound (about -1.24 to -1.38 Hz of +-1.5)
and the horizontal amplitude near its lower bound. This script runs, as constant gaits on
``SnakeForward-v4``, the committed scripted gait and the mean shape of each committed learned
policy (its physical parameters averaged over its deterministic evaluation episodes), each at
wave frequencies up to 3 Hz (``shape_kwargs={"bounds": {"frequency": (-3, 3)}}``), 3 reset seeds
each: speed along the heading, power, and the net travel in any direction with its angle from
the heading -- to see whether a faster wave is a faster gait, and in which direction it goes.
``--physics-hz`` runs the constant gaits on another timestep (the learned shapes are read on
the policies' own; the default 120 Hz does not converge sidewinding's direction of travel:
README "Timestep convergence").

    .venv/bin/python -m benchmarks.gaits.sidewinding_frequency
        # -> results/sidewinding_frequency.json
    .venv/bin/python -m benchmarks.gaits.sidewinding_frequency --physics-hz 480 \
        --out benchmarks/results/sidewinding_frequency_480hz.json
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np
import yaml

import snake_env  # noqa: F401  (registers the ids)
from agents.evaluate import load_model, make_policy
from agents.formatting import write_json
from agents.run import RunDir
from benchmarks.common import ENV_ID, RESULTS, run_meta, scripted_shape
from benchmarks.gaits.rolling_frequency import gait_runs
from snake_env.metrics import rollout
from snake_env.shapes import make_family

#: The widened range of the wave frequency (Hz); the family's own is (-1.5, 1.5).
BOUNDS = {"frequency": (-3.0, 3.0)}
#: Wave frequencies (Hz), in the sense each gait already runs.
FREQUENCIES = (1.0, 1.4, 1.7, 2.0, 2.5, 3.0)
#: The committed learned sidewinding policies whose mean shape is run.
TRIALS = RESULTS / "sweeps" / "families_tuned" / "trials"


def learned_shape(trial: Path, episodes: int = 10) -> list[float]:
    """Mean physical parameters a trial's policy commands over its evaluation episodes."""
    run = RunDir(trial)
    cfg = yaml.safe_load(run.config.read_text(encoding="utf-8"))
    env = gym.make(cfg["env_id"], **cfg.get("env_kwargs", {}))
    family = env.unwrapped.controller.family
    policy = make_policy(run, load_model(run, cfg), env)
    shapes: list[np.ndarray] = []

    def act(obs: np.ndarray) -> np.ndarray:
        action = policy(obs)
        shapes.append(family.from_normalized(np.clip(action, -1.0, 1.0)))
        return action

    try:
        for k in range(episodes):
            rollout(env, act, 10000 + int(cfg["seed"]) + k)
    finally:
        env.close()
    return np.mean(shapes, axis=0).tolist()


def main() -> None:
    """Run every (gait, frequency), write the JSON and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3, help="reset seeds 10000.. per cell")
    ap.add_argument(
        "--physics-hz", type=float, default=None, help="physics rate (default: the env's)"
    )
    ap.add_argument("--out", type=Path, default=RESULTS / "sidewinding_frequency.json")
    args = ap.parse_args()
    physics = {} if args.physics_hz is None else {"physics_hz": args.physics_hz}
    seeds = [10000 + i for i in range(args.seeds)]
    names = [p.name for p in make_family("sidewinding", 8, 1.0).params]
    gaits = {"scripted": scripted_shape("sidewinding")}
    for trial in sorted(TRIALS.glob("*_family=sidewinding*")):
        seed = next(p for p in trial.name.split("_") if p.startswith("seed="))
        gaits[f"learned {seed}"] = learned_shape(trial)
    rows = []
    print("| gait | shape | frequency (Hz) | BL/s (worst) | W | travel BL/s | its angle (deg) |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for label, shape in gaits.items():
        sense = 1.0 if shape[-1] >= 0 else -1.0
        text = ", ".join(f"{n} {v:.3g}" for n, v in zip(names[:-1], shape[:-1], strict=True))
        for f in (abs(shape[-1]), *FREQUENCIES):
            cell = gait_runs("sidewinding", [*shape[:-1], sense * f], seeds, BOUNDS, **physics)
            rows.append({"gait": label, "shape": dict(zip(names, shape, strict=True)),
                         "frequency": sense * f, **cell})  # fmt: skip
            print(
                f"| {label} | {text} | {sense * f:.2f} | {cell['body_lengths_per_s']:.3f} "
                f"({cell['body_lengths_per_s_min']:.3f}) | {cell['power']:.1f} "
                f"| {cell['travel_body_lengths_per_s']:.3f} | {cell['travel_angle_deg']:.0f} |",
                flush=True,
            )
    meta = run_meta(env_id=ENV_ID, seeds=seeds, bounds=BOUNDS, gaits=gaits, env_kwargs=physics)
    out = {**meta, "rows": rows}
    write_json(out, args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
