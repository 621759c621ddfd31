"""snake_env: Gymnasium snake-robot environments driven by curve-shape primitives.

``import snake_env`` registers the environments; use them as
``gym.make("snake_env:SnakeForward-v5", shape="sidewinding")`` (the ``module:`` prefix imports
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

register_task(ForwardTask, id="SnakeForward-v5", max_episode_steps=200)
register_task(GoalTask, id="SnakeGoal-v5", max_episode_steps=400)
register_task(PathTask, id="SnakePath-v5", max_episode_steps=400)
register_task(
    ClimbTask,
    id="SnakePole-v5",
    max_episode_steps=300,
    kwargs={"shape": "helix", "terrain": "pole", "n_segments": 12},
)

#: v4's physics (120 Hz, the friction at the predicted end-of-step velocity), the only
#: dynamics the v5 ids change: the v4 ids stay registered with it so results made on v4
#: re-run as they were (``SnakeEnv``'s version history). Not in :data:`ENV_IDS`.
V4_PHYSICS = {"physics_hz": 120.0, "friction_velocity": "predicted"}
LEGACY_IDS = ("SnakeForward-v4", "SnakeGoal-v4", "SnakePath-v4", "SnakePole-v4")


def _register_legacy() -> None:
    from gymnasium.envs.registration import register, registry

    for old in LEGACY_IDS:
        spec = registry[old.replace("-v4", "-v5")]
        if old not in registry:
            register(
                id=old,
                entry_point=spec.entry_point,
                kwargs={**spec.kwargs, **V4_PHYSICS},
                max_episode_steps=spec.max_episode_steps,
            )


_register_legacy()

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
