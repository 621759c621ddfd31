"""Physics convergence of the env's default physics: every curve family, scripted and learned.

The cases (:data:`CASES`): each shape family's committed scripted gait (docs/RESULTS.md section
4), its fastest committed learned policy (``families_tuned``, by net travel in its final
evaluation: :data:`LEARNED`), and a second constant gait of its own
(:data:`VARIANTS`, chosen to move, not tuned); the rolling arc at bend 1.75 rad and 1.5 Hz (the
gait v4 was furthest off on); and the helix coiled round SnakePole's pole (the grid's best
peak in ``results/pole_climb.json``; it does not climb). Each runs from 5 reset seeds for 200
steps, at the env's defaults and at the reference: 8x the default rate of the case's family
(:data:`REF_MULTIPLIER`; each family has its own, ``ShapeFamily.physics_hz``: v7's 240 Hz and
rolling's 1920 Hz, so the references run at 1920 and 15360 Hz), 100 solver
iterations, the start-of-substep friction velocity (plain explicit friction, the scheme with the
fewest assumptions).

Per run, the means over the seeds of (:func:`run_case`): the mean step speed (``info
["horizontal_speed"]``), the net travel speed (start-to-end COM displacement per second), the
travel direction (the circular mean of each seed's angle from the heading), the power, the
turning rate (the least-squares slope of the body axis's unwrapped yaw, deg/s: the end-to-end
change would carry the gait's own swing of the axis) and the climb rate (COM height per second).

Tolerances (:func:`compare`, issue 29): step speed and net travel within 5 %, direction within
5 deg, power within 10 %. A gait that turns (net travel below 0.8 of the step speed) is held to
its turning rate (5 %, or 0.25 deg/s absolutely: 5 deg of heading over the episode,
:data:`TURN_ABS_TOL`) instead of its net travel and direction, which are ill-conditioned for a
circling gait. The helix on the pole neither travels nor climbs (its COM rises 0.2-0.3 m as it
coils up in the first second on some seeds, then slides back to the pole's foot), so only its
power and climb rate over the 200 steps are held (``"metrics"`` in its case; its
``success_height`` is out of reach, so no episode ends early).

The reference is expensive (8 x 24 to 8 x 192 substeps per step), so it is committed
(``results/physics_convergence_reference.json``, each case with its setting and provenance;
``--reference`` recomputes the cases named) and the default run, the table and the slow test
(``tests/test_env.py``, ``make test-convergence``) compare against it.

    python -m benchmarks.physics.convergence               # -> results/physics_convergence.json
    python -m benchmarks.physics.convergence --reference   # the 8x runs too (hours)
    python -m benchmarks.physics.convergence --cases serpenoid/scripted --setting physics_hz=240
    python -m benchmarks.physics.convergence --ladder results/convergence_rates/*.json \
        --against results/physics_convergence_reference_v6.json    # v6's rate ladder
"""

from __future__ import annotations

import argparse
import inspect
import json
import math
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from benchmarks.common import (
    ENV_ID,
    FAMILIES,
    POLE_ENV_ID,
    RESULTS,
    gait_action,
    run_meta,
    scripted_gaits,
)
from snake_env.env import SnakeEnv
from snake_env.metrics import net_travel
from snake_env.shapes import default_physics_hz

SEEDS = (0, 1, 2, 3, 4)
STEPS = 200
SPEED_TOL, NET_TOL, ANGLE_TOL_DEG, POWER_TOL, TURN_TOL = 0.05, 0.05, 5.0, 0.10, 0.05
#: Below this ratio of net travel to step speed a gait "turns": its turning rate is held.
TURNING = 0.8
#: The helix's climb rate is held to this (m/s) absolutely: it is near zero, so no ratio.
CLIMB_TOL = 0.005
#: A turning rate within this (deg/s) absolutely is held too, whatever its ratio: 5 deg of
#: heading over a 200-step (20 s) episode, the direction tolerance of a gait that does not
#: turn. 5 % of a slow turn is a fraction of a degree per episode, and a ratio to a turn near
#: zero is ill-conditioned as a circling gait's net travel is (added 2026-12-24, when the
#: re-tuned Bezier's second gait, turning at 1.8 deg/s, was 8.6 % = 0.16 deg/s slow at 240 Hz
#: and 3.4 % at 480 Hz).
TURN_ABS_TOL = ANGLE_TOL_DEG / (STEPS / 10.0)  # 10 Hz: the env's control rate
#: Each metric's tolerance (relative, but deg for the angle and m/s for the climb).
TOLERANCES = {
    "speed": SPEED_TOL,
    "net": NET_TOL,
    "angle": ANGLE_TOL_DEG,
    "power": POWER_TOL,
    "turn": TURN_TOL,
    "rise": CLIMB_TOL,
}
REF_ITERATIONS = 100
#: The reference rate as a multiple of the default (8x since v3; see ``rate_scan``).
REF_MULTIPLIER = 8
REFERENCE = RESULTS / "physics_convergence_reference.json"
#: Each family's fastest committed learned policy by net travel (its ``eval.json``, the
#: sweep's final evaluation), as a folder under :data:`RESULTS`. A family families_tuned has
#: not finished on the current env version keeps an earlier one, moved out of the sweep's
#: folder into ``results/policies/`` (rolling: the v4 sweep's seed 2, run on v7 here).
LEARNED = {
    "serpenoid": "sweeps/families_tuned/trials/003_family=serpenoid_seed=3",
    "sidewinding": "sweeps/families_tuned/trials/005_family=sidewinding_seed=0",
    "rolling": "policies/families_tuned_v4_014_seed=2_family=rolling",
    "bezier": "sweeps/families_tuned/trials/010_family=bezier_seed=0",
    "modes": "sweeps/families_tuned/trials/015_family=modes_seed=0",
}
#: A second constant gait per family: its scripted gait with these parameters changed.
VARIANTS = {
    "serpenoid": {"amplitude": 0.7, "waves": 1.5, "turn": 0.0, "frequency": 0.8},
    "sidewinding": {"amplitude_v": 0.45, "frequency": -0.8},
    "bezier": {"p1y": 0.3, "p3y": -0.3, "frequency": 0.4},
    "modes": {"yaw1": 1.0, "yaw2": 2.0, "frequency": 0.6},
}
#: The helix case: its normalized action (radius, rise per turn, roll frequency).
HELIX_ACTION = (-0.75, -1.0, 0.2)
#: The helix case's ``success_height`` (m): out of reach, so no episode ends on success.
HELIX_NO_SUCCESS = 100.0


def env_defaults(*names: str) -> dict[str, object]:
    """The env's defaults of ``names`` (``physics_hz``, ``solver_iterations`` when none given)."""
    params = inspect.signature(SnakeEnv.__init__).parameters
    return {k: params[k].default for k in names or ("physics_hz", "solver_iterations")}


def run_gait(
    shape: str,
    gait: Mapping[str, float],
    seeds: list[int],
    steps: int = 200,
    **env_kwargs: float,
) -> dict[str, object]:
    """A constant gait's run in the older tables' terms (``rate_scan``, ``friction_*``).

    :func:`run_case` on ``SnakeForward``: per seed the forward velocity, the horizontal speed
    (the mean of the steps' speeds), the net speed, the power and the travel's angle from the
    heading (``travel_vs_heading_deg``); their means over the seeds; and env steps/s.
    """
    case = {"env_id": ENV_ID, "shape": shape, "gait": gait}
    result = run_case(case, tuple(seeds), steps, **env_kwargs)
    rows = [
        {
            "seed": r["seed"],
            "forward_velocity": r["forward"],
            "speed": r["speed"],
            "net_speed": r["net"],
            "power": r["power"],
            "travel_vs_heading_deg": r["angle"],
            "blowup": r["blowup"],
        }
        for r in result["per_seed"]
    ]
    keys = ("forward_velocity", "speed", "net_speed", "power")
    mean = {k: float(np.mean([r[k] for r in rows])) for k in keys}
    return {"per_seed": rows, **mean, "steps_per_s": result["steps_per_s"]}


def case_shape(case: Mapping[str, Any]) -> str:
    """The shape family a case runs (its ``shape``, or the one its env id registers)."""
    if "shape" in case:
        return str(case["shape"])
    spec = gym.spec(str(case["env_id"]).rpartition(":")[2])  # snake_env is imported: no prefix
    return str((spec.kwargs or {}).get("shape", env_defaults("shape")["shape"]))


def default_rate(case: Mapping[str, Any]) -> float:
    """The env's default physics rate (Hz) for the case's family (``ShapeFamily.physics_hz``)."""
    return default_physics_hz(case_shape(case))


def reference_setting(case: Mapping[str, Any]) -> dict[str, object]:
    """The case's reference env kwargs: 8x its default rate, 100 iterations, start-of-substep."""
    return {
        "physics_hz": REF_MULTIPLIER * default_rate(case),
        "solver_iterations": REF_ITERATIONS,
        "friction_velocity": "start",
    }


def cases() -> dict[str, dict[str, Any]]:
    """Every case by name (``family/kind``): its env id, shape and gait, policy or action."""
    gaits = scripted_gaits()
    out: dict[str, dict[str, Any]] = {}
    for family in FAMILIES:
        out[f"{family}/scripted"] = {"env_id": ENV_ID, "shape": family, "gait": gaits[family]}
        out[f"{family}/learned"] = {
            "env_id": ENV_ID,
            "shape": family,
            "policy": str(RESULTS / LEARNED[family]),
        }
        if family in VARIANTS:
            gait = {**gaits[family], **VARIANTS[family]}
            out[f"{family}/variant"] = {"env_id": ENV_ID, "shape": family, "gait": gait}
    out["rolling/bend1.75"] = {
        "env_id": ENV_ID,
        "shape": "rolling",
        "gait": {"bend": 1.75, "frequency": 1.5},
    }
    out["helix/pole"] = {
        "env_id": POLE_ENV_ID,
        "action": list(HELIX_ACTION),
        "metrics": ("power", "rise"),
        # the whole 200 steps: the coil's start-up lifts it 0.26-0.31 m, and an episode that
        # ends on "success" at 0.3 m would make the climb rate that of its first second
        "env_kwargs": {"success_height": HELIX_NO_SUCCESS},
    }
    return out


def body_yaw(env: Any) -> float:
    """The body axis's yaw (rad): the horizontal direction from the COM to the head tip."""
    tip, _ = env.robot.head_pose()
    d = tip[:2] - env._state.com[:2]
    return math.atan2(d[1], d[0])


def run_case(
    case: Mapping[str, Any],
    seeds: tuple[int, ...] = SEEDS,
    steps: int = STEPS,
    **env_kwargs: object,
) -> dict[str, Any]:
    """One case at ``env_kwargs``: the means over ``seeds`` (see the module docstring).

    Args:
        case: an entry of :func:`cases`.
        seeds: the reset seeds.
        steps: the steps per episode (fewer if it ends).
        **env_kwargs: the physics setting (``physics_hz``, ``friction_velocity``, ...).

    Returns:
        ``speed``, ``forward`` (the mean forward velocity, m/s), ``net``, ``angle`` (deg),
        ``power``, ``turn`` (deg/s), ``rise`` (m/s), the per-seed rows and the env steps/s.
    """
    kwargs = {**case.get("env_kwargs", {}), **env_kwargs}
    if "shape" in case:
        kwargs["shape"] = case["shape"]
    env = gym.make(case["env_id"], **kwargs)
    u = env.unwrapped
    policy = None
    if "policy" in case:
        from agents.evaluate import load_model, make_policy
        from agents.run import RunDir

        run = RunDir(Path(case["policy"]))
        policy = make_policy(run, load_model(run, run.load_config()), env)
    elif "gait" in case:
        action = gait_action(env, case["gait"])
    else:
        action = np.asarray(case["action"], dtype=np.float32)
    rows, n, t0 = [], 0, time.perf_counter()
    for seed in seeds:
        obs, _ = env.reset(seed=seed)
        com0 = u._state.com.copy()
        heading = getattr(u.task, "heading", None)
        yaws, speed, power, forward = [body_yaw(u)], [], [], []
        info: dict[str, Any] = {}
        for _ in range(steps):
            obs, _, term, trunc, info = env.step(policy(obs) if policy else action)
            n += 1
            speed.append(info["horizontal_speed"])
            power.append(info["power"])
            forward.append(info["forward_velocity"])
            yaws.append(body_yaw(u))
            if term or trunc:
                break
        duration = len(speed) / u.control_hz
        moved = u._state.com - com0
        travel = net_travel(moved, duration, np.array([1.0, 0, 0]) if heading is None else heading)
        yaw = np.degrees(np.unwrap(yaws))
        t = np.arange(len(yaw)) / u.control_hz
        rows.append(
            {
                "seed": seed,
                "speed": float(np.mean(speed)),
                "forward": float(np.mean(forward)),
                "net": float(travel["net_speed"]),
                "angle": float(travel["travel_angle_deg"]),
                "power": float(np.mean(power)),
                "turn": float(np.polyfit(t, yaw, 1)[0]),
                "rise": float(moved[2] / duration),
                "steps": len(speed),
                "blowup": bool(info.get("physics_blowup", False)),
            }
        )
    steps_per_s = n / (time.perf_counter() - t0)
    env.close()
    out = seed_means(rows, ("speed", "forward", "net", "power", "turn", "rise"))
    out["steps_per_s"] = steps_per_s
    return out


def seed_means(rows: list[dict[str, Any]], keys: Sequence[str]) -> dict[str, Any]:
    """The means over the per-seed ``rows`` of ``keys``, the angle's circular mean, the rows."""
    out: dict[str, Any] = {k: float(np.mean([r[k] for r in rows])) for k in keys}
    rad = np.radians([r["angle"] for r in rows])
    out["angle"] = float(np.degrees(np.arctan2(np.mean(np.sin(rad)), np.mean(np.cos(rad)))))
    out["per_seed"] = rows
    return out


def compare(run: Mapping[str, Any], ref: Mapping[str, Any], metrics=None) -> dict[str, Any]:
    """``run``'s errors against ``ref`` and whether each is within its tolerance.

    Args:
        run: a :func:`run_case` result.
        ref: the reference's result for the same case.
        metrics: the metrics held (default: speed, power and net travel and direction, or the
            turning rate for a gait that turns); the helix's case names its own.

    Returns:
        ``errors`` (relative for speed, net, power and turn; deg for the angle; m/s for the
        climb), ``turning``, ``ok`` per metric and ``within`` (all held metrics ok).
    """
    turning = ref["net"] < TURNING * ref["speed"]
    if metrics is None:
        metrics = ("speed", "power", "turn") if turning else ("speed", "power", "net", "angle")
    errors = {
        "speed": run["speed"] / ref["speed"] - 1,
        "net": run["net"] / ref["net"] - 1,
        "angle": (run["angle"] - ref["angle"] + 180.0) % 360.0 - 180.0,
        "power": run["power"] / ref["power"] - 1,
        "turn": run["turn"] / ref["turn"] - 1 if ref["turn"] else math.inf,
        "rise": run["rise"] - ref["rise"],
    }
    ok = {m: bool(abs(errors[m]) <= TOLERANCES[m]) for m in metrics}
    if "turn" in ok:
        ok["turn"] = ok["turn"] or bool(abs(run["turn"] - ref["turn"]) <= TURN_ABS_TOL)
    return {"errors": errors, "turning": turning, "ok": ok, "within": all(ok.values())}


def worst_held(c: Mapping[str, Any]) -> str:
    """The held metric of a :func:`compare` result furthest out of (or nearest to) tolerance."""
    return max(c["ok"], key=lambda m: abs(c["errors"][m]) / TOLERANCES[m])


def format_error(m: str, v: float) -> str:
    """An error of metric ``m`` as the tables print it (%, deg or mm/s)."""
    if m == "angle":
        return f"{v:+.1f} deg"
    if m == "rise":
        return f"{1000 * v:+.1f} mm/s"
    return f"{100 * v:+.1f} %"


def print_table(rows: list[dict[str, Any]]) -> None:
    """Markdown table: each case's values at the default and its errors vs the reference."""
    print("| case | held | step speed m/s | net m/s | direction deg | turn deg/s | power W | ok |")
    print("|---|---|---:|---:|---:|---:|---:|---|")
    for r in rows:
        d, c = r["default"], r["compare"]
        held = set(c["ok"])

        def cell(m: str, value: str, c=c, held=held) -> str:
            mark = "" if m not in held else (" ✓" if c["ok"][m] else " ✗")
            return f"{value} ({format_error(m, c['errors'][m])}){mark}"

        cells = [
            cell("speed", f"{d['speed']:.3f}"),
            cell("net", f"{d['net']:.3f}"),
            cell("angle", f"{d['angle']:+.0f}"),
            cell("turn", f"{d['turn']:+.1f}"),
            cell("power", f"{d['power']:.2f}"),
        ]
        print(
            f"| {r['case']} | {', '.join(sorted(held))} | {' | '.join(cells)} "
            f"| {'yes' if c['within'] else 'NO'} |",
            flush=True,
        )


def load_reference(path: Path = REFERENCE) -> dict[str, Any]:
    """The committed reference runs by case name (each with its ``"setting"`` and ``"meta"``)."""
    if not path.is_file():
        raise SystemExit(f"no reference at {path}: run with --reference first")
    return json.loads(path.read_text(encoding="utf-8"))


def run_rate(table: Mapping[str, Any], row: Mapping[str, Any]) -> float:
    """The physics rate (Hz) a row of a written table was run at (its own, else the table's)."""
    return float((row.get("setting") or table["meta"]["setting"])["physics_hz"])


def print_ladder(paths: list[Path], ref: Mapping[str, Any]) -> dict[str, dict[float, Any]]:
    """Markdown table: each case's worst held error at every rate the tables ``paths`` ran.

    Each row is compared again against ``ref`` (today's reference), so tables written against
    an older one still count. A cell is the held metric furthest out of (or nearest to) its
    tolerance, as a fraction of the tolerance (``<= 1`` is within), with ✓ / ✗.
    """
    all_cases = cases()
    ladder: dict[str, dict[float, Any]] = {}
    for path in paths:
        table = json.loads(path.read_text(encoding="utf-8"))
        for row in table["rows"]:
            name = row["case"]
            c = compare(row["default"], ref[name], all_cases[name].get("metrics"))
            worst = worst_held(c)
            ladder.setdefault(name, {})[run_rate(table, row)] = {
                "metric": worst,
                "error": c["errors"][worst],
                "share": abs(c["errors"][worst]) / TOLERANCES[worst],
                "within": c["within"],
            }
    rates = sorted({hz for by_rate in ladder.values() for hz in by_rate})
    print("| case | " + " | ".join(f"{hz:.0f} Hz" for hz in rates) + " |")
    print("|---|" + "---|" * len(rates))
    for name in sorted(ladder):
        cells = []
        for hz in rates:
            r = ladder[name].get(hz)
            mark = "" if r is None else "✓" if r["within"] else "✗"
            cells.append(
                "" if r is None else f"{r['metric']} {format_error(r['metric'], r['error'])} {mark}"
            )
        print(f"| {name} | " + " | ".join(cells) + " |")
    return ladder


def main() -> None:
    """Run the default (and with ``--reference`` the reference), print and write the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reference", action="store_true", help="recompute the 8x reference")
    ap.add_argument("--cases", nargs="+", help="only these cases (default: all)")
    ap.add_argument(
        "--setting",
        nargs="*",
        default=[],
        help="env kwargs for the run instead of the defaults, e.g. physics_hz=240",
    )
    ap.add_argument("--out", type=Path, default=RESULTS / "physics_convergence.json")
    ap.add_argument(
        "--ladder",
        nargs="+",
        type=Path,
        help="print the worst held error per case and rate of these written tables, and stop",
    )
    ap.add_argument(
        "--against",
        type=Path,
        default=REFERENCE,
        help="the reference file --ladder compares with (e.g. an earlier version's)",
    )
    args = ap.parse_args()
    if args.ladder:
        print_ladder(args.ladder, load_reference(args.against))
        return
    all_cases = cases()
    names = args.cases or list(all_cases)
    unknown = sorted(set(names) - set(all_cases))
    if unknown:
        raise SystemExit(f"unknown cases {unknown}; choose from {sorted(all_cases)}")
    setting: dict[str, object] = {}
    for item in args.setting:
        key, _, value = item.partition("=")
        try:
            setting[key] = json.loads(value)
        except json.JSONDecodeError:
            setting[key] = value
    if args.reference:
        ref = load_reference() if REFERENCE.is_file() else {}
        for name in names:
            ref_setting = reference_setting(all_cases[name])
            print(f"reference {name} at {ref_setting} ...", flush=True)
            ref[name] = {
                **run_case(all_cases[name], **ref_setting),
                "setting": ref_setting,
                "meta": run_meta(env_id=all_cases[name]["env_id"], seeds=list(SEEDS)),
            }
            REFERENCE.write_text(json.dumps(ref, indent=1))  # each case as it finishes
    ref = load_reference()
    rows = []
    for name in names:
        case = all_cases[name]
        result = run_case(case, **setting)
        rows.append(
            {
                "case": name,
                "setting": setting or {"physics_hz": default_rate(case)},
                "default": result,
                "reference": ref[name],
                "compare": compare(result, ref[name], case.get("metrics")),
            }
        )
    print(
        f"\nsetting: {setting or 'the defaults (each family its own physics_hz)'}; reference: "
        "8x the default rate, 100 iterations, the start-of-substep velocity"
    )
    print_table(rows)
    within = all(r["compare"]["within"] for r in rows)
    print(f"every case within tolerance: {within}")
    meta = run_meta(
        env_id=ENV_ID,
        seeds=list(SEEDS),
        steps=STEPS,
        setting=setting or env_defaults("friction_velocity", "solver_iterations"),
        physics_hz={name: default_rate(all_cases[name]) for name in names},
        reference={name: ref[name]["setting"] for name in names},
    )
    args.out.write_text(json.dumps({"meta": meta, "rows": rows}, indent=1))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
