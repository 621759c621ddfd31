"""Tasks: what the snake is asked to do (reset, observation part, reward, success).

A task sees the snake only through a :class:`SnakeState` snapshot, so adding a task means one
new class here and one entry in :data:`TASKS`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from snake_env.render import Marker

ArrayF = np.ndarray


@dataclass
class SnakeState:
    """What the env measured after a control step (world frame unless noted)."""

    com: ArrayF
    com_velocity: ArrayF
    head: ArrayF
    head_rotation: ArrayF
    power: float  # mechanical power sum |tau * omega|, W (mean over the substeps)
    dt: float  # control period, s


def body_axis(state: SnakeState) -> ArrayF:
    """Horizontal unit vector from the centre of mass to the head tip: where the body points.

    Unlike the head's own heading, it does not swing with the gait phase (a serpenoid head
    swings by the winding angle, 40 deg for the tuned gait). Falls back to the head's heading
    when the head tip is within 1 cm of the COM horizontally (a coiled body).
    """
    d = np.array([state.head[0] - state.com[0], state.head[1] - state.com[1], 0.0])
    n = np.linalg.norm(d)
    return d / n if n > 0.01 else heading_of(state.head_rotation)


def heading_of(rotation: ArrayF) -> ArrayF:
    """Horizontal unit vector the head points to (the head frame's -x projected on the ground)."""
    fwd = -rotation[:, 0]
    h = np.array([fwd[0], fwd[1], 0.0])
    n = np.linalg.norm(h)
    return h / n if n > 1e-9 else np.array([1.0, 0.0, 0.0])


class Task:
    """Base task: forward velocity along the initial body axis minus an energy cost."""

    name = ""
    obs_dim = 0
    #: Bound of every entry of the task's observation part (``|x| <= obs_bound``).
    obs_bound = 1.0

    def __init__(self, energy_weight: float = 0.01) -> None:
        if not np.isfinite(energy_weight) or energy_weight < 0:
            raise ValueError(f"energy_weight must be a finite number >= 0, got {energy_weight!r}")
        self.energy_weight = float(energy_weight)
        self.heading = np.array([1.0, 0.0, 0.0])

    def reset(self, np_random: np.random.Generator, state: SnakeState) -> None:
        """Start an episode from ``state``: the heading is the body axis (:func:`body_axis`)."""
        self.heading = body_axis(state)

    def observation(self, state: SnakeState) -> ArrayF:
        """Task part of the observation (``obs_dim`` floats)."""
        return np.zeros(0)

    def forward_velocity(self, state: SnakeState) -> float:
        """Centre-of-mass velocity along the episode's heading, the initial body axis (m/s)."""
        return float(state.com_velocity @ self.heading)

    def reward(self, state: SnakeState) -> tuple[float, dict]:
        """Reward and its terms (each term is also reported in ``info``)."""
        raise NotImplementedError

    def is_success(self, state: SnakeState) -> bool:
        """Whether the task is achieved (ends the episode when True)."""
        return False

    def markers(self) -> list[Marker]:
        """Visual-only bodies to draw for this episode (called after :meth:`reset`)."""
        return []


class ForwardTask(Task):
    """Move forward as fast as possible; ``reward = v_forward - energy_weight * power``.

    The observation is the target heading (the episode's initial body axis, from the centre of
    mass to the head tip, a horizontal unit vector) in the head frame, so a policy can see
    that it has drifted off course and steer back, as the goal task sees its goal vector.
    """

    name = "forward"
    obs_dim = 3

    def __init__(self, energy_weight: float = 0.01, forward_weight: float = 1.0) -> None:
        super().__init__(energy_weight)
        self.forward_weight = float(forward_weight)

    def observation(self, state: SnakeState) -> ArrayF:
        """Target heading in the head frame (unit vector)."""
        return state.head_rotation.T @ self.heading

    def reward(self, state: SnakeState) -> tuple[float, dict]:
        """Forward velocity term and energy term."""
        terms = {
            "reward_forward": self.forward_weight * self.forward_velocity(state),
            "reward_energy": -self.energy_weight * state.power,
        }
        return float(sum(terms.values())), terms


class GoalTask(Task):
    """Reach a goal at a random (seeded) distance and any bearing from the head.

    ``reward = progress_weight * (d_prev - d) / dt + success_bonus * [d < success_radius]
    - energy_weight * power``, ``d`` the horizontal head-to-goal distance.

    Args:
        energy_weight: weight of the mechanical power (per W).
        goal_distance: ``(low, high)`` range of the goal distance in metres.
        success_radius: the goal counts as reached within this distance (m).
        progress_weight: weight of the progress rate (per m/s).
        success_bonus: reward given once on success.
    """

    name = "goal"
    obs_dim = 3
    obs_bound = 50.0  # m

    def __init__(
        self,
        energy_weight: float = 0.01,
        goal_distance: tuple[float, float] = (0.5, 1.0),
        success_radius: float = 0.15,
        progress_weight: float = 1.0,
        success_bonus: float = 10.0,
    ) -> None:
        super().__init__(energy_weight)
        lo, hi = (float(x) for x in goal_distance)
        if not 0 < lo <= hi:
            raise ValueError(f"goal_distance must be 0 < low <= high, got {goal_distance!r}")
        if not success_radius > 0:
            raise ValueError("success_radius must be positive")
        self.goal_distance = (lo, hi)
        self.success_radius = float(success_radius)
        self.progress_weight = float(progress_weight)
        self.success_bonus = float(success_bonus)
        self.goal = np.zeros(3)
        self._prev = 0.0

    def distance(self, state: SnakeState) -> float:
        """Horizontal distance from the head tip to the goal (m)."""
        return float(np.linalg.norm((self.goal - state.head)[:2]))

    def reset(self, np_random: np.random.Generator, state: SnakeState) -> None:
        """Place the goal at a seeded distance and bearing from the head."""
        super().reset(np_random, state)
        d = np_random.uniform(*self.goal_distance)
        bearing = np_random.uniform(-np.pi, np.pi)
        self.goal = np.array(
            [state.head[0] + d * np.cos(bearing), state.head[1] + d * np.sin(bearing), 0.0]
        )
        self._prev = self.distance(state)

    def observation(self, state: SnakeState) -> ArrayF:
        """Goal vector in the head frame (m)."""
        return state.head_rotation.T @ (self.goal - state.head)

    def reward(self, state: SnakeState) -> tuple[float, dict]:
        """Progress, success and energy terms."""
        d = self.distance(state)
        terms = {
            "reward_progress": self.progress_weight * (self._prev - d) / state.dt,
            "reward_success": self.success_bonus if d < self.success_radius else 0.0,
            "reward_energy": -self.energy_weight * state.power,
        }
        self._prev = d
        return float(sum(terms.values())), terms

    def is_success(self, state: SnakeState) -> bool:
        """The head is within ``success_radius`` of the goal."""
        return self.distance(state) < self.success_radius

    def markers(self) -> list[Marker]:
        """The goal: a red disc of ``success_radius`` and a pole above it."""
        xy = (float(self.goal[0]), float(self.goal[1]))
        return [
            Marker("disc", xy, self.success_radius, 0.004, (0.85, 0.1, 0.1, 0.6)),
            Marker("pole", xy, 0.008, 0.25, (0.85, 0.1, 0.1, 1.0)),
        ]


TASKS: dict[str, type[Task]] = {"forward": ForwardTask, "goal": GoalTask}
