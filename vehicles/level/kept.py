"""Kept nodes: nodes of the starting network that stay, with their parameters and wiring.

A level keeps a node with ``fixed`` (its type, parameters and inputs) or ``keep`` (its type,
and any of ``parameters``, ``inputs`` and ``outputs``; see
:class:`~vehicles.level.schema.ConstraintSpec`). :func:`check_kept` tells which of those a
network breaks, each as a :class:`~vehicles.errors.Problem` whose message names the node and
the wire. Kept inputs and outputs are exactly the starting network's wires into or out of the
node, with their scale and offset: none may go, none may be added. ``keep`` may also name a
sensor (its ``outputs``) or an effector (its ``inputs``) of the wired blueprint: its wires stay
exactly as the starting network has them.
"""

from __future__ import annotations

from vehicles.errors import Problem
from vehicles.level.schema import ConstraintSpec
from vehicles.level.wording import wire_text
from vehicles.network.model import Connection, Network, split_port

#: Which end of a wire touches the node, for each kept aspect of wiring.
WIRE_ENDS = {"inputs": "target", "outputs": "source"}


def same_end(a: str, b: str) -> bool:
    """Whether two port references name the same port; a node's only port may be left out
    (``cruise`` is ``cruise.out``), so a reference without a port matches any of that name."""
    (name_a, port_a), (name_b, port_b) = split_port(a), split_port(b)
    return name_a == name_b and (port_a == port_b or port_a is None or port_b is None)


def same_wire(a: Connection, b: Connection) -> bool:
    """The same wire: the same ports, scale and offset, muted or not alike."""
    return (
        same_end(a.source, b.source)
        and same_end(a.target, b.target)
        and (a.scale, a.offset, a.muted) == (b.scale, b.offset, b.muted)
    )


def _touches(wire: Connection, node_id: str, end: str) -> bool:
    return split_port(getattr(wire, end))[0] == node_id


def _check_wiring(
    node_id: str, aspect: str, start: Network, network: Network, kind: str = "the fixed node "
) -> list[Problem]:
    """The wires into (``inputs``) or out of (``outputs``) ``node_id`` that differ from the
    starting network's; ``kind`` words the name in the messages (``""`` for a sensor or an
    effector)."""
    end = WIRE_ENDS[aspect]
    noun = "input" if aspect == "inputs" else "output"
    given = [w for w in start.connections if _touches(w, node_id, end)]
    problems = []
    for wire in given:
        if not any(same_wire(wire, c) for c in network.connections):
            problems.append(
                Problem(
                    ("connections",),
                    f"{kind}{node_id!r} keeps its {noun} {wire_text(wire)}",
                )
            )
    for i, wire in enumerate(network.connections):
        if _touches(wire, node_id, end) and not any(same_wire(wire, g) for g in given):
            problems.append(
                Problem(
                    ("connections", i),
                    f"{kind}{node_id!r} keeps its {noun}s as given; the wire"
                    f" {wire_text(wire)} is not one of them",
                )
            )
    return problems


def check_kept(rules: ConstraintSpec, start: Network, network: Network) -> list[Problem]:
    """Every kept node the network removes, changes or rewires against the level's rules.

    Args:
        rules: the level's constraints.
        start: the starting network (a kept id it lacks is reported by the level's own check).
        network: the network to check.
    """
    problems = []
    ids = [n.id for n in network.nodes]
    for node_id, aspects in rules.kept().items():
        try:
            given = start.node(node_id)
        except KeyError:  # a sensor or an effector: only its wires are kept
            for aspect in ("inputs", "outputs"):
                if aspect in aspects:
                    problems += _check_wiring(node_id, aspect, start, network, "")
            continue
        if node_id not in ids:
            problems.append(Problem(("nodes",), f"the node {node_id!r} is fixed; keep it"))
            continue
        node = network.node(node_id)
        where = ("nodes", ids.index(node_id))
        fixed = f"the node {node_id!r} is fixed"
        placed = node.model_copy(update={"at": given.at})
        if "parameters" in aspects and placed.muted != given.muted:
            problems.append(Problem(where, f"{fixed}; it cannot be muted or unmuted"))
        elif "parameters" in aspects and placed != given:
            problems.append(Problem(where, f"{fixed}; its type and parameters cannot change"))
        elif node.type != given.type:
            problems.append(Problem(where, f"{fixed}; its type cannot change"))
        for aspect in ("inputs", "outputs"):
            if aspect in aspects:
                problems += _check_wiring(node_id, aspect, start, network)
    return problems
