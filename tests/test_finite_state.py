"""The finite-state rule: feedback and extreme accepted values never make state NaN or infinite."""

import re

import numpy as np
import pytest
from pydantic import ValidationError

from benchmarks.health import non_finite, outside
from benchmarks.reference import ReferenceEvaluator
from tests.conftest import make_world, vehicle
from vehicles.level.schema import BlueprintSpec, EffectorSpec
from vehicles.network.evaluator import Evaluator
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.signals import SIGNAL_LIMIT
from vehicles.schema_types import rgb_colour

EYE = {"name": "eye", "kind": "proximity", "range": [0, 1000]}
MOTOR = {"name": "motor", "position": [-5, 0], "direction": 0, "gain": 1e9, "limit": 1e9}
PAINT = {"name": "paint", "kind": "colour", "gain": 1e9, "colours": ["#000000", "#ffffff"]}


def feedback_world(network, effectors=(MOTOR, PAINT), **world):
    blueprint = {
        "shape": {"circle": 10},
        "mass": 1e-9,
        "sensors": [EYE],
        "effectors": list(effectors),
        "network": network,
    }
    return make_world(
        world={"max_speed": 100, "max_pulses": 64, **world},
        obstacles=[{"name": "rock", "shape": {"box": [40, 40]}, "position": [700, 500]}],
        blueprints={"b": blueprint},
        vehicles=[vehicle("v1", "b", (300, 500)), vehicle("v2", "b", (500, 300), 90)],
    )


HISTORY_LOOP = {
    "nodes": [{"id": "h", "type": "history", "mode": "habit", "rate": 1, "bounds": [0, 1e9]}],
    "connections": [
        {"from": "eye", "to": "h"},
        {"from": "h", "to": "h", "scale": 2},  # feedback: doubles (times the gain) every pulse
        {"from": "h", "to": "motor"},
        {"from": "h", "to": "paint", "scale": -1e9, "offset": 1e9},
    ],
}


@pytest.mark.parametrize("dynamics", ["first_order", "newtonian"])
def test_a_history_node_fed_back_with_scale_2_saturates_instead_of_overflowing(dynamics):
    world = feedback_world(HISTORY_LOOP, dynamics=dynamics)
    for _ in range(300):
        world.step()
        assert non_finite(world) == []
    group = world.evaluator.groups[0]
    assert np.max(np.abs(group.outputs)) == SIGNAL_LIMIT  # it hit the bound and stayed there
    assert np.max(np.abs(world.effectors.values[world.effectors.motor])) <= 1e9
    speeds = np.hypot(world.bodies.velocity[:, 0], world.bodies.velocity[:, 1])
    assert np.all(speeds <= 100 + 1e-6)
    assert outside(world) == 0
    for obj in world.moving:
        assert len(obj.colour) == 7 and obj.colour.startswith("#")


def test_extreme_wire_scales_and_offsets_stay_finite():
    network = {
        "nodes": [
            {"id": "a", "type": "transfer", "points": [[-1e9, -1e9], [1e9, 1e9]]},
            {"id": "n", "type": "not", "value": 1e9},
        ],
        "connections": [
            {"from": "eye", "to": "a", "scale": 1e9, "offset": -1e9},
            {"from": "a", "to": "a", "scale": -1e9},
            {"from": "a", "to": "n", "scale": 1e9},
            {"from": "n", "to": "a", "scale": 1e9},
            {"from": "a", "to": "motor", "scale": 1e9},
            {"from": "n", "to": "paint", "scale": -1e9},
        ],
    }
    world = feedback_world(network)
    world.step(200)
    assert non_finite(world) == []


def test_the_reference_loop_applies_the_same_clamp_to_a_feedback_loop():
    network = {
        "nodes": [{"id": "arb", "type": "arbitrate", "ports": 1}],
        "connections": [
            {"from": "eye", "to": "arb.seek0"},
            {"from": "arb.out0", "to": "arb.seek0", "scale": 2},
            {"from": "arb.out0", "to": "motor", "scale": 3},
        ],
    }
    world = feedback_world(network, effectors=(MOTOR,), max_pulses=40)
    controllers = world.evaluator.controllers
    shared = Evaluator(controllers, NODE_TYPES, 40)
    reference = ReferenceEvaluator.for_controllers(controllers, NODE_TYPES, 40)
    sensors = np.array([c.sensor_index for c in controllers])
    effectors = np.array([c.effector_index for c in controllers])
    out = np.zeros(world.effectors.count)
    for reading in (0.5, 0.25, 0.0):
        values = np.full(world.sensors.count, reading)
        directions = np.zeros((world.sensors.count, 2))
        shared.tick(values, directions, out, np.random.default_rng(0))
        expected = reference.tick(values[sensors].tolist(), directions[sensors].tolist())
        assert out[effectors] == pytest.approx(np.array(expected))
    # 40 doublings of 0.5 pass the bound: both clamp the output, then the motor's wire sum
    assert out[effectors][0, 0] == SIGNAL_LIMIT


def test_a_colour_from_any_float_is_a_colour():
    assert rgb_colour((float("nan"), float("inf"), -float("inf"))) == "#00ff00"
    assert rgb_colour((0.5, 2.0, -1.0)) == "#80ff00"


@pytest.mark.parametrize(
    "spec, field, value, message",
    [
        (EffectorSpec, "limit", 1e300, "size at most 1e+09"),
        (EffectorSpec, "gain", -1e12, "size at most 1e+09"),
        (BlueprintSpec, "mass", 1e-300, "at least 1e-09"),
    ],
)
def test_values_typed_in_the_game_are_held_to_the_file_limits(spec, field, value, message):
    base = {"name": "m"} if spec is EffectorSpec else {"shape": {"circle": 5}}
    with pytest.raises(ValidationError, match=re.escape(message)):
        spec.model_validate({**base, field: value})
