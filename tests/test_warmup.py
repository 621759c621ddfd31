"""The numba warm-up that ``make install`` runs (snake_env.warmup)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import snake_env
from snake_env import warmup

# modules that call kernels from Python (the rest are called from other kernels)
CALLERS = ("control", "curves", "discretization", "robot", "shapes")


def test_kernels_lists_every_numba_dispatcher():
    names = warmup.kernels()
    assert {"chain_kinematics", "coulomb_friction", "speed_limited_hermite"} <= set(names)
    assert all(hasattr(k, "py_func") for k in names.values())


def test_warm_up_runs_each_id_and_each_shape_on_forward():
    runs = warmup.warm_up(env_ids=["SnakeForward-v7", "SnakeGoal-v7"], shapes=["rolling"], steps=1)
    assert runs == [
        ("SnakeForward-v7", None),
        ("SnakeGoal-v7", None),
        ("SnakeForward-v7", "rolling"),
    ]
    assert warmup.warm_up(env_ids=["SnakeGoal-v7"], shapes=["rolling"], steps=1) == [
        ("SnakeGoal-v7", None)
    ]  # no forward id: no shape runs


def test_default_warm_up_covers_every_id_and_shape(monkeypatch):
    seen = []

    import gymnasium as gym

    class Dummy:
        action_space = gym.spaces.Box(-1.0, 1.0, (2,))

        def __init__(self, env_id, **kwargs):
            seen.append((env_id, kwargs.get("shape"), kwargs.get("setpoints")))

        def reset(self, seed=None):
            return None, {}

        def close(self):
            pass

    monkeypatch.setattr(gym, "make", Dummy)
    runs = warmup.warm_up(steps=0)
    assert {i for i, s in runs if s is None} == set(snake_env.ENV_IDS)
    assert {s for _, s in runs if s is not None} == set(snake_env.SHAPES)
    assert len(seen) == len(runs)
    assert [s for i, shape, s in seen if s] == ["smoothstep"]  # once, on the forward id


@pytest.mark.slow
def test_warm_up_fills_a_fresh_cache_for_every_kernel_called_from_python(tmp_path):
    src = Path(snake_env.__file__).parent
    text = "\n".join((src / f"{m}.py").read_text(encoding="utf-8") for m in CALLERS)
    called = {n for n in warmup.kernels() if re.search(rf"\b{n}\(", text)}
    assert len(called) >= 10
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    out = subprocess.run(
        [sys.executable, "-m", "snake_env.warmup"],
        env=env,
        capture_output=True,
        text=True,
        check=True,
        timeout=600,
    ).stdout
    assert "numba kernels compiled" in out, out
    cached = {p.name.split(".")[1].split("-")[0] for p in tmp_path.rglob("_kernels.*.nbi")}
    assert called <= cached, f"not compiled by the warm-up: {sorted(called - cached)}"
