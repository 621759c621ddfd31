"""The committed scripted gaits: each shape family's constant action of the scripted sweep.

``make results`` collects the ``scripted`` sweep (CMA-ES per family, ``snake baseline``) into
``benchmarks/results/sweeps/scripted/``; its ``baseline.json`` per family holds the tuned
gait. Tuning (:mod:`agents.tune_families`) starts each family's study there, and the benchmarks
run these gaits (:mod:`benchmarks.common`).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

#: The trials of the committed scripted sweep, one folder per family.
SCRIPTED = Path(__file__).resolve().parents[1] / "benchmarks/results/sweeps/scripted/trials"


def scripted_gait(family: str) -> list[float]:
    """The committed scripted gait (normalised constant action) of ``family``.

    Args:
        family: a shape family with a trial in :data:`SCRIPTED`.

    Returns:
        The action, in the family's parameter order.

    Raises:
        SystemExit: when there is not exactly one such trial (the sweep was not collected).
    """
    gaits = sorted(SCRIPTED.glob(f"*_shape={family}/baseline.json"))
    if len(gaits) != 1:
        raise SystemExit(
            f"{family}: expected one scripted gait under {SCRIPTED}, found {len(gaits)} "
            "(collect the scripted sweep first: make results)"
        )
    return json.loads(gaits[0].read_text(encoding="utf-8"))["tuned_action"]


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
