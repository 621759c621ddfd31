"""A scripted climb for SnakeSlope: each family's scripted gait steered uphill (issue 31 item 5).

Per family, the gait is its training config's ``init_action`` (sidewinding:
``configs/slope_ppo.yaml``, the scripted sweep's gait with turn 0; serpenoid:
``configs/slope_ppo_serpenoid.yaml``, the best of a grid steered uphill), run with the config's
``env_kwargs`` on ``SnakeSlope-v7``; its ``turn`` is set each step by the path follower's
proportional law on the bearing from the body axis to uphill
(:func:`benchmarks.gaits.path_steering.bearing_policy`, the target the task's: a point 100 m up
the slope).
``SnakeSlope-v7`` starts each episode at a heading drawn from its seed, so the gains are
compared on the same seeds (from :data:`FIRST_SEED`, beyond any a training run resets with);
gain 0 is the constant gait. Two references per family at a fixed start heading (the body
along the fall line, head uphill): the gait with the id's ``backward_friction`` 0.3 and with
none (one axial coefficient, 0.03, both ways), which says what lets it hold. Metrics are
``snake evaluate``'s: ``forward_velocity`` is the COM's travel uphill (the task's heading).

    .venv/bin/python -m benchmarks.gaits.slope_climb   # -> results/slope_climb.json
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import gymnasium as gym
import numpy as np

import snake_env  # noqa: F401
from agents.config import load_config
from agents.episodes import summarize
from benchmarks.common import REPO, RESULTS, env_id, run_meta
from benchmarks.gaits.path_steering import bearing_policy, task_target
from snake_env.metrics import rollout

ENV_ID = env_id("Slope")
ROOT = REPO
GAINS = (0.0, -1.0, 1.0, -3.0, 3.0)
FIRST_SEED = 10000
#: family -> (its training config, the action entry of its turn)
FAMILIES = {
    "sidewinding": (ROOT / "configs" / "slope_ppo.yaml", 4),  # shape_kwargs={"turn": True}
    "serpenoid": (ROOT / "configs" / "slope_ppo_serpenoid.yaml", 2),
}


def family_setup(config: Path) -> tuple[np.ndarray, dict]:
    """A training config's starting gait (``init_action``) and its family settings
    (``shape``, ``shape_kwargs``, ``n_segments`` of its ``env_kwargs``)."""
    cfg = load_config(config)
    kwargs = cfg["env_kwargs"]
    family = {k: kwargs[k] for k in ("shape", "shape_kwargs", "n_segments") if k in kwargs}
    return np.asarray(cfg["init_action"], dtype=np.float32), family


def run(config: Path, turn: int, env_kwargs: dict, gain: float, seeds: range) -> dict:
    """``snake evaluate``'s summary of the steered gait on ``seeds``, and per-episode speeds."""
    gait, family = family_setup(config)
    env_kwargs = {**family, **env_kwargs}
    env = gym.make(ENV_ID, **env_kwargs)
    try:
        policy = bearing_policy(env, gait, gain, task_target, turn)
        records = [rollout(env, policy, seed) for seed in seeds]
        summary = summarize(records, ENV_ID, env_kwargs)
        body = env.unwrapped.body_length
    finally:
        env.close()
    v = summary["forward_velocity"]
    return {
        "uphill_velocity": v,
        "uphill_body_lengths_per_s": v / body,
        "per_episode": [float(r["metrics"]["forward_velocity"]) for r in records],
        "power": summary["power"],
    }


def family_rows(config: Path, turn: int, seeds: range) -> dict:
    """Every gain on ``seeds``, then the two fixed-heading references, for one family."""
    gains = {}
    for gain in GAINS:
        gains[str(gain)] = r = run(config, turn, {}, gain, seeds)
        print(f"  gain {gain}: uphill {r['uphill_velocity']:+.3f} m/s "
              f"({r['uphill_body_lengths_per_s']:+.3f} BL/s)", flush=True)  # fmt: skip
    fixed = {}
    for name, kwargs in (
        ("backward_friction_0.3", {"start_heading": 0.0}),
        ("backward_friction_none", {"start_heading": 0.0, "backward_friction": None}),
    ):
        fixed[name] = r = run(config, turn, kwargs, 0.0, seeds)
        print(f"  heading 0, {name}: uphill {r['uphill_velocity']:+.3f} m/s", flush=True)
    best = max(gains, key=lambda g: gains[g]["uphill_velocity"])
    print(f"  tuned gain: {best}")
    return {
        "config": str(config.relative_to(ROOT)),
        "gait": family_setup(config)[0].tolist(),
        "gains": gains,
        "best": best,
        "fixed_heading": fixed,
    }


def main() -> None:
    """The rows of ``--families`` (each with its own ``meta``: seeds, commit, date) into the
    JSON, keeping the other families' rows already there."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=5)
    ap.add_argument("--families", nargs="+", choices=sorted(FAMILIES), default=list(FAMILIES))
    ap.add_argument("--out", type=Path, default=RESULTS / "slope_climb.json")
    args = ap.parse_args()
    seeds = range(FIRST_SEED, FIRST_SEED + args.episodes)
    old = json.loads(args.out.read_text()) if args.out.is_file() else {}
    families = old.get("families", {})  # the families not run again keep their rows
    for name in args.families:
        print(name, flush=True)
        rows = family_rows(*FAMILIES[name], seeds)
        families[name] = {"meta": run_meta(env_id=ENV_ID, seeds=list(seeds)), **rows}
        args.out.write_text(json.dumps({"families": families}, indent=1) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
