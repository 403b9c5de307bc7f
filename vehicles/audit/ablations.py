"""Taking the reference solution apart: does the level need what it teaches?

For each node type the level teaches (:class:`~vehicles.campaign.entries.TeachesSpec`) the
reference is tried:

- ``without TYPE``: every node of the type removed with its wires (and the wires of the
  steering pairs this leaves half wired, as the port checks require, unless the level's rules
  keep them: then the rules refuse the ablation, with the reason);
- ``TYPE as a wire``: every node of the type replaced by plain wires: each wire into an input
  joined to each wire out of the output that input reaches (a route, or the input's own output
  for steering nodes, or the one output of a gate), the two scales multiplied and the offsets
  carried through, so the node's own law becomes the identity. A type with no inputs (random)
  has no such ablation;
- ``TYPE silenced``, where the rules refuse its removal (a fixed node keeps the wires from
  it): every node of the type kept in place with parameters that make its outputs 0
  (:data:`SILENCED`);

and for each parameter it teaches (``TYPE.PARAM``), the reference with that parameter of every
node of the type reset to its default.

Every ablated network is checked by the level's rules like any solution: one the rules refuse
is reported with the reason (the level keeps its idea by its rules) and not run.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from vehicles.audit.grow import draft_in
from vehicles.audit.space import SearchSpace
from vehicles.campaign.entries import TeachesSpec
from vehicles.errors import InputError
from vehicles.level.schema import LevelSpec
from vehicles.level.solution import check_solution
from vehicles.network.model import Connection, Network, Node, split_port
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import NodeType

#: Parameters that make a node's every output 0, by type.
SILENCED: dict[str, dict[str, Any]] = {
    "love": {"forward_scale": 0.0, "revolute_scale": 0.0},
    "hate": {"forward_scale": 0.0, "revolute_scale": 0.0},
    "avoid": {"forward_scale": 0.0, "revolute_scale": 0.0},
    "transfer": {"points": ((0.0, 0.0),)},
    "history": {"initial": 0.0, "bounds": (0.0, 0.0)},
}


@dataclass(frozen=True)
class Ablation:
    """One ablated reference.

    Attributes:
        label: what was taken away (``without arbitrate``, ``avoid.range at its default``).
        network: the ablated network.
        refused: why the level's rules refuse it, or ``""``.
    """

    label: str
    network: Network
    refused: str = ""


def ablations(
    level: LevelSpec,
    reference: Network,
    teaches: TeachesSpec,
    registry: Mapping[str, NodeType] = NODE_TYPES,
) -> list[Ablation]:
    """Every ablation of ``reference`` for what the level teaches (module docstring); what
    the reference lacks (a type it has no node of, a parameter it does not set) is skipped."""
    made: list[tuple[str, Network]] = []
    present = {n.type for n in reference.nodes}
    for type_name in teaches.nodes:
        if type_name not in present or type_name not in registry:
            continue
        removed = without(level, reference, type_name, registry)
        made.append((f"without {type_name}", removed))
        wired = as_wire(reference, type_name, registry)
        if wired is not None:
            made.append((f"{type_name} as a wire", wired))
        if type_name in SILENCED and _refusal(level, removed, registry):
            made.append((f"{type_name} silenced", silenced(reference, type_name)))
    for path in teaches.params:
        type_name, _, param = path.partition(".")
        reset = at_default(reference, type_name, param)
        if reset is not None:
            made.append((f"{path} at its default", reset))
    return [_checked(level, label, network, registry) for label, network in made]


def without(
    level: LevelSpec, network: Network, type_name: str, registry: Mapping[str, NodeType]
) -> Network:
    """``network`` without its nodes of ``type_name`` and their wires, and the wires this
    leaves half of a steering pair (but those the level's rules keep)."""
    draft = draft_in(SearchSpace.of(level, registry=registry), network)
    for node in [n for n in draft.nodes if n.type.name == type_name]:
        draft.remove_node(node)
    draft.repair_pairs()
    return draft.network()


def as_wire(network: Network, type_name: str, registry: Mapping[str, NodeType]) -> Network | None:
    """``network`` with each node of ``type_name`` replaced by plain wires (module
    docstring); None for a type with no input."""
    for node in [n for n in network.nodes if n.type == type_name]:
        pairs = _passes(node, registry)
        if not pairs:
            return None
        into: dict[str, list[Connection]] = {port: [] for port, _ in pairs}
        out_of: dict[str, list[Connection]] = {}
        inputs, outputs = _ports(node, registry)
        rest = []
        for c in network.connections:
            target_id, target_port = split_port(c.target)
            source_id, source_port = split_port(c.source)
            if target_id == node.id:
                into.setdefault(target_port or inputs[0], []).append(c)
            elif source_id == node.id:
                out_of.setdefault(source_port or outputs[0], []).append(c)
            else:
                rest.append(c)
        joined = [
            Connection.model_construct(
                source=a.source,
                target=b.target,
                scale=b.scale * a.scale,
                offset=b.scale * a.offset + b.offset,
            )
            for port_in, port_out in pairs
            for a in into.get(port_in, [])
            for b in out_of.get(port_out, [])
        ]
        nodes = tuple(n for n in network.nodes if n.id != node.id)
        network = network.model_copy(update={"nodes": nodes, "connections": (*rest, *joined)})
    return network


def silenced(network: Network, type_name: str) -> Network:
    """``network`` with every ``type_name`` node given the :data:`SILENCED` parameters."""
    quiet = SILENCED[type_name]
    nodes = tuple(
        n.model_copy(update={"params": {**n.params, **quiet}}) if n.type == type_name else n
        for n in network.nodes
    )
    return network.model_copy(update={"nodes": nodes})


def at_default(network: Network, type_name: str, param: str) -> Network | None:
    """``network`` with ``param`` of every ``type_name`` node reset to its default; None when
    no such node sets it."""
    changed = False
    nodes = []
    for node in network.nodes:
        if node.type == type_name and param in node.params:
            params = {k: v for k, v in node.params.items() if k != param}
            node = node.model_copy(update={"params": params})
            changed = True
        nodes.append(node)
    return network.model_copy(update={"nodes": tuple(nodes)}) if changed else None


def _ports(node: Node, registry: Mapping[str, NodeType]) -> tuple[tuple[str, ...], ...]:
    node_type = registry[node.type]
    params = node_type.parse(node.params)
    return node_type.inputs(params), node_type.outputs(params)


def _passes(node: Node, registry: Mapping[str, NodeType]) -> list[tuple[str, str]]:
    """``(input, output)`` pairs a plain wire stands in for: the type's routes, else input i
    to output i of a one-to-one type, else every input to the one output."""
    node_type = registry[node.type]
    params = node_type.parse(node.params)
    routes = list(node_type.routes(params))
    if routes:
        return routes
    inputs, outputs = node_type.inputs(params), node_type.outputs(params)
    if node_type.one_to_one:
        return list(zip(inputs, outputs, strict=True))
    if len(outputs) == 1:
        return [(port, outputs[0]) for port in inputs]
    return []


def _refusal(level: LevelSpec, network: Network, registry: Mapping[str, NodeType]) -> str:
    """Why the level's rules refuse ``network`` (its first problem), or ``""``."""
    try:
        check_solution(level, network, registry=registry)
    except InputError as exc:
        return exc.problems[0].message if exc.problems else "refused"
    return ""


def _checked(
    level: LevelSpec, label: str, network: Network, registry: Mapping[str, NodeType]
) -> Ablation:
    return Ablation(label, network, _refusal(level, network, registry))
