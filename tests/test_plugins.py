"""Plugins: a shape family and a task defined outside snake_env, in a package of the test's own.

The package (``PLUGIN_FILES``) is written to a temporary folder, the way a user's package sits
outside this project: its ``shapes`` module defines a family without registering it (used as
``shape="snakeplug.shapes:Wave"``), its ``__init__`` defines and registers a task with a
Gymnasium id. The same files are the README's example.
"""

import importlib
import subprocess
import sys
import textwrap

import gymnasium as gym
import numpy as np
import pytest
import yaml
from checkers import assert_both_checkers_pass
from tiny import TINY

import snake_env
from snake_env import shapes, tasks
from snake_env.shapes import FAMILIES, Param, ShapeFamily, register_shape
from snake_env.tasks import TASKS, ForwardTask, Task, register_task

PLUGIN_FILES = {
    "snakeplug/shapes.py": '''
        """A travelling sine of curvature with one wave per body and two parameters."""
        import numpy as np

        from snake_env.shapes import Param, ShapeFamily


        class Wave(ShapeFamily):
            name = "wave"
            has_phase = True  # the env advances the phase at 2 pi frequency

            def make_params(self):
                return (
                    Param("amplitude", 0.1, 0.8, "rad", "winding angle"),
                    Param("frequency", -1.0, 1.0, "Hz", "> 0 travels head to tail"),
                )

            def build_curve(self, p, phase):
                amp, b = p[:, 0:1], 2 * np.pi / self.length

                def omega(s):  # bending rates (B, len(s), 3): yaw about z
                    out = np.zeros((p.shape[0], s.size, 3))
                    out[..., 2] = -amp * b * np.sin(b * s - phase[:, None])
                    return out

                return self.integrated_curve(omega, p.shape[0])
    ''',
    "snakeplug/__init__.py": '''
        """Go sideways: reward the velocity across the initial body axis."""
        import numpy as np

        import snake_env
        from snake_env.tasks import Task


        class Sideways(Task):
            name = "sideways"
            obs_dim = 1  # the sideways velocity, clipped to [-1, 1] m/s

            def _sideways(self, state):
                left = np.array([-self.heading[1], self.heading[0], 0.0])
                return float(state.com_velocity @ left)

            def observation(self, state):
                return np.clip([self._sideways(state)], -1.0, 1.0)

            def reward(self, state):
                terms = {
                    "reward_sideways": self._sideways(state),
                    "reward_energy": -self.energy_weight * state.power,
                }
                return float(sum(terms.values())), terms

            def info(self, state):
                return {"sideways_velocity": self._sideways(state)}


        snake_env.register_task(Sideways, id="SnakeSideways-v0", max_episode_steps=50)
    ''',
}
PLUGIN_ID = "SnakeSideways-v0"


def write_plugin(root) -> None:
    for rel, text in PLUGIN_FILES.items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text).lstrip(), encoding="utf-8")


def _forget(name: str, family: bool) -> None:
    (FAMILIES if family else TASKS).pop(name, None)


@pytest.fixture
def plugin(tmp_path, monkeypatch):
    """The plugin package importable in this process; its registrations undone afterwards."""
    write_plugin(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    before = (dict(FAMILIES), dict(TASKS), list(tasks.REGISTERED_IDS))
    module = importlib.import_module("snakeplug")
    yield tmp_path, module
    FAMILIES.clear()
    FAMILIES.update(before[0])
    TASKS.clear()
    TASKS.update(before[1])
    tasks.REGISTERED_IDS[:] = before[2]
    gym.envs.registration.registry.pop(PLUGIN_ID, None)
    for name in [m for m in sys.modules if m == "snakeplug" or m.startswith("snakeplug.")]:
        del sys.modules[name]


def test_a_registered_task_gets_its_id_and_the_env_names_no_task(plugin):
    assert PLUGIN_ID in snake_env.ENV_IDS and "sideways" in TASKS
    env = gym.make(PLUGIN_ID, shape="serpenoid", n_segments=4)
    try:
        obs, info = env.reset(seed=0)
        assert info == {}  # the task adds nothing at reset (the goal task adds is_success)
        assert obs.shape == env.observation_space.shape
        _, reward, terminated, _, info = env.step(np.zeros(env.action_space.shape))
        assert set(info) >= {"reward_sideways", "reward_energy", "sideways_velocity"}
        assert reward == pytest.approx(info["reward_sideways"] + info["reward_energy"])
        assert terminated is False
        assert env.spec.max_episode_steps == 50
    finally:
        env.close()


def test_a_family_by_import_path_and_by_registered_name(plugin):
    assert "wave" not in snake_env.SHAPES  # the module does not register itself
    by_path = gym.make("snake_env:SnakeForward-v7", shape="snakeplug.shapes:Wave", n_segments=4)
    from snakeplug.shapes import Wave

    register_shape(Wave)
    assert "wave" in snake_env.SHAPES and snake_env.SHAPES[-1] == "joint"
    by_name = gym.make("snake_env:SnakeForward-v7", shape="wave", n_segments=4)
    try:
        for env in (by_path, by_name):
            assert env.action_space.shape == (2,)
        rolls = []
        for env in (by_path, by_name):
            env.reset(seed=1)
            rolls.append([env.step(np.array([0.5, 0.8]))[0] for _ in range(5)])
        np.testing.assert_array_equal(rolls[0], rolls[1])
        # a constant action is a gait: the family has a phase, so the snake moves
        env = by_name
        env.reset(seed=2)
        v = [env.step(np.array([0.5, 0.8]))[4]["forward_velocity"] for _ in range(30)]
        assert np.mean(v[10:]) > 0.02  # 4 segments, one wave per body: slow but moving
    finally:
        by_path.close()
        by_name.close()


@pytest.mark.parametrize("shape", ["snakeplug.shapes:Wave", "serpenoid"])
def test_both_checkers_pass_on_the_plugin_task_and_family(plugin, shape):
    assert_both_checkers_pass(PLUGIN_ID, shape=shape, n_segments=4)


def test_snake_train_and_evaluate_run_a_plugin_in_subprocess_workers(tmp_path):
    # a fresh interpreter that has never imported the plugin; SubprocVecEnv workers import it
    # through the "module:Id" env id and the "module:Class" shape
    write_plugin(tmp_path)
    cfg = {
        **TINY,
        "env_id": f"snakeplug:{PLUGIN_ID}",
        "env_kwargs": {"shape": "snakeplug.shapes:Wave", "n_segments": 4},
        "n_envs": 2,
        "vec_env": "subproc",
        "eval_freq": 0,
    }
    path = tmp_path / "plugin.yaml"
    path.write_text(yaml.safe_dump(cfg), encoding="utf-8")
    env = {"PYTHONPATH": str(tmp_path), "PATH": "/usr/bin:/bin"}
    run = tmp_path / "run"
    py = [sys.executable, "-m", "agents"]
    train = subprocess.run(
        [*py, "train", str(path), "--run-dir", str(run), "--no-progress"],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )
    assert train.returncode == 0, train.stderr[-2000:]
    assert (run / "model.zip").is_file()
    ev = subprocess.run(
        [*py, "evaluate", str(run), "--episodes", "1", "--json", str(tmp_path / "ev.json")],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )
    assert ev.returncode == 0, ev.stderr[-2000:]
    assert yaml.safe_load((tmp_path / "ev.json").read_text())["env_id"] == cfg["env_id"]


class _Half(ShapeFamily):
    name = "half"

    def make_params(self):
        return (Param("bend", 0.0, 1.0, "rad", ""),)


def test_registration_errors_are_one_line_and_change_nothing():
    before_f, before_t = dict(FAMILIES), dict(TASKS)
    with pytest.raises(TypeError, match="ShapeFamily subclass"):
        register_shape(int)
    with pytest.raises(TypeError, match="Task subclass"):
        register_task(_Half)
    with pytest.raises(ValueError, match="reserved"):
        register_shape(type("J", (_Half,), {"name": "joint"}))
    with pytest.raises(ValueError, match="non-empty string"):
        register_shape(type("Nameless", (_Half,), {"name": ""}))
    with pytest.raises(ValueError, match="already registered"):
        register_shape(type("Clash", (_Half,), {"name": "serpenoid"}))
    with pytest.raises(ValueError, match="already registered"):
        register_task(type("Clash", (Task,), {"name": "forward"}))
    with pytest.raises(ValueError, match="already registered for something else"):
        register_task(type("Other", (Task,), {"name": "other_task"}), id="SnakeForward-v7")
    assert "other_task" not in TASKS  # the id clash registered nothing
    register_task(ForwardTask, id="SnakeForward-v7", max_episode_steps=200)  # same: a no-op
    assert FAMILIES == before_f and TASKS == before_t
    assert tuple(snake_env.ENV_IDS) == (
        "SnakeForward-v7", "SnakeGoal-v7", "SnakePath-v7", "SnakePole-v7", "SnakeSlope-v7"
    )  # fmt: skip


@pytest.mark.parametrize(
    ("kwargs", "fragment"),
    [
        ({"shape": "no_such"}, "unknown shape 'no_such'"),
        ({"shape": "no_such_module:Wave"}, "cannot import 'no_such_module'"),
        ({"shape": "snake_env.shapes:Param"}, "is not a ShapeFamily subclass"),
        ({"task": "no_such"}, "unknown task 'no_such'"),
        ({"task": "snake_env.tasks:SnakeState"}, "is not a Task subclass"),
    ],
)
def test_bad_plugin_names_are_one_line_errors(kwargs, fragment):
    with pytest.raises(ValueError, match=fragment) as err:
        gym.make("snake_env:SnakeForward-v7", **kwargs)
    assert "\n" not in str(err.value)


def test_a_task_by_import_path_needs_no_registration():
    env = gym.make("snake_env:SnakeForward-v7", task="snake_env.tasks:GoalTask", n_segments=4)
    try:
        _, info = env.reset(seed=0)
        assert info == {"is_success": False}
        assert "distance_to_goal" in env.step(np.zeros(env.action_space.shape))[4]
    finally:
        env.close()


def test_builtin_families_and_tasks_come_from_the_registries():
    assert tuple(snake_env.SHAPES) == (*FAMILIES, "joint")
    assert set(FAMILIES) == {"serpenoid", "sidewinding", "rolling", "bezier", "modes", "helix"}
    assert {"forward", "goal", "path", "climb"} <= set(TASKS)
    assert shapes.resolve_family("serpenoid") is FAMILIES["serpenoid"]
