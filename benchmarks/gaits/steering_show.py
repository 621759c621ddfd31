"""Show the gait sequences: a learned steering policy beside its scripted yardstick (issue 30).

For one task (``path`` or ``goal``) and one learned run folder, both run the same episode
(reset seed :data:`SEED`, beyond any training reset): the policy as trained (deterministic,
normalized as in training) and the tuned yardstick of the task for the run's family
(:func:`benchmarks.gaits.path_steering.steering_policy` or
:func:`benchmarks.gaits.goal_seeking.seeking_policy` at the gain their committed JSON names
``"best"``; ``path_steering[_<family>].json``). It writes, ``<name>`` being
``steering_<task>`` for the serpenoid and ``steering_<task>_<family>`` for another family:

- ``docs/figures/<name>.png``: the top view (the path or the goal, and each one's COM track)
  and every shape parameter over time in physical units (the serpenoid: amplitude, waves,
  turn, frequency) -- the sequence of shapes each one chose;
- ``docs/figures/<name>.gif``: the two episodes side by side, top camera, real time;
- ``docs/figures/<name>.json``: what was shown (run, seed, gain, each one's metrics).

    .venv/bin/python -m benchmarks.gaits.steering_show path RUN_DIR
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

import snake_env  # noqa: F401
from agents.envs import make_env
from agents.evaluate import load_model, make_policy
from agents.formatting import write_json
from agents.run import RunDir
from agents.video import side_by_side_movie, titled, write_video
from benchmarks.common import RESULTS, run_meta
from benchmarks.gaits.goal_seeking import seeking_policy
from benchmarks.gaits.path_steering import (
    FIRST_SEED,
    family_gait,
    family_suffix,
    steering_policy,
)
from snake_env.metrics import rollout

ROOT = Path(__file__).resolve().parents[2]
FIGURES = ROOT / "docs" / "figures"
SEED = FIRST_SEED
#: task -> (the yardstick's policy factory, the stem of its committed results: ``<stem>.json``
#: for the serpenoid, ``<stem>_<family>.json`` for another family)
YARDSTICKS = {
    "path": (steering_policy, "path_steering"),
    "goal": (seeking_policy, "goal_seeking"),
}


SIZE = (320, 240)


def trace(env: Any, policy: Any, seed: int) -> dict[str, Any]:
    """One episode (:func:`snake_env.metrics.rollout`): COM track, physical shape parameters per
    step (the action the env runs: with ``residual``, the correction on the yardstick), frames,
    the final info."""
    base = env.unwrapped
    family = base.controller.family
    com, params, shots = [], [], []

    def acting(obs: np.ndarray) -> np.ndarray:
        action = np.asarray(policy(obs), dtype=np.float64)
        run = np.clip(action, -1.0, 1.0)
        if base.residual is not None:  # the shape that runs: the correction on the yardstick
            run = base._residual_action(run)
        params.append(family.from_normalized(run))
        return action.astype(np.float32)

    def seen(*_: Any) -> None:
        com.append(base._state.com[:2].copy())
        shots.append(env.render())

    record = rollout(env, acting, seed, on_reset=seen, on_step=seen)
    task = base.task
    target = (
        task.path.point_at(np.linspace(0.0, task.path.length, 200))
        if hasattr(task, "path")
        else task.goal[None, :2]
    )
    return {
        "com": np.array(com),
        "params": np.array(params),
        "names": [f"{p.name} ({p.unit})" if p.unit else p.name for p in family.params],
        "frames": shots,
        "target": target,
        "radius": getattr(task, "success_radius", None),
        "final": record["final_info"],
        "dt": 1.0 / base.control_hz,
    }


def figure(task: str, runs: dict[str, dict[str, Any]], out: Path, seed: int = SEED) -> Path:
    """The top view and the parameters over time of every run (matplotlib, PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    first = next(iter(runs.values()))
    n = len(first["names"])
    fig = plt.figure(figsize=(11, 4.6))
    grid = fig.add_gridspec(n, 2, width_ratios=(1.1, 1.4))
    top = fig.add_subplot(grid[:, 0])
    target = first["target"]
    if task == "path":
        top.plot(target[:, 0], target[:, 1], "k--", lw=1, label="path")
    else:
        top.add_patch(plt.Circle(target[0], first["radius"], color="r", alpha=0.3))
        top.plot(*target[0], "r+", ms=10, label="goal")
    axes = [fig.add_subplot(grid[i, 1]) for i in range(n)]
    for (label, run), color in zip(runs.items(), ("tab:blue", "tab:orange"), strict=False):
        top.plot(run["com"][:, 0], run["com"][:, 1], color=color, lw=1.5, label=f"{label} COM")
        t = np.arange(len(run["params"])) * run["dt"]
        for i, ax in enumerate(axes):
            ax.plot(t, run["params"][:, i], color=color, lw=1.2)
    top.set_aspect("equal")
    top.set_xlabel("x (m)")
    top.set_ylabel("y (m)")
    top.legend(fontsize=8, loc="best")
    top.set_title(f"Snake{task.capitalize()}: top view (reset seed {seed})", fontsize=10)
    for ax, name in zip(axes, first["names"], strict=True):
        ax.set_ylabel(name, fontsize=8)
        ax.tick_params(labelsize=7)
    axes[-1].set_xlabel("time (s)")
    axes[0].set_title("shape parameters chosen at each step", fontsize=10)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def show(task: str, run_dir: Path, seed: int = SEED, fig_dir: Path = FIGURES) -> dict[str, Any]:
    """Run both on ``seed``; write the figure, the GIF and their JSON; return the JSON's data.

    The yardstick is the run's family's (the serpenoid's files are ``steering_<task>.*``,
    another family's ``steering_<task>_<family>.*``)."""
    yardstick, stem = YARDSTICKS[task]
    run = RunDir(run_dir).require()
    cfg = run.load_config()
    family = str(cfg["env_kwargs"].get("shape", "serpenoid"))
    suffix = family_suffix(family)
    name = f"steering_{task}{suffix}"
    results = RESULTS / f"{stem}{suffix}.json"
    if not results.is_file():
        raise SystemExit(f"steering_show: no yardstick for {family!r}: {results} is not there")
    gain = float(json.loads(results.read_text())["best"])
    model = load_model(run, cfg)
    render = {"render_mode": "rgb_array", "camera": "top"}
    render.update(render_width=SIZE[0], render_height=SIZE[1])
    env = make_env(cfg["env_id"], {**cfg["env_kwargs"], **render})
    learned = trace(env, make_policy(run, model, env), seed)
    env.close()
    # the yardstick on the task's own observations and reward: only the body (the family and
    # its parameters) and the episode
    keep = ("shape", "shape_kwargs", "n_segments", "max_episode_steps")
    plain = {k: v for k, v in cfg["env_kwargs"].items() if k in keep}
    env = make_env(cfg["env_id"], {**plain, **render})
    gait, _, index = family_gait(env, family)
    scripted = trace(env, yardstick(env, gait, gain, index), seed)
    env.close()
    np.testing.assert_allclose(learned["target"], scripted["target"])  # the same path or goal
    runs = {"learned": learned, f"yardstick (gain {gain:g})": scripted}
    png = figure(task, runs, fig_dir / f"{name}.png", seed)
    titles = [f"PPO ({run_dir.name})", f"yardstick, gain {gain:g}"]
    panels = [
        [titled(f, title) for f in r["frames"]]
        for r, title in zip(runs.values(), titles, strict=True)
    ]
    frames = side_by_side_movie(panels, stride=2)
    gif = fig_dir / f"{name}.gif"
    write_video(frames, gif, 10.0 / 2)
    # the episode's last info: success, and the errors where it ended (the path's largest)
    keys = ("is_success", "lateral_error", "max_lateral_error", "distance_to_goal")
    data = {
        "meta": run_meta(env_id=cfg["env_id"], seeds=[seed]),
        "task": task,
        "family": family,
        "run": str(run_dir.resolve().relative_to(ROOT))
        if run_dir.resolve().is_relative_to(ROOT)
        else str(run_dir),
        "yardstick_gain": gain,
        "figure": png.name,
        "gif": gif.name,
        "episodes": {
            label: {
                "steps": len(r["params"]),
                **{f"{k}_at_end": r["final"][k] for k in keys if k in r["final"]},
            }
            for label, r in runs.items()
        },
    }
    write_json(data, fig_dir / f"{name}.json")
    return data


def main() -> None:
    """Parse the task and the run folder, show them, print the JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("task", choices=sorted(YARDSTICKS))
    ap.add_argument("run", type=Path, help="a snake train run folder of that task")
    ap.add_argument("--seed", type=int, default=SEED)
    ap.add_argument("--fig-dir", type=Path, default=FIGURES)
    args = ap.parse_args()
    print(json.dumps(show(args.task, args.run, args.seed, args.fig_dir), indent=1, default=str))


if __name__ == "__main__":
    main()
