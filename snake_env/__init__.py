"""snake_env: Gymnasium snake-robot environments driven by curve-shape primitives.

``import snake_env`` registers the environments; use them as
``gym.make("snake_env:SnakeForward-v4", shape="sidewinding")`` (the ``module:`` prefix imports
the package first, which also works inside ``SubprocVecEnv`` workers).

Plugins, from your own package: a shape family is a :class:`~snake_env.shapes.ShapeFamily`
subclass registered with :func:`register_shape` (or passed as ``shape="pkg.mod:Class"``); a
task is a :class:`~snake_env.tasks.Task` subclass registered with :func:`register_task`,
which can also register a Gymnasium id. The geometry core (curves, discretizer) is numpy with
no PyBullet in :mod:`snake_env.curves` and :mod:`snake_env.discretization` (its inner loops
compiled with numba in :mod:`snake_env._kernels`).
"""

from collections.abc import Sequence

from snake_env.control import SHAPES
from snake_env.plugins import LiveNames
from snake_env.shapes import ShapeFamily, register_shape
from snake_env.tasks import (
    REGISTERED_IDS,
    ClimbTask,
    ForwardTask,
    GoalTask,
    PathTask,
    Task,
    register_task,
)

__version__ = "0.1.0"

register_task(ForwardTask, id="SnakeForward-v4", max_episode_steps=200)
register_task(GoalTask, id="SnakeGoal-v4", max_episode_steps=400)
register_task(PathTask, id="SnakePath-v4", max_episode_steps=400)
register_task(
    ClimbTask,
    id="SnakePole-v4",
    max_episode_steps=300,
    kwargs={"shape": "helix", "terrain": "pole", "n_segments": 12},
)


#: Environment ids registered by ``register_task`` (the two built-in ones first).
ENV_IDS: Sequence[str] = LiveNames(lambda: tuple(REGISTERED_IDS))

__all__ = [
    "ENV_IDS",
    "SHAPES",
    "ShapeFamily",
    "Task",
    "__version__",
    "register_shape",
    "register_task",
]
