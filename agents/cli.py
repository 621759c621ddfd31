"""The ``snake`` command: train, evaluate, baseline, compare, report, sweep and tune.

Errors the user can fix (bad config, missing run folder, unsupported option combination) are
printed as one line on stderr with exit code 2, never as a traceback.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from typing import NoReturn

from agents import baseline, compare, evaluate, report, sweep, train, tune
from agents.errors import SnakeCLIError

EXIT_USAGE = 2
#: The command modules, in the order ``snake --help`` lists them: each adds its own subparser
#: (``add_parser(sub)``) whose ``run`` default runs it (``run_command(args, command)``).
COMMANDS = (train, evaluate, compare, baseline, report, sweep, tune)


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line: ``snake CMD: error: ...``."""

    def error(self, message: str) -> NoReturn:
        """Print a one-line error and exit with code 2."""
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="snake",
        description="Train, evaluate and compare agents on the snake_env Gymnasium environments.",
        epilog="Run 'snake COMMAND --help' for the options of a command.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for module in COMMANDS:
        module.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``snake`` command.

    Args:
        argv: Arguments without the program name (default: ``sys.argv[1:]``).

    Returns:
        The exit code: 0 on success, 2 on a user error, 130 when interrupted.
    """
    command = ["snake", *argv] if argv is not None else list(sys.argv)
    parser = _build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return EXIT_USAGE
    try:
        return args.run(args, command)
    except SnakeCLIError as exc:
        print(f"snake {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"snake {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
