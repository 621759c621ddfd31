"""The terrain sweep's yardstick: each trial's starting gait, on that trial's evaluation episodes.

Every trial of ``configs/sweeps/terrain.yaml`` starts its policy at its family's flat-tuned
scripted gait (``init_action``). This script runs that gait as a constant action with the
trial's env kwargs on exactly the episodes the trial's policy is evaluated on (reset seeds
10000 + training seed onwards, the sweep's ``episodes``), through the same episode runner and
summary as ``snake evaluate`` (:func:`agents.episodes.run_episodes`, :func:`summarize`), so
that "did PPO beat the gait it started from on this ground?" compares like with like.
(``benchmarks/gaits/terrain_families.py`` runs every family's gait on more terrains, with its own
protocol: 3 reset seeds, averaged from the 3rd second.)

    .venv/bin/python -m benchmarks.gaits.terrain_scripted   # -> results/terrain_scripted.json
    .venv/bin/python -m benchmarks.gaits.terrain_scripted --sweep configs/sweeps/terrain_slope.yaml
        # -> results/terrain_scripted_slope.json (terrain_NAME.yaml -> terrain_scripted_NAME.json;
        #    --sweep configs/sweeps/terrain_tuned.yaml -> results/terrain_scripted_tuned.json)
"""

from __future__ import annotations

import argparse
import contextlib
from pathlib import Path

import numpy as np

from agents.config import resolve_init_action
from agents.envs import make_env
from agents.episodes import run_episodes, summarize
from agents.formatting import write_json
from agents.seeds import first_eval_seed
from agents.sweep import load_sweep
from benchmarks.common import REPO, run_meta
from benchmarks.report.tasks import scripted_file

SWEEP = REPO / "configs" / "sweeps" / "terrain.yaml"


def starting_gait(config: dict, episodes: int) -> dict:
    """The constant ``init_action`` of a trial ``config`` on its evaluation episodes."""
    env = make_env(config["env_id"], config["env_kwargs"])
    try:
        action = resolve_init_action(config, env.action_space)
        if action is None:
            raise SystemExit(f"{config['env_kwargs']}: the trial has no init_action to run")
        first = first_eval_seed(config.get("seed"))
        records, _ = run_episodes(env, lambda _obs: action, episodes, first)
        result = summarize(records, config["env_id"], config["env_kwargs"])
    finally:
        env.close()
    result.update({"first_seed": first, "action": np.asarray(action).tolist()})
    return result


def main() -> None:
    """Run every trial's starting gait, write the JSON and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sweep", type=Path, default=SWEEP)
    ap.add_argument("--out", type=Path, help="default: the file the report reads for the sweep")
    args = ap.parse_args()
    args.sweep = args.sweep.resolve()
    with contextlib.chdir(REPO):  # the sweep file's paths are relative to the repository
        sweep = load_sweep(args.sweep, check_envs=False)
        args.out = args.out or scripted_file(sweep.name)
        trials = {}
        print("| trial | forward m/s (worst episode) | power W |")
        print("|---|---:|---:|")
        for t in sweep.trials:
            r = starting_gait(dict(t.config), sweep.episodes)
            trials[t.name] = r
            worst = min(e["metrics"]["forward_velocity"] for e in r["per_episode"])
            print(f"| {t.name} | {r['forward_velocity']:.3f} ({worst:.3f}) | {r['power']:.2f} |")
    env_ids = sorted({r["env_id"] for r in trials.values()})
    meta = run_meta(
        env_id=", ".join(env_ids),
        sweep=str(args.sweep.relative_to(REPO)),
        episodes=sweep.episodes,
    )
    write_json({"meta": meta, "trials": trials}, args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
