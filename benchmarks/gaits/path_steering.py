"""A scripted reference for SnakePath: the tuned serpenoid steered by a proportional law.

The gait is the committed ``make train`` serpenoid
(``benchmarks/results/scripted/forward_serpenoid.json``, :data:`benchmarks.common.FORWARD_GAIT`);
only its ``turn`` parameter is set each step, ``turn_u = -gain * bearing`` (clipped to
[-1, 1]), where ``bearing`` (rad, counter-clockwise positive) is the angle from the body axis
(COM -> head tip) to the path point ``LOOKAHEAD`` body lengths ahead of the COM's projection
(a positive ``turn`` turns the serpenoid clockwise: measured, +0.3 turned it 54 deg to the
right in 5 s). The controller reads the env's state directly, which a policy cannot; it is a
yardstick for learned path followers, not one of them. Every gain runs the same reset seeds
(20 from :data:`FIRST_SEED`, which no training run resets with); metrics come from
``snake_env.metrics.rollout`` (one definition). Success is the env's: arriving without the COM
ever leaving the corridor (v6, half a body length). The tuned gain (``"best"``) is the one with
the most successes, then the smallest mean lateral error.

    .venv/bin/python -m benchmarks.gaits.path_steering   # -> results/path_steering.json
    .venv/bin/python -m benchmarks.gaits.path_steering --family modes  # -> path_steering_modes.json

``--family modes`` steers the committed scripted curvature-modes gait by its constant yaw mode
(``yaw0``, :attr:`snake_env.shapes.ShapeFamily.steering`) with the same law: issue 30's second
family.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import gymnasium as gym
import numpy as np

import snake_env  # noqa: F401
from agents.episodes import summarize
from benchmarks.common import (
    FORWARD_GAIT,
    PATH_ENV_ID,
    RESULTS,
    forward_gait,
    gait_action,
    run_meta,
    scripted_gaits,
)
from snake_env.metrics import rollout
from snake_env.steering import bearing, steered
from snake_env.tasks import PathTask, body_axis

ENV_ID = PATH_ENV_ID
SCRIPTED = FORWARD_GAIT
LOOKAHEAD = PathTask.steering_lookahead  # body lengths
#: v6's grid stopped at 4, the gain both serpenoid yardsticks chose (v7: extended, so the
#: tuned gain is inside the grid; the turn saturates at |bearing| > 1 / gain rad).
GAINS = (0.5, 1.0, 2.0, 4.0, 8.0)
#: The path seeds: from here on, beyond any a training run resets with (the evaluation's).
FIRST_SEED = 10000


def bearing_policy(env: gym.Env, gait: np.ndarray, gain: float, target, turn_index: int = 2):
    """``obs -> action``: the gait with its turn set from the bearing to ``target(env)`` (xy).

    ``bearing`` (rad, counter-clockwise positive) is the angle from the body axis (COM -> head
    tip) to the target seen from the COM (:func:`snake_env.steering.bearing`);
    ``turn_u = -gain * bearing``, clipped to [-1, 1], is the action's entry ``turn_index`` (the
    serpenoid's ``turn``; sidewinding's with its turn on: 4) -- the law the env's ``residual``
    actions start from (:func:`snake_env.steering.steered`).
    """
    base = env.unwrapped
    gait = np.array(gait, dtype=np.float64)
    gait[turn_index] = 0.0

    def policy(obs: np.ndarray) -> np.ndarray:
        state = base._state
        angle = bearing(body_axis(state), state.com, np.asarray(target(base)))
        return steered(gait, turn_index, gain, angle)

    return policy


#: Each steerable family's gait for the yardsticks: the make-train serpenoid, and the committed
#: scripted gait of the others (``benchmarks.common.scripted_gaits``).
YARDSTICK_FAMILIES = ("serpenoid", "modes")


def family_gait(env: gym.Env, family: str) -> tuple[np.ndarray, str, int]:
    """The yardstick's gait for ``family`` in ``env`` (normalized), its source, its steering entry.

    The serpenoid's is the ``make train`` gait (:data:`SCRIPTED`); another family's is its
    committed scripted gait. The steering entry is the family's steering parameter's index
    (:attr:`snake_env.shapes.ShapeFamily.steering`).
    """
    fam = env.unwrapped.controller.family
    if fam.steering is None:
        raise ValueError(f"family {family!r} has no steering parameter")
    index = [p.name for p in fam.params].index(fam.steering)
    if family == "serpenoid":
        return forward_gait(), SCRIPTED.name, index
    gait = gait_action(env, scripted_gaits((family,))[family])
    return gait, f"the committed scripted {family} gait", index


def add_family_args(ap: argparse.ArgumentParser, stem: str) -> None:
    """The yardstick scripts' ``--family`` and ``--out`` options (see :func:`family_output`)."""
    ap.add_argument("--family", choices=YARDSTICK_FAMILIES, default="serpenoid")
    ap.add_argument("--out", type=Path, default=None, help=f"default: results/{stem}.json "
                    f"(serpenoid) or results/{stem}_<family>.json")  # fmt: skip


def family_suffix(family: str) -> str:
    """The file-name suffix of a family's yardstick results and figures: none for the
    serpenoid, ``_<family>`` for another family."""
    return "" if family == "serpenoid" else f"_{family}"


def family_output(args: argparse.Namespace, stem: str) -> Path:
    """Where a yardstick script writes: ``--out``, else ``results/<stem>[_<family>].json``."""
    if args.out is not None:
        return args.out
    return RESULTS / f"{stem}{family_suffix(args.family)}.json"


def task_target(base) -> np.ndarray:
    """The task's own steering target (:meth:`snake_env.tasks.Task.steering_target`)."""
    return base.task.steering_target(base._state)


def steering_policy(env: gym.Env, gait: np.ndarray, gain: float, turn_index: int = 2):
    """``obs -> action``: the gait steered at the path point
    (:attr:`snake_env.tasks.PathTask.steering_lookahead` body lengths ahead)."""
    return bearing_policy(env, gait, gain, task_target, turn_index)


def gain_runs(env: gym.Env, env_id: str, policy_for, seeds: range):
    """For every gain of :data:`GAINS`: ``(gain, records, final infos, summary)``.

    ``policy_for(gain)`` is the yardstick's policy; every gain runs ``seeds``; the summary is
    the episode means ``snake evaluate`` reports (``agents.episodes.summarize``).
    """
    for gain in GAINS:
        records = [rollout(env, policy_for(gain), seed) for seed in seeds]
        finals = [r.pop("final_info") for r in records]
        yield gain, records, finals, summarize(records, env_id, {})


def episode_rows(records: list[dict]) -> list[dict]:
    """Each episode's seed, success and length, as the yardsticks' JSON lists them."""
    return [
        {"seed": r["seed"], "is_success": r["is_success"], "length": r["length"]} for r in records
    ]


def main() -> None:
    """Run every gain on the same seeds; write the JSON and print a table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--first-seed", type=int, default=FIRST_SEED)
    add_family_args(ap, "path_steering")
    args = ap.parse_args()
    out_path = family_output(args, "path_steering")
    env = gym.make(ENV_ID, shape=args.family)
    gait, source, index = family_gait(env, args.family)
    results = {}
    try:
        seeds = range(args.first_seed, args.first_seed + args.episodes)
        runs = gain_runs(env, ENV_ID, lambda gain: steering_policy(env, gait, gain, index), seeds)
        for gain, records, finals, summary in runs:
            m = summary["metrics"]
            row = {
                "success_rate": summary["success_rate"],
                "lateral_error": m["lateral_error"],
                "lateral_error_max": m["lateral_error_max"],
                "completion_time": None if np.isnan(m["completion_time"]) else m["completion_time"],
                "path_progress_final": float(np.mean([f["path_progress"] for f in finals])),
                "per_episode": episode_rows(records),
            }
            results[str(gain)] = row
            ct = row["completion_time"]
            print(
                f"gain {gain}: success {row['success_rate']:.0%}, lateral error "
                f"{row['lateral_error']:.3f} m (max {row['lateral_error_max']:.3f}), "
                f"completion {ct if ct is None else round(ct, 1)} s, "
                f"progress {row['path_progress_final']:.2f}",
                flush=True,
            )
    finally:
        env.close()
    best = max(results, key=lambda g: (results[g]["success_rate"], -results[g]["lateral_error"]))
    print(f"tuned gain: {best}")
    meta = run_meta(
        env_id=ENV_ID,
        episodes=args.episodes,
        first_seed=args.first_seed,
        lookahead=LOOKAHEAD,
        family=args.family,
        gait=source,
        gait_action=[float(x) for x in gait],
        corridor_body_lengths=env.unwrapped.task.corridor,
    )
    out = {"meta": meta, "gains": results, "best": best}
    out_path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {out_path}")


if __name__ == "__main__":
    main()
