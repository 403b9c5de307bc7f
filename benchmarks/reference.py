"""A plain reference evaluator: one Python loop per vehicle and per node, plain floats.

Kept here only to check and time :mod:`vehicles.network.evaluator` against: it follows the
paper's timing literally (synchronous pulses until nothing changes, or the pulse limit) and
writes each node type the slow, obvious way. It applies the same finite-state rule
(:mod:`vehicles.network.signals`): sensor values, node inputs, node outputs and effector inputs
are clamped to ``SIGNAL_LIMIT``. It knows every node type: transfer, love, hate, avoid,
arbitrate, and, or, not, random and history. A random node draws, at the start of each tick, one
number per vehicle from the generator given to :meth:`ReferenceEvaluator.tick`, random nodes in
network order (as the evaluator does). It stops pulsing each vehicle when that vehicle settles;
the evaluator stops a group when all its vehicles have, which gives the same outputs to within
``SETTLED``.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Mapping, Sequence

import numpy as np

from vehicles.network.model import Network, split_port
from vehicles.network.nodes.steering import BEHIND
from vehicles.network.registry import NodeType
from vehicles.network.signals import bounded_value

SETTLED = 1e-9  # as the evaluator


def _sign(x: float) -> float:
    return float(x > 0) - float(x < 0)


class ReferenceEvaluator:
    """Evaluates ``vehicles`` copies of one network, one vehicle and one node at a time.

    Args:
        network: the network.
        sensors: sensor names, in blueprint order.
        effectors: effector names, in blueprint order.
        effector_push: per effector ``(forward force, torque)`` per unit value.
        registry: node types, for their parameter schemas and ports.
        max_pulses: pulses per tick at most.
        vehicles: how many vehicles share the network.
    """

    def __init__(
        self,
        network: Network,
        sensors: Sequence[str],
        effectors: Sequence[str],
        effector_push: Sequence[Sequence[float]],
        registry: Mapping[str, NodeType],
        max_pulses: int,
        vehicles: int,
    ) -> None:
        self.sensors = list(sensors)
        self.effectors = list(effectors)
        self.max_pulses = max_pulses
        self.nodes = []
        for node in network.nodes:
            node_type = registry[node.type]
            params = node_type.parse(node.params)
            self.nodes.append(
                (
                    node.id,
                    node.type,
                    params,
                    node_type.inputs(params),
                    node_type.outputs(params),
                    node_type.routes(params),
                )
            )
        self.wires = []  # (source name, source port, target name, target port, scale, offset)
        for c in network.connections:
            sn, sp = split_port(c.source)
            tn, tp = split_port(c.target)
            self.wires.append(
                (sn, sp or self._only(sn, "out"), tn, tp or self._only(tn, "in"), c.scale, c.offset)
            )
        self.push = {
            name: (float(p[0]), float(p[1]))
            for name, p in zip(self.effectors, effector_push, strict=True)
        }
        self.turn_memory = [{n[0]: 0.0 for n in self.nodes} for _ in range(vehicles)]
        #: Per vehicle: ticks left in each random node's pulse, each history node's gain.
        self.state = [
            {n[0]: (n[2].initial if n[1] == "history" else 0.0) for n in self.nodes}
            for _ in range(vehicles)
        ]
        self.random_nodes = [n[0] for n in self.nodes if n[1] == "random"]
        self.outputs = [dict() for _ in range(vehicles)]
        self.output_push = self._output_push()

    @classmethod
    def for_controllers(
        cls, controllers: Sequence, registry: Mapping[str, NodeType], max_pulses: int
    ) -> ReferenceEvaluator:
        """A reference for controllers that all share the first one's network and layout."""
        first = controllers[0]
        return cls(
            first.network,
            first.sensors,
            first.effectors,
            first.effector_push,
            registry,
            max_pulses,
            len(controllers),
        )

    def _only(self, name: str, side: str) -> str:
        for node in self.nodes:
            if node[0] == name:
                return (node[3] if side == "in" else node[4])[0]
        return ""  # a sensor or an effector

    def _output_push(self) -> dict[tuple[str, str], tuple[float, float]]:
        """(node, output) -> push per unit, following wires and routes, the obvious way."""

        def push_of_input(name: str, port: str, depth: int) -> tuple[float, float]:
            if name in self.push:
                return self.push[name]
            total = [0.0, 0.0]
            for node in self.nodes:
                if node[0] == name and depth > 0:
                    for source, target in node[5]:
                        if source == port:
                            f, t = push_of_output(name, target, depth - 1)
                            total[0] += f
                            total[1] += t
            return total[0], total[1]

        def push_of_output(name: str, port: str, depth: int) -> tuple[float, float]:
            total = [0.0, 0.0]
            for sn, sp, tn, tp, scale, _ in self.wires:
                if sn == name and sp == port:
                    f, t = push_of_input(tn, tp, depth)
                    total[0] += scale * f
                    total[1] += scale * t
            return total[0], total[1]

        return {
            (n[0], port): push_of_output(n[0], port, len(self.nodes))
            for n in self.nodes
            for port in n[4]
        }

    def tick(
        self,
        values: Sequence[Sequence[float]],
        directions: Sequence[Sequence[Sequence[float]]],
        rng: np.random.Generator | None = None,
    ) -> list[list[float]]:
        """One network tick for every vehicle; returns each vehicle's summed effector inputs.

        Args:
            values: per vehicle, its sensor values.
            directions: per vehicle, its sensors' directions.
            rng: the generator random nodes draw from (needed only when there are some).
        """
        draws = {}
        for name in self.random_nodes:
            assert rng is not None, "a network with random nodes needs a generator"
            draws[name] = rng.random(len(values))
        result = []
        for v, (vehicle_values, vehicle_dirs) in enumerate(zip(values, directions, strict=True)):
            drawn = {name: float(d[v]) for name, d in draws.items()}
            result.append(self._tick_vehicle(v, vehicle_values, vehicle_dirs, drawn))
        return result

    def _tick_vehicle(self, v: int, values, dirs, drawn) -> list[float]:
        out = self.outputs[v]
        for name, value, d in zip(self.sensors, values, dirs, strict=True):
            out[(name, "")] = (bounded_value(float(value)), (float(d[0]), float(d[1])))
        memory = self.turn_memory[v]
        state = self.state[v]
        for node in self.nodes:  # the start of the tick: a quiet random node may start a pulse
            if node[1] == "random" and state[node[0]] <= 0 and drawn[node[0]] < node[2].probability:
                state[node[0]] = float(node[2].hold)
        scratch = dict(memory)
        last_inputs = {}
        for _ in range(self.max_pulses):
            new = dict(out)
            changed = 0.0
            for node in self.nodes:
                inputs = self._gather(out, node[0], node[3])
                last_inputs[node[0]] = inputs
                results = self._node(node, inputs, memory, scratch, state)
                for port, (raw, d) in zip(node[4], results, strict=True):
                    value = (bounded_value(raw), d)
                    old = out.get((node[0], port), (0.0, (0.0, 0.0)))[0]
                    changed = max(changed, abs(value[0] - old))
                    new[(node[0], port)] = value
            out.clear()
            out.update(new)
            if changed <= SETTLED:
                break
        memory.update(scratch)
        for node in self.nodes:  # the end of the tick
            node_id, kind, params = node[0], node[1], node[2]
            if kind == "random":
                state[node_id] = max(state[node_id] - 1.0, 0.0)
            elif kind == "history" and node_id in last_inputs:
                signal = abs(last_inputs[node_id][0][0])
                sign = 1.0 if params.mode == "habit" else -1.0
                gain = state[node_id] + sign * params.rate * signal
                if signal == 0:
                    gain += params.recovery * (params.initial - gain)
                low, high = params.bounds
                state[node_id] = min(max(gain, low), high)
        sums = {name: 0.0 for name in self.effectors}
        for sn, sp, tn, _, scale, offset in self.wires:
            if tn in sums:
                sums[tn] += scale * out.get((sn, sp), (0.0, (0.0, 0.0)))[0] + offset
        return [bounded_value(sums[name]) for name in self.effectors]

    def _gather(self, out, name, ports):
        """Each input's summed value and its magnitude-weighted direction."""
        gathered = []
        for port in ports:
            total, dx, dy = 0.0, 0.0, 0.0
            for sn, sp, tn, tp, scale, offset in self.wires:
                if tn == name and tp == port:
                    value, (sx, sy) = out.get((sn, sp), (0.0, (0.0, 0.0)))
                    total += scale * value + offset
                    weight = abs(value) * abs(scale)
                    dx += weight * sx
                    dy += weight * sy
            norm = math.hypot(dx, dy)
            gathered.append(
                (bounded_value(total), (dx / norm, dy / norm) if norm > 0 else (0.0, 0.0))
            )
        return gathered

    def _node(self, node, inputs, memory, scratch, state=None):
        node_id, kind, params, _, outputs, _ = node
        if kind in ("and", "or", "not"):
            true = [x != 0 for x, _ in inputs]
            holds = {"and": all(true), "or": any(true), "not": not any(true)}[kind]
            return [(params.value if holds else 0.0, (0.0, 0.0))]
        if kind == "random":
            return [(params.magnitude if state[node_id] > 0 else 0.0, (0.0, 0.0))]
        if kind == "history":
            x, d = inputs[0]
            return [(state[node_id] * x, d)]
        if kind == "transfer":
            xs = [p[0] for p in params.points]
            ys = [p[1] for p in params.points]
            x, d = inputs[0]
            if x < xs[0]:
                y = ys[0]
            elif x >= xs[-1]:
                y = ys[-1]
            else:
                k = bisect.bisect_right(xs, x) - 1
                y = ys[k] + (ys[k + 1] - ys[k]) * (x - xs[k]) / (xs[k + 1] - xs[k])
            return [(y, d)]
        if kind == "arbitrate":
            ranked = params.priority or params.groups
            n = params.ports
            by_group = {g: inputs[i * n : (i + 1) * n] for i, g in enumerate(params.groups)}
            winner = next((g for g in ranked if any(x != 0 for x, _ in by_group[g])), None)
            if winner is None:
                return [(0.0, (0.0, 0.0))] * n
            results = []
            for i in range(n):
                total = 0.0
                for g in ranked[ranked.index(winner) :]:
                    total += (1.0 if g == winner else params.pass_through) * by_group[g][i][0]
                results.append((total, by_group[winner][i][1]))
            return results
        if kind in ("love", "hate", "avoid"):
            return self._steer(node_id, kind, params, inputs, outputs, memory, scratch)
        raise ValueError(f"the reference evaluator does not know {kind!r} nodes")

    def _steer(self, node_id, kind, params, inputs, outputs, memory, scratch):
        low, high = params.range
        strengths = []
        for x, _ in inputs:
            if kind == "avoid":
                counts = low <= x < high
                strengths.append(math.exp(params.steepness * (1 - x / high)) if counts else 0.0)
            else:
                strengths.append(abs(x) if low <= x <= high and x != 0 else 0.0)
        sx = sum(s * d[0] for s, (_, d) in zip(strengths, inputs, strict=True))
        sy = sum(s * d[1] for s, (_, d) in zip(strengths, inputs, strict=True))
        urgency = max(strengths) if kind == "avoid" else (1.0 if sum(strengths) > 0 else 0.0)
        if urgency <= 0 or math.hypot(sx, sy) == 0:
            scratch[node_id] = 0.0
            return [(0.0, d) for _, d in inputs]
        bearing = math.atan2(sy, sx)
        if kind != "love":  # half a circle round, kept within (-pi, pi]
            bearing = bearing - math.pi if bearing > 0 else bearing + math.pi
        previous = memory[node_id]
        threshold = math.radians(params.angular_threshold)
        if previous != 0 and abs(bearing) > math.pi - BEHIND:
            turn = previous
        elif threshold <= 0:
            turn = _sign(bearing)
        elif bearing > threshold:
            turn = 1.0
        elif bearing < -threshold:
            turn = -1.0
        else:
            turn = previous if previous != 0 else _sign(bearing)
        scratch[node_id] = turn
        results = []
        for port, (_, d) in zip(outputs, inputs, strict=True):
            forward, torque = self.output_push[(node_id, port)]
            value = params.forward_scale * _sign(forward) * (urgency if kind == "avoid" else 1.0)
            if turn * _sign(torque) > 0:
                value += params.revolute_scale * urgency
            results.append((value, d))
        return results
