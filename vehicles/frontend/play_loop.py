"""The play loop of a puzzle level: briefing card, heads-up display, result card.

Before the run: the briefing card (title, briefing, goal, rules; Start, Wire the network,
Levels). While it runs: the goal marked and the figures in the heads-up strip. When the
world decides the goal (met or failed), the run stops, the controller takes the result
(:meth:`~vehicles.play.controller.PlayController.take_result`: recorded in the player's
progress) and the result card shows the figures against par and earlier attempts: Retry
(Reset: from t = 0 with the player's network), Watch again (the same run, replayed from t = 0
and not recorded again), Next (the next campaign level) and Levels.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pygame
import pygame_gui

from vehicles.frontend.cards import (
    Card,
    briefing_blocks,
    histogram,
    result_blocks,
)
from vehicles.frontend.hud import Hud
from vehicles.play.puzzle import Puzzle
from vehicles.run.summary import Summary

if TYPE_CHECKING:
    from vehicles.frontend.screens.play import PlayScreen

BRIEFING_BUTTONS = (
    ("wire", "Wire it (N)", "Close this card and open the network editor"),
    ("start", "Start (Space)", "Close this card and run the world"),
    ("look", "Look first", "Close this card; the world waits until you press Run"),
    ("levels", "Levels", "Back to the level list"),
)
HINT_BUTTON = ("hint", "Hint", "Show the level's hint on this card")
WIRING_TIP = (
    "Drag from the dot on a box's right edge (an output) to the dot on another's left edge"
    " (an input) to wire them; the + buttons add nodes. Close the editor (N) and Run (Space)."
)
TIP_SECONDS = 20.0  # the wiring tip stays this long
RESULT_BUTTONS = (
    ("retry", "Retry (R)", "From t = 0 with your network, to change it and run again"),
    ("watch", "Watch again", "This run in the replay player: scrub, step, take over"),
    ("next", "Next level", "The next level of the campaign"),
    ("levels", "Levels", "Back to the level list"),
)


class PlayLoop:
    """The cards and heads-up display of one puzzle on a play screen.

    Args:
        screen: the play screen (its session, clock, view and editor).
        puzzle: the level's goal, rules and progress.
    """

    def __init__(self, screen: PlayScreen, puzzle: Puzzle) -> None:
        self.screen = screen
        self.puzzle = puzzle
        self.hud = Hud()
        self.card: Card | None = None
        # The card shown: "briefing", "result" or None. A level without a briefing (one from
        # before the campaign) starts as it always did, with no card.
        self.showing: str | None = "briefing" if puzzle.level.briefing else None
        self.score: Summary | None = None
        self.hinted = False  # the player asked for the hint
        self.earlier: list = []  # the attempts before the last recorded one

    # -- cards -----------------------------------------------------------------------------

    def layout(self) -> None:
        """(Re)build the card shown, in the middle of the world view."""
        if self.card is not None:
            self.card.kill()
            self.card = None
        if self.showing == "briefing":
            self.card = self._briefing()
        elif self.showing == "result" and self.score is not None:
            self.card = self._result(self.score)

    def _view(self) -> pygame.Rect:
        """Where cards go: over the world's area, a docked editor included."""
        return self.screen.world_area()

    def _briefing(self) -> Card:
        p = self.puzzle
        hint = p.level.hint if self.hinted else None
        blocks = briefing_blocks(p.title, p.briefing, p.goal_line(), p.rules_lines(), hint)
        buttons: tuple[tuple[str, str, str], ...] = BRIEFING_BUTTONS
        if p.level.hint and not self.hinted:
            buttons = (*BRIEFING_BUTTONS[:-1], HINT_BUTTON, BRIEFING_BUTTONS[-1])
        return Card(self.screen.app.manager, self._view(), blocks, buttons)

    def _result(self, score: Summary) -> Card:
        p = self.puzzle
        par = p.par()
        blocks = result_blocks(p.title, score, par, p.budget)
        mine = score.time_to_goal
        picture = histogram(self.earlier, mine, par.decision_time if par else None)
        card = Card(self.screen.app.manager, self._view(), blocks, RESULT_BUTTONS, picture)
        if p.next_entry() is None or not (score.met or p.progress().solved):
            card.by_name["next"].disable()
        return card

    def reopen_briefing(self) -> None:
        """The briefing card again, mid-level (B or the Briefing button): the world waits
        while it is up; Start goes on."""
        self.screen.clock.paused = True
        self.show("briefing")

    def show_card(self, shown: bool) -> None:
        """Show or hide the card (hidden while a dialog asks something over it)."""
        if self.card is None:
            return
        if shown:
            self.card.panel.show()
        else:
            self.card.panel.hide()

    def show(self, which: str | None) -> None:
        self.showing = which
        self.layout()

    def close(self) -> None:
        if self.card is not None:
            self.card.kill()
            self.card = None

    # -- the loop --------------------------------------------------------------------------

    def update(self) -> None:
        """Show the result when the goal is decided; a new run (Reset, undo) hides it."""
        play = self.screen.play
        if not self.screen.world.decided and play.decided and self.showing == "result":
            self.show(None)  # a new run (Reset, undo): its result is still to come
        result = play.take_result()
        if result is None:
            return
        self.screen.clock.paused = True
        self.earlier = list(result.earlier)
        self.score = result.summary
        self.screen.tell(result.said)
        self.show("result")

    def draw_world(self, surface: pygame.Surface) -> None:
        """Over the world view: the goal region marked."""
        self.hud.draw_goal(surface, self.screen.world, self.screen.camera, self.puzzle.level.goal)

    def draw_figures(self, surface: pygame.Surface) -> pygame.Rect:
        """The figures' strip: over the world view, or over the bottom of a network editor
        that covers it (the editor's toolbar is at its top). Returns where it was drawn."""
        s = self.screen
        editor = s.editor
        if editor is not None and editor.view_mode != "docked":
            return self.hud.draw_strip(surface, s.world, self.puzzle, editor.area(), top=False)
        return self.hud.draw_strip(
            surface, s.world, self.puzzle, pygame.Rect(s.camera.viewport), top=True
        )

    def handle(self, event: pygame.event.Event) -> bool:
        """A card's button, or a shortcut that answers the card shown. Returns whether the
        event was used."""
        if self.card is not None and event.type == pygame_gui.UI_BUTTON_PRESSED:
            name = self.card.pressed(event.ui_element)
            if name is not None:
                self.answer(name)
                return True
        if self.showing is not None and event.type == pygame.KEYDOWN:
            shortcut = {pygame.K_SPACE: "start", pygame.K_n: "wire", pygame.K_r: "retry"}
            name = shortcut.get(event.key)
            allowed = {"briefing": ("start", "wire"), "result": ("retry",)}[self.showing]
            if name in allowed:
                self.answer(name)
                return True
        return False

    def answer(self, name: str) -> None:
        """Do what a card's button says."""
        s = self.screen
        if name == "levels":
            s.back_to_menu()
            return
        if name == "hint":
            self.hinted = True
            self.show("briefing")
            return
        if name == "watch":  # the replay player; its Back comes back to this card as it was
            s.app.watch(s.play.run.replay(), s.play.source, back=lambda: s.app.switch(s))
            return
        self.show(None)
        if name == "start":
            s.clock.paused = False
        elif name == "wire":
            s.open_editor(s.play.vehicle_to_wire())
            if s.editor is not None and not s.editor.network().connections:
                s.editor.say(WIRING_TIP, hold=TIP_SECONDS)
        elif name == "retry":
            s.reset()
        elif name == "next":
            following = self.puzzle.next_entry()
            if following is not None:
                s.app.open_campaign(following)
