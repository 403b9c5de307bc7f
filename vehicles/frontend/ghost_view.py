"""Drawing a ghost of the future (:class:`~vehicles.explain.ghost.Ghost`): faint, where every
moving object would go with the pending change (a solid line) and, where that differs, where
it goes without it (a dashed line), with a small ring where the two part.

The paths are world-frame positions, one a motion step; rows where an object is not in the
world (NaN) break its line. The lines are drawn on a see-through layer of the viewport's size,
drawn again only when the ghost or the camera changes.
"""

from __future__ import annotations

import numpy as np
import pygame

from vehicles.explain.ghost import Future, Ghost
from vehicles.frontend.camera import Camera

WITH_CHANGE = (255, 226, 140, 170)  # RGBA: the path with the change
WITHOUT = (190, 196, 220, 120)  # RGBA: the path without it
PARTING = (255, 255, 255, 230)  # RGBA: the ring where they part
PATH_PIXELS = 2  # width of a ghost's path
RING_PIXELS = 6  # radius of the ring where two paths part
RING_WIDTH = 2  # pixels
DASH_ON, DASH_OFF = 6, 4  # motion steps drawn, then left out, along a dashed path


def runs(points: np.ndarray) -> list[np.ndarray]:
    """The stretches of ``(n, 2)`` points with no NaN row, each of two points or more."""
    finite = np.isfinite(points).all(axis=1)
    edges = np.flatnonzero(np.diff(np.concatenate(([0], finite.astype(np.int8), [0]))))
    return [points[a:b] for a, b in zip(edges[::2], edges[1::2], strict=True) if b - a > 1]


def dashes(points: np.ndarray) -> list[np.ndarray]:
    """The pieces of a path drawn dashed: :data:`DASH_ON` steps of every
    ``DASH_ON + DASH_OFF``."""
    period = DASH_ON + DASH_OFF
    pieces = [points[k : k + DASH_ON + 1] for k in range(0, len(points) - 1, period)]
    return [p for p in pieces if len(p) > 1]


class GhostLayer:
    """The ghost, drawn over the world view."""

    def __init__(self) -> None:
        self.surface: pygame.Surface | None = None
        self._ghost: Ghost | None = None  # the ghost drawn on the layer
        self._view: tuple[object, ...] = ()  # ... through this camera

    def draw(self, target: pygame.Surface, camera: Camera, ghost: Ghost) -> None:
        """Draw ``ghost`` in ``camera``'s viewport on ``target``."""
        x, y, w, h = camera.viewport
        view = (tuple(camera.viewport), tuple(camera.centre), camera.zoom)
        layer = self.surface
        if layer is None or layer.get_size() != (max(w, 1), max(h, 1)):
            layer = self.surface = pygame.Surface((max(w, 1), max(h, 1)), pygame.SRCALPHA)
            self._ghost = None
        if ghost is not self._ghost or view != self._view:
            layer.fill((0, 0, 0, 0))
            self._paths(layer, camera, ghost)
            self._ghost, self._view = ghost, view
        target.blit(layer, (x, y))

    def _paths(self, layer: pygame.Surface, camera: Camera, ghost: Ghost) -> None:
        offset = np.array(camera.viewport[:2], dtype=np.float64)
        with_change, without = ghost.with_change, ghost.without

        def pixels(future: Future, name: str) -> np.ndarray:
            screen: np.ndarray = camera.to_screen(future.path(name)) - offset
            return screen

        rings = []
        for name in with_change.names:
            path = pixels(with_change, name)
            parted = ghost.parted.get(name)
            if parted is not None and name in without.names:
                k = max(parted - without.start - 1, 0)  # from the last step they shared
                for run in runs(pixels(without, name)[k:]):
                    for dash in dashes(run):
                        pygame.draw.lines(layer, WITHOUT, False, dash.tolist(), PATH_PIXELS)
            for run in runs(path):
                pygame.draw.lines(layer, WITH_CHANGE, False, run.tolist(), PATH_PIXELS)
            row = None if parted is None else parted - with_change.start
            if row is not None and 0 <= row < len(path) and np.isfinite(path[row]).all():
                rings.append(path[row])
        for centre in rings:  # on top of every path
            pygame.draw.circle(layer, PARTING, centre.tolist(), RING_PIXELS, RING_WIDTH)
