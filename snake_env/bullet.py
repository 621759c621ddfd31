"""PyBullet, imported and connected without its banner on standard output.

PyBullet's C code prints ``pybullet build time: ...`` (to stderr) when imported and
``argv[0]=`` (to stdout) on every connection, straight to the file descriptors, which clutters
evaluation tables and logs. Import ``pybullet`` and :func:`connect` from here instead. Python
exceptions raised inside are unaffected: they are printed after the descriptors are restored.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import os
import sys
from collections.abc import Iterator

try:
    _LIBC = ctypes.CDLL(None)
except OSError:  # pragma: no cover - no C library to flush (not on Linux/macOS)
    _LIBC = None


def _flush_c_stdout() -> None:
    # C stdio buffers what PyBullet prints; flush it while fd 1 still points at /dev/null
    if _LIBC is not None:
        _LIBC.fflush(None)


@contextlib.contextmanager
def quiet_stdout() -> Iterator[None]:
    """Send whatever C code writes to file descriptors 1 and 2 to /dev/null for the block."""
    sys.stdout.flush()
    sys.stderr.flush()
    try:
        saved = [os.dup(1), os.dup(2)]
    except OSError:  # no such descriptors (rare embedded setups): nothing to silence
        yield
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        yield
    finally:
        _flush_c_stdout()
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, devnull):
            os.close(fd)


with quiet_stdout():
    import pybullet
    from pybullet_utils.bullet_client import BulletClient


def _x_display_opens(name: str) -> bool | None:
    """Whether the X display ``name`` accepts a connection; None if libX11 is not loadable."""
    library = ctypes.util.find_library("X11")
    if library is None:
        return None
    try:
        x11 = ctypes.CDLL(library)
    except OSError:
        return None
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    display = x11.XOpenDisplay(name.encode())
    if not display:
        return False
    x11.XCloseDisplay(display)
    return True


def check_display() -> None:
    """Raise unless PyBullet's GUI can open a window here.

    On Linux the GUI needs an X display; without one PyBullet ends the whole process (exit code
    1, its message lost), so this is checked first. Other systems are not checked.

    Raises:
        RuntimeError: ``$DISPLAY`` is unset, or names a display that refuses the connection;
            the message names the ways out (``xvfb-run``, ``render_mode="rgb_array"``).
    """
    if not sys.platform.startswith("linux"):
        return
    ways_out = (
        "run under a virtual display (xvfb-run -a python ...) or render headless frames with "
        'render_mode="rgb_array"'
    )
    name = os.environ.get("DISPLAY", "")
    if not name:
        raise RuntimeError(
            f'render_mode="human" opens a PyBullet GUI window, but $DISPLAY is unset (no X '
            f"display): {ways_out}"
        )
    if _x_display_opens(name) is False:
        raise RuntimeError(
            f'render_mode="human" opens a PyBullet GUI window, but the X display '
            f"$DISPLAY={name!r} refuses the connection: {ways_out}"
        )


def connect(mode: int = pybullet.DIRECT) -> BulletClient:
    """A new :class:`BulletClient` (``pybullet.DIRECT`` or ``pybullet.GUI``), quietly.

    Raises:
        RuntimeError: ``pybullet.GUI`` without a display (:func:`check_display`), raised here
            instead of PyBullet ending the process.
    """
    if mode == pybullet.GUI:
        check_display()
    with quiet_stdout():
        return BulletClient(connection_mode=mode)


__all__ = ["BulletClient", "check_display", "connect", "pybullet", "quiet_stdout"]
