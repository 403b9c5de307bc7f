"""Where the diagram lies on the screen, and what the pointer is over.

:class:`DiagramView` maps editor units (pixels at zoom 1, y down; see
:mod:`~vehicles.frontend.editor.diagram`) to screen pixels inside the diagram's area: a zoom
and a pan (the editor point at the area's top-left corner). It fits a diagram into view and
finds the port, box or wire under a pixel.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass

import numpy as np
import pygame

from vehicles.frontend.editor.diagram import BOX_WIDTH, PORT_RADIUS, Box
from vehicles.network.model import Connection, Network, split_port

FIT_MARGIN = (24.0, 20.0)  # pixels kept round a fitted diagram, across and down
MAX_FIT_ZOOM = 1.0  # a fitted diagram is never drawn larger than its editor units
MIN_ZOOM, MAX_ZOOM = 0.2, 3.0
WHEEL_ZOOM = 1.15  # zoom factor per wheel step
START_PAN = (-40.0, -20.0)  # editor units at the area's top-left before the first fit
PORT_SLACK = 2.0  # pixels beyond a port's radius that still pick it
WIRE_PICK_PIXELS = 6.0  # how close a click must be to a wire

Point = tuple[float, float]


@dataclass(frozen=True)
class PortHit:
    """A port under the pointer: its box, its side ("in" or "out") and its index there."""

    box: Box
    side: str
    index: int

    @property
    def name(self) -> str:
        """The port's name on its box ("" for a sensor's output or an effector's input)."""
        ports = self.box.outputs if self.side == "out" else self.box.inputs
        return ports[self.index]

    @property
    def reference(self) -> str:
        """How a connection names the port (``love.in0``, ``left_eye``)."""
        return self.box.reference(self.name)


class DiagramView:
    """Zoom and pan of the diagram in its area.

    Args:
        area: the diagram's screen rectangle now (it changes with the selection's panel).
    """

    def __init__(self, area: Callable[[], pygame.Rect]) -> None:
        self.area = area
        self.zoom = 1.0
        self.pan: Point = START_PAN  # editor units at the top-left of the area

    def to_screen(self, x: float, y: float) -> Point:
        """The pixel of an editor point."""
        a = self.area()
        return a.x + (x - self.pan[0]) * self.zoom, a.y + (y - self.pan[1]) * self.zoom

    def to_editor(self, pixel: Point) -> Point:
        """The editor point of a pixel."""
        a = self.area()
        return (
            self.pan[0] + (pixel[0] - a.x) / self.zoom,
            self.pan[1] + (pixel[1] - a.y) / self.zoom,
        )

    def box_rect(self, box: Box) -> pygame.Rect:
        """A box's rectangle on the screen, pixels."""
        x, y = self.to_screen(box.x, box.y)
        return pygame.Rect(x, y, BOX_WIDTH * self.zoom, box.height * self.zoom)

    def shows(self, box: Box) -> bool:
        """Whether the whole box lies inside the area."""
        return self.area().contains(self.box_rect(box))

    def fit(self, boxes: Iterable[Box]) -> None:
        """Zoom and pan so every box is in view (never larger than editor units: a small
        network stays at zoom 1, in the top-left corner)."""
        boxes = list(boxes)
        if not boxes:
            return
        left = min(b.x for b in boxes)
        top = min(b.y for b in boxes)
        right = max(b.x + BOX_WIDTH for b in boxes)
        bottom = max(b.y + b.height for b in boxes)
        a = self.area()
        room_x, room_y = a.width - 2 * FIT_MARGIN[0], a.height - 2 * FIT_MARGIN[1]
        wanted = min(MAX_FIT_ZOOM, room_x / (right - left), room_y / max(bottom - top, 1.0))
        self.zoom = float(np.clip(wanted, MIN_ZOOM, MAX_ZOOM))
        self.pan = (left - FIT_MARGIN[0] / self.zoom, top - FIT_MARGIN[1] / self.zoom)

    def zoom_at(self, pixel: Point, steps: float) -> None:
        """Zoom by wheel steps, keeping the editor point under ``pixel`` where it is."""
        before = self.to_editor(pixel)
        self.zoom = float(np.clip(self.zoom * WHEEL_ZOOM**steps, MIN_ZOOM, MAX_ZOOM))
        after = self.to_editor(pixel)
        self.pan = (self.pan[0] + before[0] - after[0], self.pan[1] + before[1] - after[1])

    def scroll(self, dx: float, dy: float) -> None:
        """Move the view by pixels (the diagram moves the other way)."""
        self.pan = (self.pan[0] + dx / self.zoom, self.pan[1] + dy / self.zoom)

    # -- what is under a pixel -------------------------------------------------------------

    def port_at(self, pixel: Point, boxes: dict[str, Box]) -> PortHit | None:
        reach = PORT_RADIUS * self.zoom + PORT_SLACK
        for box in boxes.values():
            for k in range(len(box.outputs)):
                if math.dist(self.to_screen(*box.output_at(k)), pixel) <= reach:
                    return PortHit(box, "out", k)
            for k in range(len(box.inputs)):
                if math.dist(self.to_screen(*box.input_at(k)), pixel) <= reach:
                    return PortHit(box, "in", k)
        return None

    def box_at(self, pixel: Point, boxes: dict[str, Box]) -> Box | None:
        x, y = self.to_editor(pixel)
        for box in reversed(list(boxes.values())):
            if box.contains(x, y):
                return box
        return None

    def wire_at(self, pixel: Point, network: Network, boxes: dict[str, Box]) -> int | None:
        """The index of the wire nearest ``pixel``, within :data:`WIRE_PICK_PIXELS`."""
        best: int | None = None
        best_d = WIRE_PICK_PIXELS
        for i, wire in enumerate(network.connections):
            ends = wire_ends(wire, boxes)
            if ends is None:
                continue
            d = segment_distance(pixel, self.to_screen(*ends[0]), self.to_screen(*ends[1]))
            if d < best_d:
                best, best_d = i, d
        return best


def wire_ends(wire: Connection, boxes: dict[str, Box]) -> tuple[Point, Point] | None:
    """A wire's two ends in editor units, or None when a box or port is missing."""
    (sn, sp), (tn, tp) = split_port(wire.source), split_port(wire.target)
    source, target = boxes.get(sn), boxes.get(tn)
    if source is None or target is None:
        return None
    try:
        k = source.outputs.index(sp or source.outputs[0])
        j = target.inputs.index(tp or target.inputs[0])
    except (ValueError, IndexError):
        return None
    return source.output_at(k), target.input_at(j)


def wire_value(wire: Connection, boxes: dict[str, Box], outputs: np.ndarray) -> float:
    """What a wire carries now: its scale times its source's output (as the wires hear it:
    0 from a muted node), plus its offset; 0 for a muted wire."""
    if wire.muted:
        return 0.0
    name, port = split_port(wire.source)
    box = boxes.get(name)
    if box is None or not box.outputs:
        return 0.0
    k = box.outputs.index(port or box.outputs[0])
    return wire.scale * float(outputs[box.output_slots[k]]) + wire.offset


def segment_distance(p: Point, a: Point, b: Point) -> float:
    """Pixels from point ``p`` to the segment from ``a`` to ``b`` (screen pixels)."""
    ax, ay = a
    bx, by = b
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / length2))
    return math.hypot(p[0] - ax - t * dx, p[1] - ay - t * dy)
