"""The ``snake`` command: train, evaluate, baseline, compare, report, sweep and tune.

Errors the user can fix (bad config, missing run folder, unsupported option combination) are
printed as one line on stderr with exit code 2, never as a traceback.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from agents.errors import SnakeCLIError

EXIT_USAGE = 2


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line: ``snake CMD: error: ...``."""

    def error(self, message: str) -> NoReturn:
        """Print a one-line error and exit with code 2."""
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _int_at_least(minimum: int, what: str):
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"expected {what}, got {value}")
        return value

    return parse


_positive_int = _int_at_least(1, "a positive integer")
_nonnegative_int = _int_at_least(0, "an integer >= 0")


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT, got {text!r}") from None
    if not (16 <= w <= 4096 and 16 <= h <= 4096):
        raise argparse.ArgumentTypeError(f"sizes must be 16..4096 pixels, got {text!r}")
    return w, h


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="snake",
        description="Train, evaluate and compare agents on the snake_env Gymnasium environments.",
        epilog="Run 'snake COMMAND --help' for the options of a command.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    train = sub.add_parser(
        "train",
        help="train an agent from a YAML config into a run folder, or resume a run",
        description=(
            "Train a stable-baselines3 agent. Writes RUN_DIR/config.yaml (resolved config), "
            "command.txt, model.zip, vecnormalize.pkl, checkpoints/, tb/ (TensorBoard), "
            "evaluations.npz/.csv and learning_curve.png. SIGINT/SIGTERM saves a checkpoint "
            "and exits with code 130; continue with 'snake train --resume RUN_DIR'."
        ),
    )
    train.add_argument(
        "config",
        nargs="?",
        type=Path,
        help="YAML config (default: the embedded configs/forward_ppo.yaml)",
    )
    train.add_argument("--run-dir", type=Path, help="run folder (default: runs/<config file stem>)")
    train.add_argument(
        "--resume",
        type=Path,
        metavar="RUN_DIR",
        help="continue this run from its newest model or checkpoint (same timestep counter, "
        "optimizer state, VecNormalize stats and TensorBoard run)",
    )
    train.add_argument(
        "--timesteps",
        type=_positive_int,
        metavar="N",
        help="total timesteps (overrides total_timesteps; with --resume: the new total)",
    )
    train.add_argument("--seed", type=_nonnegative_int, help="random seed (overrides seed)")
    train.add_argument(
        "--n-envs", type=_positive_int, metavar="K", help="parallel environments (overrides n_envs)"
    )
    train.add_argument(
        "--init-action",
        metavar="GAIT",
        help="start the policy at the tuned_action of this snake baseline JSON, or 'none' for "
        "stable-baselines3's initialisation (overrides init_action)",
    )
    train.add_argument(
        "--set",
        action="append",
        default=[],
        dest="settings",
        metavar="KEY=VALUE",
        help="set a config key (dotted, e.g. algo_kwargs.learning_rate=3e-4 or "
        "env_kwargs.shape=bezier; the value is YAML); repeatable, applied after CONFIG",
    )
    train.add_argument(
        "--overwrite",
        action="store_true",
        help="delete the artifacts of a previous run in RUN_DIR and start over",
    )
    train.add_argument(
        "--no-progress",
        action="store_true",
        help="no progress bar (it is also off when stdout is not a terminal)",
    )
    train.add_argument(
        "-v", "--verbose", action="store_true", help="print stable-baselines3 training logs"
    )

    evaluate = sub.add_parser(
        "evaluate",
        help="run deterministic episodes of a trained policy and report metrics",
        description=(
            "Load RUN_DIR/model.zip and RUN_DIR/vecnormalize.pkl (training=False, "
            "norm_reward=False), run deterministic episodes and print a table. Metrics are "
            "per-episode means of the env's info values, then means over episodes."
        ),
    )
    evaluate.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="run folder")
    evaluate.add_argument(
        "--episodes", type=_positive_int, default=5, metavar="K", help="episodes (default 5)"
    )
    evaluate.add_argument("--json", type=Path, metavar="OUT", help="write the results as JSON")
    evaluate.add_argument(
        "--video",
        type=Path,
        metavar="OUT",
        help="record the first episode to OUT (.gif with Pillow, .mp4 with imageio-ffmpeg)",
    )
    evaluate.add_argument(
        "--camera",
        choices=("follow", "top", "side"),
        help="camera of the video (default: the env's, 'follow')",
    )
    evaluate.add_argument(
        "--fps",
        type=float,
        help="frames per second of the video (default: real time, the env's control rate)",
    )
    evaluate.add_argument(
        "--size", type=_size, metavar="WxH", help="frame size of the video (default: the env's)"
    )
    evaluate.add_argument(
        "--stride",
        type=_positive_int,
        default=1,
        metavar="K",
        help="keep every K-th frame of the video (still real time; a smaller file)",
    )
    evaluate.add_argument(
        "--n-segments",
        type=_positive_int,
        metavar="M",
        help="run the policy on a snake with M segments (shape families only, not 'joint')",
    )
    evaluate.add_argument("--shape", help="override the shape family of the env")
    evaluate.add_argument(
        "--seed",
        type=_nonnegative_int,
        help="seed of the first episode (default: config seed + 10000)",
    )

    compare = sub.add_parser(
        "compare",
        help="run several policies on the same seed, side by side in one video",
        description=(
            "Run each item on the same reset seed and write one video with a titled panel "
            "per item, each carrying its time, speed (BL/s) and power. An item is a run "
            "folder (its trained model), a 'snake baseline --json' file (its scripted gait) "
            "or a config YAML (a scripted gait tuned now by CMA-ES)."
        ),
    )
    compare.add_argument("items", nargs="+", metavar="RUN_OR_CONFIG", help="panels, in order")
    compare.add_argument(
        "--video", type=Path, required=True, metavar="OUT", help="output .gif or .mp4"
    )
    compare.add_argument(
        "--seed", type=_nonnegative_int, default=10_000, help="reset seed (default 10000)"
    )
    compare.add_argument("--camera", choices=("follow", "top", "side"), default="follow")
    compare.add_argument("--fps", type=float, help="frames per second (default: real time)")
    compare.add_argument(
        "--size",
        type=_size,
        default=(400, 300),
        metavar="WxH",
        help="panel size in pixels (default 400x300)",
    )
    compare.add_argument("--still", type=Path, metavar="PNG", help="also save the middle frame")
    compare.add_argument(
        "--stride",
        type=_positive_int,
        default=1,
        metavar="K",
        help="keep every K-th frame (smaller files; playback stays real time)",
    )
    compare.add_argument("--json", type=Path, metavar="OUT", help="write the panels' metrics")

    baseline = sub.add_parser(
        "baseline",
        help="tune a scripted gait (constant action) with CMA-ES and evaluate it",
        description=(
            "For the shape families the action is the normalized shape parameter vector and "
            "the env advances the gait phase, so a constant action is a scripted gait. CMA-ES "
            "searches the constant action in [-1,1]^k that maximizes the return of episodes, "
            "within a budget of objective evaluations (the start is scored besides); the best "
            "one is then evaluated like 'snake evaluate'. Joint space and the static forms "
            "(shape_kwargs travelling: false) have no scripted gait (exit code 2)."
        ),
    )
    baseline.add_argument(
        "config",
        nargs="?",
        type=Path,
        help="YAML config (default: the embedded configs/forward_ppo.yaml)",
    )
    baseline.add_argument("--json", type=Path, metavar="OUT", help="write the results as JSON")
    baseline.add_argument(
        "--budget",
        type=_positive_int,
        metavar="N",
        help="CMA-ES objective evaluations (overrides baseline.budget; the start is scored "
        "once besides)",
    )
    baseline.add_argument(
        "--episodes",
        type=_positive_int,
        metavar="K",
        help="evaluation episodes of the tuned gait (overrides baseline.eval_episodes)",
    )
    baseline.add_argument(
        "--workers",
        type=_positive_int,
        metavar="W",
        help="parallel search processes (overrides baseline.n_workers)",
    )
    baseline.add_argument("--seed", type=_nonnegative_int, help="random seed (overrides seed)")
    baseline.add_argument(
        "--from",
        dest="tuned",
        type=Path,
        metavar="JSON",
        help="skip the search: re-evaluate the gait tuned in this 'snake baseline --json' file",
    )
    baseline.add_argument(
        "--set",
        action="append",
        default=[],
        dest="settings",
        metavar="KEY=VALUE",
        help="set a config key (dotted, e.g. env_kwargs.shape=modes or baseline.sigma0=0.3; "
        "the value is YAML); repeatable, applied after CONFIG",
    )
    baseline.add_argument("-q", "--quiet", action="store_true", help="no per-generation lines")

    report = sub.add_parser(
        "report",
        help="(re)write RUN_DIR/report.md and learning_curve.png",
        description=(
            "Write RUN_DIR/report.md: final metrics of RUN_DIR/eval.json against the scripted "
            "baseline in RUN_DIR/baseline.json (when present), the learning curve and the "
            "config."
        ),
    )
    report.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="run folder")

    sweep = sub.add_parser(
        "sweep",
        help="run a grid of training runs (a sweep file) as Ray Tune trials",
        description=(
            "Run every grid point of SWEEP.yaml as one Ray Tune trial (1 CPU each): the same "
            "training as 'snake train' into STORAGE/NAME/trials/TRIAL/, then a final "
            "evaluation. Results: STORAGE/NAME/results.csv and results.json. Running the sweep "
            "again skips finished trials and resumes interrupted ones. Needs the 'sweep' extra "
            "(ray[tune])."
        ),
    )
    sweep.add_argument("sweep_file", type=Path, metavar="SWEEP.yaml", help="the sweep file")
    sweep.add_argument(
        "--address",
        metavar="ADDR",
        help="Ray cluster to run on ('auto', 'ray://host:10001'); default: Ray inside this "
        "process on this machine",
    )
    sweep.add_argument(
        "--storage",
        type=Path,
        default=Path("runs/sweeps"),
        metavar="DIR",
        help="folder of the sweep's folder (default: runs/sweeps; on a cluster, one every node "
        "sees)",
    )
    sweep.add_argument(
        "--max-concurrent",
        type=_positive_int,
        metavar="K",
        help="at most K trials at once (default: one per CPU)",
    )
    sweep.add_argument(
        "--resume",
        action="store_true",
        help="continue a sweep started before in STORAGE (an error if there is none)",
    )
    sweep.add_argument(
        "--check", action="store_true", help="validate the sweep file and list its trials; run none"
    )

    tune = sub.add_parser(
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
    tune.add_argument(
        "config", nargs="?", type=Path, help="YAML config (default: the embedded forward_ppo)"
    )
    tune.add_argument(
        "--trials", type=_positive_int, required=True, metavar="N", help="trials this process runs"
    )
    tune.add_argument(
        "--storage",
        metavar="URL",
        help="Optuna storage: sqlite:///FILE, postgresql://..., mysql://... "
        "(default: sqlite:///RUN_DIR/study.db)",
    )
    tune.add_argument(
        "--set",
        action="append",
        default=[],
        dest="settings",
        metavar="KEY=VALUE",
        help="set a key of the base config (dotted, the value is YAML; e.g. "
        "env_kwargs.shape=bezier init_action=GAIT.json); repeatable",
    )
    tune.add_argument("--study-name", metavar="S", help="study name (default: RUN_DIR's name)")
    tune.add_argument("--timesteps", type=_positive_int, metavar="T", help="timesteps per trial")
    tune.add_argument("--run-dir", type=Path, help="default: runs/tune/<config file stem>")
    tune.add_argument(
        "--seed", type=_nonnegative_int, help="sampler seed (default: config seed + process id)"
    )
    return parser


def _load_cfg(path: Path | None, settings: Sequence[str] = ()) -> tuple[dict, str]:
    from agents.config import DEFAULT_CONFIG_NAME, apply_settings, default_config, load_config

    if path is None:
        cfg, name = default_config(), DEFAULT_CONFIG_NAME
    else:
        cfg, name = load_config(path), path.stem
    return (apply_settings(cfg, list(settings)) if settings else cfg), name


def _apply_overrides(cfg: dict, **overrides: object) -> dict:
    from agents.config import validate_config

    changed = {k: v for k, v in overrides.items() if v is not None}
    if not changed:
        return cfg
    return validate_config({**cfg, **changed}, source="command line")


def _cmd_train(args: argparse.Namespace, command: Sequence[str]) -> int:
    from agents import train

    progress = not args.no_progress and sys.stdout.isatty()
    if progress and not train.progress_bar_available():
        progress = False
    verbose = 1 if args.verbose else 0
    if args.resume is not None:
        for flag, value in (
            ("CONFIG", args.config),
            ("--run-dir", args.run_dir),
            ("--seed", args.seed),
            ("--n-envs", args.n_envs),
            ("--init-action", args.init_action),
            ("--set", args.settings or None),
            ("--overwrite", args.overwrite or None),
        ):
            if value is not None:
                raise SnakeCLIError(
                    f"--resume continues a run with its saved config; {flag} cannot be given"
                )
        return train.resume(
            args.resume, command, timesteps=args.timesteps, progress=progress, verbose=verbose
        )
    cfg, name = _load_cfg(args.config, args.settings)
    cfg = _apply_overrides(cfg, total_timesteps=args.timesteps, seed=args.seed, n_envs=args.n_envs)
    if args.init_action is not None:
        from agents.config import validate_config

        start = None if args.init_action.strip().lower() == "none" else args.init_action
        cfg = validate_config({**cfg, "init_action": start}, source="command line")
    run_dir = args.run_dir if args.run_dir is not None else Path("runs") / name
    return train.train(
        cfg, run_dir, command, overwrite=args.overwrite, progress=progress, verbose=verbose
    )


def _cmd_evaluate(args: argparse.Namespace) -> int:
    from agents.evaluate import evaluate_run
    from agents.formatting import format_table, write_json

    result = evaluate_run(
        args.run_dir,
        episodes=args.episodes,
        seed=args.seed,
        n_segments=args.n_segments,
        shape=args.shape,
        video=args.video,
        camera=args.camera,
        fps=args.fps,
        size=args.size,
        stride=args.stride,
    )
    title = (
        f"{result['algo']} policy of {args.run_dir} on {result['env_id']} "
        f"{result['env_kwargs']}, {result['episodes']} deterministic episodes"
    )
    print(format_table(result, title))
    if args.json is not None:
        write_json(result, args.json)
        print(f"snake evaluate: wrote {args.json}")
    if args.video is not None:
        print(f"snake evaluate: wrote {args.video} ({result['video']['frames']} frames)")
    return 0


def _cmd_compare(args: argparse.Namespace) -> int:
    from agents.compare import compare
    from agents.formatting import write_json

    result = compare(
        args.items,
        args.video,
        seed=args.seed,
        camera=args.camera,
        fps=args.fps,
        width=args.size[0],
        height=args.size[1],
        still=args.still,
        stride=args.stride,
    )
    for panel in result["panels"]:
        m = panel["metrics"]
        print(
            f"{panel['title']}: {panel['length']} steps, "
            f"{m.get('body_lengths_per_s', float('nan')):.3f} BL/s, "
            f"{m.get('power', float('nan')):.2f} W"
        )
    if args.json is not None:
        write_json(result, args.json)
    print(f"snake compare: wrote {args.video} ({result['frames']} frames, seed {args.seed})")
    return 0


def _cmd_baseline(args: argparse.Namespace) -> int:
    from agents.baseline import run_baseline
    from agents.formatting import format_physical, format_table, write_json

    cfg, _ = _load_cfg(args.config, args.settings)
    cfg = _apply_overrides(cfg, seed=args.seed)
    if args.tuned is not None:
        import json

        from agents.baseline import evaluate_tuned

        if not args.tuned.is_file():
            raise SnakeCLIError(f"--from: file not found: {args.tuned}")
        try:
            tuned = json.loads(args.tuned.read_text(encoding="utf-8"))
        except json.JSONDecodeError as exc:
            raise SnakeCLIError(f"--from: {args.tuned} is not JSON ({exc.msg})") from None
        result = evaluate_tuned(cfg, tuned, episodes=args.episodes)
        result["tuned_from"] = str(args.tuned)
    else:
        result = run_baseline(
            cfg,
            budget=args.budget,
            episodes=args.episodes,
            n_workers=args.workers,
            verbose=not args.quiet,
        )
    budget = result.get("budget") or {}
    how = "search" if args.tuned is None else f"re-evaluated from {args.tuned}, tuned with"
    title = (
        f"scripted baseline on {result['env_id']} {result['env_kwargs']}: CMA-ES {how} "
        f"{budget.get('evaluations_used')}/{budget.get('max_evaluations')} evaluations; "
        f"{result['episodes']} deterministic episodes"
    )
    print(format_table(result, title))
    params = ", ".join(f"{p:.3f}" for p in result["tuned_parameters"])
    print(f"tuned parameters (normalized): [{params}]")
    physical = result.get("tuned_physical_parameters")
    if physical:
        print(f"tuned parameters (physical): {format_physical(physical)}")
    if args.json is not None:
        write_json(result, args.json)
        print(f"snake baseline: wrote {args.json}")
    return 0


def _cmd_report(args: argparse.Namespace) -> int:
    from agents.report import write_report

    path = write_report(args.run_dir)
    print(f"snake report: wrote {path}")
    return 0


def _cmd_sweep(args: argparse.Namespace) -> int:
    from agents.sweep import load_sweep

    sweep = load_sweep(args.sweep_file)
    folder = sweep.folder(args.storage)
    print(f"snake sweep: {sweep.name}: {len(sweep.trials)} trial(s) in {folder}")
    if args.check:
        for t in sweep.trials:
            print(f"  {t.name}")
        return 0
    try:
        import ray  # noqa: F401
    except ImportError:
        raise SnakeCLIError(
            "Ray Tune is not installed; install the 'sweep' extra: pip install 'snake_env[sweep]'"
        ) from None
    from agents.sweep import run_sweep

    rows = run_sweep(
        sweep, args.storage, address=args.address, max_concurrent=args.max_concurrent,
        resume=args.resume,
    )  # fmt: skip
    for r in rows:
        ret = r.get("mean_return")
        shown = "n/a" if ret is None else f"{ret:.4g}"
        print(f"  {r['trial']}: {r['status']}, mean return {shown}")
    print(f"snake sweep: results in {folder / 'results.csv'}")
    failed = [r for r in rows if r["status"] not in ("completed",)]
    return 1 if failed else 0


def _cmd_tune(args: argparse.Namespace) -> int:
    from agents.tune import format_summary, tune

    cfg, name = _load_cfg(args.config, args.settings)
    cfg = _apply_overrides(cfg, total_timesteps=args.timesteps)
    run_dir = args.run_dir if args.run_dir is not None else Path("runs") / "tune" / name
    summary = tune(
        cfg, run_dir, trials=args.trials, storage=args.storage, study_name=args.study_name,
        seed=args.seed,
    )  # fmt: skip
    print(format_summary(summary))
    if summary["best"] is not None:
        print(f"snake tune: best config in {run_dir / 'best.yaml'}")
    return 0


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
        if args.command == "train":
            return _cmd_train(args, command)
        if args.command == "evaluate":
            return _cmd_evaluate(args)
        if args.command == "baseline":
            return _cmd_baseline(args)
        if args.command == "compare":
            return _cmd_compare(args)
        if args.command == "sweep":
            return _cmd_sweep(args)
        if args.command == "tune":
            return _cmd_tune(args)
        return _cmd_report(args)
    except SnakeCLIError as exc:
        print(f"snake {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"snake {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
