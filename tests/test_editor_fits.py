"""The network editor fits: at the smallest, the usual and a large window, in every view mode,
every box of every shipped network (levels and reference solutions) lies inside the diagram
once fitted, and every field and button of the panels below it is visible and whole."""

import warnings

import pygame
import pytest
from frontend_util import frame

from tests.conftest import LEVELS
from vehicles.campaign.entries import load_campaign
from vehicles.commands import SetNetwork
from vehicles.frontend.app import MIN_WINDOW, App
from vehicles.frontend.editor.diagram import diagram
from vehicles.frontend.editor.toolbar import VIEW_MODES
from vehicles.frontend.widgets import STATUS_FONT, STATUS_FONT_SIZE
from vehicles.network.edits import AddNode, Connect
from vehicles.resources import CAMPAIGN_FILE

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

SIZES = [MIN_WINDOW, (1280, 720), (1920, 1080)]
ENTRIES = load_campaign(CAMPAIGN_FILE)
SOLUTIONS = {entry.level_path.resolve(): entry.solution for entry in ENTRIES}
SHIPPED = sorted(p for p in LEVELS.glob("*.toml") if p.name != "campaign.toml")
SHIPPED += sorted((LEVELS / "campaign").glob("*.toml"))
TOO_SMALL = "Label Rect is too small"
MIN_DIAGRAM_SHARE = 0.2  # of the editor's height the diagram keeps beside the tallest panel


@pytest.fixture(params=SIZES, ids=lambda s: f"{s[0]}x{s[1]}")
def app(request):
    application = App(request.param)
    yield application
    application.screen.close()
    application.stop_background()


def opened(app, path, solved):
    """The level open (its briefing answered); with its reference solution wired when
    ``solved``. Returns the play screen and a vehicle of each blueprint with a network."""
    app.open_level(path)
    frame(app)
    screen = app.screen
    if screen.loop is not None:
        screen.loop.answer("look")
    world = screen.world
    vehicles = {}
    for obj in world.objects:
        if obj.controller >= 0 and obj.blueprint not in vehicles:
            vehicles[obj.blueprint] = obj.name
    if solved:
        wired = screen.play.vehicle_to_wire()
        screen.play.session.do(SetNetwork(wired, SOLUTIONS[path.resolve()], "blueprint"))
        vehicles = {world.by_name[wired].blueprint: wired}
    return screen, list(vehicles.values())


def editor_in(app, screen, vehicle, mode):
    app.editor_mode = screen.dock.mode = mode
    screen.open_editor(vehicle)
    assert screen.editor is not None and screen.editor.view_mode == mode
    return screen.editor


def outside(editor):
    """The boxes not wholly inside the visible diagram."""
    area = editor.area()
    boxes = diagram(editor.ports(), editor.network())
    return [b.name for b in boxes if not area.contains(editor.view.box_rect(b))]


def test_every_box_of_every_shipped_network_fits_in_every_view_mode(app):
    networks = 0
    for path in SHIPPED:
        for solved in (False, True) if path.resolve() in SOLUTIONS else (False,):
            screen, vehicles = opened(app, path, solved)
            for vehicle in vehicles:
                for mode in VIEW_MODES:
                    editor = editor_in(app, screen, vehicle, mode)
                    assert not outside(editor), (path.name, solved, vehicle, mode, editor.area())
                networks += 1
            screen.close_editor()
    assert networks >= len(SHIPPED) + len(SOLUTIONS)


def test_level_6_docked_keeps_its_motors_in_view_as_arbitrate_is_added_and_wired(app):
    screen, (vehicle,) = opened(app, LEVELS / "campaign" / "06-arbitrate.toml", solved=False)
    editor = editor_in(app, screen, vehicle, "docked")
    for edit in (  # the level starts with love and avoid summed at the motors
        AddNode("arbitrate", id="arbitrate"),
        Connect("love.out0", "arbitrate.seek0"),
        Connect("avoid.out0", "arbitrate.avoid0"),
        Connect("arbitrate.out0", "left_motor"),
    ):
        assert editor.apply(edit), editor.message.text
        assert not outside(editor), (edit, outside(editor))


def widget_problems(editor, window):
    """What is wrong with the panel's widgets: outside the panel, the editor or the window,
    overlapping another, or with a name wider than its label."""
    fields = editor.fields
    inner = fields.panel.get_container().get_rect()
    font = pygame.font.Font(STATUS_FONT, STATUS_FONT_SIZE)
    problems = []
    widgets = fields.widgets()
    for w in widgets:
        for name, room in (("panel", inner), ("editor", editor.rect), ("window", window)):
            if not room.contains(w.rect):
                problems.append((type(w).__name__, getattr(w, "text", ""), "outside the " + name))
        for other in widgets:
            if other is not w and w.rect.colliderect(other.rect):
                problems.append((type(w).__name__, getattr(w, "text", ""), "overlaps"))
    for name, label in fields.labels.items():
        if font.size(label.text)[0] > label.rect.width:
            problems.append((name, "cut"))
    if editor.area().height < editor.rect.height * MIN_DIAGRAM_SHARE:
        problems.append(("diagram", editor.area().height, "crushed by the panel"))
    return problems


def every_selection(editor):
    """Each node, each wire, each sensor and effector of the editor's network, to select."""
    network = editor.network()
    yield from ({"names": {n.id}} for n in network.nodes)
    yield from ({"wire": i} for i in range(len(network.connections)))
    obj = editor.world.by_name[editor.vehicle]
    yield from ({"names": {p.name}} for p in (*obj.sensors, *obj.effectors))


def test_every_panel_of_every_shipped_network_is_whole_in_every_view_mode(app):
    window = pygame.Rect((0, 0), app.window.get_size())
    seen = set()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for path in SHIPPED:
            for solved in (False, True) if path.resolve() in SOLUTIONS else (False,):
                screen, vehicles = opened(app, path, solved)
                for vehicle in vehicles:
                    for mode in ("overlay", "docked"):  # see-through is laid out as cover
                        editor = editor_in(app, screen, vehicle, mode)
                        for chosen in every_selection(editor):
                            editor.selection.choose(**chosen)
                            shown = (mode, tuple(f.label for f in editor.fields.fields))
                            if shown in seen and "wire" not in chosen:
                                continue
                            seen.add(shown)
                            problems = widget_problems(editor, window)
                            assert not problems, (path.name, vehicle, mode, chosen, problems)
                screen.close_editor()
    too_small = [str(w.message) for w in caught if TOO_SMALL in str(w.message)]
    assert not too_small, too_small[:3]
