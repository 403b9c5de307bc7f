"""The title screen: the campaign first, then the other shipped levels and the sandbox.

A new player meets one obvious way in: the big button continues the campaign at its first
open level (the first level, the first time). The campaign's list beside it shows every level
locked, open or solved with the chosen one's briefing; the other shipped levels (the paper's
and Braitenberg's demonstrations, free to play) have their own list and button; the sandbox,
an empty world to build in, and the replays of earlier runs have theirs. On a first run a line
above the heading says how far the simulation's compile behind the screen has come (see
:mod:`vehicles.frontend.preparing`).
"""

from __future__ import annotations

import html
from pathlib import Path
from typing import TYPE_CHECKING

import pygame
import pygame_gui
from pygame_gui.elements import UIButton, UILabel, UISelectionList, UITextBox

from vehicles.errors import InputError
from vehicles.frontend.preparing import status_line
from vehicles.frontend.screens.base import Screen
from vehicles.frontend.screens.campaign_list import CampaignList
from vehicles.frontend.widgets import GAP, ROW_HEIGHT, item_list
from vehicles.level import load_level
from vehicles.resources import LEVELS_DIR, shipped_levels

if TYPE_CHECKING:
    from vehicles.frontend.app import App

SANDBOX_LEVEL = LEVELS_DIR / "sandbox.toml"
MARGIN = 40  # pixels
STATUS_TOP = 8  # pixels: the first run's preparing line, above the heading
STATUS_HEIGHT = 26  # pixels
CAMPAIGN_SHARE = 0.58  # of the width, for the campaign's list
SECTION_HEADING = 26  # pixels
HEADER_HEIGHT = 90  # pixels of the title and the line under it
BUTTON_HEIGHT = 40  # pixels of the bottom row's buttons
CONTINUE_WIDTH = 300  # pixels
SANDBOX_WIDTH = 200  # pixels
REPLAYS_WIDTH = 120  # pixels
QUIT_WIDTH = 120  # pixels
OTHER_PLAY_WIDTH = 200  # pixels
DESCRIPTION_HEIGHT = 110  # pixels under the other levels' list for the chosen one's description
CHOOSE_A_LEVEL = "Choose a level in the list to read what it shows."


def level_summary(path: Path) -> tuple[str, str]:
    """What the list shows for a level (its name, or its file name if it cannot be read) and
    what it is about (its description, or a line saying it has none)."""
    try:
        level = load_level(path)
    except InputError:
        return (
            f"{path.stem} (cannot be read)",
            "This level file cannot be read: open it to see why.",
        )
    return level.name or path.stem, level.description or "This level has no description."


class TitleScreen(Screen):
    def __init__(self, app: App) -> None:
        super().__init__(app)
        self.paths = [p for p in shipped_levels() if p != SANDBOX_LEVEL]
        summaries = [level_summary(p) for p in self.paths]
        self.titles = [
            f"{title}  -  {p.name}" for (title, _), p in zip(summaries, self.paths, strict=True)
        ]
        self.descriptions = [about for _, about in summaries]
        self.widgets: list[pygame_gui.core.UIElement] = []
        self.campaign: CampaignList | None = None

    def layout(self, size: tuple[int, int]) -> None:
        self.close()
        w, h = size
        m = self.app.manager
        self.preparing = UILabel(
            pygame.Rect(MARGIN, STATUS_TOP, w - 2 * MARGIN, STATUS_HEIGHT),
            status_line(self.app.preparation),
            m,
            object_id="#message",
        )
        self.heading = UILabel(
            pygame.Rect(MARGIN, MARGIN, w - 2 * MARGIN, 50),
            "Vehicles",
            m,
            object_id="#title_heading",
        )
        self.subtitle = UILabel(
            pygame.Rect(MARGIN, MARGIN + 50, w - 2 * MARGIN, 24),
            "Give machines sensors and motors, wire them with nodes, and watch behaviour emerge.",
            m,
        )
        y = h - MARGIN - BUTTON_HEIGHT  # the bottom row
        sections = pygame.Rect(
            MARGIN, MARGIN + HEADER_HEIGHT, w - 2 * MARGIN, y - GAP - MARGIN - HEADER_HEIGHT
        )
        left = self._campaign_section(sections)
        self.list_heading = UILabel(
            pygame.Rect(left, sections.y, sections.right - left, SECTION_HEADING),
            "Other levels: demonstrations, free to play",
            m,
        )
        list_rect = pygame.Rect(
            left,
            sections.y + SECTION_HEADING,
            sections.right - left,
            sections.height - SECTION_HEADING - ROW_HEIGHT - GAP - DESCRIPTION_HEIGHT - GAP,
        )
        self.list = UISelectionList(list_rect, item_list(self.titles), m)
        about_rect = pygame.Rect(left, list_rect.bottom + GAP, list_rect.width, DESCRIPTION_HEIGHT)
        self.about = UITextBox(CHOOSE_A_LEVEL, about_rect, m)
        self.play = UIButton(
            pygame.Rect(left, about_rect.bottom + GAP, OTHER_PLAY_WIDTH, ROW_HEIGHT),
            "Play chosen level",
            m,
            tool_tip_text="Open the level chosen in the list of other levels (or double-click it)",
        )
        assert self.campaign is not None
        self.continue_campaign = UIButton(
            pygame.Rect(MARGIN, y, CONTINUE_WIDTH, BUTTON_HEIGHT),
            self.campaign.next_label(),
            m,
            tool_tip_text="Play the first campaign level you have not solved yet",
            object_id="#primary",
        )
        self.sandbox = UIButton(
            pygame.Rect(MARGIN + CONTINUE_WIDTH + 2 * GAP, y, SANDBOX_WIDTH, BUTTON_HEIGHT),
            "Sandbox: build your own",
            m,
            tool_tip_text="An empty world to build in, and to make puzzles in",
        )
        self.replays = UIButton(
            pygame.Rect(
                MARGIN + CONTINUE_WIDTH + SANDBOX_WIDTH + 4 * GAP, y, REPLAYS_WIDTH, BUTTON_HEIGHT
            ),
            "Replays",
            m,
            tool_tip_text="Watch the runs you played (every run is recorded)",
        )
        self.quit = UIButton(
            pygame.Rect(w - MARGIN - QUIT_WIDTH, y, QUIT_WIDTH, BUTTON_HEIGHT), "Quit", m
        )
        self.widgets = [
            self.preparing,
            self.heading,
            self.subtitle,
            self.list_heading,
            self.list,
            self.about,
            self.play,
            self.continue_campaign,
            self.sandbox,
            self.replays,
            self.quit,
        ]

    def _campaign_section(self, area: pygame.Rect) -> int:
        """The campaign's list in the left part of ``area``; returns where the rest begins."""
        width = round(area.width * CAMPAIGN_SHARE)
        self.campaign = CampaignList(self.app, pygame.Rect(area.x, area.y, width, area.height))
        return area.x + width + MARGIN // 2

    def update(self, seconds: float) -> None:
        if self.campaign is not None:
            self.campaign.update(seconds)
        if self.widgets:
            line = status_line(self.app.preparation)
            if self.preparing.text != line:
                self.preparing.set_text(line)

    def chosen(self) -> Path | None:
        """The level chosen in the list of other levels, if any."""
        title = self.list.get_single_selection()
        return self.paths[self.titles.index(title)] if title in self.titles else None

    def play_chosen(self) -> None:
        path = self.chosen()
        if path is not None:
            self.app.open_level(path)
        elif self.campaign is not None:
            self.campaign.message.say("Choose one of the other levels first", refused=True)

    def handle(self, event: pygame.event.Event) -> None:
        if self.campaign is not None and self.campaign.handle(event):
            return
        if event.type == pygame_gui.UI_BUTTON_PRESSED:
            if event.ui_element is self.continue_campaign and self.campaign is not None:
                self.campaign.play_chosen(self.campaign.next_level())
            elif event.ui_element is self.play:
                self.play_chosen()
            elif event.ui_element is self.sandbox:
                self.app.open_level(SANDBOX_LEVEL, sandbox=True)
            elif event.ui_element is self.replays:
                self.app.show_replays()
            elif event.ui_element is self.quit:
                self.app.running = False
        elif (
            event.type == pygame_gui.UI_SELECTION_LIST_DOUBLE_CLICKED_SELECTION
            and event.ui_element is self.list
        ):
            self.play_chosen()
        elif (
            event.type == pygame_gui.UI_SELECTION_LIST_NEW_SELECTION
            and event.ui_element is self.list
        ):
            path = self.chosen()
            about = self.descriptions[self.paths.index(path)] if path else CHOOSE_A_LEVEL
            self.about.set_text(html.escape(about))
        elif event.type == pygame.KEYDOWN and event.key == pygame.K_ESCAPE:
            self.app.running = False

    def close(self) -> None:
        if self.campaign is not None:
            self.campaign.kill()
            self.campaign = None
        for widget in self.widgets:
            widget.kill()
        self.widgets = []
