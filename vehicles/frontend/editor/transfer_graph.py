"""The transfer-function editor (paper Figure 1): the function's points on a cartesian grid.

Click empty space to add a point, drag a point to move it, right-click (or select and press
Delete) to remove it; the wheel zooms and a middle-button drag pans; a dot shows the node's
current input and output on the curve. Points keep
their order in x: a point dragged past a neighbour stops at it. Dragged (or added) within a few
pixels of a neighbour's x, a point snaps onto it and makes a vertical step (a threshold, paper
2.3); a neighbour already in a step keeps the dragged point just short of it, since at most two
points share an x.

The view fits the function's points with a margin (and the origin, so the axes show), and fits
them again whenever they change from outside the graph (typed into the parameter field, undone,
loaded); the grid is drawn at a round step (1, 2 or 5 times a power of ten) with its values
written along the edges, so a step at x = 150 reads as such.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import pygame

Pixel = tuple[float, float]  # a screen point, pixels
Points = list[list[float]]  # the transfer function's (x, y) points, in order of x

GRID = (45, 48, 60)
AXES = (100, 104, 120)
CURVE = (240, 200, 80)
POINT = (255, 255, 255)
LIVE = (120, 220, 255)
PICK_PIXELS = 8.0  # how close a click must be to a point
MIN_GAP = 1e-3  # smallest x step beside a vertical step (which two points already share)
SNAP_PIXELS = 6.0  # this close to a neighbour's x, a point snaps onto it: a vertical step
MARGIN = 0.25  # of the points' span added round the view
ZOOM_STEP = 1.2  # one wheel notch
TICKS = 5  # grid lines wanted across each axis, about
NICE_STEPS = (1.0, 2.0, 5.0, 10.0)  # a grid step is one of these times a power of ten
TICK_TEXT = (150, 155, 175)
TICK_FONT_SIZE = 14  # pixels
TICK_PAD = 2  # pixels between a tick's value and the graph's edge


class TransferGraph:
    """The points of one transfer node, drawn in a screen rectangle.

    Edits are reported as the new list of points (``press``/``release``/``remove_selected``
    return it, or None when nothing changed); the caller turns it into a SetParams edit.
    """

    def __init__(self, node_id: str, rect: pygame.Rect, points: Sequence[Sequence[float]]) -> None:
        self.node_id = node_id
        self.rect = pygame.Rect(rect)
        self.points = [list(map(float, p)) for p in points]
        self.live: tuple[float, float] = (0.0, 0.0)
        self.dragging: int | None = None
        self.selected: int | None = None
        self._view = self._fit()

    def show(self, points: list) -> None:
        """Show the node's points as they now are: when they changed from outside the graph
        (not by a drag here), the view fits them again."""
        if self.dragging is not None:
            return
        fresh = [list(map(float, p)) for p in points]
        if fresh != self.points:
            self.points = fresh
            self._view = self._fit()

    def _fit(self) -> tuple[float, float, float, float]:
        xs = [p[0] for p in self.points] + [0.0, 1.0]
        ys = [p[1] for p in self.points] + [0.0, 1.0]
        x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
        dx, dy = (x1 - x0) * MARGIN or 1.0, (y1 - y0) * MARGIN or 1.0
        return x0 - dx, x1 + dx, y0 - dy, y1 + dy

    def to_screen(self, x: float, y: float) -> tuple[float, float]:
        x0, x1, y0, y1 = self._view
        r = self.rect
        return (r.x + (x - x0) / (x1 - x0) * r.width, r.bottom - (y - y0) / (y1 - y0) * r.height)

    def to_graph(self, pixel: Pixel) -> tuple[float, float]:
        x0, x1, y0, y1 = self._view
        r = self.rect
        return (
            x0 + (pixel[0] - r.x) / r.width * (x1 - x0),
            y0 + (r.bottom - pixel[1]) / r.height * (y1 - y0),
        )

    def _nearest(self, pixel: Pixel) -> int | None:
        best: int | None = None
        best_d = PICK_PIXELS
        for i, (x, y) in enumerate(self.points):
            d = math.dist(self.to_screen(x, y), pixel)
            if d < best_d:
                best, best_d = i, d
        return best

    def press(self, pixel: Pixel, button: int) -> Points | None:
        hit = self._nearest(pixel)
        if button == 3:
            if hit is not None and len(self.points) > 1:
                del self.points[hit]
                self.selected = None
                return self.points
            return None
        if hit is not None:
            self.dragging = self.selected = hit
            return None
        x, y = self.to_graph(pixel)
        near = [p[0] for p in self.points if self._snaps(x, p[0])]
        if len(near) > 1:
            return None  # at most two points share an x (or it is too close to tell which)
        x = near[0] if near else x
        self.points.append([x, y])
        self.points.sort(key=lambda p: p[0])
        self.selected = next(i for i, p in enumerate(self.points) if p == [x, y])
        return self.points

    def drag(self, pixel: Pixel) -> None:
        i = self.dragging
        if i is None:
            return
        points = self.points
        x, y = self.to_graph(pixel)
        low = points[i - 1][0] if i > 0 else -math.inf
        high = points[i + 1][0] if i + 1 < len(points) else math.inf
        # a neighbour already in a step keeps this point just off its x
        if i > 1 and points[i - 2][0] == low:
            low += MIN_GAP
        elif self._snaps(x, low):
            x = low
        if i + 2 < len(points) and points[i + 2][0] == high:
            high -= MIN_GAP
        elif self._snaps(x, high):
            x = high
        points[i] = [min(max(x, low), high), y]

    def _snaps(self, x: float, target: float) -> bool:
        """Whether graph x lies within :data:`SNAP_PIXELS` of a finite target x on screen."""
        if not math.isfinite(target):
            return False
        return abs(self.to_screen(x, 0.0)[0] - self.to_screen(target, 0.0)[0]) <= SNAP_PIXELS

    def zoom(self, pixel: Pixel, notches: float) -> None:
        """Zoom the view about a pixel (the wheel), keeping the point under it in place."""
        gx, gy = self.to_graph(pixel)
        x0, x1, y0, y1 = self._view
        factor = ZOOM_STEP**-notches
        self._view = (
            gx + (x0 - gx) * factor,
            gx + (x1 - gx) * factor,
            gy + (y0 - gy) * factor,
            gy + (y1 - gy) * factor,
        )

    def pan(self, dx: float, dy: float) -> None:
        """Move the view by a drag of (dx, dy) pixels."""
        x0, x1, y0, y1 = self._view
        sx = (x1 - x0) / self.rect.width
        sy = (y1 - y0) / self.rect.height
        self._view = (x0 - dx * sx, x1 - dx * sx, y0 + dy * sy, y1 + dy * sy)

    def release(self) -> Points | None:
        self.dragging = None
        return self.points

    def remove_selected(self) -> Points | None:
        if self.selected is None or len(self.points) <= 1:
            return None
        del self.points[self.selected]
        self.selected = None
        return self.points

    def draw(self, surface: pygame.Surface) -> None:
        r = self.rect
        pygame.draw.rect(surface, (22, 24, 32), r)
        x0, x1, y0, y1 = self._view
        font = pygame.font.Font(None, TICK_FONT_SIZE)
        for gx in ticks(x0, x1):
            sx = self.to_screen(gx, y0)[0]
            pygame.draw.line(surface, GRID, (sx, r.top), (sx, r.bottom))
            label = font.render(f"{gx:g}", True, TICK_TEXT)
            left = min(
                max(sx - label.get_width() / 2, r.left + TICK_PAD), r.right - label.get_width()
            )
            surface.blit(label, (left, r.bottom - label.get_height() - TICK_PAD))
        for gy in ticks(y0, y1):
            sy = self.to_screen(x0, gy)[1]
            pygame.draw.line(surface, GRID, (r.left, sy), (r.right, sy))
            label = font.render(f"{gy:g}", True, TICK_TEXT)
            top = min(max(sy - label.get_height() / 2, r.top), r.bottom - label.get_height())
            surface.blit(label, (r.left + TICK_PAD, top))
        ox, oy = self.to_screen(0, 0)
        pygame.draw.line(surface, AXES, (ox, r.top), (ox, r.bottom))
        pygame.draw.line(surface, AXES, (r.left, oy), (r.right, oy))
        first, last = self.points[0], self.points[-1]
        line = [
            self.to_screen(x0, first[1]),
            *(self.to_screen(*p) for p in self.points),
            self.to_screen(x1, last[1]),
        ]
        pygame.draw.lines(surface, CURVE, False, line, 2)
        for i, p in enumerate(self.points):
            pygame.draw.circle(surface, POINT, self.to_screen(*p), 5 if i == self.selected else 4)
        lx, ly = self.live
        if x0 <= lx <= x1 and y0 <= ly <= y1:
            pygame.draw.circle(surface, LIVE, self.to_screen(lx, ly), 5)
        pygame.draw.rect(surface, AXES, r, 1)


def ticks(low: float, high: float) -> list[float]:
    """Round values between ``low`` and ``high`` (graph units) for grid lines: about
    :data:`TICKS` of them, a step of 1, 2 or 5 times a power of ten apart."""
    span = high - low
    if not span > 0 or not math.isfinite(span):
        return []
    rough = span / TICKS
    power = 10.0 ** math.floor(math.log10(rough))
    step = next(k * power for k in NICE_STEPS if k * power >= rough)
    first = math.ceil(low / step)
    return [round(k * step, 12) for k in range(first, math.floor(high / step) + 1)]
