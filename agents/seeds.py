"""Seeds: how training, evaluation and search seeds are laid out, in one place."""

from __future__ import annotations

#: Offset added to the seed for the evaluation environment (so it sees other episodes).
EVAL_SEED_OFFSET = 10_000
