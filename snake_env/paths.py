"""Planar paths for the path-following task: seeded lines, arcs and S-bends (numpy only).

A :class:`PlanarPath` is a dense polyline on the ground with its arc length. The random ones
(:func:`random_path`) start at a given point and heading and chain pieces drawn from three
kinds until the requested length is reached:

- ``line``: straight, 0.5..1.5 body lengths;
- ``arc``: radius 1..2 body lengths, turning 30..90 deg either way;
- ``s_bend``: two arcs of one radius (1..2 body lengths) turning 30..60 deg one way, then back.

The tightest turn (radius one body length) is one a serpenoid snake can follow by biasing its
curvature (``turn`` = 1 rad over the body). Projection (:meth:`PlanarPath.project`) searches a
window of the polyline around the previous projection, so a path that comes back near itself
does not make the progress jump.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ArrayF = np.ndarray

#: Kinds of pieces a random path is made of.
PIECES = ("line", "arc", "s_bend")


@dataclass(frozen=True)
class PlanarPath:
    """A polyline ``points`` ``(n, 2)`` (m) with cumulative arc length ``s`` ``(n,)``."""

    points: ArrayF
    s: ArrayF

    @property
    def length(self) -> float:
        """Total arc length (m)."""
        return float(self.s[-1])

    def point_at(self, s: ArrayF | float) -> ArrayF:
        """Points at arc lengths ``s`` (clamped to the path), ``(..., 2)``."""
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        return np.stack(
            [np.interp(s, self.s, self.points[:, 0]), np.interp(s, self.s, self.points[:, 1])],
            axis=-1,
        )

    def project(self, xy: ArrayF, near: float, window: float) -> tuple[float, float]:
        """Closest point of the path to ``xy`` among arc lengths ``near +- window``.

        Args:
            xy: horizontal position (m).
            near: arc length of the previous projection (m).
            window: half-width of the searched stretch (m).

        Returns:
            ``(s, distance)``: arc length of the closest point and the horizontal distance to
            it (m).
        """
        lo = max(int(np.searchsorted(self.s, near - window)) - 1, 0)
        hi = min(int(np.searchsorted(self.s, near + window)) + 1, len(self.s) - 1)
        a, b = self.points[lo:hi], self.points[lo + 1 : hi + 1]
        ab = b - a
        t = np.clip(np.sum((xy - a) * ab, axis=1) / np.sum(ab * ab, axis=1), 0.0, 1.0)
        closest = a + t[:, None] * ab
        d = np.linalg.norm(closest - xy, axis=1)
        i = int(np.argmin(d))
        s = self.s[lo + i] + t[i] * (self.s[lo + i + 1] - self.s[lo + i])
        return float(s), float(d[i])


def _pieces(rng: np.random.Generator, unit: float) -> list[tuple[float, float]]:
    """One random piece as ``(length, curvature)`` runs (m, 1/m)."""
    kind = PIECES[int(rng.integers(len(PIECES)))]
    if kind == "line":
        return [(rng.uniform(0.5, 1.5) * unit, 0.0)]
    radius = rng.uniform(1.0, 2.0) * unit
    sign = 1.0 if rng.random() < 0.5 else -1.0
    if kind == "arc":
        angle = np.radians(rng.uniform(30.0, 90.0))
        return [(angle * radius, sign / radius)]
    angle = np.radians(rng.uniform(30.0, 60.0))
    return [(angle * radius, sign / radius), (angle * radius, -sign / radius)]


def random_path(
    rng: np.random.Generator,
    start: ArrayF,
    heading: float,
    length: float,
    unit: float,
    spacing: float | None = None,
) -> PlanarPath:
    """A seeded path of ``length`` metres from ``start`` (m) leaving at ``heading`` (rad).

    Args:
        rng: the random generator (the env's ``np_random``).
        start: ``(x, y)`` of the first point.
        heading: direction of the first piece, rad from the world x axis.
        length: total arc length (m).
        unit: the length scale of the pieces (the snake's body length, m).
        spacing: polyline spacing (m), default ``unit / 50``.
    """
    if not (length > 0 and unit > 0):
        raise ValueError("path length and unit must be positive")
    start = np.asarray(start, dtype=float)[:2]
    ds = float(spacing or unit / 50.0)
    runs: list[tuple[float, float]] = []
    total = 0.0
    while total < length:
        for run_length, kappa in _pieces(rng, unit):
            runs.append((run_length, kappa))
            total += run_length
    kappas = np.concatenate([np.full(max(1, round(n / ds)), k) for n, k in runs])
    kappas = kappas[: max(1, int(np.ceil(length / ds)))]
    steps = np.full(kappas.size, ds)
    steps[-1] = length - ds * (kappas.size - 1)
    theta_end = heading + np.cumsum(kappas * steps)
    theta_mid = theta_end - 0.5 * kappas * steps  # heading at the middle of each step
    moves = steps[:, None] * np.stack([np.cos(theta_mid), np.sin(theta_mid)], axis=1)
    points = np.vstack([start[None], start + np.cumsum(moves, axis=0)])
    s = np.concatenate([[0.0], np.cumsum(steps)])
    return PlanarPath(points, s)
