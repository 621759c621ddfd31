"""What every benchmark shares: env ids, shape families, committed gaits, run metadata.

The env version is :data:`ENV_VERSION` (one line to change for a new version); the
benchmarks name their envs through :data:`ENV_ID` (SnakeForward), :data:`PATH_ENV_ID` and
:data:`POLE_ENV_ID`. The committed scripted gaits are read here (:func:`scripted_gait`,
:func:`scripted_shape`, :func:`scripted_gaits`, :func:`forward_gait`), and every result's
``meta`` is :func:`run_meta` (:func:`agents.episodes.provenance`: commit, date, CPU).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path

import gymnasium as gym
import numpy as np

from agents.episodes import run_meta
from agents.scripted import SCRIPTED, scripted_gait, scripted_shape

__all__ = [
    "BENCHMARKS",
    "ENV_ID",
    "ENV_VERSION",
    "FAMILIES",
    "FORWARD_GAIT",
    "PATH_ENV_ID",
    "POLE_ENV_ID",
    "REPO",
    "RESULTS",
    "SCRIPTED",
    "env_id",
    "forward_gait",
    "gait_action",
    "run_meta",
    "scripted_gait",
    "scripted_gaits",
    "scripted_shape",
]

#: The benchmarks package, the repository, and where the results are committed.
BENCHMARKS = Path(__file__).resolve().parent
REPO = BENCHMARKS.parent
RESULTS = BENCHMARKS / "results"

#: The version of the envs every benchmark runs.
ENV_VERSION = "v7"


def env_id(task: str = "Forward", version: str = ENV_VERSION) -> str:
    """The id of the ``Snake<task>`` env at ``version`` (``snake_env:`` prefixed).

    Args:
        task: the id's task part (``"Forward"``, ``"Goal"``, ``"Path"``, ``"Pole"``).
        version: the id's version (default :data:`ENV_VERSION`).
    """
    return f"snake_env:Snake{task}-{version}"


ENV_ID = env_id("Forward")
PATH_ENV_ID = env_id("Path")
POLE_ENV_ID = env_id("Pole")

#: The shape families with a committed scripted gait (``benchmarks/results/sweeps/scripted/``,
#: docs/RESULTS.md section 4).
FAMILIES = ("serpenoid", "sidewinding", "rolling", "bezier", "modes")

#: The ``make train`` serpenoid gait (``make tune-gait``).
FORWARD_GAIT = RESULTS / "scripted" / "forward_serpenoid.json"


def forward_gait() -> np.ndarray:
    """The ``make train`` serpenoid gait: its normalised constant action (:data:`FORWARD_GAIT`)."""
    tuned = json.loads(FORWARD_GAIT.read_text(encoding="utf-8"))
    return np.asarray(tuned["tuned_action"], dtype=np.float32)


def scripted_gaits(families: tuple[str, ...] = FAMILIES) -> dict[str, dict[str, float]]:
    """Each family's committed scripted gait in physical units, by parameter name.

    Args:
        families: the shape families (each with a committed scripted gait).

    Returns:
        family -> {parameter name: physical value}, in the order of ``families``.
    """
    from snake_env.shapes import make_family

    out = {}
    for name in families:
        params = [p.name for p in make_family(name, 8, 1.0).params]
        out[name] = dict(zip(params, scripted_shape(name), strict=True))
    return out


def gait_action(env: gym.Env, gait: Mapping[str, float]) -> np.ndarray:
    """The normalised constant action of ``gait`` in ``env``'s family.

    Args:
        env: an env of the gait's family.
        gait: physical values by parameter name (:func:`scripted_gaits`).

    Returns:
        The action (float32).
    """
    family = env.unwrapped.controller.family
    phys = np.array([gait[p.name] for p in family.params])
    return family.to_normalized(phys).astype(np.float32)
