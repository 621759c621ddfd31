"""Renders a person can read: grid ground, coloured head, goal marker, COM trail, cameras."""

import gymnasium as gym
import numpy as np
import pytest

import snake_env
from snake_env import render as look
from snake_env.terrain import TERRAINS

SERPENOID = np.array([0.0, -0.3, 0.0, 0.6], np.float32)


def _env(env_id="SnakeForward-v7", **kwargs):
    return gym.make(f"snake_env:{env_id}", **kwargs)


def _view(env):
    """The view and projection matrices ``render`` uses, for projecting known points."""
    return env.unwrapped.camera_matrices()


def _pixel(env, point):
    u = env.unwrapped
    view, proj = _view(env)
    col, row, _ = look.project(np.asarray([point]), view, proj, u.render_width, u.render_height)[0]
    return int(row), int(col)


def _close(frame, rgb, tol=40):
    return np.abs(frame.astype(int) - np.array(rgb)).max(axis=-1) <= tol


def test_ground_texture_is_a_checker_at_the_stated_spacing():
    tex = look.ground_texture()
    n = round(look.MAJOR / look.CHECKER)
    assert tex.shape == (n * look.TEXTURE_PX, n * look.TEXTURE_PX, 3)
    row = tex[look.TEXTURE_PX // 2, 2:]  # one row through the first squares, past the line
    changes = np.flatnonzero(np.any(np.diff(row.astype(int), axis=0) != 0, axis=1))
    np.testing.assert_array_equal(np.diff(changes), look.TEXTURE_PX)  # one square per 0.1 m


def test_frame_shows_the_grid_the_head_and_the_trail():
    env = _env(render_mode="rgb_array", camera="top", render_width=320, render_height=240)
    env.reset(seed=0)
    for _ in range(30):
        env.step(SERPENOID)
    frame = env.render()
    assert frame.shape == (240, 320, 3) and frame.dtype == np.uint8
    # the grid: both checker colours cover a good part of the frame (shaded within 40 levels)
    light, dark = _close(frame, look.GROUND_LIGHT).mean(), _close(frame, look.GROUND_DARK).mean()
    assert light > 0.2 and dark > 0.2, (light, dark)
    # the head's own colour where the head segment's centre projects
    u = env.unwrapped
    pos, _ = u.robot.base_pose()
    r, c = _pixel(env, pos)
    patch = frame[r - 2 : r + 3, c - 2 : c + 3].reshape(-1, 3).astype(int)
    red, green, blue = patch.mean(axis=0)
    assert red > green + 40 and green > blue, patch.mean(axis=0)  # orange, not the green body
    # and the trail of the last seconds
    assert _close(frame, look.TRAIL_RGB, tol=30).sum() > 50


def test_goal_marker_is_drawn_where_the_goal_is():
    env = _env("SnakeGoal-v7", render_mode="rgb_array", camera="top")
    env.reset(seed=0)
    goal = env.unwrapped.task.goal
    view, proj = _view(env)
    col, row, _ = look.project(goal[None], view, proj, 640, 480)[0]
    assert 0 <= col < 640 and 0 <= row < 480, "pick a seed whose goal is in view"
    frame = env.render()
    patch = frame[int(row) - 2 : int(row) + 3, int(col) - 2 : int(col) + 3].reshape(-1, 3)
    red, green, blue = patch.astype(int).mean(axis=0)
    assert red > green + 60 and red > blue + 60, patch.mean(axis=0)


#: Every task on every terrain it runs on: SnakePole (helix family) has its pole, SnakeSlope
#: the grounds that rise, the others every other terrain. Rendering adds visual bodies
#: (terrain, markers, the head's colour).
TASK_TERRAINS = [
    *(
        (env_id, terrain)
        for env_id in snake_env.ENV_IDS
        if env_id not in ("SnakePole-v7", "SnakeSlope-v7")
        for terrain in TERRAINS
        if terrain != "pole"
    ),
    ("SnakePole-v7", "pole"),
    ("SnakeSlope-v7", "slope"),
    ("SnakeSlope-v7", "stairs"),
]


@pytest.mark.parametrize(("env_id", "terrain"), TASK_TERRAINS)
def test_rendering_does_not_change_the_rollout(env_id, terrain):
    kwargs = {} if terrain == "pole" else {"terrain": terrain}
    if env_id == "SnakeSlope-v7" and terrain != "slope":
        kwargs["terrain_kwargs"] = {}  # the id's are the slope's (its angle)
    runs = []
    for mode in (None, "rgb_array"):
        env = _env(env_id, render_mode=mode, render_width=32, render_height=24, **kwargs)
        try:
            run = [env.reset(seed=4)]
            rng = np.random.default_rng(0)
            for _ in range(8):
                run.append(env.step(rng.uniform(-1, 1, env.action_space.shape).astype(np.float32)))
                if mode:
                    env.render()
        finally:
            env.close()
        runs.append(run)
    np.testing.assert_equal(runs[0], runs[1])  # observations, rewards, flags and infos


#: Gymnasium's plain env checker, render check included: it makes the env with
#: render_mode="human", which without a display ended the process (exit 1, no message).
HEADLESS_CHECK = """
import gymnasium as gym
from gymnasium.utils.env_checker import check_env

import snake_env  # noqa: F401

try:
    check_env(gym.make("snake_env:SnakeForward-v7", n_segments=4))
except RuntimeError as err:
    print("error:", err)
"""


@pytest.mark.parametrize("display", [None, ":987"])
def test_human_render_without_a_display_is_a_python_error(display):
    import ctypes.util
    import os
    import subprocess
    import sys

    if display is not None and ctypes.util.find_library("X11") is None:
        pytest.skip("libX11 is not installed: a display that refuses is left to PyBullet")
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    if display is not None:
        env["DISPLAY"] = display  # set, but no X server there
    done = subprocess.run(
        [sys.executable, "-W", "ignore", "-c", HEADLESS_CHECK],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr[-2000:]  # the process survived
    (line,) = [x for x in done.stdout.splitlines() if x.startswith("error:")]
    assert "$DISPLAY" in line and "xvfb-run" in line and 'render_mode="rgb_array"' in line
    assert ("is unset" if display is None else repr(display)) in line


@pytest.mark.parametrize("camera", look.CAMERAS)
def test_every_camera_sees_the_snake(camera):
    env = _env(render_mode="rgb_array", camera=camera, render_width=160, render_height=120)
    env.reset(seed=1)
    frame = env.render()
    body = _close(frame, [round(255 * x) for x in look.BODY_RGBA[:3]], tol=60).mean()
    assert frame.shape == (120, 160, 3) and body > 0.002, body


HUMAN_SCRIPT = """
import sys
import gymnasium as gym
import numpy as np
import snake_env  # noqa: F401

env = gym.make("snake_env:SnakeGoal-v7", render_mode="human")
obs, _ = env.reset(seed=0)
for _ in range(5):
    obs, reward, term, trunc, info = env.step(env.action_space.sample())
    env.render()
assert np.all(np.isfinite(obs))
env.close()
print("human ok")
"""


@pytest.mark.slow
def test_human_render_opens_steps_and_closes_under_xvfb(tmp_path):
    # needs Xvfb (Debian: apt-get install xvfb; scripts/check_human_render.sh does both)
    import os
    import shutil
    import subprocess
    import sys
    import time

    if shutil.which("Xvfb") is None:
        pytest.skip("Xvfb is not installed (apt-get install xvfb)")
    display = ":97"
    xvfb = subprocess.Popen(
        ["Xvfb", display, "-screen", "0", "1024x768x24", "-nolisten", "tcp"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        time.sleep(1.0)
        assert xvfb.poll() is None, "Xvfb did not start"
        done = subprocess.run(
            [sys.executable, "-c", HUMAN_SCRIPT],
            env={**os.environ, "DISPLAY": display},
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert done.returncode == 0, done.stderr[-2000:]
        assert "human ok" in done.stdout
    finally:
        xvfb.terminate()
        xvfb.wait(timeout=10)
