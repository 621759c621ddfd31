"""``snake baseline``: a scripted gait tuned by CMA-ES, evaluated like a trained policy.

For every shape family with a gait phase (``serpenoid``, ``sidewinding``, ``rolling`` and the
travelling forms of ``bezier`` and ``modes``, their default) the action is the normalized
shape-parameter vector and the env advances the gait phase itself, so a constant action is a
scripted gait. The baseline searches the constant action in ``[-1, 1]^k`` that
maximizes the mean return of short episodes with CMA-ES (package ``cma``) under a fixed budget
of objective evaluations, started at ``baseline.x0`` (default ``family``: the family's
``starting_gait``, the centre of the box except for Bezier and modes, whose centre is a straight
body that no small change sets moving; ``centre``; or a list), then evaluates the best one on
full-length deterministic episodes with the same metrics and JSON schema as ``snake evaluate``.

For ``joint`` and the static forms (``shape_kwargs: {travelling: false}``) a constant action is
one frozen body shape, which cannot move the snake, so there is no scripted baseline for them.
"""

from __future__ import annotations

import argparse
import json
import math
import multiprocessing
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from agents.arguments import apply_overrides, load_cfg, nonnegative_int, positive_int
from agents.envs import _ignore_termination_signals, make_env
from agents.episodes import run_episodes, summarize
from agents.errors import SnakeCLIError
from agents.formatting import format_physical, format_table, write_json
from agents.seeds import first_eval_seed

#: Seed offset of the search episodes (distinct from the evaluation episodes).
SEARCH_SEED_OFFSET = 20_000

_worker_env: gym.Env | None = None


def _episode_returns(env: gym.Env, action: np.ndarray, seeds: Sequence[int]) -> tuple[float, int]:
    """Mean return of a constant action over one episode per seed, and the env steps taken."""
    total, steps = 0.0, 0
    for seed in seeds:
        env.reset(seed=int(seed))
        while True:
            _, reward, terminated, truncated, _ = env.step(action)
            total += float(reward)
            steps += 1
            if terminated or truncated:
                break
    return total / len(seeds), steps


def _init_worker(env_id: str, env_kwargs: dict[str, Any], max_steps: int | None) -> None:
    global _worker_env
    _ignore_termination_signals()
    _worker_env = make_env(env_id, env_kwargs, max_steps)


def _worker_objective(args: tuple[np.ndarray, list[int]]) -> tuple[float, int]:
    assert _worker_env is not None
    action, seeds = args
    return _episode_returns(_worker_env, action, seeds)


def _shape_family(env: gym.Env) -> Any:
    """The env's shape family object if it exposes one (``unwrapped.controller.family``)."""
    family = getattr(getattr(env.unwrapped, "controller", None), "family", None)
    if family is None or not hasattr(family, "from_normalized") or not hasattr(family, "params"):
        return None
    return family


def physical_parameters(family: Any, unit_params: np.ndarray) -> dict[str, dict[str, Any]] | None:
    """Name, value and unit of each shape parameter for a normalized vector (if known)."""
    if family is None:
        return None
    try:
        values = np.asarray(family.from_normalized(np.asarray(unit_params, dtype=float)))
        return {
            str(p.name): {"value": float(v), "unit": str(getattr(p, "unit", ""))}
            for p, v in zip(family.params, values, strict=True)
        }
    except (TypeError, ValueError, AttributeError):
        return None


def search_start(spec: Any, family: Any, dim: int) -> tuple[np.ndarray, str]:
    """Where CMA-ES starts (config ``baseline.x0``) and a note of where that came from.

    Args:
        spec: ``"family"`` (the family's :meth:`~snake_env.shapes.ShapeFamily.starting_gait`,
            the centre for an env without one), ``"centre"`` (zeros) or a list of ``dim``
            numbers in ``[-1, 1]``.
        family: The env's shape family or ``None``.
        dim: The action dimension.

    Returns:
        The start ``(dim,)`` and ``"family starting_gait"``, ``"centre"`` or ``"config"``.
    """
    if spec == "family" and family is not None and hasattr(family, "starting_gait"):
        x0 = np.asarray(family.starting_gait(), dtype=float).ravel()
        source = f"{getattr(family, 'name', 'family')} starting_gait"
    elif spec in ("family", "centre"):
        x0, source = np.zeros(dim), "centre"
    else:
        x0, source = np.asarray(spec, dtype=float).ravel(), "config"
    if x0.shape != (dim,):
        raise SnakeCLIError(f"baseline.x0 ({source}) has {x0.size} values, the action has {dim}")
    if not np.all(np.abs(x0) <= 1.0):
        raise SnakeCLIError(f"baseline.x0 ({source}) must lie in [-1, 1]")
    return x0, source


def check_scriptable(env: gym.Env, env_kwargs: Mapping[str, Any]) -> str | None:
    """Raise if ``env``'s action has no gait phase (no scripted gait); return the family."""
    shape = getattr(env.unwrapped, "shape", None)
    controller = getattr(env.unwrapped, "controller", None)
    if controller is not None and not controller.has_phase:
        raise SnakeCLIError(
            f"no scripted baseline for shape {shape!r} with shape_kwargs "
            f"{env_kwargs.get('shape_kwargs') or {}}: a constant action holds one frozen body "
            "shape, which cannot move the snake (families with a gait phase have one)"
        )
    return shape if isinstance(shape, str) else None


def run_baseline(
    cfg: Mapping[str, Any],
    *,
    budget: int | None = None,
    episodes: int | None = None,
    n_workers: int | None = None,
    verbose: bool = True,
) -> dict[str, Any]:
    """Tune a constant action with CMA-ES and evaluate it.

    Args:
        cfg: A resolved config; its ``baseline`` section sets the search.
        budget: Override of ``baseline.budget`` (maximum objective evaluations; one evaluation
            is ``episodes_per_candidate`` short episodes of ``episode_steps`` steps).
        episodes: Override of ``baseline.eval_episodes`` for the final evaluation.
        n_workers: Override of ``baseline.n_workers`` (parallel search processes).
        verbose: Print one line per generation.

    Returns:
        The evaluation result (same schema as ``snake evaluate``) plus the tuned parameters,
        the optimizer, its budget, the search history and the time taken.
    """
    import cma

    opts = dict(cfg["baseline"])
    if budget is not None:
        opts["budget"] = budget
    if episodes is not None:
        opts["eval_episodes"] = episodes
    if n_workers is not None:
        opts["n_workers"] = n_workers
    if opts["budget"] < 2:
        raise SnakeCLIError(f"--budget must be >= 2, got {opts['budget']}")
    env_id, env_kwargs = cfg["env_id"], dict(cfg["env_kwargs"])
    probe = make_env(env_id, env_kwargs)
    try:
        shape = check_scriptable(probe, env_kwargs)
        action_space = probe.action_space
        family = _shape_family(probe)
    finally:
        probe.close()
    if not isinstance(action_space, gym.spaces.Box):
        raise SnakeCLIError(f"{env_id}: the baseline needs a Box action space, got {action_space}")
    low = np.broadcast_to(action_space.low, action_space.shape).astype(float).ravel()
    high = np.broadcast_to(action_space.high, action_space.shape).astype(float).ravel()
    dim = low.size
    if dim < 2:
        raise SnakeCLIError(
            f"{env_id}: CMA-ES (package cma) needs at least 2 parameters, the action has {dim}"
        )

    x0, x0_source = search_start(opts.get("x0", "family"), family, dim)
    seed = int(cfg["seed"] or 0)
    popsize = min(int(opts["popsize"] or 4 + int(3 * math.log(dim))), opts["budget"])
    popsize = max(popsize, 2)
    generations = max(1, opts["budget"] // popsize)
    search_seeds = [seed + SEARCH_SEED_OFFSET + i for i in range(opts["episodes_per_candidate"])]
    es = cma.CMAEvolutionStrategy(
        x0,
        float(opts["sigma0"]),
        {
            "bounds": [-1.0, 1.0],
            "popsize": popsize,
            "seed": seed + 1,
            "verbose": -9,
            "maxiter": generations,
        },
    )

    def to_action(x: np.ndarray) -> np.ndarray:
        # CMA works in [-1, 1]^k; map to the action box (the identity for the snake envs).
        unit = np.clip(np.asarray(x, dtype=float), -1.0, 1.0)
        action = low + (unit + 1.0) * 0.5 * (high - low)
        return action.reshape(action_space.shape).astype(action_space.dtype)

    t0 = time.monotonic()
    history: list[dict[str, Any]] = []
    best_x, best_f, x0_return = x0.copy(), -math.inf, math.nan
    evaluations = env_steps = 0
    steps_cap = opts["episode_steps"]
    pool = None
    search_env = None
    finished = False
    try:
        if opts["n_workers"] > 1:
            methods = multiprocessing.get_all_start_methods()
            ctx = multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")
            pool = ctx.Pool(opts["n_workers"], _init_worker, (env_id, env_kwargs, steps_cap))
        else:
            search_env = make_env(env_id, env_kwargs, steps_cap)

        def score(actions: list[np.ndarray]) -> list[tuple[float, int]]:
            if pool is not None:
                return pool.map(_worker_objective, [(a, search_seeds) for a in actions])
            assert search_env is not None
            return [_episode_returns(search_env, a, search_seeds) for a in actions]

        # the start is a candidate too: CMA-ES's first samples lie sigma0 away from it, and a
        # search whose samples all score lower keeps the start (modes' one-wave gait: 0.63
        # BL/s, against 0.12 for the best sample of 128 when the start was not scored)
        ((x0_return, n),) = score([to_action(x0)])
        env_steps, evaluations = n, 1
        best_f = float(x0_return) if math.isfinite(x0_return) else -math.inf
        for generation in range(generations):
            if es.stop():
                break
            xs = es.ask()
            scored = score([to_action(x) for x in xs])
            returns = [r for r, _ in scored]
            env_steps += sum(n for _, n in scored)
            evaluations += len(xs)
            es.tell(xs, [-r for r in returns])
            i_best = int(np.argmax(returns))
            if returns[i_best] > best_f:
                best_f, best_x = float(returns[i_best]), np.clip(np.asarray(xs[i_best]), -1, 1)
            history.append(
                {
                    "generation": generation + 1,
                    "evaluations": evaluations,
                    "best_return": best_f,
                    "generation_mean_return": float(np.mean(returns)),
                    "generation_best_return": float(returns[i_best]),
                }
            )
            if verbose:
                print(
                    f"snake baseline: generation {generation + 1}/{generations}, "
                    f"{evaluations} evaluations, best search return {best_f:.4g}",
                    flush=True,
                )
        finished = True
    finally:
        if search_env is not None:
            search_env.close()
        if pool is not None:
            if finished:
                pool.close()
            else:
                pool.terminate()  # interrupted or failed: do not wait for running episodes
            pool.join()
    search_time = time.monotonic() - t0

    best_action = to_action(best_x)
    env = make_env(env_id, env_kwargs)
    try:
        first_seed = first_eval_seed(seed)
        records, _ = run_episodes(env, lambda _obs: best_action, opts["eval_episodes"], first_seed)
    finally:
        env.close()
    result = summarize(records, env_id, env_kwargs)
    episode_steps = steps_cap if steps_cap is not None else "registered max_episode_steps"
    result.update(
        {
            "policy": "scripted gait: constant action tuned by CMA-ES",
            "shape": shape,
            "first_seed": first_seed,
            "tuned_parameters": [float(v) for v in best_x],
            "tuned_action": [float(v) for v in np.ravel(best_action)],
            "tuned_physical_parameters": physical_parameters(family, best_x),
            "optimizer": {
                "name": "CMA-ES",
                "package": f"cma {cma.__version__}",
                "x0": [float(v) for v in x0],
                "x0_source": x0_source,
                "x0_return": float(x0_return),  # its search return (the start is scored)
                "sigma0": float(opts["sigma0"]),
                "bounds": [-1.0, 1.0],
                "popsize": popsize,
                "seed": seed + 1,
                "stop": {k: str(v) for k, v in es.stop().items()},
            },
            "budget": {
                "max_evaluations": int(opts["budget"]) + 1,  # CMA-ES's, and the start
                "evaluations_used": evaluations,
                "env_steps": env_steps,  # of the search; the evaluation adds its episodes
                "generations": len(history),
                "episode_steps": episode_steps,
                "episodes_per_candidate": int(opts["episodes_per_candidate"]),
                "search_seeds": search_seeds,
                "n_workers": int(opts["n_workers"]),
            },
            "best_search_return": best_f,
            "search_history": history,
            "search_time_s": round(search_time, 3),
            "time_s": round(time.monotonic() - t0, 3),
        }
    )
    return result


def evaluate_tuned(
    cfg: Mapping[str, Any], tuned: Mapping[str, Any], *, episodes: int | None = None
) -> dict[str, Any]:
    """Evaluate a gait tuned earlier (a ``snake baseline --json`` result) without a search.

    The tuned action is re-run on this config's evaluation seeds; the file must have been made
    for the same env id and env kwargs (a gait tuned on another version or family is refused).

    Args:
        cfg: A resolved config (its ``seed`` and ``baseline.eval_episodes``).
        tuned: The earlier result (``tuned_action``, ``env_id``, ``env_kwargs``, ...).
        episodes: Override of ``baseline.eval_episodes``.

    Returns:
        The evaluation (schema of ``snake evaluate``) with the tuned parameters, optimizer and
        budget of the earlier search, and ``"tuned_from"`` naming where they came from.
    """
    env_id, env_kwargs = cfg["env_id"], dict(cfg["env_kwargs"])
    if tuned.get("env_id") != env_id or dict(tuned.get("env_kwargs") or {}) != env_kwargs:
        raise SnakeCLIError(
            f"the tuned gait was made for {tuned.get('env_id')} {tuned.get('env_kwargs')}, "
            f"not {env_id} {env_kwargs}: tune it again with 'snake baseline CONFIG --json'"
        )
    if "tuned_action" not in tuned:
        raise SnakeCLIError("not a 'snake baseline --json' result (no tuned_action)")
    env = make_env(env_id, env_kwargs)
    try:
        shape = check_scriptable(env, env_kwargs)
        action = np.asarray(tuned["tuned_action"], dtype=env.action_space.dtype)
        if action.shape != env.action_space.shape:
            raise SnakeCLIError(
                f"the tuned action has shape {action.shape}, the env's is {env.action_space.shape}"
            )
        n = int(episodes or cfg["baseline"]["eval_episodes"])
        first_seed = first_eval_seed(cfg["seed"])
        t0 = time.monotonic()
        records, _ = run_episodes(env, lambda _obs: action, n, first_seed)
    finally:
        env.close()
    result = summarize(records, env_id, env_kwargs)
    keep = ("tuned_parameters", "tuned_action", "tuned_physical_parameters", "optimizer")
    result.update({k: tuned[k] for k in keep if k in tuned})
    result.update(
        {
            "policy": "scripted gait: constant action tuned by CMA-ES (re-evaluated)",
            "shape": shape,
            "first_seed": first_seed,
            "budget": tuned.get("budget"),
            "best_search_return": tuned.get("best_search_return"),
            "search_time_s": 0.0,
            "tuned_search_time_s": tuned.get("search_time_s"),
            "tuned_provenance": tuned.get("provenance"),
            "time_s": round(time.monotonic() - t0, 3),
        }
    )
    return result


# -- the snake baseline command -------------------------------------------------------------------
def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``snake baseline`` to the ``snake`` command's subparsers ``sub``."""
    parser = sub.add_parser(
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
    parser.add_argument(
        "config",
        nargs="?",
        type=Path,
        help="YAML config (default: the embedded configs/forward_ppo.yaml)",
    )
    parser.add_argument("--json", type=Path, metavar="OUT", help="write the results as JSON")
    parser.add_argument(
        "--budget",
        type=positive_int,
        metavar="N",
        help="CMA-ES objective evaluations (overrides baseline.budget; the start is scored "
        "once besides)",
    )
    parser.add_argument(
        "--episodes",
        type=positive_int,
        metavar="K",
        help="evaluation episodes of the tuned gait (overrides baseline.eval_episodes)",
    )
    parser.add_argument(
        "--workers",
        type=positive_int,
        metavar="W",
        help="parallel search processes (overrides baseline.n_workers)",
    )
    parser.add_argument("--seed", type=nonnegative_int, help="random seed (overrides seed)")
    parser.add_argument(
        "--from",
        dest="tuned",
        type=Path,
        metavar="JSON",
        help="skip the search: re-evaluate the gait tuned in this 'snake baseline --json' file",
    )
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        dest="settings",
        metavar="KEY=VALUE",
        help="set a config key (dotted, e.g. env_kwargs.shape=modes or baseline.sigma0=0.3; "
        "the value is YAML); repeatable, applied after CONFIG",
    )
    parser.add_argument("-q", "--quiet", action="store_true", help="no per-generation lines")
    parser.set_defaults(run=run_command)
    return parser


def run_command(args: argparse.Namespace, command: Sequence[str]) -> int:
    """Run ``snake baseline`` with the parsed ``args`` (``command``: the command line)."""
    cfg, _ = load_cfg(args.config, args.settings)
    cfg = apply_overrides(cfg, seed=args.seed)
    if args.tuned is not None:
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
