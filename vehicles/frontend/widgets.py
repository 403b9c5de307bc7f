"""Small helpers over pygame_gui: rows of widgets laid out left to right, numeric entries."""

from __future__ import annotations

import pygame
import pygame_gui
from pygame_gui.elements import UIButton, UILabel, UITextEntryLine

ROW_HEIGHT = 30  # pixels
GAP = 6  # pixels between widgets


class Row:
    """Places widgets one after another along a line in a container."""

    def __init__(self, manager: pygame_gui.UIManager, container, x: int, y: int) -> None:
        self.manager = manager
        self.container = container
        self.x = x
        self.y = y

    def rect(self, width: int) -> pygame.Rect:
        r = pygame.Rect(self.x, self.y, width, ROW_HEIGHT)
        self.x += width + GAP
        return r

    def button(self, text: str, width: int, tip: str | None = None) -> UIButton:
        return UIButton(
            self.rect(width), text, self.manager, container=self.container, tool_tip_text=tip
        )

    def label(self, text: str, width: int, object_id: str | None = None) -> UILabel:
        return UILabel(
            self.rect(width), text, self.manager, container=self.container, object_id=object_id
        )

    def entry(self, text: str, width: int) -> UITextEntryLine:
        field = UITextEntryLine(self.rect(width), self.manager, container=self.container)
        field.set_text(text)
        return field


def parse_number(
    text: str, low: float | None = None, high: float | None = None, whole: bool = False
) -> float | int:
    """A number typed by the player, or ValueError with a reason to show them."""
    try:
        value = int(text) if whole else float(text)
    except ValueError:
        kind = "a whole number" if whole else "a number"
        raise ValueError(f"{text!r} is not {kind}") from None
    if value != value or value in (float("inf"), float("-inf")):
        raise ValueError(f"{text!r} is not a finite number")
    if low is not None and value < low:
        raise ValueError(f"{value:g} is below {low:g}")
    if high is not None and value > high:
        raise ValueError(f"{value:g} is above {high:g}")
    return value
