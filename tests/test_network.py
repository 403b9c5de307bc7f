"""Connections, nodes and network timing (paper 2.3 and 3), and the shared evaluator."""

import numpy as np
import pytest

from tests.conftest import TWO_MOTORS, make_world, vehicle
from vehicles.errors import InputError
from vehicles.network.evaluator import Controller, Evaluator
from vehicles.network.model import Connection, Network, Node
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import NodeContext


def transfer(points, values):
    node_type = NODE_TYPES["transfer"]
    prepared = node_type.prepare(node_type.parse({"points": points}), NodeContext(np.zeros((1, 2))))
    x = np.asarray(values, dtype=float)[:, None]
    out, _ = node_type.pulse(prepared, x, np.zeros((len(x), 1, 2)), None)
    return out[:, 0]


def test_transfer_function_shapes_and_clamping():
    xs = [-1.0, 0.0, 0.25, 0.5, 1.0, 2.0]
    assert transfer([[0, 0], [1, 2]], xs) == pytest.approx([0, 0, 0.5, 1, 2, 2])
    # non-monotonic: up then down (a band-pass)
    assert transfer([[0, 0], [0.5, 1], [1, 0]], xs) == pytest.approx([0, 0, 0.5, 1, 0, 0])
    # a constant keeps a motor running whatever arrives
    assert transfer([[0, 0.7]], xs) == pytest.approx([0.7] * 6)
    # a steep step is a threshold
    assert transfer([[0.49, 0], [0.51, 1]], [0.2, 0.8]) == pytest.approx([0, 1])


def test_transfer_points_must_not_decrease_and_step_at_most_once_per_x():
    with pytest.raises(Exception, match="x must not decrease"):
        NODE_TYPES["transfer"].parse({"points": [[1, 0], [0, 1]]})
    with pytest.raises(Exception, match="at most two points may share an x"):
        NODE_TYPES["transfer"].parse({"points": [[0, 0], [0, 1], [0, 2]]})
    NODE_TYPES["transfer"].parse({"points": [[0, 0], [0, 1]]})  # one vertical step


def evaluator(network, sensors=("a", "b"), effectors=("m",), copies=1, max_pulses=8):
    s, e = len(sensors), len(effectors)
    controllers = [
        Controller(
            "bp",
            tuple(sensors),
            tuple(effectors),
            np.arange(i * s, (i + 1) * s),
            np.arange(i * e, (i + 1) * e),
            network,
        )
        for i in range(copies)
    ]
    return Evaluator(controllers, NODE_TYPES, max_pulses)


def tick(ev, values):
    values = np.asarray(values, dtype=float)
    out = np.zeros(sum(len(c.effectors) for c in ev.controllers))
    ev.tick(values, np.zeros((len(values), 2)), out, np.random.default_rng(0))
    return out


def identity(node_id):
    return Node(id=node_id, type="transfer", params={"points": [[-100, -100], [100, 100]]})


def test_connections_scale_offset_fan_in_and_fan_out():
    net = Network(
        nodes=(identity("n"),),
        connections=(
            Connection(source="a", target="n", scale=2.0, offset=1.0),
            Connection(source="b", target="n", scale=-1.0),
            Connection(source="n", target="m", scale=0.5),
            Connection(source="n", target="m", scale=0.25, offset=3.0),
        ),
    )
    ev = evaluator(net)
    # n = 2a + 1 - b = 2*3 + 1 - 4 = 3; m = 0.5 n + 0.25 n + 3 = 5.25
    assert tick(ev, [3.0, 4.0]) == pytest.approx([5.25])


def chain():
    return Network(
        nodes=(identity("n1"), identity("n2")),
        connections=(
            Connection(source="a", target="n1"),
            Connection(source="n1", target="n2"),
            Connection(source="n2", target="m"),
        ),
    )


def test_one_pulse_per_tick_takes_two_ticks_through_two_nodes():
    ev = evaluator(chain(), max_pulses=1)
    assert tick(ev, [1.0, 0.0]) == pytest.approx([0.0])
    assert tick(ev, [1.0, 0.0]) == pytest.approx([1.0])


def test_pulsing_until_settled_reaches_the_effector_in_one_tick():
    ev = evaluator(chain(), max_pulses=8)
    assert tick(ev, [1.0, 0.0]) == pytest.approx([1.0])
    assert ev.groups[0].pulses == 3  # two to propagate, one to see nothing change


def test_cycles_never_hang_and_stop_at_the_pulse_limit():
    # an inverter feeding itself oscillates 0, 1, 0, 1, ... and never settles
    inverter = Node(id="inv", type="transfer", params={"points": [[0, 1], [0.5, 0]]})
    net = Network(
        nodes=(inverter,),
        connections=(Connection(source="inv", target="inv"), Connection(source="inv", target="m")),
    )
    ev = evaluator(net, max_pulses=5)
    first = tick(ev, [0.0, 0.0])
    assert ev.groups[0].pulses == 5
    assert first == pytest.approx([1.0])  # five flips from 0
    assert tick(ev, [0.0, 0.0]) == pytest.approx([0.0])


def test_vehicles_sharing_a_network_are_evaluated_as_one_group_row_by_row():
    net = Network(
        nodes=(Node(id="f", type="transfer", params={"points": [[0, 0], [0.5, 1], [1, 0]]}),),
        connections=(
            Connection(source="a", target="f"),
            Connection(source="b", target="f", scale=0.5),
            Connection(source="f", target="m", scale=3.0, offset=-1.0),
        ),
    )
    rng = np.random.default_rng(3)
    values = rng.uniform(0, 1, size=(40, 2))
    together = evaluator(net, copies=40)
    assert len(together.groups) == 1
    batched = tick(together, values.ravel())
    for i, row in enumerate(values):
        alone = tick(evaluator(net), row)
        assert batched[i] == pytest.approx(alone[0])


def test_network_data_is_copied_compared_and_serialised():
    net = chain()
    again = Network.model_validate(net.model_dump(by_alias=True))
    assert again == net
    edited = net.with_params("n1", points=[[0, 0], [1, 5]])
    assert edited != net and net.node("n1").params["points"] == [[-100, -100], [100, 100]]
    smaller = net.without_node("n2")
    assert [n.id for n in smaller.nodes] == ["n1"]
    assert [(c.source, c.target) for c in smaller.connections] == [("a", "n1")]


SEEKER = {
    "shape": {"circle": 10},
    "sensors": [{"name": "eye", "kind": "proximity", "range": [0, 2000]}],
    "effectors": TWO_MOTORS,
    "network": {
        "nodes": [{"id": "go", "type": "transfer", "points": [[0, 50]]}],
        "connections": [{"from": "go", "to": "left_motor"}, {"from": "go", "to": "right_motor"}],
    },
}


def two_vehicles():
    return make_world(
        blueprints={"seeker": SEEKER},
        vehicles=[vehicle("v1", "seeker", (200, 200)), vehicle("v2", "seeker", (200, 600))],
    )


def spin(world, name):
    """A network that drives only the left motor: the vehicle turns right."""
    net = world.network_of(name)
    return net.without_connection(1)


def test_rewiring_a_running_world_takes_effect_on_the_next_tick():
    world = two_vehicles()
    world.step(10)
    space = world.space
    world.set_network("v1", spin(world, "v1"))
    world.step()
    assert world.space is space  # nothing rebuilt
    assert world.effector_values("v1") == {"left_motor": 50.0, "right_motor": 0.0}
    spin_rate = world.bodies.angular_velocity[world.by_name["v1"].body_index]
    assert spin_rate == pytest.approx(-7 * 50 / 50)  # tau = p x F = -7 * 50, I = m r^2 / 2
    assert world.effector_values("v2") == {"left_motor": 50.0, "right_motor": 50.0}


def test_a_blueprint_edit_reaches_every_vehicle_sharing_it():
    world = two_vehicles()
    world.set_network("v1", spin(world, "v1"), scope="blueprint")
    world.step()
    for name in ("v1", "v2"):
        assert world.effector_values(name)["right_motor"] == 0.0
    assert len(world.evaluator.groups) == 1


def test_a_private_copy_splits_the_group_and_keeps_signals():
    world = two_vehicles()
    world.step(3)
    world.set_network("v2", world.network_of("v2").model_copy())
    assert len(world.evaluator.groups) == 2
    group, row = world.evaluator.group_of(world.by_name["v2"].controller)
    assert group.outputs[row].tolist() == pytest.approx([world.sensor_values("v2")["eye"], 50.0])


def test_a_rewire_the_blueprint_cannot_take_is_refused_and_changes_nothing():
    world = two_vehicles()
    old = world.network_of("v1")
    bad = old.with_connection(Connection(source="go", target="eye"))
    with pytest.raises(InputError, match="sensors have no inputs"):
        world.set_network("v1", bad)
    assert world.network_of("v1") is old
    world.step()
    assert world.effector_values("v1")["right_motor"] == 50.0


def chain_world(ticks_per_step, max_pulses=1):
    blueprint = {
        "shape": {"circle": 10},
        "sensors": [{"name": "eye", "kind": "proximity", "range": [0, 2000]}],
        "effectors": TWO_MOTORS,
        "network": {
            "nodes": [
                {"id": "n1", "type": "transfer", "points": [[0, 10], [1, 10]]},
                {"id": "n2", "type": "transfer", "points": [[0, 0], [100, 100]]},
            ],
            "connections": [
                {"from": "eye", "to": "n1"},
                {"from": "n1", "to": "n2"},
                {"from": "n2", "to": "left_motor"},
            ],
        },
    }
    return make_world(
        world={"ticks_per_step": ticks_per_step, "max_pulses": max_pulses},
        blueprints={"bp": blueprint},
        vehicles=[vehicle("v", "bp", (500, 500))],
    )


def test_a_motion_step_runs_the_level_s_number_of_network_ticks():
    one = chain_world(ticks_per_step=1)
    one.step()
    assert one.effector_values("v")["left_motor"] == 0.0  # one tick: still in n2's input
    one.step()
    assert one.effector_values("v")["left_motor"] == 10.0
    two = chain_world(ticks_per_step=2)
    two.step()
    assert two.effector_values("v")["left_motor"] == 10.0  # two ticks in the first step
