"""Continuous 3-D curves that the discretizer fits a snake to (numpy + numba kernels, no PyBullet).

A curve is a vectorized callable. Every curve class here carries a leading *batch* dimension
``B`` so that many curves of one kind can be evaluated in one numpy call (vector envs):

* ``curve(t)`` with ``t`` of shape ``(m,)`` on a curve of ``batch_size == 1`` returns ``(m, 3)``;
* ``curve(t)`` with ``t`` of shape ``(B, m)`` returns ``(B, m, 3)``;
* ``curve.derivative(t)`` has the same shapes and returns dp/dt;
* ``curve.t_span`` is the parameter interval ``(t_a, t_b)``;
* ``curve.arclength`` is ``True`` when ``t`` is arc length (then ``|dp/dt| == 1``);
* ``curve[b]`` is the ``b``-th curve of a batch as a curve of batch size 1.

Two kinds of curve exist:

``BezierCurve``
    Bernstein-polynomial curve over ``t in [0, 1]``, optionally continued past ``t = 1`` by a
    straight tail along the end tangent (so it is long enough for any chain).

``IntegratedCurve``
    A curve defined by its *body-frame bending rates* ``omega(s) = (kappa_x, kappa_y, kappa_z)``
    along arc length ``s`` (``kappa_z`` bends in the local x-y plane, ``kappa_y`` out of it,
    ``kappa_x`` twists the frame, i.e. torsion). The frame obeys ``dR/ds = R [omega]x`` with
    ``R(0) = I`` and ``p' = R e_x``. It is integrated on a uniform grid of ``n_steps`` steps
    with a fourth-order Magnus method on half steps (two-point Gauss-Legendre), positions by
    composite Simpson, and evaluated between the nodes by quintic Hermite interpolation of
    ``p``, ``p'`` and ``p'' = R (omega x e_x)``. A planar curve (no rates about x and y) takes a
    shortcut: the rotations commute, so the heading is a running sum.

    **Accuracy** (tested in ``tests/test_curves.py``): with the default ``n_steps = 64`` and
    bending rates whose product with the curve length stays below 20 rad, every point is within
    ``1e-6`` of the curve length of the exact curve (closed-form arc and helix, and a 16x finer
    integration); it is ~3e-7 at 20 rad. The error is that of the node positions (Simpson) and
    falls as ``n_steps**-4`` (i.e. as ``(rate * length / n_steps)**4``); the interpolation adds
    ``O(h^6)``. (The cubic interpolation used before needed ``n_steps = 128`` for the same
    bound.)

Internally the Bezier and integrated curves evaluate points, first and second derivatives
together (``_eval_both`` / ``_eval_d2`` on ``(B, m)`` parameter arrays) for the discretizer.
The integration and the evaluations are compiled loops (:mod:`snake_env._kernels`): a shape is
rebuilt every env step, and as numpy calls they cost more than the physics of a short snake.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import lru_cache
from math import comb

import numpy as np

from snake_env import _kernels

ArrayF = np.ndarray

if hasattr(np, "vecdot"):
    _vecdot = np.vecdot
else:  # numpy < 2.0

    def _vecdot(a: ArrayF, b: ArrayF) -> ArrayF:
        return np.einsum("...i,...i->...", a, b)


__all__ = [
    "BezierCurve",
    "Curve",
    "FunctionCurve",
    "IntegratedCurve",
    "as_curve",
]


class Curve:
    """Base class of the batched curves (see the module docstring for the call conventions)."""

    t_span: tuple[float, float]
    arclength: bool = False
    batch_size: int = 1

    def _eval(self, t: ArrayF) -> ArrayF:  # pragma: no cover - abstract
        raise NotImplementedError

    def _deriv(self, t: ArrayF) -> ArrayF:  # pragma: no cover - abstract
        raise NotImplementedError

    def _take(self, b: int) -> Curve:  # pragma: no cover - abstract
        raise NotImplementedError

    def _eval_both(self, t: ArrayF) -> tuple[ArrayF, ArrayF]:
        """Points and tangents of a ``(B, m)`` parameter array in one call."""
        return self._eval(t), self._deriv(t)

    def _shape_in(self, t: ArrayF) -> tuple[ArrayF, bool]:
        t = np.asarray(t, dtype=float)
        if t.ndim == 1:
            if self.batch_size != 1:
                raise ValueError(
                    f"a batch of {self.batch_size} curves needs t of shape (B, m), got {t.shape}"
                )
            return t[None, :], True
        if t.ndim == 2 and t.shape[0] == self.batch_size:
            return t, False
        raise ValueError(f"t must have shape (m,) or ({self.batch_size}, m), got {t.shape}")

    def __call__(self, t: ArrayF) -> ArrayF:
        """Points p(t): ``(m,) -> (m, 3)`` or ``(B, m) -> (B, m, 3)``."""
        t2, single = self._shape_in(t)
        out = self._eval(t2)
        return out[0] if single else out

    def derivative(self, t: ArrayF) -> ArrayF:
        """Tangent dp/dt with the same shapes as :meth:`__call__`."""
        t2, single = self._shape_in(t)
        out = self._deriv(t2)
        return out[0] if single else out

    def __len__(self) -> int:
        return self.batch_size

    def __getitem__(self, b: int) -> Curve:
        if not -self.batch_size <= b < self.batch_size:
            raise IndexError(b)
        return self._take(b % self.batch_size)


# ----------------------------------------------------------------------------------------------
# Bezier
# ----------------------------------------------------------------------------------------------
class _SecondOrderCurve(Curve):
    """A curve that computes points, tangents and second derivatives in one pass."""

    def _eval_d2(self, t: ArrayF) -> tuple[ArrayF, ArrayF, ArrayF]:  # pragma: no cover
        raise NotImplementedError

    def _eval(self, t: ArrayF) -> ArrayF:
        return self._eval_both(t)[0]

    def _deriv(self, t: ArrayF) -> ArrayF:
        return self._eval_both(t)[1]

    def _eval_both(self, t: ArrayF) -> tuple[ArrayF, ArrayF]:
        return self._eval_d2(t)[:2]


@lru_cache(maxsize=32)
def _bernstein_to_power(n: int) -> ArrayF:
    """``(n + 1, n + 1)`` matrix taking Bernstein control points to monomial coefficients."""
    conv = np.zeros((n + 1, n + 1))
    for k in range(n + 1):
        for i in range(k + 1):
            conv[k, i] = comb(n, k) * comb(k, i) * (-1.0) ** (k - i)
    conv.flags.writeable = False
    return conv


class BezierCurve(_SecondOrderCurve):
    """Bezier curve of any degree, batched.

    Args:
        control_points: ``(n + 1, 3)`` or ``(B, n + 1, 3)`` control points (degree ``n >= 1``).
        extend: arc length of a straight tail added past ``t = 1`` along the end tangent. The
            parameter then runs over ``[0, 1 + extend / |p'(1)|]`` (per curve, the largest of the
            batch is used as the common span and shorter tails simply run further).

    Points and derivatives come from Horner's rule on a cached ``(n + 1, 9)`` power-form
    coefficient matrix per curve (p, p' and p''). Before ``t = 0`` the
    curve stays at ``p(0)``; past ``t = 1`` it stays at ``p(1)`` without a tail and runs
    along the tail with one.
    """

    def __init__(self, control_points: ArrayF, extend: float = 0.0) -> None:
        cp = np.asarray(control_points, dtype=float)
        if cp.ndim == 2:
            cp = cp[None]
        if cp.ndim != 3 or cp.shape[2] != 3 or cp.shape[1] < 2:
            raise ValueError(f"control points must be (n+1, 3) or (B, n+1, 3), got {cp.shape}")
        if not np.all(np.isfinite(cp)):
            raise ValueError("control points must be finite")
        if extend < 0:
            raise ValueError("extend must be >= 0")
        self.control_points = cp
        self.batch_size = cp.shape[0]
        self.degree = cp.shape[1] - 1
        n = self.degree
        self._dcp = n * (cp[:, 1:] - cp[:, :-1])  # derivative control points
        coef, dcoef = self._power_basis()
        # power-form coefficients of p (columns 0-2), p' (3-5) and p'' (6-8), for Horner
        both = np.zeros((self.batch_size, n + 1, 9))
        both[:, :, :3] = coef
        both[:, :-1, 3:6] = dcoef
        both[:, :-2, 6:] = dcoef[:, 1:] * np.arange(1, n)[None, :, None]
        self._both = both
        self.extend = float(extend)
        end_speed = np.linalg.norm(self._dcp[:, -1], axis=-1)
        self._end_point = cp[:, -1]
        self._end_tangent = np.ascontiguousarray(self._dcp[:, -1])
        if extend > 0:
            if np.any(end_speed <= 1e-12):
                raise ValueError("cannot extend a Bezier curve whose end tangent is zero")
            t_b = 1.0 + float(np.max(extend / end_speed))
        else:
            t_b = 1.0
        self.t_span = (0.0, t_b)

    def _power_basis(self) -> tuple[ArrayF, ArrayF]:
        """Monomial coefficients of p and p': p(t) = sum_k a_k t^k."""
        n = self.degree
        a = np.einsum("ki,bij->bkj", _bernstein_to_power(n), self.control_points)
        da = a[:, 1:] * np.arange(1, n + 1)[None, :, None]
        return a, da

    def _eval_d2(self, t: ArrayF) -> tuple[ArrayF, ArrayF, ArrayF]:
        """Points, first and second derivatives of a ``(B, m)`` parameter array."""
        t = np.asarray(t, dtype=float)
        out = np.empty((*t.shape, 9))
        _kernels.bezier_eval_d2(self._both, t, self.extend > 0, self._end_tangent, out)
        return out[..., :3], out[..., 3:6], out[..., 6:]

    def _take(self, b: int) -> BezierCurve:
        return BezierCurve(self.control_points[b], extend=self.extend)


# ----------------------------------------------------------------------------------------------
# Helices
# ----------------------------------------------------------------------------------------------
class HelixCurve(_SecondOrderCurve):
    """Circular helices about the vertical through ``(0, radius, 0)``, batched, by arc length.

    ``p(s) = (R sin(w s), R (1 - cos(w s)), c w s)`` with ``w = 1 / sqrt(R^2 + c^2)``: it starts
    at the origin heading along +x and climbs by ``2 pi c`` per turn (``c < 0`` descends).

    Args:
        radius: ``R`` (m), ``(B,)`` or a number, > 0.
        lead: ``c`` (m per radian of turn), same shape.
        length: arc length of the curve (m).
    """

    arclength = True

    def __init__(self, radius: ArrayF | float, lead: ArrayF | float, length: float) -> None:
        r = np.atleast_1d(np.asarray(radius, dtype=float))
        c = np.broadcast_to(np.asarray(lead, dtype=float), r.shape).copy()
        if not (np.all(r > 0) and np.all(np.isfinite(c)) and length > 0):
            raise ValueError("a helix needs radius > 0, a finite lead and length > 0")
        self.radius, self.lead, self.length = r, c, float(length)
        self.batch_size = r.size
        self._w = 1.0 / np.sqrt(r**2 + c**2)
        self.t_span = (0.0, self.length)

    def _eval_d2(self, t: ArrayF) -> tuple[ArrayF, ArrayF, ArrayF]:
        r, c, w = (x[:, None] for x in (self.radius, self.lead, self._w))
        a = w * np.asarray(t, dtype=float)
        sin, cos = np.sin(a), np.cos(a)
        p = np.stack([r * sin, r * (1.0 - cos), c * a], axis=-1)
        dp = np.stack([r * w * cos, r * w * sin, np.broadcast_to(c * w, a.shape)], axis=-1)
        d2p = np.stack([-r * w**2 * sin, r * w**2 * cos, np.zeros_like(a)], axis=-1)
        return p, dp, d2p

    def _take(self, b: int) -> HelixCurve:
        return HelixCurve(self.radius[b], self.lead[b], self.length)


# ----------------------------------------------------------------------------------------------
# Curves defined by body-frame bending rates
# ----------------------------------------------------------------------------------------------
@lru_cache(maxsize=64)
def _sample_nodes(n_steps: int, length: float) -> ArrayF:
    """Arc lengths where the bending rates are sampled.

    The two Gauss-Legendre points of each of the ``2 n`` half steps (first all left ones, then
    all right ones), then the ``n + 1`` grid nodes.
    """
    hh = 0.5 * length / n_steps
    starts = np.arange(2 * n_steps) * hh
    g = 0.5 - np.sqrt(3.0) / 6.0
    nodes = np.arange(n_steps + 1) * (2 * hh)
    out = np.concatenate([starts + g * hh, starts + (1.0 - g) * hh, nodes])
    out.flags.writeable = False
    return out


@lru_cache(maxsize=64)
def _hermite_basis(h: float) -> ArrayF:
    """Quintic Hermite basis ``(18, 6)`` on a step of length ``h``.

    Row ``3 r + q`` holds the coefficient of ``x^r`` of the ``q``-th derivative (p, p', p''
    in s) in terms of ``(p_0, t_0, g_0, p_1, t_1, g_1)`` (``t = p'``, ``g = p''``).
    """
    h2 = h * h
    pos = np.array(
        [
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, h, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.5 * h2, 0.0, 0.0, 0.0],
            [-10.0, -6.0 * h, -1.5 * h2, 10.0, -4.0 * h, 0.5 * h2],
            [15.0, 8.0 * h, 1.5 * h2, -15.0, 7.0 * h, -h2],
            [-6.0, -3.0 * h, -0.5 * h2, 6.0, -3.0 * h, 0.5 * h2],
        ]
    )
    r = np.arange(6.0)[:, None]
    der = np.zeros((6, 6))
    der[:5] = r[1:] * pos[1:] / h
    acc = np.zeros((6, 6))
    acc[:4] = r[2:] * (r[2:] - 1.0) * pos[2:] / h2
    # rows ordered (power, quantity) so that the product reshapes to (6, 9) without a copy
    out = np.stack([pos, der, acc], axis=1).reshape(18, 6)
    out.flags.writeable = False
    return out


class IntegratedCurve(_SecondOrderCurve):
    """Arc-length curve integrated from body-frame bending rates (batched).

    Args:
        omega: vectorized bending-rate function ``omega(s) -> (B, m, 3)`` for ``s`` of shape
            ``(m,)`` (rad/m; components about the local x, y and z axes).
        length: arc length of the curve (m); ``t_span = (0, length)``.
        batch_size: number of curves ``omega`` returns.
        n_steps: integration steps (accuracy: see the module docstring).

    When every rate about x and y is zero (a planar curve) the rotations commute and the heading
    is the running sum of the Magnus increments (no matrix products); the result is the same as
    the general path to rounding. Between the grid nodes, points and derivatives come from a
    quintic Hermite interpolant of the node positions, tangents and curvature vectors
    ``p'' = R (omega x e_x)``, whose per-step coefficients are cached. Outside ``[0, length]``
    the curve continues along its end tangents (so Newton iterates stay defined).
    """

    arclength = True

    def __init__(
        self,
        omega: Callable[[ArrayF], ArrayF],
        length: float,
        batch_size: int = 1,
        n_steps: int = 64,
    ) -> None:
        if not length > 0:
            raise ValueError("length must be positive")
        if n_steps < 2:
            raise ValueError("n_steps must be >= 2")
        self.batch_size = B = int(batch_size)
        self.length = float(length)
        self.t_span = (0.0, self.length)
        self.n_steps = n = int(n_steps)
        h = self.length / n
        self._h = h
        s = _sample_nodes(n, self.length)
        w = np.asarray(omega(s), dtype=float)
        if w.shape != (B, s.size, 3):
            raise ValueError(f"omega must return ({B}, m, 3), got {w.shape}")
        if not np.isfinite(w).all():
            raise ValueError("bending rates must be finite")
        self.planar = not w[..., :2].any()
        pos = np.empty((B, n + 1, 3))
        tan = np.empty((B, n + 1, 3))
        acc = np.empty((B, n + 1, 3))
        if self.planar:
            # Magnus on commuting rotations about z: heading increments are Gauss quadratures
            self._heading = np.empty((B, n + 1))
            wz = np.ascontiguousarray(w[..., 2])
            _kernels.integrate_planar(wz, n, h, pos, tan, acc, self._heading)
            self._rot = None
        else:
            self._heading = None
            self._rot = np.empty((B, n + 1, 3, 3))
            _kernels.integrate_spatial(w, n, h, pos, tan, acc, self._rot)
        self._pos = pos
        self._tan = tan
        self._coef = self._hermite(pos, tan, acc, h)

    @staticmethod
    def _hermite(pos: ArrayF, tan: ArrayF, acc: ArrayF, h: float) -> ArrayF:
        """Per-step coefficients ``(B * n, 6, 9)``: rows powers x^0..x^5, columns p, p', p''.

        On step ``i`` with ``x = s / h - i``, ``p = sum_r x^r C[r, :3]``,
        ``p' = sum_r x^r C[r, 3:6]`` and ``p'' = sum_r x^r C[r, 6:]``; ``C`` is the quintic
        Hermite basis applied to the end values of p, p' and p'' (one product for all steps).
        """
        B, n = pos.shape[0], pos.shape[1] - 1
        coef = np.empty((B * n, 6, 9))
        _kernels.hermite_coefficients(pos, tan, acc, _hermite_basis(h), coef)
        return coef

    @property
    def _frames(self) -> ArrayF:
        """Body frames at the grid nodes ``(B, n + 1, 3, 3)`` (built on first use if planar)."""
        if self._rot is None:
            c, s = np.cos(self._heading), np.sin(self._heading)
            rot = np.zeros((*self._heading.shape, 3, 3))
            rot[..., 0, 0], rot[..., 0, 1] = c, -s
            rot[..., 1, 0], rot[..., 1, 1] = s, c
            rot[..., 2, 2] = 1.0
            self._rot = rot
        return self._rot

    def _eval_d2(self, t: ArrayF) -> tuple[ArrayF, ArrayF, ArrayF]:
        """Points, first and second derivatives of a ``(B, m)`` parameter array."""
        t = np.asarray(t, dtype=float)
        out = np.empty((*t.shape, 9))
        _kernels.hermite_eval_d2(self._coef, t, self._h, self.n_steps, out)
        return out[..., :3], out[..., 3:6], out[..., 6:]

    def frame(self, s: ArrayF) -> ArrayF:
        """Body frames at the grid node nearest to each ``s`` (``(B, m, 3, 3)``)."""
        i = np.clip(np.rint(np.asarray(s) / self._h).astype(int), 0, self.n_steps)
        return self._frames[:, i]

    def _subset(self, rows) -> IntegratedCurve:
        """The curves ``rows`` (a slice or index array) of the batch, sharing no state."""
        new = object.__new__(IntegratedCurve)
        new.__dict__.update(self.__dict__)
        n = self.n_steps
        new._pos = self._pos[rows]
        new._tan = self._tan[rows]
        new.batch_size = new._pos.shape[0]
        new._coef = self._coef.reshape(self.batch_size, n, 6, 9)[rows].reshape(-1, 6, 9)
        new._heading = None if self._heading is None else self._heading[rows]
        new._rot = None if self._rot is None else self._rot[rows]
        return new

    def _take(self, b: int) -> IntegratedCurve:
        return self._subset(slice(b, b + 1))

    @classmethod
    def concatenate(cls, curves: Sequence[IntegratedCurve]) -> IntegratedCurve:
        """Stack curves of equal ``length`` and ``n_steps`` into one batch."""
        first = curves[0]
        if any(c.length != first.length or c.n_steps != first.n_steps for c in curves):
            raise ValueError("curves to concatenate need the same length and n_steps")
        new = object.__new__(cls)
        new.__dict__.update(first.__dict__)
        new._pos = np.concatenate([c._pos for c in curves])
        new._tan = np.concatenate([c._tan for c in curves])
        new._coef = np.concatenate([c._coef for c in curves])
        new.batch_size = new._pos.shape[0]
        new.planar = all(c.planar for c in curves)
        if new.planar:
            new._heading = np.concatenate([c._heading for c in curves])
            new._rot = None
        else:
            new._heading = None
            new._rot = np.concatenate([c._frames for c in curves])
        return new


# ----------------------------------------------------------------------------------------------
# Plain callables
# ----------------------------------------------------------------------------------------------
class FunctionCurve(Curve):
    """Wrap a user function ``f(t: (m,)) -> (m, 3)`` as a curve (batch size 1).

    The derivative is taken by central differences (relative step 1e-6 of the span) unless
    ``derivative`` is given.
    """

    def __init__(
        self,
        fn: Callable[[ArrayF], ArrayF],
        t_span: tuple[float, float],
        derivative: Callable[[ArrayF], ArrayF] | None = None,
    ) -> None:
        self.fn = fn
        self.t_span = (float(t_span[0]), float(t_span[1]))
        if not self.t_span[1] > self.t_span[0]:
            raise ValueError(f"t_span must be increasing, got {t_span}")
        self._dfn = derivative
        self._eps = 1e-6 * (self.t_span[1] - self.t_span[0])

    def _call(self, t: ArrayF) -> ArrayF:
        out = np.asarray(self.fn(t), dtype=float)
        if out.shape != (t.shape[0], 3):
            raise ValueError(f"curve must map (m,) -> (m, 3), got {t.shape} -> {out.shape}")
        return out

    def _eval(self, t: ArrayF) -> ArrayF:
        return self._call(t[0])[None]

    def _deriv(self, t: ArrayF) -> ArrayF:
        if self._dfn is not None:
            return np.asarray(self._dfn(t[0]), dtype=float)[None]
        e = self._eps
        return ((self._call(t[0] + e) - self._call(t[0] - e)) / (2 * e))[None]

    def _take(self, b: int) -> FunctionCurve:
        return self


def as_curve(curve: Curve | Callable[[ArrayF], ArrayF], t_span=None) -> Curve:
    """Return ``curve`` as a :class:`Curve` (plain callables are wrapped).

    Args:
        curve: a :class:`Curve` or a callable ``(m,) -> (m, 3)``.
        t_span: parameter interval; defaults to ``curve.t_span`` if present, else ``(0, 1)``.
    """
    if isinstance(curve, Curve):
        if t_span is None or tuple(map(float, t_span)) == tuple(curve.t_span):
            return curve
        wrapped = FunctionCurve(curve, t_span, derivative=curve.derivative)
        wrapped.arclength = curve.arclength
        return wrapped
    if not callable(curve):
        raise TypeError(f"curve must be callable, got {type(curve).__name__}")
    span = t_span if t_span is not None else getattr(curve, "t_span", (0.0, 1.0))
    return FunctionCurve(curve, span)
