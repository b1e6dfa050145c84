"""Comparing two images pixel by pixel, and drawing where they differ.

:func:`compare_images` counts the pixels that differ beyond a channel tolerance and, among
them, those that anti-aliasing does not explain (:attr:`ImageDiff.unexplained`); the
verdict built on these numbers is :func:`tcbviz.regression.judge`'s.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tcbviz.errors import TCBVizError

#: The channel difference (0-255) at or below which a pixel counts as equal, by default.
DEFAULT_CHANNEL = 2


class ImageComparisonError(TCBVizError):
    """An image that is missing, unreadable, or of another size than its counterpart."""


@dataclass(frozen=True)
class ImageDiff:
    """How two images of the same size differ.

    Attributes
    ----------
    size : (int, int)
        Width and height.
    rms : float
        Root-mean-square difference over all channels, on the 0–255 scale.
    max_difference : int
        Largest difference of any channel of any pixel.
    differing : int
        Pixels whose largest channel difference exceeds the tolerance's ``channel``.
    unexplained : int
        Differing pixels that are not anti-aliasing: a pixel is explained when each of
        its channels lies within the range of the other image's 3×3 neighbourhood around
        it, in both directions (an edge moved by less than a pixel, a glyph re-hinted).
    changed : int
        Pixels with any difference at all, however small (``differing`` counts only those
        beyond ``channel``).
    """

    size: tuple[int, int]
    rms: float
    max_difference: int
    differing: int
    unexplained: int
    changed: int = 0

    @property
    def pixels(self) -> int:
        """Width × height: the pixels compared."""
        return self.size[0] * self.size[1]

    @property
    def identical(self) -> bool:
        """Whether every channel of every pixel is equal."""
        return self.max_difference == 0


def load_image(source: bytes | str | Path, what: str = "image") -> np.ndarray:
    """Decode a PNG (bytes or a path) into an ``(height, width, 3)`` uint8 RGB array.

    Raises
    ------
    ImageComparisonError
        If the file is missing or is not a readable image.
    """
    from PIL import Image, UnidentifiedImageError

    try:
        stream = io.BytesIO(source) if isinstance(source, bytes) else open(source, "rb")  # noqa: SIM115
    except FileNotFoundError:
        raise ImageComparisonError(f"{what} {source} does not exist") from None
    try:
        with stream, Image.open(stream) as image:
            return np.asarray(image.convert("RGB"))
    except (UnidentifiedImageError, OSError, SyntaxError) as exc:
        label = "bytes" if isinstance(source, bytes) else str(source)
        raise ImageComparisonError(f"{what} {label} is not a readable image: {exc}") from None


def _neighbourhood_range(
    image: np.ndarray, rows: np.ndarray, cols: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Per-channel minimum and maximum over the 3×3 neighbourhood of the pixels ``(rows, cols)``.

    Only the pixels asked for are visited (those that differ), so the cost follows the size
    of the difference, not of the image. Edges repeat the border pixel.
    """
    height, width = image.shape[:2]
    low = high = None
    for dy in (-1, 0, 1):
        r = np.clip(rows + dy, 0, height - 1)
        for dx in (-1, 0, 1):
            values = image[r, np.clip(cols + dx, 0, width - 1)]
            low = values if low is None else np.minimum(low, values)
            high = values if high is None else np.maximum(high, values)
    return low, high  # type: ignore[return-value]


def _rgb(source: bytes | str | Path | np.ndarray, what: str) -> np.ndarray:
    """``source`` as an ``(h, w, 3)`` uint8 array: decoded, or checked when already one."""
    if not isinstance(source, np.ndarray):
        return load_image(source, what)
    if source.dtype != np.uint8 or source.ndim != 3 or source.shape[2] != 3:
        raise TypeError(
            f"{what} must be PNG bytes, a path or an (h, w, 3) uint8 array; got a {source.dtype} "
            f"array of shape {source.shape}"
        )
    return source


def compare_images(
    expected: bytes | str | Path | np.ndarray,
    actual: bytes | str | Path | np.ndarray,
    channel: int = DEFAULT_CHANNEL,
) -> ImageDiff:
    """Compare two images pixel by pixel.

    Parameters
    ----------
    expected, actual : bytes, path or ndarray
        PNG bytes, a path to an image file, or decoded ``(h, w, 3)`` uint8 arrays.
    channel : int
        Channel difference at or below which a pixel counts as equal.

    Returns
    -------
    ImageDiff

    Raises
    ------
    ImageComparisonError
        If an image is missing or unreadable, or the sizes differ.
    TypeError
        If an array is not ``(h, w, 3)`` uint8.
    """
    a, b = _rgb(expected, "expected image"), _rgb(actual, "actual image")
    if a.shape != b.shape:
        raise ImageComparisonError(
            f"images differ in size: expected {a.shape[1]}×{a.shape[0]}, got {b.shape[1]}×{b.shape[0]}"
        )
    size = (a.shape[1], a.shape[0])
    difference = np.maximum(a, b) - np.minimum(a, b)  # |a - b| in uint8: the larger minus the smaller
    largest = np.maximum(np.maximum(difference[..., 0], difference[..., 1]), difference[..., 2])
    changed = int(np.count_nonzero(largest))
    if changed == 0:
        return ImageDiff(size=size, rms=0.0, max_difference=0, differing=0, unexplained=0, changed=0)
    differing = largest > channel
    count = int(np.count_nonzero(differing))
    unexplained = 0
    if count:
        rows, cols = np.nonzero(differing)
        # int16 before any arithmetic with the tolerance: uint8 would wrap (0 - 2 = 254)
        low_a, high_a, low_b, high_b = (
            x.astype(np.int16)
            for x in (*_neighbourhood_range(a, rows, cols), *_neighbourhood_range(b, rows, cols))
        )
        a_px, b_px = a[rows, cols].astype(np.int16), b[rows, cols].astype(np.int16)
        b_in_a = ((b_px >= low_a - channel) & (b_px <= high_a + channel)).all(axis=1)
        a_in_b = ((a_px >= low_b - channel) & (a_px <= high_b + channel)).all(axis=1)
        unexplained = int((~(b_in_a & a_in_b)).sum())
    # the sum of squares is an integer below 2**53 for any image: exact in float64, in any order
    flat = difference.reshape(-1).astype(np.float64)
    return ImageDiff(
        size=size,
        rms=float(np.sqrt(np.dot(flat, flat) / flat.size)),
        max_difference=int(largest.max()),
        differing=count,
        unexplained=unexplained,
        changed=changed,
    )


def diff_image(expected: bytes | np.ndarray, actual: bytes | np.ndarray) -> bytes:
    """A PNG showing where two images differ: the baseline faded, differences in magenta."""
    from PIL import Image

    a = expected if isinstance(expected, np.ndarray) else load_image(expected)
    b = actual if isinstance(actual, np.ndarray) else load_image(actual)
    if a.shape != b.shape:
        raise ImageComparisonError("images differ in size; no diff image")
    difference = np.abs(a.astype(np.int16) - b.astype(np.int16)).max(axis=2)
    faded = (255 - (255 - a.mean(axis=2)) * 0.25).astype(np.uint8)
    out = np.stack([faded] * 3, axis=2)
    strength = np.clip(difference * 4, 0, 255).astype(np.float64) / 255.0
    magenta = np.array([255, 0, 200], dtype=np.float64)
    out = (out * (1 - strength[..., None]) + magenta * strength[..., None]).astype(np.uint8)
    buffer = io.BytesIO()
    Image.fromarray(out).save(buffer, format="png")
    return buffer.getvalue()
