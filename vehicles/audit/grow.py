"""Growing a draft at random: new nodes with random parameters, and the wires that feed them.

Steering nodes (love, hate, avoid) pair input i with output i: each pair takes a sensor and a
motor (or the input of a routing node, :data:`~vehicles.audit.draft.ROUTING_TYPES`, which
passes it on). Any other node has each input fed from a sensor or another node's output, and
its output wired to one or two inputs (an effector or another node).
"""

from __future__ import annotations

import numpy as np

from vehicles.audit.draft import Draft, DraftNode, Wire
from vehicles.audit.params import random_params
from vehicles.audit.space import SearchSpace
from vehicles.audit.wires import random_wire
from vehicles.network.model import Network

FEED_CHANCE = 0.85  # an input of a new non-steering node is fed
ROUTE_CHANCE = 0.5  # a steering output goes into a routing node's input when there is one
SECOND_TARGET_CHANCE = 0.3  # a non-steering output is wired to a second input
DIRECT_CHANCE = 0.35  # an effector gets a wire straight from a sensor
TRIM_NODE_CHANCE = 0.3  # trimming to the budget removes a node (else a wire)
MANY = 1 << 30  # nodes of a type the rules do not count


def draft_in(space: SearchSpace, network: Network) -> Draft:
    """A draft of ``network`` under the space's rules: its kept nodes and wires protected,
    no new wire into or out of what the rules close."""
    return Draft.of(
        network,
        space.sensors,
        space.effectors,
        space.registry,
        space.protected,
        space.needed,
        space.base,
        (space.closed_inputs, space.closed_outputs),
    )


def add_random_node(draft: Draft, space: SearchSpace, rng: np.random.Generator) -> DraftNode | None:
    """A node of an allowed type with random parameters (not yet wired); None when there is
    no allowed type or its draw was refused."""
    have = draft.type_counts()
    types = [t for t in space.node_types if have.get(t, 0) < space.at_most.get(t, MANY)]
    if not types:
        return None
    return add_node_of(draft, types[int(rng.integers(len(types)))], space, rng)


def add_node_of(
    draft: Draft, type_name: str, space: SearchSpace, rng: np.random.Generator
) -> DraftNode | None:
    """A node of ``type_name`` with random parameters (not yet wired); None when its draw was
    refused."""
    node_type = space.registry[type_name]
    return draft.add(type_name, random_params(node_type, rng, max(1, len(space.motors))))


def top_up(draft: Draft, space: SearchSpace, rng: np.random.Generator) -> None:
    """Add and wire the nodes the rules' counts want (``at_least``); they are kept when the
    draft is trimmed to the budget."""
    for type_name, wanted in space.at_least.items():
        if type_name not in space.registry:
            continue
        for _ in range(wanted - draft.type_counts().get(type_name, 0)):
            node = add_node_of(draft, type_name, space, rng)
            if node is None:
                return
            node.needed = True
            wire_node(draft, node, space, rng)


def wire_node(draft: Draft, node: DraftNode, space: SearchSpace, rng: np.random.Generator) -> None:
    """Wire a node into the draft (module docstring)."""
    if node.type.one_to_one:
        _wire_pairs(draft, node, space, rng)
        return
    for port in node.inputs:
        if rng.random() < FEED_CHANCE:
            sources = draft.outputs(excluding=node.id)
            if sources:
                _connect(draft, _pick(sources, rng), f"{node.id}.{port}", space, rng)
    for port in node.outputs:
        targets = draft.inputs(excluding=node.id)
        count = 2 if rng.random() < SECOND_TARGET_CHANCE else 1
        for target in _picks(targets, count, rng):
            _connect(draft, f"{node.id}.{port}", target, space, rng)


def add_direct_wires(draft: Draft, space: SearchSpace, rng: np.random.Generator) -> None:
    """Some effectors get a wire straight from a sensor (or from a node already there)."""
    for effector in space.effectors:
        sources = draft.outputs()
        if sources and rng.random() < DIRECT_CHANCE:
            _connect(draft, _pick(sources, rng), effector, space, rng)


def add_random_wire(draft: Draft, space: SearchSpace, rng: np.random.Generator) -> None:
    """One wire from any output to any input of another node."""
    sources = draft.outputs()
    if not sources:
        return
    source = _pick(sources, rng)
    targets = draft.inputs(excluding=source.split(".")[0])
    if targets:
        _connect(draft, source, _pick(targets, rng), space, rng)


def add_mirrored(draft: Draft, space: SearchSpace, rng: np.random.Generator) -> None:
    """Wire every motor alike, as Braitenberg's vehicles are: each from its own sensor (the
    sensors drawn in a random order: uncrossed, crossed or any other pairing) through the same
    thing: a plain wire, one node each of one allowed type with the same parameters, or one
    steering node with a port per motor; every wire carries the same scale and offset."""
    if not space.motors or not space.sensors:
        return
    order = rng.permutation(len(space.sensors))
    sensors = [space.sensors[int(order[i % len(order)])] for i in range(len(space.motors))]
    scale, offset = random_wire(rng, space.wires)
    choices = ["wire", *space.node_types]
    choice = choices[int(rng.integers(len(choices)))]
    if choice == "wire":
        for sensor, motor in zip(sensors, space.motors, strict=True):
            draft.wires.append(Wire(sensor, motor, scale, offset))
        return
    node_type = space.registry[choice]
    params = random_params(node_type, rng, len(space.motors))
    if node_type.one_to_one:
        node = draft.add(choice, {**params, "ports": len(space.motors)})
        if node is not None:
            for i, (sensor, motor) in enumerate(zip(sensors, space.motors, strict=True)):
                draft.wires.append(Wire(sensor, f"{node.id}.{node.inputs[i]}", scale, offset))
                draft.wires.append(Wire(f"{node.id}.{node.outputs[i]}", motor, scale, offset))
        return
    for sensor, motor in zip(sensors, space.motors, strict=True):
        node = draft.add(choice, dict(params))
        if node is None:
            return
        if node.inputs:
            draft.wires.append(Wire(sensor, f"{node.id}.{node.inputs[0]}", scale, offset))
        draft.wires.append(Wire(f"{node.id}.{node.outputs[0]}", motor, scale, offset))


def trim(draft: Draft, budget: int, rng: np.random.Generator) -> None:
    """Remove unprotected wires and nodes at random (keeping steering pairs whole) until the
    draft fits the parts budget, or nothing more can go."""
    while draft.parts() > budget:
        wires = [w for w in draft.wires if not w.protected]
        nodes = [n for n in draft.nodes if not (n.protected or n.needed)]
        if not wires and not nodes:
            return
        if nodes and (not wires or rng.random() < TRIM_NODE_CHANCE):
            draft.remove_node(nodes[int(rng.integers(len(nodes)))])
        else:
            draft.wires.remove(wires[int(rng.integers(len(wires)))])
        draft.repair_pairs()


def complete_pairs(draft: Draft, space: SearchSpace, rng: np.random.Generator) -> None:
    """Wire the missing half of every steering pair (a kept node's inputs come with the base,
    its outputs do not): output i to a motor or a routing node, input i from a sensor."""
    for node in draft.nodes:
        if not node.type.one_to_one:
            continue
        into, out = draft.wired_ports(node)
        targets = draft.inputs(excluding=node.id, routing_only=True)
        for i, (port_in, port_out) in enumerate(zip(node.inputs, node.outputs, strict=True)):
            if port_in in into and port_out not in out and targets:
                if node.id in draft.closed_outputs:
                    continue
                motor = space.motors[i % len(space.motors)] if space.motors else None
                routed = [t for t in targets if t not in space.effectors]
                target = (
                    motor
                    if motor is not None and (not routed or rng.random() > ROUTE_CHANCE)
                    else _pick(routed, rng)
                )
                _connect(draft, f"{node.id}.{port_out}", target, space, rng)
            elif port_out in out and port_in not in into and space.sensors:
                if node.id in draft.closed_inputs:
                    continue
                _connect(draft, _pick(list(space.sensors), rng), f"{node.id}.{port_in}", space, rng)


def _wire_pairs(
    draft: Draft, node: DraftNode, space: SearchSpace, rng: np.random.Generator
) -> None:
    count = len(node.inputs)
    sensors = list(rng.permutation(len(space.sensors))) if space.sensors else []
    motors = list(rng.permutation(len(space.motors))) if space.motors else []
    routed = draft.inputs(excluding=node.id, routing_only=True)
    routed = [r for r in routed if r not in space.effectors]
    for i in range(count):
        if not sensors or (not motors and not routed):
            return
        sensor = space.sensors[sensors[i % len(sensors)]]
        if routed and (not motors or rng.random() < ROUTE_CHANCE):
            target = _pick(routed, rng)
        else:
            target = space.motors[motors[i % len(motors)]]
        _connect(draft, sensor, f"{node.id}.{node.inputs[i]}", space, rng)
        _connect(draft, f"{node.id}.{node.outputs[i]}", target, space, rng)


def _connect(
    draft: Draft, source: str, target: str, space: SearchSpace, rng: np.random.Generator
) -> None:
    scale, offset = random_wire(rng, space.wires)
    draft.wires.append(Wire(source, target, scale, offset))


def _pick(items: list[str], rng: np.random.Generator) -> str:
    return items[int(rng.integers(len(items)))]


def _picks(items: list[str], count: int, rng: np.random.Generator) -> list[str]:
    if not items:
        return []
    chosen = rng.choice(len(items), size=min(count, len(items)), replace=False)
    return [items[int(k)] for k in chosen]
