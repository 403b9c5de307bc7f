"""What every screen offers the application loop."""

from __future__ import annotations

from typing import TYPE_CHECKING

import pygame

if TYPE_CHECKING:
    from vehicles.frontend.app import App


class Screen:
    """A screen: it builds its widgets, handles the events the UI did not use, updates and
    draws. ``layout`` is called again when the window changes size."""

    def __init__(self, app: App) -> None:
        self.app = app

    def layout(self, size: tuple[int, int]) -> None: ...

    def handle(self, event: pygame.event.Event) -> None: ...

    def update(self, seconds: float) -> None: ...

    def draw(self, surface: pygame.Surface) -> None:
        surface.fill((18, 20, 28))

    def close(self) -> None: ...

    def idle(self) -> bool:
        """Whether nothing on the screen changes until input arrives (the loop then waits
        for events instead of drawing at the full frame rate)."""
        return True
