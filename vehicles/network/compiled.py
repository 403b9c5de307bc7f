"""A network compiled for evaluation: wiring matrices and the node list, for one blueprint.

Connections become two matrices over the slot rows of :mod:`vehicles.network.ports`: entry
``[s, i]`` of the scale matrix is the sum of the scales of the wires from output slot ``s`` to
input slot ``i``, and the offset row sums their offsets. The inputs of every node and effector
of every vehicle in a group are then one matrix product, ``outputs @ scale + offset``, which is
exactly the paper's sum of scaled, offset connections (paper 2.3).

Muting (:mod:`vehicles.network.model`) changes only what the wires carry, never the order the
nodes settle in or what a steering node learns of its motors: those come from every wire, muted
or not, while the tables the kernel reads leave a muted connection out and keep only the offset
of a wire leaving a muted node (its source held at 0; the node itself runs on). A network that
mutes nothing gets exactly the tables it got before muting existed.

For the network kernel (:mod:`vehicles.network.kernels`) the same wiring is kept as flat
tables: per node input (and per effector) the list of its source slots with their scales, in
ascending slot order (compressed rows: ``ptr``, ``src``, ``scale``), one row per node in the node
table (where its ports, state and packed parameters sit, and which law it runs) and every node's
packed parameters end to end.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from vehicles.errors import InputError
from vehicles.network import kernels
from vehicles.network.model import Network, split_port
from vehicles.network.ports import NodeSlots, PortMap
from vehicles.network.registry import NodeContext, NodeType


@dataclass(frozen=True)
class CompiledNode:
    """One node's place in the slot rows, and the part of the wiring that feeds it.

    ``sources`` are the output slots wired into the node's inputs (what orders the nodes); the
    wiring itself is read by the kernel from the network's flat tables.
    """

    slots: NodeSlots
    prepared: Any
    inputs: slice
    outputs: slice
    sources: np.ndarray


class CompiledNetwork:
    """Matrices and nodes of one network wired to one blueprint's sensors and effectors.

    Raises:
        InputError: if the network does not fit the blueprint (the level checks prevent this for
            loaded files; a live edit is checked here too).

    Nothing changes a compiled network once it is made, so a deep copy (a world's copy) is the
    network itself.
    """

    def __deepcopy__(self, memo: dict[int, Any] | None = None) -> CompiledNetwork:
        return self

    def __init__(
        self,
        network: Network,
        sensors: Sequence[str],
        effectors: Sequence[str],
        registry: Mapping[str, NodeType],
        effector_push: np.ndarray | None = None,
    ) -> None:
        ports = PortMap(network, sensors, effectors, registry, ("network",), pairs=False)
        if not ports.ok:
            raise InputError("<network>", ports.problems)
        #: The motor layout it was compiled for, as bytes (b"" for none given).
        self.effector_push_bytes = (
            b"" if effector_push is None else np.asarray(effector_push).tobytes()
        )
        if effector_push is None:
            effector_push = np.zeros((len(effectors), 2))
        self.network = network
        self.sensor_count = len(ports.sensors)
        self.effector_count = len(ports.effectors)
        self.output_count = ports.output_count
        self.node_input_count = ports.node_input_count
        self.output_names = ports.output_names()
        scale, _ = _wiring(ports, network, heard=False)
        heard, offset = _wiring(ports, network, heard=True)
        n = ports.node_input_count
        node_scale = scale[:, :n]
        self.node_offset = offset[:n].copy()
        self.effector_offset = offset[n:].copy()
        push = _output_push(ports, scale, np.asarray(effector_push, dtype=np.float64))
        self.nodes = []
        for slots in ports.nodes:
            outputs = slice(slots.output_start, slots.output_start + len(slots.outputs))
            inputs = slice(slots.input_start, slots.input_start + len(slots.inputs))
            context = NodeContext(push=push[outputs].copy())
            feed = node_scale[:, inputs]
            sources = np.flatnonzero(np.any(feed != 0, axis=1))
            self.nodes.append(
                CompiledNode(
                    slots,
                    slots.node_type.prepare(slots.params, context),
                    inputs,
                    outputs,
                    sources,
                )
            )
        self.uses_directions = any(n.slots.node_type.uses_directions for n in self.nodes)
        self.order, self.depth = _topological(self.nodes)
        self._tables(heard[:, :n], heard[:, n:])

    def _tables(self, node_scale: np.ndarray, effector_scale: np.ndarray) -> None:
        """The flat tables the network kernel reads (see the module docstring)."""
        self.in_ptr, self.in_src, self.in_scale = _rows(node_scale)
        self.eff_ptr, self.eff_src, self.eff_scale = _rows(effector_scale)
        table = np.zeros((len(self.nodes), kernels.NODE_COLUMNS), dtype=np.int64)
        packed = []
        #: Where each node's state sits in a group's state columns (None: no state).
        self.state_columns: list[slice | None] = []
        state_start = params_start = draws = 0
        for k, node in enumerate(self.nodes):
            node_type = node.slots.node_type
            params = np.asarray(node_type.pack(node.prepared), dtype=np.float64).reshape(-1)
            initial = node_type.initial_state(node.prepared, 1)
            width = 0 if initial is None else initial.shape[1]
            table[k, kernels.KIND] = kernels.kind_of(node_type)
            table[k, kernels.IN0] = node.inputs.start
            table[k, kernels.NIN] = node.inputs.stop - node.inputs.start
            table[k, kernels.OUT0] = node.outputs.start
            table[k, kernels.NOUT] = node.outputs.stop - node.outputs.start
            table[k, kernels.ST0], table[k, kernels.NST] = state_start, width
            table[k, kernels.PAR0], table[k, kernels.NPAR] = params_start, len(params)
            table[k, kernels.DRAW] = draws if node_type.draws else -1
            draws += int(node_type.draws)
            self.state_columns.append(
                None if initial is None else slice(state_start, state_start + width)
            )
            state_start += width
            params_start += len(params)
            packed.append(params)
        self.node_table = table
        self.params = np.concatenate(packed) if packed else np.zeros(0)
        self.state_width = state_start
        self.draw_count = draws
        order = self.order if self.order is not None else range(len(self.nodes))
        self.order_rows = np.asarray(list(order), dtype=np.int64)
        #: The tables above packed for the kernel (:func:`~vehicles.network.kernels.pack_tables`).
        self.packed_ints, self.packed_floats = kernels.pack_tables(
            table,
            self.order_rows,
            self.in_ptr,
            self.in_src,
            self.in_scale,
            self.node_offset,
            self.eff_ptr,
            self.eff_src,
            self.eff_scale,
            self.effector_offset,
            self.params,
        )


def _wiring(ports: PortMap, network: Network, heard: bool) -> tuple[np.ndarray, np.ndarray]:
    """The summed scale of the wires from each output slot to each input slot, ``(outputs,
    inputs)``, and each input's summed offset: of every wire, or (``heard``) of what the wires
    carry once muting is applied (module docstring)."""
    scale = np.zeros((ports.output_count, ports.input_count))
    offset = np.zeros(ports.input_count)
    held = {node.id for node in network.nodes if node.muted} if heard else set()
    for (source, target, s, o), index in zip(ports.wires, ports.wire_connections, strict=True):
        connection = network.connections[index]
        if heard and connection.muted:
            continue
        if split_port(connection.source)[0] not in held:
            scale[source, target] += s
        offset[target] += o
    return scale, offset


def _rows(scale: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A ``(sources, inputs)`` matrix as compressed rows per input: ``ptr`` (inputs + 1),
    ``src`` and ``scale`` of its non-zero entries, sources ascending."""
    columns = scale.T
    ptr = np.zeros(columns.shape[0] + 1, dtype=np.int64)
    src: list[int] = []
    values: list[float] = []
    for i, column in enumerate(columns):
        found = np.flatnonzero(column)
        src.extend(int(s) for s in found)
        values.extend(float(column[s]) for s in found)
        ptr[i + 1] = len(src)
    return ptr, np.asarray(src, dtype=np.int64), np.asarray(values, dtype=np.float64)


def _topological(nodes: list[CompiledNode]) -> tuple[list[int] | None, int]:
    """Node indices in an order where every node comes after those feeding it, and the number
    of nodes on the longest chain; ``(None, 0)`` when the nodes form a cycle."""
    owner = {}
    for k, node in enumerate(nodes):
        for slot in range(node.outputs.start, node.outputs.stop):
            owner[slot] = k
    feeders = [{owner[s] for s in node.sources if s in owner} for node in nodes]
    level: dict[int, int] = {}
    order: list[int] = []
    remaining = set(range(len(nodes)))
    while remaining:
        ready = sorted(k for k in remaining if feeders[k] <= set(order))
        if not ready:
            return None, 0
        for k in ready:
            level[k] = 1 + max((level[f] for f in feeders[k]), default=0)
            order.append(k)
            remaining.discard(k)
    return order, max(level.values(), default=0)


def _output_push(ports: PortMap, scale: np.ndarray, effector_push: np.ndarray) -> np.ndarray:
    """Forward force and torque per unit of every output slot, through wires and routes.

    An effector input pushes as the effector does; a node input that the node routes to one of
    its outputs pushes as that output does, times the node's ``route_gain``; an output pushes as
    the sum of the inputs it is wired to, times the wires' scales. Iterated once per node
    (enough for any chain; a cycle simply stops there).
    """
    n = ports.node_input_count
    route = np.zeros((n, ports.output_count))
    for slots in ports.nodes:
        gain = slots.node_type.route_gain(slots.params)
        for source, target in slots.node_type.routes(slots.params):
            route[
                slots.input_start + slots.inputs.index(source),
                slots.output_start + slots.outputs.index(target),
            ] = gain
    push_in = np.zeros((ports.input_count, 2))
    push_in[n:] = effector_push
    push_out = scale @ push_in
    for _ in range(len(ports.nodes)):
        push_in[:n] = route @ push_out
        push_out = scale @ push_in
    return push_out
