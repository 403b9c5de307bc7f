"""The game window, driven headless with real pygame events."""

import numpy as np
import pygame
import pytest

from tests.conftest import DATA, LEVELS
from tests.frontend_util import click, drag, frame, key, press, type_into
from vehicles.frontend.app import App
from vehicles.frontend.screens.error import ErrorScreen
from vehicles.frontend.screens.play import PlayScreen
from vehicles.frontend.screens.title import TitleScreen
from vehicles.level import load_level
from vehicles.play.describe import describe

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

SIZE = (1280, 720)


@pytest.fixture
def app():
    application = App(SIZE)
    yield application
    application.screen.close()
    pygame.quit()


def play(app, name="paper-path-finding.toml") -> PlayScreen:
    app.open_level(LEVELS / name)
    assert isinstance(app.screen, PlayScreen)
    return app.screen


def test_the_title_screen_lists_the_levels_and_opens_the_sandbox(app):
    title = app.screen
    assert isinstance(title, TitleScreen)
    assert any("Path finding" in t for t in title.titles)
    assert not any("sandbox.toml" in t for t in title.titles)
    press(app, title.sandbox)
    assert isinstance(app.screen, PlayScreen) and app.screen.play.editable
    assert app.screen.world.level.name == "Sandbox"


def test_a_bad_level_opens_an_error_screen_with_a_way_back(app):
    app.open_level(DATA / "bad_range.toml")
    screen = app.screen
    assert isinstance(screen, ErrorScreen)
    assert "blueprints.seeker.sensors[0].range" in screen.error.render()
    press(app, screen.back)
    assert isinstance(app.screen, TitleScreen)


def test_space_runs_and_stops_and_dot_steps_once(app):
    screen = play(app)
    assert screen.clock.paused
    key(app, pygame.K_PERIOD, ".")
    assert screen.world.step_count == 1
    key(app, pygame.K_SPACE, " ")
    assert not screen.clock.paused
    for _ in range(30):
        frame(app)
    assert screen.world.step_count > 20
    key(app, pygame.K_SPACE, " ")
    count = screen.world.step_count
    frame(app)
    assert screen.world.step_count == count
    key(app, pygame.K_r, "r")
    assert screen.world.step_count == 0


def test_keys_toggle_the_display_and_the_help(app):
    screen = play(app)
    assert screen.view.options.trails
    key(app, pygame.K_t, "t")
    assert not screen.view.options.trails
    assert not screen.control.toggles["trails"].is_checked
    key(app, pygame.K_F1)
    assert screen.help is not None and screen.help.alive()
    key(app, pygame.K_ESCAPE)
    assert screen.help is None
    assert isinstance(app.screen, PlayScreen)


def test_the_wheel_zooms_around_the_pointer_and_home_fits(app):
    screen = play(app)
    cam = screen.camera
    pointer = (300, 200)
    before = cam.to_world(pointer)
    zoom = cam.zoom
    pygame.mouse.set_pos(pointer)
    frame(
        app,
        pygame.event.Event(
            pygame.MOUSEWHEEL, x=0, y=2, precise_x=0.0, precise_y=2.0, flipped=False
        ),
    )
    assert cam.zoom > zoom
    assert cam.to_world(pointer) == pytest.approx(before, abs=1e-6)
    key(app, pygame.K_LEFT)
    assert cam.to_world(pointer)[0] < before[0]
    key(app, pygame.K_HOME)
    assert cam.zoom == pytest.approx(zoom)


def test_clicking_a_vehicle_makes_it_active_and_the_panel_shows_it(app):
    screen = play(app)
    where = screen.camera.point_to_screen(screen.world.pose("seeker2")[0])
    click(app, where)
    assert screen.view.selected == "seeker2"
    assert screen.inspector.title.text.startswith("seeker2")
    key(app, pygame.K_PERIOD, ".")
    screen.inspector.update(1.0)
    lines = describe(screen.world, "seeker2")
    assert any(line.startswith("blueprint: seeker") for line in lines)
    assert any("left_blue" in line for line in lines)


def test_dragging_moves_a_vehicle_even_while_running(app):
    screen = play(app)
    key(app, pygame.K_SPACE, " ")
    start = screen.camera.point_to_screen(screen.world.pose("seeker1")[0])
    end = (start[0] + 120, start[1] - 80)
    drag(app, start, end)
    x, y = screen.world.pose("seeker1")[0]
    target = screen.camera.to_world(end)
    assert abs(x - target[0]) < 15 and abs(y - target[1]) < 15
    assert not screen.clock.paused


def test_a_non_number_in_a_field_is_refused_with_a_reason_and_changes_nothing(app):
    screen = play(app)
    type_into(app, screen.control.time_step, "fast")
    assert screen.world.spec.time_step == 0.02
    assert "Refused" in screen.control.message.text and "'fast'" in screen.control.message.text
    type_into(app, screen.control.time_step, "5")
    assert screen.world.spec.time_step == 0.02
    assert "above 1" in screen.control.message.text
    type_into(app, screen.control.time_step, "0.01")
    assert screen.world.spec.time_step == 0.01


def test_the_active_object_fields_change_the_world(app):
    screen = play(app)
    click(app, screen.camera.point_to_screen(screen.world.pose("seeker3")[0]))
    ins = screen.inspector
    ins.x.set_text("500")
    ins.y.set_text("300")
    ins.heading.set_text("45")
    ins.colour.set_text("#ff0000")
    press(app, ins.apply)
    assert screen.world.pose("seeker3") == ((500.0, 300.0), pytest.approx(45.0))
    assert screen.world.by_name["seeker3"].colour == "#ff0000"
    ins.x.set_text("far away")
    press(app, ins.apply)
    assert "Refused" in ins.message.text
    assert screen.world.pose("seeker3")[0] == (500.0, 300.0)


def test_a_frame_shows_objects_where_the_world_says_and_lines_only_when_on(app):
    screen = play(app, "braitenberg-2b.toml")
    screen.view.options.trails = False
    key(app, pygame.K_PERIOD, ".")
    world, cam = screen.world, screen.camera
    cam.zoom = 4.0
    cam.centre = world.pose("vehicle")[0]
    frame(app)
    surface = app.window
    centre = cam.point_to_screen(world.pose("vehicle")[0])
    body = surface.get_at((int(centre[0]) - 3, int(centre[1]) + 3))[:3]
    assert body == pygame.Color(world.by_name["vehicle"].colour)[:3]
    light = cam.point_to_screen(world.level.regions[0].position)
    bank = world.sensors
    # a point two thirds of the way along the left eye's line
    value = bank.values[0]
    # drawn from the eye at the body's pose now (the body moved in the step it read)
    (x, y), heading = world.pose("vehicle")
    turn = np.radians(heading)
    lx, ly = bank.local_position[0]
    c, s = np.cos(turn), np.sin(turn)
    origin = np.array([x + lx * c - ly * s, y + lx * s + ly * c])
    axis = turn + bank.orientation[0]
    tip = origin + np.array([np.cos(axis), np.sin(axis)]) * 28.0 * value * 0.66
    pixel = tuple(int(v) for v in cam.point_to_screen(tip))
    lit = surface.get_at(pixel)[:3]
    assert lit[2] > 120 and lit[1] > 80  # the cyan of a sensor line
    key(app, pygame.K_s, "s")
    frame(app)
    assert surface.get_at(pixel)[:3] != lit
    del light


def test_speed_and_frame_rate_never_change_the_run(app):
    hashes = {}
    for speed_index, frame_seconds in ((2, 1 / 60), (4, 1 / 23), (0, 1 / 144)):
        screen = play(app)
        screen.clock.speed_index = speed_index
        record = []
        world = screen.world
        step = world.step

        def recording_step(count=1, step=step, record=record, world=world):
            step(count)
            record.append(world.state_hash())

        world.step = recording_step
        screen.clock.paused = False
        while len(record) < 120:
            screen.update(frame_seconds)
        hashes[(speed_index, frame_seconds)] = record[:120]
    runs = list(hashes.values())
    assert runs[0] == runs[1] == runs[2]


def test_sandbox_building_saves_a_level_that_loads_back_unchanged(app, tmp_path):
    app.open_level(LEVELS / "sandbox.toml", sandbox=True)
    screen = app.screen
    press(app, screen.control.tools["vehicle"])
    click(app, screen.camera.point_to_screen((300, 400)))
    assert "coward1" in screen.world.by_name  # the first blueprint in the menu
    assert "Esc or right click stops" in screen.control.message.text  # still placing
    press(app, screen.control.tools["obstacle"])
    click(app, screen.camera.point_to_screen((600, 400)))
    assert "obstacle1" in screen.world.by_name
    key(app, pygame.K_ESCAPE)  # stop placing
    click(app, screen.camera.point_to_screen((600, 400)))
    assert screen.view.selected == "obstacle1"
    key(app, pygame.K_DELETE)
    assert "obstacle1" not in screen.world.by_name
    path = tmp_path / "built.toml"
    screen.control.save_path.set_text(str(path))
    press(app, screen.control.tools["save"])
    assert "Saved" in screen.control.message.text
    assert load_level(path) == screen.world.level


def test_the_layout_follows_the_window_size(app):
    screen = play(app)
    frame(app, pygame.event.Event(pygame.VIDEORESIZE, size=(1000, 640), w=1000, h=640))
    assert app.window.get_size() == (1000, 640)
    assert screen.camera.viewport[2] == 1000 - 330
    assert screen.control.panel.rect.width == 1000


def world_corners_on_screen(screen):
    w, h = screen.world.spec.size
    return [screen.camera.point_to_screen(c) for c in ((0, 0), (w, h))]


def test_a_fitted_world_is_fitted_again_when_the_window_shrinks_and_a_zoomed_view_keeps_its_centre(
    app,
):
    screen = play(app)
    frame(app, pygame.event.Event(pygame.VIDEORESIZE, size=(960, 600), w=960, h=600))
    x, y, vw, vh = screen.camera.viewport
    view = pygame.Rect(x, y, vw, vh)
    corners = world_corners_on_screen(screen)
    assert all(view.collidepoint(c) for c in corners)  # the whole world still in view
    filled = max(abs(corners[1][0] - corners[0][0]) / vw, abs(corners[1][1] - corners[0][1]) / vh)
    assert filled > 0.9  # and filling it, not left at the old, larger scale's fraction
    middle = (x + vw // 2 + 40, y + vh // 2)
    pygame.mouse.set_pos(middle)
    frame(app, pygame.event.Event(pygame.MOUSEWHEEL, x=0, y=3, precise_x=0.0, precise_y=3.0))
    centre, zoom = screen.camera.centre, screen.camera.zoom
    w, h = screen.world.spec.size
    assert centre != (w / 2, h / 2)  # zoomed in off the middle
    frame(app, pygame.event.Event(pygame.VIDEORESIZE, size=(1280, 720), w=1280, h=720))
    assert screen.camera.centre == centre  # a view the player chose keeps its middle
    assert screen.camera.zoom > zoom  # and grows with the window


def test_building_in_the_sandbox_is_autosaved_and_offered_back(app):
    app.open_level(LEVELS / "sandbox.toml", sandbox=True)
    screen = app.screen
    press(app, screen.control.tools["obstacle"])
    click(app, screen.camera.point_to_screen((500, 300)))
    assert "obstacle1" in screen.world.by_name
    app.open_level(LEVELS / "sandbox.toml", sandbox=True)
    again = app.screen
    assert again.questions.restore_work is not None
    press(app, again.questions.restore_work.confirm_button)
    assert "obstacle1" in again.world.by_name


def test_the_maximum_pulses_per_tick_is_set_from_the_control_panel(app):
    screen = play(app)
    assert screen.control.pulses.get_text() == str(screen.world.spec.max_pulses)
    type_into(app, screen.control.pulses, "3")
    assert screen.world.spec.max_pulses == 3
    assert screen.world.evaluator.max_pulses == 3  # the network now pulses at most 3 times
    type_into(app, screen.control.pulses, "100")
    assert "Refused" in screen.control.message.text
    assert screen.world.spec.max_pulses == 3
    assert screen.control.pulses.get_text() == "3"


def test_a_colour_effector_is_drawn_with_an_icon_and_an_intensity_line(app):
    from tests.conftest import make_world, vehicle
    from vehicles.frontend.camera import Camera
    from vehicles.frontend.view import EFFECTOR_COLOUR, LINE_LENGTH, WorldView

    def blusher(level):
        return make_world(
            blueprints={
                "b": {
                    "shape": {"circle": 10},
                    "colour": "#000000",
                    "effectors": [
                        {
                            "name": "skin",
                            "kind": "colour",
                            "position": [0, 12],
                            "direction": 90,
                            "colours": ["#000000", "#000000"],
                        }
                    ],
                    "network": {
                        "nodes": [{"id": "k", "type": "transfer", "points": [[0, level]]}],
                        "connections": [{"from": "k", "to": "skin"}],
                    },
                }
            },
            vehicles=[vehicle("v", "b", (500, 500))],
        )

    pixels = {}
    for level in (0.0, 0.75):
        world = blusher(level)
        world.step()
        view = WorldView(world, Camera(centre=(500, 520), zoom=4.0))
        view.options.trails = False
        surface = pygame.Surface((800, 600))
        view.draw(surface)
        cam = view.camera
        icon = cam.point_to_screen((500, 512))  # the effector's body point, facing +x
        tip = cam.point_to_screen((500, 512 + LINE_LENGTH * 0.75 * 0.66))  # along +y
        pixels[level] = (
            surface.get_at(tuple(int(v) for v in icon))[:3],
            surface.get_at(tuple(int(v) for v in tip))[:3],
        )
    icon_colour = tuple(int(c) for c in EFFECTOR_COLOUR)
    assert pixels[0.0][0] == icon_colour and pixels[0.75][0] == icon_colour  # the icon, always
    assert pixels[0.0][1] != pixels[0.75][1]  # the line only when it acts
    assert pixels[0.75][1][0] > 150  # a bright effector line


def test_declining_the_restore_offer_is_remembered(app):
    app.open_level(LEVELS / "sandbox.toml", sandbox=True)
    screen = app.screen
    press(app, screen.control.tools["obstacle"])
    click(app, screen.camera.point_to_screen((500, 300)))
    app.open_level(LEVELS / "sandbox.toml", sandbox=True)
    declined = app.screen
    assert declined.questions.restore_work is not None
    press(app, declined.questions.restore_work.cancel_button)
    frame(app)  # the dialog's close event arrives
    assert "obstacle1" not in declined.world.by_name
    app.open_level(LEVELS / "sandbox.toml", sandbox=True)
    assert app.screen.questions.restore_work is None  # not offered again


def test_ctrl_s_saves_the_world_and_leaves_the_sensor_lines_alone(app, tmp_path):
    app.open_level(LEVELS / "sandbox.toml", sandbox=True)
    screen = app.screen
    path = tmp_path / "mine.toml"
    screen.control.save_path.set_text(str(path))
    lines = screen.view.options.sensor_lines
    key(app, pygame.K_s, "\x13", pygame.KMOD_LCTRL)
    assert "Saved" in screen.control.message.text
    assert load_level(path) == screen.world.level
    assert screen.view.options.sensor_lines == lines
    key(app, pygame.K_t, "\x14", pygame.KMOD_LCTRL)  # Ctrl+T is no shortcut: not T either
    assert screen.view.options.trails


def test_n_opens_the_network_editor_on_the_only_vehicle_when_none_is_active(app):
    screen = play(app, "braitenberg-2a.toml")  # no goal: no briefing card to answer N
    assert screen.loop is None and screen.view.selected is None
    key(app, pygame.K_n, "n")
    assert screen.editor is not None and screen.editor.vehicle == "vehicle"


def test_while_the_help_is_open_other_keys_wait(app):
    screen = play(app)
    key(app, pygame.K_F1)
    key(app, pygame.K_SPACE, " ")
    assert screen.clock.paused and "Close the help first" in screen.control.message.text
    key(app, pygame.K_t, "t")
    assert screen.view.options.trails
    key(app, pygame.K_ESCAPE)
    assert screen.help is None and isinstance(app.screen, PlayScreen)
    screen.toggle_help()
    screen.help.kill()  # closed by its own title bar button
    key(app, pygame.K_SPACE, " ")
    assert not screen.clock.paused


def test_a_message_outlives_a_new_layout_and_the_same_size_changes_nothing(app):
    screen = play(app, "paper-attraction.toml")
    key(app, pygame.K_n, "n")  # several vehicles, none active: refused with the reason
    said = screen.control.message.text
    assert "Make a vehicle active" in said
    panel = screen.control
    size = app.window.get_size()
    frame(app, pygame.event.Event(pygame.WINDOWSIZECHANGED, x=size[0], y=size[1]))
    assert screen.control is panel  # nothing to lay out again
    frame(app, pygame.event.Event(pygame.VIDEORESIZE, size=(1000, 640), w=1000, h=640))
    assert screen.control is not panel and screen.control.message.text == said


def test_tooltips_are_wide_enough_for_a_sentence(app):
    text = "Start the run again from t = 0, keeping your edits (R)"
    tip = app.manager.create_tool_tip(text, (100, 100), (0, 0), None, None)
    assert tip.rect.width >= 260  # pygame_gui's own 170 px wraps this over four lines
    tip.kill()


def test_the_active_object_panel_shows_fields_only_for_an_object_and_behaviour_for_vehicles(
    app,
):
    screen = play(app)  # path finding: blocks and seekers
    panel = screen.inspector
    assert not panel.x.visible and not panel.apply.visible and not panel.part.visible
    screen.select("block1")
    assert panel.x.visible and panel.apply.visible and not panel.behaviour.visible
    assert not panel.part.visible and not panel.set.visible  # an obstacle has nothing to tune
    screen.select("seeker1")
    assert panel.behaviour.visible and panel.part.visible
    screen.select(None)
    assert not panel.x.visible and not panel.behaviour.visible


def test_leaving_an_edited_level_says_the_edits_are_kept(app):
    screen = play(app)
    key(app, pygame.K_SPACE, " ")
    for _ in range(20):
        frame(app)
    key(app, pygame.K_ESCAPE)  # ran, but changed nothing
    assert isinstance(app.screen, TitleScreen) and app.screen.campaign.message.text == ""
    app.open_level(LEVELS / "sandbox.toml", sandbox=True)
    screen = app.screen
    press(app, screen.control.tools["vehicle"])
    click(app, screen.camera.point_to_screen((300, 400)))
    key(app, pygame.K_ESCAPE)  # stop placing
    key(app, pygame.K_ESCAPE)  # leave
    said = app.screen.campaign.message.text
    assert said.startswith("Your edits of") and "are kept" in said
