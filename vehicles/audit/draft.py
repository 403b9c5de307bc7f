"""A network under construction: nodes and wires that know their ports, edited in place.

Candidates and mutations build a :class:`Draft` and turn it into a
:class:`~vehicles.network.model.Network` at the end. A draft knows each node's ports (from its
type and parameters), which nodes and wires are protected (the search space's base: they are
never changed or removed), and repairs the one-to-one pairing of steering nodes after wires
are removed (input i is wired exactly when output i is), which the port checks require.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from vehicles.audit.params import resolve
from vehicles.network.model import Connection, Network, Node, split_port
from vehicles.network.registry import NodeParamsError, NodeType

#: Node types a steering output may pass through on its way to a motor (their routes).
ROUTING_TYPES = ("arbitrate", "history", "transfer")


@dataclass
class Wire:
    """A wire being drawn: ``source`` an output (``sensor`` or ``node.port``), ``target`` an
    input (``effector`` or ``node.port``)."""

    source: str
    target: str
    scale: float = 1.0
    offset: float = 0.0
    protected: bool = False

    def connection(self) -> Connection:
        return Connection.model_construct(
            source=self.source, target=self.target, scale=self.scale, offset=self.offset
        )


@dataclass
class DraftNode:
    """A node being placed. A ``protected`` node keeps its parameters, a ``needed`` one is
    never removed; ``given`` is the node a network had (kept as it is unless the parameters
    change)."""

    id: str
    type: NodeType
    params: dict[str, Any]
    inputs: tuple[str, ...] = ()
    outputs: tuple[str, ...] = ()
    protected: bool = False
    needed: bool = False
    given: Node | None = None

    def node(self) -> Node:
        if self.given is not None and self.given.params == self.params:
            return self.given
        at = self.given.at if self.given is not None else None
        return Node.model_construct(id=self.id, type=self.type.name, params=self.params, at=at)


@dataclass
class Draft:
    """Nodes and wires for one blueprint's sensors and effectors.

    Args:
        sensors: the blueprint's sensor names.
        effectors: its effector names.
        registry: node types by name.
    """

    sensors: tuple[str, ...]
    effectors: tuple[str, ...]
    registry: Mapping[str, NodeType]
    #: Nodes (and effectors) no new wire may enter (their inputs are kept as given), or nodes
    #: (and sensors) none may leave.
    closed_inputs: frozenset[str] = frozenset()
    closed_outputs: frozenset[str] = frozenset()
    nodes: list[DraftNode] = field(default_factory=list)
    wires: list[Wire] = field(default_factory=list)

    @classmethod
    def of(
        cls,
        network: Network,
        sensors: tuple[str, ...],
        effectors: tuple[str, ...],
        registry: Mapping[str, NodeType],
        protected: frozenset[str] = frozenset(),
        needed: frozenset[str] = frozenset(),
        protected_wires: Network | None = None,
        closed: tuple[frozenset[str], frozenset[str]] = (frozenset(), frozenset()),
    ) -> Draft:
        """A draft of ``network``: the nodes named in ``protected`` keep their parameters,
        those in ``needed`` stay, the wires of ``protected_wires`` are kept as they are, and no
        new wire enters the nodes of ``closed[0]`` or leaves those of ``closed[1]``."""
        draft = cls(sensors, effectors, registry, closed[0], closed[1])
        for node in network.nodes:
            added = draft.add(node.type, dict(node.params), node.id, node.id in protected, node)
            if added is not None:
                added.needed = node.id in needed
        kept = {_key(c) for c in protected_wires.connections} if protected_wires else set()
        for c in network.connections:
            draft.wires.append(Wire(c.source, c.target, c.scale, c.offset, _key(c) in kept))
        return draft

    # -- nodes ---------------------------------------------------------------------------

    def add(
        self,
        type_name: str,
        params: dict[str, Any],
        node_id: str | None = None,
        protected: bool = False,
        given: Node | None = None,
    ) -> DraftNode | None:
        """Add a node (a fresh id when none is given); None when its parameters are refused
        by its type."""
        node_type = self.registry[type_name]
        node = DraftNode(node_id or self.fresh_id(type_name), node_type, {}, (), (), protected)
        node.given = given
        if not self.set_params(node, params):
            return None
        self.nodes.append(node)
        return node

    def set_params(self, node: DraftNode, params: dict[str, Any]) -> bool:
        """Give a node new parameters (its ports follow); False, and nothing changed, when its
        type refuses them."""
        groups = node.type.Params.model_fields.get("groups")
        params = resolve(params, groups.default if groups is not None else ())
        try:
            parsed = node.type.parse(params)
        except NodeParamsError:
            return False
        node.params = params
        node.inputs = node.type.inputs(parsed)
        node.outputs = node.type.outputs(parsed)
        return True

    def fresh_id(self, type_name: str) -> str:
        taken = {n.id for n in self.nodes} | set(self.sensors) | set(self.effectors)
        k = 1
        while f"{type_name}{k}" in taken:
            k += 1
        return f"{type_name}{k}"

    def node(self, node_id: str) -> DraftNode | None:
        return next((n for n in self.nodes if n.id == node_id), None)

    def remove_node(self, node: DraftNode) -> None:
        """Take a node out with every wire touching it."""
        self.nodes.remove(node)
        self.wires = [
            w
            for w in self.wires
            if split_port(w.source)[0] != node.id and split_port(w.target)[0] != node.id
        ]

    # -- ports ---------------------------------------------------------------------------

    def outputs(self, excluding: str | None = None) -> list[str]:
        """Every output a wire may leave: the sensors, then every node output."""
        ports = [s for s in self.sensors if s not in self.closed_outputs]
        for n in self.nodes:
            if n.id != excluding and n.id not in self.closed_outputs:
                ports += [f"{n.id}.{p}" for p in n.outputs]
        return ports

    def inputs(self, excluding: str | None = None, routing_only: bool = False) -> list[str]:
        """Every input a wire may enter: node inputs (of routing types only, when asked),
        then the effectors."""
        ports = []
        for n in self.nodes:
            if n.id in self.closed_inputs or n.id == excluding:
                continue
            if not routing_only or n.type.name in ROUTING_TYPES:
                ports += [f"{n.id}.{p}" for p in n.inputs]
        return ports + [e for e in self.effectors if e not in self.closed_inputs]

    def wired_ports(self, node: DraftNode) -> tuple[set[str], set[str]]:
        """The node's inputs and outputs that some wire reaches (a reference without a port
        names the node's only one)."""
        into = {self._port(w.target, node.inputs) for w in self.wires if _on(w.target, node.id)}
        out = {self._port(w.source, node.outputs) for w in self.wires if _on(w.source, node.id)}
        return into, out

    @staticmethod
    def _port(reference: str, ports: tuple[str, ...]) -> str:
        port = split_port(reference)[1]
        return port if port is not None else (ports[0] if ports else "")

    def type_counts(self) -> dict[str, int]:
        """How many nodes of each type the draft has."""
        counts: dict[str, int] = {}
        for node in self.nodes:
            counts[node.type.name] = counts.get(node.type.name, 0) + 1
        return counts

    def parts(self) -> int:
        return len(self.nodes) + len(self.wires)

    # -- repair and result ---------------------------------------------------------------

    def repair_pairs(self) -> None:
        """Remove the unprotected wires that leave a one-to-one node's input i wired and its
        output i not (or the other way round), until every pair is whole or only protected
        wires are left unpaired (the port checks then refuse the draft)."""
        changed = True
        while changed:
            changed = False
            for node in self.nodes:
                if not node.type.one_to_one:
                    continue
                into, out = self.wired_ports(node)
                odd = {i for i, p in enumerate(node.inputs) if p in into} ^ {
                    i for i, p in enumerate(node.outputs) if p in out
                }
                if not odd:
                    continue
                odd_in = {node.inputs[i] for i in odd}
                odd_out = {node.outputs[i] for i in odd}
                keep = [
                    w
                    for w in self.wires
                    if w.protected
                    or not (
                        (_on(w.target, node.id) and self._port(w.target, node.inputs) in odd_in)
                        or (
                            _on(w.source, node.id) and self._port(w.source, node.outputs) in odd_out
                        )
                    )
                ]
                if len(keep) != len(self.wires):
                    self.wires = keep
                    changed = True

    def network(self) -> Network:
        return Network.model_construct(
            nodes=tuple(n.node() for n in self.nodes),
            connections=tuple(w.connection() for w in self.wires),
            layout={},
        )


def _on(reference: str, node_id: str) -> bool:
    return split_port(reference)[0] == node_id


def _key(c: Connection) -> tuple[str, str, float, float]:
    return (c.source, c.target, c.scale, c.offset)
