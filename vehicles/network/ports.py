"""Resolving a network's port references to signal slots, and checking its wiring.

A blueprint's signals live in two flat rows per vehicle:

- *output slots*: one per sensor (in blueprint order), then every node output (node order,
  then port order);
- *input slots*: every node input (node order, then port order), then one per effector.

:class:`PortMap` gives each ``name`` or ``name.port`` its slot, and reports wiring that the
network does not allow (into a sensor, out of an effector, unknown ports, unknown node types
and bad parameters) as :class:`~vehicles.errors.Problem` objects with file paths.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from vehicles.errors import PathPart, Problem
from vehicles.network.model import Network, split_port
from vehicles.network.registry import NodeParamsError, NodeType


@dataclass(frozen=True)
class NodeSlots:
    """Where one node's ports sit in the slot rows, and its parsed parameters."""

    node_id: str
    node_type: NodeType
    params: Any
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    input_start: int
    output_start: int


class PortMap:
    """Slots of a network wired to a blueprint's sensors and effectors.

    Args:
        network: the network.
        sensors: sensor names, in blueprint order.
        effectors: effector names, in blueprint order.
        registry: node types by name.
        path: where the network sits in its file, for problem paths.
        pairs: check that one-to-one nodes have input i wired exactly when output i is (files
            must; a network being wired up in the editor passes through states that do not).
    """

    def __init__(
        self,
        network: Network,
        sensors: Sequence[str],
        effectors: Sequence[str],
        registry: Mapping[str, NodeType],
        path: tuple[PathPart, ...] = (),
        pairs: bool = True,
    ) -> None:
        self.problems: list[Problem] = []
        self.sensors = tuple(sensors)
        self.effectors = tuple(effectors)
        self.nodes: list[NodeSlots] = []
        self._by_node: dict[str, NodeSlots] = {}
        broken: set[str] = set()  # nodes already reported; their wires are not reported again
        taken = set(self.sensors) | set(self.effectors)
        n_out = len(self.sensors)
        n_in = 0
        for i, node in enumerate(network.nodes):
            node_path = (*path, "nodes", i)
            if node.id in taken:
                self.problems.append(
                    Problem(
                        (*node_path, "id"), f"name {node.id!r} is already used in this blueprint"
                    )
                )
                continue
            taken.add(node.id)
            node_type = registry.get(node.type)
            if node_type is None:
                broken.add(node.id)
                known = ", ".join(sorted(registry))
                self.problems.append(
                    Problem(
                        (*node_path, "type"), f"unknown node type {node.type!r}; known: {known}"
                    )
                )
                continue
            try:
                params = node_type.parse(node.params, node_path)
            except NodeParamsError as exc:
                broken.add(node.id)
                self.problems.extend(exc.problems)
                continue
            slots = NodeSlots(
                node.id,
                node_type,
                params,
                node_type.inputs(params),
                node_type.outputs(params),
                n_in,
                n_out,
            )
            n_in += len(slots.inputs)
            n_out += len(slots.outputs)
            self.nodes.append(slots)
            self._by_node[node.id] = slots
        self.node_input_count = n_in
        self.output_count = n_out
        self.input_count = n_in + len(self.effectors)
        #: ``(source slot, target slot, scale, offset)`` of each connection that resolves.
        self.wires: list[tuple[int, int, float, float]] = []
        #: The index in ``network.connections`` of each of ``wires``.
        self.wire_connections: list[int] = []
        for i, connection in enumerate(network.connections):
            conn_path = (*path, "connections", i)
            ends = {split_port(connection.source)[0], split_port(connection.target)[0]}
            if ends & broken:
                continue
            source = self._output_slot(connection.source, (*conn_path, "from"))
            target = self._input_slot(connection.target, (*conn_path, "to"))
            if source is not None and target is not None:
                self.wires.append((source, target, connection.scale, connection.offset))
                self.wire_connections.append(i)
        if pairs:
            self._check_pairs(network, path)
        self._check_steering_routes(network, path)

    def _check_pairs(self, network: Network, path: tuple[PathPart, ...]) -> None:
        """One-to-one node types: input i is wired exactly when output i is."""
        wired_in = {target for _, target, _, _ in self.wires}
        wired_out = {source for source, _, _, _ in self.wires}
        index = {node.id: i for i, node in enumerate(network.nodes)}
        for slots in self.nodes:
            if not slots.node_type.one_to_one:
                continue
            ins = [k for k in range(len(slots.inputs)) if slots.input_start + k in wired_in]
            outs = [k for k in range(len(slots.outputs)) if slots.output_start + k in wired_out]
            if ins != outs:
                listed = lambda ports, used: ", ".join(ports[k] for k in used) or "none"  # noqa: E731
                self.problems.append(
                    Problem(
                        (*path, "nodes", index[slots.node_id]),
                        f"{slots.node_type.name} node {slots.node_id!r} pairs inputs and outputs"
                        f" one to one, but its wired inputs are {listed(slots.inputs, ins)} and"
                        f" its wired outputs {listed(slots.outputs, outs)}",
                    )
                )

    def _check_steering_routes(self, network: Network, path: tuple[PathPart, ...]) -> None:
        """Steering nodes learn which way their motors turn by following their wires through
        the nodes' routes; refuse a wire that leads into a node that does not pass it on."""
        index = {node.id: i for i, node in enumerate(network.nodes)}
        owner = {}
        for slots in self.nodes:
            for k in range(len(slots.inputs)):
                owner[slots.input_start + k] = slots
        targets: dict[int, list[int]] = {}
        for source, target, _, _ in self.wires:
            targets.setdefault(source, []).append(target)
        for slots in self.nodes:
            if not getattr(slots.node_type, "steers", False):
                continue
            for k, port in enumerate(slots.outputs):
                blocked = self._route_block(slots.output_start + k, owner, targets)
                if blocked is None:
                    continue
                where, why = blocked
                self.problems.append(
                    Problem(
                        (*path, "nodes", index[slots.node_id]),
                        f"{slots.node_type.name} node {slots.node_id!r} learns from its wiring"
                        f" which motor turns the body which way, but its output {port} reaches"
                        f" {where.node_type.name} node {where.node_id!r}, which {why}: wire it"
                        f" to the motors directly or through arbitrate, history or rising or"
                        f" falling transfer nodes",
                    )
                )

    def _route_block(
        self, start: int, owner: Mapping[int, NodeSlots], targets: Mapping[int, list[int]]
    ) -> tuple[NodeSlots, str] | None:
        """The first node on the wires from an output slot that does not pass it on."""
        seen, todo = {start}, [start]
        while todo:
            for target in targets.get(todo.pop(), []):
                node = owner.get(target)
                if node is None:
                    continue  # an effector
                name = node.inputs[target - node.input_start]
                routed = [o for i, o in node.node_type.routes(node.params) if i == name]
                if not routed:
                    return node, f"does not pass input {name} on"
                if node.node_type.route_gain(node.params) == 0:
                    return node, "neither only rises nor only falls with its input"
                for out in routed:
                    slot = node.output_start + node.outputs.index(out)
                    if slot not in seen:
                        seen.add(slot)
                        todo.append(slot)
        return None

    @property
    def ok(self) -> bool:
        return not self.problems

    def output_names(self) -> list[str]:
        names = list(self.sensors)
        for node in self.nodes:
            names.extend(f"{node.node_id}.{port}" for port in node.outputs)
        return names

    def _output_slot(self, reference: str, path: tuple[PathPart, ...]) -> int | None:
        name, port = split_port(reference)
        if name in self.effectors:
            return self._refused(path, f"{reference!r} is an effector; effectors have no outputs")
        if name in self.sensors:
            if port is not None:
                return self._refused(path, f"sensor {name!r} has one output; write just {name!r}")
            return self.sensors.index(name)
        slots = self._by_node.get(name)
        if slots is None:
            return self._refused(path, f"no sensor or node named {name!r}")
        return self._port(slots, slots.outputs, slots.output_start, port, "output", path)

    def _input_slot(self, reference: str, path: tuple[PathPart, ...]) -> int | None:
        name, port = split_port(reference)
        if name in self.sensors:
            return self._refused(path, f"{reference!r} is a sensor; sensors have no inputs")
        if name in self.effectors:
            if port is not None:
                return self._refused(path, f"effector {name!r} has one input; write just {name!r}")
            return self.node_input_count + self.effectors.index(name)
        slots = self._by_node.get(name)
        if slots is None:
            return self._refused(path, f"no node or effector named {name!r}")
        return self._port(slots, slots.inputs, slots.input_start, port, "input", path)

    def _port(
        self,
        slots: NodeSlots,
        ports: tuple[str, ...],
        start: int,
        port: str | None,
        side: str,
        path: tuple[PathPart, ...],
    ) -> int | None:
        if port is None:
            if len(ports) == 1:
                return start
            listed = ", ".join(ports) or "none"
            return self._refused(
                path, f"node {slots.node_id!r} has several {side}s ({listed}); name one"
            )
        if port not in ports:
            listed = ", ".join(ports) or "none"
            return self._refused(
                path, f"node {slots.node_id!r} has no {side} {port!r}; its {side}s: {listed}"
            )
        return start + ports.index(port)

    def _refused(self, path: tuple[PathPart, ...], message: str) -> int | None:
        """Record a problem; a slot lookup that hit it finds no slot (None)."""
        self.problems.append(Problem(path, message))
        return None
