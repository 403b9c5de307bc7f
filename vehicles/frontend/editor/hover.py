"""What the thing under the pointer in the diagram says: a port (what it is for, where it
comes from, its value), a wire (its ends and value), a muted node ("muted")."""

from __future__ import annotations

import numpy as np

from vehicles.frontend.editor.describe import Parts, port_text, port_value
from vehicles.frontend.editor.diagram import Box
from vehicles.frontend.editor.geometry import DiagramView, wire_value
from vehicles.network.model import Network, split_port
from vehicles.network.ports import PortMap

MUTED_NODE = "{name} is muted: its output is held at 0, its wires carry their offset (M)"


def hover_text(
    view: DiagramView,
    pointer: tuple[int, int],
    boxes: dict[str, Box],
    network: Network,
    ports: PortMap,
    signals: tuple[np.ndarray, np.ndarray, np.ndarray],
    parts: Parts,
) -> str | None:
    """What the port, wire or muted node under ``pointer`` says, or None.

    Args:
        view: the diagram's zoom and pan.
        pointer: the pointer, screen pixels (inside the diagram's area).
        boxes: the diagram's boxes by name.
        network: the network drawn.
        ports: its slots.
        signals: the output slots (as the wires hear them), node input slots and effector
            inputs, now.
        parts: the vehicle's sensors and effectors.
    """
    hit = view.port_at(pointer, boxes)
    if hit is not None:
        value = port_value(hit.box, hit.side, hit.index, ports, signals)
        text = port_text(hit.box, hit.side, hit.index, value, ports, network, parts)
        return text + (" (muted)" if hit.box.muted else "")
    wire = view.wire_at(pointer, network, boxes)
    if wire is not None:
        w = network.connections[wire]
        source = boxes.get(split_port(w.source)[0])
        muted = " (muted)" if w.muted else ""
        if not w.muted and source is not None and source.muted:
            muted = " (its source is muted: its offset only)"
        return f"{w.source} -> {w.target}: {wire_value(w, boxes, signals[0]):.3f}{muted}"
    box = view.box_at(pointer, boxes)
    if box is not None and box.muted:
        return MUTED_NODE.format(name=box.name)
    return None
