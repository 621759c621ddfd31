"""``snake tune``: search PPO's hyperparameters with Optuna (TPE, median pruning).

Each Optuna trial samples the search space below into the base config, trains it like
``snake train`` into ``<run-dir>/trials/<number>/``, reports every periodic evaluation's mean
return to Optuna (a trial whose curve falls below the median of earlier trials at the same
step is pruned: its training stops there), and scores a finished run by the mean return of
its final evaluation (``eval_episodes`` deterministic episodes, seeds as in training).

The study lives in ``--storage``: by default a SQLite file in the run folder
(``sqlite:///<run-dir>/study.db``); with a database URL (``postgresql://user@host/db``,
``mysql://...``) several processes, on one machine or many, work on one study -- start
``snake tune`` with the same ``--storage`` and ``--study-name`` wherever there are CPUs
(SQLite is for processes on one machine). The best trial so far is written as a normal config
(``<run-dir>/best.yaml``) that ``snake train`` accepts, beside ``study.json`` (every trial's
parameters, value and state).

Search space (:data:`SEARCH_SPACE`; PPO only):

| key | values |
|---|---|
| ``learning_rate`` | log-uniform 1e-4 .. 3e-3 |
| ``n_steps`` (per env) | 256, 512, 1024, 2048 |
| ``batch_size`` | 64, 128, 256 |
| ``gamma`` | 0.95, 0.98, 0.99, 0.995 |
| ``gae_lambda`` | uniform 0.8 .. 0.99 |
| ``ent_coef`` | log-uniform 1e-8 .. 1e-2 |
| network width (``net_arch`` pi and vf, 2 layers) | 32, 64, 128 |
| ``log_std_init`` | uniform -4 .. 0 |

The first trial of a new study (and of one whose base trial failed) is the base config's
own point (:func:`base_point`: its values, each brought into the space -- a float clamped to
its range, so ``ent_coef: 0`` is tried as 1e-8, a choice rounded to the nearest one, a
``lin_`` schedule as its start), so the best config scores at least as well as that point on
the study's own score; it is the base config itself when the base lies in the space. On a
shared server database (not SQLite) two processes starting together may both queue it. The
TPE sampler draws its first :data:`TPE_STARTUP_TRIALS` points at random, then models the
finished trials.
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import json
import math
import os
import socket
import time
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

from agents.arguments import apply_overrides, load_cfg, nonnegative_int, positive_int
from agents.config import dump_config, validate_config
from agents.errors import ConfigError, SnakeCLIError
from agents.formatting import json_ready

try:
    import fcntl
except ImportError:  # pragma: no cover - not on Windows: SQLite creation is only retried
    fcntl = None  # type: ignore[assignment]

#: name -> (kind, arguments): "log" (low, high), "float" (low, high), "cat" (choices).
SEARCH_SPACE: dict[str, tuple[str, tuple[Any, ...]]] = {
    "learning_rate": ("log", (1e-4, 3e-3)),
    "n_steps": ("cat", (256, 512, 1024, 2048)),
    "batch_size": ("cat", (64, 128, 256)),
    "gamma": ("cat", (0.95, 0.98, 0.99, 0.995)),
    "gae_lambda": ("float", (0.8, 0.99)),
    "ent_coef": ("log", (1e-8, 1e-2)),
    "net_width": ("cat", (32, 64, 128)),
    "log_std_init": ("float", (-4.0, 0.0)),
}
#: Random trials (the base config's included) before TPE models the finished ones.
TPE_STARTUP_TRIALS = 4
#: A process joining a study with N trials seeds its sampler with seed + N * this.
JOIN_SEED_STRIDE = 7919
#: States of a fixed trial (the base) that keep it from being queued again: only a failed one is.
KEPT_STATES = ("COMPLETE", "PRUNED", "WAITING", "RUNNING")
#: Median pruning starts once this many trials have finished.
PRUNER_STARTUP_TRIALS = 4
#: Tries to create or join a study on a database other processes may be creating.
STORAGE_ATTEMPTS = 5


def sample(trial: Any) -> dict[str, Any]:
    """Draw one point of :data:`SEARCH_SPACE` from an Optuna trial."""
    out = {}
    for name, (kind, args) in SEARCH_SPACE.items():
        if kind == "log":
            out[name] = trial.suggest_float(name, *args, log=True)
        elif kind == "float":
            out[name] = trial.suggest_float(name, *args)
        else:
            out[name] = trial.suggest_categorical(name, list(args))
    return out


def base_point(cfg: Mapping[str, Any]) -> dict[str, Any]:
    """The point of :data:`SEARCH_SPACE` nearest to the config ``cfg``'s own settings.

    A key the config leaves out takes the algorithm's default (``net_width`` 64 as SB3's
    ``MlpPolicy``, ``log_std_init`` 0); floats are clamped to their range, choices rounded to
    the nearest one (the network width from the first policy layer).
    """
    from agents.config import algo_defaults

    kwargs = dict(cfg.get("algo_kwargs") or {})
    defaults = algo_defaults(cfg["algo"])
    policy = dict(kwargs.get("policy_kwargs") or {})
    arch = policy.get("net_arch")
    layers = arch.get("pi") if isinstance(arch, Mapping) else arch
    own = {
        "net_width": layers[0] if isinstance(layers, list | tuple) and layers else 64,
        "log_std_init": policy.get("log_std_init", 0.0),
    }
    point = {}
    for name, (kind, args) in SEARCH_SPACE.items():
        value = own[name] if name in own else kwargs.get(name, defaults.get(name))
        if isinstance(value, str) and value.startswith("lin_"):  # a schedule: its start
            value = value[4:]
        if kind == "cat":
            point[name] = min(args, key=lambda c, v=float(value): abs(float(c) - v))
        else:
            point[name] = min(max(float(value), args[0]), args[1])
    return point


def apply(cfg: Mapping[str, Any], params: Mapping[str, Any]) -> dict[str, Any]:
    """The config ``cfg`` with the sampled ``params`` in its ``algo_kwargs``, validated."""
    out = copy.deepcopy(dict(cfg))
    kwargs = out.setdefault("algo_kwargs", {})
    policy = kwargs.setdefault("policy_kwargs", {})
    for name, value in params.items():
        if name == "net_width":
            policy["net_arch"] = {"pi": [value, value], "vf": [value, value]}
        elif name == "log_std_init":
            policy["log_std_init"] = value
        else:
            kwargs[name] = value
    return validate_config(out, source="snake tune")


def default_storage(run_dir: Path) -> str:
    """The SQLite URL of the study file in ``run_dir``."""
    return f"sqlite:///{(Path(run_dir) / 'study.db').resolve()}"


def _sqlite_lock(storage: str) -> contextlib.AbstractContextManager[Any]:
    """An exclusive lock beside a SQLite study file (no lock for other storages)."""
    prefix = "sqlite:///"
    if not storage.startswith(prefix) or fcntl is None or ":memory:" in storage:
        return contextlib.nullcontext()
    path = Path(storage[len(prefix) :])

    @contextlib.contextmanager
    def held() -> Iterator[None]:
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(path.with_name(path.name + ".lock"), "a") as fh:
            fcntl.flock(fh, fcntl.LOCK_EX)
            try:
                yield
            finally:
                fcntl.flock(fh, fcntl.LOCK_UN)

    return held()


def open_study(storage: str, study_name: str, *, seed: int) -> Any:
    """Create the study in ``storage`` or join it if it exists.

    Processes that start together on a fresh database race to create its tables (SQLAlchemy
    raises ``IntegrityError`` / ``OperationalError`` in the loser): on SQLite the creation is
    serialised by a file lock beside the database, on other databases it is retried
    :data:`STORAGE_ATTEMPTS` times.

    Args:
        storage: Optuna storage URL.
        study_name: The study's name.
        seed: TPE sampler seed.

    Returns:
        The ``optuna.Study``.

    Raises:
        SnakeCLIError: The storage cannot be opened (one line, naming the URL).
    """
    import optuna

    for attempt in range(STORAGE_ATTEMPTS):
        try:
            with _sqlite_lock(storage):
                study = optuna.create_study(
                    study_name=study_name,
                    storage=storage,
                    direction="maximize",
                    sampler=_sampler(seed),
                    pruner=optuna.pruners.MedianPruner(n_startup_trials=PRUNER_STARTUP_TRIALS),
                    load_if_exists=True,
                )
                joined = len(study.get_trials(deepcopy=False))
                if joined:
                    # a process that joins later with the same seed (a resumed run) must not
                    # draw the points that seed drew before: mix in the trials already there
                    study.sampler = _sampler((seed + JOIN_SEED_STRIDE * joined) % 2**32)
                return study
        except Exception as exc:
            if attempt + 1 < STORAGE_ATTEMPTS and _is_creation_race(exc):
                time.sleep(0.2 * (attempt + 1))
                continue
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            raise SnakeCLIError(f"--storage {storage}: {first}") from None
    raise AssertionError("unreachable")  # pragma: no cover


def _sampler(seed: int) -> Any:
    import optuna

    return optuna.samplers.TPESampler(seed=seed, n_startup_trials=TPE_STARTUP_TRIALS)


def _is_creation_race(exc: BaseException) -> bool:
    try:
        from sqlalchemy.exc import IntegrityError, OperationalError
    except ImportError:  # pragma: no cover - optuna's RDB storage needs SQLAlchemy
        return False
    return isinstance(exc, IntegrityError | OperationalError)


def _objective(trial: Any, cfg: Mapping[str, Any], run_dir: Path) -> float:
    import optuna

    from agents.evaluate import evaluate_run
    from agents.formatting import write_json
    from agents.train import train

    params = sample(trial)
    trial_cfg = apply(cfg, params)
    trial.set_user_attr("host", f"{socket.gethostname()}:{os.getpid()}")
    folder = Path(run_dir) / "trials" / f"{trial.number:04d}"
    trial.set_user_attr("run_dir", str(folder))
    evals = 0

    def on_eval(timesteps: int, returns: list[float]) -> bool:
        nonlocal evals
        evals += 1
        trial.report(sum(returns) / len(returns), step=timesteps)
        return not trial.should_prune()

    command = ["snake", "tune", f"(trial {trial.number})", str(folder)]
    code = train(trial_cfg, folder, command, overwrite=True, progress=False, on_eval=on_eval)
    if code != 0:
        raise SnakeCLIError(f"trial {trial.number} stopped (exit code {code})")
    if trial.should_prune():
        raise optuna.TrialPruned(f"pruned after {evals} evaluation(s)")
    result = evaluate_run(folder, episodes=trial_cfg["eval_episodes"])
    write_json(result, folder / "eval.json")
    return float(result["mean_return"])


def _run_trial(study: Any, storage: str, cfg: Mapping[str, Any], run_dir: Path) -> None:
    """Ask the study for a trial, run it and tell the study how it ended.

    ``study.optimize`` would ask without a lock: on SQLite two processes can then both pop the
    same queued trial (the base config) and the second fails to tell a trial already COMPLETE
    (seen once in CI, 2026-12-17). The ask is serialised by the file lock beside the database.
    """
    import optuna

    with _sqlite_lock(storage):
        trial = study.ask()
    try:
        value = _objective(trial, cfg, run_dir)
    except optuna.TrialPruned:
        study.tell(trial, state=optuna.trial.TrialState.PRUNED)
    except BaseException:
        study.tell(trial, state=optuna.trial.TrialState.FAIL)
        raise
    else:
        study.tell(trial, value)


def _space_of(distribution: Any) -> list[Any]:
    """An Optuna distribution as ``[kind, arguments]`` (the form of :data:`SEARCH_SPACE`)."""
    if hasattr(distribution, "choices"):
        return ["cat", list(distribution.choices)]
    kind = "log" if getattr(distribution, "log", False) else "float"
    return [kind, [distribution.low, distribution.high]]


def listed_space() -> dict[str, list[Any]]:
    """:data:`SEARCH_SPACE` as ``{name: [kind, [arguments]]}`` (the form records keep)."""
    return {k: [kind, list(a)] for k, (kind, a) in SEARCH_SPACE.items()}


def queue_fixed(study: Any, flag: str, point: Mapping[str, Any]) -> None:
    """Queue ``point`` as a trial marked ``flag``, unless a trial so marked is kept.

    Kept: in :data:`KEPT_STATES`; so it is queued in a new study, or after its trial failed.
    """
    if not any(t.user_attrs.get(flag) and t.state.name in KEPT_STATES for t in study.trials):
        study.enqueue_trial(dict(point), user_attrs={flag: True})


def study_space(study: Any) -> dict[str, list[Any]]:
    """The search space the study's trials were drawn from, as ``{name: [kind, arguments]}``.

    A key no trial has drawn yet takes :data:`SEARCH_SPACE`'s.
    """
    space = listed_space()
    seen: set[str] = set()
    for t in study.trials:
        for name, dist in t.distributions.items():
            if name not in seen:
                space[name] = _space_of(dist)
                seen.add(name)
    return space


def study_summary(study: Any) -> dict[str, Any]:
    """Every trial's number, state, value, parameters and host; the space; the best trial.

    The space is the one the trials were drawn from (:func:`study_space`).
    """
    trials = [
        {
            "number": t.number,
            "state": t.state.name,
            "value": t.value,
            "params": t.params,
            "host": t.user_attrs.get("host"),
            "base": bool(t.user_attrs.get("base", False)),
            "run_dir": t.user_attrs.get("run_dir"),
        }
        for t in study.trials
    ]
    done = [t for t in study.trials if t.state.name == "COMPLETE"]
    best = max(done, key=lambda t: t.value) if done else None
    return {
        "study_name": study.study_name,
        "direction": "maximize",
        "search_space": study_space(study),
        "best": None
        if best is None
        else {"number": best.number, "value": best.value, "params": best.params},
        "trials": trials,
    }


def tune(
    cfg: dict[str, Any],
    run_dir: Path,
    *,
    trials: int,
    storage: str | None = None,
    study_name: str | None = None,
    seed: int | None = None,
) -> dict[str, Any]:
    """Run ``trials`` Optuna trials of ``cfg``'s hyperparameters (more if others join).

    Args:
        cfg: A resolved PPO config (the base of every trial).
        run_dir: Folder of the trials' run folders, ``best.yaml`` and ``study.json``.
        trials: Trials this process runs.
        storage: Optuna storage URL (default: :func:`default_storage`).
        study_name: The study (default: the run folder's name); created if new, joined if not.
        seed: TPE sampler seed (default: the config's seed plus the process id, so processes
            sharing a study draw different points).

    Returns:
        :func:`study_summary` of the whole study after this process's trials.
    """
    if cfg["algo"] != "PPO":
        raise ConfigError(
            f"snake tune searches PPO's hyperparameters; the config has {cfg['algo']}"
        )
    try:
        import optuna
    except ImportError:
        raise SnakeCLIError(
            "Optuna is not installed; install the 'sweep' extra: pip install 'snake_env[sweep]'"
        ) from None
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    storage = storage or default_storage(run_dir)
    study_name = study_name or run_dir.name
    if seed is None:
        seed = (cfg["seed"] or 0) + os.getpid()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = open_study(storage, study_name, seed=seed)
    ours, theirs = listed_space(), study_space(study)
    if theirs != ours:
        changed = sorted(k for k, v in theirs.items() if ours.get(k) != v)
        raise SnakeCLIError(
            f"study {study_name!r} was searched over another space ({', '.join(changed)} "
            "differ from this version's); give another --study-name or --storage"
        )
    with _sqlite_lock(storage):  # one process enqueues the base, the others see it
        queue_fixed(study, "base", base_point(cfg))
    for _ in range(trials):
        _run_trial(study, storage, cfg, run_dir)
    summary = study_summary(study)
    (run_dir / "study.json").write_text(
        json.dumps(json_ready(summary), indent=1) + "\n", encoding="utf-8"
    )
    if summary["best"] is not None:
        best = apply(cfg, summary["best"]["params"])
        header = (
            f"# Best of Optuna study {study_name!r} (trial {summary['best']['number']}, "
            f"mean return {summary['best']['value']:.4g}); written by snake tune\n"
        )
        (run_dir / "best.yaml").write_text(header + dump_config(best), encoding="utf-8")
    return summary


def format_summary(summary: Mapping[str, Any]) -> str:
    """Lines of the study: one per trial, then the best."""
    lines = []
    for t in summary["trials"]:
        value = t["value"]
        shown = "-" if value is None or not math.isfinite(value) else f"{value:.4g}"
        lines.append(f"  trial {t['number']:>3}  {t['state']:<8}  {shown:>9}  {t['host']}")
    best = summary["best"]
    if best is not None:
        lines.append(f"best: trial {best['number']}, mean return {best['value']:.4g}")
    return "\n".join(lines)


# -- the snake tune command -----------------------------------------------------------------------
def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``snake tune`` to the ``snake`` command's subparsers ``sub``."""
    parser = sub.add_parser(
        "tune",
        help="search PPO hyperparameters of a config with Optuna (TPE, median pruning)",
        description=(
            "Run N Optuna trials: each samples learning rate, n_steps, batch size, gamma, GAE "
            "lambda, entropy coefficient, network width and log_std_init into CONFIG, trains "
            "it into RUN_DIR/trials/NUMBER/ (pruned when its evaluation curve falls below the "
            "median), and scores it by its final evaluation. Writes RUN_DIR/best.yaml (a "
            "config for 'snake train') and RUN_DIR/study.json. Processes given the same "
            "--storage and --study-name share one study. Needs the 'sweep' extra (optuna)."
        ),
    )
    parser.add_argument(
        "config", nargs="?", type=Path, help="YAML config (default: the embedded forward_ppo)"
    )
    parser.add_argument(
        "--trials", type=positive_int, required=True, metavar="N", help="trials this process runs"
    )
    parser.add_argument(
        "--storage",
        metavar="URL",
        help="Optuna storage: sqlite:///FILE, postgresql://..., mysql://... "
        "(default: sqlite:///RUN_DIR/study.db)",
    )
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        dest="settings",
        metavar="KEY=VALUE",
        help="set a key of the base config (dotted, the value is YAML; e.g. "
        "env_kwargs.shape=bezier init_action=GAIT.json); repeatable",
    )
    parser.add_argument("--study-name", metavar="S", help="study name (default: RUN_DIR's name)")
    parser.add_argument("--timesteps", type=positive_int, metavar="T", help="timesteps per trial")
    parser.add_argument("--run-dir", type=Path, help="default: runs/tune/<config file stem>")
    parser.add_argument(
        "--seed", type=nonnegative_int, help="sampler seed (default: config seed + process id)"
    )
    parser.set_defaults(run=run_command)
    return parser


def run_command(args: argparse.Namespace, command: Sequence[str]) -> int:
    """Run ``snake tune`` with the parsed ``args`` (``command``: the command line)."""
    cfg, name = load_cfg(args.config, args.settings)
    cfg = apply_overrides(cfg, total_timesteps=args.timesteps)
    run_dir = args.run_dir if args.run_dir is not None else Path("runs") / "tune" / name
    summary = tune(
        cfg, run_dir, trials=args.trials, storage=args.storage, study_name=args.study_name,
        seed=args.seed,
    )  # fmt: skip
    print(format_summary(summary))
    if summary["best"] is not None:
        print(f"snake tune: best config in {run_dir / 'best.yaml'}")
    return 0
