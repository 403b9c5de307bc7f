"""Rules that hold: wire bounds, kept nodes and node counts, each refused with its reason by
the pure checks, by ``run --solution`` (exit 2) and by the editor, and listed on the card."""

import subprocess
import sys

import pytest

from tests.conftest import LEVELS, ROOT
from vehicles.errors import InputError
from vehicles.level.constraints import check_finished, check_network, check_requirements
from vehicles.level.io import level_to_toml, load_level, parse_level
from vehicles.level.solution import load_solution
from vehicles.network.files import save_network
from vehicles.network.model import Connection, Node
from vehicles.play.puzzle import Puzzle

AVOID = load_level(LEVELS / "campaign" / "05-avoid.toml")
_LEVEL_8 = load_level(LEVELS / "campaign" / "08-history.toml")
# Level 8 under looser rules of its own (both love nodes fixed, nothing kept, wires free), so
# that each test adds the one rule it is about.
HISTORY = _LEVEL_8.model_copy(
    update={
        "constraints": _LEVEL_8.constraints.model_copy(
            update={"fixed": ("love_shiny", "love_food"), "keep": None, "wires": None}
        )
    }
)
CONSTANT = Connection(source="left_range", target="left_motor", scale=0, offset=1)


def with_rules(level, text):
    """The level with these lines added to its [constraints] table (checked as a file); a rule
    they set replaces the level's own (05-avoid has its own wire rule)."""
    fields = type(level.constraints).model_fields
    keys = {line.split("=")[0].strip() for line in text.splitlines() if "=" in line}
    own = {key: fields[key].default for key in keys if key in fields}
    level = level.model_copy(update={"constraints": level.constraints.model_copy(update=own)})
    source = level_to_toml(level)
    head, _, rest = source.partition("[constraints]\n")
    return parse_level(f"{head}[constraints]\n{text}\n{rest}", "<test>")


def messages(level, network, blueprint=None):
    blueprint = blueprint or next(iter(level.blueprints))
    return [p.message for p in check_network(level, blueprint, network)]


# -- wires ------------------------------------------------------------------------------------


def test_a_constant_wire_is_refused_where_wires_keep_their_scale_and_offset():
    level = with_rules(AVOID, "wires = { scale = 1, offset = 0 }")
    start = level.blueprints["rover"].network
    [scale, offset] = check_network(level, "rover", start.with_connection(CONSTANT))
    assert scale.path == ("connections", 2, "scale")
    assert scale.message == "the wire left_range -> left_motor has scale 0; wires here keep scale 1"
    assert offset.message == (
        "the wire left_range -> left_motor has offset 1; wires here keep offset 0"
    )
    plain = Connection(source="left_range", target="left_motor")
    assert check_network(level, "rover", start.with_connection(plain)) == []


def test_wire_bounds_let_through_what_lies_within_them_and_the_levels_own_wires():
    level = with_rules(AVOID, "wires = { scale = [-2, 2] }")
    start = level.blueprints["rover"].network
    inside = Connection(source="left_range", target="left_motor", scale=-1.5, offset=3)
    assert check_network(level, "rover", start.with_connection(inside)) == []
    outside = inside.model_copy(update={"scale": 2.5})
    [problem] = messages(level, start.with_connection(outside))
    assert problem.endswith("has scale 2.5; wires here keep scale between -2 and 2")


# -- kept nodes -------------------------------------------------------------------------------

KEEP_ARBITRATE = 'keep = { arbitrate = ["parameters", "outputs"] }'


def test_a_kept_nodes_parameters_cannot_change_so_the_priority_cannot_be_swapped():
    level = with_rules(HISTORY, KEEP_ARBITRATE)
    start = level.blueprints["forager"].network
    swapped = start.with_params("arbitrate", priority=["food", "shiny"])
    [problem] = check_network(level, "forager", swapped)
    assert problem.path == ("nodes", 2)
    assert problem.message == "the node 'arbitrate' is fixed; its type and parameters cannot change"
    assert check_network(HISTORY, "forager", swapped) == []  # without the rule: allowed


def test_a_kept_nodes_outputs_stay_exactly_as_given():
    level = with_rules(HISTORY, KEEP_ARBITRATE)
    start = level.blueprints["forager"].network
    i = next(i for i, c in enumerate(start.connections) if c.source == "arbitrate.out0")
    unwired = start.without_connection(i)
    assert messages(level, unwired) == [
        "the fixed node 'arbitrate' keeps its output arbitrate.out0 -> left_motor"
    ]
    extra = start.with_connection(Connection(source="arbitrate.out0", target="right_motor"))
    [problem] = check_network(level, "forager", extra)
    assert problem.path == ("connections", len(start.connections))
    assert problem.message == (
        "the fixed node 'arbitrate' keeps its outputs as given; the wire arbitrate.out0 ->"
        " right_motor is not one of them"
    )
    rescaled = start.without_connection(i).with_connection(
        Connection(source="arbitrate.out0", target="left_motor", scale=2)
    )
    assert (
        "arbitrate.out0 -> left_motor (scale 2) is not one of them" in messages(level, rescaled)[1]
    )


def test_a_kept_node_cannot_be_muted_nor_its_kept_wires():
    level = with_rules(HISTORY, KEEP_ARBITRATE)
    start = level.blueprints["forager"].network
    hushed = start.model_copy(
        update={
            "nodes": tuple(
                n.model_copy(update={"muted": True}) if n.id == "arbitrate" else n
                for n in start.nodes
            )
        }
    )
    assert messages(level, hushed) == [
        "the node 'arbitrate' is fixed; it cannot be muted or unmuted"
    ]
    i = next(i for i, c in enumerate(start.connections) if c.source == "arbitrate.out0")
    wires = list(start.connections)
    wires[i] = wires[i].model_copy(update={"muted": True})
    quiet = start.model_copy(update={"connections": tuple(wires)})
    assert any("keeps its output arbitrate.out0 -> left_motor" in m for m in messages(level, quiet))


def test_a_kept_node_without_aspects_stays_but_may_be_retuned_and_rewired():
    level = with_rules(HISTORY, "keep = { arbitrate = [] }")
    start = level.blueprints["forager"].network
    assert messages(level, start.with_params("arbitrate", pass_through=0.5)) == []
    assert messages(level, start.without_node("arbitrate")) == [
        "the node 'arbitrate' is fixed; keep it"
    ]


def test_a_fixed_node_takes_no_input_beyond_those_given():
    start = AVOID.blueprints["rover"].network
    fed = start.with_connection(Connection(source="left_range", target="cruise"))
    assert messages(AVOID, fed) == [
        "the fixed node 'cruise' keeps its inputs as given; the wire left_range -> cruise is not"
        " one of them"
    ]


KEEP_MOTORS = 'keep = { left_motor = ["inputs"], shiny_left = ["outputs"] }'


def test_a_kept_effector_takes_no_wire_beyond_those_given_and_loses_none():
    level = with_rules(HISTORY, KEEP_MOTORS)
    start = level.blueprints["forager"].network
    assert messages(level, start) == []
    raw = start.with_connection(Connection(source="food_left", target="left_motor"))
    assert messages(level, raw) == [
        "'left_motor' keeps its inputs as given; the wire food_left -> left_motor is not one"
        " of them"
    ]
    right = start.with_connection(Connection(source="food_left", target="right_motor"))
    assert messages(level, right) == []  # the other motor is not kept
    i = next(i for i, c in enumerate(start.connections) if c.target == "left_motor")
    cut = start.model_copy(
        update={"connections": start.connections[:i] + start.connections[i + 1 :]}
    )
    assert any(m.startswith("'left_motor' keeps its input ") for m in messages(level, cut))


def test_a_kept_sensor_feeds_only_what_it_fed():
    level = with_rules(HISTORY, KEEP_MOTORS)
    start = level.blueprints["forager"].network
    extra = start.with_connection(Connection(source="shiny_left", target="right_motor"))
    assert messages(level, extra) == [
        "'shiny_left' keeps its outputs as given; the wire shiny_left -> right_motor is not one"
        " of them"
    ]


@pytest.mark.parametrize(
    ("rules", "expected"),
    [
        (
            'keep = { left_motor = ["parameters"] }',
            "constraints.keep.left_motor: 'left_motor' is an effector: only its 'inputs' can be"
            " kept",
        ),
        (
            'keep = { shiny_left = ["inputs"] }',
            "constraints.keep.shiny_left: 'shiny_left' is a sensor: only its 'outputs' can be kept",
        ),
        (
            'keep = { nowhere = ["inputs"] }',
            "constraints.keep.nowhere: the starting network of 'forager' has no node 'nowhere'",
        ),
    ],
    ids=["effector-parameters", "sensor-inputs", "unknown"],
)
def test_a_level_keeping_what_a_part_cannot_keep_is_refused(rules, expected):
    with pytest.raises(InputError) as caught:
        with_rules(HISTORY, rules)
    assert expected in caught.value.render()


# -- counts -----------------------------------------------------------------------------------


def test_more_nodes_of_a_type_than_the_level_allows_are_refused():
    types = 'node_types = ["transfer", "hate", "avoid"]'  # hate, which 05-avoid leaves out
    rules = f"{types}\ncounts = {{ avoid = {{ at_most = 1 }}, hate = 0 }}"
    level = with_rules(AVOID, rules)
    start = level.blueprints["rover"].network
    one = start.with_node(Node(id="a1", type="avoid"))
    assert messages(level, one) == []
    two = one.with_node(Node(id="a2", type="avoid")).with_node(Node(id="h", type="hate"))
    assert messages(level, two) == [
        "2 avoid nodes is more than this level allows: at most 1",
        "1 hate node is more than this level allows: none",
    ]


def test_a_needed_node_is_asked_of_a_solution_but_not_of_a_network_being_built():
    level = with_rules(HISTORY, "counts = { history = 2 }")
    start = level.blueprints["forager"].network
    assert check_network(level, "forager", start) == []  # the editor lets the player build
    [problem] = check_requirements(level, start)
    assert problem.message == "this level needs exactly 2 history nodes; the network has none"
    one = start.with_node(Node(id="bored", type="history"))
    assert [p.message for p in check_finished(level, "forager", one)] == [
        "this level needs exactly 2 history nodes; the network has 1"
    ]
    three = one.with_node(Node(id="b2", type="history")).with_node(Node(id="b3", type="history"))
    assert [p.message for p in check_finished(level, "forager", three)] == [
        "3 history nodes is more than this level allows: at most 2"
    ]


# -- run --solution and the briefing card -----------------------------------------------------


def _files(level, network, tmp_path):
    """The level and the network as files, as a player or a solver would hand them over."""
    (tmp_path / "level.toml").write_text(level_to_toml(level))
    save_network(network, tmp_path / "solution.toml")
    return tmp_path / "level.toml", tmp_path / "solution.toml"


@pytest.mark.parametrize(
    ("level", "rules", "edit", "expected"),
    [
        (
            AVOID,
            "wires = { offset = 0 }",
            lambda n: n.with_connection(CONSTANT),
            "connections[2].offset: the wire left_range -> left_motor has offset 1; wires here"
            " keep offset 0",
        ),
        (
            HISTORY,
            KEEP_ARBITRATE,
            lambda n: n.with_params("arbitrate", priority=["food", "shiny"]),
            "nodes[2]: the node 'arbitrate' is fixed; its type and parameters cannot change",
        ),
        (
            AVOID,
            "counts = { avoid = { at_most = 1 } }",
            lambda n: n.with_node(Node(id="a1", type="avoid")).with_node(
                Node(id="a2", type="avoid")
            ),
            "nodes: 2 avoid nodes is more than this level allows: at most 1",
        ),
        (
            HISTORY,
            "counts = { history = 2 }",
            lambda n: n,
            "nodes: this level needs exactly 2 history nodes; the network has none",
        ),
        (
            HISTORY,
            'keep = { right_motor = ["inputs"] }',
            lambda n: n.with_connection(Connection(source="food_right", target="right_motor")),
            "connections[10]: 'right_motor' keeps its inputs as given; the wire food_right ->"
            " right_motor is not one of them",
        ),
    ],
    ids=["wires", "keep", "counts", "needs", "keep-effector"],
)
@pytest.mark.slow
def test_run_refuses_a_solution_breaking_a_rule_with_status_2_and_its_reason(
    level, rules, edit, expected, tmp_path
):
    ruled = with_rules(level, rules)
    network = edit(next(iter(ruled.blueprints.values())).network)
    level_file, solution = _files(ruled, network, tmp_path)
    with pytest.raises(InputError) as caught:
        load_solution(ruled, solution)
    assert caught.value.render() == f"{solution}: {expected}"
    out = subprocess.run(
        [sys.executable, "main.py", "run", str(level_file), "--solution", str(solution)],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert out.returncode == 2
    assert out.stderr.strip() == f"{solution}: {expected}"


def test_the_briefing_card_lists_every_rule():
    level = with_rules(
        HISTORY,
        KEEP_ARBITRATE
        + "\ncounts = { history = 2, love = { at_least = 2, at_most = 3 }, hate = 0 }"
        + "\nwires = { scale = [0.5, 2], offset = 0 }",
    )
    lines = Puzzle(level, "key").rules_lines()
    assert "arbitrate stays, with its parameters and outputs as given." in lines
    assert "Nodes of a type: exactly 2 history, 2 to 3 love, no hate." in lines
    assert "Wires you draw or change keep scale between 0.5 and 2 and offset 0." in lines
    kept = Puzzle(with_rules(HISTORY, KEEP_MOTORS), "key").rules_lines()
    assert "left_motor keeps its inputs as given." in kept
    assert "shiny_left keeps its outputs as given." in kept


# -- the editor -------------------------------------------------------------------------------


@pytest.fixture
def app(tmp_path, monkeypatch):
    from vehicles.campaign.progress import ProgressStore
    from vehicles.frontend.app import App

    monkeypatch.setenv("VEHICLES_DATA_DIR", str(tmp_path))
    application = App((1280, 720))
    application.progress = ProgressStore(tmp_path / "progress.json")
    yield application
    application.screen.close()
    application.stop_background()


def test_the_editor_refuses_an_edit_breaking_a_new_rule_and_says_why(app, tmp_path):
    from frontend_util import drag, frame, press

    from vehicles.frontend.editor.diagram import diagram

    level = with_rules(HISTORY, KEEP_ARBITRATE + "\nwires = { scale = 1 }")
    path = tmp_path / "kept.toml"
    path.write_text(level_to_toml(level))
    assert app.open_level(path)
    screen = app.screen
    frame(app)
    press(app, screen.loop.card.by_name["wire"])
    editor = screen.editor
    boxes = {b.name: b for b in diagram(editor.ports(), editor.network())}
    before = editor.network()
    drag(
        app,
        editor.to_screen(*boxes["arbitrate"].output_at(0)),
        editor.to_screen(*boxes["right_motor"].input_at(0)),
    )
    assert editor.network() == before
    assert "keeps its outputs as given; the wire arbitrate.out0 -> right_motor" in (
        editor.message.text
    )
    swapped = before.with_params("arbitrate", priority=["food", "shiny"])
    editor._replace(swapped, editor.scope)
    assert editor.network() == before
    assert "'arbitrate' is fixed; its type and parameters cannot change" in editor.message.text
    constant = before.with_connection(Connection(source="shiny_left", target="left_motor", scale=0))
    editor._replace(constant, editor.scope)
    assert editor.network() == before
    assert "has scale 0; wires here keep scale 1" in editor.message.text


def test_the_levels_own_wires_keep_their_values_but_a_copy_is_a_wire_drawn():
    rover = AVOID.blueprints["rover"]
    strong = rover.network.connections[0].model_copy(update={"scale": 3.0})  # cruise -> left_motor
    start = rover.network.without_connection(0).with_connection(strong)
    level = with_rules(
        AVOID.model_copy(
            update={"blueprints": {"rover": rover.model_copy(update={"network": start})}}
        ),
        "wires = { scale = [0, 2] }",
    )
    assert check_network(level, "rover", start) == []  # as the level gives it
    [problem] = messages(level, start.with_connection(strong))
    assert (
        problem
        == "the wire cruise -> left_motor has scale 3; wires here keep scale between 0 and 2"
    )
