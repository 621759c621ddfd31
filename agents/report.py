"""``snake report``: the learning-curve PNG and ``report.md`` of a run folder."""

from __future__ import annotations

import argparse
import datetime as _dt
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from agents.config import dump_config
from agents.errors import SnakeCLIError
from agents.formatting import fmt, format_physical
from agents.plots import plot_learning_curve
from agents.run import RunDir, load_eval_history

#: Rows of the comparison table: (JSON key, label).
REPORT_METRICS: tuple[tuple[str, str], ...] = (
    ("mean_return", "episode return"),
    ("mean_episode_length", "episode length (steps)"),
    ("forward_velocity", "forward velocity (m/s)"),
    ("body_lengths_per_s", "speed (body lengths/s)"),
    ("cost_of_transport", "cost of transport"),
    ("slip_ratio", "slip ratio"),
    ("power", "power (W)"),
    ("success_rate", "success rate"),
)


def _read_json(path: Path) -> dict[str, Any] | None:
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise SnakeCLIError(f"{path}: invalid JSON ({exc.msg}, line {exc.lineno})") from None
    if not isinstance(data, dict):
        raise SnakeCLIError(f"{path}: expected a JSON object")
    return data


def _with_std(data: Mapping[str, Any], key: str) -> str:
    value = data.get(key)
    std = None
    if key == "mean_return":
        std = data.get("std_return")
    elif key in data.get("metrics_std", {}):
        std = data["metrics_std"][key]
    if value is not None and std is not None:
        return f"{fmt(value)} ± {fmt(std)}"
    return fmt(value)


#: ``make train``'s bar (issue 11): every episode at least this fraction of the scripted mean.
EPISODE_BAR = 0.9
#: ... and the mean at least this fraction.
MEAN_BAR = 1.0


def verdict(
    trained: Mapping[str, Any], baseline: Mapping[str, Any], key: str = "forward_velocity"
) -> dict[str, Any] | None:
    """Each trained episode's ``key`` over the scripted gait's mean, and whether the bar holds.

    Returns ``None`` when either side lacks the metric. The bar: every episode >=
    ``EPISODE_BAR`` x and the mean >= ``MEAN_BAR`` x the scripted gait's mean.
    """
    ref = baseline.get(key)
    episodes = [
        e.get("metrics", {}).get(key) for e in trained.get("per_episode", []) if isinstance(e, dict)
    ]
    if not isinstance(ref, int | float) or ref <= 0 or not episodes:
        return None
    if not all(isinstance(v, int | float) for v in episodes):
        return None
    return {"metric": key, "scripted_mean": float(ref), **bar_check(episodes, ref)}


def bar_check(episodes: Sequence[float], ref: float) -> dict[str, Any]:
    """Episode values over the scripted mean ``ref`` and whether both bars hold.

    Args:
        episodes: One value per evaluation episode (e.g. forward velocity, m/s).
        ref: The scripted gait's mean of the same metric (> 0).

    Returns:
        ``ratios``, ``min_ratio``, ``mean_ratio``, ``every_episode_ok`` (every ratio >=
        :data:`EPISODE_BAR`) and ``mean_ok`` (mean ratio >= :data:`MEAN_BAR`).
    """
    ratios = [float(v) / ref for v in episodes]
    mean = float(np.mean(ratios))
    return {
        "ratios": ratios,
        "min_ratio": min(ratios),
        "mean_ratio": mean,
        "every_episode_ok": min(ratios) >= EPISODE_BAR,
        "mean_ok": mean >= MEAN_BAR,
    }


def _verdict_lines(v: Mapping[str, Any], n: int) -> list[str]:
    ok = v["every_episode_ok"] and v["mean_ok"]
    word = "BEATS" if ok else "DOES NOT BEAT"
    return [
        f"**The trained policy {word} the scripted gait** on {v['metric']} "
        f"(scripted mean {v['scripted_mean']:.3f} m/s): over {n} episodes its mean is "
        f"{v['mean_ratio']:.2f}x the scripted mean (bar {MEAN_BAR:.1f}x: "
        f"{'met' if v['mean_ok'] else 'NOT met'}) and its worst episode "
        f"{v['min_ratio']:.2f}x (bar: every episode >= {EPISODE_BAR:.1f}x: "
        f"{'met' if v['every_episode_ok'] else 'NOT met'}).",
        "",
        "Per episode: " + ", ".join(f"{r:.2f}x" for r in v["ratios"]) + ".",
        "",
    ]


def _comparison(trained: Mapping[str, Any] | None, baseline: Mapping[str, Any] | None) -> list[str]:
    header = "| metric | trained policy | scripted baseline | trained / baseline |"
    lines = [header, "| --- | ---: | ---: | ---: |"]
    for key, label in REPORT_METRICS:
        t = trained.get(key) if trained else None
        b = baseline.get(key) if baseline else None
        if t is None and b is None:
            continue
        ratio = "n/a"
        if isinstance(t, int | float) and isinstance(b, int | float) and b != 0:
            ratio = f"{t / b:.3g}"
        t_text = _with_std(trained, key) if trained else "—"
        b_text = _with_std(baseline, key) if baseline else "—"
        lines.append(f"| {label} | {t_text} | {b_text} | {ratio} |")
    return lines


def write_report(run_dir: Path) -> Path:
    """(Re)write ``RUN_DIR/report.md`` and ``learning_curve.png``.

    Uses ``eval.json`` and ``baseline.json`` in the run folder when present.

    Args:
        run_dir: The run folder.

    Returns:
        The path of the report.
    """
    run = RunDir(run_dir).require()
    cfg = run.load_config()
    state = run.read_state()
    trained = _read_json(run.eval_json)
    baseline = _read_json(run.baseline_json)
    baseline_return = baseline.get("mean_return") if baseline else None
    plot_learning_curve(run, baseline_return if isinstance(baseline_return, int | float) else None)

    now = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    lines = [f"# Training report: {run.root.name}", "", f"Generated {now} by `snake report`.", ""]
    lines += ["## Run", "", "| | |", "| --- | --- |"]
    lines.append(f"| environment | `{cfg['env_id']}` |")
    lines.append(f"| env_kwargs | `{json.dumps(cfg['env_kwargs'])}` |")
    lines.append(f"| algorithm | {cfg['algo']} ({cfg['policy']}) |")
    done = state.get("model_num_timesteps")
    lines.append(f"| timesteps | {fmt(done)} of {cfg['total_timesteps']} |")
    lines.append(f"| status | {state.get('status', 'unknown')} |")
    wall = state.get("wall_time_s")
    if isinstance(wall, int | float):
        lines.append(f"| training wall time | {wall:.1f} s |")
    lines.append(f"| seed | {cfg['seed']} |")
    lines.append(f"| policy start | {_start_note(cfg.get('init_action'))} |")
    if cfg.get("init_std") is not None:
        lines.append(f"| exploration std at the start | `{cfg['init_std']}` (`init_std`) |")
    if cfg.get("mirror"):
        lines.append("| policy symmetry | mirror-symmetric (`mirror`, agents/mirror.py) |")
    lines.append(f"| n_envs | {cfg['n_envs']} |")
    if run.command.is_file():
        for command in run.command.read_text(encoding="utf-8").splitlines():
            lines.append(f"| command | `{command}` |")
    lines.append("")

    lines += ["## Final metrics vs scripted baseline", ""]
    if trained is None and baseline is None:
        lines.append(
            "No `eval.json` or `baseline.json` yet: run `snake evaluate RUN_DIR --json "
            "RUN_DIR/eval.json` and `snake baseline CONFIG --json RUN_DIR/baseline.json`."
        )
    else:
        v = verdict(trained, baseline) if trained and baseline else None
        if v is not None:
            lines += _verdict_lines(v, len(v["ratios"]))
        lines += _comparison(trained, baseline)
        lines.append("")
        notes = []
        if trained is not None:
            notes.append(
                f"Trained policy: {trained.get('episodes')} deterministic episodes of "
                f"`{trained.get('env_id')}` with env_kwargs "
                f"`{json.dumps(trained.get('env_kwargs'))}` "
                f"(model at {fmt(trained.get('model_num_timesteps'))} timesteps)."
            )
            if trained.get("env_kwargs") != cfg["env_kwargs"]:
                notes.append("Note: the evaluation used other env_kwargs than training.")
        else:
            notes.append("No `eval.json`: run `snake evaluate RUN_DIR --json RUN_DIR/eval.json`.")
        if baseline is not None:
            notes.append(_baseline_note(baseline))
        else:
            notes.append(
                "No `baseline.json`: run `snake baseline CONFIG --json RUN_DIR/baseline.json`."
            )
        lines += [f"- {n}" for n in notes]
    lines.append("")
    lines += ["## Learning curve", "", f"![learning curve]({run.learning_curve.name})", ""]
    history = load_eval_history(run.evaluations_npz)
    if history["timesteps"]:
        lines += ["| timesteps | mean return | std |", "| ---: | ---: | ---: |"]
        for step, returns in zip(history["timesteps"], history["results"], strict=True):
            arr = np.asarray(returns, dtype=float)
            lines.append(f"| {step} | {arr.mean():.4g} | {arr.std():.4g} |")
        lines.append("")
    lines += ["## Config", "", "```yaml", dump_config(cfg).rstrip(), "```", ""]
    run.report.write_text("\n".join(lines), encoding="utf-8")
    return run.report


def _start_note(init_action: Any) -> str:
    """How the run's policy started (the ``init_action`` config key)."""
    if init_action is None:
        return "stable-baselines3's initialisation (mean action ~0)"
    where = (
        f"`{init_action}`"
        if isinstance(init_action, str)
        else "[" + ", ".join(f"{a:.3f}" for a in init_action) + "]"
    )
    return (
        f"warm start: mean action at {where} (`init_action`); when that is the scripted gait, "
        "the ratios below are what training added to it"
    )


def _baseline_note(baseline: Mapping[str, Any]) -> str:
    budget = baseline.get("budget") or {}
    optimizer = baseline.get("optimizer") or {}
    params = baseline.get("tuned_parameters")
    params_text = ", ".join(f"{p:.3f}" for p in params) if isinstance(params, list) else "n/a"
    physical = baseline.get("tuned_physical_parameters")
    if isinstance(physical, dict) and physical:
        params_text += "]; physical: [" + format_physical(physical)
    return (
        f"Scripted baseline: constant action tuned by {optimizer.get('name', '?')} "
        f"({optimizer.get('package', '?')}), {budget.get('evaluations_used', '?')} of "
        f"{budget.get('max_evaluations', '?')} evaluations in {budget.get('generations', '?')} "
        f"generations of popsize {optimizer.get('popsize', '?')}, episodes of "
        f"{budget.get('episode_steps', '?')} steps, {fmt(baseline.get('time_s'))} s; "
        f"evaluated on {baseline.get('episodes')} full episodes. "
        f"Tuned normalized parameters: [{params_text}]."
    )


# -- the snake report command ---------------------------------------------------------------------
def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``snake report`` to the ``snake`` command's subparsers ``sub``."""
    parser = sub.add_parser(
        "report",
        help="(re)write RUN_DIR/report.md and learning_curve.png",
        description=(
            "Write RUN_DIR/report.md: final metrics of RUN_DIR/eval.json against the scripted "
            "baseline in RUN_DIR/baseline.json (when present), the learning curve and the "
            "config."
        ),
    )
    parser.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="run folder")
    parser.set_defaults(run=run_command)
    return parser


def run_command(args: argparse.Namespace, command: Sequence[str]) -> int:
    """Run ``snake report`` with the parsed ``args`` (``command``: the command line)."""
    path = write_report(args.run_dir)
    print(f"snake report: wrote {path}")
    return 0
