"""A network as plain data: nodes, connections with scale and offset, and port references.

A network belongs to a blueprint, which names the sensors and effectors; the network names its
nodes. All three share one namespace, so a connection's ends are written ``name`` or
``name.port``:

- a sensor has one output (its scalar, with its direction vector riding along); write its name;
- an effector has one input; write its name;
- a node has the ports its type declares (``tf.in``, ``tf.out``, ``love.in0``); the port may be
  left out when the node has exactly one port on that side.

A connection carries ``scale * value + offset`` from its source to its target (paper 2.3); many
connections may leave one output (fan-out) and many may enter one input (fan-in, summed).

In a file a node is one inline table: ``{ id = "excite", type = "transfer", points = [[0, 0],
[1, 1]] }``; every key besides ``id``, ``type``, ``at`` and ``muted`` is a parameter of its
type, checked against the type's parameter schema (see :mod:`vehicles.network.registry`).

A node or a connection may be *muted* (``muted = true``): a muted node still runs (its state
goes on), but its output is held at 0 for every wire leaving it, which then carries only its
offset; a muted connection carries 0. Unmuted is the default and is not written out, and a
network that mutes nothing compiles to the same tables as one without the field
(:mod:`vehicles.network.compiled` says how the evaluator treats it).
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import (
    Field,
    SerializerFunctionWrapHandler,
    StrictBool,
    model_serializer,
    model_validator,
)

from vehicles.schema_types import Name, Number, Spec, Vec2

NODE_FIXED_KEYS = ("id", "type", "at", "muted")
MAX_NODES = 512  # nodes in one network, at most
MAX_CONNECTIONS = 2048  # connections in one network, at most
MAX_PARAMS = 32  # parameters of one node, at most


class Node(Spec):
    """One node: an id unique in its blueprint, a registered type and its parameters.

    ``at`` is where the network editor draws the node (editor units); it does not affect
    behaviour. ``muted``: its output is held at 0 (module docstring).
    """

    id: Name
    type: Name
    params: dict[str, Any] = Field(default_factory=dict, max_length=MAX_PARAMS)
    at: Vec2 | None = None
    muted: StrictBool = False

    @model_validator(mode="before")
    @classmethod
    def _gather_params(cls, data: Any) -> Any:
        if isinstance(data, dict) and "params" not in data:
            fixed = {k: v for k, v in data.items() if k in NODE_FIXED_KEYS}
            fixed["params"] = {k: v for k, v in data.items() if k not in NODE_FIXED_KEYS}
            return fixed
        return data

    @model_serializer(mode="plain")
    def _flatten(self) -> dict[str, Any]:
        out: dict[str, Any] = {"id": self.id, "type": self.type, **self.params}
        if self.at is not None:
            out["at"] = list(self.at)
        if self.muted:
            out["muted"] = True
        return out


class Connection(Spec):
    """A wire from an output port to an input port; it sends ``scale * value + offset``, or 0
    when ``muted`` (module docstring)."""

    source: str = Field(alias="from", min_length=1)
    target: str = Field(alias="to", min_length=1)
    scale: Number = 1.0
    offset: Number = 0.0
    muted: StrictBool = False

    @model_serializer(mode="wrap")
    def _unmuted_unwritten(self, handler: SerializerFunctionWrapHandler) -> dict[str, Any]:
        out: dict[str, Any] = handler(self)
        if not self.muted:
            out.pop("muted", None)
        return out


class Network(Spec):
    """The nodes and connections of one blueprint's (or one vehicle's private) network.

    ``layout`` keeps where the network editor draws the sensors and effectors (editor units,
    by name); nodes keep theirs in ``at``. Neither affects behaviour.
    """

    nodes: Annotated[tuple[Node, ...], Field(max_length=MAX_NODES)] = ()
    connections: Annotated[tuple[Connection, ...], Field(max_length=MAX_CONNECTIONS)] = ()
    layout: dict[Name, Vec2] = Field(default_factory=dict, max_length=MAX_NODES + 128)

    def node(self, node_id: str) -> Node:
        for node in self.nodes:
            if node.id == node_id:
                return node
        raise KeyError(node_id)

    def with_node(self, node: Node) -> Network:
        """A copy with ``node`` added, or replacing the node of the same id."""
        nodes = [n for n in self.nodes if n.id != node.id]
        replaced = len(nodes) != len(self.nodes)
        if replaced:
            nodes = [node if n.id == node.id else n for n in self.nodes]
        else:
            nodes.append(node)
        return self.model_copy(update={"nodes": tuple(nodes)})

    def without_node(self, node_id: str) -> Network:
        """A copy without the node and without every connection touching it."""
        nodes = tuple(n for n in self.nodes if n.id != node_id)
        connections = tuple(
            c
            for c in self.connections
            if split_port(c.source)[0] != node_id and split_port(c.target)[0] != node_id
        )
        return self.model_copy(update={"nodes": nodes, "connections": connections})

    def with_connection(self, connection: Connection) -> Network:
        return self.model_copy(update={"connections": (*self.connections, connection)})

    def without_connection(self, index: int) -> Network:
        connections = self.connections[:index] + self.connections[index + 1 :]
        return self.model_copy(update={"connections": connections})

    def with_params(self, node_id: str, **params: Any) -> Network:
        """A copy in which the node's parameters are updated (not validated here)."""
        node = self.node(node_id)
        updated = node.model_copy(update={"params": {**node.params, **params}})
        return self.with_node(updated)


def split_port(reference: str) -> tuple[str, str | None]:
    """``"tf.out"`` -> ``("tf", "out")``; ``"left_eye"`` -> ``("left_eye", None)``."""
    name, dot, port = reference.partition(".")
    return name, (port if dot else None)
