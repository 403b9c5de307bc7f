"""Ports and parts speak: a port of love, hate, avoid or arbitrate says on hover which side it
is and which motor it drives; a sensor's or effector's box opens its kind and fields, which
can be changed where the level allows (a refusal says why)."""

import pygame
import pytest
from frontend_util import click, frame, press

from tests.conftest import LEVELS
from vehicles.campaign.entries import load_campaign
from vehicles.commands import SetNetwork
from vehicles.frontend.app import App
from vehicles.frontend.editor.describe import Parts, port_text
from vehicles.frontend.editor.diagram import diagram
from vehicles.level.io import load_level
from vehicles.network.model import Network
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.ports import PortMap
from vehicles.resources import CAMPAIGN_FILE

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

ENTRIES = load_campaign(CAMPAIGN_FILE)
ARBITRATE = next(i for i, e in enumerate(ENTRIES) if e.key.endswith("06-arbitrate.toml"))
FRIEND_OR_FOOD = LEVELS / "campaign" / "07-friend-or-food.toml"


@pytest.fixture
def app():
    application = App((1280, 720))
    yield application
    application.screen.close()
    application.stop_background()


def boxes(editor):
    return {b.name: b for b in diagram(editor.ports(), editor.network())}


def hover(app, editor, name, side, k=0):
    """Move the pointer onto a port; what the editor says of it."""
    box = boxes(editor)[name]
    x, y = editor.to_screen(*(box.output_at(k) if side == "out" else box.input_at(k)))
    pos = (int(x), int(y))
    pygame.mouse.set_pos(pos)
    frame(app, pygame.event.Event(pygame.MOUSEMOTION, pos=pos, rel=(0, 0), buttons=(0, 0, 0)))
    return editor.hovered


def test_the_ports_of_an_arbitrated_network_say_their_side_group_and_motor(app):
    app.open_campaign(ARBITRATE)
    frame(app)
    screen = app.screen
    screen.loop.answer("look")
    vehicle = screen.play.vehicle_to_wire()
    screen.play.session.do(SetNetwork(vehicle, ENTRIES[ARBITRATE].solution, "blueprint"))
    screen.open_editor(vehicle)
    editor = screen.editor
    said = hover(app, editor, "love", "in", 0)
    assert said.startswith("love.in0: left input (from left_blue) = "), said
    assert hover(app, editor, "love", "in", 1).startswith("love.in1: right input (from right_blue)")
    assert hover(app, editor, "love", "out", 1).startswith("love.out1: drives right_motor = ")
    assert hover(app, editor, "avoid", "in", 0).startswith(
        "avoid.in0: left input (from left_range)"
    )
    assert hover(app, editor, "avoid", "out", 0).startswith("avoid.out0: drives left_motor")
    said = hover(app, editor, "arbitrate", "in", 0)
    start = "arbitrate.avoid0: left signal of avoid (priority 1 of 2), to out0 (from avoid.out0)"
    assert said.startswith(start), said
    said = hover(app, editor, "arbitrate", "in", 3)
    assert "right signal of seek (priority 2 of 2), to out1 (from love.out1)" in said, said
    assert hover(app, editor, "arbitrate", "out", 0).startswith("arbitrate.out0: drives left_motor")
    said = hover(app, editor, "left_range", "out")
    assert said.startswith("left_range: left distance sensor; feeds avoid.in0 = "), said
    assert hover(app, editor, "right_motor", "in").startswith(
        "right_motor: right motor, gain 50 (from arbitrate.out1)"
    )


def test_hate_and_an_unwired_node_say_what_their_ports_are_for():
    level = load_level(LEVELS / "sandbox.toml")
    blueprint = level.blueprints["coward"]
    network = blueprint.network
    assert any(n.type == "hate" for n in network.nodes)
    sensors = [s.name for s in blueprint.sensors]
    effectors = [e.name for e in blueprint.effectors]
    ports = PortMap(network, sensors, effectors, NODE_TYPES, pairs=False)
    parts = Parts(blueprint.sensors, blueprint.effectors)
    by_name = {b.name: b for b in diagram(ports, network)}
    said = port_text(by_name["hate"], "in", 0, 0.25, ports, network, parts)
    assert said == "hate.in0: left input (from left_eye) = 0.250"
    said = port_text(by_name["hate"], "out", 1, 0.5, ports, network, parts)
    assert said.startswith("hate.out1: drives ") and said.endswith(" = 0.500")
    lone = Network.model_validate({"nodes": [{"id": "love", "type": "love"}]})
    ports = PortMap(lone, sensors, effectors, NODE_TYPES, pairs=False)
    box = {b.name: b for b in diagram(ports, lone)}["love"]
    said = port_text(box, "in", 1, 0.0, ports, lone, parts)
    assert said == "love.in1: input 2 of 2, pairs with out1 (unwired) = 0.000"
    said = port_text(box, "out", 0, 0.0, ports, lone, parts)
    assert said == "love.out0: drives no motor yet (wire it to one) = 0.000"


def open_forager(app, level_path):
    app.open_level(level_path)
    frame(app)
    screen = app.screen
    screen.loop.answer("look")
    screen.open_editor(screen.play.vehicle_to_wire())
    return screen, screen.editor


def click_box(app, editor, name):
    rect = editor.view.box_rect(boxes(editor)[name])
    click(app, (rect.x + rect.width // 3, rect.y + rect.height // 2))


def test_level_7_s_sensors_open_to_show_their_filters_and_refuse_a_change_saying_why(app):
    _screen, editor = open_forager(app, FRIEND_OR_FOOD)
    click_box(app, editor, "left_b")
    assert editor.selection.names == {"left_b"}
    texts = editor.fields.texts()
    assert texts["filter.colour"] == "#30d050" and texts["filter.tolerance"] == "0.2"
    assert texts["range"] == "[0, 1200]" and texts["angle"] == "180"
    assert editor.fields.text == "left_b: quality sensor; read only in this level"
    editor.fields.entries["range"].set_text("[0, 600]")
    press(app, editor.fields.apply_button)
    assert editor.message.text == "Refused: the sensor 'left_b' may not be retuned here"
    spec = next(s for s in editor.world.by_name[editor.vehicle].sensors if s.name == "left_b")
    assert spec.range == (0.0, 1200.0)
    click_box(app, editor, "left_motor")
    assert editor.fields.texts()["gain"] == "50"


def test_a_part_the_level_lets_the_player_tune_is_changed_and_moving_it_is_refused(app, tmp_path):
    text = FRIEND_OR_FOOD.read_text() + 'tunable = ["left_b"]\n'
    path = tmp_path / "tunable.toml"
    path.write_text(text)
    screen, editor = open_forager(app, path)
    click_box(app, editor, "left_b")
    assert editor.fields.text == "left_b: quality sensor; here you may retune it, not move it"
    editor.fields.entries["range"].set_text("[0, 600]")
    press(app, editor.fields.apply_button)
    assert editor.message.text == "left_b: range set for every forager"
    spec = next(s for s in screen.world.by_name["forager"].sensors if s.name == "left_b")
    assert spec.range == (0.0, 600.0)
    assert editor.fields.texts()["range"] == "[0, 600]"
    editor.fields.entries["position"].set_text("[5, 5]")
    press(app, editor.fields.apply_button)
    assert editor.message.text == "Refused: the sensor 'left_b' may not be moved here"
