"""Action -> joint targets: shape primitives (through the discretizer) or joints directly.

Data flows one way: ``action in [-1, 1]^k`` -> shape parameters (``ShapeFamily``) -> curve ->
``discretize`` -> joint targets, which :class:`TargetInterpolator` turns into smooth,
speed-limited set points for every physics substep. No PyBullet here.

Fallback (documented in the env): when a curve cannot be fitted (``CurveTooShortError``) the
previous valid targets are kept and the step reports ``info["fit_failed"] = True``; joint angles
beyond the limits are clipped to them and counted in ``info["limit_clipped"]``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from snake_env._kernels import speed_limited_blend, speed_limited_hermite
from snake_env.discretization import CurveTooShortError, Fit, discretize
from snake_env.plugins import LiveNames
from snake_env.shapes import FAMILIES, ShapeFamily, make_family

ArrayF = np.ndarray

#: Phase step (rad) of the finite difference that gives the joints' velocity along a gait.
PHASE_STEP = 1e-4

#: Shape names accepted by the env: every registered family (``register_shape``) and
#: ``"joint"``, the joint-space baseline. A live view: it follows the registry. ``shape=``
#: also accepts an import path ``"package.module:ClassName"`` of an unregistered family.
SHAPES: Sequence[str] = LiveNames(lambda: (*FAMILIES, "joint"))


class Controller:
    """Turns a normalized action into joint targets for ``n_joints = 2 (M - 1)`` joints."""

    name: str = ""
    action_dim: int = 0
    has_phase: bool = False
    #: Joint velocity (rad/s) along the gait at the last targets, or None (reach them at rest).
    target_rate: ArrayF | None = None

    def reset(self, phase: float) -> ArrayF:
        """Start an episode at gait ``phase``; return the initial joint targets."""
        raise NotImplementedError

    def step(self, action: ArrayF, dt: float) -> tuple[ArrayF, dict]:
        """Targets at the end of a control step of ``dt`` seconds, and info entries."""
        raise NotImplementedError

    @property
    def phase(self) -> float:
        """Current gait phase in rad (0 for controllers without one)."""
        return 0.0

    def wave_speed(self) -> float:
        """Speed of the commanded body wave (m/s), NaN when there is none."""
        return float("nan")

    def base_tilt(self) -> tuple[float, float]:
        """Pitch and roll ``(theta_y0, theta_x0)`` of the head in the shape's own frame.

        The head placed with this tilt (and any yaw) sets the shape's vertical along the
        world's. ``(0, 0)`` when the targets are not fitted to a curve.
        """
        return 0.0, 0.0


class JointController(Controller):
    """The action is the joint targets, scaled to the joint limits (the baseline)."""

    name = "joint"

    def __init__(self, joint_limits: tuple[ArrayF, ArrayF]) -> None:
        self.lo, self.hi = (np.asarray(x, dtype=float) for x in joint_limits)
        self.action_dim = self.lo.size

    def reset(self, phase: float) -> ArrayF:
        """Start straight: all targets 0."""
        return np.zeros(self.action_dim)

    def step(self, action: ArrayF, dt: float) -> tuple[ArrayF, dict]:
        """Scale ``action in [-1, 1]`` linearly onto the joint limits."""
        u = np.clip(action, -1.0, 1.0)
        return self.lo + 0.5 * (u + 1.0) * (self.hi - self.lo), {
            "fit_failed": False,
            "limit_clipped": 0,
        }


class ShapeController(Controller):
    """Shape-primitive control: the action is a family's normalized parameter vector.

    Args:
        family: the shape family (built for this snake's length and segment count).
        link_lengths: the chain's ``L_1..L_{N-1}``.
        joint_limits: ``(lower, upper)`` of the ``2 (M - 1)`` physical joints.
        theta_x0: roll objective for families whose phase does not drive the roll.
        gait_rate: compute :attr:`target_rate` (one more fit per step); off when the set
            points do not use it (``"smoothstep"``).
    """

    def __init__(
        self,
        family: ShapeFamily,
        link_lengths: ArrayF,
        joint_limits: tuple[ArrayF, ArrayF],
        theta_x0: float | str = "upright",
        gait_rate: bool = True,
    ) -> None:
        self.family = family
        self.gait_rate = bool(gait_rate)
        self.name = family.name
        self.action_dim = family.dim
        self.has_phase = family.has_phase
        self.link_lengths = np.asarray(link_lengths, dtype=float)
        lo, hi = joint_limits
        big = np.array([np.inf])
        self._limits = (np.concatenate([-big, lo, -big]), np.concatenate([big, hi, big]))
        self.theta_x0 = theta_x0
        self._phase = 0.0
        self._fit: Fit | None = None
        self._targets = np.zeros(len(lo))
        self._params = family.from_normalized(np.zeros(family.dim))
        self.target_rate = None

    @property
    def phase(self) -> float:
        """Gait phase in rad (the roll angle theta_x0 for ``rolling``)."""
        return self._phase

    def wave_speed(self) -> float:
        """Body-wave speed of the last fitted parameters (m/s; NaN without a wave)."""
        return float(self.family.wave_speed(self._params)[0])

    def base_tilt(self) -> tuple[float, float]:
        """``(theta_y0, theta_x0)`` of the last fit (see :meth:`Controller.base_tilt`)."""
        if self._fit is None:
            return 0.0, 0.0
        _, pitch, roll = self._fit.base_angles
        return float(pitch), float(roll)

    def _fit_targets(self, params: ArrayF) -> tuple[ArrayF | None, int, str]:
        if self.family.phase_drives_roll:
            curve, roll = self.family.curve(params, 0.0), self._phase
        else:
            curve, roll = self.family.curve(params, self._phase), self.theta_x0
        try:
            fit = discretize(
                curve,
                self.link_lengths,
                theta_x0=roll,
                joint_limits=self._limits,
                clip=True,
                warm_start=self._fit,
            )
        except CurveTooShortError as err:
            return None, 0, str(err)
        self._fit = fit
        return fit.joint_angles[1:-1], int(fit.limit_violations.sum()), ""

    def _gait_rate(self, params: ArrayF, targets: ArrayF) -> ArrayF | None:
        """Joint velocity along the gait at ``targets``: ``d targets / d phase * phase rate``.

        A forward difference over a phase step of ``PHASE_STEP`` rad (one more fit, warm
        started from the current one); None without a phase, at zero frequency or when
        ``gait_rate`` is off.
        """
        if not (self.has_phase and self.gait_rate):
            return None
        rate = float(self.family.phase_rate(params)[0])
        if rate == 0.0:
            return None
        phase, fit = self._phase, self._fit
        self._phase = phase + PHASE_STEP
        ahead, _, _ = self._fit_targets(params)
        self._phase, self._fit = phase, fit
        if ahead is None:
            return None
        return (ahead - targets) * (rate / PHASE_STEP)

    def reset(self, phase: float) -> ArrayF:
        """Start at ``phase`` with the family's neutral shape (all normalized params 0)."""
        self._phase = float(phase) if self.has_phase else 0.0
        self._fit = None
        self._params = self.family.from_normalized(np.zeros(self.action_dim))
        targets, _, err = self._fit_targets(self._params)
        if targets is None:  # pragma: no cover - the neutral shape of every family fits
            raise RuntimeError(f"{self.name}: the neutral shape does not fit: {err}")
        self._targets = targets
        self.target_rate = self._gait_rate(self._params, targets)
        return targets.copy()

    def step(self, action: ArrayF, dt: float) -> tuple[ArrayF, dict]:
        """Advance the phase by ``dt``, fit the new curve, fall back to the last targets."""
        params = self.family.from_normalized(action)
        if self.has_phase:
            rate = float(self.family.phase_rate(params)[0])
            self._phase = float((self._phase + rate * dt) % (2.0 * np.pi))
        targets, clipped, err = self._fit_targets(params)
        failed = targets is None
        if not failed:
            self._targets = targets
            self._params = params
            self.target_rate = self._gait_rate(params, targets)
        info = {"fit_failed": failed, "limit_clipped": clipped}
        if failed:
            info["fit_error"] = err
        return self._targets.copy(), info


def make_controller(
    shape: str,
    n_segments: int,
    body_length: float,
    link_lengths: ArrayF,
    joint_limits: tuple[ArrayF, ArrayF],
    shape_kwargs: dict | None = None,
    gait_rate: bool = True,
) -> Controller:
    """Build the controller for ``shape`` (one of :data:`SHAPES` or ``"module:ClassName"``).

    ``gait_rate``: shape controllers report the joints' velocity along the gait
    (:attr:`Controller.target_rate`), which only ``"continuous"`` set points use.
    """
    if shape == "joint":
        if shape_kwargs:
            raise ValueError(f"shape 'joint' takes no shape_kwargs, got {sorted(shape_kwargs)}")
        return JointController(joint_limits)
    family = make_family(shape, n_segments, body_length, **(shape_kwargs or {}))
    return ShapeController(family, link_lengths, joint_limits, gait_rate=gait_rate)


#: Set-point profiles between control knots (the env's ``setpoints`` argument).
SETPOINTS = ("continuous", "smoothstep")


class TargetInterpolator:
    """Smooth, speed-limited set points between two control targets.

    ``"smoothstep"``: over the ``n`` substeps of one control step the set point follows the
    blend ``3 s^2 - 2 s^3`` from the previous target to the new one, with zero set-point
    velocity at both ends (a travelling wave is commanded as a stop at every knot).

    ``"continuous"``: a cubic Hermite segment from the previous knot and its rate to the new
    knot and the rate the controller gives for it (``Controller.target_rate``: the joints'
    velocity along the gait at the knot), so the set point and its velocity are continuous
    across knots. A knot without a rate (families without a phase, the joint baseline) is
    reached at rest, which is the smoothstep blend.

    Either way no joint's set point moves faster than ``max_speed``.
    """

    def __init__(
        self, n_substeps: int, substep_dt: float, max_speed: float, mode: str = "smoothstep"
    ) -> None:
        if mode not in SETPOINTS:
            raise ValueError(f"unknown setpoints {mode!r}; choose from {SETPOINTS}")
        s = np.arange(1, n_substeps + 1) / n_substeps
        self.blend = 3 * s**2 - 2 * s**3
        self.mode = mode
        self.max_speed = float(max_speed)
        self.max_step = max_speed * substep_dt
        self.substep_dt = float(substep_dt)
        self.period = n_substeps * self.substep_dt
        self.current: ArrayF | None = None
        self.rate: ArrayF | None = None

    def reset(self, targets: ArrayF, rate: ArrayF | None = None) -> None:
        """Set the set point to ``targets`` (and its rate, default 0) at episode start."""
        self.current = np.asarray(targets, dtype=float).copy()
        self.rate = np.zeros_like(self.current) if rate is None else self._limit(rate)

    def _limit(self, rate: ArrayF) -> ArrayF:
        return np.clip(np.asarray(rate, dtype=float), -self.max_speed, self.max_speed)

    def plan(self, targets: ArrayF, target_rate: ArrayF | None = None) -> tuple[ArrayF, ArrayF]:
        """Set points ``(n, n_joints)`` for the substeps towards ``targets``, and their rates.

        ``target_rate`` (rad/s) is the knot's velocity, used by ``"continuous"`` only (None:
        reach the knot at rest). The rate of substep ``i`` is ``(c_i - c_{i-1}) / substep_dt``
        (rad/s), the set point's mean velocity over that substep: the actuator's feed-forward.

        Smoothstep: each joint's blend is monotone, so the speed-limited follower ``c_i =
        c_{i-1} + clip(p_i - c_{i-1}, +-m)`` has the closed form ``c_i = i m + min_{j <= i}
        (d_j - j m)`` in the direction of travel (``d`` the distance covered by the blend), one
        cumulative minimum instead of a loop.
        """
        start = self.current
        goal = np.asarray(targets, dtype=float)
        out = np.empty((self.blend.size, start.size))
        if self.mode == "continuous":
            end_rate = np.zeros_like(goal) if target_rate is None else self._limit(target_rate)
            speed_limited_hermite(start, self.rate, goal, end_rate, self.period, self.max_step, out)
            self.rate = end_rate
        else:
            speed_limited_blend(start, goal, self.blend, self.max_step, out)
        rates = np.diff(out, axis=0, prepend=start[None])
        rates *= 1.0 / self.substep_dt
        self.current = out[-1].copy()
        return out, rates
