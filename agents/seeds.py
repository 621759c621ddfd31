"""Seeds: how training, evaluation and search seeds are laid out, in one place."""

from __future__ import annotations

#: Offset added to the seed for the evaluation environment (so it sees other episodes).
EVAL_SEED_OFFSET = 10_000


def first_eval_seed(seed: int | None) -> int:
    """The reset seed of a run's first evaluation episode (episode ``i``: this plus ``i``).

    Args:
        seed: The run's training seed (``None`` counts as 0).
    """
    return int(seed or 0) + EVAL_SEED_OFFSET
