"""Discretization of a continuous curve into a 2-DOF-jointed chain (Andersson, IEEE T-RO 2008).

numpy/scipy, no PyBullet; the per-joint recurrences of one chain (the Newton step, the angle
recursion, the verification samples) and the Bezier evaluation are small compiled loops in
:mod:`snake_env._kernels` (numba), because as numpy calls they cost a fixed ~100 us per fit
whatever its size. Indexing follows ``shared/notes/andersson.md``:

* ``N`` joints ``1..N`` (array index ``j - 1``); odd joints turn about the local z-axis, even
  joints about the local y-axis; ``N - 1`` links with **even links of length 0**, so joints
  ``2m`` and ``2m + 1`` coincide and form one universal joint (pitch about y, then yaw about z).
* ``theta_1 = 0`` (absorbed in the base orientation ``R_w1 = Rz(theta_z0) Ry(theta_y0)
  Rx(theta_x0)``), ``theta_N = 0`` (the tail joint has no outgoing link).

**Subproblem 1** places joint ``j + 1`` at the *first* curve parameter after ``t_j`` whose chord
distance from ``p(t_j)`` equals ``L_j``:

``method="bisection"``
    The paper's method written plainly: step ``t`` forward by ``dt`` until the distance first
    reaches ``L_j``, then bisect the bracket ``[t - dt, t]`` to ``1e-13`` of the span.
``method="fast"`` (default)
    Solves all joints at once: Newton's method on the whole chain (the Jacobian of the chord
    equations is lower bidiagonal, so each step is a closed-form scan), started from the
    arc-length guess (or from ``warm_start``). The result is then **verified** to be the first
    crossing of every link, at the same resolution ``dt`` as the bisection: the chord of a link
    can only reach ``L`` once the arc length from its start has reached ``L``, so only the
    parameters between that point and the found joint are sampled (see :class:`_Verifier`;
    the samples ride along with Newton's last curve evaluation). A link that fails the check
    (a non-monotone chord whose Newton root is not the first) is redone by a bracketing scan
    with step ``dt`` and Brent's method, and so are the links after it. Both methods agree to
    ``1e-10`` of the span wherever ``dt`` resolves the crossings (tested).

**Subproblem 2** (Theorems 4.1, 4.2): closed-form angles. ``method="bisection"`` uses the paper's
recursion on rotation matrices; ``"fast"`` uses that the y-axis of each block frame is the
normalized projection of the previous one onto the plane normal to the new link
(``cos theta_z >= 0``), so only one vector is carried along the chain (a compiled loop for a
single chain, vectorized over the batch and over candidate roll angles otherwise). A link within
``1e-6`` of a pitch axis (the pitch is then undefined) sends the chain to the reference
recursion, which keeps the previous pitch.

``theta_x0`` is a number, an array (batch), or a secondary objective:

``"upright"``
    keep the head frame's z-axis as close as possible to the curve frame's z (closed form).
    With ``R_w1 = Rz Ry Rx`` the z-axis of ``Rz Ry`` already has the largest z component
    (``cos theta_y0 >= 0``), so this is ``theta_x0 = 0`` unless the first link is vertical.
``"joint_margin"``
    maximize the smallest distance of any joint angle to ``joint_limits`` (grid search over
    ``(-pi, pi]`` in 5 degree steps, the four best local maxima each refined three times by a
    factor 12; resolution ~0.003 degree).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from snake_env import _kernels
from snake_env.curves import BezierCurve, Curve, IntegratedCurve, as_curve

ArrayF = np.ndarray

__all__ = [
    "BatchFit",
    "CurveTooShortError",
    "Fit",
    "discretize",
    "discretize_batch",
    "forward_kinematics",
    "rotation",
]

OBJECTIVES = ("upright", "joint_margin")
_REL_TOL = 1e-13  # joint parameters are solved to this fraction of the span


class CurveTooShortError(ValueError):
    """The curve ends before every joint of the chain is placed.

    Attributes:
        n_fit: number of joints that fit on the curve.
        n_joints: number of joints of the chain.
        index: index of the curve in a batch (``None`` for a single curve).
    """

    def __init__(self, n_fit: int, n_joints: int, index: int | None = None) -> None:
        self.n_fit, self.n_joints, self.index = n_fit, n_joints, index
        where = "" if index is None else f" (curve {index} of the batch)"
        super().__init__(
            f"curve too short for the chain{where}: only {n_fit} of {n_joints} joints fit"
        )


@dataclass
class Fit:
    """A chain fitted to one curve.

    Attributes:
        t: ``(N,)`` curve parameters of the joints.
        points: ``(N, 3)`` joint positions ``p(t_j)``.
        base_angles: ``(theta_z0, theta_y0, theta_x0)``.
        joint_angles: ``(N,)`` ``theta_1..theta_N`` (``theta_1 = theta_N = 0``), clipped to the
            limits if ``clip=True`` was asked.
        limit_violations: ``(N,)`` bool, joints outside ``joint_limits`` before any clipping
            (all ``False`` when no limits were given).
        fallback: ``True`` when the fast method had to redo links by bracketing.
    """

    t: ArrayF
    points: ArrayF
    base_angles: tuple[float, float, float]
    joint_angles: ArrayF
    limit_violations: ArrayF = field(default_factory=lambda: np.zeros(0, bool))
    fallback: bool = False

    @property
    def within_limits(self) -> bool:
        """Whether every joint angle respects the limits."""
        return not bool(np.any(self.limit_violations))


@dataclass
class BatchFit:
    """Chains fitted to ``B`` curves: the fields of :class:`Fit` with a leading batch axis."""

    t: ArrayF
    points: ArrayF
    base_angles: ArrayF
    joint_angles: ArrayF
    limit_violations: ArrayF
    fallback: ArrayF

    def __len__(self) -> int:
        return self.t.shape[0]

    def __getitem__(self, b: int) -> Fit:
        return Fit(
            self.t[b].copy(),
            self.points[b].copy(),
            tuple(float(x) for x in self.base_angles[b]),
            self.joint_angles[b].copy(),
            self.limit_violations[b].copy(),
            bool(self.fallback[b]),
        )


# ----------------------------------------------------------------------------------------------
# rotations and forward kinematics
# ----------------------------------------------------------------------------------------------
def rotation(axis: str, angle: float | ArrayF) -> ArrayF:
    """Rotation matrix (or stack of them) about ``"x"``, ``"y"`` or ``"z"``."""
    a = np.asarray(angle, dtype=float)
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    if axis == "x":
        m = [[o, z, z], [z, c, -s], [z, s, c]]
    elif axis == "y":
        m = [[c, z, s], [z, o, z], [-s, z, c]]
    elif axis == "z":
        m = [[c, -s, z], [s, c, z], [z, z, o]]
    else:
        raise ValueError(f"axis must be x, y or z, got {axis!r}")
    return np.moveaxis(np.array(m), (0, 1), (-2, -1))


def _base_rotation(theta_z0: float, theta_y0: float, theta_x0: float) -> ArrayF:
    return rotation("z", theta_z0) @ rotation("y", theta_y0) @ rotation("x", theta_x0)


def forward_kinematics(
    base_angles: Sequence[float],
    joint_angles: ArrayF,
    link_lengths: ArrayF,
    origin: ArrayF | None = None,
) -> ArrayF:
    """Joint positions of the chain (``(N, 3)``).

    Args:
        base_angles: ``(theta_z0, theta_y0, theta_x0)``.
        joint_angles: ``(N,)`` ``theta_1..theta_N``.
        link_lengths: ``(N - 1,)`` ``L_1..L_{N-1}``.
        origin: position of joint 1 (default the origin).
    """
    th = np.asarray(joint_angles, dtype=float)
    lengths = np.asarray(link_lengths, dtype=float)
    if th.shape != (lengths.size + 1,):
        raise ValueError(f"need N = {lengths.size + 1} joint angles, got shape {th.shape}")
    rot = _base_rotation(*[float(x) for x in base_angles])
    pos = np.zeros(3) if origin is None else np.asarray(origin, dtype=float).copy()
    out = [pos.copy()]
    for j in range(lengths.size):  # joint j + 1 (1-based) turns, then link j + 1 follows
        rot = rot @ rotation("z" if j % 2 == 0 else "y", th[j])
        pos = pos + lengths[j] * rot[:, 0]
        out.append(pos.copy())
    return np.array(out)


# ----------------------------------------------------------------------------------------------
# small numpy helpers
# ----------------------------------------------------------------------------------------------
if hasattr(np, "vecdot"):
    _vecdot = np.vecdot
else:  # numpy < 2.0

    def _vecdot(a: ArrayF, b: ArrayF) -> ArrayF:
        return np.einsum("...i,...i->...", a, b)


_ROLL1 = [1, 2, 0]
_ROLL2 = [2, 0, 1]


def _cross(a: ArrayF, b: ArrayF) -> ArrayF:
    """Cross product along the last axis (fewer numpy calls than ``np.cross``)."""
    return a[..., _ROLL1] * b[..., _ROLL2] - a[..., _ROLL2] * b[..., _ROLL1]


# ----------------------------------------------------------------------------------------------
# input checking
# ----------------------------------------------------------------------------------------------
_LINKS_SEEN: dict[bytes, ArrayF] = {}


def _check_links(link_lengths: ArrayF) -> ArrayF:
    """The odd link lengths ``L_1, L_3, ...`` after validation (cached per distinct input)."""
    lengths = np.asarray(link_lengths, dtype=float)
    if lengths.ndim != 1 or lengths.size % 2 == 0:
        raise ValueError(
            "link_lengths must be a 1-D list L_1..L_{N-1} of odd length (N joints, N even), "
            f"got shape {lengths.shape}"
        )
    key = lengths.tobytes()
    odd = _LINKS_SEEN.get(key)
    if odd is not None:
        return odd
    if not np.isfinite(lengths).all():
        raise ValueError("link_lengths must be finite")
    if lengths[1::2].any():
        raise ValueError("even links L_2, L_4, ... must have length 0 (2-DOF joints)")
    odd = lengths[0::2].copy()
    if odd.min() <= 0:
        raise ValueError("odd links L_1, L_3, ... must have positive length")
    odd.flags.writeable = False
    if len(_LINKS_SEEN) >= 64:
        _LINKS_SEEN.clear()
    _LINKS_SEEN[key] = odd
    return odd


_LIMITS_SEEN: dict[tuple, tuple[ArrayF, ArrayF]] = {}


def _check_limits(joint_limits, n_joints: int) -> tuple[ArrayF, ArrayF] | None:
    """``(lower, upper)`` arrays of ``n_joints`` (cached per distinct input)."""
    if joint_limits is None:
        return None
    lo, hi = joint_limits
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    key = (n_joints, lo.shape, hi.shape, lo.tobytes(), hi.tobytes())
    seen = _LIMITS_SEEN.get(key)
    if seen is not None:
        return seen
    lo = np.broadcast_to(lo, (n_joints,)).copy()
    hi = np.broadcast_to(hi, (n_joints,)).copy()
    if np.any(lo > hi):
        raise ValueError("joint_limits: lower bound above upper bound")
    # theta_1 and theta_N are fixed at 0 by construction: never limit them
    lo[[0, -1]], hi[[0, -1]] = -np.inf, np.inf
    lo.flags.writeable = hi.flags.writeable = False
    if len(_LIMITS_SEEN) >= 64:
        _LIMITS_SEEN.clear()
    _LIMITS_SEEN[key] = (lo, hi)
    return lo, hi


def _default_dt(span: float, n_links: int) -> float:
    return span / max(1000, 50 * n_links)


# ----------------------------------------------------------------------------------------------
# subproblem 1: bisection (reference)
# ----------------------------------------------------------------------------------------------
def _place_bisection(
    curve: Curve, lengths: ArrayF, t_a: float, t_b: float, dt: float, n_joints: int, index=None
) -> ArrayF:
    """Paper's bracket-then-bisect, one scalar evaluation at a time."""

    def point(t: float) -> ArrayF:
        return curve(np.array([t]))[0]

    tol = _REL_TOL * (t_b - t_a)
    sig = [t_a]
    for k, length in enumerate(lengths):
        p0 = point(sig[-1])
        t = sig[-1]
        while True:
            t_next = min(t + dt, t_b)
            if np.linalg.norm(point(t_next) - p0) >= length:
                break
            if t_next >= t_b:
                raise CurveTooShortError(2 * k + 1, n_joints, index)
            t = t_next
        lo, hi = t, t_next
        while hi - lo > tol:
            mid = 0.5 * (lo + hi)
            if np.linalg.norm(point(mid) - p0) >= length:
                hi = mid
            else:
                lo = mid
        sig.append(0.5 * (lo + hi))
    return np.array(sig)


# ----------------------------------------------------------------------------------------------
# subproblem 1: fast (chain Newton + first-crossing verification + bracketing fallback)
# ----------------------------------------------------------------------------------------------
def _rows(x: ArrayF, B: int) -> ArrayF:
    """``x`` of shape ``(m,)`` as a ``(B, m)`` parameter array."""
    return x[None] if B == 1 else np.repeat(x[None], B, axis=0)


def _arc_table(curve: Curve, t_a: float, t_b: float, n: int) -> tuple[ArrayF, ArrayF]:
    """Polyline arc length of each curve at ``n`` equally spaced parameters."""
    grid = t_a + (t_b - t_a) / (n - 1) * np.arange(n)
    grid[-1] = t_b
    pts = curve._eval(_rows(grid, curve.batch_size))
    d = pts[:, 1:] - pts[:, :-1]
    arc = np.zeros((curve.batch_size, n))
    np.cumsum(np.sqrt(_vecdot(d, d)), axis=1, out=arc[:, 1:])
    return grid, arc


def _interp_rows(x: ArrayF, xp: ArrayF, fp: ArrayF) -> ArrayF:
    """Row-wise ``np.interp``: ``x`` (B, k), ``xp`` (B, n) non-decreasing, ``fp`` (n,)."""
    B, n = xp.shape
    # shift every row into its own interval so that one searchsorted serves the whole batch
    lo, hi = xp[:, :1], xp[:, -1:]
    xc = np.fmin(np.fmax(x, lo), hi)
    off = (hi - lo).max() + 1.0
    shift = (np.arange(B) * off)[:, None] - lo
    flat = (xp + shift).ravel()
    j = np.searchsorted(flat, (xc + shift).ravel(), side="right").reshape(x.shape) - 1
    base = (np.arange(B) * n)[:, None]
    j = np.clip(j, base, base + n - 2)
    x0, x1 = flat[j], flat[j + 1]
    width = x1 - x0
    w = np.where(width > 0, ((xc + shift) - x0) / np.where(width > 0, width, 1.0), 0.0)
    jr = j - base
    return fp[jr] + w * (fp[jr + 1] - fp[jr])


def _solve_bidiagonal(c: ArrayF, m: ArrayF) -> ArrayF:
    """Solve ``d_1 = c_0``, ``d_(k+1) = c_k + m_k d_k`` row-wise (the Newton step of a chain)."""
    M = c.shape[1]
    m = m.copy()
    m[:, 0] = 1.0
    with np.errstate(all="ignore"):
        pm = np.cumprod(m, axis=1)
        d = pm * np.cumsum(c / pm, axis=1)
    bad = ~np.isfinite(d).all(axis=1)
    if bad.any():  # a zero or overflowing product: run the recurrence itself on those rows
        cb, mb = c[bad], m[bad]
        db = np.empty_like(cb)
        db[:, 0] = cb[:, 0]
        for k in range(1, M):
            db[:, k] = cb[:, k] + mb[:, k] * db[:, k - 1]
        d[bad] = db
    return d


def _newton_chain(
    curve: Curve,
    lengths: ArrayF,
    sig: ArrayF,
    span: float,
    verifier: _Verifier | None = None,
    max_iter: int = 30,
) -> tuple[ArrayF, ArrayF, ArrayF | None]:
    """Newton on all chord equations at once.

    Chord equations ``F_k = |p(s_{k+1}) - p(s_k)| - L_k``: the Jacobian is lower bidiagonal
    (``a_k = dF_k/ds_k``, ``b_k = dF_k/ds_{k+1}``) and ``s_0`` is fixed, so the Newton step
    solves the recurrence ``d_{k+1} = c_k + m_k d_k`` (``c = -F/b``, ``m = -a/b``) in closed
    form.

    A row has converged once its step is below ``1e-8`` of the span (convergence is
    quadratic: the error left is then ~1e-16), or below ``1e-6`` of the span when the rate
    seen on the last two steps predicts an error ``d^3 / d_prev^2`` below ``1e-13`` of the
    span. The points at the final parameters then follow from the last evaluation by Taylor's
    formula, ``p + p' d`` (error ``|p''| d^2 / 2``) after a step below ``1e-8`` of the span,
    else ``p + p' d + p'' d^2 / 2`` (error ``|p'''| d^3 / 6``) if the curve gives ``p''``.
    Rows whose step is not finite are frozen and reported as not converged.

    A :class:`_Verifier` may add points to each evaluation (see there), so that the check of
    the first crossing usually costs no extra curve call.

    Returns:
        Parameters ``(B, M + 1)``, converged flags ``(B,)`` and the points ``(B, M + 1, 3)``
        (``None`` when Taylor's formula is not accurate enough: evaluate them).
    """
    sig = sig.copy()
    B, n = sig.shape
    tol = 1e-8 * span
    has_d2 = hasattr(curve, "_eval_d2")
    prev = np.inf
    conv = np.zeros(B, bool)
    failed = np.zeros(B, bool)
    delta = np.zeros((B, n))
    step_rows = np.zeros(B)
    acc = None
    for _ in range(max_iter):
        extra = None if verifier is None else verifier.extra(sig, prev)
        t_eval = sig if extra is None else np.concatenate([sig, extra], axis=1)
        if has_d2:
            pts, tan, acc = curve._eval_d2(t_eval)
        else:
            pts, tan = curve._eval_both(t_eval)
        if extra is not None:
            verifier.absorb(pts[:, n:], tan[:, n:])
            pts, tan = pts[:, :n], tan[:, :n]
            if has_d2:
                acc = acc[:, :n]
        if B == 1:
            # one chain: the step in one compiled loop
            step = _kernels.chain_newton_step(pts[0], tan[0], lengths, delta[0])
            if not step == step:  # NaN or infinite: give up on this chain
                return sig, conv, None
            sig += delta
            done = step <= tol or (step <= 1e-6 * span and step**3 <= 1e-13 * span * prev**2)
            conv[0] = done
            if done:
                break
            prev = step
        else:
            diff = pts[:, 1:] - pts[:, :-1]
            dist = np.sqrt(_vecdot(diff, diff))
            with np.errstate(all="ignore"):
                bt = _vecdot(diff, tan[:, 1:])
                c = (lengths - dist) * dist / bt
                m = _vecdot(diff, tan[:, :-1]) / bt
            delta[:, 1:] = _solve_bidiagonal(c, m)
            step_rows = np.abs(delta).max(axis=1)
            finite = np.isfinite(step_rows)
            if not finite.all():
                failed |= ~finite
                delta[~finite] = 0.0
                step_rows = np.where(finite, step_rows, 0.0)
            sig += delta
            conv = (step_rows <= tol) | (
                (step_rows <= 1e-6 * span) & (step_rows**3 <= 1e-13 * span * prev**2)
            )
            conv &= ~failed
            if (conv | failed).all():
                step = float(step_rows.max())
                break
            prev = float(step_rows[~conv].max())
    else:
        step = np.inf
    d = delta[..., None]
    if step <= tol:
        return sig, conv, pts + tan * d
    if has_d2 and step <= 1e-6 * span:
        return sig, conv, pts + d * (tan + 0.5 * d * acc)
    return sig, conv, None


_GL4_X, _GL4_W = np.polynomial.legendre.leggauss(4)


class _Verifier:
    """The check that every joint is the *first* crossing of its link, at resolution ``dt``.

    The chord of link ``k`` can reach ``L_k`` only once the arc length from ``s_k`` has reached
    ``L_k``, so only the window ``[w_k, s_(k+1))`` after that point is sampled (step ``dt``):

    * arc-length curves: ``w_k = s_k + L_k (1 - 1e-3) + dt`` (the margin covers the
      interpolation error of ``|p'| = 1``; the chord at ``s_k + L_k (1 - 1e-3)`` itself is
      shorter than ``L_k``, so sampling starts one step later);
    * other curves: the arc of the link is measured by 4-point Gauss-Legendre quadrature; its
      excess over ``L_k`` lies just before the joint and is covered at no less than half the
      smallest speed seen on the link: ``w_k = s_(k+1) - 2 excess / v_min - dt``.

    Fused into Newton (:meth:`extra` / :meth:`absorb`): the quadrature points are evaluated
    once the steps are below ``5e-2`` of the span, and the samples once they are below
    ``1e-3`` of it, when the evaluation is likely the last one (``1e-2`` for arc-length
    curves, whose windows are short); a window built from parameters that later moved is
    widened by twice the move. Samples stop ``1e-3 dt`` plus ``2e-6`` of the span short of the
    joints (more than a last Newton step can move them). :meth:`first_bad` evaluates whatever
    is still missing.
    """

    def __init__(self, curve: Curve, lengths: ArrayF, dt: float, span: float) -> None:
        self.arclength = curve.arclength
        self.lengths, self.dt, self.span = lengths, dt, span
        self.arcs = None  # (window length before each joint, parameters it was measured at)
        self.pending = None  # what the extra points of the last evaluation were
        self.result = None  # (samples, their points) from the last evaluation

    # -- fused into Newton
    def extra(self, sig: ArrayF, prev: float) -> ArrayF | None:
        """Extra parameters to evaluate with the Newton points ``sig`` (or ``None``).

        ``prev`` is the last Newton step.
        """
        self.pending = self.result = None
        if not self.arclength and self.arcs is None:
            if prev <= 5e-2 * self.span:
                self.pending = ("arcs", sig.copy())
                return self._gauss_points(sig)
            return None
        # arc-length windows are short and cheap: sample from the second evaluation on
        if prev <= (1e-2 if self.arclength else 1e-3) * self.span:
            samples = _Samples(self.windows(sig), sig[:, 1:], self.dt, self._margin())
            if samples.t is None:
                # every window is empty, and stays so for the last step (which moves the
                # joints by less than the margin): nothing to check if this is the last step
                self.result = (samples, None)
            else:
                self.pending = ("samples", samples)
            return samples.t
        return None

    def absorb(self, pts: ArrayF, tan: ArrayF) -> None:
        """Take the evaluation of the extra points."""
        kind, data = self.pending
        if kind == "arcs":
            self._set_arcs(data, tan)
        else:
            self.result = (data, pts)

    # -- helpers
    def _margin(self) -> float:
        return 1e-3 * self.dt + 2e-6 * self.span

    @staticmethod
    def _gauss_points(sig: ArrayF) -> ArrayF:
        lo, hi = sig[:, :-1], sig[:, 1:]
        half = 0.5 * (hi - lo)
        return ((lo + half)[..., None] + half[..., None] * _GL4_X).reshape(sig.shape[0], -1)

    def _set_arcs(self, sig: ArrayF, tan: ArrayF) -> None:
        back = _kernels.arc_excess_back(sig, tan, self.lengths, self.dt, _GL4_W)
        self.arcs = (back, sig)

    def windows(self, sig: ArrayF) -> ArrayF:
        """Lower end of every link's window ``(B, M)``."""
        if self.arclength:
            # the chord at s_k + L (1 - 1e-3) is below L, so the first sample is a dt later
            return sig[:, :-1] + (self.lengths * (1.0 - 1e-3) + self.dt)
        back, at = self.arcs
        return _kernels.window_starts(sig, back, at)

    def first_bad(self, curve: Curve, sig: ArrayF, q: ArrayF) -> ArrayF:
        """Per curve, the first link whose chord exceeds its length before its joint, or -1.

        ``q`` are the joint points at ``sig``.
        """
        if self.result is not None:
            samples, pts = self.result
            return samples.first_bad(q, pts, self.lengths)
        if not self.arclength and self.arcs is None:
            self._set_arcs(sig, curve._eval_both(self._gauss_points(sig))[1])
        samples = _Samples(self.windows(sig), sig[:, 1:], self.dt, self._margin())
        pts = None if samples.t is None else curve._eval(samples.t)
        return samples.first_bad(q, pts, self.lengths)


class _Samples:
    """Verification samples: every link window ``[lo, hi - margin)`` stepped by ``dt``.

    ``t`` is ``(B, S)`` for one curve call (rows packed per curve, see
    :func:`~snake_env._kernels.window_samples`), or ``None`` without samples.
    """

    def __init__(self, lo: ArrayF, hi: ArrayF, dt: float, margin: float) -> None:
        t, self.link = _kernels.window_samples(lo, np.ascontiguousarray(hi), dt, margin)
        self.B = lo.shape[0]
        self.t = t if t.shape[1] else None

    def first_bad(self, q: ArrayF, pts: ArrayF | None, lengths: ArrayF) -> ArrayF:
        """First link per curve whose chord from ``q[:, k]`` exceeds ``L_k`` at a sample, or -1.

        ``pts`` are the curve points at ``self.t``.
        """
        if self.t is None:
            return np.full(self.B, -1)
        lim = lengths * (1.0 + 1e-12) + 1e-15
        return _kernels.first_long_chord(q, pts, self.link, lim * lim)


def _place_sequential(
    curve: Curve,
    lengths: ArrayF,
    sig: ArrayF,
    k_start: int,
    t_a: float,
    t_b: float,
    dt: float,
    n_joints: int,
    index=None,
) -> ArrayF:
    """Vectorized bracketing scan (step ``dt``) + Brent, link by link from ``k_start``."""
    sig = sig.copy()
    xtol = _REL_TOL * (t_b - t_a)
    chunk = 64
    for k in range(k_start, lengths.size):
        t0 = sig[k]
        p0 = curve(np.array([t0]))[0]
        length = lengths[k]
        t = t0
        while True:
            ts = np.minimum(t + dt * np.arange(1, chunk + 1), t_b)
            d = np.linalg.norm(curve(ts) - p0, axis=1)
            hit = np.flatnonzero(d >= length)
            if hit.size:
                i = hit[0]
                lo, hi = (ts[i - 1] if i > 0 else t), ts[i]
                break
            if ts[-1] >= t_b:
                raise CurveTooShortError(2 * k + 1, n_joints, index)
            t = ts[-1]

        def g(x: float, p0=p0, length=length) -> float:
            return float(np.linalg.norm(curve(np.array([x]))[0] - p0) - length)

        glo = g(lo)
        sig[k + 1] = hi if glo >= 0 else brentq(g, lo, hi, xtol=xtol, rtol=4 * np.finfo(float).eps)
    return sig


def _place_fast(
    curve: Curve,
    lengths: ArrayF,
    t_a: float,
    t_b: float,
    dt: float,
    n_joints: int,
    guess: ArrayF | None,
    single: bool,
) -> tuple[ArrayF, ArrayF, ArrayF]:
    """Joint parameters ``(B, M + 1)``, joint points ``(B, M + 1, 3)`` and fallback flags."""
    B, M = curve.batch_size, lengths.size
    span = t_b - t_a
    if guess is None:
        cum = np.zeros(M + 1)
        np.cumsum(lengths, out=cum[1:])
        if curve.arclength:
            guess = _rows(t_a + cum, B)
        elif B == 1:  # one chain: chord lengths and interpolation in one compiled loop
            n = max(2 * M + 1, 33)
            grid = t_a + (t_b - t_a) / (n - 1) * np.arange(n)
            grid[-1] = t_b
            guess = np.empty((1, M + 1))
            _kernels.arc_length_guess(curve._eval(grid[None])[0], grid, cum, guess[0])
        else:
            grid, arc = _arc_table(curve, t_a, t_b, max(2 * M + 1, 33))
            guess = _interp_rows(_rows(cum, B), arc, grid)
    guess[:, 0] = t_a
    verifier = _Verifier(curve, lengths, dt, span)
    sig, conv, q = _newton_chain(curve, lengths, guess, span, verifier)
    if q is None:
        verifier.result = None  # any fused samples were taken before a large last step
        q = curve._eval(sig)
    if B == 1:
        s = sig[0].tolist()
        if bool(conv[0]) and s[-1] <= t_b + 1e-12 * span and all(map(float.__lt__, s, s[1:])):
            k = int(verifier.first_bad(curve, sig, q)[0])
            if k < 0:  # the common case: Newton found the first crossings
                return sig, q, np.zeros(1, bool)
        else:
            sig, k = guess.copy(), 0
        index = None if single else 0
        sig[0] = _place_sequential(curve, lengths, sig[0], k, t_a, t_b, dt, n_joints, index)
        return sig, curve._eval(sig), np.ones(1, bool)
    in_span = conv & (sig[:, -1] <= t_b + 1e-12 * span)
    ok = in_span & (sig[:, 1:] > sig[:, :-1]).all(axis=1)
    if not ok.all():
        sig = np.where(ok[:, None], sig, guess)
    bad = verifier.first_bad(curve, sig, q)
    bad[~ok] = 0
    fallback = bad >= 0
    for b in np.flatnonzero(fallback):
        cb = curve[b]
        sig[b] = _place_sequential(
            cb, lengths, sig[b], int(bad[b]), t_a, t_b, dt, n_joints, None if single else int(b)
        )
        q[b] = cb(sig[b])
    return sig, q, fallback


# ----------------------------------------------------------------------------------------------
# subproblem 2: angles
# ----------------------------------------------------------------------------------------------
def _base_from_points(q: ArrayF) -> tuple[ArrayF, ArrayF]:
    d = q[:, 1] - q[:, 0]
    return np.arctan2(d[:, 1], d[:, 0]), np.arctan2(-d[:, 2], np.hypot(d[:, 0], d[:, 1]))


def _angles_reference(q: ArrayF, theta_x0: float) -> tuple[ArrayF, ArrayF, ArrayF]:
    """Theorems 4.1/4.2 written plainly for one chain of distinct points ``q`` (M+1, 3)."""
    tz, ty = _base_from_points(q[None])
    rt = _base_rotation(float(tz[0]), float(ty[0]), theta_x0).T
    M = q.shape[0] - 1
    pitch, yaw = np.zeros(M - 1), np.zeros(M - 1)
    prev = 0.0
    for k in range(1, M):
        delta = rt @ (q[k + 1] - q[k])
        scale = 1e-15 * np.linalg.norm(delta)
        if abs(delta[0]) < scale and abs(delta[2]) < scale:
            p = prev  # link along the pitch axis: pitch undefined, keep the previous value
        else:
            p = float(np.arctan2(-delta[2], delta[0]))
        y = float(np.arctan2(delta[1], np.hypot(delta[0], delta[2])))
        pitch[k - 1], yaw[k - 1] = p, y
        prev = p
        rt = rotation("z", -y) @ rotation("y", -p) @ rt
    return np.array([tz[0], ty[0], theta_x0]), pitch, yaw


@dataclass
class _Frames:
    """Everything the fast angle stage needs that does not depend on theta_x0."""

    e: ArrayF  # (B, M, 3) unit link directions
    tz: ArrayF  # (B,) base yaw theta_z0
    ty: ArrayF  # (B,) base pitch theta_y0
    y0: ArrayF  # (B, 3) head y axis for theta_x0 = 0
    z0: ArrayF  # (B, 3) head z axis for theta_x0 = 0
    dx: ArrayF  # (B, M - 1) e_(k+1) . e_k
    cr: ArrayF  # (B, M - 1, 3) e_(k+1) x e_k


def _frame_bases(q: ArrayF) -> _Frames:
    """Link directions, base angles and the roll-independent parts of the joint angles."""
    B = q.shape[0]
    d = q[:, 1:] - q[:, :-1]
    norms = np.sqrt(_vecdot(d, d))
    e = d / norms[..., None]
    d0 = d[:, 0]
    hxy = np.hypot(d0[:, 0], d0[:, 1])
    tz = np.arctan2(d0[:, 1], d0[:, 0])
    ty = np.arctan2(-d0[:, 2], hxy)
    cz, sz = np.cos(tz), np.sin(tz)
    cy, sy = hxy / norms[:, 0], -d0[:, 2] / norms[:, 0]  # cos and sin of theta_y0
    y0 = np.zeros((B, 3))
    y0[:, 0], y0[:, 1] = -sz, cz
    z0 = np.empty((B, 3))
    z0[:, 0], z0[:, 1], z0[:, 2] = cz * sy, sz * sy, cy
    enew, xold = e[:, 1:], e[:, :-1]
    return _Frames(e, tz, ty, y0, z0, _vecdot(enew, xold), _cross(enew, xold))


# below this cos(yaw) a link is nearly along the previous block's pitch axis; the closed form
# loses ~eps / cos(yaw) of accuracy there, so such chains are redone by the reference recursion
_DEGENERATE = 1e-6


def _angles_fast(fb: _Frames, theta: ArrayF) -> tuple[ArrayF, ArrayF, ArrayF]:
    """Pitch/yaw angles for roll angles ``theta`` of shape (T, B) -> (T, B, M-1) each.

    With the block frame ``(x, y, z)`` before universal joint ``k`` and the next link ``e``,
    ``pitch = atan2(-e.z, e.x)``, ``yaw = atan2(e.y, hypot(e.x, e.z))`` (Theorem 4.2), and the
    next block's y axis is the projection of ``y`` onto the plane normal to ``e``, normalized:
    ``y' = (y - (e.y) e) / hypot(e.x, e.z)`` (the pitch turns about ``y`` and ``cos(yaw) >= 0``),
    so only the y axis is carried along (``e.z = y.(e x x)``). Returns also a (T, B) flag of
    chains with a link closer than ``_DEGENERATE`` to a pitch axis, for the reference recursion.
    """
    T, B = theta.shape
    M = fb.e.shape[1]
    if M < 2:
        shape = (T, B, 0)
        return np.zeros(shape), np.zeros(shape), np.zeros((T, B), bool)
    c, s = np.cos(theta)[..., None], np.sin(theta)[..., None]
    y = c * fb.y0 + s * fb.z0  # (T, B, 3) head y axis
    dy = np.empty((T, B, M - 1))
    dz = np.empty((T, B, M - 1))
    h_min = np.full((T, B), np.inf)
    for k in range(M - 1):
        en = fb.e[:, k + 1]
        dyk = _vecdot(y, en)
        dzk = _vecdot(y, fb.cr[:, k])
        h = np.hypot(fb.dx[:, k], dzk)
        dy[..., k], dz[..., k] = dyk, dzk
        np.fmin(h_min, h, out=h_min)
        y = (y - dyk[..., None] * en) / np.fmax(h, 1e-300)[..., None]
    degenerate = h_min < _DEGENERATE
    return np.arctan2(-dz, fb.dx), np.arctan2(dy, np.hypot(fb.dx, dz)), degenerate


def _assemble(pitch: ArrayF, yaw: ArrayF) -> ArrayF:
    """Interleave into theta_1..theta_N (leading axes kept)."""
    n = 2 * (pitch.shape[-1] + 1)
    out = np.zeros((*pitch.shape[:-1], n))
    out[..., 1:-1:2] = pitch
    out[..., 2:-1:2] = yaw
    return out


def _margin(theta: ArrayF, limits: tuple[ArrayF, ArrayF]) -> ArrayF:
    lo, hi = limits
    return np.min(np.minimum(theta - lo, hi - theta)[..., 1:-1], axis=-1)


def _choose_roll(fb: _Frames, objective: str, limits) -> ArrayF:
    if objective == "upright":
        # head z-axis for roll r: -sin(r) y0 + cos(r) z0; maximise its world-z component
        yz, zz = fb.y0[:, 2], fb.z0[:, 2]
        return np.where(np.hypot(yz, zz) > 1e-12, np.arctan2(-yz, zz), 0.0) + 0.0
    if limits is None:
        raise ValueError('theta_x0="joint_margin" needs joint_limits')
    B = fb.e.shape[0]
    cols = np.arange(B)

    def score(cand: ArrayF) -> ArrayF:
        pitch, yaw, _ = _angles_fast(fb, cand)
        return _margin(_assemble(pitch, yaw), limits)

    # coarse scan in 5 degree steps; the margin is a max-min with kinks and often several
    # peaks of nearly equal height (with symmetric limits it is pi-periodic), so the 4 best
    # local maxima are each refined three times (steps 0.42, 0.035 and 0.003 degrees)
    n_peaks = 4
    coarse = np.linspace(-np.pi, np.pi, 72, endpoint=False)
    sc = score(np.repeat(coarse[:, None], B, axis=1))
    peak = (sc >= np.roll(sc, 1, axis=0)) & (sc >= np.roll(sc, -1, axis=0))
    centre = coarse[np.argsort(np.where(peak, -sc, np.inf), axis=0)[:n_peaks]]  # (4, B)
    width = 2.0 * np.pi / 72
    offsets = np.linspace(-1.0, 1.0, 25)
    for _ in range(3):
        cand = centre[:, None, :] + (width * offsets)[None, :, None]  # (4, 25, B)
        sc = score(cand.reshape(-1, B)).reshape(cand.shape)
        best = sc.argmax(axis=1)  # per peak
        centre = np.take_along_axis(cand, best[:, None, :], axis=1)[:, 0]
        value = np.take_along_axis(sc, best[:, None, :], axis=1)[:, 0]
        width = 2.0 * width / 24
    centre = centre[value.argmax(axis=0), cols]
    return (centre + np.pi) % (2 * np.pi) - np.pi


# ----------------------------------------------------------------------------------------------
# public API
# ----------------------------------------------------------------------------------------------
def _resolve_span(curve: Curve, t_span) -> tuple[float, float]:
    t_a, t_b = (float(x) for x in (t_span if t_span is not None else curve.t_span))
    if not (math.isfinite(t_a) and math.isfinite(t_b) and t_b > t_a):
        raise ValueError(f"t_span must be finite and increasing, got {(t_a, t_b)}")
    return t_a, t_b


def _warm_guess(warm_start, B: int, n_joints: int, t_a: float, t_b: float) -> ArrayF | None:
    if warm_start is None:
        return None
    t = np.asarray(getattr(warm_start, "t", warm_start), dtype=float)
    if t.size != B * n_joints:
        return None
    q = np.empty((B, n_joints // 2 + 1))
    q[:, 0] = t_a
    # joints 2, 4, ..., N: one of each coinciding pair, and the tail
    np.fmin(np.fmax(t.reshape(B, n_joints)[:, 1::2], t_a), t_b, out=q[:, 1:])
    return q


def discretize_batch(
    curves: Curve | Sequence[Curve],
    link_lengths: ArrayF,
    theta_x0: float | ArrayF | str = 0.0,
    t_span: tuple[float, float] | None = None,
    method: str = "fast",
    *,
    dt: float | None = None,
    joint_limits: tuple[ArrayF | float, ArrayF | float] | None = None,
    clip: bool = False,
    warm_start: BatchFit | ArrayF | None = None,
) -> BatchFit:
    """Fit the chain to ``B`` curves at once (see :func:`discretize` for the arguments).

    ``curves`` is a batched :class:`~snake_env.curves.Curve` (fastest: one numpy call evaluates
    all of them) or a sequence of curves of one class (stacked when possible). ``theta_x0`` may
    also be an array of ``B`` roll angles. Results equal :func:`discretize` curve by curve.
    """
    curve = _stack(curves)
    return _discretize(
        curve,
        link_lengths,
        theta_x0,
        t_span,
        method,
        dt,
        joint_limits,
        clip,
        warm_start,
        single=False,
    )


def discretize(
    curve: Curve | Callable[[ArrayF], ArrayF],
    link_lengths: ArrayF,
    theta_x0: float | str = 0.0,
    t_span: tuple[float, float] | None = None,
    method: str = "fast",
    *,
    dt: float | None = None,
    joint_limits: tuple[ArrayF | float, ArrayF | float] | None = None,
    clip: bool = False,
    warm_start: Fit | ArrayF | None = None,
) -> Fit:
    """Fit a chain of 2-DOF joints to a curve (Andersson 2008).

    Args:
        curve: callable ``(m,) -> (m, 3)`` (a :class:`~snake_env.curves.Curve` or any
            function).
        link_lengths: ``L_1..L_{N-1}``; even links ``L_2, L_4, ...`` must be 0.
        theta_x0: the free roll angle (rad), or ``"upright"`` / ``"joint_margin"``.
        t_span: ``(t_a, t_b)``; default ``curve.t_span``, else ``(0, 1)``.
        method: ``"fast"`` (default) or ``"bisection"`` (the paper's reference search).
        dt: bracketing step in curve parameter; default ``span / max(1000, 50 M)`` for ``M``
            links. It must be small enough that no chord crosses its length and comes back
            within one step.
        joint_limits: optional ``(lower, upper)`` per joint (scalars or ``(N,)`` arrays);
            violations are reported in ``Fit.limit_violations``.
        clip: clip the angles into ``joint_limits`` (the points stay on the curve).
        warm_start: a previous :class:`Fit` (or its ``t``) to start the search from.

    Returns:
        The :class:`Fit`.

    Raises:
        CurveTooShortError: the curve ends before every joint is placed.
        ValueError: bad link lengths, span, method, objective or limits.
    """
    c = as_curve(curve, t_span)
    if c.batch_size != 1:
        raise ValueError("discretize takes one curve; use discretize_batch for a batch")
    return _discretize(
        c, link_lengths, theta_x0, t_span, method, dt, joint_limits, clip, warm_start, single=True
    )


def _stack(curves) -> Curve:
    if isinstance(curves, Curve):
        return curves
    curves = list(curves)
    if not curves:
        raise ValueError("need at least one curve")
    if all(isinstance(c, BezierCurve) for c in curves):
        degs = {c.degree for c in curves}
        exts = {c.extend for c in curves}
        if len(degs) == 1 and len(exts) == 1:
            return BezierCurve(np.concatenate([c.control_points for c in curves]), exts.pop())
    if all(isinstance(c, IntegratedCurve) for c in curves):
        first = curves[0]
        if all(c.length == first.length and c.n_steps == first.n_steps for c in curves):
            return IntegratedCurve.concatenate(curves)
    return _ListCurve([as_curve(c) for c in curves])


class _ListCurve(Curve):
    """A batch made of unrelated curves with one common span (evaluated one by one)."""

    def __init__(self, curves: list[Curve]) -> None:
        spans = {tuple(c.t_span) for c in curves}
        if len(spans) != 1:
            raise ValueError(f"curves in a batch must share t_span, got {sorted(spans)}")
        self.curves = curves
        self.batch_size = len(curves)
        self.t_span = spans.pop()
        self.arclength = all(c.arclength for c in curves)

    def _eval(self, t: ArrayF) -> ArrayF:
        return np.stack([c(t[b]) for b, c in enumerate(self.curves)])

    def _deriv(self, t: ArrayF) -> ArrayF:
        return np.stack([c.derivative(t[b]) for b, c in enumerate(self.curves)])

    def _take(self, b: int) -> Curve:
        return self.curves[b]


def _discretize(
    curve, link_lengths, theta_x0, t_span, method, dt, joint_limits, clip, warm_start, single: bool
) -> BatchFit | Fit:
    """Body of :func:`discretize` (a :class:`Fit` if ``single``) and :func:`discretize_batch`."""
    if method not in ("fast", "bisection"):
        raise ValueError(f'method must be "fast" or "bisection", got {method!r}')
    lengths = _check_links(link_lengths)
    M = lengths.size
    n_joints = 2 * M
    t_a, t_b = _resolve_span(curve, t_span)
    dt = _default_dt(t_b - t_a, M) if dt is None else float(dt)
    if not dt > 0:
        raise ValueError("dt must be positive")
    limits = _check_limits(joint_limits, n_joints)
    B = curve.batch_size
    if isinstance(theta_x0, str):
        if theta_x0 not in OBJECTIVES:
            raise ValueError(f"theta_x0 must be a number or one of {OBJECTIVES}, got {theta_x0!r}")
        roll = None
    elif single and isinstance(theta_x0, (int, float)):
        roll = float(theta_x0)
        if not math.isfinite(roll):
            raise ValueError("theta_x0 must be finite")
        roll = np.array([roll])
    else:
        roll = np.asarray(theta_x0, dtype=float)
        roll = np.full(B, float(roll)) if roll.ndim == 0 else np.broadcast_to(roll, (B,)).copy()
        if not np.isfinite(roll).all():
            raise ValueError("theta_x0 must be finite")

    # --- subproblem 1
    if method == "bisection":
        sig = np.stack(
            [
                _place_bisection(curve[b], lengths, t_a, t_b, dt, n_joints, None if single else b)
                for b in range(B)
            ]
        )
        fallback = np.zeros(B, bool)
        q = curve(sig)  # (B, M+1, 3) distinct joint points
    else:
        guess = _warm_guess(warm_start, B, n_joints, t_a, t_b)
        sig, q, fallback = _place_fast(curve, lengths, t_a, t_b, dt, n_joints, guess, single)

    # --- subproblem 2
    if method == "fast" and B == 1 and theta_x0 != "joint_margin":
        upright = roll is None
        tz, ty, r, pitch, yaw, ok = _kernels.chain_angles(
            q[0], 0.0 if upright else float(roll[0]), upright, _DEGENERATE
        )
        if not ok:  # a link near a pitch axis: the reference recursion
            _, pitch, yaw = _angles_reference(q[0], r)
        if single:
            n = 2 * M
            angles = np.zeros(n)
            angles[1:-1:2] = pitch
            angles[2:-1:2] = yaw
            if limits is None:
                viol = np.zeros(n, bool)
            else:
                lo, hi = limits
                viol = (angles < lo - 1e-12) | (angles > hi + 1e-12)
                if clip:
                    angles = np.minimum(np.maximum(angles, lo), hi)
            return Fit(
                np.repeat(sig[0], 2)[1:-1],
                np.repeat(q[0], 2, axis=0)[1:-1],
                (tz, ty, r),
                angles,
                viol,
                bool(fallback[0]),
            )
        base = np.array([[tz, ty, r]])
        angles = _assemble(pitch[None], yaw[None])
    else:
        fb = _frame_bases(q)
        if roll is None:
            roll = _choose_roll(fb, theta_x0, limits)
        if method == "bisection":
            pitch, yaw = np.zeros((B, M - 1)), np.zeros((B, M - 1))
            degenerate = np.ones(B, bool)  # the reference recursion for every chain
        else:
            pitch, yaw, degen = _angles_fast(fb, roll[None])
            pitch, yaw, degenerate = pitch[0], yaw[0], degen[0]
        for b in np.flatnonzero(degenerate):
            _, pitch[b], yaw[b] = _angles_reference(q[b], float(roll[b]))
        angles = _assemble(pitch, yaw)
        base = np.empty((B, 3))
        base[:, 0], base[:, 1], base[:, 2] = fb.tz, fb.ty, roll

    # --- expand to N joints (joints 2m and 2m+1 coincide), limits
    t_full = np.repeat(sig, 2, axis=1)[:, 1:-1]
    points = np.repeat(q, 2, axis=1)[:, 1:-1]
    if limits is not None:
        lo, hi = limits
        viol = (angles < lo - 1e-12) | (angles > hi + 1e-12)
        if clip:
            angles = np.clip(angles, lo, hi)
    else:
        viol = np.zeros(angles.shape, dtype=bool)
    out = BatchFit(t_full, points, base, angles, viol, fallback)
    return out[0] if single else out
