"""The edit, reset, watch-again loop in the window, driven with real pygame events."""

import tracemalloc

import numpy as np
import pygame
import pytest

from tests.conftest import LEVELS
from tests.frontend_util import click, frame, key, press
from tests.test_editor import centre
from tests.test_paper_scenarios import LINE_HALF_LENGTH, crossing
from vehicles.frontend.app import App
from vehicles.frontend.screens.play import PlayScreen
from vehicles.level import load_level
from vehicles.play.describe import describe

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

SIZE = (1280, 720)
PATH_FINDING = LEVELS / "paper-path-finding.toml"
SHORTCUT_KEYS = [
    (pygame.K_SPACE, " "),
    (pygame.K_PERIOD, "."),
    (pygame.K_r, "r"),
    (pygame.K_t, "t"),
    (pygame.K_s, "s"),
    (pygame.K_e, "e"),
    (pygame.K_g, "g"),
    (pygame.K_l, "l"),
    (pygame.K_n, "n"),
    (pygame.K_PLUS, "+"),
    (pygame.K_MINUS, "-"),
    (pygame.K_SLASH, "?"),
    (pygame.K_DELETE, ""),
    (pygame.K_HOME, ""),
]


@pytest.fixture
def app():
    application = App(SIZE)
    yield application
    application.screen.close()
    pygame.quit()


def play(app, path=PATH_FINDING) -> PlayScreen:
    app.open_level(path)
    assert isinstance(app.screen, PlayScreen)
    return app.screen


def make_active(app, screen, name):
    click(app, screen.camera.point_to_screen(screen.world.pose(name)[0]))
    assert screen.view.selected == name


def state(screen):
    """What a stray shortcut would change."""
    w = screen.world
    return (
        id(w),
        w.step_count,
        w.level,
        screen.clock.paused,
        screen.clock.speed,
        tuple(vars(screen.view.options).values()),
        screen.view.selected,
        screen.help is None,
        screen.editor is None,
    )


def test_the_papers_experiment_lengthen_the_avoid_range_reset_and_they_take_the_long_way(app):
    screen = play(app)
    make_active(app, screen, "seeker1")
    key(app, pygame.K_n, "n")
    editor = screen.editor
    press(app, editor.toolbar.scope_button)  # edits for the whole blueprint
    click(app, centre(editor, "avoid"))
    field = editor.fields.entries["range"]
    field.set_text(field.get_text().replace("25", "50"))  # as shown: [0, 25]
    press(app, editor.fields.apply_button)
    assert screen.world.network_of("seeker3").node("avoid").params["range"] == [0, 50]
    key(app, pygame.K_n, "n")  # close the editor
    key(app, pygame.K_SPACE, " ")
    for _ in range(30):
        frame(app, seconds=0.05)
    assert screen.world.step_count > 0
    key(app, pygame.K_r, "r")
    world = screen.world
    assert world.step_count == 0 and world.network_of("seeker1").node("avoid").params["range"] == [
        0,
        50,
    ]
    names = ["seeker1", "seeker2", "seeker3"]
    rows = [world.by_name[n].body_index for n in names]
    path = []
    for _ in range(6000):
        world.step()
        path.append(world.readout().position[rows].copy())
    tracks = np.array(path)
    for k, name in enumerate(names):
        where = crossing(tracks[:, k])
        assert where is None or abs(where) > LINE_HALF_LENGTH, name  # never between them


def test_typing_every_shortcut_into_a_text_field_changes_nothing_in_the_world(app):
    screen = play(app)
    make_active(app, screen, "seeker1")
    key(app, pygame.K_n, "n")
    editor = screen.editor
    fields = [
        screen.control.time_step,
        screen.control.ticks,
        screen.control.pulses,
        screen.control.save_path,
        screen.inspector.x,
        screen.inspector.colour,
        screen.inspector.value,
        editor.toolbar.path,
    ]
    click(app, centre(editor, "avoid"))
    fields.append(editor.fields.entries["range"])
    for field in fields:
        press(app, field)
        assert field.is_focused, field
        before = state(screen)
        for code, text in SHORTCUT_KEYS:
            key(app, code, text)
        assert state(screen) == before, field
        key(app, pygame.K_ESCAPE)  # leaves the field, not the level
        assert not field.is_focused and isinstance(app.screen, PlayScreen)
        assert state(screen) == before


def test_placing_and_deleting_objects_mid_run_keeps_time_and_velocities(app):
    screen = play(app)
    key(app, pygame.K_SPACE, " ")
    for _ in range(20):
        frame(app, seconds=0.05)
    key(app, pygame.K_SPACE, " ")  # stop, to compare
    world = screen.world
    time, velocity = world.time, world.readout().velocity.copy()
    press(app, screen.control.tools["obstacle"])
    click(app, screen.camera.point_to_screen((60, 740)))
    assert "obstacle1" in world.by_name and screen.world is world
    assert world.time == time and np.array_equal(world.readout().velocity, velocity)
    click(app, screen.camera.point_to_screen(world.pose("seeker1")[0]))  # on a vehicle
    assert "obstacle2" not in world.by_name and "overlap" in screen.control.message.text
    key(app, pygame.K_ESCAPE)  # placement ends; Esc does not leave the level
    assert screen.pointer.placing is None and isinstance(app.screen, PlayScreen)
    click(app, screen.camera.point_to_screen((60, 740)))
    key(app, pygame.K_DELETE)
    assert "obstacle1" not in world.by_name
    assert world.time == time and np.array_equal(world.readout().velocity, velocity)


def test_placement_ends_on_reset_and_on_a_right_click(app):
    screen = play(app)
    press(app, screen.control.tools["prop"])
    assert screen.pointer.placing == "prop"
    key(app, pygame.K_r, "r")
    assert screen.pointer.placing is None
    press(app, screen.control.tools["prop"])
    click(app, screen.camera.point_to_screen((500, 700)), button=3)
    assert screen.pointer.placing is None and "prop1" not in screen.world.by_name


def test_one_history_undoes_object_parameter_and_network_edits_and_reset(app):
    screen = play(app)
    shipped = screen.world.level
    press(app, screen.control.tools["obstacle"])
    click(app, screen.camera.point_to_screen((60, 740)))
    key(app, pygame.K_ESCAPE)
    make_active(app, screen, "seeker2")
    inspector = screen.inspector
    assert inspector.value.get_text() == "[9, 5]"  # the first sensor's first field: its position
    inspector.value.set_text("9, 4")
    press(app, inspector.set)
    assert screen.world.level.blueprints["seeker"].sensors[0].position == (9, 4)
    key(app, pygame.K_n, "n")
    click(app, centre(screen.editor, "avoid"))
    key(app, pygame.K_DELETE)
    key(app, pygame.K_n, "n")
    assert "avoid" not in [n.id for n in screen.world.network_of("seeker2").nodes]
    key(app, pygame.K_r, "r")
    edited = screen.world.level
    assert edited != shipped and screen.world.time == 0.0
    for _ in range(4):  # reset, network, parameter, obstacle
        key(app, pygame.K_z, "z", mod=pygame.KMOD_CTRL)
    assert screen.world.level == shipped
    key(app, pygame.K_z, "z", mod=pygame.KMOD_CTRL)
    assert "Nothing to undo" in screen.control.message.text
    for _ in range(4):
        key(app, pygame.K_z, "z", mod=pygame.KMOD_CTRL | pygame.KMOD_SHIFT)
    assert screen.world.level == edited


def test_restore_asks_then_returns_the_level_as_shipped(app):
    screen = play(app)
    shipped = screen.world.level
    press(app, screen.control.tools["obstacle"])
    click(app, screen.camera.point_to_screen((60, 740)))
    press(app, screen.control.restore)
    dialog = screen.questions.restore_level
    assert dialog is not None and screen.world.level != shipped  # nothing yet: it asks
    press(app, dialog.confirm_button)
    assert screen.world.level == shipped and "obstacle1" not in screen.world.by_name
    key(app, pygame.K_z, "z", mod=pygame.KMOD_CTRL)
    assert "obstacle1" in screen.world.by_name


def test_the_active_object_panel_toggles_behaviour_and_shows_mass_and_network(app):
    screen = play(app)
    make_active(app, screen, "seeker3")
    screen.inspector.update(1.0)
    lines = describe(screen.world, "seeker3")
    assert "network: seeker" in lines[0] and lines[1].startswith("mass: 1")
    press(app, screen.inspector.behaviour)
    assert not screen.world.by_name["seeker3"].behaviour
    assert "free body" in screen.inspector.message.text
    key(app, pygame.K_z, "z", mod=pygame.KMOD_CTRL)
    assert screen.world.by_name["seeker3"].behaviour


def test_saving_writes_the_start_state_not_the_positions_of_the_moment(app, tmp_path):
    screen = play(app)
    screen.world.step(400)
    path = tmp_path / "mine.toml"
    screen.control.save_path.set_text(str(path))
    press(app, screen.control.tools["save"])
    saved = load_level(path)
    assert saved.vehicles == load_level(PATH_FINDING).vehicles


def test_going_to_a_level_and_back_fifty_times_keeps_memory_flat(app):
    def round_trip():
        app.open_level(PATH_FINDING)
        frame(app)
        app.show_title()
        frame(app)

    for _ in range(5):
        round_trip()
    tracemalloc.start()
    try:
        round_trip()
        start = tracemalloc.get_traced_memory()[0]
        for _ in range(50):
            round_trip()
        end = tracemalloc.get_traced_memory()[0]
    finally:
        tracemalloc.stop()
    assert end < 1.1 * start + 1_000_000, (start, end)
