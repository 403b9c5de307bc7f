"""The window as a new player meets it: every message whole and current, every
widget reachable, every field current. Driven headless with real pygame events."""

import os

import pygame
import pytest

from tests.conftest import LEVELS
from tests.frontend_util import FRAME, click, drag, frame, key, press, type_into
from vehicles.frontend.app import IDLE_WAIT_MS, App
from vehicles.frontend.editor.diagram import BOX_WIDTH, diagram
from vehicles.frontend.screens.play import PlayScreen
from vehicles.frontend.widgets import (
    REFUSED_SECONDS,
    STATUS_FONT,
    STATUS_FONT_SIZE,
    STATUS_LINE,
    STATUS_PAD,
    chosen_option,
)
from vehicles.level import load_level
from vehicles.run.summary import Summary

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

SIZES = [(1280, 720), (1600, 1000)]


@pytest.fixture(params=SIZES, ids=lambda s: f"{s[0]}x{s[1]}")
def app(request):
    application = App(request.param)
    yield application
    application.screen.close()
    pygame.quit()


def play(app, name="paper-path-finding.toml", sandbox=False) -> PlayScreen:
    app.open_level(LEVELS / name, sandbox=sandbox)
    assert isinstance(app.screen, PlayScreen)
    return app.screen


def window(app) -> pygame.Rect:
    return pygame.Rect((0, 0), app.window.get_size())


def open_menu(app, menu) -> pygame.Rect:
    """Open a drop-down menu with a click; the open list's rectangle on the screen."""
    press(app, menu)
    state = menu.current_state
    assert state is menu.menu_states["expanded"]
    return state.options_selection_list.rect


def pick(app, menu, option: str) -> None:
    items = menu.current_state.options_selection_list.item_list_container.elements
    press(app, next(item for item in items if item.text == option))
    assert chosen_option(menu) == option


def run_frames(app, count: int, seconds: float = FRAME) -> None:
    for _ in range(count):
        frame(app, seconds=seconds)


def shown_whole(status) -> None:
    """Every word of a status is on a line, every line fits its width, the image is as tall
    as its lines and lies inside the window."""
    assert " ".join(" ".join(status.lines).split()) == " ".join(status.text.split())
    font = pygame.font.Font(STATUS_FONT, STATUS_FONT_SIZE)
    assert all(font.size(line)[0] <= status.width - 2 * STATUS_PAD for line in status.lines)
    assert status.image.visible
    assert status.image.rect.height == len(status.lines) * STATUS_LINE + 2 * STATUS_PAD


# -- drop-down menus open where they fit --------------------------------------------------


def test_the_blueprint_menu_opens_inside_the_window_and_every_blueprint_can_be_placed(app):
    screen = play(app, "sandbox.toml", sandbox=True)
    menu = screen.control.blueprint
    listed = open_menu(app, menu)
    assert window(app).contains(listed)
    assert listed.centery < menu.rect.top  # no room below: it opens upward
    pick(app, menu, "seeker")
    press(app, screen.control.tools["vehicle"])
    click(app, screen.camera.point_to_screen((300, 400)))
    assert screen.world.by_name["seeker1"].blueprint == "seeker"


def test_the_part_and_field_menus_open_inside_the_panel_with_their_names_whole(app):
    screen = play(app)
    click(app, screen.camera.point_to_screen(screen.world.pose("seeker1")[0]))
    ins = screen.inspector
    font = pygame.font.Font(STATUS_FONT, STATUS_FONT_SIZE)
    for menu_name in ("part", "field"):
        menu = getattr(ins, menu_name)
        listed = open_menu(app, menu)
        assert window(app).contains(listed) and ins.panel.rect.contains(listed)
        names = [o[0] for o in menu.options_list]
        assert all(font.size(n)[0] <= menu.rect.width - menu.open_button_width for n in names)
        if menu_name == "part":
            pick(app, menu, "effector:right_motor")
        else:
            press(app, menu.current_state.selected_option_button)  # close it again
    assert "effector:right_motor" in [o[0] for o in ins.part.options_list]


# -- messages are whole, in players' words, and go away --------------------------------


def test_a_refused_colour_is_shown_whole_and_says_what_to_type(app):
    screen = play(app)
    click(app, screen.camera.point_to_screen(screen.world.pose("seeker1")[0]))
    ins = screen.inspector
    ins.colour.set_text("orange")
    press(app, ins.apply)
    text = ins.message.text
    assert text.startswith("Refused") and "use #rrggbb, for example #ff8800" in text
    assert "^" not in text and "[0-9" not in text  # no regular expression
    shown_whole(ins.message)
    assert ins.panel.rect.contains(ins.message.image.rect)


def test_a_long_refusal_wraps_over_the_view_and_is_read_whole(app):
    screen = play(app)
    type_into(app, screen.control.time_step, "0.5")  # too fast a step for max_speed
    status = screen.control.message
    assert status.text.startswith("Refused") and "max_speed" in status.text
    assert len(status.text) > 80
    shown_whole(status)
    assert window(app).contains(status.image.rect)
    assert status.image.rect.bottom <= screen.control.panel.rect.top  # over the view


def test_a_message_fades_away_and_the_next_action_clears_it(app):
    screen = play(app)
    click(app, screen.camera.point_to_screen(screen.world.pose("seeker1")[0]))
    ins = screen.inspector
    ins.colour.set_text("orange")
    press(app, ins.apply)
    assert ins.message.text
    run_frames(app, int(REFUSED_SECONDS / 0.25) + 2, seconds=0.25)
    assert ins.message.text == "" and not ins.message.image.visible
    ins.colour.set_text("orange")
    press(app, ins.apply)
    assert ins.message.text.startswith("Refused")
    key(app, pygame.K_t, "t")  # any new action
    assert ins.message.text == ""
    ins.colour.set_text("#ff8800")
    press(app, ins.apply)
    assert ins.message.text == "Changed"
    key(app, pygame.K_PERIOD, ".")
    assert ins.message.text == ""


# -- a level is saved from its start state ------------------------------------------------


def test_save_after_a_run_against_a_wall_saves_the_start_state(app, tmp_path):
    screen = play(app, sandbox=True)
    world = screen.world
    width = world.spec.size[0]
    radius = world.by_name["seeker1"].shape.bounding_radius()
    click(app, screen.camera.point_to_screen(world.pose("seeker1")[0]))
    ins = screen.inspector
    for entry, text in ((ins.x, f"{width - radius - 3:g}"), (ins.y, "400"), (ins.heading, "0")):
        entry.set_text(text)
    press(app, ins.apply)
    start = screen.world.level.vehicles[0].position
    for _ in range(100):  # step until it rests against the wall
        key(app, pygame.K_PERIOD, ".")
        if screen.world.pose("seeker1")[0][0] + radius >= width - 1.0:
            break
    assert screen.world.pose("seeker1")[0][0] + radius >= width - 1.0
    path = tmp_path / "against.toml"
    screen.control.save_path.set_text(str(path))
    press(app, screen.control.tools["save"])
    assert screen.control.message.text.startswith("Saved"), screen.control.message.text
    saved = load_level(path)
    assert saved == screen.world.level
    assert saved.vehicles[0].position == start != screen.world.pose("seeker1")[0]


# -- the active object's fields follow it -------------------------------------------------


def test_the_pose_fields_follow_the_moving_object_and_empty_without_one(app):
    screen = play(app)
    click(app, screen.camera.point_to_screen(screen.world.pose("seeker1")[0]))
    ins = screen.inspector
    first = ins.x.get_text()
    key(app, pygame.K_SPACE, " ")
    run_frames(app, 90)
    key(app, pygame.K_SPACE, " ")
    run_frames(app, 15)
    (x, y), heading = screen.world.pose("seeker1")
    assert ins.x.get_text() == f"{x:.1f}" != first
    assert ins.y.get_text() == f"{y:.1f}"
    assert float(ins.heading.get_text()) == pytest.approx((heading + 180) % 360 - 180, abs=0.06)
    press(app, ins.x)  # the player types: the field is left alone
    ins.x.set_text("123")
    key(app, pygame.K_SPACE, " ")
    run_frames(app, 30)
    assert ins.x.get_text() == "123"
    key(app, pygame.K_ESCAPE)  # leave the field
    key(app, pygame.K_SPACE, " ")
    empty = screen.camera.point_to_screen((500, 790))
    click(app, empty)
    assert screen.view.selected is None and ins.title.text == "Click an object"
    assert [e.get_text() for e in (ins.x, ins.y, ins.heading, ins.colour)] == ["", "", "", ""]


# -- paste selects the copies, near the pointer, moving nothing else ------------------------


def boxes(editor):
    return {b.name: b for b in diagram(editor.ports(), editor.network())}


def test_pasted_nodes_are_the_selection_near_the_pointer_and_nothing_else_moves(app):
    screen = play(app)
    screen.open_editor("seeker1")
    editor = screen.editor
    before = {n: (b.x, b.y) for n, b in boxes(editor).items()}
    love = boxes(editor)["love"]
    click(app, editor.to_screen(love.x + 40, love.y + 10))
    key(app, pygame.K_c, "c", mod=pygame.KMOD_CTRL)
    area = editor.area()
    pointer = (area.centerx, area.centery + 60)
    frame(app, pygame.event.Event(pygame.MOUSEMOTION, pos=pointer, rel=(0, 0), buttons=(0, 0, 0)))
    key(app, pygame.K_v, "v", mod=pygame.KMOD_CTRL)
    after = boxes(editor)
    (copy,) = set(after) - set(before)
    assert editor.selection.names == {copy}
    assert {n: (b.x, b.y) for n, b in after.items() if n != copy} == before
    x, y = editor.to_editor(pointer)
    assert after[copy].x + BOX_WIDTH / 2 == pytest.approx(x) and after[copy].y == pytest.approx(y)
    key(app, pygame.K_DELETE)
    ids = [n.id for n in editor.network().nodes]
    assert copy not in ids and "love" in ids


# -- drags stay legal; ranges stay in the world -------------------------------------------


def test_a_vehicle_dragged_out_of_the_world_stays_whole_inside_it(app):
    screen = play(app)
    start = screen.camera.point_to_screen(screen.world.pose("seeker2")[0])
    outside = screen.camera.point_to_screen((-200, screen.world.pose("seeker2")[0][1]))
    drag(app, start, outside, steps=8)
    (x, _), _ = screen.world.pose("seeker2")
    radius = screen.world.by_name["seeker2"].shape.bounding_radius()
    shipped = load_level(LEVELS / "paper-path-finding.toml").vehicles[1]
    assert shipped.name == "seeker2"
    assert x - radius >= 0 and x < shipped.position[0]  # moved, but stopped at the wall
    assert "outside the world" in screen.control.message.text
    shown_whole(screen.control.message)


def view_pixels(app, screen, ranges: bool):
    screen.view.options.ranges = ranges
    frame(app)
    return pygame.surfarray.array3d(app.window).copy()


def test_ranges_are_drawn_inside_the_world_and_a_see_everywhere_range_only_outlined(app):
    screen = play(app)
    screen.view.options.trails = False
    screen.view.options.sensor_lines = screen.view.options.effector_lines = False
    click(app, screen.camera.point_to_screen(screen.world.pose("seeker1")[0]))
    assert screen.view.selected == "seeker1"
    world = screen.view.world_rect()
    off, on = view_pixels(app, screen, False), view_pixels(app, screen, True)
    changed = (off != on).any(axis=2)
    vx, vy, vw, vh = screen.camera.viewport
    in_view = changed[vx : vx + vw, vy : vy + vh]
    inside = changed[world.left : world.right, world.top : world.bottom]
    assert inside.any()  # the wedges are drawn
    assert in_view.sum() == inside.sum()  # ... and nothing of them outside the world
    # the eyes see all around (range 1500, 180 degrees each side): an outline, not a tint
    assert inside.mean() < 0.05


# -- text --------------------------------------------------------------------------------


def test_texts_read_right():
    one = Summary("met", "reached goal", 1, 0.02, 0.02, 1, 1, 1).line()
    assert "1 step," in one and "1 part," in one and "1 collision," in one
    assert "collisions" not in one and "1 contact" in one and "contacts" not in one
    many = Summary("met", "reached goal", 2, 0.04, 0.04, 2, 0, 3).line()
    assert "2 steps," in many and "2 parts," in many and "0 collisions" in many
    assert "3 contacts" in many


def test_placing_an_obstacle_and_the_restore_dialog_read_right(app):
    screen = play(app, "sandbox.toml", sandbox=True)
    press(app, screen.control.tools["obstacle"])
    assert "place an obstacle" in screen.control.message.text
    click(app, screen.camera.point_to_screen((500, 300)))
    app.open_level(LEVELS / "sandbox.toml", sandbox=True)
    dialog = app.screen.questions.restore_work
    assert dialog is not None
    text = dialog.confirmation_text.html_text
    assert "Sandbox" in text and ".toml" not in text


def test_the_wire_hover_label_has_a_background(app):
    screen = play(app)
    screen.open_editor("seeker1")
    editor = screen.editor
    b = boxes(editor)
    a, z = editor.to_screen(*b["left_blue"].output_at(0)), editor.to_screen(*b["love"].input_at(0))
    middle = (int((a[0] + z[0]) / 2), int((a[1] + z[1]) / 2))
    pygame.mouse.set_pos(middle)
    frame(app, pygame.event.Event(pygame.MOUSEMOTION, pos=middle, rel=(0, 0), buttons=(0, 0, 0)))
    corner = (middle[0] + 14 - 3, middle[1] + 10 - 1)  # in the padding, left of the text
    assert tuple(app.window.get_at(corner)[:3]) == (20, 20, 28)


# -- where files go ------------------------------------------------------------------------


def test_levels_and_networks_go_to_the_data_folder_and_say_where(app, tmp_path):
    data = tmp_path / "data"
    assert os.environ["VEHICLES_DATA_DIR"] == str(data)
    screen = play(app, "sandbox.toml", sandbox=True)
    press(app, screen.control.tools["save"])
    saved = data / "levels" / "my-level.toml"
    assert saved.exists() and str(saved) in screen.control.message.text
    press(app, screen.control.tools["choose"])
    dialog = screen.questions.file
    assert dialog is not None and dialog.alive()
    elsewhere = tmp_path / "elsewhere.toml"
    type_into(app, dialog.file_path_text_line, str(elsewhere))
    press(app, dialog.ok_button)
    assert screen.control.save_path.get_text() == str(elsewhere)
    press(app, screen.control.tools["save"])
    assert elsewhere.exists() and str(elsewhere) in screen.control.message.text
    screen = play(app)
    screen.open_editor("seeker1")
    editor = screen.editor
    press(app, editor.toolbar.save_button)
    network = data / "networks" / "seeker1.toml"
    assert network.exists() and str(network) in editor.message.text
    press(app, editor.toolbar.choose_button)
    assert editor.files.file_dialog is not None and editor.files.file_dialog.alive()


# -- a paused window waits for input ------------------------------------------------------


def test_a_paused_window_waits_for_input_and_a_running_one_does_not(app):
    screen = play(app)
    run_frames(app, 2)
    pygame.event.clear()
    assert screen.idle()
    started = pygame.time.get_ticks()
    assert app.events() == []
    assert pygame.time.get_ticks() - started >= IDLE_WAIT_MS - 1  # at most 4 frames a second
    pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=pygame.K_SPACE, mod=0, unicode=" "))
    events = app.events()
    assert [e.type for e in events] == [pygame.KEYDOWN]  # input is answered at once
    app.frame(FRAME, events)
    assert not screen.clock.paused and not screen.idle()
    key(app, pygame.K_SPACE, " ")
    key(app, pygame.K_PERIOD, ".")
    assert screen.idle()
