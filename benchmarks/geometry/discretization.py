"""Andersson (2008) Fig. 3 redone: discretization time vs number of joints on the paper's curve.

The curve is the paper's degree-6 Bezier (eq. 19, t in [0, 1], arc length 21.03). The paper's
Fig. 2 chain has odd links of 1.25, but at that length only 33 joints fit on the curve, so for
4..100 joints every odd link here is 0.35 (the 100-joint chain is 17.5 long; even links are 0
as always). For each joint count the script times, as medians of repeated runs:

* ``method="bisection"``: the paper's bracket-then-bisect search (reference);
* ``method="fast"``: chain Newton + first-crossing verification (the default);
* the same ``fast`` fit of 256 curves at once (``discretize_batch``; random perturbations of the
  control points, sigma 0.3), reported per curve.

Context only: the paper reports under 35 ms for 100 joints in Matlab 7.1 on a 2008 Mac Pro; the
numbers here are from this machine, in Python/numpy, and not comparable beyond that.

Usage::

    python -m benchmarks.geometry.discretization [--quick] [--out results.json] [--fig fig3.png]

Prints a table, writes the raw numbers (JSON) and the plot (if matplotlib is installed). A full
run takes well under a minute (``--quick``: a few seconds).
"""

from __future__ import annotations

import argparse
import json
import time
import timeit
from pathlib import Path

import numpy as np

from benchmarks.common import REPO, RESULTS, run_meta
from snake_env.curves import BezierCurve
from snake_env.discretization import (
    CurveTooShortError,
    discretize,
    discretize_batch,
)

PAPER_CP = np.array(
    [(4, 4, 0), (4, -4, 0), (-4, -4, 0), (-4, 4, 0), (0, 0, 4), (4, -4, 6), (4, 4, 8)], float
)
ODD_LINK = 0.35
FIG2_LINK = 1.25  # the paper's Fig. 2 chain (33 joints fit)
THETA_X0 = np.pi / 4
BATCH = 256
PAPER_MS_100 = 35.0  # "less than 35 ms" at 100 joints, Matlab 7.1, 2008 Mac Pro


def links(n_joints: int, odd: float = ODD_LINK) -> np.ndarray:
    """``L_1..L_{N-1}``: odd links ``odd``, even links 0."""
    out = np.zeros(n_joints - 1)
    out[0::2] = odd
    return out


def _numba_version() -> str:
    import numba

    return numba.__version__


def median_time(fn, repeats: int, min_time: float) -> float:
    """Median over ``repeats`` of the mean time of one call (seconds); each repeat runs the
    call often enough to last ``min_time``."""
    timer = timeit.Timer(fn)
    number = 1
    while timer.timeit(number) < min_time:
        number *= 2
    return float(np.median([timer.timeit(number) / number for _ in range(repeats)]))


def perturbed_batch(n_joints: int, rng: np.random.Generator) -> BezierCurve:
    """``BATCH`` random perturbations of the paper's curve that all fit ``n_joints``."""
    lengths = links(n_joints)
    cps = []
    while len(cps) < BATCH:
        cp = PAPER_CP + 0.3 * rng.standard_normal(PAPER_CP.shape)
        try:
            discretize(BezierCurve(cp), lengths)
        except CurveTooShortError:
            continue
        cps.append(cp)
    return BezierCurve(np.stack(cps))


def run(joints: list[int], quick: bool) -> list[dict]:
    curve = BezierCurve(PAPER_CP)
    rng = np.random.default_rng(2008)
    reps = 3 if quick else 7
    rows = []
    for n in joints:
        lengths = links(n)
        fast = discretize(curve, lengths, THETA_X0)
        ref = discretize(curve, lengths, THETA_X0, method="bisection")
        agree = float(np.max(np.abs(fast.t - ref.t)))
        t_bis = median_time(
            lambda lengths=lengths: discretize(curve, lengths, THETA_X0, method="bisection"),
            reps,
            0.0,
        )
        t_fast = median_time(
            lambda lengths=lengths: discretize(curve, lengths, THETA_X0), reps, 0.02
        )
        batch = perturbed_batch(n, rng)
        t_batch = median_time(
            lambda lengths=lengths, batch=batch: discretize_batch(batch, lengths, THETA_X0),
            max(3, reps // 2),
            0.0,
        )
        rows.append(
            {
                "joints": n,
                "bisection_ms": 1e3 * t_bis,
                "fast_us": 1e6 * t_fast,
                "ratio": t_bis / t_fast,
                "batch_us_per_curve": 1e6 * t_batch / BATCH,
                "max_abs_dt_fast_vs_bisection": agree,
                "fast_fallback": bool(fast.fallback),
            }
        )
        r = rows[-1]
        print(
            f"{n:6d} {r['bisection_ms']:12.2f} {r['fast_us']:10.1f} {r['ratio']:8.0f} "
            f"{r['batch_us_per_curve']:14.1f} {agree:10.1e}",
            flush=True,
        )
    return rows


def targets(quick: bool) -> list[dict]:
    """The issue's three targets, each measured as stated (medians on this machine).

    * 100 joints (odd links 0.35) with ``fast``: at most 0.2 ms per curve;
    * 30 joints with the paper's Fig. 2 links (odd 1.25): ``fast`` at least 100x quicker
      than ``bisection``;
    * 256 curves x 32 joints with ``discretize_batch``: at most 5 ms in all.
    """
    curve = BezierCurve(PAPER_CP)
    reps = 5 if quick else 15
    out = []
    lengths = links(100)
    t = median_time(lambda: discretize(curve, lengths, THETA_X0), reps, 0.05)
    out.append({"target": "100 joints, fast", "value": 1e3 * t, "unit": "ms", "limit": 0.2,
                "met": t * 1e3 <= 0.2})  # fmt: skip
    lengths = links(30, FIG2_LINK)
    t_bis = median_time(
        lambda: discretize(curve, lengths, THETA_X0, method="bisection"), reps, 0.05
    )
    t_fast = median_time(lambda: discretize(curve, lengths, THETA_X0), reps, 0.05)
    out.append({"target": "30 joints (links 1.25), bisection / fast", "value": t_bis / t_fast,
                "unit": "x", "limit": 100.0, "met": t_bis / t_fast >= 100.0,
                "bisection_ms": 1e3 * t_bis, "fast_us": 1e6 * t_fast})  # fmt: skip
    batch = perturbed_batch(32, np.random.default_rng(32))
    lengths = links(32)
    t = median_time(lambda: discretize_batch(batch, lengths, THETA_X0), reps, 0.05)
    out.append({"target": f"{BATCH} curves x 32 joints, batched", "value": 1e3 * t,
                "unit": "ms", "limit": 5.0, "met": t * 1e3 <= 5.0})  # fmt: skip
    return out


def plot(rows: list[dict], path: Path) -> bool:
    """Fig. 3-style plot (log time vs joints); ``False`` if matplotlib is missing."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    n = [r["joints"] for r in rows]
    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=150)
    ax.semilogy(n, [r["bisection_ms"] for r in rows], "o-", ms=3, label='method="bisection"')
    ax.semilogy(n, [r["fast_us"] / 1e3 for r in rows], "s-", ms=3, label='method="fast"')
    ax.semilogy(
        n,
        [r["batch_us_per_curve"] / 1e3 for r in rows],
        "^-",
        ms=3,
        label=f"fast, batch of {BATCH} (per curve)",
    )
    ax.semilogy([100], [PAPER_MS_100], "k*", ms=10, label="paper: < 35 ms (Matlab 7.1, 2008)")
    ax.set_xlabel("number of joints N (odd links 0.35)")
    ax.set_ylabel("time per curve [ms]")
    ax.set_title("Discretization of the paper's Bezier curve (cf. Andersson 2008, Fig. 3)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return True


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer joint counts and repeats")
    ap.add_argument(
        "--out",
        type=Path,
        default=RESULTS / "discretization.json",
        help="raw numbers (JSON)",
    )
    ap.add_argument(
        "--fig", type=Path, default=REPO / "docs" / "figures" / "fig3_timing.png", help="plot"
    )
    args = ap.parse_args(argv)
    joints = [4, 10, 20, 30, 50, 70, 100] if args.quick else list(range(4, 101, 4))
    if 30 not in joints:
        joints = sorted({*joints, 30})
    start = time.perf_counter()
    print(
        f"paper's Bezier (arc length 21.03), odd links {ODD_LINK}, theta_x0 = pi/4; "
        "medians per curve"
    )
    print(
        f"{'joints':>6s} {'bisection ms':>12s} {'fast us':>10s} {'ratio':>8s} "
        f"{'batch us/curve':>14s} {'|dt| fast':>10s}"
    )
    rows = run(joints, args.quick)
    elapsed = time.perf_counter() - start
    r100 = next(r for r in rows if r["joints"] == max(joints))
    print(
        f"\n{max(joints)} joints: fast {r100['fast_us']:.0f} us, bisection "
        f"{r100['bisection_ms']:.1f} ms (paper, for context: < {PAPER_MS_100:.0f} ms in Matlab "
        f"7.1 on a 2008 Mac Pro). Run time {elapsed:.1f} s."
    )
    print("\ntargets (medians):")
    goals = targets(args.quick)
    for g in goals:
        extra = (
            f" (bisection {g['bisection_ms']:.2f} ms, fast {g['fast_us']:.0f} us)"
            if "fast_us" in g
            else ""
        )
        print(
            f"  {g['target']:42s} {g['value']:8.3f} {g['unit']:2s} "
            f"{'<=' if g['unit'] == 'ms' else '>='} {g['limit']:g}: "
            f"{'met' if g['met'] else 'MISSED'}{extra}"
        )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    meta = run_meta(
        curve="Andersson 2008 eq. 19 (degree-6 Bezier), t in [0, 1]",
        odd_link=ODD_LINK,
        theta_x0=THETA_X0,
        batch=BATCH,
        batch_perturbation_sigma=0.3,
        quick=args.quick,
        numpy=np.__version__,
        numba=_numba_version(),
        paper_ms_at_100_joints=PAPER_MS_100,
        elapsed_s=elapsed,
    )
    args.out.write_text(json.dumps({"meta": meta, "rows": rows, "targets": goals}, indent=1) + "\n")
    print(f"wrote {args.out}")
    if plot(rows, args.fig):
        print(f"wrote {args.fig}")
    else:
        print("matplotlib not installed: no plot")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
