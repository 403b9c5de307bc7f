"""Trails: the recent path of every moving object, and a screen layer that draws them fading.

:class:`Trails` keeps a ring of recent positions (world units). :class:`TrailLayer` draws them
on a surface of their own: each newly kept position adds one short segment per object, and the
whole layer dims a little each time, so old parts of a path fade away without redrawing every
path every frame. When the camera moves, the layer is drawn again from the kept positions.
"""

from __future__ import annotations

import numpy as np
import pygame

TRAIL_POINTS = 120  # positions kept per object
TRAIL_EVERY = 3  # motion steps between kept positions
TRAIL_FADE = 0.975  # brightness kept by the layer each time a position is kept
TRAIL_BRIGHTNESS = 0.9  # of a fresh trail segment, relative to its colour
TRAIL_LIFT = 0.35  # a trail's colour is the object's lifted this far toward white
TRAIL_PIXELS = 2  # width of a trail


class Trails:
    def __init__(self, count: int) -> None:
        self.points = np.zeros((TRAIL_POINTS, count, 2))
        self.filled = 0
        self.head = 0
        self._since = 0
        self.kept = 0  # positions kept so far, ever

    def record(self, positions: np.ndarray) -> None:
        """Offer the positions after a motion step; one in :data:`TRAIL_EVERY` is kept."""
        self._since += 1
        if self._since < TRAIL_EVERY and self.filled:
            return
        self._since = 0
        self.points[self.head] = positions
        self.head = (self.head + 1) % TRAIL_POINTS
        self.filled = min(self.filled + 1, TRAIL_POINTS)
        self.kept += 1

    def clear(self) -> None:
        self.filled = 0
        self.head = 0

    def ordered(self) -> np.ndarray:
        """``(kept, objects, 2)`` oldest first."""
        if self.filled < TRAIL_POINTS:
            return self.points[: self.filled]
        return np.roll(self.points, -self.head, axis=0)


class TrailLayer:
    """The fading trails of every moving object, drawn on a layer added onto the view."""

    def __init__(self) -> None:
        self.surface: pygame.Surface | None = None
        self.view_key: tuple = ()
        self.drawn = 0  # Trails.kept when last drawn

    def draw(self, target: pygame.Surface, trails: Trails, camera, objects) -> None:
        x, y, w, h = camera.viewport
        key = (camera.viewport, camera.centre, camera.zoom, len(objects))
        colours = np.array([pygame.Color(o.colour)[:3] for o in objects], dtype=np.float64)
        colours = colours + (255.0 - colours) * TRAIL_LIFT
        if key != self.view_key or self.surface is None:
            self.surface = pygame.Surface((w, h))
            self.view_key = key
            self._redraw(trails, camera, colours)
        elif trails.kept != self.drawn:
            fresh = min(trails.kept - self.drawn, trails.filled - 1)
            points = trails.ordered()
            for k in range(len(points) - fresh, len(points)):
                self._fade()
                self._segments(points[k - 1], points[k], camera, colours, TRAIL_BRIGHTNESS)
        self.drawn = trails.kept
        target.blit(self.surface, (x, y), special_flags=pygame.BLEND_ADD)

    def _fade(self) -> None:
        keep = round(255 * TRAIL_FADE)
        self.surface.fill((keep, keep, keep), special_flags=pygame.BLEND_MULT)

    def _redraw(self, trails: Trails, camera, colours: np.ndarray) -> None:
        self.surface.fill((0, 0, 0))
        points = trails.ordered()
        count = len(points)
        for k in range(1, count):
            brightness = TRAIL_BRIGHTNESS * TRAIL_FADE ** (count - 1 - k)
            self._segments(points[k - 1], points[k], camera, colours, brightness)

    def _segments(self, start, end, camera, colours, brightness) -> None:
        x, y, _, _ = camera.viewport
        offset = np.array([x, y])
        a = (camera.to_screen(start) - offset).tolist()
        b = (camera.to_screen(end) - offset).tolist()
        shades = (colours * brightness).astype(int).tolist()
        line = pygame.draw.line
        for p, q, c in zip(a, b, shades, strict=True):
            line(self.surface, c, p, q, TRAIL_PIXELS)
