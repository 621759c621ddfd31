"""Env steps/s of this checkout's default physics against v4's, side by side, every family.

Two worker processes, one importing this checkout's ``snake_env`` (``SnakeForward`` of
:data:`~benchmarks.common.ENV_VERSION` at its defaults, each family at its own rate) and one
importing the v4 release's (``SnakeForward-v4`` as it shipped, at :data:`V4_COMMIT`, checked
out into a temporary git worktree unless
``--v4-source`` names one), each build one env per family at its committed scripted gait (8
segments) and run blocks of ``--steps`` env steps on command. The blocks alternate between the
two (the order flips every round), ``--rounds`` rounds, so both see the same machine; the table
gives each side's median steps/s and the median of the paired ratios (now / v4).

Then, per side and family, one block under cProfile splits an env step's time into
``stepSimulation``, the friction (the contact query, base state, kernel and force pushes of
``apply_friction``), the motor command (``setJointMotorControlArray``), the joint-state reads
(``getJointStates``) and the rest of the step (curve fit, set points, observation, reward), as
time per physics substep (cProfile's overhead inflates the Python parts: read the shares, not
the absolute figures).

    python -m benchmarks.physics.throughput        # -> results/env_throughput_v7.json
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from benchmarks.common import (
    ENV_ID,
    ENV_VERSION,
    FAMILIES,
    REPO,
    RESULTS,
    env_id,
    run_meta,
    scripted_gaits,
)

NOW = ENV_VERSION

#: The v4 release: the last commit whose default physics was v4's.
V4_COMMIT = "a91e0e7"

#: The worker (run with ``python -c``, so the same code runs against either checkout).
WORKER = r"""
import cProfile, json, pstats, sys, time
import gymnasium as gym
import numpy as np
import snake_env  # noqa: F401

env_id, gaits = sys.argv[1], json.loads(sys.argv[2])
envs = {}

def get(f):
    if f not in envs:
        env = gym.make(env_id, shape=f)
        fam = env.unwrapped.controller.family
        a = fam.to_normalized(np.array([gaits[f][p.name] for p in fam.params]))
        env.reset(seed=0)
        envs[f] = [env, a.astype(np.float32), 1]
        block(f, 5)
    return envs[f]

def block(f, n):
    env, a, seed = envs[f]
    for _ in range(n):
        _, _, term, trunc, _ = env.step(a)
        if term or trunc:
            env.reset(seed=seed)
            envs[f][2] = seed = seed + 1

CATEGORIES = {
    "stepSimulation": ("stepSimulation",),
    "friction": ("apply_friction", "_apply_friction"),
    "motor command": ("setJointMotorControlArray",),
    "state reads": ("getJointStates",),
}

print("ready", flush=True)
for line in sys.stdin:
    cmd, f, n = line.split()
    n = int(n)
    get(f)
    if cmd == "run":
        t = time.perf_counter()
        block(f, n)
        print(json.dumps({"seconds": time.perf_counter() - t}), flush=True)
    else:
        prof = cProfile.Profile()
        t = time.perf_counter()
        prof.enable()
        block(f, n)
        prof.disable()
        total = time.perf_counter() - t
        stats = pstats.Stats(prof).stats
        out = {}
        for cat, names in CATEGORIES.items():
            out[cat] = sum(v[3] for k, v in stats.items() if (
                any(k[2] == n or k[2].endswith("." + n + ">") for n in names))
                and (cat != "friction" or "robot.py" in k[0]))
        out["rest of the step"] = total - sum(out.values())
        substeps = n * envs[f][0].unwrapped.frame_skip
        print(json.dumps({"total": total, "substeps": substeps,
                          "us_per_substep": {k: 1e6 * v / substeps for k, v in out.items()},
                          "frame_skip": envs[f][0].unwrapped.frame_skip}), flush=True)
"""


class Worker:
    """One worker process: an env per family from one checkout's ``snake_env``."""

    def __init__(self, source: Path | None, env_id: str, gaits: dict) -> None:
        env = dict(os.environ)
        if source is not None:
            env["PYTHONPATH"] = str(source)
        self.proc = subprocess.Popen(
            [sys.executable, "-c", WORKER, env_id, json.dumps(gaits)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            env=env,
            cwd=tempfile.gettempdir(),  # not this checkout: PYTHONPATH decides the snake_env
        )
        if self.proc.stdout.readline().strip() != "ready":
            raise SystemExit(f"throughput: the worker for {env_id} did not start")

    def ask(self, cmd: str, family: str, steps: int) -> dict:
        """Run ``cmd`` (``run`` or ``profile``) for ``steps`` env steps of ``family``."""
        self.proc.stdin.write(f"{cmd} {family} {steps}\n")
        self.proc.stdin.flush()
        return json.loads(self.proc.stdout.readline())

    def close(self) -> None:
        """End the worker."""
        self.proc.stdin.close()
        self.proc.wait()


def v4_checkout(path: Path) -> Path:
    """A worktree of :data:`V4_COMMIT` at ``path`` (made if missing)."""
    if not (path / "snake_env" / "__init__.py").is_file():
        subprocess.run(
            ["git", "worktree", "add", "--detach", str(path), V4_COMMIT],
            cwd=REPO,
            check=True,
            capture_output=True,
        )
    return path


def main() -> None:
    """Alternate the blocks, profile once per side and family, print and write the tables."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=100, help="env steps per block")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--families", nargs="+", default=list(FAMILIES))
    ap.add_argument("--v4-source", type=Path, help="a checkout of the v4 release")
    ap.add_argument("--out", type=Path, default=RESULTS / f"env_throughput_{NOW}.json")
    args = ap.parse_args()
    gaits = scripted_gaits(tuple(args.families))
    source = args.v4_source or v4_checkout(Path(tempfile.gettempdir()) / "snake_env_v4")
    sides = {
        "v4": Worker(source, env_id("Forward", "v4"), gaits),
        NOW: Worker(None, ENV_ID, gaits),
    }
    rates: dict[str, dict[str, list[float]]] = {f: {s: [] for s in sides} for f in args.families}
    for f in args.families:  # warm-up: the envs are built and stepped once
        for w in sides.values():
            w.ask("run", f, 5)
    for r in range(args.rounds):
        order = list(sides) if r % 2 == 0 else list(sides)[::-1]
        for f in args.families:
            for s in order:
                rates[f][s].append(args.steps / sides[s].ask("run", f, args.steps)["seconds"])
    table = {}
    print(f"| family | v4 steps/s | {NOW} steps/s | {NOW} / v4 (median of pairs, min-max) |")
    print("|---|---:|---:|---|")
    for f in args.families:
        pairs = [b / a for a, b in zip(rates[f]["v4"], rates[f][NOW], strict=True)]
        table[f] = {
            "v4_steps_per_s": statistics.median(rates[f]["v4"]),
            f"{NOW}_steps_per_s": statistics.median(rates[f][NOW]),
            "ratio": statistics.median(pairs),
            "ratio_min": min(pairs),
            "ratio_max": max(pairs),
            "blocks": rates[f],
        }
        t = table[f]
        print(
            f"| {f} | {t['v4_steps_per_s']:.0f} | {t[f'{NOW}_steps_per_s']:.0f} | {t['ratio']:.2f} "
            f"({t['ratio_min']:.2f}-{t['ratio_max']:.2f}) |",
            flush=True,
        )
    profile = {f: {s: sides[s].ask("profile", f, args.steps) for s in sides} for f in args.families}
    cats = list(next(iter(profile.values()))["v4"]["us_per_substep"])
    print(f"\nTime per physics substep (us, cProfile), v4 -> {NOW}:")
    print("| family | substeps per step | " + " | ".join(cats) + " |")
    print("|---|---|" + "---:|" * len(cats))
    for f, p in profile.items():
        cells = [
            f"{p['v4']['us_per_substep'][c]:.0f} -> {p[NOW]['us_per_substep'][c]:.0f}" for c in cats
        ]
        print(f"| {f} | {p['v4']['frame_skip']} -> {p[NOW]['frame_skip']} | {' | '.join(cells)} |")
    for w in sides.values():
        w.close()
    meta = run_meta(
        env_id=f"{ENV_ID} vs {env_id('Forward', 'v4')} at {V4_COMMIT}",
        steps_per_block=args.steps,
        rounds=args.rounds,
        segments=8,
    )
    args.out.write_text(
        json.dumps({"meta": meta, "throughput": table, "profile": profile}, indent=1)
    )
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
