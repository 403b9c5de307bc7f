"""The play screen's questions: take earlier work back, go back to the level as shipped, and
which level file Save and Open use.

:class:`Questions` opens the dialogs and turns their events into answers; the screen does
what the answers say.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Literal

import pygame
import pygame_gui
from pygame_gui.windows import UIConfirmationDialog, UIFileDialog

from vehicles.frontend.widgets import file_dialog

DIALOG_SIZE = (420, 200)  # pixels: a yes-or-no question
RESTORE_LEVEL = (
    "Throw away your edits of this level (networks, parameters, placed and deleted objects)"
    " and start from the level as shipped? Ctrl+Z brings them back."
)

#: ``work``: restore the autosaved work (``yes``) or not; ``level``: restore the level as
#: shipped; ``file``: the level file picked.
Answer = tuple[Literal["work", "level", "file"], str]


class Questions:
    """The dialogs a play screen asks, at most one of each kind at a time.

    Args:
        manager: the UI manager.
        size: gives the window's size, pixels (dialogs open in its middle).
    """

    def __init__(self, manager: pygame_gui.UIManager, size: Callable[[], tuple[int, int]]):
        self.manager = manager
        self.size = size
        self.restore_work: UIConfirmationDialog | None = None
        self.restore_level: UIConfirmationDialog | None = None
        self.file: UIFileDialog | None = None

    def ask_restore_work(self, level_name: str) -> None:
        self.restore_work = self._ask(
            "Restore your work?", f"Your last edits of {level_name} were kept. Restore them?"
        )

    def ask_restore_level(self) -> None:
        self.restore_level = self._ask("Restore the level?", RESTORE_LEVEL)

    def choose_file(self, initial: Path) -> None:
        self.file = file_dialog(self.manager, self.size(), "Save or open a level", initial)

    def answer(self, event: pygame.event.Event) -> Answer | None:
        """What an event answers, if it answers one of the questions."""
        element = getattr(event, "ui_element", None)
        if element is None:
            return None
        confirmed = event.type == pygame_gui.UI_CONFIRMATION_DIALOG_CONFIRMED
        if element is self.restore_work and confirmed:
            self.restore_work = None
            return ("work", "yes")
        if element is self.restore_work and event.type == pygame_gui.UI_WINDOW_CLOSE:
            self.restore_work = None  # declined: not offered again
            return ("work", "no")
        if element is self.restore_level and confirmed:
            self.restore_level = None
            return ("level", "yes")
        if element is self.file and event.type == pygame_gui.UI_FILE_DIALOG_PATH_PICKED:
            return ("file", event.text)
        return None

    def dismiss(self) -> Answer | None:
        """Close the topmost question open (Esc), as its close button would: the answer that
        gives (a declined restore, no file), or None when none is open."""
        if self._close("file"):
            return ("file", "")
        if self._close("restore_level"):
            return ("level", "no")
        if self._close("restore_work"):
            return ("work", "no")
        return None

    def _close(self, name: str) -> bool:
        dialog = getattr(self, name)
        setattr(self, name, None)
        if dialog is None or not dialog.alive():
            return False
        dialog.kill()
        return True

    def _ask(self, title: str, question: str) -> UIConfirmationDialog:
        w, h = self.size()
        dw, dh = DIALOG_SIZE
        return UIConfirmationDialog(
            pygame.Rect((w - dw) // 2, (h - dh) // 2, dw, dh),
            question,
            self.manager,
            window_title=title,
            action_short_name="Restore",
        )
