"""The committed scripted gaits: each shape family's constant action of the scripted sweep.

``make results`` collects the ``scripted`` sweep (CMA-ES per family, ``snake baseline``) into
``benchmarks/results/sweeps/scripted/``; a family has one search per first step ``sigma0``
there (v7: 0.5 and 0.2 -- neither finds the better gait for every family), each trial's
``baseline.json`` holding its tuned gait. The family's scripted gait is the search with the
higher return on its own search episodes (``best_search_return``: chosen without the
evaluation episodes). Tuning (:mod:`agents.tune_families`) starts each family's study there,
and the benchmarks run these gaits (:mod:`benchmarks.common`).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

#: The trials of the committed scripted sweep, one folder per family.
SCRIPTED = Path(__file__).resolve().parents[1] / "benchmarks/results/sweeps/scripted/trials"


def _is_family(name: str, family: str) -> bool:
    """Whether the trial folder ``name`` (``001_shape=bezier_sigma0=0.2``) is ``family``'s."""
    return f"shape={family}" in name.split("_")


def chosen(records: dict[str, dict]) -> str:
    """The name of the chosen search among one family's ``baseline.json`` records.

    The highest ``best_search_return`` (the search's own episodes), ties to the first name.
    """
    return max(sorted(records), key=lambda n: records[n].get("best_search_return", -math.inf))


def _chosen_search(family: str) -> tuple[Path, dict]:
    """``family``'s chosen scripted search: its folder and its ``baseline.json`` record."""
    paths = {
        p.parent.name: p
        for p in SCRIPTED.glob("*/baseline.json")
        if _is_family(p.parent.name, family)
    }
    if not paths:
        raise SystemExit(
            f"{family}: expected a scripted gait under {SCRIPTED}, found none "
            "(collect the scripted sweep first: make results)"
        )
    records = {n: json.loads(p.read_text(encoding="utf-8")) for n, p in paths.items()}
    name = chosen(records)
    return paths[name].parent, records[name]


def scripted_trial(family: str) -> Path:
    """The folder of ``family``'s chosen scripted search (see the module docstring).

    Raises:
        SystemExit: when the family has no finished search (the sweep was not collected).
    """
    return _chosen_search(family)[0]


def scripted_gait(family: str) -> list[float]:
    """The committed scripted gait (normalised constant action) of ``family``.

    Args:
        family: a shape family with a trial in :data:`SCRIPTED`.

    Returns:
        The action, in the family's parameter order.

    Raises:
        SystemExit: when the family has no finished search (the sweep was not collected).
    """
    return _chosen_search(family)[1]["tuned_action"]


def scripted_shape(family: str) -> list[float]:
    """The committed scripted gait of ``family`` in physical units.

    In the family's parameter order, read with the family's own bounds (those it was tuned
    with).

    Args:
        family: a shape family with a committed scripted gait.

    Returns:
        The physical parameter values.
    """
    from snake_env.shapes import make_family

    own = make_family(family, 8, 1.0)
    return own.from_normalized(np.asarray(scripted_gait(family))).tolist()
