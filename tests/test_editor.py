"""The network editor overlay, driven headless with real pygame events."""

import math
import os
import signal
import subprocess
import sys

import pygame
import pytest

from tests.conftest import LEVELS, ROOT
from tests.frontend_util import click, drag, frame, key, press, type_into
from vehicles.autosave import Autosaves
from vehicles.campaign.entries import load_campaign
from vehicles.frontend.editor.diagram import BOX_WIDTH, diagram
from vehicles.frontend.editor.toolbar import LOCKED
from vehicles.network.files import save_network
from vehicles.resources import CAMPAIGN_FILE

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

LEVEL = LEVELS / "braitenberg-2a.toml"
SPRINGY = next(i for i, e in enumerate(load_campaign(CAMPAIGN_FILE)) if "springy" in e.key)


def open_editor(app):
    app.open_level(LEVEL)
    screen = app.screen
    where = screen.camera.point_to_screen(screen.world.pose("vehicle")[0])
    click(app, where)
    key(app, pygame.K_n, "n")
    assert screen.editor is not None
    return screen, screen.editor


def boxes(editor):
    return {b.name: b for b in diagram(editor.ports(), editor.network())}


def port(editor, name, side, k=0):
    box = boxes(editor)[name]
    return editor.to_screen(*(box.output_at(k) if side == "out" else box.input_at(k)))


def centre(editor, name):
    box = boxes(editor)[name]
    return editor.to_screen(box.x + 40, box.y + 10)


def wire_up_love(app, editor):
    """Replace the fear wiring with a love node, by mouse and keys."""
    for node in ("left_wire", "right_wire"):
        click(app, centre(editor, node))
        key(app, pygame.K_DELETE)
    love_button = next(b for b, t in editor.toolbar.palette.items() if t == "love")
    press(app, love_button)
    assert any(n.type == "love" for n in editor.network().nodes)
    love = next(n.id for n in editor.network().nodes if n.type == "love")
    for source, target, k in (("left_eye", love, 0), ("right_eye", love, 1)):
        drag(app, port(editor, source, "out"), port(editor, target, "in", k))
    for k, motor in ((0, "left_motor"), (1, "right_motor")):
        drag(app, port(editor, love, "out", k), port(editor, motor, "in"))
    return love


def test_n_or_a_double_click_opens_the_editor_and_a_lone_n_asks_for_a_vehicle(app):
    app.open_level(LEVELS / "paper-attraction.toml")  # several vehicles: which one?
    key(app, pygame.K_n, "n")
    assert app.screen.editor is None
    assert "Make a vehicle active" in app.screen.control.message.text
    app.open_level(LEVEL)
    screen = app.screen
    where = screen.camera.point_to_screen(screen.world.pose("vehicle")[0])
    click(app, where)
    click(app, where)
    assert screen.editor is not None and screen.editor.vehicle == "vehicle"
    key(app, pygame.K_ESCAPE)
    assert screen.editor is None


def test_wiring_a_love_node_by_mouse_changes_the_vehicle_s_path(app):
    screen, editor = open_editor(app)
    love = wire_up_love(app, editor)
    wires = {(c.source, c.target) for c in editor.network().connections}
    assert wires == {
        ("left_eye", f"{love}.in0"),
        ("right_eye", f"{love}.in1"),
        (f"{love}.out0", "left_motor"),
        (f"{love}.out1", "right_motor"),
    }
    light = screen.world.level.regions[0].position
    start = math.dist(screen.world.pose("vehicle")[0], light)
    screen.clock.paused = False
    for _ in range(240):
        frame(app)
    assert math.dist(screen.world.pose("vehicle")[0], light) < start - 150  # it goes to the light


def test_undo_restores_the_network_exactly_and_redo_brings_the_edit_back(app):
    screen, editor = open_editor(app)
    original = editor.network()
    wire_up_love(app, editor)
    edited = editor.network()
    for _ in range(len(screen.play.session.done)):
        key(app, pygame.K_z, "z", mod=pygame.KMOD_CTRL)
    assert editor.network() == original
    assert editor.network().model_dump() == original.model_dump()
    for _ in range(len(screen.play.session.undone)):
        key(app, pygame.K_y, "y", mod=pygame.KMOD_CTRL)
    assert editor.network() == edited


def test_a_refused_connection_is_shown_and_leaves_the_network_unchanged(app):
    _screen, editor = open_editor(app)
    before = editor.network()
    drag(app, port(editor, "left_wire", "out"), centre(editor, "left_eye"))
    assert "sensors have no inputs" in editor.message.text
    drag(app, port(editor, "left_wire", "out"), port(editor, "right_wire", "out"))
    assert "Refused" in editor.message.text
    assert editor.network() is before


def test_a_selected_wire_gets_a_new_scale_and_offset(app):
    _screen, editor = open_editor(app)
    a, b = port(editor, "left_eye", "out"), port(editor, "left_wire", "in")
    click(app, ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2))
    assert editor.selection.wire == 0
    editor.fields.entries["scale"].set_text("2.5")
    editor.fields.entries["offset"].set_text("abc")
    press(app, editor.fields.apply_button)
    assert "Refused" in editor.message.text
    editor.fields.entries["offset"].set_text("-0.5")
    press(app, editor.fields.apply_button)
    wire = editor.network().connections[0]
    assert (wire.scale, wire.offset) == (2.5, -0.5)
    assert "Wire set" in editor.message.text
    type_into(app, editor.fields.entries["scale"], "3")  # Enter applies too
    assert editor.network().connections[0].scale == 3


def test_nodes_added_one_after_another_do_not_hide_each_other(app):
    _screen, editor = open_editor(app)
    button = next(b for b, t in editor.toolbar.palette.items() if t == "transfer")
    for _ in range(3):
        press(app, button)
    added = [b for b in boxes(editor).values() if b.name.startswith("transfer")]
    assert len(added) == 3
    for a in added:
        for b in added:
            if a is not b:
                apart = (
                    abs(a.x - b.x) >= BOX_WIDTH or a.y + a.height <= b.y or b.y + b.height <= a.y
                )
                assert apart, (a, b)
    key(app, pygame.K_z, "z", mod=pygame.KMOD_CTRL)
    assert editor.message.text == "Undone: add a node (vehicle)"  # in words, not class names


def test_the_transfer_graph_adds_and_removes_points(app):
    _screen, editor = open_editor(app)
    click(app, centre(editor, "left_wire"))
    frame(app)
    graph = editor.graph
    assert graph is not None
    click(app, graph.to_screen(0.5, 0.9))
    points = editor.network().node("left_wire").params["points"]
    assert len(points) == 3 and points[1][0] == pytest.approx(0.5, abs=0.02)
    frame(app)
    click(app, editor.graph.to_screen(*points[1]), button=3)
    assert len(editor.network().node("left_wire").params["points"]) == 2


def test_copy_and_paste_nodes_with_their_inner_wires(app):
    _screen, editor = open_editor(app)
    click(app, centre(editor, "left_wire"))
    key(app, pygame.K_c, "c", mod=pygame.KMOD_CTRL)
    key(app, pygame.K_v, "v", mod=pygame.KMOD_CTRL)
    assert [n.id for n in editor.network().nodes][-1] == "transfer1"


def test_edits_for_the_whole_blueprint_and_forks(app):
    app.open_level(LEVELS / "paper-path-finding.toml")
    screen = app.screen
    screen.open_editor("seeker1")
    editor = screen.editor
    press(app, editor.toolbar.scope_button)
    assert editor.scope == "blueprint" and "whole blueprint" in editor.toolbar.scope_button.text
    click(app, centre(editor, "avoid"))
    key(app, pygame.K_DELETE)
    w = screen.world
    assert w.sharing("seeker") == ["seeker1", "seeker2", "seeker3"]
    assert "avoid" not in [n.id for n in w.network_of("seeker3").nodes]
    press(app, editor.toolbar.fork)
    assert w.network_key_of("seeker1") == "seeker1" and w.sharing("seeker") == [
        "seeker2",
        "seeker3",
    ]
    assert w.network_of("seeker1") == w.network_of("seeker3")  # a copy, until edited


def test_a_network_file_saves_and_a_bad_one_is_refused_keeping_the_network(app, tmp_path):
    _screen, editor = open_editor(app)
    path = tmp_path / "net.toml"
    editor.toolbar.path.set_text(str(path))
    press(app, editor.toolbar.save_button)
    assert path.exists() and "Saved" in editor.message.text
    path.write_text(path.read_text().replace('"left_motor"', '"left_eye"'))
    before = editor.network()
    press(app, editor.toolbar.load_button)
    assert "Refused" in editor.message.text and str(path) in editor.message.text
    assert editor.network() is before


KILLED_AFTER_EDIT = """
import os, signal, sys
sys.path.insert(0, {root!r})
os.environ["SDL_VIDEODRIVER"] = "dummy"
from vehicles.frontend.app import App
from vehicles.network.edits import AddNode
app = App((1280, 720), preparing=lambda: None)  # compiles here if it must, before the level
app.open_level({level!r})
screen = app.screen
screen.open_editor("vehicle")
screen.editor.apply(AddNode("hate", id="afraid"))
os.kill(os.getpid(), signal.SIGKILL)
"""


def test_work_survives_the_game_being_killed_and_is_offered_back(app, tmp_path):
    env = {**os.environ, "VEHICLES_DATA_DIR": str(tmp_path / "data")}
    script = KILLED_AFTER_EDIT.format(root=str(ROOT), level=str(LEVEL))
    out = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True)
    assert out.returncode == -signal.SIGKILL
    app.open_level(LEVEL)
    screen = app.screen
    assert screen.questions.restore_work is not None
    press(app, screen.questions.restore_work.confirm_button)
    assert "afraid" in [n.id for n in screen.world.network_of("vehicle").nodes]


def test_a_corrupt_autosave_is_reported_and_set_aside(app, tmp_path):
    saves = Autosaves()
    path = saves.path_for(str(LEVEL))
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("this is not a level [[[")
    app.open_level(LEVEL)
    screen = app.screen
    assert screen.questions.restore_work is None
    assert "set aside" in screen.control.message.text
    assert not path.exists() and path.with_name(path.name + ".corrupt").exists()


def test_the_diagram_and_the_transfer_graph_zoom_and_pan(app):
    screen, editor = open_editor(app)
    camera = screen.camera.centre
    key(app, pygame.K_RIGHT)
    assert editor.view.pan[0] > -40 and screen.camera.centre == camera  # the diagram, not the world
    click(app, centre(editor, "left_wire"))
    frame(app)
    graph = editor.graph
    before = graph.to_graph(graph.rect.center)
    span = graph._view[1] - graph._view[0]
    pygame.mouse.set_pos(graph.rect.center)
    frame(
        app,
        pygame.event.Event(
            pygame.MOUSEWHEEL, x=0, y=2, precise_x=0.0, precise_y=2.0, flipped=False
        ),
    )
    assert graph._view[1] - graph._view[0] < span
    assert graph.to_graph(graph.rect.center) == pytest.approx(before)
    drag(app, graph.rect.center, (graph.rect.centerx + 30, graph.rect.centery), button=2)
    assert graph.to_graph(graph.rect.center)[0] < before[0]


def test_a_fork_and_a_loaded_file_are_undone_like_any_edit(app, tmp_path):
    app.open_level(LEVELS / "paper-path-finding.toml")
    screen = app.screen
    screen.open_editor("seeker1")
    editor = screen.editor
    shared = screen.world.network_of("seeker1")
    press(app, editor.toolbar.fork)
    assert screen.world.network_key_of("seeker1") == "seeker1"
    key(app, pygame.K_z, "z", mod=pygame.KMOD_CTRL)
    assert screen.world.network_key_of("seeker1") == "seeker"
    assert screen.world.network_of("seeker1") is shared
    path = tmp_path / "calm.toml"
    save_network(shared.with_params("love", forward_scale=0.25), path)
    editor.toolbar.path.set_text(str(path))
    press(app, editor.toolbar.load_button)
    assert screen.world.network_of("seeker1").node("love").params["forward_scale"] == 0.25
    key(app, pygame.K_z, "z", mod=pygame.KMOD_CTRL)
    assert screen.world.network_of("seeker1") is shared


def test_the_transfer_graph_makes_a_vertical_step_by_snapping_a_point_onto_its_neighbour():
    import pygame as pg

    from vehicles.frontend.editor.transfer_graph import MIN_GAP, TransferGraph
    from vehicles.network.nodes import NODE_TYPES

    graph = TransferGraph("f", pg.Rect(0, 0, 300, 200), [[0, 0], [0.5, 0.2], [1, 1]])
    graph.dragging = 2
    x, _ = graph.to_screen(0.5, 0)
    graph.drag((x + 3, graph.to_screen(0.5, 0.9)[1]))  # three pixels right of the neighbour
    points = graph.release()
    assert points[2][0] == points[1][0] == 0.5  # a step at x = 0.5: 0.2 just left, 0.9 right
    step = NODE_TYPES["transfer"].parse({"points": points})  # the file format accepts it
    assert step.points[2][1] == pytest.approx(0.9, abs=0.02)
    # a third point cannot join the step: it stops just short of it
    graph.dragging = 0
    graph.drag(graph.to_screen(0.7, 0))
    assert graph.release()[0][0] == pytest.approx(0.5 - MIN_GAP)
    # a click a few pixels from a lone point's x adds its partner exactly there
    graph = TransferGraph("f", pg.Rect(0, 0, 300, 200), [[0, 0], [1, 1]])
    x, y = graph.to_screen(1.0, 0.5)
    added = graph.press((x - 2, y), 1)
    assert [p[0] for p in added] == [0, 1.0, 1.0]
    NODE_TYPES["transfer"].parse({"points": added})


def test_the_transfer_graph_fits_points_typed_far_outside_it_and_shows_their_scale(app):
    from vehicles.frontend.editor.transfer_graph import CURVE, ticks

    _screen, editor = open_editor(app)
    click(app, centre(editor, "left_wire"))
    frame(app)
    step = [[150.0, 0.0], [150.0, 1.0]]  # a step like level 13-springy's threshold
    type_into(app, editor.fields.entries["points"], "[[150, 0], [150, 1]]")
    press(app, editor.fields.apply_button)
    frame(app)
    assert editor.network().node("left_wire").params["points"] == step
    graph = editor.graph
    inner = graph.rect.inflate(-8, -8)  # inside the graph, not on its border
    assert all(inner.collidepoint(graph.to_screen(*p)) for p in step)
    x, y = graph.to_screen(150.0, 0.5)  # the step itself is drawn in the curve's colour
    seen = {tuple(app.window.get_at((round(x) + dx, round(y)))[:3]) for dx in (-1, 0, 1)}
    assert CURVE in seen
    x0, x1, _, _ = graph._view
    grid = ticks(x0, x1)  # a readable grid, its values written along the edge
    assert 3 <= len(grid) <= 10 and min(grid) <= 0 and max(grid) >= 150


def test_the_full_toolbar_has_buttons_for_allowed_types_only_and_says_which(app):
    app.open_campaign(SPRINGY)  # transfer nodes only
    screen = app.screen
    screen.loop.answer("look")
    screen.open_editor(screen.play.vehicle_to_wire())
    editor = screen.editor
    assert editor.view_mode != "docked" and editor.toolbar.add_menu is None  # the wide toolbar
    assert sorted(editor.toolbar.palette.values()) == ["transfer"]
    assert editor.toolbar.locked_button is not None and editor.toolbar.locked_button.text == LOCKED
    before = editor.network()
    press(app, editor.toolbar.locked_button)
    assert editor.network() == before
    assert editor.message.text == "This level allows these node types only: transfer"
