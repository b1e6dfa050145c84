"""Headless, deterministic pyvista rendering on Mesa's software renderer.

Without a display VTK must render through EGL; if the EGL library or Mesa's driver is
missing, VTK crashes the process instead of raising. :func:`ensure_headless` chooses EGL
and Mesa's llvmpipe where the user has not chosen, and probes EGL through ctypes first, so
a missing library is a :class:`HeadlessRenderingError` naming the Debian package to install.
"""

from __future__ import annotations

import ctypes
import os
import re
from functools import cache
from typing import Any

import numpy as np

#: Window size of every 3-D figure, in pixels.
WINDOW_SIZE = (900, 700)
_EGL_PLATFORM_DEVICE_EXT = 0x313F


class HeadlessRenderingError(RuntimeError):
    """Off-screen OpenGL is not available; the message says what to install."""


def _probe_egl() -> None:
    """Initialise an EGL display on the first device the way VTK does, or raise."""
    try:
        egl = ctypes.CDLL("libEGL.so.1")
    except OSError as exc:
        raise HeadlessRenderingError(
            "3-D figures render off-screen through EGL, but libEGL.so.1 was not found. "
            "On Debian or Ubuntu: apt-get install libegl1 libgl1-mesa-dri"
        ) from exc
    egl.eglGetProcAddress.restype = ctypes.c_void_p
    egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
    query_address = egl.eglGetProcAddress(b"eglQueryDevicesEXT")
    display_address = egl.eglGetProcAddress(b"eglGetPlatformDisplayEXT")
    if not query_address or not display_address:
        raise HeadlessRenderingError(
            "this libEGL lacks the device platform extensions VTK needs for off-screen "
            "rendering. On Debian or Ubuntu: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri"
        )
    query = ctypes.CFUNCTYPE(
        ctypes.c_uint, ctypes.c_int, ctypes.POINTER(ctypes.c_void_p), ctypes.POINTER(ctypes.c_int)
    )(query_address)
    platform_display = ctypes.CFUNCTYPE(ctypes.c_void_p, ctypes.c_uint, ctypes.c_void_p, ctypes.c_void_p)(
        display_address
    )
    devices, count = (ctypes.c_void_p * 16)(), ctypes.c_int()
    if not query(16, devices, ctypes.byref(count)) or count.value < 1:
        raise HeadlessRenderingError(
            "EGL found no rendering device. On Debian or Ubuntu: apt-get install libgl1-mesa-dri "
            "(Mesa's software renderer)"
        )
    egl.eglInitialize.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_int), ctypes.POINTER(ctypes.c_int)]
    egl.eglTerminate.argtypes = [ctypes.c_void_p]
    display = platform_display(_EGL_PLATFORM_DEVICE_EXT, devices[0], None)
    major, minor = ctypes.c_int(), ctypes.c_int()
    if not display or not egl.eglInitialize(display, ctypes.byref(major), ctypes.byref(minor)):
        raise HeadlessRenderingError(
            "EGL could not initialise a display: Mesa's driver is missing or broken. "
            "On Debian or Ubuntu: apt-get install libgl1-mesa-dri"
        )
    egl.eglTerminate(display)


@cache
def ensure_headless() -> None:
    """Set up off-screen rendering once per process: EGL on Mesa llvmpipe unless chosen.

    A user who has set ``VTK_DEFAULT_OPENGL_WINDOW`` keeps their choice and is not probed.
    Otherwise the process renders through ``vtkEGLRenderWindow`` with Mesa's software
    rasteriser (``LIBGL_ALWAYS_SOFTWARE=1``), which is what makes the pixels the same on
    every machine, GPU or not.

    Raises
    ------
    HeadlessRenderingError
        If EGL or Mesa's driver is missing (instead of the segfault VTK would give).
    """
    if "VTK_DEFAULT_OPENGL_WINDOW" in os.environ:
        return
    os.environ.setdefault("LIBGL_ALWAYS_SOFTWARE", "1")
    os.environ.setdefault("GALLIUM_DRIVER", "llvmpipe")
    _probe_egl()
    os.environ["VTK_DEFAULT_OPENGL_WINDOW"] = "vtkEGLRenderWindow"


def new_plotter() -> Any:
    """An off-screen plotter with fixed size, background and lighting, anti-aliasing off.

    Anti-aliasing stays off: multisampling drifted between Mesa versions, while llvmpipe's
    plain rasterisation is bit-identical across processes and versions.
    """
    ensure_headless()
    import pyvista as pv

    plotter = pv.Plotter(off_screen=True, window_size=list(WINDOW_SIZE), lighting="light_kit")
    plotter.set_background("white")
    return plotter


def screenshot_png(plotter: Any) -> bytes:
    """Render and encode as PNG with Pillow (no timestamps, fixed compression): byte-stable."""
    import io

    from PIL import Image

    image = plotter.screenshot(return_img=True)
    buffer = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(image)).save(buffer, format="png", optimize=False)
    return buffer.getvalue()


def graphics_png(plotter: Any) -> bytes:
    """The scene with every 2-D actor (text, legends, scalar bars) hidden: the text-free layer.

    Text is drawn by VTK's own FreeType path and changes with the VTK version, like
    matplotlib's glyphs; the geometry is what the strict layer should compare.
    """
    props = plotter.renderer.GetViewProps()  # GetActors2D is deprecated from VTK 9.7
    actors = [props.GetItemAsObject(i) for i in range(props.GetNumberOfItems())]
    shown = [actor for actor in actors if actor.IsA("vtkActor2D") and actor.GetVisibility()]
    for actor in shown:
        actor.VisibilityOff()
    try:
        plotter.render()  # a screenshot alone returns the last frame
        return screenshot_png(plotter)
    finally:
        for actor in shown:
            actor.VisibilityOn()


@cache
def renderer_info() -> dict[str, str]:
    """The OpenGL vendor, renderer and version strings of the off-screen renderer."""
    plotter = new_plotter()
    plotter.render_window.Render()  # capabilities are known once a context exists
    report = plotter.render_window.ReportCapabilities()
    plotter.close()
    info = {}
    for key in ("vendor", "renderer", "version"):
        found = re.search(rf"OpenGL {key} string:\s*(.+)", report)
        info[f"opengl_{key}"] = found.group(1).strip() if found else "unknown"
    return info
