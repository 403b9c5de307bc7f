"""What a network tunes away from the screen: the values a player must be told."""

from tests.conftest import LEVELS
from vehicles.level.io import load_level
from vehicles.level.tuning import changed_parameters, named_in, unnamed_changes
from vehicles.network.model import Connection, Node

AVOID = load_level(LEVELS / "campaign" / "05-avoid.toml")
START = AVOID.blueprints["rover"].network


def test_the_starting_network_and_written_out_defaults_change_nothing():
    assert changed_parameters(AVOID, START) == []
    spelled = START.with_node(
        Node(id="avoid", type="avoid", params={"ports": 2, "range": [0, 100], "steepness": 2})
    )
    assert changed_parameters(AVOID, spelled) == []


def test_a_new_nodes_parameters_are_changes_from_its_types_defaults():
    network = START.with_node(
        Node(id="avoid", type="avoid", params={"range": [0, 80], "revolute_scale": 1.5})
    )
    changes = changed_parameters(AVOID, network)
    assert [(c.path, c.part, c.name) for c in changes] == [
        (("nodes", 1, "range"), "avoid", "range"),
        (("nodes", 1, "revolute_scale"), "avoid", "revolute_scale"),
    ]
    assert changes[0].value == [0.0, 80.0] and changes[0].baseline == [0.0, 100.0]


def test_a_starting_nodes_parameters_are_changes_from_the_start():
    changed = START.with_params("cruise", points=[[0, 2]])
    [change] = changed_parameters(AVOID, changed)
    assert (change.part, change.name, change.baseline) == ("cruise", "points", [[0.0, 1.0]])


def test_a_wires_scale_and_offset_are_changes_from_a_plain_wire():
    network = START.with_connection(
        Connection(source="left_range", target="left_motor", scale=0, offset=1)
    )
    changes = changed_parameters(AVOID, network)
    assert [(c.path, c.part, c.name, c.value) for c in changes] == [
        (("connections", 2, "scale"), "left_range -> left_motor", "scale", 0),
        (("connections", 2, "offset"), "left_range -> left_motor", "offset", 1),
    ]


def test_a_change_is_named_by_its_name_as_written_or_in_words():
    assert named_in("Set the pass_through.", "pass_through")
    assert named_in("let some of it pass through", "pass_through")
    assert named_in("An avoid Range near 40", "range")
    assert not named_in("arrange the nodes", "range")
    assert not named_in("the forward scale", "revolute_scale")


def test_only_changes_the_levels_words_do_not_name_are_unnamed():
    assert "range [0, 80]" in AVOID.hint
    network = START.with_node(
        Node(id="avoid", type="avoid", params={"range": [0, 80], "revolute_scale": 1.5})
    )
    [unnamed] = unnamed_changes(AVOID, network)
    assert unnamed.name == "revolute_scale"
