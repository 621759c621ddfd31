"""What a render shows: a scaled ground, a coloured head, task markers, the COM trail.

Pure presentation: nothing here adds a collision shape or changes a dynamics parameter, so a
rollout with ``render_mode`` set is the rollout without it (``tests/test_render.py``).

- **Ground**: a checker of ``CHECKER`` = 0.1 m squares with a dark line every ``MAJOR`` =
  1 m, a texture tiled over a visual-only quad (the collision plane is separate), so a video
  shows how far and how fast the snake goes.
- **Head**: the head segment is drawn in ``HEAD_RGBA`` (orange), the body in ``BODY_RGBA``.
- **Markers**: what a task asks for (``Task.markers``: the goal of ``SnakeGoal``), drawn as
  visual-only bodies (no collision shape, no mass).
- **Trail**: the centre of mass over the last ``TRAIL_SECONDS``. The tiny renderer has no
  debug lines, so for ``rgb_array`` the trail is projected with the camera's matrices and
  drawn into the frame where the depth buffer shows it is not hidden; the GUI draws debug
  lines.
- **Cameras** (``CAMERAS``): ``"follow"`` (oblique, behind-left of the COM), ``"top"``
  (straight down on the COM) and ``"side"`` (level with the ground, from the snake's left).
"""

from __future__ import annotations

import itertools
import os
import struct
import tempfile
import zlib
from dataclasses import dataclass

import numpy as np

ArrayF = np.ndarray

CHECKER = 0.1  # m, side of one checker square
MAJOR = 1.0  # m, spacing of the dark grid lines
GROUND_HALF = 50.0  # m, half side of the drawn ground
TRAIL_SECONDS = 5.0
TRAIL_HEIGHT = 0.003  # m: the trail is drawn on the ground, under the body
CAMERAS = ("follow", "top", "side")
HEAD_RGBA = (0.95, 0.45, 0.1, 1.0)
BODY_RGBA = (0.35, 0.55, 0.25, 1.0)
TRAIL_RGB = (30, 90, 220)
GROUND_LIGHT = (214, 214, 204)
GROUND_DARK = (178, 178, 168)
GROUND_LINE = (90, 90, 90)
TEXTURE_PX = 20  # pixels per checker square in the ground texture


@dataclass(frozen=True)
class Marker:
    """A visual-only body a task wants drawn.

    Args:
        kind: ``"disc"`` (flat cylinder on the ground) or ``"pole"`` (thin vertical cylinder).
        position: ``(x, y)`` on the ground, m.
        radius: m.
        height: m (the disc's thickness or the pole's height).
        rgba: colour.
    """

    kind: str
    position: tuple[float, float]
    radius: float
    height: float
    rgba: tuple[float, float, float, float]


def _png(path: str, rgb: np.ndarray) -> None:
    """Write an ``(h, w, 3)`` uint8 image as a PNG (no imaging library needed)."""
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[i].tobytes() for i in range(h))

    def chunk(tag: bytes, data: bytes) -> bytes:
        body = tag + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    tmp = f"{path}.{os.getpid()}.tmp"
    with open(tmp, "wb") as fh:
        fh.write(png)
    os.replace(tmp, path)  # atomic: parallel workers never read a half-written file


def ground_texture() -> np.ndarray:
    """One ``MAJOR`` x ``MAJOR`` tile of the ground: checker squares, a dark line on one edge."""
    n = round(MAJOR / CHECKER)
    cell = np.arange(n * TEXTURE_PX) // TEXTURE_PX
    dark = (cell[:, None] + cell[None, :]) % 2 == 1
    img = np.where(dark[..., None], GROUND_DARK, GROUND_LIGHT).astype(np.uint8)
    img[:2, :] = GROUND_LINE
    img[:, :2] = GROUND_LINE
    return img


def ground_texture_path() -> str:
    """Path of the ground texture PNG, written once per machine into the temp directory."""
    path = os.path.join(tempfile.gettempdir(), f"snake_env_ground_{TEXTURE_PX}.png")
    if not os.path.exists(path):
        _png(path, ground_texture())
    return path


def ground_visual(client) -> int:
    """Visual shape of the ground: a quad the tiled checker is mapped on (see :func:`texture`).

    It must be the collision plane's own visual: a plane body without one is drawn by the tiny
    renderer in a default checker of its own.
    """
    s, uv = GROUND_HALF, GROUND_HALF / MAJOR
    vis = client.createVisualShape(
        client.GEOM_MESH,
        vertices=[[-s, -s, 0.0], [s, -s, 0.0], [s, s, 0.0], [-s, s, 0.0]],
        indices=[0, 1, 2, 0, 2, 3],
        uvs=[[-uv, -uv], [uv, -uv], [uv, uv], [-uv, uv]],
        normals=[[0.0, 0.0, 1.0]] * 4,
        rgbaColor=[1, 1, 1, 1],
    )
    return vis


def texture(client, ground: int) -> None:
    """Put the checker texture on the ground body built with :func:`ground_visual`."""
    tex = client.loadTexture(ground_texture_path())
    client.changeVisualShape(ground, -1, textureUniqueId=tex)


def add_marker(client, marker: Marker) -> int:
    """Create the visual-only body of ``marker`` (no collision shape); returns its id."""
    if marker.kind not in ("disc", "pole"):
        raise ValueError(f"unknown marker kind {marker.kind!r}; use 'disc' or 'pole'")
    vis = client.createVisualShape(
        client.GEOM_CYLINDER,
        radius=float(marker.radius),
        length=float(marker.height),
        rgbaColor=list(marker.rgba),
    )
    x, y = marker.position
    return client.createMultiBody(0, -1, vis, basePosition=[x, y, 0.5 * marker.height])


def camera_pose(kind: str, com: ArrayF, body_length: float) -> tuple[list, float, float, float]:
    """``(target, distance, yaw, pitch)`` of camera ``kind`` looking at the COM ``com``."""
    x, y = float(com[0]), float(com[1])
    if kind == "follow":
        return [x, y, 0.0], 0.8 * body_length + 0.3, 30.0, -40.0
    if kind == "top":
        return [x, y, 0.0], 1.2 * body_length + 0.4, 0.0, -89.9
    if kind == "side":
        return [x, y, 0.03], 1.0 * body_length + 0.3, 0.0, -8.0
    raise ValueError(f"unknown camera {kind!r}; choose from {CAMERAS}")


NEAR, FAR = 0.05, 50.0  # m, clip planes of every render camera


def linear_depth(buffer: np.ndarray) -> np.ndarray:
    """Distance along the view axis (m) from PyBullet's depth buffer ``(z_ndc + 1) / 2``."""
    return FAR * NEAR / (FAR - (FAR - NEAR) * np.asarray(buffer, dtype=float))


def project(points: ArrayF, view: list, proj: list, width: int, height: int) -> ArrayF:
    """Pixel column, row and view distance (m) ``(n, 3)`` of world points ``(n, 3)``.

    PyBullet's matrices are column-major. Points behind the camera get NaN.
    """
    v = np.asarray(view, dtype=float).reshape(4, 4, order="F")
    p = np.asarray(proj, dtype=float).reshape(4, 4, order="F")
    hom = np.c_[np.asarray(points, dtype=float), np.ones(len(points))]
    clip = hom @ (p @ v).T
    w = clip[:, 3:4]
    with np.errstate(divide="ignore", invalid="ignore"):
        ndc = np.where(w > 1e-9, clip[:, :3] / w, np.nan)
    col = (ndc[:, 0] + 1.0) * 0.5 * width
    row = (1.0 - ndc[:, 1]) * 0.5 * height
    return np.c_[col, row, np.where(w[:, 0] > 1e-9, w[:, 0], np.nan)]


def draw_trail(
    frame: np.ndarray,
    depth: np.ndarray,
    pixels: ArrayF,
    rgb: tuple[int, int, int] = TRAIL_RGB,
    thickness: int = 2,
) -> None:
    """Draw the polyline through ``pixels`` ``(n, 3)`` (from :func:`project`) into ``frame``.

    ``depth`` is the view distance of every pixel (:func:`linear_depth`); a pixel is drawn
    only where the polyline is not more than 1 cm behind it (the body hides the trail).
    """
    h, w = depth.shape
    for a, b in itertools.pairwise(pixels):
        if not (np.isfinite(a).all() and np.isfinite(b).all()):
            continue
        n = int(max(abs(b[0] - a[0]), abs(b[1] - a[1]))) + 1
        if n > 4 * (w + h):  # a segment thrown off-screen by a near-plane crossing
            continue
        t = np.linspace(0.0, 1.0, n + 1)[:, None]
        pts = a + t * (b - a)
        for dc in range(thickness):
            for dr in range(thickness):
                c = np.floor(pts[:, 0]).astype(int) + dc
                r = np.floor(pts[:, 1]).astype(int) + dr
                ok = (c >= 0) & (c < w) & (r >= 0) & (r < h)
                c, r, z = c[ok], r[ok], pts[ok, 2]
                seen = z <= depth[r, c] + 0.01
                frame[r[seen], c[seen]] = rgb
