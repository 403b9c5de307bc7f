"""The one shared network evaluator (paper 3): one compiled kernel call per group and tick.

Vehicles that share a network (the same ``network_key``: their blueprint's name, or the name of
a fork; see :class:`Controller`) and a motor layout form a *group* and are evaluated together:
every signal is an array with the vehicle on axis 0, and a tick of the group is one call of the
network kernel (:func:`vehicles.network.kernels.tick`), which runs every node law of every
vehicle in compiled code; Python's cost per tick grows with the number of groups only.

Timing, as in the paper: each network tick the sensors are set once, then the nodes are pulsed
until their outputs stop changing (no output moves by more than :data:`SETTLED`) or
``max_pulses`` pulses have run, and then the effector values are computed. A pulse is
synchronous: every node reads the outputs of the previous pulse, so the result never depends on
the order nodes are listed in, and with one pulse per tick a chain sensor -> node -> node ->
effector reaches the effector on the second tick. Cycles are allowed; the pulse limit bounds
them.

Every sensor value, node input, node output and effector input is clamped to
:data:`~vehicles.network.signals.SIGNAL_LIMIT` (the finite-state rule of
:mod:`vehicles.network.signals`), so feedback never makes a signal infinite or NaN.

Groups are kept in the order of their first vehicle, and nodes in network order, so every run
draws from the world's generator in the same order and repeats bit for bit: before each group's
tick, each random node of it draws one number per vehicle (numpy's generator, outside the
kernel), in node order.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from vehicles.cores import CoreShare
from vehicles.network import kernels
from vehicles.network.compiled import CompiledNetwork
from vehicles.network.model import Network
from vehicles.network.registry import NodeType

SETTLED = kernels.SETTLED  # largest change of any node output that still counts as settled
NO_DRAWS = np.zeros((0, 0))  # the draws of a group without random nodes


@dataclass
class Controller:
    """One behaviour-controlled body as the evaluator sees it.

    Attributes:
        blueprint: the name of the blueprint that fixes the sensor and effector lists.
        sensors: sensor names, in blueprint order.
        effectors: effector names, in blueprint order.
        sensor_index: where this body's sensors sit in the world's sensor arrays.
        effector_index: where this body's effectors sit in the world's effector arrays.
        network: the network.
        effector_push: ``(E, 2)`` forward force and torque per unit value of each effector
            (see :class:`~vehicles.network.registry.NodeContext`).
        network_key: the name of the network it shares (a blueprint or fork name); bodies of
            one blueprint with the same key and motor layout are evaluated as one group.
        name: the body's object name (signals are carried over by name when the world's
            bodies change).
    """

    blueprint: str
    sensors: tuple[str, ...]
    effectors: tuple[str, ...]
    sensor_index: np.ndarray
    effector_index: np.ndarray
    network: Network
    effector_push: np.ndarray | None = None
    network_key: str = ""
    name: str = ""
    layout: bytes = b""  # effector_push as bytes, kept by set_push

    def __post_init__(self) -> None:
        self.set_push(self.effector_push)

    def set_push(self, push: np.ndarray | None) -> None:
        """Change the motor layout (and the bytes that compare it)."""
        self.effector_push = push
        self.layout = b"" if push is None else np.asarray(push).tobytes()

    def group_key(self) -> tuple[str, str, bytes]:
        """What vehicles of one group share: blueprint, network key and motor layout."""
        return self.blueprint, self.network_key, self.layout


#: The arrays of a group with one row per member.
GROUP_ROWS = (
    "sensor_index",
    "effector_index",
    "outputs",
    "directions",
    "inputs",
    "effector_inputs",
    "state",
)


@dataclass
class Group:
    """Vehicles evaluated together, and their signals and node states."""

    compiled: CompiledNetwork
    members: list[int]
    sensor_index: np.ndarray  # (V, S) into the world's sensor arrays
    effector_index: np.ndarray  # (V, E) into the world's effector arrays
    outputs: np.ndarray  # (V, output slots), the last pulse's outputs
    directions: np.ndarray  # (V, output slots, 2), body frame
    inputs: np.ndarray  # (V, node input slots), the last pulse's node inputs
    effector_inputs: np.ndarray  # (V, E), summed effector inputs of the last tick
    state: np.ndarray  # (V, state columns): every node's state side by side
    key: tuple[str, str, bytes] = ("", "", b"")  # what its vehicles share (see _group_key)
    pulses: int = 0  # pulses run in the last tick
    #: Whether a tick shares the vehicles among the cores (measured; see vehicles.cores).
    cores: CoreShare = field(default_factory=lambda: CoreShare(kernels.PARALLEL_FROM))

    @property
    def states(self) -> list[np.ndarray | None]:
        """Each node's state ``(V, k)`` (None for a stateless node), as views of ``state``."""
        return [
            None if columns is None else self.state[:, columns]
            for columns in self.compiled.state_columns
        ]


class Evaluator:
    """Evaluates every controller's network each network tick.

    Args:
        controllers: the bodies under behavioural control, in world order.
        registry: node types by name.
        max_pulses: pulses per tick at most.
    """

    def __init__(
        self,
        controllers: Sequence[Controller],
        registry: Mapping[str, NodeType],
        max_pulses: int,
    ) -> None:
        self.controllers = list(controllers)
        self.registry = registry
        self.max_pulses = max_pulses
        self.groups: list[Group] = []
        self._prepared: CompiledNetwork | None = None  # compiled by set_network, for regrouping
        self._regroup()

    # -- editing -------------------------------------------------------------------------

    def append(self, controller: Controller) -> None:
        """Add a controller (a body added to the world, last in world order): it joins the
        group it shares a key with, as one more row, or starts a group of its own."""
        self.controllers.append(controller)
        index = len(self.controllers) - 1
        key = _group_key(controller)
        group = next((g for g in self.groups if g.key == key), None)
        if group is None or group.compiled.network is not controller.network:
            compiled = CompiledNetwork(
                controller.network,
                controller.sensors,
                controller.effectors,
                self.registry,
                controller.effector_push,
            )
            fresh = _new_group(compiled, [index], self.controllers, [])
            fresh.key = key
            self.groups.append(fresh)
            return
        row = _new_group(group.compiled, [index], self.controllers, [])
        for name in GROUP_ROWS:
            setattr(group, name, np.concatenate((getattr(group, name), getattr(row, name))))
        group.members.append(index)

    def remove(self, index: int, sensors: tuple[int, int], effectors: tuple[int, int]) -> None:
        """Take out controller ``index`` (a body removed from the world), whose sensors were
        rows ``sensors = (start, count)`` of the world's sensor arrays and effectors
        ``effectors = (start, count)``; the rows after them move up."""
        self.controllers.pop(index)
        (s0, sn), (e0, en) = sensors, effectors
        kept = []
        for group in self.groups:
            if index in group.members:
                row = group.members.index(index)
                keep = np.arange(len(group.members)) != row
                for name in GROUP_ROWS:
                    setattr(group, name, getattr(group, name)[keep])
                group.members.pop(row)
            if not group.members:
                continue
            group.members = [m - (m > index) for m in group.members]
            group.sensor_index[group.sensor_index >= s0 + sn] -= sn
            group.effector_index[group.effector_index >= e0 + en] -= en
            kept.append(group)
        self.groups = kept
        for c in self.controllers[index:]:
            c.sensor_index = c.sensor_index - sn
            c.effector_index = c.effector_index - en

    def set_network(self, members: Sequence[int], network: Network, key: str) -> None:
        """Give the controllers ``members``, and every controller already running ``key``, the
        network ``network`` under the name ``key``.

        Takes effect at the next tick. Signals and node states of nodes that keep their id and
        type are carried over; new nodes start at zero. One regrouping, whatever the number of
        controllers.

        Raises:
            InputError: if the network does not fit the controllers' blueprint.
        """
        rows = set(members) | {i for i, c in enumerate(self.controllers) if c.network_key == key}
        blueprints = {self.controllers[i].blueprint for i in rows}
        if len(blueprints) > 1:
            raise ValueError("one network can only be shared within one blueprint")
        first = self.controllers[min(rows)]
        self._prepared = CompiledNetwork(
            network, first.sensors, first.effectors, self.registry, first.effector_push
        )  # validates, and the regrouping below reuses it
        for i in rows:
            self.controllers[i].network = network
            self.controllers[i].network_key = key
        self._regroup()

    def set_effector_push(self, pushes: Mapping[int, np.ndarray]) -> None:
        """Controllers' motors moved or turned (``controller -> push``): their steering nodes
        must learn it. One regrouping for all of them."""
        for controller, push in pushes.items():
            self.controllers[controller].set_push(push)
        self._regroup()

    def group_of(self, controller: int) -> tuple[Group, int]:
        """The group evaluating a controller and its row in the group's arrays."""
        for group in self.groups:
            if controller in group.members:
                return group, group.members.index(controller)
        raise KeyError(controller)

    # -- ticking -------------------------------------------------------------------------

    def tick(
        self,
        sensor_values: np.ndarray,
        sensor_directions: np.ndarray,
        effector_inputs: np.ndarray,
        rng: np.random.Generator,
    ) -> None:
        """Run one network tick for every group.

        Args:
            sensor_values: ``(total sensors,)`` scalars read this tick.
            sensor_directions: ``(total sensors, 2)`` unit vectors, body frame.
            effector_inputs: ``(total effectors,)``, filled with each effector's summed input.
            rng: the world's generator, for stochastic nodes.
        """
        for group in self.groups:
            net = group.compiled
            count = len(group.members)
            draws = rng.random((net.draw_count, count)) if net.draw_count else NO_DRAWS
            in_order = net.order is not None and self.max_pulses >= net.depth
            shared = in_order and group.cores.chunks(count) > 1
            start = time.perf_counter()
            pulses = kernels.tick(
                net.packed_ints,
                net.packed_floats,
                int(in_order),  # ints, not bools: cheaper to pass to a kernel
                self.max_pulses,
                int(net.uses_directions),
                int(shared),
                sensor_values,
                sensor_directions,
                group.sensor_index,
                group.outputs,
                group.directions,
                group.inputs,
                group.state,
                draws,
                group.effector_index,
                effector_inputs,
                group.effector_inputs,
            )
            if in_order:
                group.cores.took(time.perf_counter() - start)
                pulses = min(net.depth + 1, self.max_pulses) if net.nodes else 0
            group.pulses = pulses

    # -- grouping ------------------------------------------------------------------------

    def _regroup(self) -> None:
        """Group the controllers by what they share, carrying signals and node states over
        from the groups they were in."""
        old = self.groups
        by_key: dict[tuple[str, str, bytes], list[int]] = {}
        for i, c in enumerate(self.controllers):
            by_key.setdefault(_group_key(c), []).append(i)
        compiled_cache = {g.key: g.compiled for g in self.groups}
        unchanged = {(g.key, tuple(g.members)): g for g in self.groups}
        groups = []
        for key, members in by_key.items():
            first = self.controllers[members[0]]
            compiled = compiled_cache.get(key)
            same = unchanged.get((key, tuple(members)))
            if same is not None and same.compiled.network is first.network:
                groups.append(same)  # the same vehicles on the same network: nothing to do
                continue
            prepared = self._prepared
            if (
                (compiled is None or compiled.network is not first.network)
                and prepared is not None
                and prepared.network is first.network
                and prepared.effector_push_bytes == first.layout
            ):
                compiled = prepared
            if compiled is None or compiled.network is not first.network:
                compiled = CompiledNetwork(
                    first.network,
                    first.sensors,
                    first.effectors,
                    self.registry,
                    first.effector_push,
                )
            group = _new_group(compiled, members, self.controllers, old)
            group.key = key
            groups.append(group)
        self.groups = groups
        self._prepared = None


def _group_key(c: Controller) -> tuple[str, str, bytes]:
    """Vehicles share a group when they share a blueprint, a network key and motor layout."""
    return c.group_key()


def _new_group(
    compiled: CompiledNetwork,
    members: list[int],
    controllers: Sequence[Controller],
    old: Sequence[Group],
) -> Group:
    v = len(members)
    group = Group(
        compiled=compiled,
        members=members,
        sensor_index=np.array(
            [controllers[i].sensor_index for i in members], dtype=np.intp
        ).reshape(v, compiled.sensor_count),
        effector_index=np.array(
            [controllers[i].effector_index for i in members], dtype=np.intp
        ).reshape(v, compiled.effector_count),
        outputs=np.zeros((v, compiled.output_count)),
        directions=np.zeros((v, compiled.output_count, 2)),
        inputs=np.zeros((v, compiled.node_input_count)),
        effector_inputs=np.zeros((v, compiled.effector_count)),
        state=np.zeros((v, compiled.state_width)),
    )
    for node, columns in zip(compiled.nodes, compiled.state_columns, strict=True):
        if columns is not None:
            group.state[:, columns] = node.slots.node_type.initial_state(node.prepared, v)
    _carry_over(group, members, old)
    return group


def _carry_over(group: Group, members: list[int], old: Sequence[Group]) -> None:
    """Copy signals and node states from the groups ``old`` the members were in before: all
    of them where the compiled network is the same, else those of output slots and nodes that
    keep their name (and, for states, their type and shape). Rows coming from one old group
    are copied together."""
    if not members or not old:
        return
    size = 1 + max(max(members), *(max(g.members, default=0) for g in old))
    where = np.full(size, -1, dtype=np.intp)
    where[members] = np.arange(len(members))
    sources = []
    for prev in old:
        found = where[np.asarray(prev.members, dtype=np.intp)]
        if (found >= 0).any():
            sources.append((prev, found[found >= 0], np.flatnonzero(found >= 0)))
    new_slots = {name: k for k, name in enumerate(group.compiled.output_names)}
    new_nodes = {n.slots.node_id: (k, n) for k, n in enumerate(group.compiled.nodes)}
    for prev, rows, prev_rows in sources:
        if prev.compiled is group.compiled:
            group.outputs[rows] = prev.outputs[prev_rows]
            group.directions[rows] = prev.directions[prev_rows]
            group.inputs[rows] = prev.inputs[prev_rows]
            group.effector_inputs[rows] = prev.effector_inputs[prev_rows]
            for state, prev_state in zip(group.states, prev.states, strict=True):
                if state is not None and prev_state is not None:
                    state[rows] = prev_state[prev_rows]
            continue
        pairs = [
            (new_slots[name], k)
            for k, name in enumerate(prev.compiled.output_names)
            if name in new_slots
        ]
        if pairs:
            to, frm = (np.array(side, dtype=np.intp) for side in zip(*pairs, strict=True))
            group.outputs[rows[:, None], to] = prev.outputs[prev_rows[:, None], frm]
            group.directions[rows[:, None], to] = prev.directions[prev_rows[:, None], frm]
        for k, prev_node in enumerate(prev.compiled.nodes):
            match = new_nodes.get(prev_node.slots.node_id)
            prev_state = prev.states[k]
            if match is None or prev_state is None:
                continue
            new_k, new_node = match
            state = group.states[new_k]
            same_type = new_node.slots.node_type is prev_node.slots.node_type
            if same_type and state is not None and state.shape[1:] == prev_state.shape[1:]:
                state[rows] = prev_state[prev_rows]
