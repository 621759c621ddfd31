"""Fill numba's cache before the first run: ``python -m snake_env.warmup``.

The discretizer's and the robot's inner loops (:mod:`snake_env._kernels`) are compiled with
``cache=True``: the first process on a machine compiles them (about 8--12 s of one core here)
and writes the machine code to ``snake_env/__pycache__``; later processes load it in well under
a second. Without a warm cache every process that starts before the cache is written compiles
on its own -- a fresh ``make train`` compiled in its main process and in both ``SubprocVecEnv``
workers at once. ``make install`` runs this module once, so the compiling is part of the
install, like Python's own bytecode.

The warm-up steps every registered environment id once with its default shape,
``SnakeForward`` with every registered shape family (and once with ``setpoints="smoothstep"`` on
PyBullet's rigid ground, ``ground_contact="pybullet"``),
and fits a Bezier curve, whose parameter is not arc length, alone and in a batch
(:func:`~snake_env.discretization.discretize`), so each kernel called from Python meets the
argument types it is given in use.
"""

from __future__ import annotations

import time
from collections.abc import Iterable

from snake_env import _kernels

__all__ = ["kernels", "warm_up"]


def kernels() -> dict[str, object]:
    """The numba dispatchers of :mod:`snake_env._kernels`, by name."""
    return {
        name: obj
        for name, obj in vars(_kernels).items()
        if hasattr(obj, "signatures") and hasattr(obj, "py_func")
    }


def warm_up(
    env_ids: Iterable[str] | None = None, shapes: Iterable[str] | None = None, steps: int = 2
) -> list[tuple[str, str | None]]:
    """Reset and step each env id (its default shape) and SnakeForward with each shape.

    Args:
        env_ids: Environment ids (default: every registered one, :data:`snake_env.ENV_IDS`).
        shapes: Shape families run on the forward task (default: every registered one).
        steps: Steps per environment after its reset.

    Returns:
        The ``(env_id, shape)`` pairs run (``shape`` None: the id's default).
    """
    import gymnasium as gym

    import snake_env

    ids = list(snake_env.ENV_IDS if env_ids is None else env_ids)
    forward = next((i for i in ids if i.startswith("SnakeForward")), None)
    runs: list[tuple[str, str | None]] = [(i, None) for i in ids]
    if forward is not None:
        runs += [(forward, s) for s in (snake_env.SHAPES if shapes is None else shapes)]
    for env_id, shape in runs:
        kwargs = {} if shape is None else {"shape": shape}
        if env_id == forward and shape is None:
            kwargs["setpoints"] = "smoothstep"  # the other set-point interpolation
            kwargs["ground_contact"] = "pybullet"  # and the other ground (the v6 ids')
        env = gym.make(f"snake_env:{env_id}", **kwargs)
        try:
            env.reset(seed=0)
            env.action_space.seed(0)
            for _ in range(steps):
                env.step(env.action_space.sample())
        finally:
            env.close()
    _fit_bezier()
    _grip()
    return runs


def _fit_bezier() -> None:
    """The discretizer on a curve whose parameter is not arc length, one and a batch of two."""
    import numpy as np

    from snake_env.curves import BezierCurve
    from snake_env.discretization import discretize, discretize_batch

    points = np.array([[0.0, 0.0, 0.0], [0.3, 0.2, 0.0], [0.6, -0.2, 0.0], [1.0, 0.0, 0.0]])
    links = np.array([0.1, 0.0, 0.1, 0.0, 0.1])
    discretize(BezierCurve(points), links)
    discretize_batch(BezierCurve(np.stack([points, points * [1.0, -1.0, 1.0]])), links)


def _grip() -> None:
    """The skin's isotropic friction (only a gripping pole calls it), on one blank contact."""
    import numpy as np

    _kernels.isotropic_friction(np.zeros((1, 8)), np.zeros((1, 12)), 0.5, 0.01, np.empty((1, 3)))


def main() -> None:
    """Warm the cache and say how long it took."""
    start = time.perf_counter()
    runs = warm_up()
    print(
        f"snake_env.warmup: numba kernels compiled or loaded from their cache "
        f"({len(runs)} env runs, 2 curve fits, 1 contact) in {time.perf_counter() - start:.1f} s"
    )


if __name__ == "__main__":
    main()
