"""The ghost of the future in the window: while the player changes something in a paused world
(types a value and has not applied it, slides it, drags a transfer-function point or an
object), the view shows where every vehicle would go with the change beside where it goes
without it; the live world is never touched, and nothing is computed when nothing is pending."""

import time

import numpy as np
import pygame
import pygame_gui
import pytest

from tests.conftest import LEVELS
from tests.frontend_util import frame, press
from vehicles.commands import EditNetwork, Move, Session, SetSensor
from vehicles.explain.ghost import Foresight
from vehicles.frontend.ghost_view import WITH_CHANGE
from vehicles.network.edits import SetParams, SetWire
from vehicles.play.ghosting import GHOST_EVERY, Ghosting
from vehicles.run.service import Run

pytestmark = pytest.mark.slow  # drives a window

STEPS = 250  # 5 s at the levels' 0.02 s step
NARROW_GAP = 9  # the campaign's index of "The narrow gap"
AVOID_RANGE = "[0, 60]"  # typed for the avoid node, whose range is [0, 150]


def narrow_gap(app, steps=40):
    """Campaign level 10 with its editor open on the avoid node, paused after ``steps``."""
    app.open_campaign(NARROW_GAP)
    screen = app.screen
    if screen.loop is not None:
        screen.loop.show_card(False)
    screen.play.step(steps)
    frame(app)
    assert screen.clock.paused
    screen.open_editor("seeker")
    screen.editor.selection.choose({"avoid"})
    frame(app)
    return screen, screen.editor


def real_future(world, change=(), steps=STEPS):
    """A copy of ``world`` with ``change`` applied, run as the live run does: every moving
    object's positions, one row a step (the start first)."""
    copy = world.copy()
    run = Run(Session.going_on(copy.origin, copy))
    for command in change:
        run.do(command)
    paths = [copy.bodies.position.copy()]
    run.observers.append(lambda w: paths.append(w.bodies.position.copy()))
    run.step(steps)
    return np.array(paths)


def whole(pixel):
    return (int(pixel[0]), int(pixel[1]))


def press_at(app, pixel):
    frame(app, pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=whole(pixel), button=1))


def move_to(app, pixel):
    pos = whole(pixel)
    frame(app, pygame.event.Event(pygame.MOUSEMOTION, pos=pos, rel=(1, 1), buttons=(1, 0, 0)))


def release_at(app, pixel):
    frame(app, pygame.event.Event(pygame.MOUSEBUTTONUP, pos=whole(pixel), button=1))


def counted(monkeypatch):
    """Count every call of the ghost's future-making."""
    calls = []
    for name in ("ghost", "without"):
        real = getattr(Foresight, name)

        def spy(self, *args, real=real, name=name, **kwargs):
            calls.append(name)
            return real(self, *args, **kwargs)

        monkeypatch.setattr(Foresight, name, spy)
    return calls


def test_a_typed_unapplied_range_shows_the_future_a_copy_with_it_applied_takes(app):
    screen, editor = narrow_gap(app)
    world = screen.world
    before, network = world.state_hash(), world.network_of("seeker")
    editor.fields.entries["range"].set_text(AVOID_RANGE)  # typed, not applied
    frame(app)
    ghost = screen.foresee.ghosting.ghost
    assert ghost is not None and ghost.first is not None
    change = [EditNetwork("seeker", SetParams("avoid", {"range": [0, 60]}), "blueprint")]
    assert np.array_equal(ghost.with_change.paths, real_future(world, change))
    assert np.array_equal(ghost.without.paths, real_future(world))
    assert list(ghost.with_change.names) == [o.name for o in world.moving]
    # the live world is as it was: not stepped, not edited
    assert world.state_hash() == before and world.network_of("seeker") == network
    # and the view draws it, faint, over the world
    layer = screen.foresee.layer.surface
    assert layer is not None
    x, y = screen.camera.viewport[:2]
    path = screen.camera.to_screen(ghost.with_change.path("seeker")) - (x, y)
    drawn = [layer.get_at((int(px), int(py))) for px, py in path[5:50:5]]
    assert any(tuple(c) == WITH_CHANGE for c in drawn)


def test_nothing_is_computed_when_nothing_is_pending(app, monkeypatch):
    calls = counted(monkeypatch)
    screen, editor = narrow_gap(app)
    for _ in range(10):
        frame(app)
    editor.fields.entries["range"].set_text("[0, 150]")  # what it is already: no change
    editor.fields.entries["steepness"].set_text("not a number")  # does not read: skipped
    for _ in range(5):
        frame(app)
    assert calls == [] and screen.foresee.ghosting.ghost is None
    editor.fields.entries["steepness"].set_text("2")
    editor.fields.entries["range"].set_text(AVOID_RANGE)
    frame(app)
    assert calls and screen.foresee.ghosting.ghost is not None
    press(app, editor.fields.apply_button)  # applied: nothing pending any more
    assert screen.world.network_of("seeker").node("avoid").params["range"] == [0, 60]
    calls.clear()
    for _ in range(5):
        frame(app)
    assert calls == [] and screen.foresee.ghosting.ghost is None


def test_the_ghost_is_not_made_while_the_world_runs(app, monkeypatch):
    screen, editor = narrow_gap(app)
    calls = counted(monkeypatch)
    screen.clock.toggle()  # running
    editor.fields.entries["range"].set_text(AVOID_RANGE)
    for _ in range(5):
        frame(app)
    assert calls == [] and screen.foresee.ghosting.ghost is None
    screen.clock.toggle()  # paused again: the ghost follows
    frame(app)
    assert screen.foresee.ghosting.ghost is not None


def test_a_slider_moved_is_a_pending_change(app):
    screen, editor = narrow_gap(app)
    slider = editor.fields.sliders["steepness"]
    slider.set_current_value(5.0)
    moved = pygame_gui.UI_HORIZONTAL_SLIDER_MOVED
    frame(app, pygame.event.Event(moved, ui_element=slider, value=5.0))
    assert editor.fields.texts()["steepness"] == "5"
    ghost = screen.foresee.ghosting.ghost
    assert ghost is not None and ghost.first is not None
    change = [EditNetwork("seeker", SetParams("avoid", {"steepness": 5}), "blueprint")]
    assert np.array_equal(ghost.with_change.paths, real_future(screen.world, change))


def test_dragging_an_object_in_a_paused_world_shows_its_future_from_there(app):
    screen, _editor = narrow_gap(app)
    screen.close_editor()
    frame(app)
    world = screen.world
    start = world.copy()
    (x, y), _ = world.pose("seeker")
    pixel = screen.camera.point_to_screen((x, y))
    target = screen.camera.point_to_screen((x + 60, y + 40))
    seen = []
    real_follow = screen.foresee.ghosting.follow

    def follow(world_asked, change, scheduled=()):
        seen.append((world_asked is world, list(change)))
        return real_follow(world_asked, change, scheduled)

    screen.foresee.ghosting.follow = follow
    press_at(app, pixel)
    for k in range(1, 4):
        p = (pixel[0] + (target[0] - pixel[0]) * k / 3, pixel[1] + (target[1] - pixel[1]) * k / 3)
        move_to(app, p)
    time.sleep(GHOST_EVERY)  # the last position's ghost is due now
    frame(app)
    ghost = screen.foresee.ghosting.ghost
    assert ghost is not None and ghost.parted["seeker"] == world.step_count
    asked_live, change = seen[-1]
    assert not asked_live  # a copy of the world as it was before the drag
    [move] = change
    assert isinstance(move, Move) and move.object == "seeker"
    assert np.array_equal(ghost.without.paths, real_future(start))
    assert np.array_equal(ghost.with_change.paths, real_future(start, [move]))
    release_at(app, p)
    frame(app)
    assert screen.foresee.ghosting.ghost is None  # the drag is over: nothing pending


def test_dragging_a_transfer_point_shows_its_ghost(app):
    app.open_level(LEVELS / "braitenberg-3a.toml")
    screen = app.screen
    screen.play.step(20)
    name = next(o.name for o in screen.world.objects if o.has_network)
    screen.open_editor(name)
    editor = screen.editor
    editor.selection.choose({"left_wire"})
    frame(app)
    graph = editor.graph
    assert graph is not None
    first = graph.points[0]
    start = graph.to_screen(*first)
    press_at(app, start)
    end = (start[0], start[1] + 30)
    move_to(app, end)
    assert graph.dragging is not None
    [command] = editor.pending()
    assert command.edit.params["points"][0] == graph.points[0] != first
    assert screen.foresee.ghosting.ghost is not None
    release_at(app, end)
    frame(app)
    assert editor.network().node("left_wire").params["points"][0] != first  # applied
    assert screen.foresee.ghosting.ghost is None


def test_the_ghost_button_sets_how_far_it_looks(app):
    screen, editor = narrow_gap(app)
    button = screen.control.tools["ghost"]
    assert button.text == "Ghost 5 s"
    press(app, button)
    assert button.text == "Ghost 10 s" and screen.view.options.ghost_seconds == 10
    editor.fields.entries["range"].set_text(AVOID_RANGE)
    frame(app)
    ghost = screen.foresee.ghosting.ghost
    assert ghost is not None and ghost.with_change.made == 2 * STEPS
    press(app, button)
    assert button.text == "Ghost off"
    frame(app)
    assert screen.foresee.ghosting.ghost is None


class FakeClock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def test_the_ghost_follows_a_change_at_most_twenty_times_a_second():
    from vehicles.level.io import load_level

    level = load_level(LEVELS / "campaign" / "10-narrow-gap.toml")
    world = Session(level).world
    clock = FakeClock()
    ghosting = Ghosting(seconds=0.5, clock=clock)

    def change(value):
        return [EditNetwork("seeker", SetParams("avoid", {"range": [0, value]}), "blueprint")]

    assert ghosting.follow(world, change(60)) is not None and ghosting.made == 1
    clock.now += GHOST_EVERY / 2
    first = ghosting.ghost
    assert ghosting.follow(world, change(70)) is first and ghosting.waiting  # not yet due
    clock.now += GHOST_EVERY
    assert ghosting.follow(world, change(70)) is not first and ghosting.made == 2
    assert not ghosting.waiting
    clock.now += GHOST_EVERY
    ghosting.follow(world, change(70))
    assert ghosting.made == 2  # the same change of the same world: nothing to compute
    clock.now += GHOST_EVERY
    assert ghosting.follow(world, change(-5)) is None  # a range the network refuses
    assert ghosting.follow(world, None) is None and ghosting.made == 3


def test_a_wire_typed_is_pending_unless_the_levels_rules_refuse_the_change(app):
    screen, editor = narrow_gap(app)
    network = editor.network()
    index = next(i for i, c in enumerate(network.connections) if c.source == "left_range")
    fixed = next(i for i, c in enumerate(network.connections) if c.source == "love.out0")
    editor.selection.choose(wire=fixed)  # into the fixed arbitrate: the rules refuse it
    editor.fields.entries["scale"].set_text("0.5")
    assert editor.pending() is None
    editor.selection.choose(wire=index)
    editor.fields.entries["scale"].set_text("0.5")
    [command] = editor.pending()
    assert command == EditNetwork("seeker", SetWire(index, 0.5, 0.0), "blueprint")
    frame(app)
    assert screen.foresee.ghosting.ghost is not None
    editor.selection.choose({"left_range"})  # a sensor: the level keeps it as it is
    editor.fields.entries["range"].set_text("[0, 90]")
    assert editor.pending() is None


def test_a_sensor_typed_is_a_pending_change_for_its_blueprint(app):
    app.open_level(LEVELS / "paper-path-finding.toml")
    screen = app.screen
    screen.play.step(30)
    screen.open_editor("seeker1")
    editor = screen.editor
    editor.selection.choose({"left_range"})
    frame(app)
    editor.fields.entries["range"].set_text("[0, 20]")
    [command] = editor.pending()
    assert command == SetSensor("seeker", "left_range", "range", [0, 20])
    frame(app)
    ghost = screen.foresee.ghosting.ghost
    assert ghost is not None and ghost.first is not None
    assert np.array_equal(ghost.with_change.paths, real_future(screen.world, [command]))
