"""What a network tunes: the parameters it sets away from what the player starts with.

A puzzle is solvable from the screen when every value its solution needs is either where the
player finds it (the starting network's own value, or the default a new node or wire comes
with) or named in the level's briefing or hint. :func:`changed_parameters` lists the values a
network sets otherwise; :func:`unnamed_changes` those whose name the level's words never
mention. Both are pure functions of a level and a network, quick enough to run on every try of
a search.

The baseline of a node is the starting network's node of the same id and type (the player sees
its values in the editor), else its type's defaults; the baseline of a wire is the starting
network's wire between the same ports, else scale 1 and offset 0. Parameters are compared as
validated, so a default written out (``ports = 2``) is no change.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from vehicles.errors import PathPart
from vehicles.level.bounds import PLAIN_WIRE
from vehicles.level.constraints import wired_blueprint
from vehicles.level.kept import same_end
from vehicles.level.schema import LevelSpec
from vehicles.network.model import Connection, Network, Node
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import NodeType


@dataclass(frozen=True)
class Change:
    """One parameter a network sets away from its baseline.

    Attributes:
        path: where it is in the network (``("nodes", 1, "range")``).
        part: the node's id, or the wire as ``source -> target``.
        name: the parameter's name (``range``, ``scale``).
        value: the network's value (as written in a file).
        baseline: what the player starts with (the starting network's value, or the default).
    """

    path: tuple[PathPart, ...]
    part: str
    name: str
    value: Any
    baseline: Any

    def line(self) -> str:
        return f"{self.part}: {self.name} = {self.value!r} (starts at {self.baseline!r})"


def _values(node_type: NodeType, params: Mapping[str, Any]) -> dict[str, Any]:
    return dict(node_type.parse(params).model_dump(mode="json"))


def _node_changes(
    i: int, node: Node, start: Network, registry: Mapping[str, NodeType]
) -> list[Change]:
    node_type = registry[node.type]
    given = next((n for n in start.nodes if n.id == node.id and n.type == node.type), None)
    baseline = _values(node_type, given.params if given is not None else {})
    values = _values(node_type, node.params)
    return [
        Change(("nodes", i, name), node.id, name, value, baseline[name])
        for name, value in values.items()
        if value != baseline[name]
    ]


def _wire_changes(i: int, wire: Connection, start: Network) -> list[Change]:
    given = next(
        (
            c
            for c in start.connections
            if same_end(c.source, wire.source) and same_end(c.target, wire.target)
        ),
        None,
    )
    part = f"{wire.source} -> {wire.target}"
    changes = []
    for name, default in PLAIN_WIRE.items():
        baseline = getattr(given, name) if given is not None else default
        value = getattr(wire, name)
        if value != baseline:
            changes.append(Change(("connections", i, name), part, name, value, baseline))
    return changes


def changed_parameters(
    level: LevelSpec, network: Network, registry: Mapping[str, NodeType] = NODE_TYPES
) -> list[Change]:
    """Every node parameter and wire scale or offset ``network`` sets away from its baseline
    (see the module docstring), in network order.

    Args:
        level: a validated level; its wired blueprint's network is the starting network.
        network: a network for that blueprint whose node parameters are valid.
        registry: the node types.
    """
    wired = wired_blueprint(level)
    start = level.blueprints[wired].network if wired is not None else Network()
    changes: list[Change] = []
    for i, node in enumerate(network.nodes):
        changes += _node_changes(i, node, start, registry)
    for i, wire in enumerate(network.connections):
        changes += _wire_changes(i, wire, start)
    return changes


def named_in(text: str, name: str) -> bool:
    """Whether ``text`` names a parameter: as written (``pass_through``) or in words (``pass
    through``), in any case, as a whole word."""
    words = r"[ _]".join(re.escape(w) for w in name.split("_"))
    return re.search(rf"(?<![a-z0-9_]){words}(?![a-z0-9_])", text, flags=re.I) is not None


def unnamed_changes(
    level: LevelSpec, network: Network, registry: Mapping[str, NodeType] = NODE_TYPES
) -> list[Change]:
    """The changes of :func:`changed_parameters` whose name the level's briefing and hint do
    not mention: values a player could not find from the screen."""
    words = f"{level.briefing}\n{level.hint or ''}"
    return [c for c in changed_parameters(level, network, registry) if not named_in(words, c.name)]
