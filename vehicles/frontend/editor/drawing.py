"""Drawing the diagram: boxes with their ports, wires thick and warm (or cool, when negative)
with the value they carry, the wire being drawn, a hover label, and the scope that plots a
node's first output over the last seconds. A muted node's box and a muted wire are drawn
dimmed.

The diagram's text scales with the zoom (so a label stays inside its box in a fitted diagram)
and is never smaller than :data:`MIN_FONT_SIZE` pixels.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable

import numpy as np
import pygame

from vehicles.frontend.editor.diagram import Box
from vehicles.frontend.editor.geometry import DiagramView, wire_ends, wire_value
from vehicles.frontend.editor.transfer_graph import TransferGraph
from vehicles.frontend.widgets import GAP, wrap
from vehicles.network.model import Network, Node
from vehicles.network.ports import NodeSlots

SHADE = (12, 14, 20, 225)  # the overlay's background over the world
SHADE_TRANSLUCENT = (12, 14, 20, 110)  # ... when the player wants to see the world through it
LABEL_FONT_SIZE = 18  # pixels at zoom 1: a box's label
PORT_FONT_SIZE = 15  # pixels at zoom 1: a port's name
MIN_FONT_SIZE = 10  # pixels: the diagram's text is never smaller
LABEL_INSET = 4.0  # editor units from a box's corner to its label
PORT_DOT = 4.0  # editor units: a port's dot's radius
MIN_PORT_DOT = 2.5  # pixels
PORT_TEXT_GAP = 3  # pixels between a port's dot and its name
BOX_CORNER = 4  # pixels: a box's rounded corners
HOVER_TEXT = (255, 240, 160)
HOVER_BACKGROUND = (20, 20, 28)  # behind a hover label, so it reads over the wires
HOVER_BORDER = (90, 95, 115)
HOVER_PAD = 4  # pixels around a hover label's text
HOVER_OFFSET = (14, 10)  # pixels from the pointer to a hover label
HOVER_CORNER = 3  # pixels: a hover label's rounded corners
PORT_TEXT = (160, 165, 185)
BOX_COLOURS = {"sensor": (40, 70, 90), "node": (55, 55, 75), "effector": (90, 60, 40)}
MUTED_BOX = (34, 34, 42)  # a muted node's box: dimmed
MUTED_TEXT = (120, 122, 136)  # its label and ports
MUTED_WIRE = (62, 64, 74)  # a muted wire
BOX_BORDER = (90, 95, 115)
SELECTED = (255, 255, 255)
TEXT = (225, 228, 236)
WIRE_POSITIVE = np.array([255, 170, 60])
WIRE_NEGATIVE = np.array([90, 160, 255])
WIRE_IDLE = (110, 112, 125)
MAX_WIRE_WIDTH = 6  # pixels, for a strong signal
FULL_WIRE = 2.0  # a wire carrying this much (or more) is drawn at its widest
SELECTED_WIRE_EXTRA = 2  # pixels wider for the selected wire
WIRING_LINE = 2  # pixels: the wire being drawn from a port to the pointer
SCOPE_SIZE = (260, 110)  # pixels, at most
GRAPH_SIZE = (300, 200)  # pixels, at most: the transfer graph
DEFAULT_POINTS = [[0, 0], [1, 1]]  # a transfer function's points when it names none
SCOPE_SECONDS = 5.0  # of history in the scope
SCOPE_RATE = 60  # samples per second (one a frame)
SCOPE_BACKGROUND = (25, 28, 38)
SCOPE_TRACE = (120, 220, 255)
SCOPE_FLOOR = 1e-9  # the scope's top when every value is at or below 0
CAPTION_INSET = 4  # pixels from the scope's corner to its caption


class Painter:
    """Draws a diagram through a :class:`DiagramView`; keeps its fonts by size.

    Args:
        view: the diagram's zoom and pan.
        font: the hover labels' and the scope's font.
    """

    def __init__(self, view: DiagramView, font: pygame.font.Font) -> None:
        self.view = view
        self.font = font
        self._fonts: dict[int, pygame.font.Font] = {}  # pixels: the diagram's, by zoom

    def shade(self, surface: pygame.Surface, rect: pygame.Rect, translucent: bool) -> None:
        """The editor's background over the world."""
        shade = pygame.Surface(rect.size, pygame.SRCALPHA)
        shade.fill(SHADE_TRANSLUCENT if translucent else SHADE)
        surface.blit(shade, rect.topleft)

    def wires(
        self,
        surface: pygame.Surface,
        network: Network,
        boxes: dict[str, Box],
        outputs: np.ndarray,
        selected: int | None,
    ) -> None:
        for i, wire in enumerate(network.connections):
            ends = wire_ends(wire, boxes)
            if ends is None:
                continue
            value = wire_value(wire, boxes, outputs)
            strength = min(abs(value), 1.0)
            base = WIRE_POSITIVE if value >= 0 else WIRE_NEGATIVE
            colour = tuple(int(c) for c in (np.array(WIRE_IDLE) * (1 - strength) + base * strength))
            width = 1 + round((MAX_WIRE_WIDTH - 1) * min(abs(value) / FULL_WIRE, 1.0))
            if wire.muted:
                colour, width = MUTED_WIRE, 1
            if i == selected:
                colour, width = SELECTED, width + SELECTED_WIRE_EXTRA
            a, b = self.view.to_screen(*ends[0]), self.view.to_screen(*ends[1])
            pygame.draw.line(surface, colour, a, b, width)

    def boxes(self, surface: pygame.Surface, boxes: Iterable[Box], selected: set[str]) -> None:
        for box in boxes:
            self._box(surface, box, box.name in selected)

    def _box(self, surface: pygame.Surface, box: Box, selected: bool) -> None:
        view = self.view
        z = view.zoom
        rect = view.box_rect(box)
        fill, ink = (MUTED_BOX, MUTED_TEXT) if box.muted else (BOX_COLOURS[box.kind], TEXT)
        pygame.draw.rect(surface, fill, rect, border_radius=BOX_CORNER)
        border = SELECTED if selected else BOX_BORDER
        pygame.draw.rect(surface, border, rect, 1, border_radius=BOX_CORNER)
        label = self._font(LABEL_FONT_SIZE).render(box.label, True, ink)
        surface.blit(label, (rect.x + LABEL_INSET * z, rect.y + LABEL_INSET * z))
        small = self._font(PORT_FONT_SIZE)
        radius = max(PORT_DOT * z, MIN_PORT_DOT)
        for k, name in enumerate(box.inputs):
            px, py = view.to_screen(*box.input_at(k))
            pygame.draw.circle(surface, ink, (px, py), radius)
            if name:
                text = small.render(name, True, PORT_TEXT)
                surface.blit(text, (px + radius + PORT_TEXT_GAP, py - text.get_height() / 2))
        for k, name in enumerate(box.outputs):
            px, py = view.to_screen(*box.output_at(k))
            pygame.draw.circle(surface, ink, (px, py), radius)
            if name:
                text = small.render(name, True, PORT_TEXT)
                left = px - radius - PORT_TEXT_GAP - text.get_width()
                surface.blit(text, (left, py - text.get_height() / 2))

    def wiring(
        self, surface: pygame.Surface, box: Box, output: int, pointer: tuple[int, int]
    ) -> None:
        """The wire being drawn, from an output port to the pointer."""
        start = self.view.to_screen(*box.output_at(output))
        pygame.draw.line(surface, SELECTED, start, pointer, WIRING_LINE)

    def hover(self, surface: pygame.Surface, pointer: tuple[int, int], text: str) -> None:
        """A label by the pointer, wrapped to the surface's clip and kept inside it."""
        clip = surface.get_clip()
        lines = wrap(self.font, text, clip.width - 4 * HOVER_PAD)
        rendered = [self.font.render(line, True, HOVER_TEXT) for line in lines]
        width = max(r.get_width() for r in rendered)
        height = sum(r.get_height() for r in rendered)
        where = pygame.Rect(
            pointer[0] + HOVER_OFFSET[0], pointer[1] + HOVER_OFFSET[1], width, height
        )
        where.right = min(where.right, clip.right - 2 * HOVER_PAD)
        where.left = max(where.left, clip.left + 2 * HOVER_PAD)
        if where.bottom > clip.bottom - 2 * HOVER_PAD:  # above the pointer instead
            where.bottom = pointer[1] - HOVER_OFFSET[1]
        back = where.inflate(2 * HOVER_PAD, 2 * HOVER_PAD)
        pygame.draw.rect(surface, HOVER_BACKGROUND, back, border_radius=HOVER_CORNER)
        pygame.draw.rect(surface, HOVER_BORDER, back, 1, border_radius=HOVER_CORNER)
        y = where.y
        for line in rendered:  # one under another
            surface.blit(line, (where.x, y))
            y += line.get_height()

    def _font(self, size: int) -> pygame.font.Font:
        """The diagram's font of ``size`` pixels at zoom 1, scaled with the zoom, never below
        :data:`MIN_FONT_SIZE`."""
        pixels = max(round(size * self.view.zoom), MIN_FONT_SIZE)
        if pixels not in self._fonts:
            self._fonts[pixels] = pygame.font.Font(None, pixels)
        return self._fonts[pixels]


class ScopePlot:
    """The last seconds of one node's first output, plotted in a corner of the diagram."""

    def __init__(self) -> None:
        self.trace: deque[float] = deque(maxlen=int(SCOPE_SECONDS * SCOPE_RATE))

    def clear(self) -> None:
        self.trace.clear()

    def draw_node(
        self,
        surface: pygame.Surface,
        font: pygame.font.Font,
        area: pygame.Rect,
        slots: NodeSlots,
        outputs: np.ndarray,
    ) -> None:
        """Plot a node's first output in the bottom-left corner of the diagram's ``area``."""
        if not slots.outputs:
            return
        width, height = corner_size(area, SCOPE_SIZE)
        rect = pygame.Rect(area.x + GAP, area.bottom - height - GAP, width, height)
        port = f"{slots.node_id}.{slots.outputs[0]}"
        self.draw(surface, font, rect, port, float(outputs[slots.output_start]))

    def draw(
        self,
        surface: pygame.Surface,
        font: pygame.font.Font,
        rect: pygame.Rect,
        port: str,
        value: float,
    ) -> None:
        """Add ``value`` (one frame's) and draw the trace in ``rect`` with its caption."""
        self.trace.append(value)
        pygame.draw.rect(surface, SCOPE_BACKGROUND, rect)
        pygame.draw.rect(surface, BOX_BORDER, rect, 1)
        values = np.array(self.trace)
        low, high = min(values.min(), 0.0), max(values.max(), SCOPE_FLOOR)
        xs = rect.x + np.linspace(0, rect.width, len(values))
        ys = rect.bottom - (values - low) / (high - low) * rect.height
        if len(values) > 1:
            pygame.draw.lines(surface, SCOPE_TRACE, False, np.stack((xs, ys), 1).tolist(), 1)
        caption = f"{port}  {values[-1]:.3f}  (last {SCOPE_SECONDS:g} s)"
        inset = (rect.x + CAPTION_INSET, rect.y + CAPTION_INSET)
        surface.blit(font.render(caption, True, TEXT), inset)


def placed_graph(
    graph: TransferGraph | None,
    node: Node,
    slots: NodeSlots,
    signals: tuple[np.ndarray, np.ndarray],
    area: pygame.Rect,
) -> TransferGraph:
    """The transfer graph of a transfer node in the bottom-right corner of the diagram's
    ``area``, showing its points and its live input and output (``signals``: the output and
    node input slots); ``graph`` is kept when it is that node's."""
    width, height = corner_size(area, GRAPH_SIZE)
    rect = pygame.Rect(area.right - width - GAP, area.bottom - height - GAP, width, height)
    points = node.params.get("points", DEFAULT_POINTS)
    if graph is None or graph.node_id != node.id:
        graph = TransferGraph(node.id, rect, points)
    graph.rect = rect
    graph.show(points)
    outputs, inputs = signals
    graph.live = (float(inputs[slots.input_start]), float(outputs[slots.output_start]))
    return graph


def corner_size(area: pygame.Rect, size: tuple[int, int]) -> tuple[int, int]:
    """The scope's or the transfer graph's size (pixels) in the diagram's bottom corners: as
    wanted, but each within half the diagram's width and height, so the two stay side by side
    and the diagram above them."""
    return (
        min(size[0], (area.width - 3 * GAP) // 2),
        min(size[1], area.height // 2 - GAP),
    )
