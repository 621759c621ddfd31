"""Video frames that carry their numbers: overlays, titled side-by-side panels, writers.

Used by ``snake evaluate --video`` and ``snake compare``. Frames are ``(H, W, 3)`` uint8
arrays as ``env.render()`` returns them; text is drawn with Pillow's built-in font.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from agents.errors import SnakeCLIError

#: Video formats ``--video`` can write (by file suffix).
VIDEO_FORMATS = (".gif", ".mp4")
#: Height of the title strip above each panel of a comparison (pixels).
TITLE_PX = 22


def check_video_path(path: Path) -> None:
    """One-line error for a suffix no writer handles (before anything runs)."""
    if path.suffix.lower() not in VIDEO_FORMATS:
        raise SnakeCLIError(f"--video: unsupported format {path.suffix!r} (use .gif or .mp4)")


def overlay_line(t: float, info: Mapping[str, Any]) -> str:
    """The numbers a frame carries: time, forward speed in body lengths/s, power."""
    bl = info.get("body_lengths_per_s", float("nan"))
    power = info.get("power", float("nan"))
    return f"t {t:5.1f} s   {bl:+.2f} BL/s   {power:5.1f} W"


def draw_text(frame: np.ndarray, text: str, *, top: bool = False) -> np.ndarray:
    """``frame`` with ``text`` on a dark strip along its bottom (or top) edge."""
    from PIL import Image, ImageDraw

    image = Image.fromarray(np.ascontiguousarray(frame, dtype=np.uint8))
    draw = ImageDraw.Draw(image)
    _, up, _, down = draw.textbbox((0, 0), text)
    h = down - up + 8
    y0 = 0 if top else image.height - h
    draw.rectangle([0, y0, image.width, y0 + h], fill=(20, 20, 20))
    draw.text((6, y0 + 4 - up), text, fill=(245, 245, 245))
    return np.asarray(image)


def titled(frame: np.ndarray, title: str) -> np.ndarray:
    """``frame`` with a title strip of ``TITLE_PX`` pixels added above it."""
    strip = np.full((TITLE_PX, frame.shape[1], 3), 255, np.uint8)
    from PIL import Image, ImageDraw

    image = Image.fromarray(strip)
    ImageDraw.Draw(image).text((6, 5), title, fill=(0, 0, 0))
    return np.vstack([np.asarray(image), frame])


def side_by_side(panels: Sequence[np.ndarray], gap: int = 4) -> np.ndarray:
    """Panels of equal height in one row, separated by ``gap`` white columns."""
    h = panels[0].shape[0]
    if any(p.shape[0] != h for p in panels):
        raise ValueError("side_by_side: panels must have the same height")
    white = np.full((h, gap, 3), 255, np.uint8)
    row: list[np.ndarray] = []
    for i, panel in enumerate(panels):
        row += [white, panel] if i else [panel]
    return np.hstack(row)


def side_by_side_movie(
    episodes: Sequence[Sequence[np.ndarray]], stride: int = 1
) -> list[np.ndarray]:
    """The episodes' frames as one row per time step (every ``stride``-th), each episode a panel.

    A shorter episode holds its last frame until the longest one ends.
    """
    n = max(len(p) for p in episodes)
    return [side_by_side([p[min(i, len(p) - 1)] for p in episodes]) for i in range(0, n, stride)]


def write_video(frames: Sequence[np.ndarray], path: Path, fps: float) -> str:
    """Write frames as ``.gif`` (Pillow) or ``.mp4`` (imageio with imageio-ffmpeg).

    Args:
        frames: RGB frames (H, W, 3), uint8.
        path: Output file; the suffix picks the format.
        fps: Frames per second.

    Returns:
        The name of the library used.
    """
    check_video_path(path)
    suffix = path.suffix.lower()
    path.parent.mkdir(parents=True, exist_ok=True)
    arrays = [np.ascontiguousarray(f[..., :3], dtype=np.uint8) for f in frames]
    if suffix == ".gif":
        from PIL import Image

        images = [Image.fromarray(a) for a in arrays]
        duration = max(20, round(1000 / fps))
        images[0].save(path, save_all=True, append_images=images[1:], duration=duration, loop=0)
        return "Pillow"
    try:
        import imageio.v2 as imageio
        import imageio_ffmpeg  # noqa: F401
    except ImportError:
        raise SnakeCLIError(
            "--video: writing .mp4 needs imageio and imageio-ffmpeg; use a .gif path instead"
        ) from None
    imageio.mimwrite(path, arrays, fps=fps, macro_block_size=1)
    return "imageio-ffmpeg"
