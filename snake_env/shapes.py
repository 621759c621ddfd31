"""Shape families: normalized action vector -> physical shape parameters -> 3-D curve.

Pure numpy, no PyBullet. Every curve is expressed in the snake's **shape frame**: origin at the
head, x along the body at the head (pointing from the head towards the tail), z up. Arc length
runs from the head (``s = 0``) to the tail.

A family maps the normalized vector ``u in [-1, 1]^k`` linearly onto the documented bounds of
its ``k`` parameters (:meth:`ShapeFamily.from_normalized`), and builds a batched curve from
physical parameters (:meth:`ShapeFamily.curve`). Families with a gait **phase** (travelling
waves, rolling) expose its rate; the env integrates the phase, so a constant action is a
periodic gait. Every family returns a curve longer than the snake it is built for
(``EXTENSION`` times its length, or a straight tail for Bezier curves) so that the chain always
fits; :func:`tests.test_shapes` checks it over random parameters.

Adding a family (from any package): subclass :class:`ShapeFamily`, implement its two hooks
:meth:`~ShapeFamily.make_params` and :meth:`~ShapeFamily.build_curve`, then call
:func:`register_shape` (or pass ``shape="package.module:ClassName"``: no registration needed).
The optional hook :meth:`~ShapeFamily.starting_gait` says where a scripted search starts.
A family with ``has_phase`` names its temporal frequency ``"frequency"`` (Hz), and a
travelling wave its waves per body ``"waves"``: the base class derives ``phase_rate`` and
``wave_speed`` from them.

==============  ==========================================================================
family          parameters (physical units, bounds)
==============  ==========================================================================
serpenoid       amplitude [0.1, 1.0] rad, waves per body [0.5, 2.0], turn (curvature offset
                times length) [-1.5, 1.5] rad, frequency [-1.5, 1.5] Hz
sidewinding     horizontal amplitude [0.1, 1.0] rad, vertical amplitude [0.0, 0.6] rad, waves
                per body [0.5, 2.0], vertical phase offset [-pi, pi] rad, (``turn=True``: turn
                as serpenoid's [-1.5, 1.5] rad,) frequency [-1.5, 1.5] Hz
rolling         arc bend (total turning angle of the C) [0.5, 3.0] rad, roll frequency
                [-1.5, 1.5] Hz (v4; v3: [-1, 1], below the fastest roll, see
                ``benchmarks/results/rolling_limit.json``)
bezier          ``degree`` control points P_1..P_n relative to the head, each offset from the
                straight rest position (i / n * 1.2 L, 0, 0) by [-0.25, 0.25] L in x,
                [-0.4, 0.4] L in y, [-0.15, 0.15] L in z; travelling (default): frequency
                [-1.5, 1.5] Hz, the Bezier is one period of a curve periodic in arc length
helix           radius of the centre line [max(0.05, 0.55 L / M), max(0.25, 3 x that)] m (a
                segment is a chord of the coil), rise per turn [0, 0.3] m, roll frequency
                [-1, 1] Hz (drives theta_x0); the coil's axis is vertical
modes           ``n_yaw`` + ``n_pitch`` modal weights, curvature
                kappa(s) = sum_i a_i cos(i pi (s - c) / L), |a_i| <= 1.2 M / (L n);
                travelling (default): frequency [-1.5, 1.5] Hz, ``c`` advances 2 L per cycle
==============  ==========================================================================

Each family names the physics rate the env defaults to for it (:attr:`ShapeFamily.physics_hz`,
:func:`default_physics_hz`): 240 Hz, but rolling 1920 Hz (its direction of travel), the rates at
which their gaits are converged on the spring ground (v7, issue 29).

The serpenoid follows Hirose: the heading along the body is
``theta(s) = amplitude * cos(2 pi K s / L - phase) + turn * s / L``, i.e. curvature
``kappa(s) = -amplitude * b * sin(b s - phase) + turn / L`` with ``b = 2 pi K / L``. A positive
frequency advances the phase, so the wave travels from head to tail and the snake moves head
first.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from snake_env._kernels import parallel_transport
from snake_env.curves import BezierCurve, Curve, HelixCurve, IntegratedCurve
from snake_env.plugins import check_plugin, lookup

ArrayF = np.ndarray

#: Curvature-defined curves are built this many times longer than the snake. 1.5 was too short:
#: a 2- or 3-segment snake on a strong serpenoid (amplitude ~1 rad, turn +-1.5 rad) uses more
#: than 1.5 body lengths of curve for its first-crossing chords; 2.0 fits every case tested.
EXTENSION = 2.0

#: The physics rate (Hz) the env defaults to for a family that does not name its own
#: (:attr:`ShapeFamily.physics_hz`), and for the joint-space baseline (v7; v6: 480 Hz).
DEFAULT_PHYSICS_HZ = 240.0


@dataclass(frozen=True)
class Param:
    """One physical shape parameter with its bounds and unit."""

    name: str
    low: float
    high: float
    unit: str
    doc: str = ""


class ShapeFamily:
    """Base class of a family of curves with ``k`` bounded parameters.

    Args:
        n_segments: segments of the snake the curves are meant for (sets curvature bounds).
        length: body length of that snake in metres.
    """

    name: str = ""
    has_phase: bool = False
    #: True when the phase drives the free roll angle theta_x0 instead of the curve
    phase_drives_roll: bool = False
    #: The env's default ``physics_hz`` for this family: the rate at which its gaits are
    #: converged (``python -m benchmarks.physics.convergence``: within 5 % of step speed and
    #: net travel, 5 deg of direction, 10 % of power, against 8x the rate). A family whose
    #: body rolls about its own axis, or whose gaits turn slowly, may need a finer step than
    #: :data:`DEFAULT_PHYSICS_HZ`; a plugin family sets its own after checking it.
    physics_hz: float = DEFAULT_PHYSICS_HZ

    def __init__(self, n_segments: int, length: float) -> None:
        if n_segments < 2:
            raise ValueError("a snake needs at least 2 segments")
        if not length > 0:
            raise ValueError("length must be positive")
        self.n_segments = int(n_segments)
        self.length = float(length)
        self._use_params(self.make_params())
        self._index = {p.name: i for i, p in enumerate(self.params)}

    def mirror(self) -> tuple[tuple[str, ...], float] | None:
        """The family's left-right mirror symmetry, or ``None`` when it has none (default).

        Reflecting a curve of the family in the vertical plane through its head's axis (yaw
        curvature negated, pitch kept) gives another curve of the family when the parameters
        named here change sign and the gait phase advances by the returned shift (rad, ``0``
        or ``pi``). Every named parameter's range must be symmetric about 0, so the sign flips
        on the normalized action too. A mirror-symmetric policy
        (:mod:`agents.mirror`, config key ``mirror``) is built on it.
        """
        return None

    def mirror_signs(self) -> tuple[ArrayF, float] | None:
        """:meth:`mirror` as signs (+-1) on the normalized action, with the phase shift.

        Returns:
            ``(signs, shift)``, or ``None`` when the family declares no mirror.

        Raises:
            ValueError: a named parameter's range is not symmetric about 0, or the shift is
                neither 0 nor pi (the phase's sin and cos then neither keep nor flip).
        """
        mirror = self.mirror()
        if mirror is None:
            return None
        names, shift = mirror
        if not (np.isclose(shift, 0.0) or np.isclose(shift, np.pi)):
            raise ValueError(f"a mirror's phase shift must be 0 or pi, got {shift!r}")
        signs = np.ones(self.dim)
        for name in names:
            i = self._index[name]
            if not np.isclose(self._low[i], -self._high[i]):
                raise ValueError(f"parameter {name!r}'s range is not symmetric about 0")
            signs[i] = -1.0
        return signs, float(shift)

    @property
    def steering(self) -> str | None:
        """The parameter that turns the body, a positive value clockwise (seen from above).

        The scripted yardsticks' steering law and the env's ``residual`` actions
        (:mod:`snake_env.steering`) set it from the bearing to a target. Default: ``"turn"``
        when the family has a parameter of that name, else ``None`` (no steering handle); a
        family whose turning parameter has another name overrides this.
        """
        return "turn" if "turn" in self._index else None

    def _use_params(self, params: tuple[Param, ...]) -> None:
        """Make ``params`` the family's parameters, with the bound arrays the mapping uses."""
        self.params: tuple[Param, ...] = tuple(params)
        self._low = np.array([p.low for p in self.params])
        self._high = np.array([p.high for p in self.params])

    def make_params(self) -> tuple[Param, ...]:  # pragma: no cover - abstract
        """Hook: the family's parameters, in action order, with bounds and units.

        Called once by ``__init__`` (after ``n_segments`` and ``length`` are set), so bounds
        may depend on the snake. A family with ``has_phase`` names its temporal frequency
        ``"frequency"`` (Hz); a travelling wave names its waves per body length ``"waves"``.
        """
        raise NotImplementedError

    def set_bounds(self, bounds: Mapping[str, Sequence[float]]) -> None:
        """Give the named parameters other bounds: ``{"frequency": (-2.5, 2.5)}``.

        The action box still maps linearly onto the bounds (``-1`` to ``low``, ``1`` to
        ``high``), so a wider range gives the same action resolution over more values; a normalized
        action (a policy's, a tuned gait's ``tuned_action``) means other parameters afterwards.
        The env's ``shape_kwargs={"bounds": {...}}`` calls this after the family is built.

        Args:
            bounds: ``{parameter name: (low, high)}``, finite, ``low < high``.

        Raises:
            ValueError: an unknown name or bad bounds (one line naming the parameters).
        """
        if not isinstance(bounds, Mapping):
            raise ValueError(f"{self.name} bounds must map parameter names to (low, high)")
        params = list(self.params)
        for name, pair in bounds.items():
            if name not in self._index:
                known = ", ".join(p.name for p in self.params)
                raise ValueError(f"{self.name} has no parameter {name!r} (it has {known})")
            try:
                low, high = (float(v) for v in pair)
            except (TypeError, ValueError):
                raise ValueError(
                    f"{self.name} bounds of {name!r} must be two numbers (low, high), got {pair!r}"
                ) from None
            if not (np.isfinite(low) and np.isfinite(high) and low < high):
                raise ValueError(
                    f"{self.name} bounds of {name!r} must be finite with low < high, "
                    f"got ({low}, {high})"
                )
            params[self._index[name]] = replace(params[self._index[name]], low=low, high=high)
        self._use_params(tuple(params))

    @property
    def dim(self) -> int:
        """Number of shape parameters (the action dimension)."""
        return len(self.params)

    def from_normalized(self, u: ArrayF) -> ArrayF:
        """Map ``u in [-1, 1]^k`` (``(k,)`` or ``(B, k)``, clipped) to physical parameters."""
        u = np.clip(np.asarray(u, dtype=float), -1.0, 1.0)
        if u.shape[-1] != self.dim:
            raise ValueError(f"{self.name} takes {self.dim} parameters, got {u.shape[-1]}")
        return self._low + 0.5 * (u + 1.0) * (self._high - self._low)

    def to_normalized(self, params: ArrayF) -> ArrayF:
        """Inverse of :meth:`from_normalized`."""
        p = np.asarray(params, dtype=float)
        return 2.0 * (p - self._low) / (self._high - self._low) - 1.0

    def curve(self, params: ArrayF, phase: ArrayF | float = 0.0) -> Curve:
        """Build the batched curve for physical ``params`` ``(k,)`` or ``(B, k)`` at ``phase``."""
        p = np.asarray(params, dtype=float)
        if p.ndim == 1:
            p = p[None]
        ph = np.asarray(phase, dtype=float)
        ph = np.full(p.shape[0], float(ph)) if ph.ndim == 0 else np.broadcast_to(ph, p.shape[:1])
        if p.shape[1] != self.dim:
            raise ValueError(f"{self.name} takes {self.dim} parameters, got {p.shape[1]}")
        return self.build_curve(p, ph)

    def build_curve(self, p: ArrayF, phase: ArrayF) -> Curve:  # pragma: no cover - abstract
        """Hook: the batched curve for physical parameters and phases.

        Args:
            p: physical parameters ``(B, k)``, inside the bounds of :meth:`make_params`.
            phase: gait phase per batch entry ``(B,)`` in rad (zeros without ``has_phase``).

        Returns:
            A :class:`~snake_env.curves.Curve` of batch ``B`` in the shape frame (head at the
            origin, body along +x, z up), at least as long as the snake; curvature-defined
            families build it with ``self.integrated_curve(omega, B)``, ``omega(s)`` returning the
            bending rates ``(B, len(s), 3)`` (about y: pitch, about z: yaw).
        """
        raise NotImplementedError

    def starting_gait(self) -> ArrayF:
        """Hook (optional): a normalized constant action that already moves the snake.

        ``snake baseline`` starts its search here (config ``baseline.x0: family``, the
        default). The base class returns the centre of the action box (zeros), which is a gait
        for the wave families (a small frequency already moves them); a family whose centre is
        a frozen body -- straight, with no wave to speed up, so a search started there sees no
        change to follow -- returns a travelling wave instead.

        Returns:
            ``(k,)`` values in ``[-1, 1]``.
        """
        return np.zeros(self.dim)

    def _column(self, params: ArrayF, name: str) -> ArrayF:
        """The physical parameter ``name`` of ``params`` ``(k,)`` or ``(B, k)``, as ``(B,)``."""
        return np.atleast_2d(params)[:, self._index[name]]

    def phase_rate(self, params: ArrayF) -> ArrayF:
        """Phase advance in rad/s: ``2 pi frequency`` (0 for families without a phase).

        For ``rolling`` the phase is the roll angle theta_x0.
        """
        if not self.has_phase:
            return np.zeros(np.atleast_2d(params).shape[0])
        return 2.0 * np.pi * self._column(params, "frequency")

    def wave_speed(self, params: ArrayF) -> ArrayF:
        """Speed of the travelling wave along the body in m/s (NaN when there is none).

        For the wave families: ``frequency * length / waves``; positive travels head to tail.
        """
        if "waves" not in self._index or "frequency" not in self._index:
            return np.full(np.atleast_2d(params).shape[0], np.nan)
        return self._column(params, "frequency") * self.length / self._column(params, "waves")

    def integrated_curve(self, omega: Callable[[ArrayF], ArrayF], batch: int) -> IntegratedCurve:
        """A curve ``EXTENSION`` body lengths long from rates ``omega(s) -> (batch, len(s), 3)``."""
        return IntegratedCurve(omega, EXTENSION * self.length, batch_size=batch)


def bishop_bending(
    points: ArrayF, tangents: ArrayF, accelerations: ArrayF
) -> tuple[ArrayF, ArrayF]:
    """Arc length and body-frame bending rates of sampled curves (rotation-minimizing frame).

    Args:
        points: ``p`` at ``m`` parameter samples, ``(B, m, 3)``.
        tangents: ``p'`` at the samples.
        accelerations: ``p''`` at the samples.

    Returns:
        ``s`` ``(B, m)`` (chord-length arc length from the first sample) and ``omega``
        ``(B, m, 3)`` with the rates about the frame's y and z axes (x is the tangent), in the
        convention of :class:`~snake_env.curves.IntegratedCurve`: a curve rebuilt from them
        starts along +x with the frame's y the first sample's y axis made normal to the
        tangent. The frame is carried from sample to sample by the rotation that takes one
        tangent to the next (no twist).
    """
    speed = np.linalg.norm(tangents, axis=-1)
    unit = tangents / speed[..., None]
    # curvature vector k = (p'' - (p'' . T) T) / |p'|^2
    along = np.sum(accelerations * unit, axis=-1, keepdims=True)
    k = (accelerations - along * unit) / (speed**2)[..., None]
    ds = np.linalg.norm(np.diff(points, axis=1), axis=-1)
    s = np.concatenate([np.zeros((points.shape[0], 1)), np.cumsum(ds, axis=1)], axis=1)
    B, m, _ = points.shape
    first = np.array([0.0, 1.0, 0.0]) - unit[:, 0, 1:2] * unit[:, 0]
    bad = np.linalg.norm(first, axis=-1) < 1e-6
    first[bad] = np.array([0.0, 0.0, 1.0]) - unit[bad, 0, 2:3] * unit[bad, 0]
    first /= np.linalg.norm(first, axis=-1, keepdims=True)
    y = np.empty((B, m, 3))
    parallel_transport(np.ascontiguousarray(unit), first, y)
    z = np.cross(unit, y)
    omega = np.zeros((B, m, 3))
    omega[..., 2] = np.sum(k * y, axis=-1)  # turning towards +y is a rotation about +z
    omega[..., 1] = -np.sum(k * z, axis=-1)  # turning towards +z is a rotation about -y
    return s, omega


class Serpenoid(ShapeFamily):
    """Hirose's planar serpenoid (lateral undulation) with a turning offset."""

    name = "serpenoid"
    has_phase = True

    def make_params(self) -> tuple[Param, ...]:
        """Parameters of the family, with bounds (see the module table)."""
        return (
            Param("amplitude", 0.1, 1.0, "rad", "heading-angle amplitude (winding angle)"),
            Param("waves", 0.5, 2.0, "1", "waves per body length"),
            Param("turn", -1.5, 1.5, "rad", "curvature offset times body length (turning)"),
            Param("frequency", -1.5, 1.5, "Hz", "temporal frequency; > 0 travels head to tail"),
        )

    def build_curve(self, p: ArrayF, phase: ArrayF) -> Curve:
        """The batched curve for parameters ``p`` ``(B, k)`` at ``phase`` ``(B,)``."""
        amp, waves, turn = p[:, 0:1], p[:, 1:2], p[:, 2:3]
        b = 2.0 * np.pi * waves / self.length
        ph = phase[:, None]
        length = self.length

        def omega(s: ArrayF) -> ArrayF:
            kz = -amp * b * np.sin(b * s - ph) + turn / length
            out = np.zeros((p.shape[0], s.size, 3))
            out[..., 2] = kz
            return out

        return self.integrated_curve(omega, p.shape[0])

    def mirror(self) -> tuple[tuple[str, ...], float]:
        """The turn changes sign and the phase advances by pi (``-sin(x) = sin(x + pi)``)."""
        return ("turn",), float(np.pi)


class Sidewinding(ShapeFamily):
    """Horizontal and vertical serpenoid bending waves with a phase offset (3-D).

    Args:
        n_segments: segments of the snake.
        length: body length (m).
        turn: add serpenoid's steering term, a constant yaw curvature ``turn / L`` (parameter
            ``turn``, [-1.5, 1.5] rad, before ``frequency``). Off by default: the family's
            action is then the five parameters of the table. Without it a sidewinding policy
            can hold its direction of travel only by modulating the waves from step to step
            (``benchmarks/gaits/sidewinding_frequency.py``).
    """

    name = "sidewinding"
    has_phase = True

    def __init__(self, n_segments: int, length: float, turn: bool = False) -> None:
        self.turn = bool(turn)
        super().__init__(n_segments, length)

    def make_params(self) -> tuple[Param, ...]:
        """Parameters of the family, with bounds (see the module table)."""
        steer = (Param("turn", -1.5, 1.5, "rad", "yaw curvature offset times body length"),)
        return (
            Param("amplitude_h", 0.1, 1.0, "rad", "horizontal (yaw) heading amplitude"),
            Param("amplitude_v", 0.0, 0.6, "rad", "vertical (pitch) amplitude"),
            Param("waves", 0.5, 2.0, "1", "waves per body length"),
            Param("offset", -np.pi, np.pi, "rad", "phase of the vertical wave vs the horizontal"),
            *(steer if self.turn else ()),
            Param("frequency", -1.5, 1.5, "Hz", "temporal frequency; > 0 travels head to tail"),
        )

    def build_curve(self, p: ArrayF, phase: ArrayF) -> Curve:
        """The batched curve for parameters ``p`` ``(B, k)`` at ``phase`` ``(B,)``."""
        ah, av, waves, off = p[:, 0:1], p[:, 1:2], p[:, 2:3], p[:, 3:4]
        bias = p[:, 4:5] / self.length if self.turn else 0.0
        b = 2.0 * np.pi * waves / self.length
        ph = phase[:, None]

        def omega(s: ArrayF) -> ArrayF:
            out = np.zeros((p.shape[0], s.size, 3))
            out[..., 2] = -ah * b * np.sin(b * s - ph) + bias
            out[..., 1] = -av * b * np.sin(b * s - ph + off)
            return out

        return self.integrated_curve(omega, p.shape[0])


class Rolling(ShapeFamily):
    """A constant-curvature arc (C shape); the phase is the free roll angle theta_x0."""

    name = "rolling"
    has_phase = True
    phase_drives_roll = True
    #: its direction of travel converges slowly (v7, issue 29): the scripted gait's is -98 /
    #: -85 / -79 / -76 deg at 240 / 480 / 960 / 1920 Hz against -73 at 15360 Hz, on the spring
    #: ground as on PyBullet's rigid plane
    physics_hz = 1920.0

    def make_params(self) -> tuple[Param, ...]:
        """Parameters of the family, with bounds (see the module table)."""
        return (
            Param("bend", 0.5, 3.0, "rad", "total turning angle of the arc over the body"),
            Param("frequency", -1.5, 1.5, "Hz", "roll frequency (theta_x0 rate / 2 pi)"),
        )

    def build_curve(self, p: ArrayF, phase: ArrayF) -> Curve:
        """The batched curve for parameters ``p`` ``(B, k)`` at ``phase`` ``(B,)``."""
        kappa = p[:, 0:1] / self.length

        def omega(s: ArrayF) -> ArrayF:
            out = np.zeros((p.shape[0], s.size, 3))
            out[..., 2] = kappa
            return out

        return self.integrated_curve(omega, p.shape[0])


class Bezier(ShapeFamily):
    """Bezier control points relative to the head (degree configurable).

    **Travelling** (default): the Bezier curve is one period of a curve periodic in arc
    length: its bending rates (curvature in a rotation-minimizing frame, capped at 1.2 rad
    per segment as in ``modes``) are repeated every ``S`` metres (``S`` the Bezier's arc
    length) and the body sits on a window that slides along it by ``S`` per cycle of
    ``frequency`` (Hz, last parameter), so every point of the body follows the path of the
    head and a constant action is a gait. **Static**
    (``travelling=False``): the body is fitted to the Bezier curve itself (a constant action
    is a frozen shape).

    Args:
        n_segments: segments of the snake.
        length: body length (m).
        degree: Bezier degree ``n``; the action has ``3 n`` entries (P_0 is the head), plus
            the frequency when travelling.
        travelling: the travelling form (see above).
    """

    name = "bezier"
    #: Parameter samples of the Bezier from which the travelling form's bending rates come.
    SAMPLES = 129

    def __init__(
        self, n_segments: int, length: float, degree: int = 4, travelling: bool = True
    ) -> None:
        if degree < 1:
            raise ValueError("degree must be >= 1")
        self.degree = int(degree)
        self.travelling = bool(travelling)
        self.has_phase = self.travelling
        self._cache: tuple[bytes, tuple[ArrayF, ArrayF]] | None = None
        super().__init__(n_segments, length)

    def make_params(self) -> tuple[Param, ...]:
        """Parameters of the family, with bounds (see the module table)."""
        out = []
        half = np.array([0.25, 0.4, 0.15]) * self.length
        for i in range(1, self.degree + 1):
            rest = np.array([1.2 * self.length * i / self.degree, 0.0, 0.0])
            for k, axis in enumerate("xyz"):
                out.append(
                    Param(f"p{i}{axis}", rest[k] - half[k], rest[k] + half[k], "m", "control")
                )
        if self.travelling:
            out.append(Param("frequency", -1.5, 1.5, "Hz", "cycles of the period per second"))
        return tuple(out)

    def starting_gait(self) -> ArrayF:
        """Travelling: an S of odd control points offset +-0.6 sideways at 0.6 Hz (else zeros).

        ``P_i`` moves ``0.6 * sin(i pi / 2)`` of its lateral bound (``+, 0, -, 0, ...``): for an
        even degree the end tangent is parallel to the start's, so the repeated pattern does
        not turn (degree 4, 8 segments: 0.21 BL/s). The centre is a straight, frozen body.
        """
        u = np.zeros(self.dim)
        if self.travelling:
            for i in range(1, self.degree + 1):
                u[3 * (i - 1) + 1] = round(0.6 * np.sin(i * np.pi / 2.0), 12)
            u[self._index["frequency"]] = 0.4
        return u

    def _bezier(self, p: ArrayF) -> BezierCurve:
        cps = np.zeros((p.shape[0], self.degree + 1, 3))
        cps[:, 1:] = p[:, : 3 * self.degree].reshape(p.shape[0], self.degree, 3)
        # a degenerate end tangent (last two points equal) cannot be extended: nudge along x
        d = cps[:, -1] - cps[:, -2]
        bad = np.linalg.norm(d, axis=-1) < 1e-9 * self.length
        cps[bad, -1, 0] += 1e-6 * self.length
        return BezierCurve(cps, extend=self.length)

    def period(self, params: ArrayF) -> ArrayF:
        """Arc length of the Bezier curve (m), the travelling form's period, ``(B,)``."""
        bez = self._bezier(np.atleast_2d(np.asarray(params, dtype=float)))
        s, _ = self._bending(bez)
        return s[:, -1]

    def _bending(self, bez: BezierCurve) -> tuple[ArrayF, ArrayF]:
        """Arc length and capped bending rates of the Bezier curves (cached for the last)."""
        key = bez.control_points.tobytes()
        if self._cache is not None and self._cache[0] == key:
            return self._cache[1]
        t = np.broadcast_to(np.linspace(0.0, 1.0, self.SAMPLES), (bez.batch_size, self.SAMPLES))
        pts, der, acc = bez._eval_d2(np.ascontiguousarray(t))
        arc, rates = bishop_bending(pts, der, acc)
        # a cusp of the Bezier has unbounded curvature: cap the bend at 1.2 rad per segment,
        # the modes family's bound (the joints cannot follow more)
        kmax = 1.2 * self.n_segments / self.length
        mag = np.linalg.norm(rates, axis=-1, keepdims=True)
        rates = rates * np.minimum(1.0, kmax / np.maximum(mag, 1e-12))
        self._cache = (key, (arc, rates))
        return arc, rates

    def wave_speed(self, params: ArrayF) -> ArrayF:
        """Travelling: ``frequency * period`` (m/s; > 0 head to tail); static: NaN."""
        if not self.travelling:
            return super().wave_speed(params)
        return self._column(params, "frequency") * self.period(params)

    def build_curve(self, p: ArrayF, phase: ArrayF) -> Curve:
        """The batched curve for parameters ``p`` ``(B, k)`` at ``phase`` ``(B,)``."""
        bez = self._bezier(p)
        if not self.travelling:
            return bez
        arc, rates = self._bending(bez)
        period = arc[:, -1:]
        shift = (phase[:, None] / (2.0 * np.pi)) * period
        B = p.shape[0]

        def omega(s: ArrayF) -> ArrayF:
            out = np.zeros((B, s.size, 3))
            local = np.mod(s[None, :] - shift, period)  # the pattern moves towards the tail
            for b in range(B):
                out[b, :, 1] = np.interp(local[b], arc[b], rates[b, :, 1])
                out[b, :, 2] = np.interp(local[b], arc[b], rates[b, :, 2])
            return out

        return self.integrated_curve(omega, B)


class Modes(ShapeFamily):
    """Curvature as a weighted sum of mode shapes along arc length (Chirikjian-Burdick).

    ``kappa_z(s) = sum_i a_i cos(i pi (s - c) / L)`` (yaw) and ``kappa_y(s) = sum_j c_j
    cos(j pi (s - c) / L)`` (pitch), ``i = 0 .. n_yaw - 1``, ``j = 0 .. n_pitch - 1``. Two
    body-frame bending rates are the twist-free (Bishop) form of curvature and torsion. Bounds
    keep the bend per segment below 1.2 rad.

    **Travelling** (default): the modes are periodic in arc length (period ``2 L``) and the
    shift ``c = 2 L phase / 2 pi`` advances by ``2 L`` per cycle of ``frequency`` (Hz, last
    parameter): the pattern travels from head to tail and the body follows the path of the
    head, so a constant action is a gait. **Static** (``travelling=False``): ``c = 0``, a
    constant action is a frozen shape.

    Args:
        n_segments: segments of the snake.
        length: body length (m).
        n_yaw: number of yaw modes.
        n_pitch: number of pitch modes.
        travelling: the travelling form (see above).
    """

    name = "modes"

    def __init__(
        self,
        n_segments: int,
        length: float,
        n_yaw: int = 3,
        n_pitch: int = 2,
        travelling: bool = True,
    ) -> None:
        if n_yaw < 1 or n_pitch < 0:
            raise ValueError("need n_yaw >= 1 and n_pitch >= 0")
        self.n_yaw, self.n_pitch = int(n_yaw), int(n_pitch)
        self.travelling = bool(travelling)
        self.has_phase = self.travelling
        super().__init__(n_segments, length)

    @property
    def steering(self) -> str:
        """``"yaw0"``, the constant yaw curvature: a positive one turns the body clockwise.

        Measured on the committed scripted gait (reset seed 0, 5 s): ``yaw0`` at +0.3 / -0.3
        (normalized) turned the body axis by -119 / +127 deg, at 0 by +3 deg.
        """
        return "yaw0"

    def make_params(self) -> tuple[Param, ...]:
        """Parameters of the family, with bounds (see the module table)."""
        kmax = 1.2 * self.n_segments / self.length
        out = [
            Param(f"yaw{i}", -kmax / self.n_yaw, kmax / self.n_yaw, "rad/m", f"cos({i} pi s/L)")
            for i in range(self.n_yaw)
        ]
        if self.n_pitch:
            out += [
                Param(
                    f"pitch{j}",
                    -kmax / self.n_pitch,
                    kmax / self.n_pitch,
                    "rad/m",
                    f"cos({j} pi s/L)",
                )
                for j in range(self.n_pitch)
            ]
        if self.travelling:
            out.append(Param("frequency", -1.5, 1.5, "Hz", "cycles of the 2 L period per second"))
        return tuple(out)

    def starting_gait(self) -> ArrayF:
        """Travelling: one yaw wave per body (mode 2, or the highest) at 0.8, 0.75 Hz (else zeros).

        On 8 segments this constant action moves at 0.63 BL/s; the centre of the box is a
        straight, frozen body.
        """
        u = np.zeros(self.dim)
        if self.travelling:
            u[min(2, self.n_yaw - 1)] = 0.8
            u[self._index["frequency"]] = 0.5
        return u

    def wave_speed(self, params: ArrayF) -> ArrayF:
        """Travelling: ``frequency * 2 L`` (m/s; > 0 head to tail); static: NaN."""
        if not self.travelling:
            return super().wave_speed(params)
        return self._column(params, "frequency") * 2.0 * self.length

    def build_curve(self, p: ArrayF, phase: ArrayF) -> Curve:
        """The batched curve for parameters ``p`` ``(B, k)`` at ``phase`` ``(B,)``."""
        ny, npitch = self.n_yaw, self.n_pitch
        a, c = p[:, :ny], p[:, ny : ny + npitch]
        length = self.length
        shift = (phase / np.pi * length)[:, None, None] if self.travelling else 0.0

        def modal(weights: ArrayF, arg: ArrayF) -> ArrayF:
            # sum_i w_i cos(i arg): weights (B, n), arg (B or 1, 1, m) -> (B, m)
            basis = np.cos(np.arange(weights.shape[1])[None, :, None] * arg)
            return np.sum(weights[:, :, None] * basis, axis=1)

        def omega(s: ArrayF) -> ArrayF:
            out = np.zeros((p.shape[0], s.size, 3))
            arg = np.pi * (s[None, None, :] - shift) / length
            out[..., 2] = modal(a, arg)
            if npitch:
                out[..., 1] = modal(c, arg)
            return out

        return self.integrated_curve(omega, p.shape[0])

    def mirror(self) -> tuple[tuple[str, ...], float]:
        """Every yaw mode changes sign; the pitch modes, the frequency and the phase stay."""
        return tuple(f"yaw{i}" for i in range(self.n_yaw)), 0.0


class Helix(ShapeFamily):
    """A coil of constant radius and pitch (``HelixCurve``); the phase rolls the body.

    Made for climbing a pole: the coil's axis is vertical (the curve is built that way in the
    shape frame), so a body wound round a pole grips it when the commanded radius is smaller
    than the pole's plus the body's, and rolling the body about its own axis (the phase
    drives the roll angle theta_x0, as for ``rolling``) screws the coil along the pole.
    """

    name = "helix"
    has_phase = True
    phase_drives_roll = True

    #: The smallest coil radius as a multiple of the segment length: a segment is a chord of
    #: the coil, so it cannot be longer than the coil's diameter (10 % margin).
    MIN_RADIUS_PER_SEGMENT = 0.55

    def make_params(self) -> tuple[Param, ...]:
        """Parameters of the family, with bounds (see the module table)."""
        low = max(0.05, self.MIN_RADIUS_PER_SEGMENT * self.length / self.n_segments)
        return (
            Param("radius", low, max(0.25, 3.0 * low), "m", "radius of the body's centre line"),
            Param("pitch", 0.0, 0.3, "m", "rise per turn"),
            Param("frequency", -1.0, 1.0, "Hz", "roll frequency (theta_x0 rate / 2 pi)"),
        )

    def build_curve(self, p: ArrayF, phase: ArrayF) -> Curve:
        """Helices of radius ``p[:, 0]`` rising ``p[:, 1]`` per turn."""
        return HelixCurve(p[:, 0], p[:, 1] / (2.0 * np.pi), EXTENSION * self.length)


#: Curve families by name (``joint``, the direct joint-space baseline, is handled by the env).
#: Add one with :func:`register_shape`.
FAMILIES: dict[str, type[ShapeFamily]] = {}

#: Names the curve families cannot take (``joint`` is the env's joint-space baseline).
RESERVED_NAMES = frozenset({"joint"})


def register_shape(cls: type[ShapeFamily], *, overwrite: bool = False) -> type[ShapeFamily]:
    """Make a shape family available as ``shape=cls.name`` everywhere (env, CLI, configs).

    Usable as a class decorator. For a family that must also work in processes that never
    import the module registering it (``SubprocVecEnv`` workers started by spawn), pass
    ``shape="package.module:ClassName"`` instead: the env imports it by itself.

    Args:
        cls: a subclass of :class:`ShapeFamily` with a ``name`` and the two hooks
            :meth:`~ShapeFamily.make_params` and :meth:`~ShapeFamily.build_curve`.
        overwrite: replace a family already registered under that name.

    Returns:
        ``cls``.

    Raises:
        TypeError: ``cls`` is not a ``ShapeFamily`` subclass.
        ValueError: the name is empty, reserved, or taken (without ``overwrite``).
    """
    name = check_plugin(cls, ShapeFamily, FAMILIES, overwrite)
    if name in RESERVED_NAMES:
        raise ValueError(f"shape name {name!r} is reserved (the joint-space baseline)")
    FAMILIES[name] = cls
    return cls


for _cls in (Serpenoid, Sidewinding, Rolling, Bezier, Modes, Helix):
    register_shape(_cls)


def resolve_family(shape: str) -> type[ShapeFamily]:
    """The family class for a registered name or an import path ``"module:ClassName"``.

    Raises:
        ValueError: one line naming what was not found and what is available.
    """
    return lookup(shape, FAMILIES, ShapeFamily, "shape")


def default_physics_hz(shape: str, rates: Mapping[str, float] | None = None) -> float:
    """The env's default physics rate (Hz) for ``shape``: its family's ``physics_hz``.

    ``"joint"`` (the joint-space baseline) gets :data:`DEFAULT_PHYSICS_HZ`.

    Args:
        shape: a family name or import path, or ``"joint"``.
        rates: a rate per family name instead of the families' own, with a ``"default"``
            entry for the others (how an earlier version's ids keep that version's rates).

    Raises:
        ValueError: ``shape`` is not a family, or its rate is not a positive number, or
            ``rates`` has no ``"default"``.
    """
    if rates is not None:
        if "default" not in rates:
            raise ValueError(f"physics_hz as a mapping needs a 'default' entry, got {rates!r}")
        hz = rates.get(shape, rates["default"])
    elif shape in RESERVED_NAMES:
        return DEFAULT_PHYSICS_HZ
    else:
        hz = getattr(resolve_family(shape), "physics_hz", DEFAULT_PHYSICS_HZ)
    if isinstance(hz, bool) or not isinstance(hz, (int, float)) or not np.isfinite(hz) or hz <= 0:
        raise ValueError(f"shape {shape!r}: physics_hz must be a positive number, got {hz!r}")
    return float(hz)


def make_family(
    name: str,
    n_segments: int,
    length: float,
    bounds: Mapping[str, Sequence[float]] | None = None,
    **kwargs,
) -> ShapeFamily:
    """Instantiate the family ``name`` (registered or ``"module:Class"``) for a snake.

    Args:
        name: A registered family or an import path ``"module:ClassName"``.
        n_segments: Segments of the snake.
        length: Its body length (m).
        bounds: Other bounds for some parameters (:meth:`ShapeFamily.set_bounds`); any family,
            a plugin's too, takes them.
        **kwargs: The family's own options (Bezier ``degree``, modes ``n_yaw``, ...).
    """
    family = resolve_family(name)(n_segments, length, **kwargs)
    if bounds:
        family.set_bounds(bounds)
    return family
