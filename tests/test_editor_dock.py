"""The network editor docked beside the world, at the usual window size and the smallest: the
whole diagram in view, a compact toolbar that leaves the diagram most of the dock, and its
menus driven with real events."""

import pygame
import pytest
from frontend_util import frame, key, press

from vehicles.campaign.entries import load_campaign
from vehicles.campaign.progress import ProgressStore
from vehicles.commands import SetNetwork
from vehicles.frontend.app import MIN_WINDOW, App
from vehicles.frontend.editor.diagram import BOX_WIDTH, diagram
from vehicles.frontend.widgets import GAP, ROW_HEIGHT
from vehicles.resources import CAMPAIGN_FILE

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

SIZES = [(1280, 720), MIN_WINDOW]
ENTRIES = load_campaign(CAMPAIGN_FILE)
SPRINGY = next(i for i, e in enumerate(ENTRIES) if e.key.endswith("springy.toml"))
TWO_ROWS = 2 * (ROW_HEIGHT + GAP) + GAP  # pixels: the compact toolbar's height


@pytest.fixture(params=SIZES, ids=lambda s: f"{s[0]}x{s[1]}")
def app(request, tmp_path, monkeypatch):
    monkeypatch.setenv("VEHICLES_DATA_DIR", str(tmp_path))
    application = App(request.param)
    application.progress = ProgressStore(tmp_path / "progress.json")
    yield application
    application.screen.close()
    application.stop_background()


def docked_springy(app):
    """Level 13-springy with its reference solution wired, the editor docked by its View
    button (cover, see-through, docked)."""
    app.open_campaign(SPRINGY)
    frame(app)
    screen = app.screen
    screen.loop.answer("look")
    vehicle = screen.play.vehicle_to_wire()
    screen.play.session.do(SetNetwork(vehicle, ENTRIES[SPRINGY].solution, "blueprint"))
    screen.open_editor(vehicle)
    for _ in range(2):
        press(app, screen.editor.toolbar.view_button)
    assert screen.editor.view_mode == "docked"
    frame(app)
    return screen, screen.editor


def box_rects(editor):
    """Each box's rectangle on the screen."""
    rects = {}
    for box in diagram(editor.ports(), editor.network()):
        x, y = editor.to_screen(box.x, box.y)
        far = editor.to_screen(box.x + BOX_WIDTH, box.y + box.height)
        rects[box.name] = pygame.Rect(x, y, far[0] - x, far[1] - y)
    return rects


def test_every_box_of_the_docked_diagram_is_inside_it(app):
    _screen, editor = docked_springy(app)
    area = editor.area()
    rects = box_rects(editor)
    kinds = {b.kind for b in diagram(editor.ports(), editor.network())}
    assert kinds == {"sensor", "node", "effector"}
    outside = {name: r for name, r in rects.items() if not area.contains(r)}
    assert not outside, (outside, area)
    # panned away, Home brings it all back
    for _ in range(10):
        key(app, pygame.K_RIGHT)
    assert not all(area.contains(r) for r in box_rects(editor).values())
    key(app, pygame.K_HOME)
    assert all(area.contains(r) for r in box_rects(editor).values())


def widgets_of(panel):
    return list(panel.get_container().elements)


def test_the_docked_toolbar_is_two_rows_and_leaves_the_diagram_most_of_the_dock(app):
    _screen, editor = docked_springy(app)
    toolbar = editor.toolbar.panel.rect
    assert toolbar.height <= TWO_ROWS
    assert editor.area().height > editor.rect.height / 2
    tools = widgets_of(editor.toolbar.panel)
    assert tools and all(toolbar.contains(w.rect) for w in tools)
    for a in tools:  # none overlaps another
        assert not any(a is not b and a.rect.colliderect(b.rect) for b in tools)
    for button in (
        editor.toolbar.undo_button,
        editor.toolbar.redo_button,
        editor.toolbar.view_button,
    ):
        assert button.tool_tip_text  # short buttons say what they do


def open_list(app, menu):
    press(app, menu)
    state = menu.current_state
    assert state is menu.menu_states["expanded"]
    return state.options_selection_list


def pick(app, menu, option):
    listed = open_list(app, menu)
    items = listed.item_list_container.elements
    press(app, next(item for item in items if item.text == option))


def test_the_docked_toolbar_menus_add_a_node_and_fork(app):
    screen, editor = docked_springy(app)
    listed = open_list(app, editor.toolbar.add_menu)
    assert pygame.Rect((0, 0), app.window.get_size()).contains(listed.rect)
    press(app, editor.toolbar.add_menu)  # closed again
    before = {n.id for n in editor.network().nodes}
    pick(app, editor.toolbar.add_menu, "transfer")
    added = {n.id for n in editor.network().nodes} - before
    assert [editor.network().node(n).type for n in added] == ["transfer"]
    assert editor.toolbar.add_menu.selected_option[0] == "+ node"  # the menu shows its title again
    shared = screen.world.network_of(editor.vehicle)
    pick(app, editor.toolbar.more_menu, "Fork vehicle")
    assert "network of its own" in editor.message.text
    assert screen.world.network_of(editor.vehicle) == shared


def test_the_more_menu_options_are_whole_and_switch_whom_edits_touch(app):
    from vehicles.frontend.widgets import STATUS_FONT, STATUS_FONT_SIZE

    _screen, editor = docked_springy(app)
    listed = open_list(app, editor.toolbar.more_menu)
    font = pygame.font.Font(STATUS_FONT, STATUS_FONT_SIZE)
    items = listed.item_list_container.elements
    assert all(font.size(item.text)[0] <= item.rect.width for item in items)
    press(app, editor.toolbar.more_menu)  # closed again
    assert editor.scope == "blueprint"  # under a level's rules
    pick(app, editor.toolbar.more_menu, "Edit: 1 vehicle")
    assert editor.scope == "vehicle"
    pick(app, editor.toolbar.more_menu, "Edit: blueprint")
    assert editor.scope == "blueprint"


def test_the_node_menu_lists_only_allowed_types_and_says_which_those_are(app):
    from vehicles.frontend.editor.toolbar import LOCKED
    from vehicles.frontend.widgets import STATUS_FONT, STATUS_FONT_SIZE

    _screen, editor = docked_springy(app)  # the springy level allows transfer nodes only
    listed = open_list(app, editor.toolbar.add_menu)
    items = listed.item_list_container.elements
    assert [item.text for item in items] == ["+ node", "transfer", LOCKED]
    font = pygame.font.Font(STATUS_FONT, STATUS_FONT_SIZE)
    cut = [(i.text, i.rect.width) for i in items if font.size(i.text)[0] > i.rect.width]
    assert not cut, cut
    press(app, editor.toolbar.add_menu)  # closed again
    before = editor.network()
    pick(app, editor.toolbar.add_menu, LOCKED)
    assert editor.network() == before
    assert editor.message.text == "This level allows these node types only: transfer"


def test_the_next_level_opens_the_editor_the_way_the_player_last_chose(app):
    docked_springy(app)
    app.open_campaign(0)
    screen = app.screen
    screen.loop.answer("look")
    screen.open_editor(screen.play.vehicle_to_wire())
    assert screen.editor.view_mode == "docked"
