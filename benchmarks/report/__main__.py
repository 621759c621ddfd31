"""``python -m benchmarks.report collect|write|all``: see the package docstring."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from benchmarks.report import __doc__ as DOC  # noqa: N812
from benchmarks.report.common import FIGURES, RESULTS_MD
from benchmarks.report.data import SWEEP_FILES, collect
from benchmarks.report.gifs import make_gifs
from benchmarks.report.writer import write


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    ap = argparse.ArgumentParser(
        prog="python -m benchmarks.report",
        description=DOC.splitlines()[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("command", choices=("collect", "gifs", "write", "all"))
    ap.add_argument("--storage", type=Path, default=Path("runs/sweeps"),
                    help="where `snake sweep` ran the sweeps (default: runs/sweeps)")  # fmt: skip
    ap.add_argument("--sweeps", nargs="+", choices=list(SWEEP_FILES), default=None,
                    help="collect only these sweeps (default: all)")  # fmt: skip
    ap.add_argument("--out", type=Path, default=RESULTS_MD, help="the report file")
    ap.add_argument("--figures", type=Path, default=FIGURES, help="folder of its figures")
    args = ap.parse_args(argv)
    if args.command in ("collect", "all"):
        collect(args.storage, names=args.sweeps)
    if args.command in ("gifs", "all"):
        make_gifs(fig_dir=args.figures)
    if args.command in ("write", "all"):
        print(f"wrote {write(args.out, args.figures)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
