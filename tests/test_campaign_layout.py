"""The campaign's window laid out for a new player: the title screen's way in, the goal's
figures whole beside a docked editor, and every control-panel button in view, at the usual
window size and at the smallest one."""

import itertools

import pygame
import pytest
from frontend_util import frame, press

from vehicles.campaign.attempt import attempt
from vehicles.campaign.entries import load_campaign
from vehicles.campaign.progress import ProgressStore
from vehicles.commands import SetNetwork
from vehicles.frontend.app import MIN_WINDOW, App
from vehicles.frontend.screens.play import PlayScreen
from vehicles.frontend.screens.title import TitleScreen
from vehicles.level import load_level, save_level
from vehicles.level.io import level_from_data
from vehicles.resources import CAMPAIGN_FILE, LEVELS_DIR

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

SIZES = [(1280, 720), MIN_WINDOW]
ENTRIES = load_campaign(CAMPAIGN_FILE)
SPRINGY = next(i for i, e in enumerate(ENTRIES) if e.key.endswith("springy.toml"))


def make_app(tmp_path, monkeypatch, size):
    monkeypatch.setenv("VEHICLES_DATA_DIR", str(tmp_path))
    app = App(size)
    app.progress = ProgressStore(tmp_path / "progress.json")
    return app


@pytest.fixture
def app(tmp_path, monkeypatch):
    application = make_app(tmp_path, monkeypatch, SIZES[0])
    yield application
    application.screen.close()
    application.stop_background()


def test_the_title_screen_main_button_starts_then_continues_the_campaign(app):
    app.show_title()
    title = app.screen
    assert isinstance(title, TitleScreen)
    assert title.continue_campaign.text == "Start the campaign"
    press(app, title.continue_campaign)
    assert isinstance(app.screen, PlayScreen) and app.screen.puzzle.index == 0
    # solve the first two levels headless, recorded as the window records them
    for entry in ENTRIES[:2]:
        app.progress.record(entry.key, attempt(entry.level, entry.solution), entry.solution)
    app.show_title()
    title = app.screen
    assert title.continue_campaign.text == "Continue the campaign: level 3"
    press(app, title.continue_campaign)
    assert app.screen.puzzle.index == 2


def test_the_other_levels_have_their_own_labelled_button(app):
    app.show_title()
    title = app.screen
    press(app, title.play)  # nothing chosen yet: it says so and stays
    assert app.screen is title and "other levels" in title.campaign.message.text
    wanted = next(i for i, p in enumerate(title.paths) if p.name == "braitenberg-2a.toml")
    press(app, title.list.item_list[wanted]["button_element"])
    press(app, title.play)
    screen = app.screen
    assert isinstance(screen, PlayScreen) and screen.puzzle is None
    assert screen.play.source.endswith("braitenberg-2a.toml")


def inside(inner: pygame.Rect, outer: pygame.Rect) -> bool:
    return outer.contains(inner)


@pytest.mark.parametrize("size", SIZES, ids=lambda s: f"{s[0]}x{s[1]}")
def test_the_goal_figures_stay_whole_beside_a_docked_editor(tmp_path, monkeypatch, size):
    app = make_app(tmp_path, monkeypatch, size)
    try:
        app.open_campaign(SPRINGY)
        frame(app)
        screen = app.screen
        screen.loop.answer("look")
        vehicle = screen.play.vehicle_to_wire()
        screen.play.session.do(SetNetwork(vehicle, ENTRIES[SPRINGY].solution, "blueprint"))
        screen.dock.mode = "docked"
        screen.open_editor(vehicle)
        while screen.world.goal_status.state == "running":  # the widest strip: GOAL MET
            screen.world.step()
        assert screen.world.goal_status.state == "met"
        strip = screen.loop.draw_figures(app.window)
        view = pygame.Rect(screen.camera.viewport)
        assert inside(strip, view), (strip, view)
        assert not strip.colliderect(screen.editor.rect)
        # and a message over the world view wraps to the view, not under the editor
        screen.control.say("A message long enough to need several lines here. " * 3)
        frame(app)
        message = screen.control.message.image.rect
        assert view.left <= message.left and message.right <= view.right, (message, view)
    finally:
        app.screen.close()
        app.stop_background()


def keyframed_level(tmp_path):
    """The (editable) sandbox with a prop under keyframe control: the control panel's
    fullest form."""
    level = load_level(LEVELS_DIR / "sandbox.toml")
    data = level.model_dump(mode="json", by_alias=True, exclude_none=True)
    data["props"] = [
        {
            "name": "ghost",
            "shape": {"circle": 12.0},
            "position": [100.0, 400.0],
            "control": "keyframes",
            "keyframes": [
                {"time": 0.0, "position": [100.0, 400.0]},
                {"time": 4.0, "position": [900.0, 400.0]},
            ],
        }
    ]
    path = tmp_path / "ghost.toml"
    save_level(level_from_data(data, str(path)), path)
    return path


@pytest.mark.parametrize("size", SIZES, ids=lambda s: f"{s[0]}x{s[1]}")
def test_every_control_panel_button_is_in_view_with_keyframes_in_an_editable_level(
    tmp_path, monkeypatch, size
):
    app = make_app(tmp_path, monkeypatch, size)
    try:
        app.open_level(keyframed_level(tmp_path))
        frame(app)
        screen = app.screen
        control = screen.control
        assert screen.play.editable and control.keyframes is not None and "open" in control.tools
        window = pygame.Rect((0, 0), size)
        panel = control.panel.rect
        assert inside(panel, window) and panel.bottom == window.bottom
        widgets = [
            w for w in control.panel.get_container().elements if w.visible and w.rect.width > 0
        ]
        widgets.append(control.blueprint)
        assert len(widgets) >= 30  # the buttons, fields and toggles all counted
        for widget in widgets:
            assert inside(widget.rect, panel), (widget, widget.rect, panel)
        for a, b in itertools.combinations(widgets, 2):
            assert not a.rect.colliderect(b.rect), (a, b)
        # the world view and the active object panel give the control panel its room
        assert pygame.Rect(screen.camera.viewport).bottom <= panel.top
        inspector = screen.inspector
        assert inspector.panel.rect.bottom <= panel.top
        for widget in (inspector.set, inspector.value, inspector.apply):
            assert inside(widget.rect, inspector.panel.rect)
    finally:
        app.screen.close()
        app.stop_background()
