"""The first start as the window shows it: the kernels compile in a worker process
(:mod:`vehicles.preparation`) while the title screen is already up and says how far along they
are; a level started before they are ready opens on a screen that waits with the same
progress, then goes on to the level by itself (or back to the title screen, on Esc).

Once the kernels are cached, none of this shows: :func:`start_preparation` costs a look at
numba's cache index files and starts nothing.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import pygame
import pygame_gui
from pygame_gui.elements import UIButton, UILabel, UIProgressBar

from vehicles.frontend import raster
from vehicles.frontend.screens.base import Screen
from vehicles.preparation import Preparation, worker_command
from vehicles.prepare import needs_preparing
from vehicles.run.progressbar import PreparationBar, stderr_if_tty

if TYPE_CHECKING:
    from vehicles.frontend.app import App

CAPTION = "Vehicles: preparing (first run)"  # the window's title while the worker runs
WORKER = "vehicles.frontend.worker"  # the game's worker: the simulation's and drawing kernels
MARGIN = 40  # pixels
LINE_HEIGHT = 30  # pixels of a line of text
BAR_HEIGHT = 28  # pixels
BAR_WIDTH = 600  # pixels at most
BACK_WIDTH = 220  # pixels
PERCENT = 100  # a progress bar's full scale


def start_preparation() -> Preparation | None:
    """The worker compiling the kernels (the simulation's and the window's), with a bar on
    the terminal when standard error is one, if this is a first run; else None."""
    if not (needs_preparing() or raster.needs_preparing()):
        return None
    command = worker_command(module=WORKER)
    stream = stderr_if_tty()
    if stream is None:
        return Preparation(command)
    bar = PreparationBar(stream)
    return Preparation(command, progress=bar.update, end=bar.close)


def status_line(preparation: Preparation | None) -> str:
    """What the window says about the first compile (``""`` once there is nothing to say)."""
    if preparation is None:
        return ""
    if preparation.finished:
        if preparation.failure is None:
            return ""
        return f"Preparing failed ({preparation.failure}); levels compile as they start."
    done, total, what = preparation.progress()
    if total == 0:
        return "Preparing the simulation (first run only): starting"
    return f"Preparing the simulation (first run only): {what} ({done}/{total})"


class PartsBar(UIProgressBar):
    """A progress bar that reads ``3 of 7 parts`` (``parts``: done and total). It always has
    a text: pygame_gui loads a bar's font only if it has one when it is made."""

    parts = (0, 0)

    def status_text(self) -> str:
        done, total = self.parts
        return f"{done} of {total} parts" if total else "starting"


def fraction(preparation: Preparation | None) -> float:
    """How much of the first compile is done, 0 to 1 (1 when there is none)."""
    if preparation is None or preparation.finished:
        return 1.0
    done, total, _ = preparation.progress()
    return done / total if total else 0.0


class PreparingScreen(Screen):
    """A level (or a replay) asked for before the kernels are ready: waits with progress,
    then opens it.

    Args:
        app: the application (its ``preparation`` is the worker being waited for).
        then: opens what was asked for; called once the worker has ended.
        what: what is being opened, as the screen names it (a level's name).
    """

    def __init__(self, app: App, then: Callable[[], None], what: str) -> None:
        super().__init__(app)
        self.then = then
        self.what = what
        self.widgets: list[pygame_gui.core.UIElement] = []

    def layout(self, size: tuple[int, int]) -> None:
        self.close()
        w, h = size
        m = self.app.manager
        top = h // 2 - 2 * LINE_HEIGHT
        width = w - 2 * MARGIN
        self.heading = UILabel(
            pygame.Rect(MARGIN, top, width, LINE_HEIGHT), f"{self.what}: preparing first", m
        )
        self.line = UILabel(
            pygame.Rect(MARGIN, top + LINE_HEIGHT, width, LINE_HEIGHT),
            status_line(self.app.preparation),
            m,
        )
        bar_width = min(BAR_WIDTH, width)
        self.bar = PartsBar(
            pygame.Rect((w - bar_width) // 2, top + 2 * LINE_HEIGHT + 6, bar_width, BAR_HEIGHT), m
        )
        self.back = UIButton(
            pygame.Rect(MARGIN, h - MARGIN - LINE_HEIGHT, BACK_WIDTH, LINE_HEIGHT),
            "Back to level select",
            m,
            tool_tip_text="The level opens when you start it again; preparing goes on",
        )
        self.widgets = [self.heading, self.line, self.bar, self.back]
        self._show_progress()

    def update(self, seconds: float) -> None:
        preparation = self.app.preparation
        if preparation is None or preparation.finished:
            self.then()  # switches to the level's screen, which closes this one
        else:
            self._show_progress()

    def _show_progress(self) -> None:
        preparation = self.app.preparation
        line = status_line(preparation)
        if self.line.text != line:
            self.line.set_text(line)
        if preparation is not None:
            self.bar.parts = preparation.progress()[:2]
        self.bar.set_current_progress(PERCENT * fraction(preparation))

    def handle(self, event: pygame.event.Event) -> None:
        pressed = event.type == pygame_gui.UI_BUTTON_PRESSED and event.ui_element is self.back
        if pressed or (event.type == pygame.KEYDOWN and event.key == pygame.K_ESCAPE):
            self.app.show_title()

    def close(self) -> None:
        for widget in self.widgets:
            widget.kill()
        self.widgets = []
