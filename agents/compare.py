"""``snake compare``: several policies on the same seed, side by side in one titled video.

Each item is one of

- a **run folder** (``snake train`` output): its final model, deterministic, normalized as in
  training;
- a **baseline JSON** (``snake baseline --json``): its tuned constant action (scripted gait);
- a **config YAML**: a scripted gait tuned for it now with ``snake baseline``'s CMA-ES search
  (its ``baseline`` section sets the budget).

Every panel runs its own env on the same reset seed with the same camera, carries its numbers
(time, BL/s, power) and its title, and the comparison prints each panel's episode metrics.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from agents.arguments import frame_size, nonnegative_int, positive_int
from agents.envs import make_env
from agents.episodes import Policy, run_episodes
from agents.errors import SnakeCLIError
from agents.evaluate import load_model, make_policy
from agents.formatting import write_json
from agents.run import RunDir
from agents.video import check_video_path, side_by_side_movie, titled, write_video


@dataclass
class Item:
    """One panel: what runs, on which env."""

    title: str
    env_id: str
    env_kwargs: dict[str, Any]
    policy: Any  # (env) -> Policy


def _constant(action: Sequence[float]) -> Any:
    a = np.asarray(action, dtype=np.float32)
    return lambda _env: lambda _obs: a


def kind_of(spec: str) -> str:
    """``"run"``, ``"baseline"`` or ``"config"``; a one-line error for anything else."""
    path = Path(spec)
    if path.is_dir():
        return "run"
    if path.is_file() and path.suffix.lower() == ".json":
        return "baseline"
    if path.is_file() and path.suffix.lower() in (".yaml", ".yml"):
        return "config"
    raise SnakeCLIError(f"{spec}: not a run folder, a baseline .json or a config .yaml")


def load_item(spec: str) -> Item:
    """The panel described by ``spec`` (a run folder, a baseline JSON or a config YAML)."""
    path, kind = Path(spec), kind_of(spec)
    if kind == "run":
        run = RunDir(path).require()
        cfg = run.load_config()
        model = load_model(run, cfg)
        shape = cfg["env_kwargs"].get("shape", "serpenoid")
        title = f"{cfg['algo']} {shape} ({path.name}, {int(model.num_timesteps)} steps)"
        return Item(
            title,
            cfg["env_id"],
            dict(cfg["env_kwargs"]),
            lambda env: make_policy(run, model, env),
        )
    if kind == "baseline":
        import json

        data = json.loads(path.read_text())
        if "tuned_action" not in data:
            raise SnakeCLIError(f"{spec}: not a 'snake baseline --json' result (no tuned_action)")
        shape = data.get("shape") or data["env_kwargs"].get("shape", "serpenoid")
        return Item(
            f"scripted {shape} (CMA-ES, {path.name})",
            data["env_id"],
            dict(data["env_kwargs"]),
            _constant(data["tuned_action"]),
        )
    from agents.baseline import run_baseline
    from agents.config import load_config

    cfg = load_config(path)
    print(f"snake compare: tuning the scripted gait of {spec} (CMA-ES) ...")
    data = run_baseline(cfg, verbose=False)
    return Item(
        f"scripted {data['shape']} (CMA-ES on {path.name})",
        data["env_id"],
        dict(data["env_kwargs"]),
        _constant(data["tuned_action"]),
    )


def compare(
    specs: Sequence[str],
    video: Path,
    *,
    seed: int = 10_000,
    camera: str = "follow",
    fps: float | None = None,
    width: int = 400,
    height: int = 300,
    still: Path | None = None,
    stride: int = 1,
) -> dict[str, Any]:
    """Run every item on reset seed ``seed`` and write the side-by-side video.

    A run folder's ``model.zip`` and ``vecnormalize.pkl`` are pickles, which run code as they
    load: compare only run folders you made or trust.

    Args:
        specs: Run folders, baseline JSON files or config YAML files (at least one).
        video: Output ``.gif`` / ``.mp4``.
        seed: Reset seed of every panel's episode.
        camera: Camera of every panel.
        fps: Frames per second (default: real time, the env's control rate).
        width: Panel width in pixels.
        height: Panel height in pixels (a title strip is added above).
        still: Also write the middle frame as a PNG here.
        stride: Keep every ``stride``-th frame (the default fps stays real time).

    Returns:
        ``{"video", "frames", "panels": [{"title", "env_id", "metrics", "length"}]}``.
    """
    check_video_path(video)
    if not specs:
        raise SnakeCLIError("snake compare: give at least one run folder, baseline or config")
    if fps is not None and not (math.isfinite(fps) and fps > 0):
        raise SnakeCLIError(f"--fps must be a positive number, got {fps!r}")
    for spec in specs:  # every item is checked before anything runs
        kind_of(spec)
    items = [load_item(s) for s in specs]
    panels, summary, rate = [], [], None
    for item in items:
        kwargs = {
            **item.env_kwargs,
            "render_mode": "rgb_array",
            "camera": camera,
            "render_width": width,
            "render_height": height,
        }
        env = make_env(item.env_id, kwargs)
        try:
            policy: Policy = item.policy(env)
            records, frames = run_episodes(env, policy, 1, seed, record_first=True)
            rate = rate or float(env.unwrapped.control_hz)
        finally:
            env.close()
        panels.append([titled(f, item.title) for f in frames])
        rec = records[0]
        summary.append(
            {
                "title": item.title,
                "env_id": item.env_id,
                "length": rec["length"],
                "return": rec["return"],
                "metrics": rec["metrics"],
            }
        )
    if stride < 1:
        raise SnakeCLIError(f"--stride must be >= 1, got {stride}")
    frames = side_by_side_movie(panels, stride)
    n = len(frames)
    writer = write_video(frames, video, fps or (rate or 10.0) / stride)
    if still is not None:
        from PIL import Image

        still.parent.mkdir(parents=True, exist_ok=True)
        Image.fromarray(frames[n // 2]).save(still)
    return {"video": str(video), "writer": writer, "frames": n, "seed": seed, "panels": summary}


# -- the snake compare command --------------------------------------------------------------------
def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``snake compare`` to the ``snake`` command's subparsers ``sub``."""
    parser = sub.add_parser(
        "compare",
        help="run several policies on the same seed, side by side in one video",
        description=(
            "Run each item on the same reset seed and write one video with a titled panel "
            "per item, each carrying its time, speed (BL/s) and power. An item is a run "
            "folder (its trained model), a 'snake baseline --json' file (its scripted gait) "
            "or a config YAML (a scripted gait tuned now by CMA-ES). A run folder is code: "
            "its model.zip and vecnormalize.pkl are pickles, which run code as they load; "
            "compare only run folders you made or trust."
        ),
    )
    parser.add_argument("items", nargs="+", metavar="RUN_OR_CONFIG", help="panels, in order")
    parser.add_argument(
        "--video", type=Path, required=True, metavar="OUT", help="output .gif or .mp4"
    )
    parser.add_argument(
        "--seed", type=nonnegative_int, default=10_000, help="reset seed (default 10000)"
    )
    parser.add_argument("--camera", choices=("follow", "top", "side"), default="follow")
    parser.add_argument("--fps", type=float, help="frames per second (default: real time)")
    parser.add_argument(
        "--size",
        type=frame_size,
        default=(400, 300),
        metavar="WxH",
        help="panel size in pixels (default 400x300)",
    )
    parser.add_argument("--still", type=Path, metavar="PNG", help="also save the middle frame")
    parser.add_argument(
        "--stride",
        type=positive_int,
        default=1,
        metavar="K",
        help="keep every K-th frame (smaller files; playback stays real time)",
    )
    parser.add_argument("--json", type=Path, metavar="OUT", help="write the panels' metrics")
    parser.set_defaults(run=run_command)
    return parser


def run_command(args: argparse.Namespace, command: Sequence[str]) -> int:
    """Run ``snake compare`` with the parsed ``args`` (``command``: the command line)."""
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
