"""The play window as a new player meets it: the briefing comes back when asked for, Esc
closes the topmost thing first, and the puzzle maker keeps what was typed in it."""

import pygame
import pytest
from frontend_util import click, frame, key, press, type_into

from tests.conftest import LEVELS
from vehicles.campaign.progress import ProgressStore
from vehicles.frontend.app import App
from vehicles.frontend.screens.title import SANDBOX_LEVEL, TitleScreen

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

SECOND = 1  # a campaign level with a briefing and a hint


@pytest.fixture
def app(tmp_path, monkeypatch):
    monkeypatch.setenv("VEHICLES_DATA_DIR", str(tmp_path))
    application = App((1280, 720))
    application.progress = ProgressStore(tmp_path / "progress.json")
    yield application
    application.screen.close()
    application.stop_background()


def started(app, index=SECOND):
    app.open_campaign(index)
    screen = app.screen
    frame(app)
    key(app, pygame.K_SPACE, " ")  # the briefing's Start
    for _ in range(5):
        frame(app)
    assert screen.loop.showing is None and not screen.clock.paused
    return screen


def test_b_and_the_briefing_button_bring_the_briefing_and_the_hint_back_mid_level(app):
    screen = started(app)
    time = screen.world.time
    key(app, pygame.K_b, "b")
    assert screen.loop.showing == "briefing" and screen.clock.paused
    frame(app)
    assert screen.world.time == time  # the world waits while the card is up
    press(app, screen.loop.card.by_name["hint"])
    texts = " ".join(block.text for block in screen.loop.card.blocks)
    assert f"Hint: {screen.puzzle.level.hint}" in texts
    key(app, pygame.K_SPACE, " ")  # Start goes on with the run
    assert screen.loop.showing is None and not screen.clock.paused
    press(app, screen.control.tools["briefing"])
    assert screen.loop.showing == "briefing"
    texts = " ".join(block.text for block in screen.loop.card.blocks)
    assert "Hint:" in texts  # once asked for, the hint stays on the card


def test_a_level_that_is_no_puzzle_says_it_has_no_briefing(app):
    app.open_level(SANDBOX_LEVEL, sandbox=True)
    screen = app.screen
    frame(app)
    assert "briefing" not in screen.control.tools
    key(app, pygame.K_b, "b")
    assert "no briefing" in screen.control.message.text


def test_esc_closes_the_help_then_the_editor_then_leaves(app):
    screen = started(app)
    screen.open_editor()
    key(app, pygame.K_F1)
    assert screen.help.alive() and screen.editor is not None
    key(app, pygame.K_ESCAPE)
    assert screen.help is None and screen.editor is not None  # the help first
    key(app, pygame.K_SPACE, " ")  # keys work again once the help is gone
    key(app, pygame.K_ESCAPE)
    assert screen.editor is None and app.screen is screen  # then the editor
    key(app, pygame.K_ESCAPE)
    assert isinstance(app.screen, TitleScreen)  # then back to the levels


def test_esc_dismisses_a_question_before_anything_else(app):
    screen = started(app)
    screen.reset()
    screen.open_editor()
    screen.questions.ask_restore_level()
    key(app, pygame.K_ESCAPE)
    assert screen.questions.restore_level is None and screen.editor is not None
    assert not screen.play.edited  # nothing was restored or thrown away


def test_the_puzzle_maker_keeps_what_was_typed_across_placing_a_goal(app):
    app.open_level(SANDBOX_LEVEL, sandbox=True)
    screen = app.screen
    frame(app)
    press(app, screen.control.tools["puzzle"])
    maker = screen.maker
    maker.title.set_text("Round the block")
    maker.parts.set_text("7")
    maker.time_limit.set_text("42")
    maker.types["love"].set_state(False)
    press(app, maker.place)
    assert screen.maker is None and screen.pointer.placing == "region"
    click(app, screen.camera.point_to_screen((700, 300)))
    again = screen.maker
    assert again is not None and again is not maker
    assert again.region.selected_option[0] == "goal1"  # the new region chosen
    assert (again.title.get_text(), again.parts.get_text()) == ("Round the block", "7")
    assert again.time_limit.get_text() == "42" and not again.types["love"].is_checked


def test_a_refused_field_gives_the_keyboard_back(app):
    app.open_level(SANDBOX_LEVEL, sandbox=True)
    screen = app.screen
    frame(app)
    type_into(app, screen.control.ticks, "0")
    frame(app)  # the entry's Enter arrives as an event of its own
    assert "Refused" in screen.control.message.text
    assert not screen.control.ticks.is_focused
    before = screen.control.ticks.get_text()
    key(app, pygame.K_SPACE, " ")  # a shortcut, not typing
    assert not screen.clock.paused and screen.control.ticks.get_text() == before


def test_the_scope_starts_afresh_when_the_run_starts_again(app):
    app.open_level(LEVELS / "paper-path-finding.toml")
    screen = app.screen
    frame(app)
    screen.open_editor("seeker1")
    editor = screen.editor
    editor.selection.choose({"avoid"})
    key(app, pygame.K_SPACE, " ")
    for _ in range(30):
        frame(app)
    before = len(editor.plot.trace)
    assert before > 10
    key(app, pygame.K_r, "r")  # Reset (Retry on a result card is the same)
    frame(app)
    assert len(screen.editor.plot.trace) <= 3 < before  # only the frames since the Reset


def test_the_puzzle_maker_audits_a_puzzle_before_saving_it(app):
    app.open_level(SANDBOX_LEVEL, sandbox=True)
    screen = app.screen
    frame(app)
    press(app, screen.control.tools["vehicle"])
    click(app, screen.camera.point_to_screen((200, 400)))
    press(app, screen.control.tools["puzzle"])
    press(app, screen.maker.place)
    click(app, screen.camera.point_to_screen((400, 400)))  # a goal right ahead of it
    maker = screen.maker
    path = screen.play.level_path(maker.path.get_text())
    press(app, maker.save)
    assert maker.audit is not None and not path.exists()  # nothing written while it audits
    assert maker.audit.wait(60)
    frame(app)
    said = maker.message.text
    assert path.exists() and said.startswith(f"Saved the puzzle as {path}.")
    assert "60 random networks within its rules tried:" in said and "solve it (" in said
