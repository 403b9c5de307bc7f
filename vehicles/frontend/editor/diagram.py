"""Where the editor draws a network: boxes for sensors, nodes and effectors, and their ports.

Editor units are pixels at zoom 1, with y pointing down. Sensors stand in a column on the
left, effectors on the right (paper 3), nodes between them; anything the network's layout (or a
node's ``at``) places is drawn there instead.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from vehicles.network.model import Network
from vehicles.network.ports import PortMap

BOX_WIDTH = 130.0  # editor units
PORT_SPACING = 18.0  # editor units between ports
HEADER = 22.0  # editor units of a box above its first port
COLUMN_GAP = 220.0  # editor units from one column of boxes to the next
ROW_GAP = 24.0  # editor units between boxes in a column
PORT_RADIUS = 6.0  # editor units: how close a click must be to a port


@dataclass(frozen=True)
class Box:
    """One icon: a sensor, node or effector, with its ports' slots."""

    name: str
    kind: str  # "sensor", "node" or "effector"
    label: str
    x: float
    y: float
    inputs: tuple[str, ...]  # port names ("" for an effector's single input)
    outputs: tuple[str, ...]  # port names ("" for a sensor's single output)
    input_slots: tuple[int, ...]
    output_slots: tuple[int, ...]
    muted: bool = False  # a muted node: its output held at 0

    @property
    def height(self) -> float:
        return HEADER + PORT_SPACING * max(len(self.inputs), len(self.outputs), 1)

    def contains(self, x: float, y: float) -> bool:
        return self.x <= x <= self.x + BOX_WIDTH and self.y <= y <= self.y + self.height

    def input_at(self, k: int) -> tuple[float, float]:
        return self.x, self.y + HEADER + PORT_SPACING * (k + 0.5)

    def output_at(self, k: int) -> tuple[float, float]:
        return self.x + BOX_WIDTH, self.y + HEADER + PORT_SPACING * (k + 0.5)

    def reference(self, port: str) -> str:
        """How a connection names one of this box's ports."""
        return self.name if not port else f"{self.name}.{port}"


def depths(ports: PortMap) -> dict[str, int]:
    """Each node's column: 1 plus the deepest node feeding it (sensors are column 0); a
    cycle is cut where it closes."""
    owner = {}
    for slots in ports.nodes:
        for k in range(len(slots.outputs)):
            owner[slots.output_start + k] = slots.node_id
    feeders: dict[str, set[str]] = {s.node_id: set() for s in ports.nodes}
    for source, target, _, _ in ports.wires:
        for slots in ports.nodes:
            feeds = slots.input_start <= target < slots.input_start + len(slots.inputs)
            if feeds and source in owner:
                feeders[slots.node_id].add(owner[source])
    depth: dict[str, int] = {}

    def column(node: str, seen: frozenset[str]) -> int:
        if node in depth:
            return depth[node]
        if node in seen:
            return 0
        value = 1 + max((column(f, seen | {node}) for f in feeders[node]), default=0)
        depth[node] = value
        return value

    for node in feeders:
        column(node, frozenset())
    return depth


def diagram(ports: PortMap, network: Network) -> list[Box]:
    """Boxes for every sensor, node and effector of a wired network: sensors in the first
    column, each node one column after the deepest node feeding it, effectors last."""
    boxes: list[Box] = []
    columns = depths(ports)
    last = max(columns.values(), default=0) + 1
    y = 0.0
    for k, name in enumerate(ports.sensors):
        x, y0 = network.layout.get(name, (0.0, y))
        box = Box(name, "sensor", name, x, y0, (), ("",), (), (k,))
        boxes.append(box)
        y += box.height + ROW_GAP
    heights: dict[int, float] = {}
    for slots in ports.nodes:
        node = network.node(slots.node_id)
        col = columns.get(slots.node_id, 1)
        y = heights.get(col, 0.0)
        placed = node.at is not None
        x, y0 = node.at if node.at is not None else (COLUMN_GAP * col, y)
        box = Box(
            slots.node_id,
            "node",
            f"{slots.node_id}: {node.type}",
            x,
            y0,
            slots.inputs,
            slots.outputs,
            tuple(range(slots.input_start, slots.input_start + len(slots.inputs))),
            tuple(range(slots.output_start, slots.output_start + len(slots.outputs))),
            node.muted,
        )
        boxes.append(box)
        if not placed:  # a placed box keeps no room in its column: the others stay put
            heights[col] = y + box.height + ROW_GAP
    y = 0.0
    for k, name in enumerate(ports.effectors):
        x, y0 = network.layout.get(name, (last * COLUMN_GAP, y))
        box = Box(name, "effector", name, x, y0, ("",), (), (ports.node_input_count + k,), ())
        boxes.append(box)
        y += box.height + ROW_GAP
    return boxes


def free_place(boxes: Iterable[Box], x: float, y: float) -> tuple[float, float]:
    """Where a new box goes at ``(x, y)`` (editor units): there, or below the boxes that
    stand there, so boxes added one after another do not hide each other."""
    boxes = list(boxes)
    for _ in range(len(boxes)):
        covering = [
            b
            for b in boxes
            if abs(b.x - x) < BOX_WIDTH
            and b.y - (HEADER + PORT_SPACING) < y < b.y + b.height + ROW_GAP
        ]
        if not covering:
            break
        y = max(b.y + b.height for b in covering) + ROW_GAP
    return x, y
