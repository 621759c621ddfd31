"""Compiled inner loops of the discretizer (numba, no Python objects).

These are the per-joint recurrences of one chain, which numpy cannot vectorize (each joint
depends on the one before) and which cost a few hundred tiny numpy or Python-float operations
per fit otherwise. Each function is the plain loop of the formula documented where it is used
in :mod:`snake_env.discretization`; compiled once per machine (``cache=True`` keeps the machine
code in ``__pycache__``). ``error_model="numpy"``: a division by zero gives inf/NaN, which the
callers check, instead of raising.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_JIT = {"cache": True, "error_model": "numpy", "nogil": True}


@njit(**_JIT)
def chain_newton_step(pts: np.ndarray, tan: np.ndarray, lengths: np.ndarray, out: np.ndarray):
    """Newton step of one chain of chord equations.

    ``d_0 = 0``, ``d_(k+1) = ((L_k - |D|) |D| + (D . p'_k) d_k) / (D . p'_(k+1))`` with
    ``D = p_(k+1) - p_k``; ``pts`` and ``tan`` are ``(n, 3)``, ``out`` ``(n,)`` receives the
    step. Returns ``max |d|``, or NaN when a step is not finite.
    """
    n = pts.shape[0]
    out[0] = 0.0
    d = 0.0
    step = 0.0
    for k in range(n - 1):
        dx = pts[k + 1, 0] - pts[k, 0]
        dy = pts[k + 1, 1] - pts[k, 1]
        dz = pts[k + 1, 2] - pts[k, 2]
        dist = math.sqrt(dx * dx + dy * dy + dz * dz)
        at = dx * tan[k, 0] + dy * tan[k, 1] + dz * tan[k, 2]
        bt = dx * tan[k + 1, 0] + dy * tan[k + 1, 1] + dz * tan[k + 1, 2]
        d = ((lengths[k] - dist) * dist + at * d) / bt
        if not math.isfinite(d):
            return math.nan
        out[k + 1] = d
        a = abs(d)
        if a > step:
            step = a
    return step


@njit(**_JIT)
def chain_angles(q: np.ndarray, theta_x0: float, upright: bool, degenerate: float):
    """Base and joint angles of one chain of distinct joints ``q`` ``(M + 1, 3)``.

    Theorem 4.2 with only the block's y axis carried along (see ``_angles_fast``); with
    ``upright`` the roll is the one that keeps the head's z axis closest to world z.

    Returns:
        ``(theta_z0, theta_y0, theta_x0, pitch (M-1,), yaw (M-1,), ok)``; ``ok`` is False when
        a link lies within ``degenerate`` of a pitch axis (the caller redoes the chain with
        the reference recursion).
    """
    M = q.shape[0] - 1
    pitch = np.empty(M - 1)
    yaw = np.empty(M - 1)
    dx0 = q[1, 0] - q[0, 0]
    dy0 = q[1, 1] - q[0, 1]
    dz0 = q[1, 2] - q[0, 2]
    nrm = math.sqrt(dx0 * dx0 + dy0 * dy0 + dz0 * dz0)
    xx, xy, xz = dx0 / nrm, dy0 / nrm, dz0 / nrm
    hxy = math.hypot(xx, xy)
    tz = math.atan2(xy, xx)
    ty = math.atan2(-xz, hxy)
    cz, sz = math.cos(tz), math.sin(tz)
    cy, sy = hxy, -xz  # cos and sin of theta_y0 (unit link vector)
    if upright:  # the head z axis -sin(r) y0 + cos(r) z0 with y0 = (-sz, cz, 0)
        theta_x0 = 0.0 + math.atan2(0.0, cy) if cy > 1e-12 else 0.0
    c, s = math.cos(theta_x0), math.sin(theta_x0)
    y0, y1, y2 = -c * sz + s * cz * sy, c * cz + s * sz * sy, s * cy
    for k in range(1, M):
        ex = q[k + 1, 0] - q[k, 0]
        ey = q[k + 1, 1] - q[k, 1]
        ez = q[k + 1, 2] - q[k, 2]
        nrm = math.sqrt(ex * ex + ey * ey + ez * ez)
        ex, ey, ez = ex / nrm, ey / nrm, ez / nrm
        dx = ex * xx + ey * xy + ez * xz
        dy = ex * y0 + ey * y1 + ez * y2
        # e . z_old with z_old = x_old x y_old
        dz = ex * (xy * y2 - xz * y1) + ey * (xz * y0 - xx * y2) + ez * (xx * y1 - xy * y0)
        h = math.hypot(dx, dz)
        if h < degenerate:
            return tz, ty, theta_x0, pitch, yaw, False
        pitch[k - 1] = math.atan2(-dz, dx)
        yaw[k - 1] = math.atan2(dy, h)
        y0, y1, y2 = (y0 - dy * ex) / h, (y1 - dy * ey) / h, (y2 - dy * ez) / h
        xx, xy, xz = ex, ey, ez
    return tz, ty, theta_x0, pitch, yaw, True


@njit(**_JIT)
def bezier_eval_d2(
    coef: np.ndarray, t: np.ndarray, extend: bool, end_tangent: np.ndarray, out: np.ndarray
) -> None:
    """Points, first and second derivatives of Bezier curves in power form, by Horner's rule.

    ``coef`` ``(B, n + 1, 9)``: monomial coefficients of p (columns 0-2), p' (3-5) and p''
    (6-8); ``t`` ``(B, m)``, clamped to ``[0, 1]``; with ``extend`` the curve runs on past
    ``t = 1`` along ``end_tangent`` ``(B, 3)`` (a straight tail: p'' = 0 there). ``out``
    ``(B, m, 9)`` receives p, p' and p'' (written in place: returning arrays costs more than
    the loop for small ``m``).
    """
    B, m = t.shape
    n = coef.shape[1] - 1
    for b in range(B):
        for i in range(m):
            ti = t[b, i]
            tc = min(max(ti, 0.0), 1.0)
            for j in range(9):
                out[b, i, j] = coef[b, n, j]
            for k in range(n - 1, -1, -1):
                for j in range(9):
                    out[b, i, j] = out[b, i, j] * tc + coef[b, k, j]
            over = ti - tc
            if extend and over != 0.0:
                for j in range(3):
                    out[b, i, j] += over * end_tangent[b, j]
                if over > 0.0:
                    for j in range(6, 9):
                        out[b, i, j] = 0.0


@njit(**_JIT)
def arc_excess_back(
    sig: np.ndarray, tan: np.ndarray, lengths: np.ndarray, dt: float, weights: np.ndarray
) -> np.ndarray:
    """How far before each joint the verification window of its link must start ``(B, M)``.

    The arc of link ``k`` by 4-point Gauss-Legendre quadrature (``tan`` ``(B, 4 M, 3)`` at the
    quadrature points of ``[s_k, s_(k+1)]``, ``weights`` on ``[-1, 1]``); its excess over
    ``L_k`` lies just before the joint and is covered at no less than half the smallest speed
    seen on the link: ``2 excess / v_min + dt`` (NaN or inf: the whole link).
    """
    B, n = sig.shape
    M = n - 1
    back = np.empty((B, M))
    for b in range(B):
        for k in range(M):
            integral = 0.0
            v_min = math.inf
            for g in range(4):
                i = 4 * k + g
                v = math.sqrt(tan[b, i, 0] ** 2 + tan[b, i, 1] ** 2 + tan[b, i, 2] ** 2)
                integral += v * weights[g]
                v_min = min(v_min, v)
            excess = 0.5 * (sig[b, k + 1] - sig[b, k]) * integral - lengths[k]
            if not excess > 0.0:  # NaN too, as np.fmax(excess, 0)
                excess = 0.0
            back[b, k] = 2.0 * excess / v_min + dt
    return back


@njit(**_JIT)
def window_starts(sig: np.ndarray, back: np.ndarray, at: np.ndarray) -> np.ndarray:
    """Lower ends ``(B, M)`` of the windows ``[s_(k+1) - back, s_(k+1))`` clipped to the link.

    ``back`` was measured at the parameters ``at``; every joint that moved since widens the
    window by twice its move.
    """
    B, n = sig.shape
    lo = np.empty((B, n - 1))
    for b in range(B):
        for k in range(n - 1):
            w = back[b, k] + 2.0 * (abs(sig[b, k] - at[b, k]) + abs(sig[b, k + 1] - at[b, k + 1]))
            width = sig[b, k + 1] - sig[b, k]
            lo[b, k] = sig[b, k + 1] - (w if w < width else width)
    return lo


@njit(**_JIT)
def window_samples(lo: np.ndarray, hi: np.ndarray, dt: float, margin: float):
    """Samples ``lo + j dt < hi - margin`` of every link window, packed per curve.

    Returns ``t`` ``(B, S)`` (rows padded with their first window start) and the link of every
    sample ``(B, S)`` (-1 for padding); ``S = 0`` when no window holds a sample.
    """
    B, M = lo.shape
    counts = np.zeros(B, np.int64)
    for b in range(B):
        for k in range(M):
            end = hi[b, k] - margin
            j = 0
            while lo[b, k] + j * dt < end:
                j += 1
            counts[b] += j
    S = counts.max() if B > 0 else 0
    t = np.empty((B, S))
    link = np.full((B, S), -1, np.int64)
    for b in range(B):
        t[b, :] = lo[b, 0]
        s = 0
        for k in range(M):
            end = hi[b, k] - margin
            j = 0
            while True:
                x = lo[b, k] + j * dt
                if not x < end:
                    break
                t[b, s] = x
                link[b, s] = k
                s += 1
                j += 1
    return t, link


@njit(**_JIT)
def first_long_chord(q: np.ndarray, pts: np.ndarray, link: np.ndarray, lim2: np.ndarray):
    """Per curve, the first link whose chord from ``q[:, k]`` exceeds its limit at a sample.

    ``pts`` ``(B, S, 3)`` are the curve points of the samples of :func:`window_samples`,
    ``lim2`` the squared chord limits; -1 where no sample is too far.
    """
    B, S = link.shape
    bad = np.full(B, -1, np.int64)
    for b in range(B):
        for s in range(S):
            k = link[b, s]
            if k < 0 or (bad[b] >= 0 and k >= bad[b]):
                continue
            dx = pts[b, s, 0] - q[b, k, 0]
            dy = pts[b, s, 1] - q[b, k, 1]
            dz = pts[b, s, 2] - q[b, k, 2]
            if dx * dx + dy * dy + dz * dz > lim2[k]:
                bad[b] = k
    return bad
