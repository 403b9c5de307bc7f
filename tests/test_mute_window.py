"""Muting in the network editor: the Mute button and M mute the selected node or wire through
the one history, a puzzle's rules may refuse it, and muted parts are drawn dimmed and read as
held (a muted node's output 0, a wire leaving it its offset, a muted wire 0)."""

import pygame
import pytest

from tests.conftest import LEVELS
from tests.frontend_util import frame, key, press
from vehicles.frontend.editor.diagram import diagram
from vehicles.frontend.editor.drawing import MUTED_BOX
from vehicles.network.edits import Mute, SetWire

pytestmark = pytest.mark.slow  # drives a window

LEVEL = LEVELS / "paper-path-finding.toml"
NARROW_GAP = 9  # the campaign's index of "The narrow gap" (love and arbitrate are fixed)


def opened(app):
    app.open_level(LEVEL)
    screen = app.screen
    screen.play.step(30)
    frame(app)
    screen.open_editor("seeker1")
    return screen, screen.editor


def boxes(editor):
    return {b.name: b for b in diagram(editor.ports(), editor.network())}


def point_at(app, editor, pixel):
    """Move the pointer to a pixel of the diagram; what the editor says there."""
    pos = (int(pixel[0]), int(pixel[1]))
    pygame.mouse.set_pos(pos)
    frame(app, pygame.event.Event(pygame.MOUSEMOTION, pos=pos, rel=(0, 0), buttons=(0, 0, 0)))
    return editor.hovered


def wire_index(editor, source, target):
    return next(
        i
        for i, c in enumerate(editor.network().connections)
        if (c.source, c.target) == (source, target)
    )


def middle_of(editor, index):
    from vehicles.frontend.editor.geometry import wire_ends

    a, b = wire_ends(editor.network().connections[index], boxes(editor))
    sa, sb = editor.to_screen(*a), editor.to_screen(*b)
    return ((sa[0] + sb[0]) / 2, (sa[1] + sb[1]) / 2)


def test_the_mute_button_mutes_the_selected_node_through_the_history(app):
    screen, editor = opened(app)
    editor.selection.choose({"avoid"})
    button = editor.fields.mute_button
    assert button is not None and button.text == "Mute"
    press(app, button)
    assert editor.network().node("avoid").muted
    assert editor.message.text.startswith("avoid muted: its output is held at 0")
    assert editor.fields.mute_button.text == "Unmute"
    assert "(muted" in editor.fields.text
    _, last = screen.world.journal[-1]  # a command like every edit, as a replay keeps it
    assert last["edit"] == {"edit": "mute", "node": "avoid", "muted": True}
    key(app, pygame.K_z, "z", mod=pygame.KMOD_CTRL)
    assert not editor.network().node("avoid").muted
    key(app, pygame.K_z, "z", mod=pygame.KMOD_CTRL | pygame.KMOD_SHIFT)
    assert editor.network().node("avoid").muted
    press(app, editor.fields.mute_button)  # Unmute
    assert not editor.network().node("avoid").muted


def test_m_mutes_the_selected_wire_but_not_while_a_field_has_the_keyboard(app):
    _screen, editor = opened(app)
    index = wire_index(editor, "love.out0", "arbitrate.seek0")
    editor.selection.choose(wire=index)
    key(app, pygame.K_m, "m")
    assert editor.network().connections[index].muted
    press(app, editor.fields.entries["scale"])  # a field has the keyboard
    assert editor.fields.entries["scale"].is_focused
    key(app, pygame.K_m, "m")
    assert editor.network().connections[index].muted  # not unmuted: the key was the field's
    key(app, pygame.K_ESCAPE)  # leave the field
    assert app.screen.editor is editor
    editor.selection.choose()
    key(app, pygame.K_m, "m")
    assert editor.message.text.startswith("Select a node or a wire to mute it")


def test_muted_parts_are_drawn_dimmed_and_read_as_held(app):
    screen, editor = opened(app)
    leaving = wire_index(editor, "avoid.out0", "arbitrate.avoid0")
    assert editor.apply(SetWire(leaving, 1.0, 0.25))
    assert editor.apply(Mute(node="avoid"))
    seek = wire_index(editor, "love.out0", "arbitrate.seek0")
    assert editor.apply(Mute(wire=seek))
    editor.selection.choose()
    frame(app)
    box = boxes(editor)["avoid"]
    rect = editor.view.box_rect(box)
    assert app.window.get_at((rect.centerx, rect.bottom - 3))[:3] == MUTED_BOX
    out0 = editor.to_screen(*box.output_at(0))
    said = point_at(app, editor, out0)
    assert said.startswith("avoid.out0:") and said.endswith("= 0.000 (muted)"), said
    said = point_at(app, editor, middle_of(editor, leaving))
    assert said == "avoid.out0 -> arbitrate.avoid0: 0.250 (its source is muted: its offset only)"
    said = point_at(app, editor, middle_of(editor, seek))
    assert said == "love.out0 -> arbitrate.seek0: 0.000 (muted)"
    said = point_at(app, editor, (rect.centerx, rect.bottom - 3))
    assert said.startswith("avoid is muted")
    # the world's wires carry the same: what arbitrate's inputs read after a step
    screen.play.step(1)
    _, inputs, _ = editor.signals()
    slots = next(s for s in editor.ports().nodes if s.node_id == "arbitrate")
    reads = dict(zip(slots.inputs, inputs[slots.input_start :], strict=False))
    assert reads["avoid0"] == 0.25 and reads["seek0"] == 0.0


def test_a_puzzles_rules_refuse_muting_a_fixed_node_with_the_reason(app):
    app.open_campaign(NARROW_GAP)
    screen = app.screen
    if screen.loop is not None:
        screen.loop.show_card(False)
    screen.open_editor("seeker")
    editor = screen.editor
    editor.selection.choose({"love"})
    press(app, editor.fields.mute_button)
    assert not editor.network().node("love").muted
    assert editor.message.text.startswith("Refused: the node 'love' is fixed"), editor.message.text
    editor.selection.choose({"avoid"})
    key(app, pygame.K_m, "m")
    assert editor.network().node("avoid").muted
