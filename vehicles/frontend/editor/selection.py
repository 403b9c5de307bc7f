"""What is selected in the diagram and what the pointer does there.

A click on a box selects it (Shift adds or removes it); a click on a wire selects the wire; a
click on nothing selects nothing. Dragging a box moves it, dragging from an output port to an
input port wires them (refused with the reason otherwise), and the right or middle button pans.
The selection acts through the callbacks it is given.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from vehicles.frontend.editor.diagram import Box
from vehicles.frontend.editor.geometry import DiagramView, Point
from vehicles.network.edits import Connect, Edit, MoveIcon
from vehicles.network.model import Network, Node

SELECT_BUTTON = 1  # the left mouse button selects, drags and wires
PAN_BUTTONS = (2, 3)  # the middle and right buttons pan
DRAG_SLACK = 2.0  # editor units a box must move before a drag counts as a move


@dataclass(frozen=True)
class Diagram:
    """What the selection reads and how it acts.

    Attributes:
        boxes: the diagram's boxes now, by name.
        network: the network now.
        apply: apply an edit (True when it was applied).
        refuse: tell the player why something was refused.
        changed: the selection changed (the panel shows it).
    """

    boxes: Callable[[], dict[str, Box]]
    network: Callable[[], Network]
    apply: Callable[[Edit], bool]
    refuse: Callable[[str], None]
    changed: Callable[[], None]


class Selection:
    """The selected boxes (by name) or wire (by index), and the pointer's drags.

    Args:
        view: the diagram's zoom and pan.
        diagram: what the selection reads and how it acts.
    """

    def __init__(self, view: DiagramView, diagram: Diagram) -> None:
        self.view = view
        self.diagram = diagram
        self.names: set[str] = set()
        self.wire: int | None = None
        self.pointer: tuple[int, int] = (0, 0)
        self.dragging: tuple[str, Point, Point] | None = None  # box, pointer and box at start
        self.wiring_from: tuple[Box, int] | None = None  # box and output index
        self.panning = False

    def choose(self, names: set[str] | None = None, wire: int | None = None) -> None:
        """Select these boxes, or this wire (nothing when neither is given)."""
        self.names = set(names or ())
        self.wire = wire
        self.diagram.changed()

    def single(self) -> str | None:
        """The one selected box's name, or None."""
        if len(self.names) != 1:
            return None
        (name,) = self.names
        return name

    def single_node(self) -> Node | None:
        """The one selected node, or None (none, several, or a sensor or effector)."""
        name = self.single()
        return next((n for n in self.diagram.network().nodes if n.id == name), None)

    def press(self, pixel: tuple[int, int], button: int, shift: bool) -> bool:
        if button in PAN_BUTTONS:
            self.panning = True
            return True
        if button != SELECT_BUTTON:
            return True
        boxes = self.diagram.boxes()
        hit = self.view.port_at(pixel, boxes)
        if hit is not None and hit.side == "out":
            self.wiring_from = (hit.box, hit.index)
            return True
        box = self.view.box_at(pixel, boxes)
        if box is not None:
            names = self.names ^ {box.name} if shift else {box.name}
            self.dragging = (box.name, self.view.to_editor(pixel), (box.x, box.y))
            self.choose(names)
            return True
        self.choose(wire=self.view.wire_at(pixel, self.diagram.network(), boxes))
        return True

    def motion(self, pixel: tuple[int, int], rel: tuple[int, int]) -> bool:
        self.pointer = pixel
        if self.panning:
            self.view.scroll(-rel[0], -rel[1])
            return True
        return self.dragging is not None or self.wiring_from is not None

    def release(self, pixel: tuple[int, int]) -> bool:
        self.panning = False
        if self.wiring_from is not None:
            self._wire_to(pixel)
            return True
        if self.dragging is not None:
            name, start, origin = self.dragging
            self.dragging = None
            end = self.view.to_editor(pixel)
            if math.dist(start, end) > DRAG_SLACK:
                at = (origin[0] + end[0] - start[0], origin[1] + end[1] - start[1])
                self.diagram.apply(MoveIcon(name, at))
            return True
        return False

    def _wire_to(self, pixel: tuple[int, int]) -> None:
        """Finish drawing a wire at ``pixel``: connect it to the input port there."""
        assert self.wiring_from is not None
        source, k = self.wiring_from
        self.wiring_from = None
        boxes = self.diagram.boxes()
        hit = self.view.port_at(pixel, boxes)
        if hit is None:
            box = self.view.box_at(pixel, boxes)
            if box is not None and box.kind == "sensor":
                self.diagram.refuse(f"{box.name!r} is a sensor; sensors have no inputs")
            return
        if hit.side != "in":
            self.diagram.refuse(f"{hit.reference} is an output; wire an output to an input")
            return
        self.diagram.apply(Connect(source.reference(source.outputs[k]), hit.reference))
