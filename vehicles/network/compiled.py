"""A network compiled for evaluation: wiring matrices and the node list, for one blueprint.

Connections become two matrices over the slot rows of :mod:`vehicles.network.ports`: entry
``[s, i]`` of the scale matrix is the sum of the scales of the wires from output slot ``s`` to
input slot ``i``, and the offset row sums their offsets. The inputs of every node and effector
of every vehicle in a group are then one matrix product, ``outputs @ scale + offset``, which is
exactly the paper's sum of scaled, offset connections (paper 2.3).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from vehicles.errors import InputError
from vehicles.network.model import Network
from vehicles.network.ports import NodeSlots, PortMap
from vehicles.network.registry import NodeContext, NodeType


@dataclass(frozen=True)
class CompiledNode:
    slots: NodeSlots
    prepared: Any
    inputs: slice
    outputs: slice


class CompiledNetwork:
    """Matrices and nodes of one network wired to one blueprint's sensors and effectors.

    Raises:
        InputError: if the network does not fit the blueprint (the level checks prevent this for
            loaded files; a live edit is checked here too).
    """

    def __init__(
        self,
        network: Network,
        sensors: Sequence[str],
        effectors: Sequence[str],
        registry: Mapping[str, NodeType],
        effector_push: np.ndarray | None = None,
    ) -> None:
        ports = PortMap(network, sensors, effectors, registry, ("network",))
        if not ports.ok:
            raise InputError("<network>", ports.problems)
        if effector_push is None:
            effector_push = np.zeros((len(effectors), 2))
        self.network = network
        self.sensor_count = len(ports.sensors)
        self.effector_count = len(ports.effectors)
        self.output_count = ports.output_count
        self.node_input_count = ports.node_input_count
        self.output_names = ports.output_names()
        scale = np.zeros((ports.output_count, ports.input_count))
        offset = np.zeros(ports.input_count)
        for source, target, s, o in ports.wires:
            scale[source, target] += s
            offset[target] += o
        n = ports.node_input_count
        self.node_scale = scale[:, :n].copy()
        self.node_offset = offset[:n].copy()
        self.node_weight = np.abs(self.node_scale)
        self.effector_scale = scale[:, n:].copy()
        self.effector_offset = offset[n:].copy()
        push = _output_push(ports, scale, np.asarray(effector_push, dtype=np.float64))
        self.nodes = []
        for slots in ports.nodes:
            outputs = slice(slots.output_start, slots.output_start + len(slots.outputs))
            context = NodeContext(push=push[outputs].copy())
            self.nodes.append(
                CompiledNode(
                    slots,
                    slots.node_type.prepare(slots.params, context),
                    slice(slots.input_start, slots.input_start + len(slots.inputs)),
                    outputs,
                )
            )
        self.uses_directions = any(n.slots.node_type.uses_directions for n in self.nodes)


def _output_push(ports: PortMap, scale: np.ndarray, effector_push: np.ndarray) -> np.ndarray:
    """Forward force and torque per unit of every output slot, through wires and routes.

    An effector input pushes as the effector does; a node input that the node routes to one of
    its outputs pushes as that output does; an output pushes as the sum of the inputs it is
    wired to, times the wires' scales. Iterated once per node (enough for any chain; a cycle
    simply stops there).
    """
    n = ports.node_input_count
    route = np.zeros((n, ports.output_count))
    for slots in ports.nodes:
        for source, target in slots.node_type.routes(slots.params):
            route[
                slots.input_start + slots.inputs.index(source),
                slots.output_start + slots.outputs.index(target),
            ] = 1.0
    push_in = np.zeros((ports.input_count, 2))
    push_in[n:] = effector_push
    push_out = scale @ push_in
    for _ in range(len(ports.nodes)):
        push_in[:n] = route @ push_out
        push_out = scale @ push_in
    return push_out
