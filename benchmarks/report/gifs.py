"""One GIF of the learned gait per action space (issue 11 item 5), made with ``snake evaluate``.

For every action space of the collected families sweep, the seed with the fastest final
evaluation is run on one episode (reset seed 10000) with the top camera and written as
``docs/figures/learned_<family>.gif`` (240x180, every 2nd frame, real time), exactly what
``snake evaluate FOLDER --episodes 1 --seed 10000 --video OUT --camera top --size 240x180
--stride 2`` writes. ``learned_gifs.json`` beside them says which trial each one shows.
"""

from __future__ import annotations

from pathlib import Path

from agents.evaluate import evaluate_run
from agents.formatting import write_json
from benchmarks.report.common import FIGURES, SWEEP_RESULTS, read_json, rel
from benchmarks.report.data import LEARNING_SWEEPS, load

SIZE = (240, 180)
STRIDE = 2
SEED = 10_000
INDEX = "learned_gifs.json"


def make_gifs(source: Path = SWEEP_RESULTS, fig_dir: Path = FIGURES) -> dict[str, dict]:
    """Write the GIFs and their index; return the index (family -> what the GIF shows)."""
    families = next(filter(None, (load(name, source) for name in LEARNING_SWEEPS)), None)
    # a family the sweep has not finished yet keeps its earlier GIF and entry (its provenance
    # says which env id and commit made it)
    index: dict[str, dict] = read_json(fig_dir / INDEX) or {}
    for family, trials in (families.by_family() if families else {}).items():
        best = max(trials, key=lambda t: t.result["body_lengths_per_s"])
        out = fig_dir / f"learned_{family}.gif"
        result = evaluate_run(
            best.folder, episodes=1, seed=SEED, video=out, camera="top", size=SIZE, stride=STRIDE
        )
        index[family] = {
            "gif": out.name,
            "trial": best.name,
            "policy": rel(best.folder),
            "reset_seed": SEED,
            "body_lengths_per_s": result["body_lengths_per_s"],
            "power": result["power"],
            "frames": result["video"]["frames"],
            "provenance": result["provenance"],
        }
        print(f"gifs: {family}: {out} ({best.name}, {result['body_lengths_per_s']:.3f} BL/s)")
    if index:
        write_json(index, fig_dir / INDEX)
    return index
