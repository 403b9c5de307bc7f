"""What the diagram's ports and parts say when the pointer is over them (no pygame).

A port says what it is for: a steering node's input is the left or right one (the side of
the body its sensors sit on: +y is left), an arbitrate input names its group and rank, an
output says which motors it drives (through routing nodes such as arbitrate), a sensor or an
effector its kind and side; each with where it comes from and its value now, for example
``love.in0: left input (from left_eye) = 0.410`` or ``love.out1: drives right_motor = 0.520``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from vehicles.frontend.editor.diagram import Box
from vehicles.level.schema import EffectorSpec, SensorSpec
from vehicles.network.model import Network, split_port
from vehicles.network.ports import NodeSlots, PortMap

LEFT, RIGHT = "left", "right"
MAX_HOPS = 32  # nodes followed at most from a port (a network may have a cycle)

Port = tuple[str, str]  # a box's name and one of its ports ("" for a sensor or an effector)


@dataclass(frozen=True)
class Parts:
    """The vehicle's sensors and effectors, for the side of the body each is on."""

    sensors: Sequence[SensorSpec]
    effectors: Sequence[EffectorSpec]


def port_text(
    box: Box, side: str, index: int, value: float, ports: PortMap, network: Network, parts: Parts
) -> str:
    """What a port says on hover: what it is, what it is wired to, its value now.

    Args:
        box: the port's box.
        side: "in" or "out".
        index: the port's index on that side of the box.
        value: the signal at the port now.
        ports: the network's slots (its node types and parameters).
        network: the network.
        parts: the vehicle's sensors and effectors.
    """
    wiring = _Wiring(ports, network, parts)
    name = (box.inputs if side == "in" else box.outputs)[index]
    reference = box.reference(name)
    if box.kind == "sensor":
        what = wiring.sensor_text(box.name)
    elif box.kind == "effector":
        what = wiring.effector_text(box.name)
    elif side == "in":
        what = wiring.input_text(box.name, name)
    else:
        what = wiring.output_text(box.name, name)
    return f"{reference}: {what} = {value:.3f}"


def port_value(
    box: Box, side: str, index: int, ports: PortMap, signals: tuple[np.ndarray, ...]
) -> float:
    """The signal at a port now, from the vehicle's output slots, node input slots and
    effector inputs (``signals``, as the world reads them)."""
    outputs, inputs, effector_inputs = signals
    if side == "out":
        return float(outputs[box.output_slots[index]])
    slot = box.input_slots[index]
    n = ports.node_input_count
    return float(inputs[slot] if slot < n else effector_inputs[slot - n])


class _Wiring:
    """Follows a network's wires, and the routes of its nodes, from a port."""

    def __init__(self, ports: PortMap, network: Network, parts: Parts) -> None:
        self.network = network
        self.nodes: dict[str, NodeSlots] = {s.node_id: s for s in ports.nodes}
        self.sensors = {s.name: s for s in parts.sensors}
        self.effectors = {e.name: e for e in parts.effectors}

    # -- the texts -------------------------------------------------------------------------

    def sensor_text(self, name: str) -> str:
        spec = self.sensors.get(name)
        if spec is None:
            return "sensor"
        side = _side(spec.position[1], spec.orientation)
        detail = ""
        if spec.filter is not None:
            target = spec.filter.colour or f"tag {spec.filter.tag}"
            detail = f", filter {target}"
        return f"{_spaced(side)}{spec.kind} sensor{detail}" + self._driving((name, ""))

    def effector_text(self, name: str) -> str:
        spec = self.effectors.get(name)
        if spec is None:
            return "effector"
        side = _side(spec.position[1], spec.direction)
        sources = self._sources((name, ""))
        return f"{_spaced(side)}{spec.kind}, gain {spec.gain:g}" + _from(sources)

    def input_text(self, node: str, port: str) -> str:
        slots = self.nodes[node]
        sources = self._sources((node, port))
        sides = self._sides_upstream((node, port), set())
        side = sides.pop() if len(sides) == 1 else None
        count = len(slots.inputs)
        k = slots.inputs.index(port)
        if slots.node_type.name == "arbitrate":
            return self._arbitrate_input(slots, port, side) + _from(sources)
        if slots.node_type.one_to_one:
            if side:
                return f"{side} input" + _from(sources)
            pair = slots.outputs[k] if k < len(slots.outputs) else ""
            return f"input {k + 1} of {count}, pairs with {pair}" + _from(sources)
        which = f"{side} input" if side else "input" if count == 1 else f"input {k + 1} of {count}"
        return which + _from(sources)

    def output_text(self, node: str, port: str) -> str:
        motors = self._motors_downstream((node, port), set())
        if motors:
            return "drives " + " and ".join(sorted(motors))
        targets = [f"{n}.{p}" if p else n for n, p in self._targets((node, port))]
        if targets:
            return "feeds " + ", ".join(targets) + " (no motor)"
        return "drives no motor yet (wire it to one)"

    def _arbitrate_input(self, slots: NodeSlots, port: str, side: str | None) -> str:
        params = slots.params
        group = next(g for g in params.groups if port.startswith(g) and port[len(g) :].isdigit())
        signal = int(port[len(group) :])
        ranked = list(params.ranked())
        rank = ranked.index(group) + 1
        which = f"{side} signal" if side else f"signal {signal}"
        return f"{which} of {group} (priority {rank} of {len(ranked)}), to out{signal}"

    def _driving(self, port: Port) -> str:
        """Where a sensor's signal goes: the motors it drives, else the ports it feeds."""
        motors = self._motors_downstream(port, set())
        if motors:
            return f"; drives {' and '.join(sorted(motors))}"
        targets = [f"{n}.{p}" if p else n for n, p in self._targets(port)]
        return f"; feeds {', '.join(targets)}" if targets else " (unwired)"

    # -- following the wires ---------------------------------------------------------------

    def _normal(self, reference: str) -> Port:
        name, port = split_port(reference)
        if port is not None:
            return name, port
        slots = self.nodes.get(name)
        if slots is None:  # a sensor or an effector: its one port
            return name, ""
        return name, (slots.outputs[0] if slots.outputs else "")

    def _normal_target(self, reference: str) -> Port:
        name, port = split_port(reference)
        slots = self.nodes.get(name)
        if port is not None or slots is None:
            return name, port or ""
        return name, (slots.inputs[0] if slots.inputs else "")

    def _sources(self, port: Port) -> list[str]:
        return [c.source for c in self.network.connections if self._normal_target(c.target) == port]

    def _targets(self, port: Port) -> list[Port]:
        return [
            self._normal_target(c.target)
            for c in self.network.connections
            if self._normal(c.source) == port
        ]

    def _motors_downstream(self, port: Port, seen: set[Port]) -> set[str]:
        """The effectors an output reaches through wires and routing nodes."""
        motors: set[str] = set()
        for name, target in self._targets(port):
            if name in self.effectors:
                motors.add(name)
                continue
            slots = self.nodes.get(name)
            if slots is None or (name, target) in seen or len(seen) > MAX_HOPS:
                continue
            seen.add((name, target))
            for routed_in, routed_out in slots.node_type.routes(slots.params):
                if routed_in == target:
                    motors |= self._motors_downstream((name, routed_out), seen)
        return motors

    def _sides_upstream(self, port: Port, seen: set[Port]) -> set[str]:
        """The sides of the body the sensors feeding an input sit on, through routing nodes
        and the pairs of one-to-one nodes."""
        sides: set[str] = set()
        for source in self._sources(port):
            name, out = self._normal(source)
            if name in self.sensors:
                spec = self.sensors[name]
                side = _side(spec.position[1], spec.orientation)
                sides |= {side} if side else {"centre"}
                continue
            slots = self.nodes.get(name)
            if slots is None or (name, out) in seen or len(seen) > MAX_HOPS:
                continue
            seen.add((name, out))
            for feeding in self._feeding(slots, out):
                sides |= self._sides_upstream((name, feeding), seen)
        return sides

    @staticmethod
    def _feeding(slots: NodeSlots, output: str) -> list[str]:
        """The inputs of a node that an output passes on (its routes, or its pair)."""
        routed = [i for i, o in slots.node_type.routes(slots.params) if o == output]
        if routed or not slots.node_type.one_to_one or output not in slots.outputs:
            return routed
        k = slots.outputs.index(output)
        return [slots.inputs[k]] if k < len(slots.inputs) else []


def _side(y: float, angle: float) -> str | None:
    """The side of the body a part is on: by its position across (+y left), else by the way
    it points (counter-clockwise, left); None in the middle pointing ahead."""
    lean = y if y != 0 else angle
    if lean > 0:
        return LEFT
    if lean < 0:
        return RIGHT
    return None


def _spaced(side: str | None) -> str:
    return f"{side} " if side else ""


def _from(sources: list[str]) -> str:
    return f" (from {', '.join(sources)})" if sources else " (unwired)"
