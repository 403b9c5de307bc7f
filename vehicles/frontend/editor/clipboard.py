"""Copying nodes, with the wires among them, and pasting them where the pointer is.

Positions are editor units (pixels at zoom 1, y down).
"""

from __future__ import annotations

from collections.abc import Collection

from vehicles.frontend.editor.diagram import BOX_WIDTH, Box
from vehicles.network.edits import Paste, copy_nodes
from vehicles.network.model import Network


def copied(network: Network, names: Collection[str], boxes: dict[str, Box]) -> Paste:
    """The named nodes and the wires among them, each node where it is drawn."""
    nodes = copy_nodes(network, sorted(names))
    placed = tuple(n.model_copy(update={"at": (boxes[n.id].x, boxes[n.id].y)}) for n in nodes.nodes)
    return Paste(placed, nodes.connections)


def pasted_at(clip: Paste, target: tuple[float, float]) -> Paste:
    """The clipboard's nodes moved so that their top edge is centred on ``target``."""
    corners = [n.at or (0.0, 0.0) for n in clip.nodes]
    left = min(x for x, _ in corners)
    top = min(y for _, y in corners)
    right = max(x for x, _ in corners) + BOX_WIDTH
    offset = (target[0] - (left + right) / 2, target[1] - top)
    return Paste(clip.nodes, clip.connections, offset)


def nodes_noun(count: int) -> str:
    """``1 node``, ``3 nodes``."""
    return f"{count} node" if count == 1 else f"{count} nodes"
