"""The committed scripted gait the tests drive the env with, read from its JSON (not a copy)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
#: The make-train scripted serpenoid (the Makefile's GAIT; configs/forward_ppo.yaml starts there).
GAIT_JSON = ROOT / "benchmarks" / "results" / "scripted" / "forward_serpenoid.json"


def committed_gait() -> np.ndarray:
    """The committed serpenoid's ``tuned_action`` (normalized amplitude, waves, turn, frequency)."""
    return np.asarray(json.loads(GAIT_JSON.read_text(encoding="utf-8"))["tuned_action"])
