"""The title screen: the campaign, the other shipped levels to choose from, and the sandbox."""

from __future__ import annotations

import pygame
import pygame_gui
from pygame_gui.elements import UIButton, UILabel, UISelectionList

from vehicles.errors import InputError
from vehicles.frontend.screens.base import Screen
from vehicles.frontend.screens.campaign_list import CampaignList
from vehicles.level import load_level
from vehicles.resources import LEVELS_DIR, shipped_levels

SANDBOX_LEVEL = LEVELS_DIR / "sandbox.toml"
MARGIN = 40  # pixels
CAMPAIGN_SHARE = 0.58  # of the width, for the campaign's list
CAMPAIGN_HEADING = 26  # pixels


def level_title(path) -> str:
    """What the list shows for a level: its name, or its file name if it cannot be read."""
    try:
        level = load_level(path)
    except InputError:
        return f"{path.stem} (cannot be read)"
    return level.name or path.stem


class TitleScreen(Screen):
    def __init__(self, app) -> None:
        super().__init__(app)
        self.paths = [p for p in shipped_levels() if p != SANDBOX_LEVEL]
        self.titles = [f"{level_title(p)}  -  {p.name}" for p in self.paths]
        self.widgets: list = []
        self.campaign: CampaignList | None = None

    def layout(self, size: tuple[int, int]) -> None:
        self.close()
        w, h = size
        m = self.app.manager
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
        list_height = h - 2 * MARGIN - 150
        left = self._campaign_section(pygame.Rect(MARGIN, MARGIN + 90, w - 2 * MARGIN, list_height))
        self.list = UISelectionList(
            pygame.Rect(
                left,
                MARGIN + 90 + CAMPAIGN_HEADING,
                w - MARGIN - left,
                list_height - CAMPAIGN_HEADING,
            ),
            self.titles,
            m,
        )
        y = MARGIN + 100 + list_height
        self.play = UIButton(
            pygame.Rect(MARGIN, y, 160, 40),
            "Play",
            m,
            tool_tip_text="Open the chosen level (or double-click it)",
        )
        self.sandbox = UIButton(
            pygame.Rect(MARGIN + 170, y, 160, 40),
            "Sandbox",
            m,
            tool_tip_text="An empty world to build in",
        )
        self.replays = UIButton(
            pygame.Rect(MARGIN + 340, y, 160, 40),
            "Replays",
            m,
            tool_tip_text="Watch the runs you played (every run is recorded)",
        )
        self.quit = UIButton(pygame.Rect(w - MARGIN - 120, y, 120, 40), "Quit", m)
        self.widgets = [
            self.heading,
            self.subtitle,
            self.list,
            self.play,
            self.sandbox,
            self.replays,
            self.quit,
        ]

    # -- the campaign ------------------------------------------------------------------------

    def _campaign_section(self, area: pygame.Rect) -> int:
        """The campaign's list in the left part of ``area``; returns where the rest begins."""
        width = round(area.width * CAMPAIGN_SHARE)
        self.campaign = CampaignList(self.app, pygame.Rect(area.x, area.y, width, area.height))
        self.campaign.widgets.append(  # killed with the section
            UILabel(
                pygame.Rect(
                    area.x + width + MARGIN // 2, area.y, area.width - width, CAMPAIGN_HEADING
                ),
                "Other levels",
                self.app.manager,
            )
        )
        return area.x + width + MARGIN // 2

    def update(self, seconds: float) -> None:
        if self.campaign is not None:
            self.campaign.update(seconds)

    def chosen(self):
        title = self.list.get_single_selection()
        return self.paths[self.titles.index(title)] if title in self.titles else None

    def handle(self, event: pygame.event.Event) -> None:
        if self.campaign is not None and self.campaign.handle(event):
            return
        if event.type == pygame_gui.UI_BUTTON_PRESSED:
            if event.ui_element is self.play and self.chosen() is not None:
                self.app.open_level(self.chosen())
            elif event.ui_element is self.sandbox:
                self.app.open_level(SANDBOX_LEVEL, sandbox=True)
            elif event.ui_element is self.replays:
                self.app.show_replays()
            elif event.ui_element is self.quit:
                self.app.running = False
        elif event.type == pygame_gui.UI_SELECTION_LIST_DOUBLE_CLICKED_SELECTION:
            if self.chosen() is not None:
                self.app.open_level(self.chosen())
        elif event.type == pygame.KEYDOWN and event.key == pygame.K_ESCAPE:
            self.app.running = False

    def close(self) -> None:
        if self.campaign is not None:
            self.campaign.kill()
            self.campaign = None
        for widget in self.widgets:
            widget.kill()
        self.widgets = []
