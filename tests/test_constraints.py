"""A level's rules, as the editor and ``run --solution`` apply them: pure checks with reasons."""

import pytest

from tests.conftest import LEVELS
from vehicles.level.constraints import check_network, check_part_edit, parts_used
from vehicles.level.io import load_level
from vehicles.network.model import Connection, Node

AVOID = load_level(LEVELS / "campaign" / "05-avoid.toml")
START = AVOID.blueprints["rover"].network


def test_the_starting_network_keeps_every_rule():
    assert check_network(AVOID, "rover", START) == []


def test_adding_an_allowed_node_within_budget_is_accepted():
    network = START.with_node(Node(id="avoid", type="avoid")).with_connection(
        Connection(source="left_range", target="avoid.in0")
    )
    assert check_network(AVOID, "rover", network) == []


def test_a_forbidden_node_type_is_refused_with_the_types_allowed():
    network = START.with_node(Node(id="fond", type="love"))
    [problem] = check_network(AVOID, "rover", network)
    assert problem.path == ("nodes", 1, "type")
    assert problem.message == (
        "node type 'love' is not allowed in this level; allowed: transfer, avoid"
    )


def test_going_over_the_parts_budget_is_refused_with_the_count():
    network = START
    for i in range(6):
        network = network.with_node(Node(id=f"t{i}", type="transfer"))
    assert parts_used(network) == 9
    [problem] = check_network(AVOID, "rover", network)
    assert problem.message == "9 parts (7 nodes + 2 connections) is over the level's budget of 8"


def test_a_fixed_node_can_be_neither_removed_changed_nor_unwired():
    [removed] = check_network(AVOID, "rover", START.without_node("cruise"))
    assert "fixed; keep it" in removed.message
    changed = START.with_params("cruise", points=[[0, 2]])
    assert "cannot change" in check_network(AVOID, "rover", changed)[0].message
    moved = START.with_node(START.node("cruise").model_copy(update={"at": (50.0, 60.0)}))
    assert check_network(AVOID, "rover", moved) == []  # where it is drawn is free
    level = load_level(LEVELS / "campaign" / "08-history.toml")
    start = level.blueprints["forager"].network
    i = next(i for i, c in enumerate(start.connections) if c.source == "food_left")
    [unwired] = check_network(level, "forager", start.without_connection(i))
    assert "keeps its input food_left -> love_food.in0" in unwired.message


def test_another_blueprint_may_not_be_rewired():
    level = load_level(LEVELS / "campaign" / "05-avoid.toml")
    assert check_network(level, "intruder", START)[0].message.startswith("only blueprint 'rover'")


@pytest.mark.parametrize(
    ("field", "value", "expected"),
    [
        ("position", (5.0, 5.0), "may not be moved"),
        ("orientation", 10.0, "may not be moved"),
        ("range", (0.0, 50.0), "may not be retuned"),
        ("name", "nose", "name cannot change"),
    ],
)
def test_a_sensor_edit_outside_the_rules_is_refused(field, value, expected):
    old = AVOID.blueprints["rover"].sensors[0]
    [problem] = check_part_edit(AVOID, "rover", old, old.model_copy(update={field: value}))
    assert problem.path == (field,) and expected in problem.message


def test_listed_parts_may_be_moved_or_retuned():
    rules = AVOID.constraints.model_copy(
        update={"movable": ("left_range",), "tunable": ("left_motor",)}
    )
    level = AVOID.model_copy(update={"constraints": rules})
    sensor = level.blueprints["rover"].sensors[0]
    motor = level.blueprints["rover"].effectors[0]
    assert (
        check_part_edit(level, "rover", sensor, sensor.model_copy(update={"orientation": 45.0}))
        == []
    )
    assert check_part_edit(level, "rover", motor, motor.model_copy(update={"gain": 70.0})) == []
    moved = motor.model_copy(update={"direction": 10.0})
    assert "may not be moved" in check_part_edit(level, "rover", motor, moved)[0].message


def test_a_level_without_constraints_allows_every_edit():
    level = load_level(LEVELS / "braitenberg-2b.toml")
    sensor = level.blueprints["braitenberg"].sensors[0]
    edited = sensor.model_copy(update={"range": (0.0, 10.0)})
    assert check_part_edit(level, "braitenberg", sensor, edited) == []
    network = level.blueprints["braitenberg"].network.with_node(Node(id="x", type="random"))
    assert check_network(level, "braitenberg", network) == []
