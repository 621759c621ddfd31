"""Formatting shared by the commands: numbers in tables, strict JSON, physical parameters."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from agents.episodes import HEADLINE_METRICS, TASK_METRICS, TRAVEL_METRICS


def json_ready(value: Any) -> Any:
    """``value`` as plain JSON types; NaN and inf become ``None`` (strict JSON)."""
    if isinstance(value, Mapping):
        return {str(k): json_ready(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_ready(v) for v in value]
    if isinstance(value, np.ndarray):
        return json_ready(value.tolist())
    if isinstance(value, bool | np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        return None if not math.isfinite(float(value)) else float(value)
    return value


def write_json(data: Mapping[str, Any], path: Path) -> None:
    """Write ``data`` as strict JSON (NaN/inf become ``null``), creating parent folders."""
    path.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(json_ready(data), indent=2, allow_nan=False)
    path.write_text(text + "\n", encoding="utf-8")


def fmt(value: Any) -> str:
    """A number for a table: 4 significant digits, ``n/a`` for None or NaN, ``inf`` as is."""
    if value is None:
        return "n/a"
    if isinstance(value, bool | int | np.integer):
        return str(value)
    if isinstance(value, float | np.floating):
        return "n/a" if math.isnan(value) else f"{value:.4g}"
    return str(value)


def format_table(result: Mapping[str, Any], title: str) -> str:
    """Plain-text table of the headline metrics and per-episode returns."""
    rows: list[tuple[str, str, str]] = [
        ("return", fmt(result["mean_return"]), fmt(result["std_return"])),
        ("episode length", fmt(result["mean_episode_length"]), ""),
    ]
    for key in HEADLINE_METRICS:
        std = result.get("metrics_std", {}).get(key)
        rows.append((key, fmt(result.get(key)), fmt(std) if key in result["metrics"] else ""))
    for key in (k for k in (*TRAVEL_METRICS, *TASK_METRICS) if k in result["metrics"]):
        std = result.get("metrics_std", {}).get(key)
        rows.append((key, fmt(result["metrics"][key]), fmt(std)))
    if result.get("success_rate") is not None:
        rows.append(("success_rate", fmt(result["success_rate"]), ""))
    width = max(len(r[0]) for r in rows)
    lines = [title, f"{'metric':<{width}}  {'mean':>10}  {'std':>10}"]
    lines += [f"{name:<{width}}  {mean:>10}  {std:>10}" for name, mean, std in rows]
    lines.append("")
    lines.append(f"{'episode':>7}  {'seed':>6}  {'return':>10}  {'length':>6}  forward_velocity")
    for i, rec in enumerate(result["per_episode"]):
        fwd = rec["metrics"].get("forward_velocity")
        lines.append(
            f"{i:>7}  {rec['seed']:>6}  {fmt(rec['return']):>10}  {rec['length']:>6}  {fmt(fwd)}"
        )
    return "\n".join(lines)


def format_physical(physical: dict[str, dict[str, Any]]) -> str:
    """``"amplitude = 0.96 rad, waves = 1.07, ..."`` (dimensionless units are left out)."""
    parts = []
    for name, item in physical.items():
        unit = str(item.get("unit", ""))
        unit = "" if unit in ("", "1") else f" {unit}"
        parts.append(f"{name} = {item.get('value', float('nan')):.3g}{unit}")
    return ", ".join(parts)
