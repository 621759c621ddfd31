"""Rate scan (v1-v4's convergence table): the scripted gaits at 1x / 2x / 8x the physics rate.

Since v5 the convergence table of record is :mod:`benchmarks.physics.convergence` (every
family, scripted and learned, against a committed 8x reference); this is the older scan, kept
for its ``--scan``, ``--ladder`` and ``--spread`` tables.


Each shape family's committed scripted gait (:data:`benchmarks.common.FAMILIES`,
docs/RESULTS.md section 4; v3's run used only the serpenoid and sidewinding, at gaits tuned on
v2) runs 200 steps from 5 reset
seeds at ``physics_hz`` = 1x, 2x and 8x the setting under test (:data:`REF_MULTIPLIER`; 4x
before v3); 1x and 2x use its ``solver_iterations``, the reference uses 100. Per gait and
setting the table gives the mean forward velocity (m/s, along the initial heading: what the
reward pays), the mean horizontal COM speed (m/s), the net speed (start-to-end travel per
second), the mean power (W) and env steps/s. Target (issue 10): at the env's defaults, every
gait within 5 % of the reference's speed and 10 % of its power (on v4 the serpenoid and
sidewinding meet it, rolling, Bezier and modes do not). "Speed" is the horizontal COM speed.
The forward velocity is printed beside it but not held to the tolerance: it is speed x
cos(angle between the travel and the initial head heading), and that angle is large for some
gaits (sidewinding travels up to 60 deg off its
initial head heading, depending on the reset phase; the tuned serpenoid turns, so its travel
direction drifts), where a change of a few degrees of direction moves the cosine by several
per cent (the ``--spread`` section prints the angles).

``--ladder`` runs every gait at 1x, 2x, 4x, 8x and 16x the default rate, against the 16x
rung, to see whether the reference itself has converged.

``--scan`` also tries other (physics_hz, solver_iterations) pairs, each against its own 8x
reference, to show the defaults are the cheapest pair that passes. ``--spread`` runs the
sidewinding gait from 10 reset seeds and reports the spread of its speed and of the angle
between the initial heading and the direction of travel (issue 10, item 5).

Usage: ``python -m benchmarks.physics.rate_scan [--scan] [--spread] [--ladder] [--out FILE]``
(``--seeds N --families F ...`` for a shorter run).
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from benchmarks.common import ENV_ID, FAMILIES, RESULTS, run_meta, scripted_gaits
from benchmarks.physics.convergence import REF_ITERATIONS, env_defaults, run_gait

# The shape families run (FAMILIES), each at its committed scripted gait (benchmarks/results/
# sweeps/scripted/, the gaits of docs/RESULTS.md section 4). v3's run used the serpenoid and
# sidewinding gaits tuned on v2 (in its JSON's meta).

SPEED_TOL, POWER_TOL = 0.05, 0.10
#: The reference rate, as a multiple of the setting under test. 8x since v3: with the env's
#: explicit Coulomb friction the 4x rung was itself 7.7 % off the 16x one for the serpenoid
#: (the rates 1x..16x scatter by a few per cent around the limit instead of converging
#: monotonically; ``--ladder`` shows it), so 4x was no reference.
REF_MULTIPLIER = 8


def convergence(
    hz: float, iterations: int, seeds: list[int], gaits: Mapping[str, Mapping[str, float]]
) -> list[dict]:
    """The 1x / 2x / 8x table for every gait of ``gaits`` at base setting ``(hz, iterations)``."""
    out = []
    for shape, gait in gaits.items():
        settings = [(hz, iterations), (2 * hz, iterations), (REF_MULTIPLIER * hz, REF_ITERATIONS)]
        res = [run_gait(shape, gait, seeds, physics_hz=h, solver_iterations=i) for h, i in settings]
        ref = res[-1]
        labels = ("1x", "2x", f"{REF_MULTIPLIER}x")
        for (h, i), r, mult in zip(settings, res, labels, strict=True):
            row = {
                "shape": shape,
                "rate": mult,
                "physics_hz": h,
                "solver_iterations": i,
                **{k: r[k] for k in ("forward_velocity", "speed", "net_speed", "power")},
                "steps_per_s": r["steps_per_s"],
                "forward_velocity_err": r["forward_velocity"] / ref["forward_velocity"] - 1,
                "speed_err": r["speed"] / ref["speed"] - 1,
                "net_speed_err": r["net_speed"] / ref["net_speed"] - 1,
                "power_err": r["power"] / ref["power"] - 1,
                "per_seed": r["per_seed"],
            }
            row["within_tolerance"] = bool(
                abs(row["speed_err"]) <= SPEED_TOL and abs(row["power_err"]) <= POWER_TOL
            )
            out.append(row)
    return out


def print_table(rows: list[dict]) -> None:
    """Markdown table of a convergence run."""
    print(
        "| gait | rate | physics_hz | iters | fwd m/s (err) | speed m/s (err) "
        "| net speed m/s (err) | power W (err) | steps/s |"
    )
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        print(
            f"| {r['shape']} | {r['rate']} | {r['physics_hz']:.0f} | {r['solver_iterations']} "
            f"| {r['forward_velocity']:.3f} ({100 * r['forward_velocity_err']:+.1f} %) "
            f"| {r['speed']:.3f} ({100 * r['speed_err']:+.1f} %) "
            f"| {r['net_speed']:.3f} ({100 * r['net_speed_err']:+.1f} %) "
            f"| {r['power']:.2f} ({100 * r['power_err']:+.1f} %) | {r['steps_per_s']:.0f} |",
            flush=True,
        )


def main() -> None:
    """Run the tables and write the JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scan", action="store_true", help="also try other (hz, iterations) pairs")
    ap.add_argument("--spread", action="store_true", help="sidewinding over 10 reset seeds")
    ap.add_argument(
        "--ladder", action="store_true", help="also 1x..16x the default rate (slow: 16x is 1920 Hz)"
    )
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument(
        "--families", nargs="+", default=list(FAMILIES), help="shape families (default: all)"
    )
    ap.add_argument("--out", type=Path, default=RESULTS / "physics_rate_scan.json")
    args = ap.parse_args()
    seeds = list(range(args.seeds))
    defaults = env_defaults()
    gaits = scripted_gaits(tuple(args.families))
    result: dict[str, object] = {
        "meta": run_meta(env_id=ENV_ID, seeds=seeds, steps=200, defaults=defaults, gaits=gaits)
    }
    print(f"defaults: {defaults}")
    rows = convergence(defaults["physics_hz"], defaults["solver_iterations"], seeds, gaits)
    print_table(rows)
    ok = all(r["within_tolerance"] for r in rows if r["rate"] == "1x")
    print(f"defaults within tolerance (speed {SPEED_TOL:.0%}, power {POWER_TOL:.0%}): {ok}")
    result["defaults"] = rows
    if args.scan:
        scan = {}
        for hz, it in ((60.0, 50), (120.0, 10), (120.0, 20), (240.0, 50)):
            if (hz, it) == (defaults["physics_hz"], defaults["solver_iterations"]):
                continue
            print(f"\nscan: physics_hz={hz:.0f}, solver_iterations={it}")
            r = convergence(hz, it, seeds, gaits)
            print_table(r)
            scan[f"{hz:.0f}/{it}"] = r
        result["scan"] = scan
    if args.ladder:
        print("\nladder: the default rate doubled up to 16x (100 iterations above 1x)")
        ladder = []
        hz0, it0 = defaults["physics_hz"], defaults["solver_iterations"]
        for shape, gait in gaits.items():
            rungs = [(hz0 * 2**k, it0 if k == 0 else REF_ITERATIONS) for k in range(5)]
            res = [
                run_gait(shape, gait, seeds, physics_hz=h, solver_iterations=i) for h, i in rungs
            ]
            top = res[-1]
            for (h, i), r in zip(rungs, res, strict=True):
                row = {"shape": shape, "physics_hz": h, "solver_iterations": i}
                row.update({k: r[k] for k in ("forward_velocity", "speed", "power")})
                row["speed_vs_16x"] = r["speed"] / top["speed"] - 1
                row["power_vs_16x"] = r["power"] / top["power"] - 1
                ladder.append(row)
                print(
                    f"  {shape} {h:.0f} Hz: speed {r['speed']:.3f} m/s "
                    f"({100 * row['speed_vs_16x']:+.1f} % vs 16x), power {r['power']:.2f} W "
                    f"({100 * row['power_vs_16x']:+.1f} %)",
                    flush=True,
                )
        result["ladder"] = ladder
    if args.spread:
        spread_seeds = list(range(10))
        print("\nsidewinding over 10 reset seeds (defaults)")
        res = run_gait("sidewinding", scripted_gaits(("sidewinding",))["sidewinding"], spread_seeds)
        for r in res["per_seed"]:
            print(
                f"  seed {r['seed']}: fwd {r['forward_velocity']:+.3f} m/s, speed "
                f"{r['speed']:.3f} m/s, travel vs heading "
                f"{r['travel_vs_heading_deg']:+.0f} deg"
            )
        for k in ("forward_velocity", "speed"):
            vals = [r[k] for r in res["per_seed"]]
            print(
                f"  {k}: mean {np.mean(vals):.3f}, std {np.std(vals):.3f}, "
                f"range {min(vals):.3f}..{max(vals):.3f}"
            )
        result["spread"] = res
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
