"""Muting in the editor (no pygame): the edit that mutes or unmutes what is selected, what the
editor says of it, and the outputs as a network's wires hear them.

A muted node still runs, but its output is held at 0, so a wire leaving it carries its offset
only; a muted wire carries 0 (:mod:`vehicles.network.model`). The editor draws and reads its
values as the wires hear them.
"""

from __future__ import annotations

import numpy as np

from vehicles.network.edits import Mute
from vehicles.network.model import Network, Node
from vehicles.network.ports import PortMap

NOTHING_TO_MUTE = "Select a node or a wire to mute it (M)"


def mute_toggle(network: Network, node: Node | None, wire: int | None) -> Mute | None:
    """The edit that mutes the selected wire (by index) or node, or unmutes it when it is
    muted; None when neither is selected."""
    if wire is not None and 0 <= wire < len(network.connections):
        return Mute(wire=wire, muted=not network.connections[wire].muted)
    if node is not None:
        return Mute(node=node.id, muted=not node.muted)
    return None


def mute_said(edit: Mute, network: Network) -> str:
    """What the editor says once ``edit`` is applied (``network``: the network then)."""
    if edit.wire is not None:
        w = network.connections[edit.wire]
        what = f"The wire {w.source} -> {w.target}"
        held = "muted: it carries 0" if edit.muted else "unmuted: it carries its value again"
    else:
        what = str(edit.node)
        held = "muted: its output is held at 0" if edit.muted else "unmuted: its output is heard"
    return f"{what} {held} (M mutes or unmutes)"


def heard(outputs: np.ndarray, ports: PortMap, network: Network) -> np.ndarray:
    """A vehicle's output slots as its wires hear them: a muted node's outputs at 0 (a copy,
    when some node is muted; ``outputs`` itself otherwise)."""
    muted = {n.id for n in network.nodes if n.muted}
    if not muted:
        return outputs
    out = outputs.copy()
    for slots in ports.nodes:
        if slots.node_id in muted:
            out[slots.output_start : slots.output_start + len(slots.outputs)] = 0.0
    return out
