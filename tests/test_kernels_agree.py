"""The compiled network kernel gives what the plain per-vehicle reference loop gives, on random
networks with every node type, with and without feedback, at 1, 2 and 8 pulses per tick."""

import numpy as np
import pytest

from benchmarks.reference import ReferenceEvaluator
from vehicles.network.evaluator import Controller, Evaluator
from vehicles.network.model import Network
from vehicles.network.nodes import NODE_TYPES

SENSORS = ("eye_l", "eye_r", "near", "far")
EFFECTORS = ("motor_l", "motor_r")
# Two rear motors: both push forward; the left one (at +y) turns the body right.
PUSH = np.array([[1.0, -6.0], [1.0, 6.0]])
VEHICLES = 6
TICKS = 25
AGREEMENT = 1e-9
ROUTING = ("arbitrate", "history")  # nodes that pass a steering signal on to the motors


def _params(kind, rng):
    """Random valid parameters of a node type, and its input and output port names."""
    if kind == "transfer":
        xs = np.sort(rng.uniform(-1, 2, rng.integers(1, 5)))
        ys = np.sort(rng.uniform(-2, 2, len(xs)))  # rising, so it may carry a steering signal
        params = {"points": [[float(x), float(y)] for x, y in zip(xs, ys, strict=True)]}
    elif kind in ("love", "hate"):
        low = float(rng.uniform(-0.5, 0.3))
        params = {
            "ports": int(rng.integers(1, 4)),
            "range": [low, float(low + rng.uniform(0.2, 2))],
            "forward_scale": float(rng.uniform(-1, 1)),
            "revolute_scale": float(rng.uniform(0, 2)),
            "angular_threshold": float(rng.choice([0.0, 5.0, 40.0])),
        }
    elif kind == "avoid":
        params = {
            "ports": int(rng.integers(1, 4)),
            "range": [0.0, float(rng.uniform(20, 80))],
            "forward_scale": float(rng.uniform(-1, 0.5)),
            "revolute_scale": float(rng.uniform(0, 2)),
            "steepness": float(rng.uniform(0.5, 6)),
        }
    elif kind == "arbitrate":
        groups = [f"g{i}" for i in range(int(rng.integers(1, 4)))]
        params = {
            "groups": groups,
            "ports": int(rng.integers(1, 3)),
            "priority": [str(g) for g in rng.permutation(groups)],
            "pass_through": float(rng.uniform(0, 1)),
        }
    elif kind in ("and", "or"):
        params = {"inputs": int(rng.integers(1, 4)), "value": float(rng.uniform(-2, 2))}
    elif kind == "not":
        params = {"value": float(rng.uniform(-2, 2))}
    elif kind == "random":
        params = {
            "probability": float(rng.uniform(0.1, 0.6)),
            "magnitude": float(rng.uniform(0.1, 2)),
            "hold": int(rng.integers(1, 4)),
        }
    else:  # history
        params = {
            "mode": str(rng.choice(["habit", "accommodation"])),
            "rate": float(rng.uniform(0, 0.3)),
            "recovery": float(rng.uniform(0, 0.5)),
            "initial": 1.0,
            "bounds": [0.0, 3.0],
        }
    node_type = NODE_TYPES[kind]
    parsed = node_type.parse(params)
    return params, node_type.inputs(parsed), node_type.outputs(parsed)


def random_network(seed, feedback):
    """Every node type once or twice, wired at random: each node input from a sensor or an
    earlier node (or, with ``feedback``, sometimes a later one, making cycles), each motor from
    a few outputs. Steering outputs go only to motors or to nodes that pass them on."""
    rng = np.random.default_rng(seed)
    kinds = list(NODE_TYPES) + [str(k) for k in rng.choice(list(NODE_TYPES), 4)]
    rng.shuffle(kinds)
    nodes, ports = [], []
    for i, kind in enumerate(kinds):
        params, ins, outs = _params(kind, rng)
        nodes.append({"id": f"n{i}", "type": kind, **params})
        ports.append((kind, ins, outs))
    steered = set()  # outputs that carry a steering signal (only routing nodes may take them)
    plain = [(name, -1) for name in SENSORS]  # (reference, index of the node it comes from)
    later = [  # outputs that never carry a steering signal, for feedback wires
        (f"n{i}.{port}", i)
        for i, (kind, _, outs) in enumerate(ports)
        if kind in ("and", "or", "not", "random", "transfer")
        for port in outs
    ]
    connections = []

    def wire(source, target, scale_low=-1.5):
        connections.append(
            {
                "from": source,
                "to": target,
                "scale": float(rng.uniform(scale_low, 1.5)),
                "offset": float(rng.choice([0.0, rng.uniform(-0.3, 0.3)])),
            }
        )

    for i, (kind, ins, outs) in enumerate(ports):
        for port in ins:
            if kind in ROUTING and steered and rng.random() < 0.5:
                wire(str(rng.choice(sorted(steered))), f"n{i}.{port}", scale_low=0.2)
                continue
            choices = [ref for ref, k in plain if k < i]
            if feedback and rng.random() < 0.4:  # from a later node: a loop back
                choices = [ref for ref, k in later if k > i] or choices
            wire(str(rng.choice(choices)), f"n{i}.{port}")
        refs = [f"n{i}.{port}" for port in outs]
        if kind in ("love", "hate", "avoid") or (
            kind in ROUTING
            and any(c["to"].startswith(f"n{i}.") for c in connections)
            and any(c["from"] in steered for c in connections if c["to"].startswith(f"n{i}."))
        ):
            steered.update(refs)
        else:
            plain.extend((ref, i) for ref in refs)
    for motor in EFFECTORS:
        for ref in rng.choice(sorted(steered | {r for r, _ in plain}), 3, replace=False):
            wire(str(ref), motor, scale_low=0.2 if ref in steered else -1.5)
    # steering nodes pair inputs and outputs: wire every port both ways
    wired = {c["from"] for c in connections}
    for i, (kind, _, outs) in enumerate(ports):
        if kind in ("love", "hate", "avoid"):
            for port in outs:
                if f"n{i}.{port}" not in wired:
                    wire(f"n{i}.{port}", str(rng.choice(EFFECTORS)), scale_low=0.2)
    return Network.model_validate({"nodes": nodes, "connections": connections})


def probe_evaluator(network, vehicles, max_pulses):
    """An evaluator of ``vehicles`` probes sharing ``network``, each with its own sensor and
    effector rows in the world's arrays."""
    s, e = len(SENSORS), len(EFFECTORS)
    controllers = [
        Controller(
            "probe",
            SENSORS,
            EFFECTORS,
            np.arange(v * s, (v + 1) * s),
            np.arange(v * e, (v + 1) * e),
            network,
            PUSH,
            "probe",
        )
        for v in range(vehicles)
    ]
    return Evaluator(controllers, NODE_TYPES, max_pulses)


def readings(rng, vehicles=VEHICLES):
    """Sensor values (intensities, and distances for the near and far sensors; some zero) and
    unit directions (some zero) for every vehicle: ``(V, S)`` and ``(V, S, 2)``."""
    values = rng.uniform(0, 1, (vehicles, len(SENSORS)))
    values[:, 2:] *= 100.0
    values[rng.random(values.shape) < 0.2] = 0.0
    angle = rng.uniform(-np.pi, np.pi, values.shape)
    directions = np.stack((np.cos(angle), np.sin(angle)), axis=2)
    directions[rng.random(values.shape) < 0.1] = 0.0
    return values, directions


@pytest.mark.slow
@pytest.mark.parametrize("max_pulses", [1, 2, 8])
@pytest.mark.parametrize("feedback", [False, True])
@pytest.mark.parametrize("seed", [1, 2, 3, 4])
def test_the_kernel_matches_the_reference_on_random_networks(seed, feedback, max_pulses):
    network = random_network(seed, feedback)
    e = len(EFFECTORS)
    evaluator = probe_evaluator(network, VEHICLES, max_pulses)
    reference = ReferenceEvaluator(network, SENSORS, EFFECTORS, PUSH, NODE_TYPES, max_pulses, 6)
    inputs = np.random.default_rng(seed + 100)
    kernel_rng, reference_rng = np.random.default_rng(seed), np.random.default_rng(seed)
    out = np.zeros(VEHICLES * e)
    worst, moved = 0.0, 0
    for _ in range(TICKS):
        values, directions = readings(inputs)
        evaluator.tick(values.reshape(-1), directions.reshape(-1, 2), out, kernel_rng)
        expected = np.array(reference.tick(values.tolist(), directions.tolist(), reference_rng))
        worst = max(worst, float(np.abs(out.reshape(VEHICLES, e) - expected).max()))
        moved += int(np.count_nonzero(expected))
    assert worst <= AGREEMENT
    assert moved > 0  # the comparison saw real signals
    # both drew the same numbers from their generators, in the same order
    assert kernel_rng.bit_generator.state == reference_rng.bit_generator.state


def test_every_node_type_is_in_the_random_networks():
    network = random_network(1, False)
    assert {n.type for n in network.nodes} == set(NODE_TYPES)


def test_feedback_networks_pulse_synchronously_and_others_settle_in_order():
    controllers = lambda net: [  # noqa: E731
        Controller("probe", SENSORS, EFFECTORS, np.arange(4), np.arange(2), net, PUSH, "probe")
    ]
    for seed in (1, 2, 3, 4):
        cyclic = Evaluator(controllers(random_network(seed, True)), NODE_TYPES, 8)
        acyclic = Evaluator(controllers(random_network(seed, False)), NODE_TYPES, 8)
        assert acyclic.groups[0].compiled.order is not None
        if cyclic.groups[0].compiled.order is None:
            return
    pytest.fail("no random network with feedback had a cycle")
