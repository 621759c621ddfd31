"""Paths, labels and number formatting every report section shares."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "benchmarks" / "results"
SWEEP_RESULTS = RESULTS / "sweeps"
RESULTS_MD = ROOT / "docs" / "RESULTS.md"
FIGURES = ROOT / "docs" / "figures"

X = "\u00d7"  # the multiplication sign of "1.05x"
#: Issue 11 item 3: a family learns when a seed's policy reaches this speed (body lengths/s).
LEARN_BAR = 0.3
#: Below this speed (BL/s) on the trained length a "speed kept" percentage means nothing.
MIN_REF_SPEED = 0.05

#: Action spaces in the order the tables use, and their labels and plot colours.
FAMILIES = ("serpenoid", "sidewinding", "rolling", "bezier", "modes", "joint")
LABEL = {
    "serpenoid": "serpenoid",
    "sidewinding": "sidewinding",
    "rolling": "rolling",
    "bezier": "Bézier",
    "modes": "curvature modes",
    "joint": "joint (baseline action)",
}
COLOR = {
    "serpenoid": "tab:blue",
    "sidewinding": "tab:green",
    "rolling": "tab:brown",
    "bezier": "tab:purple",
    "modes": "tab:orange",
    "joint": "tab:red",
}


def read_json(path: Path) -> dict[str, Any] | None:
    """The JSON object in ``path``, or ``None`` when there is no such file."""
    if not path.is_file():
        return None
    return json.loads(path.read_text(encoding="utf-8"))


def rel(path: Path) -> str:
    """``path`` relative to the repository (for the text of the report)."""
    try:
        return str(Path(path).resolve().relative_to(ROOT))
    except ValueError:
        return str(path)


def fmt(x: Any, digits: int = 3) -> str:
    """A table number: ``n/a`` for missing or non-finite values."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    if isinstance(x, bool | int):
        return str(x)
    if abs(x) >= 1000 or (abs(x) < 0.01 and x != 0):
        return f"{x:.{digits}g}"
    return f"{x:.{digits}f}"


def episode_velocities(result: Mapping[str, Any]) -> list[float]:
    """Each episode's forward velocity (m/s) in an evaluation result (``per_episode``)."""
    return [float(e["metrics"]["forward_velocity"]) for e in result["per_episode"]]


def stats(values: Sequence[Any]) -> dict[str, float] | None:
    """Mean, population std, min, max and count of the finite ``values`` (None if none)."""
    arr = np.asarray([v for v in values if v is not None], float)
    arr = arr[np.isfinite(arr)]
    if not arr.size:
        return None
    return {
        "mean": float(arr.mean()),
        "std": float(arr.std()),
        "min": float(arr.min()),
        "max": float(arr.max()),
        "n": int(arr.size),
    }


def fmt_stats(s: dict[str, float] | None, digits: int = 3) -> str:
    """``0.512 ± 0.031 (n=5)``, or the single value with ``(1 seed)``."""
    if s is None:
        return "n/a"
    if s["n"] == 1:
        return f"{fmt(s['mean'], digits)} (1 seed)"
    return f"{fmt(s['mean'], digits)} ± {fmt(s['std'], digits)} (n={s['n']})"


def minutes(seconds: Any) -> str:
    """``12.3 min`` (``n/a`` when unknown)."""
    return "n/a" if seconds is None else f"{float(seconds) / 60:.1f} min"
