"""World to screen and back. World y points up, screen y down; one world unit is ``zoom`` px."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MIN_ZOOM, MAX_ZOOM = 0.05, 20.0  # pixels per world unit
ZOOM_STEP = 1.15  # one wheel notch
FIT_MARGIN = 0.95  # fraction of the view the world fills after a fit


@dataclass
class Camera:
    """A view of the world in a screen rectangle.

    Attributes:
        centre: the world point at the middle of the view (world units).
        zoom: pixels per world unit.
        viewport: ``(x, y, width, height)`` of the view on the screen, pixels.
        fitted: the world size last fitted, while the view has not been zoomed or panned
            since (None after that).
    """

    centre: tuple[float, float] = (0.0, 0.0)
    zoom: float = 1.0
    viewport: tuple[int, int, int, int] = (0, 0, 800, 600)
    fitted: tuple[float, float] | None = None

    def fit(self, world_size: tuple[float, float]) -> None:
        """Show the whole world, centred."""
        w, h = world_size
        _, _, vw, vh = self.viewport
        self.centre = (w / 2.0, h / 2.0)
        self.zoom = min(vw / w, vh / h) * FIT_MARGIN
        self.fitted = world_size

    def reframe(self, viewport: tuple[int, int, int, int]) -> None:
        """Move the view to a new screen rectangle (the window was resized): a fitted view
        is fitted again; otherwise the same world point stays in the middle, and the zoom
        changes with the rectangle, so about the same part of the world stays in view."""
        _, _, old_w, old_h = self.viewport
        self.viewport = viewport
        if self.fitted is not None:
            self.fit(self.fitted)
            return
        _, _, vw, vh = viewport
        if old_w > 0 and old_h > 0:
            wanted = self.zoom * min(vw / old_w, vh / old_h)
            self.zoom = float(np.clip(wanted, MIN_ZOOM, MAX_ZOOM))

    def to_screen(self, points: np.ndarray) -> np.ndarray:
        """``(N, 2)`` world points to screen pixels (floats)."""
        x, y, vw, vh = self.viewport
        p = np.asarray(points, dtype=np.float64)
        sx = x + vw / 2.0 + (p[..., 0] - self.centre[0]) * self.zoom
        sy = y + vh / 2.0 - (p[..., 1] - self.centre[1]) * self.zoom
        return np.stack((sx, sy), axis=-1)

    def point_to_screen(self, point: tuple[float, float]) -> tuple[float, float]:
        s = self.to_screen(np.array([point]))[0]
        return float(s[0]), float(s[1])

    def to_world(self, pixel: tuple[float, float]) -> tuple[float, float]:
        x, y, vw, vh = self.viewport
        wx = self.centre[0] + (pixel[0] - x - vw / 2.0) / self.zoom
        wy = self.centre[1] - (pixel[1] - y - vh / 2.0) / self.zoom
        return wx, wy

    def zoom_at(self, pixel: tuple[float, float], notches: float) -> None:
        """Zoom by wheel notches, keeping the world point under ``pixel`` where it is."""
        self.fitted = None
        before = self.to_world(pixel)
        self.zoom = float(np.clip(self.zoom * ZOOM_STEP**notches, MIN_ZOOM, MAX_ZOOM))
        after = self.to_world(pixel)
        self.centre = (
            self.centre[0] + before[0] - after[0],
            self.centre[1] + before[1] - after[1],
        )

    def pan_pixels(self, dx: float, dy: float) -> None:
        """Move the view by a drag of ``(dx, dy)`` pixels (the world follows the pointer)."""
        self.fitted = None
        self.centre = (self.centre[0] - dx / self.zoom, self.centre[1] + dy / self.zoom)
