"""snake_env: Gymnasium snake-robot environments driven by curve-shape primitives.

``import snake_env`` registers the environments; use them as
``gym.make("snake_env:SnakeForward-v7", shape="sidewinding")`` (the ``module:`` prefix imports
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
    UphillTask,
    register_task,
)

__version__ = "0.1.0"

register_task(ForwardTask, id="SnakeForward-v7", max_episode_steps=200)
register_task(GoalTask, id="SnakeGoal-v7", max_episode_steps=400)
register_task(PathTask, id="SnakePath-v7", max_episode_steps=400)
register_task(
    ClimbTask,
    id="SnakePole-v7",
    max_episode_steps=300,
    kwargs={"shape": "helix", "terrain": "pole", "n_segments": 12},
)
register_task(
    UphillTask,
    id="SnakeSlope-v7",
    max_episode_steps=200,
    kwargs={
        "shape": "sidewinding",
        "shape_kwargs": {"turn": True},
        "terrain": "slope",
        "terrain_kwargs": {"angle": 5.0},
        "start_heading": "random",
        "backward_friction": 0.3,
    },
)

#: The physics of the earlier versions, the only dynamics later ids change: their ids stay
#: registered with it so results made on them re-run as they were (``SnakeEnv``'s version
#: history). v6: PyBullet's rigid ground contact (v7: a spring-damper of the env's own) at each
#: family's v6 rate (480 Hz, sidewinding 960 Hz, rolling 1920 Hz) with the friction halfway
#: through the substep (v7: at its start); v5: PyBullet's contact at
#: 480 Hz for every family; v4: at 120 Hz, the friction at the predicted end-of-step velocity.
V6_PHYSICS = {
    "ground_contact": "pybullet",
    "physics_hz": {"default": 480.0, "sidewinding": 960.0, "rolling": 1920.0},
    "friction_velocity": "midpoint",
}
V5_PHYSICS = {"ground_contact": "pybullet", "physics_hz": 480.0, "friction_velocity": "midpoint"}
V4_PHYSICS = {"ground_contact": "pybullet", "physics_hz": 120.0, "friction_velocity": "predicted"}
LEGACY_PHYSICS = {"v6": V6_PHYSICS, "v5": V5_PHYSICS, "v4": V4_PHYSICS}
#: The tasks each earlier version registered (SnakeSlope came with v6).
LEGACY_TASKS = {
    "v6": ("Forward", "Goal", "Path", "Pole", "Slope"),
    "v5": ("Forward", "Goal", "Path", "Pole"),
    "v4": ("Forward", "Goal", "Path", "Pole"),
}
#: Task rules the later ids changed, per task and version: before v6 a SnakePath episode that
#: arrived was a success wherever the COM had been (v6: only inside the corridor).
LEGACY_TASK_KWARGS = {
    ("SnakePath", "v5"): {"corridor": float("inf")},
    ("SnakePath", "v4"): {"corridor": float("inf")},
}
#: The registered ids of earlier versions; not in :data:`ENV_IDS`.
LEGACY_IDS = tuple(
    f"Snake{task}-{version}" for version, tasks in LEGACY_TASKS.items() for task in tasks
)


def _register_legacy() -> None:
    from gymnasium.envs.registration import register, registry

    for old in LEGACY_IDS:
        name, version = old.rsplit("-", 1)
        spec = registry[f"{name}-v7"]
        if old not in registry:
            register(
                id=old,
                entry_point=spec.entry_point,
                kwargs={
                    **spec.kwargs,
                    **LEGACY_PHYSICS[version],
                    **LEGACY_TASK_KWARGS.get((name, version), {}),
                },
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
