"""An open drop-down list keeps the mouse wheel (the world behind it does not zoom, nor the
editor's diagram) and opens inside the window, in the editor and in the panels."""

import pygame
import pytest
from frontend_util import click, frame, press

from tests.conftest import LEVELS
from vehicles.frontend.app import MIN_WINDOW, App

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

SIZES = [MIN_WINDOW, (1280, 720), (1920, 1080)]
ARBITRATE = LEVELS / "campaign" / "06-arbitrate.toml"


@pytest.fixture(params=SIZES, ids=lambda s: f"{s[0]}x{s[1]}")
def app(request):
    application = App(request.param)
    yield application
    application.screen.close()
    application.stop_background()


def opened_level(app):
    app.open_level(ARBITRATE)
    frame(app)
    screen = app.screen
    screen.loop.answer("look")
    return screen


def open_list(app, menu):
    """Open a menu; its list's rectangle."""
    press(app, menu)
    state = menu.current_state
    assert state is menu.menu_states["expanded"]
    return state.options_selection_list.rect


def wheel_over(app, pixel):
    pygame.mouse.set_pos(pixel)
    frame(app, pygame.event.Event(pygame.MOUSEMOTION, pos=pixel, rel=(0, 0), buttons=(0, 0, 0)))
    wheel = pygame.event.Event(
        pygame.MOUSEWHEEL, x=0, y=1, precise_x=0.0, precise_y=1.0, flipped=False
    )
    frame(app, wheel)


def test_the_wheel_over_the_object_panel_s_open_lists_never_zooms_the_world(app):
    screen = opened_level(app)
    window = pygame.Rect((0, 0), app.window.get_size())
    click(app, screen.camera.point_to_screen(screen.world.pose("seeker")[0]))
    for menu in (screen.inspector.part, screen.inspector.field):
        listed = open_list(app, menu)
        assert window.contains(listed)
        zoom = screen.camera.zoom
        wheel_over(app, listed.center)
        assert screen.camera.zoom == zoom
        assert menu.current_state is menu.menu_states["expanded"]  # still open
        press(app, menu)  # closed again
    wheel_over(app, screen.camera.point_to_screen(screen.world.pose("seeker")[0]))
    assert screen.camera.zoom != zoom  # over the world, the wheel zooms it


def test_the_wheel_over_the_docked_editor_s_open_menus_zooms_neither_diagram_nor_world(app):
    screen = opened_level(app)
    app.editor_mode = screen.editor_mode = "docked"
    screen.open_editor(screen.play.vehicle_to_wire())
    editor = screen.editor
    if editor.toolbar.add_menu is None:
        pytest.skip("a dock this wide has the full toolbar: buttons, no menus")
    window = pygame.Rect((0, 0), app.window.get_size())
    for menu in (editor.toolbar.add_menu, editor.toolbar.more_menu):
        listed = open_list(app, menu)
        assert window.contains(listed) and editor.rect.contains(listed)
        zoom, diagram_zoom = screen.camera.zoom, editor.view.zoom
        wheel_over(app, listed.center)
        assert (screen.camera.zoom, editor.view.zoom) == (zoom, diagram_zoom)
        press(app, menu)  # closed again
    wheel_over(app, editor.area().center)
    assert editor.view.zoom != diagram_zoom  # over the diagram, the wheel zooms it
