"""A level that cannot be used: the file, the path inside it and what was expected."""

from __future__ import annotations

import html
from typing import TYPE_CHECKING

import pygame
import pygame_gui
from pygame_gui.elements import UIButton, UILabel, UITextBox

from vehicles.errors import InputError
from vehicles.frontend.screens.base import Screen

if TYPE_CHECKING:
    from vehicles.frontend.app import App

MARGIN = 40  # pixels


class ErrorScreen(Screen):
    def __init__(
        self, app: App, error: InputError, heading: str = "This level cannot be opened"
    ) -> None:
        super().__init__(app)
        self.error = error
        self.heading = heading
        self.widgets: list = []

    def layout(self, size: tuple[int, int]) -> None:
        self.close()
        w, h = size
        m = self.app.manager
        self.widgets = [
            UILabel(
                pygame.Rect(MARGIN, MARGIN, w - 2 * MARGIN, 40),
                f"{self.heading}: {self.error.source}",
                m,
            ),
            UITextBox(
                html.escape(self.error.render()).replace("\n", "<br>"),
                pygame.Rect(MARGIN, MARGIN + 50, w - 2 * MARGIN, h - 2 * MARGIN - 110),
                m,
                object_id="#error_text",
            ),
        ]
        self.back = UIButton(
            pygame.Rect(MARGIN, h - MARGIN - 40, 220, 40), "Back to level select", m
        )
        self.widgets.append(self.back)

    def handle(self, event: pygame.event.Event) -> None:
        pressed = event.type == pygame_gui.UI_BUTTON_PRESSED and event.ui_element is self.back
        escape = event.type == pygame.KEYDOWN and event.key in (pygame.K_ESCAPE, pygame.K_RETURN)
        if pressed or escape:
            self.app.show_title()

    def close(self) -> None:
        for widget in self.widgets:
            widget.kill()
        self.widgets = []
