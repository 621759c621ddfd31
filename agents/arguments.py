"""What the ``snake`` commands' parsers share: argument types and the config a command runs.

Each command module (``agents.train``, ``agents.evaluate``, ...) adds its own subparser with an
``add_parser(sub)`` function; :mod:`agents.cli` assembles them. This module sits below the
commands (it imports none of them), so they can all use it.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from pathlib import Path


def int_at_least(minimum: int, what: str) -> Callable[[str], int]:
    """An argparse ``type``: an integer ``>= minimum``, ``what`` naming it in the error.

    Args:
        minimum: the smallest value accepted.
        what: what is expected, for the error (``"a positive integer"``).

    Returns:
        A function of the argument's text.
    """

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"expected {what}, got {value}")
        return value

    return parse


positive_int = int_at_least(1, "a positive integer")
nonnegative_int = int_at_least(0, "an integer >= 0")


def frame_size(text: str) -> tuple[int, int]:
    """An argparse ``type``: ``WIDTHxHEIGHT`` in pixels, each 16..4096.

    Raises:
        argparse.ArgumentTypeError: not two integers joined by ``x``, or out of range.
    """
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT, got {text!r}") from None
    if not (16 <= w <= 4096 and 16 <= h <= 4096):
        raise argparse.ArgumentTypeError(f"sizes must be 16..4096 pixels, got {text!r}")
    return w, h


def load_cfg(path: Path | None, settings: Sequence[str] = ()) -> tuple[dict, str]:
    """The config of ``path`` (None: the embedded default) with ``--set`` settings applied.

    Returns:
        The validated config and its name (the file's stem).
    """
    from agents.config import DEFAULT_CONFIG_NAME, apply_settings, default_config, load_config

    if path is None:
        cfg, name = default_config(), DEFAULT_CONFIG_NAME
    else:
        cfg, name = load_config(path), path.stem
    return (apply_settings(cfg, list(settings)) if settings else cfg), name


def apply_overrides(cfg: dict, **overrides: object) -> dict:
    """``cfg`` with the command-line overrides that were given (not None), validated again."""
    from agents.config import validate_config

    changed = {k: v for k, v in overrides.items() if v is not None}
    if not changed:
        return cfg
    return validate_config({**cfg, **changed}, source="command line")
