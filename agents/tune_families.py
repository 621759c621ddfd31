"""Tune PPO for every action space with the same budget, and write ``configs/tuned/``.

Issue 12 item 2. For each action space one Optuna study (``snake tune``, TPE after 4 random
trials of which the first is the base config, median pruning): ``--processes`` processes share
it on one SQLite file and run ``--trials`` trials in all, each ``--timesteps`` env steps with an
evaluation every 8 192 steps for the pruner, training seed 0. The base is
``configs/forward_ppo.yaml`` with the family's shape, its policy starting at the family's
scripted gait (the committed scripted sweep, ``make results``); joint space, which has no
scripted gait, starts from ``configs/forward_joint_ppo.yaml`` at SB3's initialisation. Every
action space gets the same search space, trials and steps, and the same two fixed first trials:
the base config, and the base with :data:`QUIETER` less ``log_std_init`` (exploration std
``e**-1`` = 0.37 of the base's). Why the second: PPO learns from its noisy rollouts, and under
the default config's noise (std 0.135 per 0.1 s step) the sidewinding gait goes backwards and the
modes gait stands still at 30 W (``benchmarks/learning/exploration_noise.py``); the first
studies, whose space stopped at the base's -2, lost both gaits in every trial.

The best trial of each study becomes ``configs/tuned/<family>.yaml`` (the base config with the
trial's settings, a header saying how it was found) and ``benchmarks/results/tuned/<family>.json``
records the whole study (every trial's settings, state and score). A study that already exists
in ``--storage-dir`` is joined, so an interrupted run continues; ``--write-only`` only writes
the configs from the studies there.

    .venv/bin/python -m agents.tune_families          # about 2 h on 2 cores (make tune-configs)
    .venv/bin/python -m agents.tune_families --families bezier modes --write-only

The committed scripted gaits are read by :mod:`agents.scripted` (the benchmarks read them
there too, through ``benchmarks.common``).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

from agents.config import apply_settings, dump_config, load_config
from agents.episodes import run_meta
from agents.formatting import json_ready, write_json
from agents.scripted import scripted_gait
from agents.tune import (
    PRUNER_STARTUP_TRIALS,
    SEARCH_SPACE,
    TPE_STARTUP_TRIALS,
    apply,
    base_point,
    listed_space,
    open_study,
    queue_fixed,
    study_summary,
)

REPO = Path(__file__).resolve().parents[1]
FAMILIES = ("serpenoid", "sidewinding", "rolling", "bezier", "modes", "joint")
EVAL_FREQ = 8192
#: The second fixed trial of every study: the base with ``log_std_init`` lower by this much.
QUIETER = 1.0
#: What a study was run with (base, settings, budget), beside its database.
SETUP = "setup.json"


def base_of(family: str) -> tuple[str, list[str]]:
    """The base config file of ``family``'s study and the ``--set`` settings on top of it."""
    if family == "joint":
        return "configs/forward_joint_ppo.yaml", ["env_kwargs.shape=joint", "init_action=null"]
    action = scripted_gait(family)
    return "configs/forward_ppo.yaml", [f"env_kwargs.shape={family}", f"init_action={action}"]


def _study(folder: Path, family: str) -> Any:
    """The Optuna study of ``family`` in ``folder``, or ``None``."""
    db = folder / "study.db"
    if not db.is_file():
        return None
    import optuna

    try:
        return optuna.load_study(study_name=family, storage=f"sqlite:///{db}")
    except KeyError:  # the file has no such study
        return None


def finished_trials(folder: Path, family: str) -> int:
    """Trials of the study in ``folder`` that ended (completed or pruned); 0 without one."""
    study = _study(folder, family)
    return 0 if study is None else sum(t.state.name in ("COMPLETE", "PRUNED") for t in study.trials)


def _setup(family: str, timesteps: int) -> dict[str, Any]:
    base, settings = base_of(family)
    return {"base_config": base, "settings": settings, "timesteps_per_trial": timesteps,
            "eval_freq": EVAL_FREQ, "search_space": listed_space(), "quieter": QUIETER}  # fmt: skip


def queue_fixed_trials(family: str, folder: Path, setup: dict[str, Any]) -> None:
    """Queue the study's two fixed trials, the base and the quieter base.

    Unless they ran, wait or run (a failed one is queued again; ``snake tune`` would queue only
    the base).
    """
    cfg = apply_settings(load_config(REPO / setup["base_config"]), setup["settings"])
    base = base_point(cfg)
    low = SEARCH_SPACE["log_std_init"][1][0]
    quiet = {**base, "log_std_init": max(low, base["log_std_init"] - setup["quieter"])}
    study = open_study(f"sqlite:///{folder / 'study.db'}", family, seed=0)
    queue_fixed(study, "base", base)
    queue_fixed(study, "quiet", quiet)


def _saved_setup(folder: Path) -> dict[str, Any] | None:
    """The setup a study in ``folder`` was run with, if it was saved."""
    saved = folder / SETUP
    return json.loads(saved.read_text(encoding="utf-8")) if saved.is_file() else None


def run_study(family: str, folder: Path, trials: int, timesteps: int, processes: int) -> None:
    """Run ``processes`` ``snake tune`` processes on one study.

    They share ``trials`` trials (those the study still lacks, when it exists).
    """
    setup = _setup(family, timesteps)
    if _saved_setup(folder) not in (None, setup):
        raise SystemExit(
            f"{family}: the study in {folder} was run with another base or budget "
            f"({folder / SETUP}); give another --storage-dir"
        )
    write_json(setup, folder / SETUP)
    queue_fixed_trials(family, folder, setup)
    base = setup["base_config"]
    settings = [*setup["settings"], "vec_env=dummy", "torch_threads=1"]
    settings.append(f"eval_freq={setup['eval_freq']}")
    trials = max(0, trials - finished_trials(folder, family))
    share = [trials // processes + (i < trials % processes) for i in range(processes)]
    procs = []
    for i, n in enumerate(share):
        if n == 0:
            continue
        cmd = [sys.executable, "-m", "agents", "tune", base, "--trials", str(n)]
        cmd += ["--timesteps", str(timesteps), "--storage", f"sqlite:///{folder / 'study.db'}"]
        cmd += ["--study-name", family, "--run-dir", str(folder), "--seed", str(i)]
        for s in settings:
            cmd += ["--set", s]
        log = open(folder / f"tune_{i}.log", "w", encoding="utf-8")
        procs.append((subprocess.Popen(cmd, cwd=REPO, stdout=log, stderr=log), log))
    codes = []
    for proc, log in procs:  # every process ends before anything is reported
        codes.append((proc.wait(), log.name))
        log.close()
    for code, name in codes:
        if code != 0:
            raise SystemExit(f"{family}: snake tune exited with {code} (see {name})")


def _fixed(trials: list[dict[str, Any]], flag: str) -> dict[str, Any] | None:
    """The fixed trial marked ``flag``.

    Its completed run if one completed (a failed one is queued again), else its latest.
    """
    marked = [t for t in trials if t.get(flag)]
    done = [t for t in marked if t["state"] == "COMPLETE"]
    return (done or marked or [None])[-1]


def _score(trial: dict[str, Any] | None) -> str:
    return "n/a" if trial is None or trial["value"] is None else f"{trial['value']:.4g}"


def write_tuned(
    family: str, folder: Path, timesteps: int, out_root: Path = REPO
) -> dict[str, object] | None:
    """Write ``configs/tuned/<family>.yaml`` and ``benchmarks/results/tuned/<family>.json``.

    Both under ``out_root``, from the study in ``folder``; returns the record (``None`` when the
    study has no finished trial).
    """
    live = _study(folder, family)
    if live is None:
        return None
    study = json_ready(study_summary(live))  # from the database: study.json may be older
    if study["best"] is None:
        return None
    # a study made before setups were saved ran with today's
    setup = _saved_setup(folder) or _setup(family, timesteps)
    base_file, settings, timesteps, eval_freq = (
        setup["base_config"], setup["settings"], setup["timesteps_per_trial"], setup["eval_freq"]
    )  # fmt: skip
    base = apply_settings(load_config(REPO / base_file), settings)
    tuned = apply(base, study["best"]["params"])
    quiet_numbers = {t.number for t in live.trials if t.user_attrs.get("quiet")}
    for t in study["trials"]:
        t["quiet"] = t["number"] in quiet_numbers
    first, quiet = _fixed(study["trials"], "base"), _fixed(study["trials"], "quiet")
    states: dict[str, int] = {}
    for t in study["trials"]:
        states[t["state"].lower()] = states.get(t["state"].lower(), 0) + 1
        t.pop("run_dir", None)  # a path on the machine that ran it
        final = folder / "trials" / f"{t['number']:04d}" / "eval.json"
        if t["state"] == "COMPLETE" and final.is_file():  # the scored evaluation's metrics
            result = json.loads(final.read_text(encoding="utf-8"))
            t["metrics"] = {
                k: result.get(k) for k in ("body_lengths_per_s", "forward_velocity", "power")
            }
    start = (
        "SB3's initialisation (joint space has no scripted gait)"
        if family == "joint"
        else "the family's scripted gait (benchmarks/results/sweeps/scripted)"
    )
    base_score = _score(first)
    quiet_score = ""
    if quiet is not None:
        quieter = quiet["params"]["log_std_init"]
        quiet_score = f", the base with log_std_init {quieter:g} scored {_score(quiet)}"
    fixed = "the first two are the base and the quieter base" if quiet else "the first is the base"
    header = [
        f"# {family}: {base_file} with shape {family}, its PPO settings tuned by `snake tune`",
        f"# (agents/tune_families.py, issue 12): {len(study['trials'])} Optuna trials of "
        f"{timesteps} env steps on {base['env_id']},",
        f"# TPE after {TPE_STARTUP_TRIALS} trials ({fixed}, then random), median "
        f"pruning after {PRUNER_STARTUP_TRIALS} trials at",
        f"# every {eval_freq}-step evaluation, training seed 0; "
        + ", ".join(f"{v} {k}" for k, v in sorted(states.items()))
        + ". Score: mean return of",
        f"# {base['eval_episodes']} deterministic episodes. Best: trial {study['best']['number']}, "
        f"{study['best']['value']:.4g}; the base config scored {base_score}{quiet_score}.",
        f"# The policy starts at {start}.",
        f"# Record of the study: benchmarks/results/tuned/{family}.json.",
    ]
    out = out_root / "configs" / "tuned" / f"{family}.yaml"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(header) + "\n" + dump_config(tuned), encoding="utf-8")
    record = run_meta(
        env_id=base["env_id"],
        family=family,
        base_config=base_file,
        settings=settings,
        timesteps_per_trial=timesteps,
        eval_freq=eval_freq,
        base_trial=None if first is None else first["number"],
        base_score=None if first is None else first["value"],
        quiet_trial=None if quiet is None else quiet["number"],
        quiet_score=None if quiet is None else quiet["value"],
        **study,
    )
    write_json(record, out_root / "benchmarks" / "results" / "tuned" / f"{family}.json")
    return record


def main() -> None:
    """Run (or join) the studies, then write the tuned configs."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--families", nargs="+", choices=FAMILIES, default=list(FAMILIES))
    ap.add_argument("--trials", type=int, default=6, help="trials per study (default 6)")
    ap.add_argument("--timesteps", type=int, default=32768, help="env steps per trial")
    ap.add_argument("--processes", type=int, default=2, help="processes per study (CPUs)")
    ap.add_argument("--storage-dir", type=Path, default=REPO / "runs" / "tune_families")
    ap.add_argument("--write-only", action="store_true", help="write configs from the studies")
    args = ap.parse_args()
    for family in args.families:
        folder = args.storage_dir.resolve() / family  # the processes run in the repository
        folder.mkdir(parents=True, exist_ok=True)
        if not args.write_only:
            run_study(family, folder, args.trials, args.timesteps, args.processes)
        record = write_tuned(family, folder, args.timesteps)
        if record is None:
            print(f"{family}: no finished trial in {folder}")
            continue
        print(
            f"{family}: best {record['best']['value']:.4g} (trial {record['best']['number']}), "
            f"base {record['base_score']}"
        )


if __name__ == "__main__":
    main()
