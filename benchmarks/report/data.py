"""The committed sweep results: copied from a sweep's storage, read back for the report."""

from __future__ import annotations

import contextlib
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from agents.run import RunDir, load_eval_history
from agents.sweep import load_sweep, transfer_path, trial_rows, write_results
from benchmarks.report.common import ROOT, SWEEP_RESULTS, read_json, rel

#: The sweeps of ``make results``, by name: the report's sections read these.
SWEEP_FILES = {
    "scripted": ROOT / "configs" / "sweeps" / "scripted.yaml",
    "default_seeds": ROOT / "configs" / "sweeps" / "default_seeds.yaml",
    "families": ROOT / "configs" / "sweeps" / "families.yaml",
    "families_warm": ROOT / "configs" / "sweeps" / "families_warm.yaml",
    "families_tuned": ROOT / "configs" / "sweeps" / "families_tuned.yaml",
    "goal": ROOT / "configs" / "sweeps" / "goal.yaml",
    "path": ROOT / "configs" / "sweeps" / "path.yaml",
    "path_v6": ROOT / "configs" / "sweeps" / "path_v6.yaml",
    "path_v6_tracking": ROOT / "configs" / "sweeps" / "path_v6_tracking.yaml",
    "terrain": ROOT / "configs" / "sweeps" / "terrain.yaml",
    "terrain_slope": ROOT / "configs" / "sweeps" / "terrain_slope.yaml",
    "terrain_tuned": ROOT / "configs" / "sweeps" / "terrain_tuned.yaml",
    "slope_v6_serpenoid": ROOT / "configs" / "sweeps" / "slope_v6_serpenoid.yaml",
    "slope_v6_residual": ROOT / "configs" / "sweeps" / "slope_v6_residual.yaml",
    "goal_v6_residual": ROOT / "configs" / "sweeps" / "goal_v6_residual.yaml",
    "path_v6_residual_modes": ROOT / "configs" / "sweeps" / "path_v6_residual_modes.yaml",
    "goal_v6_residual_modes": ROOT / "configs" / "sweeps" / "goal_v6_residual_modes.yaml",
    "goal_v6_bearing": ROOT / "configs" / "sweeps" / "goal_v6_bearing.yaml",
    "path_v6_modes": ROOT / "configs" / "sweeps" / "path_v6_modes.yaml",
    "path_v6_modes_tracking": ROOT / "configs" / "sweeps" / "path_v6_modes_tracking.yaml",
    "goal_v6_modes": ROOT / "configs" / "sweeps" / "goal_v6_modes.yaml",
    "goal_v6_modes_stage2": ROOT / "configs" / "sweeps" / "goal_v6_modes_stage2.yaml",
    "goal_v6_turn": ROOT / "configs" / "sweeps" / "goal_v6_turn.yaml",
    "goal_v6_mirror": ROOT / "configs" / "sweeps" / "goal_v6_mirror.yaml",
    "goal_v6_mirror_stage2": ROOT / "configs" / "sweeps" / "goal_v6_mirror_stage2.yaml",
    "path_v6_mirror_tracking": ROOT / "configs" / "sweeps" / "path_v6_mirror_tracking.yaml",
    "goal_v6_mirror_task": ROOT / "configs" / "sweeps" / "goal_v6_mirror_task.yaml",
}


#: The learning sweeps of issue 11 item 3, the one the report is built on first: each family
#: with its tuned config, then with the default config from its scripted gait, then from SB3's
#: start. The others follow as comparison tables.
LEARNING_SWEEPS = ("families_tuned", "families_warm", "families")


def kept_files(run: RunDir) -> tuple[Path, ...]:
    """What a finished trial keeps in the repository: enough for ``snake evaluate`` on it and for
    every table (no checkpoints, TensorBoard or monitor logs)."""
    return (
        run.config,
        run.state,
        run.model,
        run.vecnormalize,
        run.evaluations_npz,
        run.evaluations_csv,
        run.eval_json,
        transfer_path(run),
        run.baseline_json,
    )


@dataclass
class TrialResult:
    """One trial of a committed sweep: its result row and the files of its folder."""

    row: dict[str, Any]
    folder: Path | None
    config: dict[str, Any] = field(default_factory=dict)
    eval: dict[str, Any] | None = None
    baseline: dict[str, Any] | None = None
    transfer: dict[str, Any] | None = None
    state: dict[str, Any] = field(default_factory=dict)
    history: dict[str, list[Any]] = field(default_factory=dict)

    @property
    def name(self) -> str:
        """The trial's name (``000_seed=0_shape=serpenoid``)."""
        return str(self.row["trial"])

    @property
    def done(self) -> bool:
        """The trial finished and its final evaluation (or search) is there."""
        return self.row.get("status") == "completed" and (
            self.eval is not None or self.baseline is not None
        )

    @property
    def family(self) -> str:
        """The action space (the config's ``env_kwargs.shape``)."""
        return str((self.config.get("env_kwargs") or {}).get("shape", self.row.get("shape")))

    @property
    def seed(self) -> int:
        """The training (or search) seed."""
        return int(self.config.get("seed", self.row.get("seed", 0)) or 0)

    @property
    def result(self) -> dict[str, Any] | None:
        """The final evaluation: the policy's, or the tuned scripted gait's."""
        return self.eval if self.eval is not None else self.baseline


@dataclass
class SweepResult:
    """A committed sweep: what it was (``sweep``), when it was collected and its trials."""

    name: str
    sweep: dict[str, Any]
    provenance: dict[str, Any]
    trials: list[TrialResult]

    def done(self) -> list[TrialResult]:
        """The finished trials."""
        return [t for t in self.trials if t.done]

    def by_family(self) -> dict[str, list[TrialResult]]:
        """Finished trials per action space, in seed order."""
        out: dict[str, list[TrialResult]] = {}
        for t in sorted(self.done(), key=lambda t: t.seed):
            out.setdefault(t.family, []).append(t)
        return out


def collect(
    storage: Path,
    dest: Path = SWEEP_RESULTS,
    names: list[str] | None = None,
    files: dict[str, Path] = SWEEP_FILES,
) -> list[Path]:
    """Copy the sweeps ``names`` (default: all of ``files``) from ``storage`` to ``dest``.

    Rows are made from the run folders (:func:`agents.sweep.trial_rows`), so a sweep that is
    still running or was interrupted is collected as far as it got; a trial's files are copied
    once it has finished. Returns the ``results.json`` paths written.
    """
    written = []
    for name in names or list(files):
        if not Path(files[name]).is_file():
            print(f"collect: {name}: no sweep file {rel(Path(files[name]))}")
            continue
        with contextlib.chdir(ROOT):  # a sweep file's base is relative to the repository
            sweep = load_sweep(files[name], check_envs=False)
        if not (Path(storage) / sweep.name / "trials").is_dir():
            print(f"collect: {name}: not started in {storage}")
            continue
        rows = []
        for row in trial_rows(sweep, Path(storage)):
            src, target = Path(row["run_dir"]), dest / sweep.name / "trials" / row["trial"]
            row = {**row, "run_dir": None}
            if row["status"] == "completed":
                target.mkdir(parents=True, exist_ok=True)
                for keep in kept_files(RunDir(src)):
                    if keep.is_file():
                        shutil.copy2(keep, target / keep.name)
                row["run_dir"] = rel(target)
            rows.append(row)
        write_results(sweep, dest, rows)
        done = sum(r["status"] == "completed" for r in rows)
        print(f"collect: {name}: {done} of {len(rows)} trials finished -> {rel(dest / sweep.name)}")
        written.append(dest / sweep.name / "results.json")
    return written


def load(name: str, source: Path = SWEEP_RESULTS) -> SweepResult | None:
    """The committed sweep ``name`` (``None`` when it has not been collected)."""
    data = read_json(source / name / "results.json")
    if data is None:
        return None
    trials = []
    for row in data["trials"]:
        folder = ROOT / row["run_dir"] if row.get("run_dir") else None
        t = TrialResult(row=row, folder=folder)
        if folder is not None:
            run = RunDir(folder)
            if run.config.is_file():  # as recorded: not re-validated against today's code
                t.config = yaml.safe_load(run.config.read_text("utf-8")) or {}
            t.eval = read_json(run.eval_json)
            t.baseline = read_json(run.baseline_json)
            t.transfer = read_json(transfer_path(run))
            t.state = run.read_state()
            t.history = load_eval_history(run.evaluations_npz)
        trials.append(t)
    return SweepResult(name, data.get("sweep") or {}, data.get("provenance") or {}, trials)
