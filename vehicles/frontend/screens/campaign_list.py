"""The title screen's campaign: its levels in order, locked, open or solved, with the chosen
level's briefing and the player's bests, and a button to play it.

A section of the title screen with its own widgets in a rectangle the title screen gives it;
it reads the campaign file and the player's progress (the headless
:mod:`vehicles.campaign` modules) when it is built.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pygame
import pygame_gui
from pygame_gui.elements import UIButton, UIImage, UILabel, UISelectionList

from vehicles.campaign.progress import LevelProgress, LevelState, level_states
from vehicles.errors import InputError
from vehicles.frontend.cards import (
    DIM_COLOUR,
    MET_COLOUR,
    SMALL_SIZE,
    TITLE_COLOUR,
    Block,
    render_blocks,
)
from vehicles.frontend.widgets import GAP, ROW_HEIGHT, Status, item_list
from vehicles.level.constraints import count

if TYPE_CHECKING:
    from vehicles.frontend.app import App

STATE_MARKS: dict[LevelState, str] = {"locked": "locked", "open": "open", "solved": "solved"}
BRIEFING_HEIGHT = 150  # pixels under the list for the chosen level's briefing
HEADING_HEIGHT = 26  # pixels
PLAY_WIDTH = 160  # pixels of the button that plays the level shown


def best_line(progress: LevelProgress) -> str:
    """The player's bests on a level, or what is still to do."""
    if not progress.solved:
        tries = progress.attempted
        return f"not solved yet ({tries} attempt{'s' if tries != 1 else ''})" if tries else ""
    best = progress.best
    parts = []
    if "time" in best:
        parts.append(f"{best['time'].value:.2f} s")
    if "parts" in best:
        parts.append(count(round(best["parts"].value), "part"))
    if "collisions" in best:
        parts.append(count(round(best["collisions"].value), "collision"))
    return "best " + ", ".join(parts)


class CampaignList:
    """The campaign section of the title screen.

    Args:
        app: the application (its campaign, progress store and ``open_campaign``).
        rect: where the section goes, pixels in the window.
    """

    def __init__(self, app: App, rect: pygame.Rect) -> None:
        self.app = app
        m = app.manager
        self.widgets: list = []
        self.items: list[str] = []
        self.states: list[LevelState] = []
        self.briefings: list[str] = []
        self.shown: int | None = None  # the level whose briefing shows (Play plays it)
        try:
            entries = app.campaign()
        except InputError as exc:
            entries = []
            self.items = [f"The campaign cannot be read: {exc.first_line}"]
        progress, note = app.progress.load()
        if entries:
            self.states = level_states([e.key for e in entries], progress)
            for i, (entry, state) in enumerate(zip(entries, self.states, strict=True)):
                best = best_line(progress.of(entry.key))
                title = entry.level.name or entry.level_path.stem
                self.items.append(
                    f"{i + 1:2d}. [{STATE_MARKS[state]}] {title}" + (f"  -  {best}" if best else "")
                )
                self.briefings.append(entry.level.briefing or entry.level.description)
        solved = self.states.count("solved")
        heading = f"Campaign: {count(len(self.states), 'puzzle')} in order, {solved} solved"
        self.heading = UILabel(
            pygame.Rect(rect.x, rect.y, rect.width, HEADING_HEIGHT),
            heading if self.states else "Campaign",
            m,
        )
        self.widgets.append(self.heading)
        top = rect.y + HEADING_HEIGHT
        list_height = rect.height - HEADING_HEIGHT - BRIEFING_HEIGHT - ROW_HEIGHT - 2 * GAP
        self.list = UISelectionList(
            pygame.Rect(rect.x, top, rect.width, list_height), item_list(self.items), m
        )
        self.briefing_rect = pygame.Rect(
            rect.x, top + list_height + GAP, rect.width, BRIEFING_HEIGHT
        )
        self.briefing = UIImage(
            self.briefing_rect, pygame.Surface(self.briefing_rect.size, pygame.SRCALPHA), m
        )
        self.play = UIButton(
            pygame.Rect(rect.x, self.briefing_rect.bottom + GAP, PLAY_WIDTH, ROW_HEIGHT),
            "Play this level",
            m,
            tool_tip_text="Play the campaign level whose briefing shows (or double-click it)",
        )
        self.message = Status(
            m, rect.x + PLAY_WIDTH + GAP, self.briefing_rect.bottom + GAP, rect.width - PLAY_WIDTH
        )
        self.widgets += [self.list, self.briefing, self.play, self.message]
        self.show_briefing(self._first_open())
        if note:
            self.message.say(note, refused=True)

    def _first_open(self) -> int | None:
        """The level to suggest: the first open one, else the first."""
        for i, state in enumerate(self.states):
            if state == "open":
                return i
        return 0 if self.states else None

    def next_level(self) -> int | None:
        """Where the campaign goes on: its first open level (the first level before any is
        solved, the first again once all are); None when there is no campaign."""
        return self._first_open()

    def next_label(self) -> str:
        """The title screen's main button: what pressing it plays."""
        index = self.next_level()
        if index is None:
            return "Campaign unavailable"
        if "open" not in self.states:
            return "Campaign solved: play level 1 again"
        if not self.states.count("solved"):
            return "Start the campaign"
        return f"Continue the campaign: level {index + 1}"

    def chosen(self) -> int | None:
        """The level picked in the list, else the one suggested (its briefing shows)."""
        text = self.list.get_single_selection()
        if text in self.items and self.states:
            return self.items.index(text)
        return self.shown

    def show_briefing(self, index: int | None) -> None:
        if index is None:
            return
        self.shown = index
        title = self.items[index].split("] ", 1)[-1].split("  -  ")[0]
        blocks = [Block(f"{index + 1}. {title}", SMALL_SIZE + 3, TITLE_COLOUR)]
        blocks.append(Block(self.briefings[index] or "(no briefing)"))
        if self.states[index] == "locked":
            blocks.append(Block(f"Locked: solve level {index} first.", SMALL_SIZE, DIM_COLOUR))
        elif self.states[index] == "solved":
            blocks.append(Block("Solved. Play it again to beat your best.", SMALL_SIZE, MET_COLOUR))
        text = render_blocks(blocks, self.briefing_rect.width)
        surface = pygame.Surface(self.briefing_rect.size, pygame.SRCALPHA)
        surface.blit(text, (0, 0))
        self.briefing.set_image(surface)

    def play_chosen(self, index: int | None) -> None:
        if index is None:
            self.message.say("Choose a campaign level first", refused=True)
        elif self.states[index] == "locked":
            self.message.say(f"Level {index + 1} is locked: solve level {index} first", True)
        else:
            self.app.open_campaign(index)

    def handle(self, event: pygame.event.Event) -> bool:
        """The section's events; returns whether it used the event."""
        if event.type == pygame_gui.UI_BUTTON_PRESSED and event.ui_element is self.play:
            self.play_chosen(self.chosen())
            return True
        if getattr(event, "ui_element", None) is not self.list:
            return False
        if event.type == pygame_gui.UI_SELECTION_LIST_NEW_SELECTION:
            self.show_briefing(self.chosen())
            return True
        if event.type == pygame_gui.UI_SELECTION_LIST_DOUBLE_CLICKED_SELECTION:
            self.play_chosen(self.chosen())
            return True
        return False

    def update(self, seconds: float) -> None:
        self.message.update(seconds)

    def kill(self) -> None:
        for widget in self.widgets:
            widget.kill()
        self.widgets = []
