"""Edits to a network, as command objects: each turns one network into the next.

Every edit is checked against the blueprint it is wired to (its sensors and effectors) with the
same rules as a level file (:class:`~vehicles.network.ports.PortMap`); an edit the network does
not allow raises :class:`EditError` with the reason, and the network is left as it was.
Networks are immutable, so undoing an edit is putting the network from before it back.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cache
from typing import Any, ClassVar, cast

from pydantic import ConfigDict, TypeAdapter, ValidationError

from vehicles.network.model import Connection, Network, Node, split_port
from vehicles.network.ports import PortMap
from vehicles.network.registry import NodeParamsError, NodeType, problems_from_validation
from vehicles.schema_types import Count, Number, Vec2

SHOWN_REASONS = 3  # problems of one refused edit named in its one line, at most


class EditError(Exception):
    """An edit the network does not allow; ``reason`` says why, for the player."""

    def __init__(self, reason: str) -> None:
        self.reason = reason
        super().__init__(reason)


@dataclass(frozen=True)
class Wiring:
    """What an edit is checked against: the blueprint's sensors and effectors, the registry."""

    sensors: tuple[str, ...]
    effectors: tuple[str, ...]
    registry: Mapping[str, NodeType]

    def check(self, network: Network) -> Network:
        ports = PortMap(network, self.sensors, self.effectors, self.registry, pairs=False)
        if ports.problems:
            raise EditError(ports.problems[0].render("").lstrip(": "))
        return network


class Edit:
    """Base of network edits: ``apply`` gives the edited network or raises EditError;
    ``label`` says what it does in the player's words (undo and redo messages)."""

    __pydantic_config__ = ConfigDict(extra="forbid")
    label: ClassVar[str] = "edit the network"

    def apply(self, network: Network, wiring: Wiring) -> Network:
        try:
            changed = self.change(network, wiring)
        except ValidationError as exc:  # a node or wire the network's schema refuses
            raise EditError(_reasons(exc)) from None
        return wiring.check(changed)

    def change(self, network: Network, wiring: Wiring) -> Network:
        raise NotImplementedError


def _wire(network: Network, index: int) -> int:
    """The index of an existing wire, or EditError."""
    if not 0 <= index < len(network.connections):
        raise EditError(f"there is no wire {index}")
    return index


def fresh_id(network: Network, wiring: Wiring, base: str) -> str:
    """A node id not yet used in the network or by its sensors and effectors."""
    taken = {n.id for n in network.nodes} | set(wiring.sensors) | set(wiring.effectors)
    number = 1
    while f"{base}{number}" in taken:
        number += 1
    return f"{base}{number}"


@dataclass(frozen=True)
class AddNode(Edit):
    """A new node of a registered type, with default parameters unless given."""

    label: ClassVar[str] = "add a node"

    type: str
    id: str = ""
    at: Vec2 | None = None
    params: dict[str, Any] = field(default_factory=dict)

    def change(self, network: Network, wiring: Wiring) -> Network:
        if self.type not in wiring.registry:
            raise EditError(f"there is no node type {self.type!r}")
        node_id = self.id or fresh_id(network, wiring, self.type)
        if any(n.id == node_id for n in network.nodes):
            raise EditError(f"a node named {node_id!r} is already there")
        node = Node(id=node_id, type=self.type, params=dict(self.params), at=self.at)
        return network.model_copy(update={"nodes": (*network.nodes, node)})


@dataclass(frozen=True)
class RemoveNode(Edit):
    """A node and every wire touching it."""

    label: ClassVar[str] = "remove a node"

    id: str

    def change(self, network: Network, wiring: Wiring) -> Network:
        if not any(n.id == self.id for n in network.nodes):
            raise EditError(f"there is no node {self.id!r}")
        return network.without_node(self.id)


@dataclass(frozen=True)
class Connect(Edit):
    """A wire from an output (``name`` or ``name.port``) to an input."""

    label: ClassVar[str] = "add a wire"

    source: str
    target: str
    scale: Number = 1.0
    offset: Number = 0.0

    def change(self, network: Network, wiring: Wiring) -> Network:
        wire = Connection(
            source=self.source, target=self.target, scale=self.scale, offset=self.offset
        )
        return network.with_connection(wire)


@dataclass(frozen=True)
class Disconnect(Edit):
    label: ClassVar[str] = "remove a wire"

    index: Count

    def change(self, network: Network, wiring: Wiring) -> Network:
        return network.without_connection(_wire(network, self.index))


@dataclass(frozen=True)
class SetWire(Edit):
    """A wire's scale and offset."""

    label: ClassVar[str] = "set a wire's scale and offset"

    index: Count
    scale: Number
    offset: Number

    def change(self, network: Network, wiring: Wiring) -> Network:
        _wire(network, self.index)
        wires = list(network.connections)
        wires[self.index] = wires[self.index].model_copy(
            update={"scale": float(self.scale), "offset": float(self.offset)}
        )
        return network.model_copy(update={"connections": tuple(wires)})


@dataclass(frozen=True)
class SetParams(Edit):
    """Some of a node's parameters, checked against its type's bounds; a parameter set to
    None is left out (its default applies: an arbitrate node's ``priority`` cleared)."""

    label: ClassVar[str] = "set a node's parameters"

    id: str
    params: dict[str, Any]

    def change(self, network: Network, wiring: Wiring) -> Network:
        try:
            node = network.node(self.id)
        except KeyError:
            raise EditError(f"there is no node {self.id!r}") from None
        merged = {k: v for k, v in {**node.params, **self.params}.items() if v is not None}
        try:
            wiring.registry[node.type].parse(merged)
        except NodeParamsError as exc:
            raise EditError(exc.problems[0].render("").lstrip(": ")) from None
        return network.with_node(node.model_copy(update={"params": merged}))


@dataclass(frozen=True)
class MoveIcon(Edit):
    """Where the editor draws a node, sensor or effector (editor units)."""

    label: ClassVar[str] = "move a node"

    name: str
    at: Vec2

    def change(self, network: Network, wiring: Wiring) -> Network:
        at = (float(self.at[0]), float(self.at[1]))
        for node in network.nodes:
            if node.id == self.name:
                return network.with_node(node.model_copy(update={"at": at}))
        if self.name in wiring.sensors or self.name in wiring.effectors:
            return network.model_copy(update={"layout": {**network.layout, self.name: at}})
        raise EditError(f"there is nothing named {self.name!r} to move")


@dataclass(frozen=True)
class Paste(Edit):
    """Copies of nodes and the wires among them, under fresh ids, shifted by ``offset``."""

    label: ClassVar[str] = "paste nodes"

    nodes: tuple[Node, ...]
    connections: tuple[Connection, ...]
    offset: Vec2 = (40.0, 40.0)

    def change(self, network: Network, wiring: Wiring) -> Network:
        renamed: dict[str, str] = {}
        nodes = list(network.nodes)
        for node in self.nodes:
            scratch = network.model_copy(update={"nodes": tuple(nodes)})
            new_id = fresh_id(scratch, wiring, node.type)
            renamed[node.id] = new_id
            at = node.at or (0.0, 0.0)
            nodes.append(
                node.model_copy(
                    update={"id": new_id, "at": (at[0] + self.offset[0], at[1] + self.offset[1])}
                )
            )
        wires = list(network.connections)
        for wire in self.connections:
            (sn, sp), (tn, tp) = split_port(wire.source), split_port(wire.target)
            if sn not in renamed or tn not in renamed:
                raise EditError(
                    f"the wire from {wire.source} to {wire.target} leaves the pasted nodes;"
                    " a paste copies only the wires between its nodes"
                )
            wires.append(
                wire.model_copy(
                    update={
                        "source": renamed[sn] + (f".{sp}" if sp else ""),
                        "target": renamed[tn] + (f".{tp}" if tp else ""),
                    }
                )
            )
        return network.model_copy(update={"nodes": tuple(nodes), "connections": tuple(wires)})


def copy_nodes(network: Network, ids: Sequence[str]) -> Paste:
    """A paste of the given nodes with the wires running between them only."""
    chosen = set(ids)
    nodes = tuple(n for n in network.nodes if n.id in chosen)
    inner = tuple(
        c
        for c in network.connections
        if split_port(c.source)[0] in chosen and split_port(c.target)[0] in chosen
    )
    return Paste(nodes, inner)


@dataclass(frozen=True)
class Mute(Edit):
    """Hold a node's output (``node``, its id) or a wire's value (``wire``, its index) at 0, or
    with ``muted = False`` let it through again (see :mod:`vehicles.network.model`)."""

    label: ClassVar[str] = "mute or unmute"

    node: str | None = None
    wire: int | None = None
    muted: bool = True

    def change(self, network: Network, wiring: Wiring) -> Network:
        if (self.node is None) == (self.wire is None):
            raise EditError("name either a node or a wire to mute")
        if self.wire is not None:
            wires = list(network.connections)
            index = _wire(network, self.wire)
            wires[index] = wires[index].model_copy(update={"muted": bool(self.muted)})
            return network.model_copy(update={"connections": tuple(wires)})
        try:
            node = network.node(str(self.node))
        except KeyError:
            raise EditError(f"there is no node {self.node!r}") from None
        return network.with_node(node.model_copy(update={"muted": bool(self.muted)}))


@dataclass(frozen=True)
class Replace(Edit):
    """The whole network exchanged for another (a fork, a loaded file)."""

    label: ClassVar[str] = "replace the network"

    network: Network

    def change(self, network: Network, wiring: Wiring) -> Network:
        return self.network


#: Every edit by the name its data form carries (``{"edit": NAME, field: value, ...}``).
EDITS: dict[str, type[Edit]] = {
    "add_node": AddNode,
    "remove_node": RemoveNode,
    "connect": Connect,
    "disconnect": Disconnect,
    "set_wire": SetWire,
    "set_params": SetParams,
    "move_icon": MoveIcon,
    "paste": Paste,
    "mute": Mute,
    "replace": Replace,
}
EDIT_KEY = "edit"


def edit_to_data(edit: Edit) -> dict[str, Any]:
    """The plain-data form of an edit."""
    name = next(k for k, cls in EDITS.items() if type(edit) is cls)
    fields = _edit_adapter(cast(Any, type(edit))).dump_python(edit, mode="json", exclude_none=True)
    return {EDIT_KEY: name, **fields}


def edit_from_data(data: Any) -> Edit:
    """An edit from its data form (an Edit passes through); raises ValueError when it does not
    fit, which pydantic reports with its path."""
    if isinstance(data, Edit):
        return data
    if not isinstance(data, Mapping):
        raise ValueError("expected a table with an 'edit' key")
    fields = dict(data)
    name = fields.pop(EDIT_KEY, None)
    cls = EDITS.get(name) if isinstance(name, str) else None
    if cls is None:
        raise ValueError(f"unknown edit {name!r}; one of: {', '.join(EDITS)}")
    try:
        return _edit_adapter(cast(Any, cls)).validate_python(fields)
    except ValidationError as exc:
        raise ValueError(f"{name}: {_reasons(exc)}") from None


def _reasons(exc: ValidationError) -> str:
    """pydantic's errors as one line in the file's words (the first few)."""
    problems = problems_from_validation(exc)
    shown = "; ".join(p.render("").lstrip(": ") for p in problems[:SHOWN_REASONS])
    more = len(problems) - SHOWN_REASONS
    return shown + (f"; and {more} more" if more > 0 else "")


@cache
def _edit_adapter(cls: Any) -> TypeAdapter[Any]:
    return TypeAdapter(cls)
