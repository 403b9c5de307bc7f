"""Why, at any step, in the window: a click on the replay's scrub bar with a vehicle active, or
on a point of the active vehicle's trail, shows the Why panel of that vehicle in that step (what
``replay --explain`` says); in the play screen, paused, a click on a vehicle's trail opens the
replay player there, and Back returns to the play screen as it was."""

import numpy as np
import pygame
import pytest

from tests.conftest import LEVELS
from tests.frontend_util import click, frame, key, press
from vehicles.commands import SetSensor
from vehicles.explain.at_step import why_at
from vehicles.frontend.app import MIN_WINDOW
from vehicles.frontend.editor.diagram import diagram
from vehicles.frontend.editor.geometry import wire_value
from vehicles.frontend.editor.muting import heard
from vehicles.frontend.screens.play import PlayScreen
from vehicles.frontend.screens.replay import ReplayScreen
from vehicles.frontend.trails import TRAIL_EVERY
from vehicles.frontend.why_panel import SIGHT_COLOUR
from vehicles.replay.playback import Playback

pytestmark = pytest.mark.slow  # drives a window

LEVEL = LEVELS / "paper-path-finding.toml"
STEPS = 90  # motion steps played before asking why


def played(app) -> PlayScreen:
    """The path-finding level run for :data:`STEPS` steps in the window, with an edit, then
    paused."""
    app.open_level(LEVEL)
    screen = app.screen
    key(app, pygame.K_SPACE, " ")
    while screen.world.step_count < STEPS // 2:
        frame(app)
    screen.do(SetSensor("seeker", "left_range", "range", [0, 70]))
    while screen.world.step_count < STEPS:
        frame(app)
    key(app, pygame.K_SPACE, " ")
    return screen


def watched(app) -> ReplayScreen:
    play = played(app)
    player = app.watch(play.play.run.replay(), "", back=lambda: app.switch(play))
    player.playback.build_index()
    return player


def select(app, screen, name):
    click(app, screen.camera.point_to_screen(screen.world.pose(name)[0]))
    assert screen.view.selected == name


def test_a_scrub_click_with_a_vehicle_active_shows_why_it_did_what_it_did_then(app):
    player = watched(app)
    select(app, player, "seeker1")
    bar = player.scrub_rect()
    click(app, (bar.x + bar.width // 3, bar.centery))
    step = player.playback.step
    assert 0 < step < player.playback.end
    why = player.why.why
    assert player.why.shown and why is not None and (why.object, why.step) == ("seeker1", step)
    fresh = why_at(Playback(player.replay), step, "seeker1")  # what replay --explain says
    assert why == fresh
    text = player.why.text.html_text
    for name in (*why.sensors, *why.nodes, *why.effectors):
        assert name in text
    assert "force" in text and "torque" in text
    # it fits: inside the window, every widget inside the panel; the long text scrolls
    window = pygame.Rect((0, 0), app.window.get_size())
    panel = player.why.panel
    assert window.contains(panel.rect) and not panel.rect.colliderect(player.scrub_rect())
    inner = panel.get_container().get_rect()
    assert all(inner.contains(w.rect) for w in player.why.widgets())
    assert player.why.text.scroll_bar is not None
    # a line from the sensor to the point it saw
    sensor, sensed = next((n, s) for n, s in why.sensors.items() if s.reported is not None)
    frame(app)
    end = player.camera.point_to_screen(sensed.reported.point)
    near = [
        app.window.get_at((int(end[0]) + dx, int(end[1]) + dy))[:3]
        for dx in range(-2, 3)
        for dy in range(-2, 3)
    ]
    assert SIGHT_COLOUR in near, sensor
    app.resize(MIN_WINDOW)  # the smallest window: the panel is laid out again, and fits
    panel = player.why.panel
    assert player.why.why == why and pygame.Rect((0, 0), MIN_WINDOW).contains(panel.rect)
    inner = panel.get_container().get_rect()
    assert all(inner.contains(w.rect) for w in player.why.widgets())


def test_the_network_view_shows_the_values_of_the_step_explained(app):
    player = watched(app)
    select(app, player, "seeker2")
    player.explain("seeker2", 57)
    key(app, pygame.K_n, "n")
    editor = player.editor
    assert editor is not None and editor.world is player.playback.world
    why = player.why.why
    assert why.step == player.playback.step == 57
    ports, network = editor.ports(), editor.network()
    boxes = {b.name: b for b in diagram(ports, network)}
    outputs = heard(editor.signals()[0], ports, network)
    for wire in why.wires.values():
        shown = wire_value(network.connections[wire.index], boxes, outputs)
        assert shown == pytest.approx(wire.value, abs=1e-12), wire


def test_a_single_step_explains_the_next_and_esc_closes_the_panel_first(app):
    player = watched(app)
    select(app, player, "seeker1")
    player.explain("seeker1", 40)
    player.why.text.scroll_bar.set_scroll_from_start_percentage(0.4)  # read further down
    scrolled = player.why.text.scroll_bar.start_percentage
    assert scrolled > 0.2
    key(app, pygame.K_PERIOD, ".")
    frame(app)
    assert player.playback.step == 41 and player.why.why.step == 41
    assert player.why.text.scroll_bar.start_percentage == pytest.approx(scrolled, abs=0.02)
    assert player.why.why == why_at(Playback(player.replay), 41, "seeker1")
    key(app, pygame.K_ESCAPE)
    assert not player.why.shown and app.screen is player
    click(app, player.camera.point_to_screen(player.world.pose("seeker3")[0]))
    assert not player.why.shown  # a click on a vehicle alone does not open it
    key(app, pygame.K_ESCAPE)
    assert isinstance(app.screen, PlayScreen)  # then Esc goes back


def test_a_click_on_the_active_vehicles_trail_explains_the_step_it_was_there(app):
    player = watched(app)
    player.seek_to = player.playback.end
    frame(app)
    select(app, player, "seeker1")
    trails = player.view.trails
    column = [o.name for o in player.world.moving].index("seeker1")
    k = trails.filled // 3
    point = trails.ordered()[k, column]
    step = int(trails.ordered_steps()[k])
    assert step % TRAIL_EVERY == 0 and step < player.playback.end
    click(app, player.camera.point_to_screen(tuple(point)))
    assert player.why.why is not None and player.why.why.object == "seeker1"
    assert player.why.why.step == player.playback.step
    assert abs(player.why.why.step - step) <= TRAIL_EVERY  # the nearest kept point
    here = np.array(player.world.pose("seeker1")[0])
    assert np.hypot(*(here - point)) < 10  # where the trail was


def test_in_play_a_click_on_a_trail_opens_the_replay_there_and_back_returns(app):
    app.editor_mode = "docked"
    play = played(app)
    play.open_editor("seeker1")
    frame(app)
    world, step = play.world, play.world.step_count
    trails = play.view.trails
    column = [o.name for o in world.moving].index("seeker3")
    k = trails.filled // 4
    point = tuple(trails.ordered()[k, column])
    pixel = play.camera.point_to_screen(point)
    assert pygame.Rect(play.camera.viewport).collidepoint(pixel)
    click(app, pixel)
    player = app.screen
    assert isinstance(player, ReplayScreen)
    why = player.why.why
    assert why is not None and player.why.shown and why.step == player.playback.step
    here = np.array(player.world.pose(why.object)[0])
    assert np.hypot(*(here - np.array(point))) < 10  # the vehicle whose trail was clicked, there
    assert player.view.selected == why.object
    press(app, player.back_button)
    assert app.screen is play and play.world is world and world.step_count == step
    assert play.clock.paused and play.editor is not None and play.editor.vehicle == "seeker1"


def test_in_play_a_trail_click_while_running_does_nothing_but_deselect(app):
    play = played(app)
    trails = play.view.trails
    point = tuple(trails.ordered()[trails.filled // 4, 0])
    play.clock.toggle()
    click(app, play.camera.point_to_screen(point))
    assert app.screen is play and play.view.selected is None
