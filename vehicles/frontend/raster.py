"""Many line segments, each in its own colour, and many small pictures, drawn in one call.

The world view draws thousands of short segments a frame: intensity lines of every sensor and
effector, every vehicle's nose, one new piece of every trail. ``pygame.draw.line`` draws one
segment per call, and at 2,000 vehicles the Python loop around it costs more than a frame;
``pygame.draw.lines`` joins its points into one polyline of one colour, and no maintained
library draws a batch of separately coloured segments into a pygame surface. So this module
hand-writes the one loop: :func:`draw_segments` rasterises every segment with a compiled kernel
(:func:`vehicles.jit.kernel`) straight into the surface's pixels, pixel for pixel as
``pygame.draw.line`` does (endpoints truncated to whole pixels, Bresenham's walk, a width grown
along the minor axis, the surface's clip respected; ``tests/test_raster.py`` compares the two).
Later segments are drawn over earlier ones, as a loop of ``pygame.draw.line`` calls would be.
:func:`stamp_pictures` does the same for copies of small colour-keyed pictures (vehicle discs,
part icons; see :mod:`vehicles.frontend.sprites`), each optionally followed by its own segment
(a vehicle's nose), in the order a loop of ``blit`` and ``pygame.draw.line`` would draw them.

Surfaces of 4 bytes a pixel (every surface the game draws on) take the kernel; any other
falls back to ``pygame.draw.line``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pygame

from vehicles.jit import is_cached, kernel

KERNEL_BYTES_PER_PIXEL = 4  # pixel size the kernel writes


@kernel
def _segment(
    pixels: np.ndarray,
    x0: int,
    y0: int,
    x1: int,
    y1: int,
    value: int | np.uint32,
    width: int,
    clip: np.ndarray,
) -> None:
    """Draw one segment into ``pixels`` (indexed ``[x, y]``) as ``pygame.draw.line`` does.

    Args:
        pixels: ``(W, H)`` the surface's pixel values.
        x0: first end, whole screen pixels (and ``y0``, ``x1``, ``y1``).
        value: mapped pixel value.
        width: line width, pixels (at least 1).
        clip: ``(4,)`` inclusive ``left, top, right, bottom`` pixels that may be written.
    """
    left, top, right, bottom = clip[0], clip[1], clip[2], clip[3]
    low = (width - 1) // 2  # pixels grown before the walked pixel
    high = width // 2  # and after it
    if max(x0, x1) + high < left or min(x0, x1) - low > right:
        return
    if max(y0, y1) + high < top or min(y0, y1) - low > bottom:
        return
    dx, dy = abs(x1 - x0), abs(y1 - y0)
    sx = 1 if x0 < x1 else -1
    sy = 1 if y0 < y1 else -1
    grow_x = dx <= dy  # steep (or a point): thickness along x, else along y
    err = dx // 2 if dx > dy else -(dy // 2)  # halved toward zero, as in C
    x, y = x0, y0
    while True:
        if grow_x:
            if top <= y <= bottom:
                for px in range(max(x - low, left), min(x + high, right) + 1):
                    pixels[px, y] = value
        elif left <= x <= right:
            for py in range(max(y - low, top), min(y + high, bottom) + 1):
                pixels[x, py] = value
        if x == x1 and y == y1:
            break
        e2 = err
        if e2 > -dx:
            err -= dy
            x += sx
        if e2 < dy:
            err += dx
            y += sy


@kernel
def _rasterise(
    pixels: np.ndarray, ends: np.ndarray, values: np.ndarray, width: int, clip: np.ndarray
) -> None:
    """Draw segments ``ends[k] = (x0, y0, x1, y1)`` (whole pixels) in ``values[k]``, in
    order (see :func:`_segment`)."""
    for i in range(ends.shape[0]):
        _segment(pixels, ends[i, 0], ends[i, 1], ends[i, 2], ends[i, 3], values[i], width, clip)


@kernel
def _stamp(
    pixels: np.ndarray,
    runs: np.ndarray,
    first_run: np.ndarray,
    colours: np.ndarray,
    which: np.ndarray,
    corners: np.ndarray,
    ends: np.ndarray,
    end_value: int,
    width: int,
    clip: np.ndarray,
) -> None:
    """Copy picture ``which[i]`` with its top-left corner at ``corners[i]``, then (when
    ``ends`` has rows) draw segment ``ends[i]`` over it, for each ``i`` in order.

    Args:
        pixels: ``(W, H)`` the surface's pixel values.
        runs: ``(R, 3)`` the pictures' painted pixels as runs along their rows: ``(y, x0,
            x1)`` for pixels ``x0 <= x < x1`` of row ``y``, picture-relative.
        first_run: ``(K + 1,)`` picture ``k``'s runs are ``runs[first_run[k]:first_run[k + 1]]``.
        colours: ``(K, S, S)`` the pictures' mapped pixel values, indexed ``[k, y, x]``.
        which: ``(N,)`` picture of each copy.
        corners: ``(N, 2)`` whole screen pixels of each copy's top-left corner.
        ends: ``(N, 4)`` or ``(0, 4)`` whole-pixel segment ends drawn after each copy.
        end_value: mapped pixel value of the segments.
        width: segment width, pixels.
        clip: ``(4,)`` inclusive ``left, top, right, bottom`` pixels that may be written.
    """
    left, top, right, bottom = clip[0], clip[1], clip[2], clip[3]
    size = colours.shape[1]
    value = np.uint32(end_value)  # as _rasterise passes values: _segment compiled once
    for i in range(which.shape[0]):
        k, cx, cy = which[i], corners[i, 0], corners[i, 1]
        if cx + size > left and cx <= right and cy + size > top and cy <= bottom:
            for r in range(first_run[k], first_run[k + 1]):
                y = cy + runs[r, 0]
                if top <= y <= bottom:
                    x0 = max(cx + runs[r, 1], left)
                    x1 = min(cx + runs[r, 2], right + 1)
                    for x in range(x0, x1):  # pixel by pixel: a slice assigned whole
                        pixels[x, y] = colours[k, runs[r, 0], x - cx]  # compiles numba's
                        # shape-mismatch message (seconds, once)
        if ends.shape[0] > 0:
            _segment(pixels, ends[i, 0], ends[i, 1], ends[i, 2], ends[i, 3], value, width, clip)


@dataclass(frozen=True)
class Picture:
    """A colour-keyed picture ready for :func:`stamp_pictures` on one kind of surface.

    Attributes:
        values: ``(S, S)`` mapped pixel values, indexed ``[x, y]``.
        runs: ``(R, 3)`` its painted pixels as row runs ``(y, x0, x1)``, ``x0 <= x < x1``.
    """

    values: np.ndarray
    runs: np.ndarray


def map_colours(surface: pygame.Surface, colours: np.ndarray) -> np.ndarray:
    """The pixel values of ``(N, 3)`` RGB colours (0-255) on ``surface``, opaque.

    Args:
        surface: the surface the values are for (its masks and shifts).
        colours: ``(N, 3)`` red, green and blue, 0 to 255.

    Returns:
        ``(N,)`` unsigned 32-bit pixel values.
    """
    rgb = np.clip(np.asarray(colours, dtype=np.int64), 0, 255)
    shifts, losses = surface.get_shifts(), surface.get_losses()
    value = np.full(len(rgb), surface.get_masks()[3], dtype=np.int64)
    for channel in range(3):
        value |= (rgb[:, channel] >> losses[channel]) << shifts[channel]
    return value.astype(np.uint32)


def draw_segments(
    surface: pygame.Surface,
    start: np.ndarray,
    end: np.ndarray,
    colours: np.ndarray,
    width: int,
) -> None:
    """Draw segment ``k`` from ``start[k]`` to ``end[k]`` in ``colours[k]``, later over earlier.

    Args:
        surface: where to draw; its clip rectangle is respected.
        start: ``(N, 2)`` first ends, screen pixels (floats; truncated like pygame's).
        end: ``(N, 2)`` second ends, screen pixels.
        colours: ``(N, 3)`` RGB, 0 to 255, or ``(3,)`` one colour for all.
        width: line width, pixels.
    """
    count = len(start)
    if count == 0 or width < 1:
        return
    shades = np.broadcast_to(np.asarray(colours), (count, 3))
    if surface.get_bytesize() != KERNEL_BYTES_PER_PIXEL:
        line = pygame.draw.line
        for a, b, c in zip(start.tolist(), end.tolist(), shades.tolist(), strict=True):
            line(surface, c, a, b, width)
        return
    ends = np.trunc(np.concatenate((start, end), axis=1)).astype(np.int64)
    values, clip = map_colours(surface, shades), _clip(surface)
    _rasterise(_stand_in(surface), ends[:0], values[:0], width, clip)  # see _stand_in
    pixels = pygame.surfarray.pixels2d(surface)
    try:
        _rasterise(pixels, ends, values, width, clip)
    finally:
        del pixels  # unlocks the surface


def prepare_kernels() -> None:
    """Compile (or load) the drawing kernels, drawing nothing, for 32-bit surfaces (whose
    pixel arrays are column-major, whatever their size): the first run's worker does it
    (:mod:`vehicles.frontend.worker`), so that the first frame of a level does not."""
    pixels = np.zeros((2, 2), dtype=np.uint32, order="F")
    clip = np.zeros(4, dtype=np.int64)
    no_ends = np.zeros((0, 4), dtype=np.int64)
    _rasterise(pixels, no_ends, np.zeros(0, dtype=np.uint32), 1, clip)
    runs, first_run = np.zeros((0, 3), dtype=np.int64), np.zeros(1, dtype=np.int64)
    colours, which = np.zeros((1, 1, 1), dtype=np.uint32), np.zeros(0, dtype=np.int64)
    _stamp(pixels, runs, first_run, colours, which, no_ends[:, :2], no_ends, 0, 1, clip)


def needs_preparing() -> bool:
    """Whether a drawing kernel is not in numba's cache yet (see :func:`prepare_kernels`)."""
    return not all(is_cached(k) for k in (_rasterise, _stamp, _segment))


def _stand_in(surface: pygame.Surface) -> np.ndarray:
    """A small array of the numba type of the surface's pixel array, to call a kernel with
    first, with nothing to draw, so that any compiling happens then.

    A surface stays locked while an array of its pixels lives, and pygame refuses to blit a
    locked surface. Compiling a kernel for the first time (measured with numba 0.68, with
    ``_stamp``) can keep the arrays alive that exist while it compiles, which would leave
    the surface locked for good; so no pixel array exists while a kernel may compile.
    """
    pixels = pygame.surfarray.pixels2d(surface)
    contiguous = pixels.flags.f_contiguous, pixels.flags.c_contiguous
    dtype = pixels.dtype
    del pixels
    if contiguous[0]:
        return np.zeros((2, 2), dtype=dtype, order="F")
    if contiguous[1]:
        return np.zeros((2, 2), dtype=dtype)
    return np.zeros((4, 4), dtype=dtype)[::2, ::2]


def _clip(surface: pygame.Surface) -> np.ndarray:
    """``(4,)`` inclusive left, top, right and bottom pixels of the surface's clip."""
    box = surface.get_clip()
    return np.array([box.left, box.top, box.right - 1, box.bottom - 1], dtype=np.int64)


def picture_arrays(surface: pygame.Surface, picture: pygame.Surface) -> Picture:
    """A colour-keyed square picture's pixels as :class:`Picture` for ``surface``."""
    rgb = pygame.surfarray.array3d(picture)
    key = picture.get_colorkey()
    mask: np.ndarray = np.ones(rgb.shape[:2], dtype=bool)
    if key is not None:
        mask = np.any(rgb != np.array(key[:3]), axis=2)
    values = map_colours(surface, rgb.reshape(-1, 3)).reshape(rgb.shape[:2])
    rows = np.zeros((mask.shape[1], mask.shape[0] + 2), dtype=np.int8)  # [y, 1 + x]
    rows[:, 1:-1] = mask.T
    change = np.diff(rows, axis=1)
    y0, x0 = np.nonzero(change == 1)
    _, x1 = np.nonzero(change == -1)  # row-major order: the same rows, in step
    runs = np.stack((y0, x0, x1), axis=1).astype(np.int64)
    return Picture(values, runs)


class Sprite:
    """A colour-keyed square picture, with its pixels prepared for each kind of surface it
    is stamped on.

    Args:
        surface: the picture.
    """

    def __init__(self, surface: pygame.Surface) -> None:
        self.surface = surface
        self._prepared: dict[tuple[int, ...], Picture] = {}

    def picture(self, target: pygame.Surface) -> Picture:
        """Its pixels for surfaces of ``target``'s pixel format (prepared once)."""
        masks = tuple(target.get_masks())
        known = self._prepared.get(masks)
        if known is None:
            known = picture_arrays(target, self.surface)
            self._prepared[masks] = known
        return known


def stamp_pictures(
    surface: pygame.Surface,
    pictures: Sequence[Sprite],
    which: np.ndarray,
    corners: np.ndarray,
    then: tuple[np.ndarray, np.ndarray, tuple[int, int, int], int] | None = None,
) -> None:
    """Copy ``pictures[which[k]]`` (colour-keyed square surfaces of one size) with its
    top-left corner at ``corners[k]``, and after each copy draw its segment of ``then``, in
    order: as ``blit`` then ``pygame.draw.line`` in a loop would.

    Args:
        surface: where to draw; its clip rectangle is respected.
        pictures: the distinct pictures, all the same square size.
        which: ``(N,)`` index into ``pictures`` of each copy.
        corners: ``(N, 2)`` whole screen pixels of each copy's top-left corner.
        then: optional ``(start, end, colour, width)``: ``(N, 2)`` screen-pixel ends of a
            segment drawn after each copy, its RGB colour and width in pixels.
    """
    if len(which) == 0:
        return
    if surface.get_bytesize() != KERNEL_BYTES_PER_PIXEL:
        chosen = [pictures[k].surface for k in which.tolist()]
        for k, (picture, corner) in enumerate(zip(chosen, corners.tolist(), strict=True)):
            surface.blit(picture, corner)
            if then is not None:
                start, end, colour, width = then
                pygame.draw.line(surface, colour, start[k].tolist(), end[k].tolist(), width)
        return
    arrays = [p.picture(surface) for p in pictures]
    size = max(p.values.shape[0] for p in arrays)
    colours = np.zeros((len(arrays), size, size), dtype=np.uint32)
    for k, p in enumerate(arrays):
        colours[k, : p.values.shape[1], : p.values.shape[0]] = p.values.T
    runs = np.concatenate([p.runs for p in arrays])
    first_run = np.concatenate(([0], np.cumsum([len(p.runs) for p in arrays])))
    ends = np.zeros((0, 4), dtype=np.int64)
    end_value, width = 0, 1
    if then is not None:
        start, end, colour, width = then
        ends = np.trunc(np.concatenate((start, end), axis=1)).astype(np.int64)
        end_value = int(map_colours(surface, np.array([colour]))[0])
    clip = _clip(surface)
    empty = slice(0, 0)
    _stamp(  # see _stand_in
        _stand_in(surface),
        runs,
        first_run,
        colours,
        which[empty],
        corners[empty],
        ends[empty],
        end_value,
        width,
        clip,
    )
    pixels = pygame.surfarray.pixels2d(surface)
    try:
        _stamp(pixels, runs, first_run, colours, which, corners, ends, end_value, width, clip)
    finally:
        del pixels
