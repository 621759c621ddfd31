"""Where does the timestep error of the Bezier gait come from? Friction variants at 120 / 960 Hz.

``benchmarks/physics_convergence.py`` finds the committed scripted Bezier gait 16-22 % slower at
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

The patches are diagnostic, scoped to this script (restored after each run).

    .venv/bin/python benchmarks/friction_timestep.py   # -> results/friction_timestep.json
"""

from __future__ import annotations

import argparse
import contextlib
from collections.abc import Iterator
from pathlib import Path

from physics_convergence import ENV_ID, ROOT, run_gait, run_meta, scripted_gaits  # siblings

import snake_env.robot as robot_module
from agents.formatting import write_json

RATES = ((120.0, 50), (960.0, 100))


@contextlib.contextmanager
def patched(apply: object) -> Iterator[None]:
    """``SnakeRobot._apply_friction`` replaced by ``apply`` (None: left as it is)."""
    original = robot_module.SnakeRobot._apply_friction
    try:
        if apply is not None:
            robot_module.SnakeRobot._apply_friction = apply
        yield
    finally:
        robot_module.SnakeRobot._apply_friction = original


@contextlib.contextmanager
def variant(name: str) -> Iterator[dict[str, str]]:
    """Patch the friction for ``name``; yield the env kwargs it needs."""
    eps, apply = robot_module.FRICTION_EPS, robot_module.SnakeRobot._apply_friction

    def without_extrapolation(self: robot_module.SnakeRobot, *args: object) -> None:
        self._prev_twist = None
        return apply(self, *args)

    def measured_rates(
        self: robot_module.SnakeRobot, cid: int, states: list, _set: list, _rate: list
    ) -> None:
        self._kp_rate = 0.0  # aim = the "set-point rate" passed: the measured joint rates
        return apply(self, cid, states, [s[0] for s in states], [s[1] for s in states])

    swap = {"no twist extrapolation": without_extrapolation, "measured joint rates": measured_rates}
    try:
        if name.startswith("smoothing "):
            robot_module.FRICTION_EPS = float(name.split()[1])
        with patched(swap.get(name)):
            yield {"friction": "pybullet"} if name == "pybullet friction" else {}
    finally:
        robot_module.FRICTION_EPS = eps


def main() -> None:
    """Run every variant at both rates, write the JSON and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shape", default="bezier")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--steps", type=int, default=150)
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "friction_timestep.json")
    args = ap.parse_args()
    seeds = list(range(args.seeds))
    gait = scripted_gaits((args.shape,))[args.shape]
    names = (
        "default",
        "smoothing 0.03",
        "smoothing 0.1",
        "no twist extrapolation",
        "measured joint rates",
        "pybullet friction",
    )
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
