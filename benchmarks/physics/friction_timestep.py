"""Where does the timestep error of the Bezier gait come from? Friction variants at 120 / 960 Hz.

``benchmarks/physics/convergence.py`` finds the committed scripted Bezier gait 16-22 % slower at
the default 120 Hz than at 960 Hz on ``SnakeForward-v4``, where the serpenoid is within 1 %.
This script runs that gait (2 reset seeds, 150 steps) at both rates with one part of the env's
explicit Coulomb friction changed at a time, to see which part carries the error:

- ``default``: the env as it is;
- ``smoothing 0.03``: the Coulomb law's sign smoothed over 0.03 m/s instead of
  ``snake_env.robot.FRICTION_EPS`` = 0.01 (a stiffer explicit law is the usual suspect);
- ``smoothing 0.1``: over 0.1 m/s (wider than the explicit law's stick-slip chatter, about
  mu g dt = 0.025 m/s per substep at 120 Hz);
- ``no twist extrapolation``: friction for the head's twist at the start of the substep, not
  extrapolated from the last two (the extrapolation amplifies a velocity that alternates);
- ``measured joint rates``: the joints at their measured start-of-substep rates instead of the
  rate their motors aim for;
- ``pybullet friction``: PyBullet's own contact friction (``friction="pybullet"``, implicit in
  its contact solve) instead of the env's.

The variants are friction strategies run through the robot's public hook
(:func:`snake_env.robot.use_friction`), for the run only; the env's own friction is untouched.

    .venv/bin/python -m benchmarks.physics.friction_timestep   # -> results/friction_timestep.json
    (``--seeds 1 --steps 20`` for a short run)
"""

from __future__ import annotations

import argparse
import contextlib
import functools
from collections.abc import Iterator
from pathlib import Path

from agents.formatting import write_json
from benchmarks.common import ENV_ID, RESULTS, run_meta, scripted_gaits
from benchmarks.physics.convergence import run_gait
from snake_env.robot import FrictionHook, SnakeRobot, use_friction

RATES = ((120.0, 50), (960.0, 100))
#: The variants, in the table's order.
VARIANTS = (
    "default",
    "smoothing 0.03",
    "smoothing 0.1",
    "no twist extrapolation",
    "measured joint rates",
    "pybullet friction",
)


def smoothed(robot: SnakeRobot, *args: list, eps: float) -> object:
    """The env's friction with its sign smoothed over ``eps`` (m/s)."""
    return robot.apply_friction(*args, eps=eps)


def without_extrapolation(robot: SnakeRobot, *args: list) -> object:
    """The env's friction for the head's twist at the substep's start (no extrapolation)."""
    robot.prev_twist = None
    return robot.apply_friction(*args)


def measured_rates(robot: SnakeRobot, cid: int, states: list, _set: list, _rate: list) -> object:
    """The env's friction with the joints at their measured start-of-substep rates."""
    robot.kp_rate = 0.0  # aim = the "set-point rate" passed: the measured joint rates
    return robot.apply_friction(cid, states, [s[0] for s in states], [s[1] for s in states])


def hook(name: str) -> FrictionHook | None:
    """The friction strategy of variant ``name`` (``None``: the env's own friction)."""
    if name.startswith("smoothing "):
        return functools.partial(smoothed, eps=float(name.split()[1]))
    return {
        "no twist extrapolation": without_extrapolation,
        "measured joint rates": measured_rates,
    }.get(name)


@contextlib.contextmanager
def variant(name: str) -> Iterator[dict[str, str]]:
    """Run the friction of variant ``name`` inside the block; yield the env kwargs it needs."""
    with use_friction(hook(name)):
        yield {"friction": "pybullet"} if name == "pybullet friction" else {}


def main() -> None:
    """Run every variant at both rates, write the JSON and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shape", default="bezier")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--steps", type=int, default=150)
    ap.add_argument("--out", type=Path, default=RESULTS / "friction_timestep.json")
    args = ap.parse_args()
    seeds = list(range(args.seeds))
    gait = scripted_gaits((args.shape,))[args.shape]
    names = VARIANTS
    rows = []
    print("| variant | net speed 120 Hz | net speed 960 Hz | error | power 120 / 960 Hz |")
    print("|---|---:|---:|---:|---:|")
    for name in names:
        cells = {}
        for hz, iterations in RATES:
            with variant(name) as kwargs:
                cells[hz] = run_gait(
                    args.shape,
                    gait,
                    seeds,
                    steps=args.steps,
                    physics_hz=hz,
                    solver_iterations=iterations,
                    **kwargs,
                )
        lo, hi = cells[120.0], cells[960.0]
        err = lo["net_speed"] / hi["net_speed"] - 1
        rows.append(
            {
                "variant": name,
                "net_speed_120": lo["net_speed"],
                "net_speed_960": hi["net_speed"],
                "net_speed_err": err,
                "power_120": lo["power"],
                "power_960": hi["power"],
            }
        )
        print(
            f"| {name} | {lo['net_speed']:.3f} | {hi['net_speed']:.3f} | {100 * err:+.1f} % "
            f"| {lo['power']:.2f} / {hi['power']:.2f} |",
            flush=True,
        )
    meta = run_meta(env_id=ENV_ID, shape=args.shape, gait=gait, seeds=seeds, steps=args.steps)
    write_json({"meta": meta, "rows": rows}, args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
