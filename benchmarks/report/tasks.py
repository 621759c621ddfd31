"""Section 8: the tasks and grounds of issue 13 -- SnakePath and terrain, scripted and learned."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from benchmarks.report.common import (
    LABEL,
    RESULTS,
    episode_velocities,
    fmt,
    fmt_stats,
    read_json,
    rel,
    stats,
)
from benchmarks.report.data import SweepResult
from benchmarks.report.learning import cases, setup_line
from snake_env.terrain import TERRAINS


def _made(meta: Mapping[str, Any]) -> str:
    commit = meta.get("commit", "n/a")
    return f"`{meta.get('env_id', 'n/a')}`, {str(meta.get('date', 'n/a'))[:10]}, commit {commit}"


def _yardstick_gait(meta: Mapping[str, Any]) -> str:
    """What a steering yardstick's JSON says it steered."""
    if meta.get("family", "serpenoid") == "serpenoid":
        return f"the `make train` serpenoid gait ({meta.get('gait')})"
    return f"{meta.get('gait')} (steered by `yaw0`)"


def _yardsticks(stem: str) -> dict[str, Any]:
    """The committed yardstick files of ``stem`` that are there: file name -> its data.

    The serpenoid's ``<stem>.json`` first, then ``<stem>_<family>.json`` for
    :data:`OTHER_YARDSTICKS` (``benchmarks/gaits/path_steering.py --family``).
    """
    names = [f"{stem}.json", *(f"{stem}_{family}.json" for family in OTHER_YARDSTICKS)]
    found = {name: read_json(RESULTS / name) for name in names}
    return {name: data for name, data in found.items() if data is not None}


def _whose(family: str) -> str:
    """``"the serpenoid's"``-style possessive of a family's label (without "the")."""
    label = LABEL.get(family, family)
    return f"{label}'" if label.endswith("s") else f"{label}'s"


def _tuned(data: Mapping[str, Any] | None) -> Mapping[str, Any] | None:
    """A yardstick file's row at its tuned gain (``"best"``), or None."""
    return (data or {}).get("gains", {}).get(str((data or {}).get("best")))


def _path(
    sweep: SweepResult | None,
    v6: SweepResult | None = None,
    tracking: SweepResult | None = None,
    residual: Mapping[str, SweepResult | None] | None = None,
    pure: Mapping[str, tuple[SweepResult | None, SweepResult | None]] | None = None,
    more: Sequence[tuple[SweepResult, str]] | None = None,
) -> list[str]:
    """SnakePath: the yardsticks, the learned v6 rows (``more``: further serpenoid sweeps with
    their titles, :data:`PATH_PURE_MORE`; ``pure``: family -> its pure-RL stage one and two
    sweeps; ``residual``: family -> its residual sweep), the v4 history (``sweep``)."""
    out = ["### SnakePath", ""]
    yardsticks = _yardsticks("path_steering")
    steering = yardsticks.get("path_steering.json")
    for name, data in yardsticks.items():
        meta = data["meta"]
        family = meta.get("family", "serpenoid")
        gait = _yardstick_gait(meta)
        out += [
            f"Scripted yardstick{'' if family == 'serpenoid' else f', {LABEL.get(family, family)}'}"
            f" (`benchmarks/gaits/path_steering.py`): {gait} with a proportional turn law on "
            f"the heading error to the path point {meta.get('lookahead')} body lengths ahead, "
            f"{meta.get('episodes')} episodes from path seed {meta.get('first_seed', 0)}; "
            "success: arrived with the COM never more than "
            f"{meta.get('corridor_body_lengths', 'inf')} body lengths off the path; tuned gain "
            f"{data.get('best', 'n/a')} (`benchmarks/results/{name}`, {_made(meta)}):",
            "",
            "| turn gain | success | lateral error (m) | max lateral error (m) "
            "| time to the end (s) |",
            "|---:|---:|---:|---:|---:|",
        ]
        for gain, r in data["gains"].items():
            out.append(
                f"| {gain} | {fmt(r['success_rate'], 2)} | {fmt(r['lateral_error'])} "
                f"| {fmt(r['lateral_error_max'])} | {fmt(r['completion_time'], 2)} |"
            )
        out.append("")

    def learned(result: SweepResult, label: str, family: str = "serpenoid") -> list[str]:
        data = steering if family == "serpenoid" else yardsticks.get(f"path_steering_{family}.json")
        tuned = _tuned(data)
        bars = [] if tuned is None else [*_against(result, tuned, data["best"], family), ""]
        return [*_path_learned(result, label), *bars]

    if v6 is None:
        out += ["The v6 path sweep (`configs/sweeps/path_v6.yaml`) has not been collected yet.", ""]
    else:
        out += learned(v6, "Learned on v6")
    if tracking is not None:
        out += learned(
            tracking,
            "Learned on v6, stage two (each seed's policy above, then the tracking gate; env "
            "steps are this stage's, on top of stage one's above)",
        )
    for result, title in more or []:
        out += learned(result, title)
    for family, (one, two) in (pure or {}).items():
        whose = _whose(family)
        if one is not None:
            out += learned(one, f"Learned on v6, pure PPO on the {whose} gait", family)
        if two is not None:
            out += learned(
                two,
                f"Learned on v6, pure PPO on the {whose} gait, stage two (each seed's policy "
                "above, then the tracking gate; env steps are this stage's)",
                family,
            )
    for family, result in (residual or {}).items():
        if result is not None:
            out += learned(
                result,
                f"Learned, residual on the {_whose(family)} path follower (the env's "
                "`residual`: a zero action is the yardstick at its tuned gain)",
                family,
            )
    if sweep is None:
        return [*out, "The v4 path sweep (`configs/sweeps/path.yaml`) has not been collected.", ""]
    return [*out, *_path_learned(sweep, "History, learned on v4 (success: arrival)")]


def _path_learned(sweep: SweepResult, label: str) -> list[str]:
    done = sorted(sweep.done(), key=lambda t: t.seed)
    out = [
        f"{label}: {setup_line(sweep)} {len(done)} of {len(sweep.trials)} trials finished. "
        "Lateral error and its maximum: means over the episodes; time to the end: the mean over "
        "the successful episodes:",
        "",
        "| trial | env steps | success | lateral error (m) | max lateral error (m) "
        "| time to the end (s) | power (W) |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    for t in done:
        r = t.result
        m = r.get("metrics") or {}
        out.append(
            f"| {t.name} | {t.state.get('num_timesteps')} | {fmt(r.get('success_rate'), 2)} "
            f"| {fmt(m.get('lateral_error'))} | {fmt(m.get('lateral_error_max'))} "
            f"| {fmt(m.get('completion_time'), 2)} | {fmt(r.get('power'))} |"
        )
    out.append("")
    return out


def _against(
    sweep: SweepResult, yardstick: Mapping[str, Any], gain: Any, family: str = "serpenoid"
) -> list[str]:
    """Issue 30's bars for each v6 trial against ``family``'s tuned yardstick on the same seeds."""
    lat, time = yardstick["lateral_error"], yardstick["completion_time"]
    out = [
        f"Against the {_whose(family)} tuned yardstick (gain {gain}: success "
        f"{fmt(yardstick['success_rate'], 2)}, lateral error {fmt(lat)} m, {fmt(time, 2)} s) "
        "on the same seeds, issue 30's bars: "
        f"corridor success >= 0.95, lateral error <= {fmt(lat)} m, time <= 1.1x = "
        f"{fmt(1.1 * time, 2)} s:",
        "",
    ]
    for t in sorted(sweep.done(), key=lambda t: t.seed):
        r, m = t.result, t.result.get("metrics") or {}
        checks = {
            "success": (r.get("success_rate") or 0.0) >= 0.95,
            "lateral error": (m.get("lateral_error") or float("inf")) <= lat,
            "time": (m.get("completion_time") or float("inf")) <= 1.1 * time,
        }
        missed = [k for k, ok in checks.items() if not ok]
        verdict = "meets all three" if not missed else f"misses {', '.join(missed)}"
        out.append(
            f"- {t.name}: {verdict} (lateral error {fmt(m.get('lateral_error'), 4)} m against "
            f"{fmt(lat, 4)} m)."
        )
    return out


def _terrain() -> list[str]:
    out = ["### Terrain", ""]
    data = read_json(RESULTS / "terrain_families.json")
    if data is not None:
        meta, names = data["meta"], list(data["terrains"])
        out += [
            "One constant-action gait per family, set on flat ground and not re-tuned "
            f"(`benchmarks/gaits/terrain_families.py`), reset seeds {meta.get('seeds')}, "
            f"{meta.get('steps')} steps, averaged from step {meta.get('averaged_from_step')} "
            f"(`benchmarks/results/terrain_families.json`, {_made(meta)}). Each cell: forward "
            "velocity along the body axis at reset (uphill, up the stairs) / horizontal speed, "
            "m/s:",
            "",
            "| family (gait) | " + " | ".join(names) + " |",
            "|---|" + "---:|" * len(names),
        ]
        for family, by in data["results"].items():
            src = data["gaits"][family].get("source", "")
            cells = [
                f"{by[t]['forward_velocity']:+.2f} / {by[t]['horizontal_speed']:.2f}"
                if t in by else "n/a"
                for t in names
            ]  # fmt: skip
            out.append(f"| {family} ({src}) | " + " | ".join(cells) + " |")
        out.append("")
    return out


#: The learned-terrain sweeps section 8 merges into one table: ``terrain`` (rough, stairs,
#: pegs), ``terrain_slope`` (its slope column) and ``terrain_tuned`` (sidewinding's tuned config).
TERRAIN_SWEEPS = ("terrain", "terrain_slope", "terrain_tuned")


def scripted_file(sweep_name: str) -> Path:
    """Where ``benchmarks/gaits/terrain_scripted.py`` writes a terrain sweep's starting gaits."""
    suffix = "" if sweep_name == "terrain" else f"_{sweep_name.removeprefix('terrain_')}"
    return RESULTS / f"terrain_scripted{suffix}.json"


def _settings(sweep: SweepResult, family: str) -> str:
    """The base config a terrain sweep's ``family`` trains with (its case's, else the sweep's)."""
    for case in cases(sweep.sweep):
        if case.get("env_kwargs.shape") == family and case.get("base"):
            return str(case["base"])
    return str(sweep.sweep.get("base"))


def _ground(config: Mapping[str, Any]) -> str:
    """A trial's ground: its terrain and the terrain kwargs it sets (``slope (angle 5)``)."""
    kwargs = config.get("env_kwargs") or {}
    extra = ", ".join(f"{k} {v}" for k, v in (kwargs.get("terrain_kwargs") or {}).items())
    name = str(kwargs.get("terrain", "flat"))
    return f"{name} ({extra})" if extra else name


def _terrain_learned(sweeps: list[SweepResult | None]) -> list[str]:
    """The terrain sweeps: mean final speed per ground, family and config, seeds finished."""
    sweeps = [s for s in sweeps if s is not None]
    if not sweeps:
        return ["The terrain sweeps (`configs/sweeps/terrain*.yaml`) have not been collected.", ""]
    by: dict[tuple[str, str, str], list[float]] = {}
    rows: list[tuple[str, str]] = []
    grounds: set[str] = set()
    for sweep in sweeps:
        for t in sweep.trials:
            if t.config:
                grounds.add(_ground(t.config))
                if (t.family, _settings(sweep, t.family)) not in rows:
                    rows.append((t.family, _settings(sweep, t.family)))
        for t in sweep.done():
            key = (_ground(t.config), t.family, _settings(sweep, t.family))
            by.setdefault(key, []).append(t.result["forward_velocity"])
    order = sorted(grounds, key=lambda g: (TERRAINS.index(g.split(" ")[0]), g))
    out = ["Learned, PPO from each family's flat-tuned scripted gait:", ""]
    for sweep in sweeps:
        steps = (sweep.sweep.get("overrides") or {}).get("total_timesteps")
        out.append(
            f"- sweep `{sweep.name}` (`configs/sweeps/{sweep.name}.yaml`): "
            f"{len(sweep.done())} of {len(sweep.trials)} trials finished, "
            f"{steps} steps, {sweep.sweep.get('episodes')} "
            "evaluation episodes each;"
        )
    out += [
        "",
        "Forward velocity, m/s, mean ± std over the finished seeds:",
        "",
        "| family | PPO settings | " + " | ".join(order) + " |",
        "|---|---|" + "---:|" * len(order),
    ]
    for family, base in rows:
        out.append(
            f"| {LABEL.get(family, family)} | `{base}` | "
            + " | ".join(fmt_stats(stats(by.get((g, family, base), []))) for g in order)
            + " |"
        )
    out.append("")
    pairs = []
    for sweep in sweeps:
        gaits = read_json(scripted_file(sweep.name))
        for t in sorted(sweep.done(), key=lambda t: t.name):
            g = ((gaits or {}).get("trials") or {}).get(t.name)
            if g is not None:
                pairs.append((sweep.name, t, g, gaits["meta"]))
    if not pairs:
        return out
    made = sorted({_made(meta) for *_, meta in pairs})
    files = sorted({f"`{rel(scripted_file(name))}`" for name, *_ in pairs})
    out += [
        "Each finished policy against the gait it started from, run as a constant action on the "
        f"same evaluation episodes (`benchmarks/gaits/terrain_scripted.py`, {', '.join(files)}; "
        f"{'; '.join(made)}): forward velocity, m/s (worst episode), and the horizontal speed "
        "(`info` `horizontal_speed`: the COM's path length per second, whatever its direction):",
        "",
        "| sweep | trial | policy | its starting gait | policy / gait (gait > 0) "
        "| policy's horizontal speed | gait's horizontal speed |",
        "|---|---|---:|---:|---:|---:|---:|",
    ]
    for name, t, g, _ in pairs:
        r = t.result
        worst_p, worst_g = min(episode_velocities(r)), min(episode_velocities(g))
        # a ratio to a gait that does not go forward says nothing
        ratio = r["forward_velocity"] / g["forward_velocity"] if g["forward_velocity"] > 0 else None
        ratio_text = "n/a" if ratio is None else f"{ratio:.2f}\u00d7"
        out.append(
            f"| {name} | {t.name} | {fmt(r['forward_velocity'])} ({fmt(worst_p)}) "
            f"| {fmt(g['forward_velocity'])} ({fmt(worst_g)}) | {ratio_text} "
            f"| {fmt((r.get('metrics') or {}).get('horizontal_speed'))} "
            f"| {fmt((g.get('metrics') or {}).get('horizontal_speed'))} |"
        )
    return [*out, ""]


def _pole() -> list[str]:
    out = ["### SnakePole", ""]
    data = read_json(RESULTS / "pole_climb.json")
    if data is None:
        return [*out, "`benchmarks/results/pole_climb.json` is not there "
                "(`python -m benchmarks.gaits.pole_climb`).", ""]  # fmt: skip
    meta, grid = data["meta"], data["grid"]
    n = len(meta.get("seeds") or [])
    best = sorted(grid, key=lambda r: -r["peak_climbed"])
    succ = sum(r["successes"] for r in grid)
    out += [
        f"Constant helix gaits (`benchmarks/gaits/pole_climb.py`): {len(grid)} settings of coil "
        f"radius, rise per turn and roll frequency, {n} reset seeds, {meta.get('steps')} steps "
        f"each (`benchmarks/results/pole_climb.json`, {_made(meta)}). Climbed = COM height above "
        f"its start (m). Successes (0.3 m): {succ} of {len(grid) * n} episodes. The five highest "
        "peaks, and the same gaits without the pole:",
        "",
        "| radius (m) | rise per turn (m) | roll (Hz) | climbed at the end | peak | peak "
        "without the pole |",
        "|---:|---:|---:|---:|---:|---:|",
    ]
    flat = {tuple(r["action"]): r for r in data.get("best_without_pole") or []}
    for r in best[:5]:
        p = r["physical"]
        alone = flat.get(tuple(r["action"]))
        without = f"{alone['peak_climbed']:+.3f}" if alone else "not run"
        out.append(
            f"| {fmt(p['radius'])} | {fmt(p['pitch'])} | {fmt(p['frequency'], 2)} "
            f"| {r['final_climbed']:+.3f} | {r['peak_climbed']:+.3f} "
            f"| {without} |"
        )
    ends = [r["final_climbed"] for r in grid]
    out += ["", f"Height at the end over all settings: {min(ends):+.3f} to {max(ends):+.3f} m.", ""]
    return out


#: The steerable families beside the serpenoid whose yardsticks the report shows when their
#: files are there (``benchmarks/gaits/path_steering.py --family``, ``goal_seeking.py``).
OTHER_YARDSTICKS = ("modes",)
#: The goal sweep on v6 of :func:`_goal_v6` (residual on the goal-seeking yardstick).
GOAL_RESIDUAL_SWEEP = "goal_v6_residual"
#: The residual sweeps on the other families' yardsticks, by family: path, goal.
PATH_RESIDUAL_SWEEPS = {"modes": "path_v6_residual_modes"}
GOAL_RESIDUAL_SWEEPS = {"modes": "goal_v6_residual_modes"}
#: The pure-RL goal sweep (issue 30's headline row): PPO on the serpenoid, no yardstick, its
#: progress measured along a turning path (``turn_radius``); goal_v6_bearing's runs (the bearing
#: term) were stopped early and never collected (docs/tasks.md).
GOAL_PURE_SWEEP = "goal_v6_turn"
#: Further serpenoid pure-RL sweeps, shown after the headline one when collected: name -> title.
GOAL_PURE_MORE = {
    "goal_v6_mirror": (
        "Learned, pure PPO with a mirror-symmetric policy (the serpenoid, the reward, the "
        "exploration and the budget of the row above; `mirror`: the action for the mirrored "
        "goal is the mirrored action, agents/mirror.py)"
    ),
    "goal_v6_mirror_stage2": (
        "Learned, pure PPO with a mirror-symmetric policy, stage two (each seed's policy above "
        "trained on with the same reward; env steps are this stage's)"
    ),
    "goal_v6_mirror_task": (
        "Learned, pure PPO with a mirror-symmetric policy that observes only the goal and its "
        "own last action (`observe: [previous_action, task]`, body frame: no joint angles, "
        "speeds or gait phase, which the policies above modulated their turn with; one stage, "
        "196 608 steps, the learning rate falling linearly from 1e-3)"
    ),
}
PATH_PURE_MORE = {
    "path_v6_mirror_tracking": (
        "Learned on v6, stage two with a mirror-symmetric policy (each seed's stage-one policy "
        "above, symmetrized, then the tracking gate, `mirror`: agents/mirror.py; env steps are "
        "this stage's)"
    ),
}
#: The pure-RL sweeps of the other families, by family: path and goal (stage one, stage two).
PATH_PURE_SWEEPS = {"modes": ("path_v6_modes", "path_v6_modes_tracking")}
GOAL_PURE_SWEEPS = {"modes": ("goal_v6_modes", "goal_v6_modes_stage2")}

#: The learned slope sweep of :func:`_slope`.
SLOPE_SWEEP = "slope_v6_serpenoid"
#: The residual slope sweep of :func:`_slope` (a correction on the steered gait).
SLOPE_RESIDUAL_SWEEP = "slope_v6_residual"


def _goal_v6(
    residual: SweepResult | None = None,
    others: Mapping[str, SweepResult | None] | None = None,
    pure: SweepResult | None = None,
    others_pure: Mapping[str, tuple[SweepResult | None, SweepResult | None]] | None = None,
    more: Sequence[tuple[SweepResult, str]] | None = None,
) -> list[str]:
    """SnakeGoal on v6 (issue 30): the goal-seeking yardsticks, the pure-RL policies (``pure``,
    the serpenoid, and ``more`` serpenoid sweeps with their titles, :data:`GOAL_PURE_MORE`;
    ``others_pure``: family -> its pure-RL sweeps, stage one and two), then
    the residual ones (``residual`` on the serpenoid's, ``others``: family -> its residual
    sweep)."""
    out = ["### SnakeGoal on v6", ""]
    yardsticks = _yardsticks("goal_seeking")
    serpenoid = yardsticks.get("goal_seeking.json")
    for name, data in yardsticks.items():
        meta = data["meta"]
        family = meta.get("family", "serpenoid")
        out += [
            f"Scripted yardstick, {LABEL.get(family, family)} (`benchmarks/gaits/goal_seeking.py`"
            f"): {_yardstick_gait(meta)} with its steering parameter set by the proportional "
            f"law on the bearing from the body axis to the goal, {meta.get('episodes')} goals from "
            f"reset seed {meta.get('first_seed', 0)}; tuned gain {data.get('best', 'n/a')} "
            f"(`benchmarks/results/{name}`, {_made(meta)}):",
            "",
            "| turn gain | success | time to the goal (s) |",
            "|---:|---:|---:|",
        ]
        for gain, r in data["gains"].items():
            out.append(f"| {gain} | {fmt(r['success_rate'], 2)} | {fmt(r['completion_time'], 2)} |")
        out.append("")
    if pure is not None:
        title = (
            "Learned, pure PPO (the serpenoid from the scripted forward gait; the reward's "
            "progress measured along a path that turns no tighter than 0.6 m, `turn_radius`, "
            "and a time cost; the turn explores wider than the rest, `init_std`)"
        )
        out += _goal_learned(pure, serpenoid, "serpenoid", title)
        for result, more_title in more or []:
            out += _goal_learned(result, serpenoid, "serpenoid", more_title)
    else:
        out += [
            f"The pure-RL goal sweep (`configs/sweeps/{GOAL_PURE_SWEEP}.yaml`) has not been "
            "collected (docs/tasks.md, SnakeGoal).",
            "",
        ]
    for family, stages in (others_pure or {}).items():
        yardstick = yardsticks.get(f"goal_seeking_{family}.json")
        one, two = stages
        if one is not None:
            title = (
                f"Learned, pure PPO (the {_whose(family)} gait from its scripted one, the "
                "reward's bearing term and time cost)"
            )
            out += _goal_learned(one, yardstick, family, title)
        if two is not None:
            title = (
                f"Learned, pure PPO, stage two (each seed's {_whose(family)} policy above "
                "trained on with the same reward)"
            )
            out += _goal_learned(two, yardstick, family, title)
    if residual is None:
        return [*out, f"The residual goal sweep (`configs/sweeps/{GOAL_RESIDUAL_SWEEP}.yaml`) has "
                "not been collected.", ""]  # fmt: skip
    out += _goal_learned(residual, serpenoid, "serpenoid")
    for family, result in (others or {}).items():
        if result is not None:
            out += _goal_learned(result, yardsticks.get(f"goal_seeking_{family}.json"), family)
    return out


def _goal_learned(
    sweep: SweepResult,
    yardstick: Mapping[str, Any] | None,
    family: str,
    title: str | None = None,
) -> list[str]:
    """A learned goal sweep's rows (residual on ``family``'s seeker unless ``title`` says
    otherwise), paired with ``family``'s tuned seeker on its goals, and issue 30's bars
    against it."""
    whose = _whose(family)
    done = sorted(sweep.done(), key=lambda t: t.seed)
    best = _tuned(yardstick)
    title = title or (
        f"Learned, residual on the {whose} yardstick (the env's `residual`: a zero action is "
        "the yardstick)"
    )
    out = [
        f"{title}: {setup_line(sweep)} {len(done)} of {len(sweep.trials)} trials "
        "finished. Time to the goal: the mean over the successful episodes; on the yardstick's "
        "goals: the mean over the goals both it and the tuned yardstick reach, beside the "
        "yardstick's own:",
        "",
        "| trial | env steps | success | time to the goal (s) | on the yardstick's goals (s) "
        "| power (W) |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    reached = {
        e["seed"]: e["length"] for e in (best or {}).get("per_episode", []) if e["is_success"]
    }
    for t in done:
        r, m = t.result, t.result.get("metrics") or {}
        dt = 1.0 / float((r.get("env_kwargs") or {}).get("control_hz", 10.0))
        mine = {e["seed"]: e["length"] for e in r.get("per_episode", []) if e["is_success"]}
        both = sorted(set(mine) & set(reached))
        paired = (
            f"{dt * sum(mine[k] for k in both) / len(both):.2f} against "
            f"{dt * sum(reached[k] for k in both) / len(both):.2f} ({len(both)} goals)"
            if both
            else "n/a"
        )
        out.append(
            f"| {t.name} | {t.state.get('num_timesteps')} | {fmt(r.get('success_rate'), 2)} "
            f"| {fmt(m.get('completion_time'), 2)} | {paired} | {fmt(r.get('power'))} |"
        )
    out.append("")
    if best is not None:
        time = best["completion_time"]
        out += [
            f"Against the {whose} tuned yardstick (gain {yardstick['best']}: success "
            f"{fmt(best['success_rate'], 2)}, {fmt(time, 2)} s) on the same goals, issue 30's "
            f"bars: success >= 0.95, time to the goal <= {fmt(time, 2)} s:",
            "",
        ]
        for t in done:
            r, m = t.result, t.result.get("metrics") or {}
            checks = {
                "success": (r.get("success_rate") or 0.0) >= 0.95,
                "time": (m.get("completion_time") or float("inf")) <= time,
            }
            missed = [k for k, ok in checks.items() if not ok]
            verdict = "meets both" if not missed else f"misses {', '.join(missed)}"
            out.append(
                f"- {t.name}: {verdict} (success {fmt(r.get('success_rate'), 2)}, "
                f"{fmt(m.get('completion_time'), 2)} s)."
            )
        out.append("")
    return out


def _by_family(
    names: Mapping[str, str], loaded: Mapping[str, SweepResult | None] | None
) -> dict[str, SweepResult | None]:
    """Family -> its collected sweep of ``names`` (None where not collected)."""
    return {family: (loaded or {}).get(name) for family, name in names.items()}


def _collected(
    titles: Mapping[str, str], loaded: Mapping[str, SweepResult | None] | None
) -> list[tuple[SweepResult, str]]:
    """The collected sweeps of ``titles`` (name -> title), with their titles, in order."""
    got = loaded or {}
    return [(got[name], title) for name, title in titles.items() if got.get(name) is not None]


def _stages_by_family(
    names: Mapping[str, tuple[str, str]], loaded: Mapping[str, SweepResult | None] | None
) -> dict[str, tuple[SweepResult | None, SweepResult | None]]:
    """Family -> its collected sweeps of ``names``' two stages (None where not collected)."""
    got = loaded or {}
    return {family: (got.get(one), got.get(two)) for family, (one, two) in names.items()}


def _slope(sweep: SweepResult | None = None, residual: SweepResult | None = None) -> list[str]:
    """SnakeSlope (issue 31 item 5): the scripted climbs per family, then the learned policies."""
    out = ["### SnakeSlope", ""]
    data = read_json(RESULTS / "slope_climb.json")
    if data is None or not data.get("families"):
        return [*out, "`benchmarks/results/slope_climb.json` is not there "
                "(`python -m benchmarks.gaits.slope_climb`).", ""]  # fmt: skip
    families = data["families"]

    def made(fam: str, rows: Mapping[str, Any]) -> str:
        seeds = rows["meta"].get("seeds") or []
        first = seeds[0] if seeds else "n/a"
        return f"{LABEL.get(fam, fam)}: {len(seeds)} seeds from {first}, {_made(rows['meta'])}"

    runs = [made(fam, rows) for fam, rows in families.items()]
    gains = list(next(iter(families.values()))["gains"])
    out += [
        "Scripted (`benchmarks/gaits/slope_climb.py`, `benchmarks/results/slope_climb.json`; "
        f"{'; '.join(runs)}): each family's gait (its training config's `init_action`) with its "
        "`turn` set by the proportional law on the bearing from the body axis to uphill (gain "
        "0: the constant gait), from the seeded start headings, 20 s each; then started head "
        "uphill (heading 0), with the id's `backward_friction` 0.3 and with none. Uphill "
        "velocity of the COM, m/s (worst episode):",
        "",
        "| family | " + " | ".join(f"gain {g}" for g in gains)
        + " | heading 0 | heading 0, no backward friction |",
        "|---|" + "---:|" * (len(gains) + 2),
    ]  # fmt: skip

    def cell(r: Mapping[str, Any] | None) -> str:
        if r is None:
            return "n/a"
        return f"{r['uphill_velocity']:+.3f} ({min(r['per_episode']):+.3f})"

    for fam, rows in families.items():
        fixed = rows["fixed_heading"]
        cells = [cell(rows["gains"].get(g)) for g in gains]
        cells += [cell(fixed["backward_friction_0.3"]), cell(fixed["backward_friction_none"])]
        out.append(f"| {LABEL.get(fam, fam)} | " + " | ".join(cells) + " |")
    out.append("")
    out += _slope_learned(
        families,
        SLOPE_SWEEP,
        sweep,
        "Learned",
        "its gait as a constant action (the policy's start)",
    )
    out += _slope_learned(
        families,
        SLOPE_RESIDUAL_SWEEP,
        residual,
        "Learned, residual on the steered gait (the env's `residual`: a zero action is the "
        "steered gait at gain 1, which the policy starts at)",
        "its gait as a constant action",
    )
    return out


def _slope_learned(
    families: Mapping[str, Any],
    name: str,
    sweep: SweepResult | None,
    label: str,
    constant_note: str,
) -> list[str]:
    """One learned slope sweep's table beside the scripted serpenoid's climbs."""
    out: list[str] = []
    if sweep is None:
        return [*out, f"The learned sweep (`configs/sweeps/{name}.yaml`) has not been "
                "collected.", ""]  # fmt: skip
    family = "serpenoid"
    scripted = families.get(family)
    tuned = scripted["best"] if scripted else None
    best = scripted["gains"][tuned] if scripted else None
    constant = scripted["gains"].get("0.0") if scripted else None
    seeds = (scripted or {}).get("meta", {}).get("seeds") or []
    same_seeds = bool(seeds) and (sweep.sweep.get("eval_seed"), sweep.sweep.get("episodes")) == (
        seeds[0],
        len(seeds),
    )
    out += [
        f"{label}: {setup_line(sweep)} {len(sweep.done())} of {len(sweep.trials)} trials "
        "finished. Uphill velocity, m/s (worst episode), and body lengths/s, beside the "
        f"scripted {family}: {constant_note} and steered at "
        f"the tuned gain ({tuned or 'n/a'}), "
        + ("on the same episodes:" if same_seeds else "on other episodes (no comparison):"),
        "",
        f"| trial | uphill (worst) | BL/s | constant gait | steered, gain {tuned} "
        "| / steered | power (W) |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]

    def ref(r: Mapping[str, Any] | None) -> str:
        return f"{r['uphill_velocity']:+.3f}" if r is not None and same_seeds else "n/a"

    for t in sorted(sweep.done(), key=lambda t: t.name):
        r = t.result
        ratio = (
            f"{r['forward_velocity'] / best['uphill_velocity']:.2f}\u00d7"
            if same_seeds and best and best["uphill_velocity"] > 0
            else "n/a"
        )
        out.append(
            f"| {t.name} | {r['forward_velocity']:+.3f} ({min(episode_velocities(r)):+.3f}) "
            f"| {fmt(r['body_lengths_per_s'])} | {ref(constant)} | {ref(best)} | {ratio} "
            f"| {fmt(r['power'])} |"
        )
    return [*out, ""]


def section(
    path: SweepResult | None = None,
    terrain: list[SweepResult | None] | None = None,
    path_v6: SweepResult | None = None,
    path_v6_tracking: SweepResult | None = None,
    slope: SweepResult | None = None,
    slope_residual: SweepResult | None = None,
    goal_residual: SweepResult | None = None,
    residual: Mapping[str, SweepResult | None] | None = None,
    goal_pure: SweepResult | None = None,
) -> list[str]:
    """Section 8 of the report (``path``: the collected v4 path sweep, ``path_v6`` issue 30's,
    ``path_v6_tracking`` its second stage, ``slope`` issue 31's learned climb and
    ``slope_residual`` its residual one, ``goal_residual`` issue 30's residual goal policies,
    ``residual`` the other residual sweeps by name (:data:`PATH_RESIDUAL_SWEEPS`,
    :data:`GOAL_RESIDUAL_SWEEPS`), ``goal_pure`` the pure-RL goal policies
    (:data:`GOAL_PURE_SWEEP`);
    ``terrain``: the collected sweeps of :data:`TERRAIN_SWEEPS`, ``None`` for one not
    collected)."""
    return [
        "## 8. Other tasks and terrain (issues 13, 30, 31)",
        "",
        *_path(
            path,
            path_v6,
            path_v6_tracking,
            _by_family(PATH_RESIDUAL_SWEEPS, residual),
            _stages_by_family(PATH_PURE_SWEEPS, residual),
            _collected(PATH_PURE_MORE, residual),
        ),
        *_terrain(),
        *_terrain_learned(terrain or []),
        *_goal_v6(
            goal_residual,
            _by_family(GOAL_RESIDUAL_SWEEPS, residual),
            goal_pure,
            _stages_by_family(GOAL_PURE_SWEEPS, residual),
            _collected(GOAL_PURE_MORE, residual),
        ),
        *_slope(slope, slope_residual),
        *_pole(),
    ]
