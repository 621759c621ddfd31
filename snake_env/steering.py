"""Steering by the bearing to a target: the scripted yardsticks' law, and residual actions on it.

The tasks' scripted yardsticks (``benchmarks/gaits/``: path following, goal seeking, slope
climbing) hold a gait and set its ``turn`` parameter each step by a proportional law on the
:func:`bearing` from the body axis to the task's steering target
(:meth:`snake_env.tasks.Task.steering_target`): ``turn_u = clip(gait_turn - gain * bearing,
-1, 1)``. :class:`ResidualSteering` is the env's ``residual`` argument: the policy's action is
a correction added to that law's action, so a policy that outputs zeros *is* the yardstick and
learning starts from it (residual reinforcement learning).

Pure numpy, no PyBullet.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

ArrayF = np.ndarray

#: The keys of the env's ``residual`` argument, and their defaults (``gait`` has none).
RESIDUAL_KEYS = {"gait": None, "gain": 1.0, "scale": 0.25}


def bearing(axis: ArrayF, origin: ArrayF, target: ArrayF) -> float:
    """Angle (rad, counter-clockwise positive) from ``axis`` to ``target`` seen from ``origin``.

    Only the horizontal parts (x, y) count; ``0`` when the target is straight ahead, ``+-pi``
    behind.

    Args:
        axis: where the body points (e.g. :func:`snake_env.tasks.body_axis`).
        origin: the point the target is seen from (the centre of mass).
        target: the point steered at.
    """
    ahead, left = _ahead_left(axis, origin, target)
    return float(np.arctan2(left, ahead))


def _ahead_left(axis: ArrayF, origin: ArrayF, target: ArrayF) -> tuple[float, float]:
    """``target - origin`` (x, y only) along ``axis`` and to its left, both times ``|axis|``."""
    ax, ay = float(axis[0]), float(axis[1])
    tx, ty = float(target[0]) - float(origin[0]), float(target[1]) - float(origin[1])
    return ax * tx + ay * ty, ax * ty - ay * tx


def turning_distance(
    axis: ArrayF, origin: ArrayF, target: ArrayF, radius: float, reach: float = 0.0
) -> float:
    """Length (m) of the shortest path to ``target`` that turns on circles of ``radius``.

    The path of a vehicle at ``origin`` heading along ``axis`` that cannot turn tighter than
    ``radius``: an arc on the turning circle to the left or right, then the straight tangent
    to the target (Dubins' curve-straight path to a point, the shorter side). A target inside
    one turning circle is reached round the other one. ``radius`` 0 gives the straight-line
    distance. Only the horizontal parts (x, y) count. Used by the goal task's ``turn_radius``
    progress, where the straight-line distance makes every step away from a goal behind the
    body a loss, even on the turn toward it.

    With ``reach`` > 0 the path ends where it first comes within ``reach`` of the target (a
    goal counts as reached within its success radius): the straight part is ``reach`` shorter,
    and a target less than ``reach`` inside a turning circle, or outside it, is reached on the
    circle itself, at the arc's point nearest to it. Without it such a target counts as inside
    and is reached round the other circle, the long way, where the turn toward it reaches it.

    Args:
        axis: where the body points (e.g. :func:`snake_env.tasks.body_axis`), horizontal.
        origin: where the vehicle is (the centre of mass).
        target: the point to reach.
        radius: the turning radius (m, >= 0).
        reach: how near the path must come to ``target`` (m, >= 0).
    """
    ax, ay = float(axis[0]), float(axis[1])
    n = float(np.hypot(ax, ay))
    x, y = _ahead_left((ax / n, ay / n), origin, target)  # the target ahead (x), to the left (y)
    if radius <= 0:
        return max(0.0, float(np.hypot(x, y)) - reach)
    if np.hypot(x, y) <= reach:
        return 0.0
    best = np.inf
    for side in (1.0, -1.0):  # left, right: mirror y
        vx, vy = x, side * y - radius  # the target from the circle's centre (0, radius)
        d = float(np.hypot(vx, vy))
        if abs(d - radius) <= reach:  # within reach of the circle: at its nearest point
            best = min(best, radius * _ccw_arc(np.arctan2(vy, vx) + np.pi / 2))
        if d < radius:
            continue  # inside this turning circle: only the other side reaches it this way
        arc = _ccw_arc(np.arctan2(vy, vx) - np.arccos(radius / d) + np.pi / 2)
        tangent = float(np.sqrt(d * d - radius * radius))
        best = min(best, radius * arc + max(0.0, tangent - reach))
    return float(best)


def _ccw_arc(angle: float) -> float:
    """``angle`` (rad) as a counter-clockwise turn in [0, 2 pi), a whole turn rounded to 0."""
    arc = angle % (2 * np.pi)
    return 0.0 if arc > 2 * np.pi - 1e-9 else float(arc)


def steered(gait: ArrayF, turn_index: int, gain: float, angle: float) -> ArrayF:
    """The yardstick's action at ``angle`` rad of bearing.

    ``gait`` with entry ``turn_index`` set to ``clip(gait[turn_index] - gain * angle, -1, 1)``
    (a positive ``turn`` turns the body clockwise).
    """
    action = np.array(gait, dtype=np.float64)
    action[turn_index] = min(1.0, max(-1.0, action[turn_index] - gain * angle))
    return action


@dataclass(frozen=True)
class ResidualSteering:
    """The env's ``residual`` argument: the action is a correction to a steered gait.

    The env runs ``clip(steered(gait, turn, gain, bearing) + scale * action, -1, 1)``, the
    bearing taken from the body axis to the task's steering target at the step's start.

    Attributes:
        gait: the normalized action of the gait steered (its steering entry is the law's
            offset).
        turn_index: the action entry of the family's steering parameter (``turn``; modes:
            ``yaw0``).
        gain: the law's gain (normalized turn per rad of bearing).
        scale: how far the policy's action in [-1, 1] moves each entry.
    """

    gait: ArrayF
    turn_index: int
    gain: float
    scale: float

    @classmethod
    def from_kwarg(
        cls, spec: Any, param_names: Sequence[str], steering: str | None = "turn"
    ) -> ResidualSteering:
        """Check the env's ``residual`` argument against a family's parameters.

        Args:
            spec: a mapping with ``gait`` (one normalized value per parameter, each in
                [-1, 1]), and optionally ``gain`` (default 1.0, finite) and ``scale``
                (default 0.25, in (0, 2]).
            param_names: the family's parameter names, in action order.
            steering: the family's steering parameter
                (:attr:`snake_env.shapes.ShapeFamily.steering`), ``None`` if it has none.

        Raises:
            ValueError: one line saying what is wrong.
        """
        if not isinstance(spec, Mapping):
            raise ValueError(f"residual must be a mapping with a 'gait', got {spec!r}")
        unknown = sorted(set(spec) - set(RESIDUAL_KEYS))
        if unknown:
            raise ValueError(f"residual: unknown key(s) {unknown}; known: {list(RESIDUAL_KEYS)}")
        if steering is None or steering not in param_names:
            raise ValueError(
                "residual needs a family with a steering parameter (ShapeFamily.steering: "
                f"serpenoid 'turn', modes 'yaw0'), this one has {list(param_names)}"
            )
        if spec.get("gait") is None:
            raise ValueError("residual: 'gait' (the normalized action steered) is required")
        try:
            gait = np.asarray(spec["gait"], dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"residual: gait must be numbers, got {spec['gait']!r}") from None
        if gait.shape != (len(param_names),):
            raise ValueError(
                f"residual: gait needs {len(param_names)} values ({', '.join(param_names)}), "
                f"got {gait.size}"
            )
        if not (np.all(np.isfinite(gait)) and np.all(np.abs(gait) <= 1.0)):
            raise ValueError(f"residual: gait values must be in [-1, 1], got {gait.tolist()}")
        gain = spec.get("gain", RESIDUAL_KEYS["gain"])
        scale = spec.get("scale", RESIDUAL_KEYS["scale"])
        if isinstance(gain, bool) or not isinstance(gain, int | float) or not np.isfinite(gain):
            raise ValueError(f"residual: gain must be a finite number, got {gain!r}")
        if isinstance(scale, bool) or not isinstance(scale, int | float) or not 0 < scale <= 2:
            raise ValueError(f"residual: scale must be a number in (0, 2], got {scale!r}")
        gait.setflags(write=False)
        return cls(gait, list(param_names).index(steering), float(gain), float(scale))

    def base_action(self, angle: float) -> ArrayF:
        """The steered gait's action at ``angle`` rad of bearing (the policy's zero)."""
        return steered(self.gait, self.turn_index, self.gain, angle)

    def apply(self, action: ArrayF, angle: float) -> ArrayF:
        """The action the env runs for the policy's ``action`` at ``angle`` rad of bearing."""
        return np.clip(self.base_action(angle) + self.scale * action, -1.0, 1.0)
