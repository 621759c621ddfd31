"""snake_env: Gymnasium snake-robot environments driven by curve-shape primitives.

``import snake_env`` registers the environments; use them as
``gym.make("snake_env:SnakeForward-v3", shape="sidewinding")`` (the ``module:`` prefix imports
the package first, which also works inside ``SubprocVecEnv`` workers).

Where things go: a new shape family -> :mod:`snake_env.shapes`; a new task ->
:mod:`snake_env.tasks`; the geometry core (curves, discretizer) is numpy with no PyBullet in
:mod:`snake_env.curves` and :mod:`snake_env.discretization` (its inner loops compiled with
numba in :mod:`snake_env._kernels`).
"""

from gymnasium.envs.registration import register, registry

from snake_env.control import SHAPES

__version__ = "0.1.0"

#: Registered environment ids (without the ``snake_env:`` prefix).
ENV_IDS = ("SnakeForward-v3", "SnakeGoal-v3")

_SPECS = {
    "SnakeForward-v3": {"kwargs": {"task": "forward"}, "max_episode_steps": 200},
    "SnakeGoal-v3": {"kwargs": {"task": "goal"}, "max_episode_steps": 400},
}

for _id, _spec in _SPECS.items():
    if _id not in registry:
        register(id=_id, entry_point="snake_env.env:SnakeEnv", **_spec)

__all__ = ["ENV_IDS", "SHAPES", "__version__"]
