"""Why a vehicle did what it did in one motion step: its sensors, nodes, wires and effectors.

A motion step (:mod:`vehicles.world.world`) reads every sensor at the pose the step starts
from, runs the network and turns the effector values into forces. :class:`Why` is one
vehicle's step ``s``, as a trace records it (:mod:`vehicles.run.trace`):

- each sensor's reading and what it saw then (:mod:`vehicles.sensing.sight`): the objects in
  its sector with their distances and bearings, and the one a nearest-mode sensor reported;
- each node's inputs and outputs after the step's last tick;
- each wire's value, ``source value x scale + offset`` as the evaluator sums it (0 for a muted
  wire; a wire leaving a muted node carries its offset only);
- each effector's summed input, its value, and the force and torque it gave the body: the force
  in the body frame (x forward, as the effector's ``direction`` is given) and in the world frame
  (turned by the body's heading at the start of the step, as the dynamics law turns it), the
  torque about the body's centre (the same in both frames, counter-clockwise positive).

A wire's value is computed from its source's output after the last pulse, which is what an
effector and, when the network settles in order (no cycle, enough pulses), every node read;
with synchronous pulses a node read the pulse before the last.

Build one with :func:`sensed` (before the step: what the sensors see) and :func:`explain`
(after it): :mod:`vehicles.explain.at_step` does both around one step of a replay.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

from vehicles.network.model import split_port
from vehicles.network.ports import PortMap
from vehicles.sensing.sight import SensorSight, Sighting, sightings
from vehicles.world.world import World

WHY_FORMAT = "vehicles-why"
WHY_VERSION = 1


@dataclass(frozen=True)
class SensorWhy:
    """One sensor in the step: its reading (as the trace has it), its direction (body-frame
    unit vector toward the stimulus) and what it saw (:class:`~vehicles.sensing.sight`)."""

    kind: str
    mode: str
    value: float
    direction: tuple[float, float]
    seen: tuple[Sighting, ...]
    reported: Sighting | None


@dataclass(frozen=True)
class NodeWhy:
    """One node after the step's last tick: input and output values by port. ``outputs`` are
    what its wires hear (0 for a muted node); ``computed`` what its law gave."""

    type: str
    muted: bool
    inputs: dict[str, float]
    outputs: dict[str, float]
    computed: dict[str, float]


@dataclass(frozen=True)
class WireWhy:
    """One wire (``index`` in the network's connections) and the value it carried.

    ``muted``: the wire is muted; ``held``: its source is a muted node (so it carries its
    offset only).
    """

    index: int
    source: str
    target: str
    source_value: float
    scale: float
    offset: float
    value: float
    muted: bool
    held: bool


@dataclass(frozen=True)
class EffectorWhy:
    """One effector in the step (see the module docstring for the frames).

    Attributes:
        kind: motor or colour.
        input: the sum of its wires, clamped.
        value: its value (as the trace has it).
        point: where it pushes, body frame, world units.
        force: the force it gave, body frame (0 for a colour effector).
        force_world: the same force, world frame.
        torque: the torque it gave about the body's centre.
    """

    kind: str
    input: float
    value: float
    point: tuple[float, float]
    force: tuple[float, float]
    force_world: tuple[float, float]
    torque: float


@dataclass(frozen=True)
class Why:
    """One vehicle (or motorised prop) in one motion step.

    Attributes:
        object: its name.
        step: the motion step (``s``: the step that took the world from ``s - 1`` to ``s``; 0
            is the start, before any step: nothing has been computed yet).
        time: simulated seconds at the end of the step.
        heading: its heading at the start of the step, degrees (the frame of its forces).
        sensors, nodes, wires, effectors: by name (a wire as ``source -> target``, with
            `` #2`` and so on after the first when several join the same ports).
    """

    object: str
    step: int
    time: float
    heading: float
    sensors: dict[str, SensorWhy]
    nodes: dict[str, NodeWhy]
    wires: dict[str, WireWhy]
    effectors: dict[str, EffectorWhy]

    def as_data(self) -> dict[str, Any]:
        """Plain data (JSON-safe): ``format``, ``version`` and the fields above."""
        return {"format": WHY_FORMAT, "version": WHY_VERSION, **asdict(self)}

    def lines(self) -> list[str]:
        """The step in readable lines."""
        out = [f"{self.object} at step {self.step} ({self.time:.2f} s), heading {self.heading:.1f}"]
        out.append("sensors:")
        for name, s in self.sensors.items():
            saw = "saw nothing"
            if s.reported is not None:
                saw = f"saw {_sighting(s.reported)}"
            elif s.seen:
                saw = "average of " + "; ".join(_sighting(x) for x in s.seen)
            out.append(f"  {name} ({s.kind}) = {s.value:.6g}: {saw}")
        out.append("nodes:")
        for name, n in self.nodes.items():
            ins = ", ".join(f"{p} {v:.6g}" for p, v in n.inputs.items()) or "no inputs"
            outs = ", ".join(f"{p} {v:.6g}" for p, v in n.outputs.items()) or "no outputs"
            muted = " (muted: its law gives " + _ports(n.computed) + ")" if n.muted else ""
            out.append(f"  {name} ({n.type}): {ins} -> {outs}{muted}")
        out.append("wires:")
        for name, w in self.wires.items():
            if w.muted:
                out.append(f"  {name}: muted, 0")
                continue
            held = " (source muted)" if w.held else ""
            out.append(
                f"  {name}: {w.source_value:.6g} x {w.scale:g} + {w.offset:g} = {w.value:.6g}{held}"
            )
        out.append("effectors:")
        for name, e in self.effectors.items():
            if e.kind != "motor":
                out.append(f"  {name} ({e.kind}): input {e.input:.6g}, value {e.value:.6g}")
                continue
            out.append(
                f"  {name}: input {e.input:.6g}, value {e.value:.6g}, force"
                f" ({e.force[0]:.6g}, {e.force[1]:.6g}) body frame,"
                f" ({e.force_world[0]:.6g}, {e.force_world[1]:.6g}) world frame,"
                f" torque {e.torque:.6g}"
            )
        return out


def _sighting(s: Sighting) -> str:
    return f"{s.name} at {s.distance:.4g} units, bearing {s.bearing:.1f} deg"


def _ports(values: dict[str, float]) -> str:
    return ", ".join(f"{p} {v:.6g}" for p, v in values.items())


def sensed(world: World, name: str) -> list[SensorSight]:
    """What each of a vehicle's sensors sees now: in a world between steps, what the next
    step's read will see.

    Raises:
        KeyError: no object of that name with sensors or effectors.
    """
    obj = _controlled(world, name)
    rows = list(range(obj.sensor_start, obj.sensor_start + len(obj.sensors)))
    b = world.bodies
    return sightings(world.sensors, rows, b.position, b.angle, world.shapes.names)


def explain(world: World, name: str, seen: list[SensorSight], heading: float) -> Why:
    """A vehicle's last motion step.

    Args:
        world: the world just after the step (before any command given at its end).
        name: the vehicle (or motorised prop).
        seen: what its sensors saw, from :func:`sensed` just before the step.
        heading: its heading at the start of the step, radians.

    Raises:
        KeyError: no object of that name with sensors or effectors.
    """
    obj = _controlled(world, name)
    network = world.network_of(name)
    sensor_names = tuple(s.name for s in obj.sensors)
    effector_names = tuple(e.name for e in obj.effectors)
    ports = PortMap(network, sensor_names, effector_names, world.registry, pairs=False)
    outputs, inputs, _ = world.network_signals(name)
    sensors = {}
    for k, (spec, sight) in enumerate(zip(obj.sensors, seen, strict=True)):
        row = obj.sensor_start + k
        d = world.sensors.directions[row]
        sensors[spec.name] = SensorWhy(
            spec.kind,
            spec.mode,
            float(world.sensors.values[row]),
            (float(d[0]), float(d[1])),
            sight.seen,
            sight.reported,
        )
    muted = {n.id for n in network.nodes if n.muted}
    nodes = {}
    for slots in ports.nodes:
        computed = {
            port: float(outputs[slots.output_start + i]) for i, port in enumerate(slots.outputs)
        }
        held = slots.node_id in muted
        nodes[slots.node_id] = NodeWhy(
            slots.node_type.name,
            held,
            {port: float(inputs[slots.input_start + i]) for i, port in enumerate(slots.inputs)},
            dict.fromkeys(computed, 0.0) if held else computed,
            computed,
        )
    wires: dict[str, WireWhy] = {}
    for (source, _, scale, offset), index in zip(ports.wires, ports.wire_connections, strict=True):
        connection = network.connections[index]
        held = split_port(connection.source)[0] in muted
        heard = 0.0 if held else float(outputs[source])
        value = 0.0 if connection.muted else heard * scale + offset
        ends = (connection.source, connection.target)
        taken = sum(1 for w in wires.values() if (w.source, w.target) == ends)
        key = f"{ends[0]} -> {ends[1]}" + (f" #{taken + 1}" if taken else "")
        wires[key] = WireWhy(
            index,
            connection.source,
            connection.target,
            heard,
            scale,
            offset,
            value,
            connection.muted,
            held,
        )
    effectors = {}
    bank = world.effectors
    c, s = math.cos(heading), math.sin(heading)
    for k, spec in enumerate(obj.effectors):
        row = obj.effector_start + k
        value = float(bank.values[row])
        pushed = value if bank.motor[row] else 0.0
        direction, point = bank.local_direction[row], bank.local_position[row]
        fx, fy = float(direction[0]) * pushed, float(direction[1]) * pushed
        px, py = float(point[0]), float(point[1])
        effectors[spec.name] = EffectorWhy(
            spec.kind,
            float(bank.inputs[row]),
            value,
            (px, py),
            (fx, fy),
            (c * fx - s * fy, s * fx + c * fy),
            px * fy - py * fx,
        )
    return Why(
        name,
        world.step_count,
        world.time,
        math.degrees(heading),
        sensors,
        nodes,
        wires,
        effectors,
    )


def _controlled(world: World, name: str) -> Any:
    obj = world.by_name.get(name)
    if obj is None or not obj.has_network:
        raise KeyError(name)
    return obj
