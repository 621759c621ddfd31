"""Exceptions that the ``snake`` CLI turns into a one-line message and exit code 2."""

from __future__ import annotations


class SnakeCLIError(Exception):
    """A user-facing error: bad input, missing files, an unsupported combination of options.

    The message is always one line: a line break that comes from the input (a YAML key or value
    with a newline in it) is shown escaped, as a backslash and ``n``.
    """

    def __init__(self, message: object = "", *args: object) -> None:
        text = str(message)
        super().__init__(text.replace("\r", "\\r").replace("\n", "\\n"), *args)


class LengthTransferError(SnakeCLIError):
    """A policy cannot run on another snake length: its action space changes with the length."""


class ConfigError(SnakeCLIError):
    """The training configuration is invalid (unknown key, wrong type, unknown algorithm...)."""
