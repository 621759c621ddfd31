"""Tasks: what the snake is asked to do (reset, observation part, reward, success).

A task sees the snake only through a :class:`SnakeState` snapshot and owns its observation
part, reward terms, extra ``info`` entries, success and termination, so the env names no task.
Adding one, from any package: subclass :class:`Task` and call :func:`register_task` (with
``id=`` it also registers a Gymnasium id); ``task="package.module:ClassName"`` works without
registering.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from snake_env.paths import PlanarPath, random_path
from snake_env.plugins import check_plugin, lookup
from snake_env.render import Marker
from snake_env.steering import bearing, turning_distance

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
    body_length: float = float("nan")  # m (constant; tasks scale their geometry by it)
    #: COM displacement over the control step / dt (m/s; zeros at reset). Unlike the
    #: instantaneous ``com_velocity`` it is what the body travelled: the solver's velocities
    #: chatter from substep to substep and include motion the contacts undo (v3's
    #: end-of-step sample read +1.6 % for serpenoid and +12-14 % for rolling over 20 s).
    step_velocity: ArrayF = field(default_factory=lambda: np.zeros(3))


def body_axis(state: SnakeState) -> ArrayF:
    """Horizontal unit vector from the centre of mass to the head tip: where the body points.

    Unlike the head's own heading, it does not swing with the gait phase (a serpenoid head
    swings by the winding angle, 40 deg for the tuned gait). Falls back to the head's heading
    when the head tip is within 1 cm of the COM horizontally (a coiled body).
    """
    d = np.array([state.head[0] - state.com[0], state.head[1] - state.com[1], 0.0])
    n = np.linalg.norm(d)
    return d / n if n > 0.01 else heading_of(state.head_rotation)


def body_frame(state: SnakeState) -> ArrayF:
    """The body-axis frame: a rotation whose columns are the body axis, its left, and up.

    ``x`` is :func:`body_axis` (COM -> head tip, horizontal), ``y = z x x`` (to the body's
    left) and ``z`` the world's vertical, so ``R.T @ v`` is a world vector ``v`` seen from the
    body. Unlike the head frame it does not swing with the gait phase.
    """
    x = body_axis(state)
    return np.array([[x[0], -x[1], 0.0], [x[1], x[0], 0.0], [0.0, 0.0, 1.0]])


#: ``frame`` argument of the goal and path tasks: where their observation vectors start and
#: which axes they are expressed in.
OBS_FRAMES = ("head", "body")
#: How far (m) along its heading :meth:`Task.steering_target` puts the target of a task
#: without a point of its own: far enough that the bearing is the heading's.
STEERING_REACH = 100.0


def check_frame(frame: str) -> str:
    """``frame`` if it is one of :data:`OBS_FRAMES`, else a one-line ValueError."""
    if frame not in OBS_FRAMES:
        raise ValueError(f"frame must be one of {OBS_FRAMES}, got {frame!r}")
    return frame


def observed(state: SnakeState, frame: str, points: ArrayF) -> ArrayF:
    """World points ``(n, 3)`` as vectors seen from the task's observation frame (rows).

    ``"head"``: from the head tip, in the head frame (they swing with the gait); ``"body"``:
    from the centre of mass, in :func:`body_frame`.
    """
    if frame == "head":
        return (points - state.head) @ state.head_rotation
    return (points - state.com) @ body_frame(state)


#: Mirror signs of one vector seen in the head or the body-axis frame (x along the body, y to
#: its left, z up): the reflection negates y.
MIRROR_VECTOR = np.array([1.0, -1.0, 1.0])


def heading_of(rotation: ArrayF) -> ArrayF:
    """Horizontal unit vector the head points to (the head frame's -x projected on the ground)."""
    fwd = -rotation[:, 0]
    h = np.array([fwd[0], fwd[1], 0.0])
    n = np.linalg.norm(h)
    return h / n if n > 1e-9 else np.array([1.0, 0.0, 0.0])


def positive_range(name: str, value: tuple[float, float]) -> tuple[float, float]:
    """``(low, high)`` as floats with ``0 < low <= high``, else a one-line ValueError."""
    lo, hi = (float(x) for x in value)
    if not 0 < lo <= hi:
        raise ValueError(f"{name} must be 0 < low <= high, got {value!r}")
    return lo, hi


def positive(name: str, value: float) -> float:
    """``value`` as a float if it is finite and > 0, else a one-line ValueError."""
    if not (np.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a positive number, got {value!r}")
    return float(value)


class Task:
    """Base task: forward velocity along the initial body axis minus an energy cost."""

    name = ""
    obs_dim = 0
    #: Bound of every entry of the task's observation part (``|x| <= obs_bound``).
    obs_bound = 1.0
    #: A task with a goal: reset's ``info`` has ``is_success`` (False) and success ends the
    #: episode (:meth:`terminated`); its :meth:`info` then reports ``is_success`` every step.
    ends_on_success = False

    def __init__(self, energy_weight: float = 0.01) -> None:
        if not np.isfinite(energy_weight) or energy_weight < 0:
            raise ValueError(f"energy_weight must be a finite number >= 0, got {energy_weight!r}")
        self.energy_weight = float(energy_weight)
        self.heading = np.array([1.0, 0.0, 0.0])

    def reset(self, np_random: np.random.Generator, state: SnakeState) -> None:
        """Start an episode from ``state``: the heading is the body axis (:func:`body_axis`)."""
        self.heading = body_axis(state)

    def see_terrain(self, terrain: Any) -> None:
        """Called at every reset once the terrain is built, before :meth:`reset` (default: no-op).

        A task that aims at a terrain feature reads it here (``terrain.landmark()``: the pole's
        axis for ``SnakePole``).
        """

    def observation(self, state: SnakeState) -> ArrayF:
        """Task part of the observation (``obs_dim`` floats)."""
        return np.zeros(0)

    def forward_velocity(self, state: SnakeState) -> float:
        """Centre-of-mass travel along the episode's heading (the initial body axis) per second.

        The COM displacement over the control step along the heading / dt (m/s), so an
        episode's mean is its distance over its duration.
        """
        return float(state.step_velocity @ self.heading)

    def lateral_velocity(self, state: SnakeState) -> float:
        """Centre-of-mass travel across the episode's heading per second (m/s, to the left).

        The COM displacement over the control step along the heading turned 90 deg
        counter-clockwise / dt. With :meth:`forward_velocity` it gives an episode's net travel
        in any direction (:func:`snake_env.metrics.episode_metrics`).
        """
        left = np.array([-self.heading[1], self.heading[0], 0.0])
        return float(state.step_velocity @ left)

    def reward(self, state: SnakeState) -> tuple[float, dict]:
        """Reward and its terms (each term is also reported in ``info``)."""
        raise NotImplementedError

    def is_success(self, state: SnakeState) -> bool:
        """Whether the task is achieved."""
        return False

    def terminated(self, state: SnakeState) -> bool:
        """Whether the episode ends after this step: on success if :attr:`ends_on_success`."""
        return self.ends_on_success and self.is_success(state)

    def reset_info(self, state: SnakeState) -> dict:
        """Task entries of the ``info`` that ``reset`` returns (``is_success`` for a goal)."""
        return {"is_success": False} if self.ends_on_success else {}

    def info(self, state: SnakeState) -> dict:
        """Task entries of every step's ``info``, beside the reward terms (default: none)."""
        return {}

    def markers(self) -> list[Marker]:
        """Visual-only bodies to draw for this episode (called after :meth:`reset`)."""
        return []

    def mirror_signs(self) -> ArrayF | None:
        """Signs (``obs_dim`` of +-1) that mirror the task's observation left for right.

        The world reflected in a vertical plane through the body's axis: the observation of
        the mirrored episode is this one times the signs, the reward the same. ``None``
        (default): the task has not declared one, and a mirror-symmetric policy refuses it.
        """
        return None

    def steering_target(self, state: SnakeState) -> ArrayF:
        """The point (world x, y, m) a scripted steering law turns the body toward.

        The scripted yardsticks and the env's ``residual`` actions
        (:mod:`snake_env.steering`) steer at it. Default: 100 m from the COM along the
        episode's heading (the forward task's direction; uphill for ``SnakeSlope``).
        """
        return state.com[:2] + STEERING_REACH * self.heading[:2]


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

    def mirror_signs(self) -> ArrayF:
        """The heading's lateral component changes sign."""
        return MIRROR_VECTOR.copy()

    def reward(self, state: SnakeState) -> tuple[float, dict]:
        """Forward velocity term and energy term."""
        terms = {
            "reward_forward": self.forward_weight * self.forward_velocity(state),
            "reward_energy": -self.energy_weight * state.power,
        }
        return float(sum(terms.values())), terms


class GoalTask(Task):
    """Reach a goal at a random (seeded) distance and any bearing from the head.

    ``reward = progress_weight * (d_prev - d) / dt + bearing_weight * (|b_prev| - |b|) / dt
    + success_bonus * [d < success_radius] - time_cost - energy_weight * power``, ``d`` the
    horizontal head-to-goal distance, ``b`` the bearing (rad) from the body axis to the goal
    seen from the centre of mass (:func:`snake_env.steering.bearing`, the yardstick's and
    ``residual``'s).
    The bearing term is a difference of a potential (``-bearing_weight * |b|``), so it pays for
    turning toward a goal behind the body without changing which policy is best (Ng, Harada &
    Russell 1999, for an undiscounted return); off by default. ``time_cost`` is paid every
    step until the goal is reached, so a policy that stands still loses and the best one
    reaches the goal soonest (the task's measure: time to the goal); off by default. With
    ``turn_radius`` set, ``d`` in the progress term is instead the length of the shortest path
    from the centre of mass, along the body axis, that turns no tighter than ``turn_radius``
    (:func:`snake_env.steering.turning_distance`): the turn toward a goal behind the body then
    pays as progress instead of losing it, and the term is still a potential's difference.

    Args:
        energy_weight: weight of the mechanical power (per W).
        goal_distance: ``(low, high)`` range of the goal distance in metres.
        success_radius: the goal counts as reached within this distance (m).
        progress_weight: weight of the progress rate (per m/s).
        success_bonus: reward given once on success.
        frame: the observation's frame: ``"head"`` (the goal from the head tip in the head
            frame, which swings with the gait) or ``"body"`` (from the centre of mass in the
            body-axis frame, :func:`body_frame`).
        goal_bearing: half-width (rad, in (0, pi]) of the goals' bearing range about the body
            axis at reset: ``pi / 2`` puts every goal ahead of the head, a curriculum's first
            stage (``configs/goal_ppo_ahead.yaml``). ``None`` (default, v6): any bearing, drawn
            in the world frame as before, so the default's goals are v6's to the bit.
        bearing_weight: weight of the bearing's rate of closing (per rad/s); ``0`` (default,
            v6): no bearing term, the reward is v6's to the bit.
        time_cost: reward subtracted every step (``0``, default, v6: none).
        turn_radius: the turning radius (m, > 0) of the progress term's path; ``None``
            (default, v6): the straight-line distance from the head tip.
        turn_reach: with ``turn_radius``, end the progress term's path where it comes within
            ``success_radius`` of the goal (``turning_distance``'s ``reach``), as the success
            does; ``False`` (default): at the goal, so that a goal just inside a turning
            circle, which the turn toward it reaches, counts as reached round the other one.
    """

    name = "goal"
    obs_dim = 3
    ends_on_success = True
    obs_bound = 50.0  # m

    def __init__(
        self,
        energy_weight: float = 0.01,
        goal_distance: tuple[float, float] = (0.5, 1.0),
        success_radius: float = 0.15,
        progress_weight: float = 1.0,
        success_bonus: float = 10.0,
        frame: str = "head",
        goal_bearing: float | None = None,
        bearing_weight: float = 0.0,
        time_cost: float = 0.0,
        turn_radius: float | None = None,
        turn_reach: bool = False,
    ) -> None:
        super().__init__(energy_weight)
        if not isinstance(turn_reach, bool | np.bool_):
            raise ValueError(f"turn_reach must be True or False, got {turn_reach!r}")
        if turn_reach and turn_radius is None:
            raise ValueError("turn_reach needs turn_radius: it shortens the turning path")
        self.turn_reach = bool(turn_reach)
        if turn_radius is not None and not (np.isfinite(turn_radius) and turn_radius > 0):
            raise ValueError(
                f"turn_radius must be a finite number > 0 or None, got {turn_radius!r}"
            )
        self.turn_radius = None if turn_radius is None else float(turn_radius)
        self.frame = check_frame(frame)
        if not (np.isfinite(bearing_weight) and bearing_weight >= 0):
            raise ValueError(f"bearing_weight must be a finite number >= 0, got {bearing_weight!r}")
        self.bearing_weight = float(bearing_weight)
        if not (np.isfinite(time_cost) and time_cost >= 0):
            raise ValueError(f"time_cost must be a finite number >= 0, got {time_cost!r}")
        self.time_cost = float(time_cost)
        if goal_bearing is not None and not 0.0 < goal_bearing <= np.pi:
            raise ValueError(f"goal_bearing must be in (0, pi] rad or None, got {goal_bearing!r}")
        self.goal_bearing = None if goal_bearing is None else float(goal_bearing)
        lo, hi = positive_range("goal_distance", goal_distance)
        if not success_radius > 0:
            raise ValueError("success_radius must be positive")
        self.goal_distance = (lo, hi)
        self.success_radius = float(success_radius)
        self.progress_weight = float(progress_weight)
        self.success_bonus = float(success_bonus)
        self.goal = np.zeros(3)
        self._prev = 0.0
        self._prev_bearing = 0.0

    def distance(self, state: SnakeState) -> float:
        """Horizontal distance from the head tip to the goal (m)."""
        return float(np.linalg.norm((self.goal - state.head)[:2]))

    def progress_distance(self, state: SnakeState) -> float:
        """The distance (m) the progress term closes.

        :meth:`distance`, or with ``turn_radius`` the turning path's length from the centre of
        mass along the body axis (:func:`snake_env.steering.turning_distance`), to within
        ``success_radius`` of the goal with ``turn_reach``.
        """
        if self.turn_radius is None:
            return self.distance(state)
        reach = self.success_radius if self.turn_reach else 0.0
        return turning_distance(body_axis(state), state.com, self.goal, self.turn_radius, reach)

    def bearing(self, state: SnakeState) -> float:
        """Bearing (rad) from the body axis to the goal, seen from the centre of mass."""
        return bearing(body_axis(state), state.com, self.goal)

    def reset(self, np_random: np.random.Generator, state: SnakeState) -> None:
        """Place the goal at a seeded distance and bearing from the head."""
        super().reset(np_random, state)
        d = np_random.uniform(*self.goal_distance)
        if self.goal_bearing is None:
            bearing = np_random.uniform(-np.pi, np.pi)
        else:
            axis = float(np.arctan2(self.heading[1], self.heading[0]))
            bearing = axis + np_random.uniform(-self.goal_bearing, self.goal_bearing)
        self.goal = np.array(
            [state.head[0] + d * np.cos(bearing), state.head[1] + d * np.sin(bearing), 0.0]
        )
        self._prev = self.progress_distance(state)
        self._prev_bearing = abs(self.bearing(state))

    def observation(self, state: SnakeState) -> ArrayF:
        """The goal vector (m) in the observation frame (``frame``)."""
        return observed(state, self.frame, self.goal[None, :])[0]

    def mirror_signs(self) -> ArrayF:
        """The goal's lateral component changes sign (either frame)."""
        return MIRROR_VECTOR.copy()

    def reward(self, state: SnakeState) -> tuple[float, dict]:
        """Progress, bearing, success, time and energy terms."""
        d = self.distance(state)
        p = self.progress_distance(state)
        b = abs(self.bearing(state))
        terms = {
            "reward_progress": self.progress_weight * (self._prev - p) / state.dt,
            "reward_bearing": self.bearing_weight * (self._prev_bearing - b) / state.dt,
            "reward_success": self.success_bonus if d < self.success_radius else 0.0,
            "reward_time": -self.time_cost,
            "reward_energy": -self.energy_weight * state.power,
        }
        self._prev = p
        self._prev_bearing = b
        return float(sum(terms.values())), terms

    def is_success(self, state: SnakeState) -> bool:
        """The head is within ``success_radius`` of the goal."""
        return self.distance(state) < self.success_radius

    def info(self, state: SnakeState) -> dict:
        """``distance_to_goal`` (m) and ``is_success``."""
        return {"distance_to_goal": self.distance(state), "is_success": self.is_success(state)}

    def steering_target(self, state: SnakeState) -> ArrayF:
        """The goal (x, y)."""
        return self.goal[:2].copy()

    def markers(self) -> list[Marker]:
        """The goal: a red disc of ``success_radius`` and a pole above it."""
        xy = (float(self.goal[0]), float(self.goal[1]))
        return [
            Marker("disc", xy, self.success_radius, 0.004, (0.85, 0.1, 0.1, 0.6)),
            Marker("pole", xy, 0.008, 0.25, (0.85, 0.1, 0.1, 1.0)),
        ]


class PathTask(Task):
    """Follow a seeded planar path (lines, arcs, S-bends) from the centre of mass at reset.

    The path (:func:`snake_env.paths.random_path`) starts at the COM and leaves along the body
    axis; its length is drawn from ``path_length`` body lengths. Progress ``p`` is the arc
    length of the COM's closest point on the path (searched within 1 body length of the last
    one), the lateral error ``e`` the horizontal distance to it.

    ``reward = progress_weight * g(e) * (p - p_prev) / dt - lateral_weight * e
    + success_bonus * [success] - energy_weight * power``, where the tracking gate ``g(e) = 1``,
    or with ``tracking_scale`` set ``exp(-(e / (tracking_scale * body_length))**2)``: progress
    then pays in full on the path and fades away from it. The episode ends when ``p`` is within
    ``success_tolerance`` body lengths of the path's end (arrival); it is a success when the COM
    also stayed inside the **corridor**, within ``corridor`` body lengths of the path, the whole
    way (v6; before, arriving was success, even 3 m off a 2-5 body-length path). The default
    half-width, half a body length, keeps the path under the body (which spans half a body
    length either side of its COM) the whole way, and is half the smallest arc radius a path
    turns with (1 body length).

    Observation: the next ``lookahead`` points of the path, ``spacing`` body lengths apart
    from the COM's projection on, as vectors from the head in the head frame (m; points past
    the end repeat the end), or with ``frame="body"`` from the COM in the body-axis frame.

    Args:
        energy_weight: weight of the mechanical power (per W).
        path_length: ``(low, high)`` range of the path length, body lengths.
        lookahead: path points in the observation.
        spacing: their spacing along the path, body lengths.
        progress_weight: weight of the progress rate (per m/s).
        lateral_weight: weight of the lateral error (per m).
        success_bonus: reward given once on success.
        success_tolerance: distance short of the end that counts as arrived, body lengths.
        corridor: the corridor's half-width round the path, body lengths (``inf``: arriving is
            success, the rule before v6 and of the v4 and v5 ids).
        frame: the observation's frame: ``"head"`` (the points from the head tip in the head
            frame, which swings with the gait) or ``"body"`` (from the centre of mass in the
            body-axis frame, :func:`body_frame`).
        end_off_corridor: also end the episode (terminated, not a success) as soon as the COM
            leaves the corridor, from where it can no longer succeed (for training: the
            steps a lost episode would wander are spent on new paths instead).
        tracking_scale: the tracking gate's width, body lengths (``None``: no gate, the
            progress term of v6). A gate pays for tracking without a negative per-step term,
            which, when the episode can end early (``end_off_corridor``), makes ending it pay.
    """

    name = "path"
    obs_bound = 20.0  # m
    ends_on_success = True
    #: How far ahead (body lengths) of the COM's projection :meth:`steering_target` looks.
    steering_lookahead = 0.75

    def __init__(
        self,
        energy_weight: float = 0.01,
        path_length: tuple[float, float] = (2.0, 5.0),
        lookahead: int = 8,
        spacing: float = 0.25,
        progress_weight: float = 1.0,
        lateral_weight: float = 1.0,
        success_bonus: float = 10.0,
        success_tolerance: float = 0.1,
        corridor: float = 0.5,
        frame: str = "head",
        end_off_corridor: bool = False,
        tracking_scale: float | None = None,
    ) -> None:
        super().__init__(energy_weight)
        self.frame = check_frame(frame)
        self.tracking_scale = (
            None if tracking_scale is None else positive("tracking_scale", tracking_scale)
        )
        lo, hi = positive_range("path_length", path_length)
        if int(lookahead) != lookahead or lookahead < 1:
            raise ValueError(f"lookahead must be an integer >= 1, got {lookahead!r}")
        positive("spacing", spacing)
        positive("success_tolerance", success_tolerance)
        if (
            isinstance(corridor, bool)
            or not isinstance(corridor, int | float | np.number)
            or not corridor > 0
        ):
            raise ValueError(f"corridor must be a positive number or inf, got {corridor!r}")
        self.corridor = float(corridor)
        if not isinstance(end_off_corridor, bool | np.bool_):
            raise ValueError(f"end_off_corridor must be True or False, got {end_off_corridor!r}")
        self.end_off_corridor = bool(end_off_corridor)
        self.path_length = (lo, hi)
        self.lookahead = int(lookahead)
        self.obs_dim = 3 * self.lookahead
        self.spacing = float(spacing)
        self.progress_weight = float(progress_weight)
        self.lateral_weight = float(lateral_weight)
        self.success_bonus = float(success_bonus)
        self.success_tolerance = float(success_tolerance)
        self.path: PlanarPath | None = None
        self._unit = 1.0
        self._progress = 0.0
        self._prev = 0.0
        self._error = 0.0
        self._max_error = 0.0

    def reset(self, np_random: np.random.Generator, state: SnakeState) -> None:
        """Draw the path from the COM along the body axis."""
        super().reset(np_random, state)
        unit = float(state.body_length) if np.isfinite(state.body_length) else 1.0
        self._unit = unit
        length = np_random.uniform(*self.path_length) * unit
        heading = float(np.arctan2(self.heading[1], self.heading[0]))
        self.path = random_path(np_random, state.com[:2], heading, length, unit)
        self._progress, self._error = self.path.project(state.com[:2], 0.0, unit)
        self._prev = self._progress
        self._max_error = self._error

    def _update(self, state: SnakeState) -> None:
        self._prev = self._progress
        self._progress, self._error = self.path.project(state.com[:2], self._progress, self._unit)
        self._max_error = max(self._max_error, self._error)

    def observation(self, state: SnakeState) -> ArrayF:
        """The next path points (m, on the ground) in the observation frame (``frame``)."""
        ahead = self._progress + self.spacing * self._unit * np.arange(1, self.lookahead + 1)
        xy = self.path.point_at(ahead)
        return observed(state, self.frame, np.column_stack([xy, np.zeros(len(xy))])).ravel()

    def mirror_signs(self) -> ArrayF:
        """Every path point's lateral component changes sign (either frame)."""
        return np.tile(MIRROR_VECTOR, self.lookahead)

    def reward(self, state: SnakeState) -> tuple[float, dict]:
        """Progress, lateral-error, success and energy terms (updates the projection)."""
        self._update(state)
        progress = self.progress_weight * (self._progress - self._prev) / state.dt
        if self.tracking_scale is not None:  # v6's term as it was, times the gate
            progress *= float(np.exp(-((self._error / (self.tracking_scale * self._unit)) ** 2)))
        terms = {
            "reward_progress": progress,
            "reward_lateral": -self.lateral_weight * self._error,
            "reward_success": self.success_bonus if self.is_success(state) else 0.0,
            "reward_energy": -self.energy_weight * state.power,
        }
        return float(sum(terms.values())), terms

    def arrived(self) -> bool:
        """The COM's projection is within ``success_tolerance`` body lengths of the end."""
        return self._progress >= self.path.length - self.success_tolerance * self._unit

    def in_corridor(self) -> bool:
        """The COM has stayed within ``corridor`` body lengths of the path so far."""
        return self._max_error <= self.corridor * self._unit

    def is_success(self, state: SnakeState) -> bool:
        """Arrived, and never left the corridor."""
        return self.arrived() and self.in_corridor()

    def terminated(self, state: SnakeState) -> bool:
        """On arrival, inside the corridor or not; with ``end_off_corridor`` also on leaving it."""
        return self.arrived() or (self.end_off_corridor and not self.in_corridor())

    def info(self, state: SnakeState) -> dict:
        """Lateral and largest lateral error (m), progress (0..1), corridor and success."""
        return {
            "lateral_error": self._error,
            "max_lateral_error": self._max_error,
            "path_progress": self._progress / self.path.length,
            "in_corridor": self.in_corridor(),
            "is_success": self.is_success(state),
        }

    def steering_target(self, state: SnakeState) -> ArrayF:
        """The path point :attr:`steering_lookahead` body lengths beyond the COM's projection."""
        return np.asarray(
            self.path.point_at(self._progress + self.steering_lookahead * self._unit), dtype=float
        )

    def markers(self) -> list[Marker]:
        """The path as a dotted line of small blue discs every 5 cm, a pole at its end."""
        n = max(2, int(self.path.length / 0.05) + 1)
        dots = self.path.point_at(np.linspace(0.0, self.path.length, n))
        blue = (0.1, 0.35, 0.85, 0.8)
        out = [Marker("disc", (float(x), float(y)), 0.012, 0.002, blue) for x, y in dots]
        end = self.path.point_at(self.path.length)
        out.append(Marker("pole", (float(end[0]), float(end[1])), 0.008, 0.25, blue))
        return out


class ClimbTask(Task):
    """Climb: raise the centre of mass (``SnakePole``: up a pole, with the ``helix`` family).

    ``reward = climb_weight * (z - z_prev) / dt - energy_weight * power`` with ``z`` the COM
    height; success (which ends the episode) once the COM is ``success_height`` above its
    height at reset. The observation is the vector from the head to the vertical axis to climb
    round, at the head's height, in the head frame (m): the terrain's landmark (the pole's axis
    for ``SnakePole``), else the COM's horizontal position at reset.

    Args:
        energy_weight: weight of the mechanical power (per W).
        climb_weight: weight of the climbing rate (per m/s).
        success_height: height gain that counts as success (m).
        success_bonus: reward given once on success.
    """

    name = "climb"
    obs_dim = 3
    obs_bound = 5.0  # m
    ends_on_success = True

    def __init__(
        self,
        energy_weight: float = 0.01,
        climb_weight: float = 1.0,
        success_height: float = 0.3,
        success_bonus: float = 10.0,
    ) -> None:
        super().__init__(energy_weight)
        self.success_height = positive("success_height", success_height)
        self.climb_weight = float(climb_weight)
        self.success_bonus = float(success_bonus)
        self.axis = np.zeros(2)
        self._landmark: ArrayF | None = None
        self._z0 = 0.0
        self._prev = 0.0

    def see_terrain(self, terrain: Any) -> None:
        """Aim for the terrain's landmark (the pole), if it has one."""
        self._landmark = terrain.landmark()

    def reset(self, np_random: np.random.Generator, state: SnakeState) -> None:
        """Remember the COM's height and the axis to climb round."""
        super().reset(np_random, state)
        landmark = self._landmark
        self.axis = state.com[:2].copy() if landmark is None else np.asarray(landmark, float)[:2]
        self._z0 = self._prev = float(state.com[2])

    def observation(self, state: SnakeState) -> ArrayF:
        """The coil's axis from the head, in the head frame (m)."""
        d = np.array([self.axis[0] - state.head[0], self.axis[1] - state.head[1], 0.0])
        return state.head_rotation.T @ d

    def reward(self, state: SnakeState) -> tuple[float, dict]:
        """Climbing, success and energy terms."""
        z = float(state.com[2])
        terms = {
            "reward_climb": self.climb_weight * (z - self._prev) / state.dt,
            "reward_success": self.success_bonus if self.is_success(state) else 0.0,
            "reward_energy": -self.energy_weight * state.power,
        }
        self._prev = z
        return float(sum(terms.values())), terms

    def is_success(self, state: SnakeState) -> bool:
        """The COM is ``success_height`` above its height at reset."""
        return float(state.com[2]) - self._z0 >= self.success_height

    def info(self, state: SnakeState) -> dict:
        """``climbed`` (m above the start, COM) and ``is_success``."""
        return {"climbed": float(state.com[2]) - self._z0, "is_success": self.is_success(state)}


class UphillTask(Task):
    """Go uphill: the COM's travel up the terrain's incline (``SnakeSlope``).

    ``SnakeSlope`` starts at a seeded heading, so the gait has to find the way up.
    ``reward = uphill_weight * v_up - energy_weight * power`` with ``v_up`` the COM's travel
    along the terrain's uphill direction over the step / dt
    (:meth:`snake_env.terrain.Terrain.uphill`: slope, stairs); it is also
    ``info["forward_velocity"]`` (the task's heading is uphill, not the body axis). The
    observation is the uphill direction in the body-axis frame (:func:`body_frame`), so the
    policy sees where up is whatever the start heading. A terrain that does not rise is an
    error at reset.

    Args:
        energy_weight: weight of the mechanical power (per W).
        uphill_weight: weight of the uphill velocity (per m/s).
    """

    name = "uphill"
    obs_dim = 3
    obs_bound = 1.0

    def __init__(self, energy_weight: float = 0.01, uphill_weight: float = 1.0) -> None:
        super().__init__(energy_weight)
        self.uphill_weight = float(uphill_weight)
        self._uphill: ArrayF | None = None

    def see_terrain(self, terrain: Any) -> None:
        """Take the terrain's uphill direction."""
        up = terrain.uphill()
        if up is None:
            raise ValueError(
                f"task 'uphill' needs a terrain that rises (slope with angle != 0, stairs), "
                f"not {terrain.name!r}"
            )
        self._uphill = np.asarray(up, dtype=float)

    def reset(self, np_random: np.random.Generator, state: SnakeState) -> None:
        """The heading is uphill."""
        super().reset(np_random, state)
        self.heading = self._uphill.copy()

    def observation(self, state: SnakeState) -> ArrayF:
        """The uphill direction in the body-axis frame (unit, horizontal)."""
        return body_frame(state).T @ self.heading

    def reward(self, state: SnakeState) -> tuple[float, dict]:
        """Uphill and energy terms."""
        terms = {
            "reward_uphill": self.uphill_weight * self.forward_velocity(state),
            "reward_energy": -self.energy_weight * state.power,
        }
        return float(sum(terms.values())), terms


#: Tasks by name; add one with :func:`register_task`.
TASKS: dict[str, type[Task]] = {}

#: Gymnasium ids registered through :func:`register_task`, in order (``snake_env.ENV_IDS``).
REGISTERED_IDS: list[str] = []


def register_task(
    cls: type[Task],
    *,
    id: str | None = None,
    max_episode_steps: int | None = None,
    kwargs: dict | None = None,
    overwrite: bool = False,
) -> type[Task]:
    """Make a task available as ``task=cls.name`` and, with ``id``, as a Gymnasium id.

    The id's entry point is the one ``SnakeEnv`` with ``task=cls.name`` (plus ``kwargs``), so
    every env kwarg (shape, terrain, physics) works with every task. Register at import of
    your package and use ``gym.make("yourpackage:YourId-v0")``: the ``module:`` prefix imports
    the package (and so registers the task) in ``SubprocVecEnv`` workers too.

    Args:
        cls: a :class:`Task` subclass with a ``name``.
        id: Gymnasium id to register (e.g. ``"SnakeClimb-v0"``); None registers no id.
        max_episode_steps: the id's time limit (control steps).
        kwargs: default env kwargs of the id (besides ``task``).
        overwrite: replace a task already registered under that name.

    Returns:
        ``cls``.

    Raises:
        TypeError: ``cls`` is not a ``Task`` subclass.
        ValueError: the name is empty or taken, or the id is registered for something else.
    """
    from gymnasium.envs.registration import register, registry

    name = check_plugin(cls, Task, TASKS, overwrite)
    old = registry.get(id) if id is not None else None
    if old is not None and not overwrite:  # checked before anything is registered
        if old.kwargs.get("task") != name or old.entry_point != ENTRY_POINT:
            raise ValueError(f"env id {id!r} is already registered for something else")
    TASKS[name] = cls
    if id is not None:
        spec_kwargs = {**(kwargs or {}), "task": name}
        if old is None or overwrite:
            if old is not None:
                del registry[id]
            register(
                id=id,
                entry_point=ENTRY_POINT,
                kwargs=spec_kwargs,
                max_episode_steps=max_episode_steps,
            )
        if id not in REGISTERED_IDS:
            REGISTERED_IDS.append(id)
    return cls


#: Entry point of every registered id.
ENTRY_POINT = "snake_env.env:SnakeEnv"


def resolve_task(task: str) -> type[Task]:
    """The task class for a registered name or an import path ``"module:ClassName"``.

    Raises:
        ValueError: one line naming what was not found and what is available.
    """
    return lookup(task, TASKS, Task, "task")


register_task(ForwardTask)
register_task(GoalTask)
register_task(PathTask)
register_task(ClimbTask)
