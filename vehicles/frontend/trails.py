"""Trails: the recent path of every moving object, and a screen layer that draws them fading.

:class:`Trails` keeps a ring of recent positions (world units) in one numpy array. A
:class:`TrailLayer` draws them on a surface of its own: each newly kept position adds one short
segment per object, all drawn in one call (:func:`vehicles.frontend.raster.draw_segments`), and
the whole layer dims a little each time, so old parts of a path fade away without redrawing
every path every frame. When the camera moves, the layer is drawn again from the kept
positions, every segment of every path in one call. Each kept position remembers its motion
step, so a click on a trail names a moment (:meth:`Trails.nearest`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pygame

from vehicles.frontend.camera import Camera
from vehicles.frontend.palette import Palette
from vehicles.frontend.raster import draw_segments
from vehicles.world.objects import WorldObject

TRAIL_POINTS = 120  # positions kept per object
TRAIL_EVERY = 3  # motion steps between kept positions
TRAIL_FADE = 0.975  # brightness kept by the layer each time a position is kept
TRAIL_BRIGHTNESS = 0.9  # of a fresh trail segment, relative to its colour
TRAIL_LIFT = 0.35  # a trail's colour is the object's lifted this far toward white
TRAIL_PIXELS = 2  # width of a trail
UNKNOWN_STEP = -1  # the step of a kept position when it was not given
TRAIL_PICK_PIXELS = 8.0  # how near a trail's point a click must be to name its step


class Trails:
    """The last :data:`TRAIL_POINTS` kept positions of ``count`` objects, a ring.

    Args:
        count: how many objects.
    """

    def __init__(self, count: int) -> None:
        self.points = np.zeros((TRAIL_POINTS, count, 2))
        self.steps = np.full(TRAIL_POINTS, UNKNOWN_STEP, dtype=np.int64)  # of each kept row
        self.filled = 0
        self.head = 0
        self._since = 0
        self.kept = 0  # positions kept so far, ever

    def record(self, positions: np.ndarray, step: int = UNKNOWN_STEP) -> None:
        """Offer the positions after motion step ``step``; one in :data:`TRAIL_EVERY` is
        kept."""
        self._since += 1
        if self._since < TRAIL_EVERY and self.filled:
            return
        self._since = 0
        self.points[self.head] = positions
        self.steps[self.head] = step
        self.head = (self.head + 1) % TRAIL_POINTS
        self.filled = min(self.filled + 1, TRAIL_POINTS)
        self.kept += 1

    def clear(self) -> None:
        self.filled = 0
        self.head = 0

    def fill(self, path: np.ndarray, steps: Sequence[int] | None = None) -> None:
        """Start again from ``path``: ``(k, objects, 2)`` kept positions, oldest first (the
        last :data:`TRAIL_POINTS` are kept), at motion steps ``steps`` (``k`` of them)."""
        path = path[-TRAIL_POINTS:]
        self.clear()
        self.points[: len(path)] = path
        self.steps[:] = UNKNOWN_STEP
        if steps is not None:
            kept = list(steps)[-TRAIL_POINTS:]
            self.steps[: len(kept)] = kept
        self.filled = len(path)
        self.head = len(path) % TRAIL_POINTS
        self.kept += len(path)

    def ordered(self) -> np.ndarray:
        """``(kept, objects, 2)`` oldest first."""
        if self.filled < TRAIL_POINTS:
            return self.points[: self.filled]
        return np.roll(self.points, -self.head, axis=0)

    def ordered_steps(self) -> np.ndarray:
        """``(kept,)`` the motion steps of :meth:`ordered`'s rows (-1: not known)."""
        if self.filled < TRAIL_POINTS:
            return self.steps[: self.filled]
        return np.roll(self.steps, -self.head)

    def latest(self, count: int) -> np.ndarray:
        """``(count, objects, 2)`` the last ``count`` kept positions (at most
        :attr:`filled`), oldest first, without reordering the whole ring."""
        count = min(count, self.filled)
        rows = (self.head - count + np.arange(count)) % TRAIL_POINTS
        latest: np.ndarray = self.points[rows]
        return latest

    def nearest(
        self, point: tuple[float, float], reach: float, columns: Sequence[int]
    ) -> tuple[int, int] | None:
        """The kept position of objects ``columns`` nearest ``point`` (world frame), within
        ``reach`` world units: its column and motion step, or None (none that near, or its
        step unknown)."""
        if not self.filled or not len(columns):
            return None
        rows = np.arange(self.filled)
        kept = self.points[rows][:, list(columns)]  # (rows, columns, 2)
        distance = np.hypot(kept[..., 0] - point[0], kept[..., 1] - point[1])
        distance[self.steps[rows] < 0] = np.inf
        row, k = np.unravel_index(int(np.argmin(distance)), distance.shape)
        if not distance[row, k] <= reach:
            return None
        return int(columns[int(k)]), int(self.steps[row])


class TrailLayer:
    """The fading trails of every moving object, drawn on a layer added onto the view."""

    def __init__(self) -> None:
        self.surface: pygame.Surface | None = None
        self.view_key: tuple[object, ...] = ()
        self.drawn = 0  # Trails.kept when last drawn
        self._palette = Palette()

    def draw(
        self,
        target: pygame.Surface,
        trails: Trails,
        camera: Camera,
        objects: Sequence[WorldObject],
    ) -> None:
        x, y, w, h = camera.viewport
        key = (camera.viewport, camera.centre, camera.zoom, len(objects))
        colours = self._palette.array([o.colour for o in objects]).astype(np.float64)
        colours = colours + (255.0 - colours) * TRAIL_LIFT
        layer = self.surface
        if key != self.view_key or layer is None:
            layer = pygame.Surface((w, h))
            self.surface = layer
            self.view_key = key
            self._redraw(layer, trails, camera, colours)
        elif trails.kept != self.drawn:
            fresh = min(trails.kept - self.drawn, trails.filled - 1)
            points = trails.latest(fresh + 1)
            for k in range(1, len(points)):
                self._fade(layer)
                self._segments(layer, points[k - 1], points[k], camera, colours, TRAIL_BRIGHTNESS)
        self.drawn = trails.kept
        target.blit(layer, (x, y), special_flags=pygame.BLEND_ADD)

    def _fade(self, layer: pygame.Surface) -> None:
        keep = round(255 * TRAIL_FADE)
        layer.fill((keep, keep, keep), special_flags=pygame.BLEND_MULT)

    def _redraw(
        self, layer: pygame.Surface, trails: Trails, camera: Camera, colours: np.ndarray
    ) -> None:
        """Every kept segment, oldest first, each as dim as the fading has made it."""
        layer.fill((0, 0, 0))
        points = trails.ordered()
        count = len(points)
        if count < 2:
            return
        age = count - 1 - np.arange(1, count)
        brightness = TRAIL_BRIGHTNESS * TRAIL_FADE**age
        self._segments(layer, points[:-1], points[1:], camera, colours, brightness[:, None])

    def _segments(
        self,
        layer: pygame.Surface,
        start: np.ndarray,
        end: np.ndarray,
        camera: Camera,
        colours: np.ndarray,
        brightness: float | np.ndarray,
    ) -> None:
        """Segments from ``start`` to ``end`` (world units, ``(..., objects, 2)``) in each
        object's colour times ``brightness`` (a number or one per leading row)."""
        x, y, _, _ = camera.viewport
        offset = np.array([x, y])
        a = camera.to_screen(start.reshape(-1, 2)) - offset
        b = camera.to_screen(end.reshape(-1, 2)) - offset
        shades = (colours * np.asarray(brightness)[..., None]).astype(np.int64)
        draw_segments(layer, a, b, shades.reshape(-1, 3), TRAIL_PIXELS)
