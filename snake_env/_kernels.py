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
def _horner9(c: np.ndarray, top: int, x: float, out: np.ndarray) -> None:
    """``out[j] = sum_(r <= top) x^r c[r, j]`` for the nine columns j (p, p', p'').

    Horner's rule with the nine accumulators in registers.
    """
    h0, h1, h2 = c[top, 0], c[top, 1], c[top, 2]
    h3, h4, h5 = c[top, 3], c[top, 4], c[top, 5]
    h6, h7, h8 = c[top, 6], c[top, 7], c[top, 8]
    for r in range(top - 1, -1, -1):
        h0 = h0 * x + c[r, 0]
        h1 = h1 * x + c[r, 1]
        h2 = h2 * x + c[r, 2]
        h3 = h3 * x + c[r, 3]
        h4 = h4 * x + c[r, 4]
        h5 = h5 * x + c[r, 5]
        h6 = h6 * x + c[r, 6]
        h7 = h7 * x + c[r, 7]
        h8 = h8 * x + c[r, 8]
    out[0], out[1], out[2] = h0, h1, h2
    out[3], out[4], out[5] = h3, h4, h5
    out[6], out[7], out[8] = h6, h7, h8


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
            o = out[b, i]
            _horner9(coef[b], n, tc, o)
            over = ti - tc
            if extend and over != 0.0:
                for j in range(3):
                    o[j] += over * end_tangent[b, j]
                if over > 0.0:
                    o[6] = o[7] = o[8] = 0.0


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


@njit(**_JIT)
def hermite_eval_d2(coef: np.ndarray, t: np.ndarray, h: float, n: int, out: np.ndarray) -> None:
    """Piecewise quintic Hermite curves: points, first and second derivatives.

    ``coef`` ``(B n, 6, 9)``: per step ``i`` of curve ``b`` (row ``b n + i``) the coefficients
    of ``x^0..x^5`` of p, p' and p'' (columns 0-2, 3-5, 6-8) with ``x = s / h - i``; ``t``
    ``(B, m)`` arc lengths. Outside ``[0, n h]`` the curve runs straight along its end tangent.
    ``out`` ``(B, m, 9)`` receives p, p', p''.
    """
    B, m = t.shape
    inv_h = 1.0 / h
    last = n - 1.0
    for b in range(B):
        for j in range(m):
            u = t[b, j] * inv_h
            if not u > 0.0:  # NaN too
                ui = 0.0
            elif u > last:
                ui = last
            else:
                ui = u
            i = int(ui)
            x = u - i
            xc = x
            if x < 0.0:
                xc = 0.0
            elif x > 1.0:
                xc = 1.0
            ext = (x - xc) * h
            o = out[b, j]
            _horner9(coef[b * n + i], 5, xc, o)
            if ext != 0.0:  # past an end: straight along the end tangent
                for k in range(3):
                    o[k] += ext * o[3 + k]
                o[6] = o[7] = o[8] = 0.0


@njit(**_JIT)
def integrate_planar(
    wz: np.ndarray,
    n: int,
    h: float,
    pos: np.ndarray,
    tan: np.ndarray,
    acc: np.ndarray,
    heading: np.ndarray,
) -> None:
    """Planar curves from bending rates about z (see ``IntegratedCurve``).

    ``wz`` ``(B, 5 n + 1)``: the rates at the two Gauss points of each of the ``2 n`` half steps
    (all left ones, then all right ones), then at the ``n + 1`` nodes. The heading at the half
    nodes is the running Gauss quadrature; positions by composite Simpson over each step.
    Writes ``pos``, ``tan``, ``acc`` ``(B, n + 1, 3)`` and ``heading`` ``(B, n + 1)`` at the
    nodes.
    """
    B = wz.shape[0]
    qh = 0.25 * h  # half of a half step
    h6 = h / 6.0
    for b in range(B):
        th = 0.0
        c0, s0 = 1.0, 0.0
        px = py = 0.0
        for i in range(n + 1):
            if i > 0:
                j = 2 * i - 2  # the two half steps of step i - 1
                tm = th + qh * (wz[b, j] + wz[b, 2 * n + j])
                th = tm + qh * (wz[b, j + 1] + wz[b, 2 * n + j + 1])
                cm, sm = math.cos(tm), math.sin(tm)
                c1, s1 = math.cos(th), math.sin(th)
                px += h6 * (c0 + 4.0 * cm + c1)
                py += h6 * (s0 + 4.0 * sm + s1)
                c0, s0 = c1, s1
            k = wz[b, 4 * n + i]
            pos[b, i, 0], pos[b, i, 1], pos[b, i, 2] = px, py, 0.0
            tan[b, i, 0], tan[b, i, 1], tan[b, i, 2] = c0, s0, 0.0
            acc[b, i, 0], acc[b, i, 1], acc[b, i, 2] = -k * s0, k * c0, 0.0
            heading[b, i] = th


@njit(**_JIT)
def _rodrigues(wx: float, wy: float, wz: float, out: np.ndarray) -> None:
    """``exp([w]x) = (1 - b t^2) I + a [w]x + b w w^T`` into ``out`` (3, 3)."""
    t2 = wx * wx + wy * wy + wz * wz
    t = math.sqrt(t2)
    if t < 1e-4:
        a = 1.0 - t2 / 6.0
        bb = 0.5 - t2 / 24.0
    else:
        a = math.sin(t) / t
        half = math.sin(0.5 * t) / t
        bb = 2.0 * half * half
    d = 1.0 - bb * t2
    out[0, 0] = d + bb * wx * wx
    out[0, 1] = bb * wx * wy - a * wz
    out[0, 2] = bb * wx * wz + a * wy
    out[1, 0] = bb * wy * wx + a * wz
    out[1, 1] = d + bb * wy * wy
    out[1, 2] = bb * wy * wz - a * wx
    out[2, 0] = bb * wz * wx - a * wy
    out[2, 1] = bb * wz * wy + a * wx
    out[2, 2] = d + bb * wz * wz


@njit(**_JIT)
def _mat3(a: np.ndarray, b: np.ndarray, out: np.ndarray) -> None:
    """``out = a @ b`` for 3 x 3 matrices (no BLAS call, no allocation)."""
    for r in range(3):
        a0, a1, a2 = a[r, 0], a[r, 1], a[r, 2]
        for c in range(3):
            out[r, c] = a0 * b[0, c] + a1 * b[1, c] + a2 * b[2, c]


@njit(**_JIT)
def integrate_spatial(
    w: np.ndarray,
    n: int,
    h: float,
    pos: np.ndarray,
    tan: np.ndarray,
    acc: np.ndarray,
    rot: np.ndarray,
) -> None:
    """3-D curves from body-frame bending rates by 4th-order Magnus (see ``IntegratedCurve``).

    ``w`` ``(B, 5 n + 1, 3)`` sampled as in :func:`integrate_planar`. Each half step turns by
    ``exp(hh/2 (w1 + w2) + sqrt(3)/12 hh^2 w1 x w2)``; the node frames are the running
    products, positions composite Simpson over each step with the x axis at the half node.
    Writes ``pos``, ``tan``, ``acc`` ``(B, n + 1, 3)`` and the node frames ``rot``
    ``(B, n + 1, 3, 3)``.
    """
    B = w.shape[0]
    hh = 0.5 * h
    c1 = 0.5 * hh
    c2 = math.sqrt(3.0) / 12.0 * hh * hh
    h6 = h / 6.0
    e_half = np.empty((2, 3, 3))
    R = np.empty((3, 3))
    R2 = np.empty((3, 3))
    step = np.empty((3, 3))
    for b in range(B):
        for r in range(3):
            for c in range(3):
                R[r, c] = 1.0 if r == c else 0.0
        p = np.zeros(3)
        for i in range(n + 1):
            if i > 0:
                for half in range(2):
                    j = 2 * (i - 1) + half
                    ax, ay, az = w[b, j, 0], w[b, j, 1], w[b, j, 2]
                    bx, by, bz = w[b, 2 * n + j, 0], w[b, 2 * n + j, 1], w[b, 2 * n + j, 2]
                    _rodrigues(
                        c1 * (ax + bx) + c2 * (ay * bz - az * by),
                        c1 * (ay + by) + c2 * (az * bx - ax * bz),
                        c1 * (az + bz) + c2 * (ax * by - ay * bx),
                        e_half[half],
                    )
                f = e_half[0]
                # x axis at the half node: R @ first[:, 0]
                mx = R[0, 0] * f[0, 0] + R[0, 1] * f[1, 0] + R[0, 2] * f[2, 0]
                my = R[1, 0] * f[0, 0] + R[1, 1] * f[1, 0] + R[1, 2] * f[2, 0]
                mz = R[2, 0] * f[0, 0] + R[2, 1] * f[1, 0] + R[2, 2] * f[2, 0]
                _mat3(f, e_half[1], step)
                _mat3(R, step, R2)
                p[0] += h6 * (R[0, 0] + 4.0 * mx + R2[0, 0])
                p[1] += h6 * (R[1, 0] + 4.0 * my + R2[1, 0])
                p[2] += h6 * (R[2, 0] + 4.0 * mz + R2[2, 0])
                R[:, :] = R2
            ky, kz = w[b, 4 * n + i, 1], w[b, 4 * n + i, 2]
            for r in range(3):
                pos[b, i, r] = p[r]
                tan[b, i, r] = R[r, 0]
                acc[b, i, r] = kz * R[r, 1] - ky * R[r, 2]
                for c in range(3):
                    rot[b, i, r, c] = R[r, c]


@njit(**_JIT)
def hermite_coefficients(
    pos: np.ndarray, tan: np.ndarray, acc: np.ndarray, basis: np.ndarray, coef: np.ndarray
) -> None:
    """Per-step quintic Hermite coefficients ``coef`` ``(B n, 6, 9)`` from the node values.

    ``basis`` ``(18, 6)``: row ``3 r + q`` is the coefficient of ``x^r`` of the ``q``-th
    derivative in terms of ``(p_0, t_0, g_0, p_1, t_1, g_1)``; column ``3 q + c`` of
    ``coef[b n + i, r]`` is component ``c`` of that derivative on step ``i`` of curve ``b``.
    """
    B, n1 = pos.shape[0], pos.shape[1]
    n = n1 - 1
    for b in range(B):
        for i in range(n):
            row = coef[b * n + i]
            for r in range(6):
                for q in range(3):
                    k = basis[3 * r + q]
                    for c in range(3):
                        row[r, 3 * q + c] = (
                            k[0] * pos[b, i, c]
                            + k[1] * tan[b, i, c]
                            + k[2] * acc[b, i, c]
                            + k[3] * pos[b, i + 1, c]
                            + k[4] * tan[b, i + 1, c]
                            + k[5] * acc[b, i + 1, c]
                        )


@njit(**_JIT)
def arc_length_guess(pts: np.ndarray, grid: np.ndarray, arcs: np.ndarray, out: np.ndarray) -> None:
    """Parameters where the polyline arc length through ``pts`` reaches each of ``arcs``.

    ``pts`` ``(n, 3)`` are the curve points at the increasing parameters ``grid`` ``(n,)``;
    ``arcs`` ``(k,)`` is non-decreasing. Linear interpolation of the parameter against the
    cumulative chord length, clamped to the ends (``np.interp``'s rule); ``out`` ``(k,)``.
    """
    n = grid.shape[0]
    acc = np.empty(n)
    acc[0] = 0.0
    for i in range(1, n):
        dx = pts[i, 0] - pts[i - 1, 0]
        dy = pts[i, 1] - pts[i - 1, 1]
        dz = pts[i, 2] - pts[i - 1, 2]
        acc[i] = acc[i - 1] + math.sqrt(dx * dx + dy * dy + dz * dz)
    j = 0
    for k in range(arcs.shape[0]):
        x = arcs[k]
        if not x > acc[0]:
            out[k] = grid[0]
        elif x >= acc[n - 1]:
            out[k] = grid[n - 1]
        else:
            while acc[j + 1] <= x:
                j += 1
            width = acc[j + 1] - acc[j]
            w = (x - acc[j]) / width if width > 0.0 else 0.0
            out[k] = grid[j] + w * (grid[j + 1] - grid[j])


# -- the robot's chain (no PyBullet: the same kinematics PyBullet integrates) --------------------
@njit(**_JIT)
def chain_kinematics(
    base_pos: np.ndarray,
    base_rot: np.ndarray,
    base_vel: np.ndarray,
    base_omega: np.ndarray,
    q: np.ndarray,
    dq: np.ndarray,
    length: float,
    segments: np.ndarray,
    cross: np.ndarray,
) -> None:
    """Every link's pose and velocity in the pitch-yaw chain from the head's and the joints'.

    Segment frames sit at the joint points with x along the segment, the segment's centre of
    mass at ``x = length / 2``; the cross link between pitch ``q[2k]`` (about the parent's y)
    and yaw ``q[2k + 1]`` (about the cross link's z) sits at the joint point. ``base_pos`` /
    ``base_vel`` are the head segment's centre of mass and its velocity, ``base_rot`` its
    rotation, ``base_omega`` its angular velocity (world frame). Velocities follow
    ``v_b = v_a + w_a x (p_b - p_a)`` and ``w_child = w_parent + dq * axis``.

    ``segments`` ``(M, 12)`` receives, per segment from the head, its centre of mass, its
    x-axis, the centre of mass's velocity and the angular velocity; ``cross`` ``(M - 1, 6)``
    the cross links' positions and velocities.
    """
    half = 0.5 * length
    R = base_rot.copy()
    w = base_omega.copy()
    tmp = np.empty((3, 3))
    # the frame origin (joint point) of the current segment and its velocity
    p = np.empty(3)
    v = np.empty(3)
    for r in range(3):
        p[r] = base_pos[r] - half * R[r, 0]
    v[0] = base_vel[0] - (w[1] * half * R[2, 0] - w[2] * half * R[1, 0])
    v[1] = base_vel[1] - (w[2] * half * R[0, 0] - w[0] * half * R[2, 0])
    v[2] = base_vel[2] - (w[0] * half * R[1, 0] - w[1] * half * R[0, 0])
    for r in range(3):
        segments[0, r] = base_pos[r]
        segments[0, 3 + r] = R[r, 0]
        segments[0, 6 + r] = base_vel[r]
        segments[0, 9 + r] = w[r]
    n_pairs = q.shape[0] // 2
    for k in range(n_pairs):
        # move to the next joint point: length along x
        ax, ay, az = length * R[0, 0], length * R[1, 0], length * R[2, 0]
        v[0] += w[1] * az - w[2] * ay
        v[1] += w[2] * ax - w[0] * az
        v[2] += w[0] * ay - w[1] * ax
        p[0] += ax
        p[1] += ay
        p[2] += az
        # pitch about the current y axis (unchanged by the rotation itself)
        c, s = math.cos(q[2 * k]), math.sin(q[2 * k])
        for r in range(3):
            w[r] += dq[2 * k] * R[r, 1]
            x0, z0 = R[r, 0], R[r, 2]
            tmp[r, 0] = c * x0 - s * z0
            tmp[r, 2] = s * x0 + c * z0
            tmp[r, 1] = R[r, 1]
        for r in range(3):
            cross[k, r] = p[r]
            cross[k, 3 + r] = v[r]
        # yaw about the cross link's z axis
        c, s = math.cos(q[2 * k + 1]), math.sin(q[2 * k + 1])
        for r in range(3):
            w[r] += dq[2 * k + 1] * tmp[r, 2]
            x0, y0 = tmp[r, 0], tmp[r, 1]
            R[r, 0] = c * x0 + s * y0
            R[r, 1] = -s * x0 + c * y0
            R[r, 2] = tmp[r, 2]
        # the segment's centre of mass
        hx, hy, hz = half * R[0, 0], half * R[1, 0], half * R[2, 0]
        seg = segments[k + 1]
        seg[0] = p[0] + hx
        seg[1] = p[1] + hy
        seg[2] = p[2] + hz
        for r in range(3):
            seg[3 + r] = R[r, 0]
            seg[9 + r] = w[r]
        seg[6] = v[0] + w[1] * hz - w[2] * hy
        seg[7] = v[1] + w[2] * hx - w[0] * hz
        seg[8] = v[2] + w[0] * hy - w[1] * hx


@njit(**_JIT)
def chain_com_state(
    base_pos: np.ndarray,
    base_rot: np.ndarray,
    base_vel: np.ndarray,
    base_omega: np.ndarray,
    q: np.ndarray,
    dq: np.ndarray,
    length: float,
    weights: np.ndarray,
    out: np.ndarray,
) -> None:
    """Centre-of-mass position and velocity of the pitch-yaw chain from its joint state.

    The links' states are :func:`chain_kinematics`'s; ``weights`` are the link masses over the
    total, base first then PyBullet link order (cross, segment, cross, ...). ``out``
    ``(2, 3)``: the position, then the velocity.
    """
    n_pairs = q.shape[0] // 2
    segments = np.empty((n_pairs + 1, 12))
    cross = np.empty((n_pairs, 6))
    chain_kinematics(base_pos, base_rot, base_vel, base_omega, q, dq, length, segments, cross)
    for r in range(3):
        out[0, r] = weights[0] * segments[0, r]
        out[1, r] = weights[0] * segments[0, 6 + r]
    for k in range(n_pairs):
        wc, ws = weights[1 + 2 * k], weights[2 + 2 * k]
        for r in range(3):
            out[0, r] += wc * cross[k, r] + ws * segments[k + 1, r]
            out[1, r] += wc * cross[k, 3 + r] + ws * segments[k + 1, 6 + r]


@njit(**_JIT)
def speed_limited_blend(
    start: np.ndarray, targets: np.ndarray, blend: np.ndarray, max_step: float, out: np.ndarray
) -> None:
    """Set points ``out`` ``(n, J)`` blending ``start`` into ``targets`` at a speed limit.

    Per joint, ``d_i = blend_i |delta|`` and ``c_i = start + sign (i m + min(0, min_{j <= i}
    (d_j - j m)))`` with ``m = max_step`` (the closed form of the follower ``c_i = c_(i-1) +
    clip(p_i - c_(i-1), +-m)``; :meth:`snake_env.control.TargetInterpolator.plan` documents
    it), in the same floating-point operations as the numpy expression it replaced.
    """
    n, J = blend.shape[0], start.shape[0]
    for j in range(J):
        delta = targets[j] - start[j]
        sign = -1.0 if delta < 0 else 1.0
        mag = abs(delta)
        run = math.inf
        for i in range(n):
            steps = max_step * (i + 1)
            gap = blend[i] * mag - steps
            if gap < run:
                run = gap
            out[i, j] = start[j] + sign * (steps + min(run, 0.0))


@njit(**_JIT)
def speed_limited_hermite(
    start: np.ndarray,
    start_rate: np.ndarray,
    targets: np.ndarray,
    target_rate: np.ndarray,
    period: float,
    max_step: float,
    out: np.ndarray,
) -> None:
    """Cubic Hermite set points ``out`` ``(n, J)``, followed at a speed limit.

    The segment runs from ``(start, start_rate)`` to ``(targets, target_rate)`` over
    ``period`` seconds (``T``). Substep ``i`` (``s = (i + 1) / n``) aims at ``p = h00 start +
    h10 T v0 + h01 targets + h11 T v1`` with ``h00 = 2s^3 - 3s^2 + 1``, ``h10 = s^3 - 2s^2 +
    s``, ``h01 = 3s^2 - 2s^3``, ``h11 = s^3 - s^2``, and the set point follows ``c_i =
    c_(i-1) + clip(p - c_(i-1), +-max_step)``. With both rates zero this is the smoothstep.
    """
    n, J = out.shape[0], start.shape[0]
    for j in range(J):
        c = start[j]
        a0 = start[j]
        b0 = period * start_rate[j]
        a1 = targets[j]
        b1 = period * target_rate[j]
        for i in range(n):
            s = (i + 1) / n
            s2 = s * s
            s3 = s2 * s
            p = (2 * s3 - 3 * s2 + 1) * a0 + (s3 - 2 * s2 + s) * b0
            p += (3 * s2 - 2 * s3) * a1 + (s3 - s2) * b1
            d = p - c
            if d > max_step:
                d = max_step
            elif d < -max_step:
                d = -max_step
            c += d
            out[i, j] = c


@njit(**_JIT)
def parallel_transport(unit: np.ndarray, first: np.ndarray, out: np.ndarray) -> None:
    """Carry the normal ``first`` ``(B, 3)`` along unit tangents ``unit`` ``(B, m, 3)``.

    ``out[b, i]`` is ``out[b, i - 1]`` rotated by the rotation that takes tangent ``i - 1`` to
    tangent ``i`` (Rodrigues, about their cross product), re-orthogonalized against tangent
    ``i`` and normalized: the y axis of a rotation-minimizing (Bishop) frame.
    """
    B, m = unit.shape[0], unit.shape[1]
    for b in range(B):
        vx, vy, vz = first[b, 0], first[b, 1], first[b, 2]
        out[b, 0, 0], out[b, 0, 1], out[b, 0, 2] = vx, vy, vz
        for i in range(1, m):
            ax, ay, az = unit[b, i - 1, 0], unit[b, i - 1, 1], unit[b, i - 1, 2]
            bx, by, bz = unit[b, i, 0], unit[b, i, 1], unit[b, i, 2]
            nx, ny, nz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
            sin = math.sqrt(nx * nx + ny * ny + nz * nz)
            cos = ax * bx + ay * by + az * bz
            if sin > 1e-12:
                nx, ny, nz = nx / sin, ny / sin, nz / sin
                dot = nx * vx + ny * vy + nz * vz
                cx, cy, cz = ny * vz - nz * vy, nz * vx - nx * vz, nx * vy - ny * vx
                vx = vx * cos + cx * sin + nx * dot * (1.0 - cos)
                vy = vy * cos + cy * sin + ny * dot * (1.0 - cos)
                vz = vz * cos + cz * sin + nz * dot * (1.0 - cos)
            d = vx * bx + vy * by + vz * bz
            vx, vy, vz = vx - d * bx, vy - d * by, vz - d * bz
            n = math.sqrt(vx * vx + vy * vy + vz * vz)
            vx, vy, vz = vx / n, vy / n, vz / n
            out[b, i, 0], out[b, i, 1], out[b, i, 2] = vx, vy, vz


@njit(**_JIT)
def _slip(contacts: np.ndarray, i: int, segments: np.ndarray, r: int) -> tuple:
    """The velocity of contact ``i``'s point on segment ``r`` in the contact's tangent plane.

    ``v = v_s + w_s x (p - c)`` minus its part along the normal (the layouts of
    :func:`coulomb_friction`).
    """
    nx, ny, nz = contacts[i, 4], contacts[i, 5], contacts[i, 6]
    dx = contacts[i, 1] - segments[r, 0]
    dy = contacts[i, 2] - segments[r, 1]
    dz = contacts[i, 3] - segments[r, 2]
    wx, wy, wz = segments[r, 9], segments[r, 10], segments[r, 11]
    vx = segments[r, 6] + wy * dz - wz * dy
    vy = segments[r, 7] + wz * dx - wx * dz
    vz = segments[r, 8] + wx * dy - wy * dx
    vn = vx * nx + vy * ny + vz * nz
    vx -= vn * nx
    vy -= vn * ny
    vz -= vn * nz
    return vx, vy, vz


@njit(**_JIT)
def coulomb_friction(
    contacts: np.ndarray,
    segments: np.ndarray,
    mu_axial: float,
    mu_lateral: float,
    eps: float,
    out: np.ndarray,
    mu_backward: float = -1.0,
) -> None:
    """Anisotropic Coulomb friction at each contact, per axis of the segment, regularized.

    Row ``i`` of ``contacts`` ``(k, 8)`` is one contact: the PyBullet link index of the segment
    it touches, the point (world), the surface normal (into the snake) and the normal force
    ``N`` (N). Row ``r`` of ``segments`` ``(M, 12)`` is segment ``r`` (PyBullet link
    ``2 r - 1``, the head ``-1``) as :func:`chain_kinematics` gives it: its centre of mass
    ``c``, x-axis, velocity ``v_s`` and angular velocity ``w_s``. The point's velocity
    ``v = v_s + w_s x (p - c)`` is split in the tangent plane along the segment's axis ``t``
    (its frame's x projected on the plane) and across it ``s = n x t``; each part meets its
    own coefficient,

        f = -N (mu_axial sat(v_t) t + mu_lateral sat(v_s) s),  sat(v) = v / sqrt(v^2 + eps^2),

    Coulomb's law with the sign smoothed over ``eps`` (m/s). ``mu_backward >= 0`` replaces
    ``mu_axial`` while the point slides tail-first (``v_t > 0``: a segment's x axis points to
    the tail), a directional law like a snake's ventral scales; the default ``-1`` keeps
    ``mu_axial`` both ways. A segment standing on its end (its axis within 1e-6 of the normal)
    gets ``mu_lateral`` in every tangent direction.
    ``out`` ``(k, 3)`` receives the world-frame forces.
    """
    for i in range(contacts.shape[0]):
        r = (int(contacts[i, 0]) + 1) // 2
        nx, ny, nz = contacts[i, 4], contacts[i, 5], contacts[i, 6]
        vx, vy, vz = _slip(contacts, i, segments, r)
        ax, ay, az = segments[r, 3], segments[r, 4], segments[r, 5]
        an = ax * nx + ay * ny + az * nz
        ax -= an * nx
        ay -= an * ny
        az -= an * nz
        a = math.sqrt(ax * ax + ay * ay + az * az)
        f = contacts[i, 7]
        if a < 1e-6:
            g = -f * mu_lateral / math.sqrt(vx * vx + vy * vy + vz * vz + eps * eps)
            out[i, 0] = g * vx
            out[i, 1] = g * vy
            out[i, 2] = g * vz
            continue
        ax /= a
        ay /= a
        az /= a
        sx = ny * az - nz * ay
        sy = nz * ax - nx * az
        sz = nx * ay - ny * ax
        vt = vx * ax + vy * ay + vz * az
        vs = vx * sx + vy * sy + vz * sz
        mu_t = mu_backward if (vt > 0.0 and mu_backward >= 0.0) else mu_axial
        ft = -f * mu_t * vt / math.sqrt(vt * vt + eps * eps)
        fs = -f * mu_lateral * vs / math.sqrt(vs * vs + eps * eps)
        out[i, 0] = ft * ax + fs * sx
        out[i, 1] = ft * ay + fs * sy
        out[i, 2] = ft * az + fs * sz


@njit(**_JIT)
def isotropic_friction(
    contacts: np.ndarray, segments: np.ndarray, mu: float, eps: float, out: np.ndarray
) -> None:
    """Isotropic Coulomb friction at each contact, regularized (a skin on a pole).

    ``f = -mu N v / sqrt(|v|^2 + eps^2)`` with ``v`` the point's slip in the tangent plane
    (the layouts of :func:`coulomb_friction`), so ``|f| <= mu N`` in every direction.
    """
    for i in range(contacts.shape[0]):
        r = (int(contacts[i, 0]) + 1) // 2
        vx, vy, vz = _slip(contacts, i, segments, r)
        g = -contacts[i, 7] * mu / math.sqrt(vx * vx + vy * vy + vz * vz + eps * eps)
        out[i, 0] = g * vx
        out[i, 1] = g * vy
        out[i, 2] = g * vz


@njit(**_JIT)
def _chain_state(
    base: np.ndarray,
    twist_prev: np.ndarray,
    ahead: float,
    joints: np.ndarray,
    set_point: np.ndarray,
    set_point_rate: np.ndarray,
    kp_rate: float,
    max_speed: float,
    length: float,
    segments: np.ndarray,
    cross: np.ndarray,
) -> None:
    """The chain's kinematics at ``ahead`` into the update (:func:`ground_friction`'s first part).

    Fills ``segments`` and ``cross`` (:func:`chain_kinematics`) and replaces ``twist_prev``.
    """
    # the rotation matrix as Bullet's btMatrix3x3::setRotation computes it
    x, y, z, w = base[3], base[4], base[5], base[6]
    s = 2.0 / (x * x + y * y + z * z + w * w)
    xs, ys, zs = x * s, y * s, z * s
    wx, wy, wz = w * xs, w * ys, w * zs
    xx, xy, xz = x * xs, x * ys, x * zs
    yy, yz, zz = y * ys, y * zs, z * zs
    rot = np.empty((3, 3))
    rot[0, 0] = 1.0 - (yy + zz)
    rot[0, 1] = xy - wz
    rot[0, 2] = xz + wy
    rot[1, 0] = xy + wz
    rot[1, 1] = 1.0 - (xx + zz)
    rot[1, 2] = yz - wx
    rot[2, 0] = xz - wy
    rot[2, 1] = yz + wx
    rot[2, 2] = 1.0 - (xx + yy)
    vel = base[7:10].copy()
    omega = base[10:13].copy()
    n = joints.shape[1]
    q = joints[0].copy()
    dq = joints[1].copy()
    if ahead > 0.0:
        had = twist_prev[6] > 0.0
        for r in range(3):
            pv, pw = twist_prev[r], twist_prev[3 + r]
            twist_prev[r], twist_prev[3 + r] = vel[r], omega[r]
            if had:
                vel[r] += ahead * (vel[r] - pv)
                omega[r] += ahead * (omega[r] - pw)
        twist_prev[6] = 1.0
        for j in range(n):
            aim = set_point_rate[j] + kp_rate * (set_point[j] - q[j])
            aim = min(max(aim, -max_speed), max_speed)
            dq[j] += ahead * (aim - dq[j])
    chain_kinematics(base[0:3], rot, vel, omega, q, dq, length, segments, cross)


@njit(**_JIT)
def ground_friction(
    base: np.ndarray,
    twist_prev: np.ndarray,
    ahead: float,
    joints: np.ndarray,
    set_point: np.ndarray,
    set_point_rate: np.ndarray,
    kp_rate: float,
    max_speed: float,
    length: float,
    contacts: np.ndarray,
    segments: np.ndarray,
    cross: np.ndarray,
    mu_axial: float,
    mu_lateral: float,
    eps: float,
    out: np.ndarray,
    mu_backward: float = -1.0,
) -> None:
    """The friction forces of every contact from the raw state, in one call.

    ``base`` ``(13,)`` is the head's centre of mass (3), orientation quaternion (x, y, z, w),
    velocity (3) and angular velocity (3), world frame, as PyBullet reports them;
    ``twist_prev`` ``(7,)`` the velocity and angular velocity of the update before with a flag
    (index 6: 1 if set), replaced by this update's. ``ahead`` in [0, 1] says how far into the
    update the velocities are taken: 0 the state's (the update's start), 1 the head's twist
    extrapolated linearly from the two updates and each joint at the rate its motor aims for,
    ``set_point_rate + kp_rate (set_point - q)`` clamped at ``max_speed`` (the update's end,
    ``"predicted"``), 0.5 halfway between (``"midpoint"``). ``joints`` ``(2, n)``
    holds the joint positions and velocities. Then :func:`chain_kinematics` and
    :func:`coulomb_friction` fill ``out`` ``(k, 3)``.
    """
    _chain_state(
        base,
        twist_prev,
        ahead,
        joints,
        set_point,
        set_point_rate,
        kp_rate,
        max_speed,
        length,
        segments,
        cross,
    )
    coulomb_friction(contacts, segments, mu_axial, mu_lateral, eps, out, mu_backward)


@njit(**_JIT)
def spring_contacts(
    segments: np.ndarray,
    radius: float,
    half: float,
    stiffness: float,
    damping: float,
    table: np.ndarray,
) -> int:
    """The contacts of the capsules with the plane z = 0 as a spring-damper, into ``table``.

    Segment ``r`` (a row of ``segments``, :func:`chain_kinematics`' layout) is a capsule of
    ``radius`` whose axis runs ``half`` either side of its centre of mass along its x-axis. Each
    end sphere whose centre is less than ``radius`` above the plane touches it at its lowest
    point ``p`` with the normal force ``N = stiffness d - damping v_n`` (``d`` the depth of
    the sphere in the plane, ``v_n`` the upward velocity of ``p``), when positive. Rows of
    ``table`` ``(2 M, 8)`` are :func:`coulomb_friction`'s contacts (link, point, normal ``+z``,
    ``N``); returns how many were filled.
    """
    k = 0
    for r in range(segments.shape[0]):
        cx, cy, cz = segments[r, 0], segments[r, 1], segments[r, 2]
        for side in (-half, half):
            px = cx + side * segments[r, 3]
            py = cy + side * segments[r, 4]
            ez = cz + side * segments[r, 5]
            depth = radius - ez
            if depth <= 0.0:
                continue
            dx, dy = px - cx, py - cy
            vn = segments[r, 8] + segments[r, 9] * dy - segments[r, 10] * dx
            normal = stiffness * depth - damping * vn
            if normal <= 0.0:
                continue
            table[k, 0] = -1.0 if r == 0 else 2.0 * r - 1.0
            table[k, 1], table[k, 2], table[k, 3] = px, py, ez - radius
            table[k, 4], table[k, 5], table[k, 6] = 0.0, 0.0, 1.0
            table[k, 7] = normal
            k += 1
    return k


@njit(**_JIT)
def spring_ground(
    base: np.ndarray,
    twist_prev: np.ndarray,
    ahead: float,
    joints: np.ndarray,
    set_point: np.ndarray,
    set_point_rate: np.ndarray,
    kp_rate: float,
    max_speed: float,
    length: float,
    radius: float,
    stiffness: float,
    damping: float,
    segments: np.ndarray,
    cross: np.ndarray,
    mu_axial: float,
    mu_lateral: float,
    eps: float,
    table: np.ndarray,
    out: np.ndarray,
    mu_backward: float = -1.0,
) -> int:
    """The plane z = 0's contacts and their forces (normal and friction) in one call.

    :func:`ground_friction`'s kinematics, then :func:`spring_contacts` fills the first ``k``
    rows of ``table`` and :func:`coulomb_friction` the first ``k`` of ``out``, to which the
    normal force is added (``out`` is the whole force at each contact, world frame). The
    contact's position is the state's; its velocity (the damper's and the friction's) is taken
    ``ahead`` into the update. Returns ``k``.
    """
    _chain_state(
        base,
        twist_prev,
        ahead,
        joints,
        set_point,
        set_point_rate,
        kp_rate,
        max_speed,
        length,
        segments,
        cross,
    )
    k = spring_contacts(segments, radius, length / 2 - radius, stiffness, damping, table)
    coulomb_friction(table[:k], segments, mu_axial, mu_lateral, eps, out[:k], mu_backward)
    for i in range(k):
        out[i, 2] += table[i, 7]
    return k
