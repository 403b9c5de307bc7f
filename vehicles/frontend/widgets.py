"""Small helpers over pygame_gui: rows of widgets laid out left to right, a drop-down menu that
opens where it fits (and whose open list keeps the mouse wheel), and the status line that tells
the player what happened.

The status line is drawn with a plain font into a UIImage rather than with a UILabel (which
cuts a long text off and warns "Label Rect is too small") or a UITextBox (which re-lays its
HTML on every change): it wraps the text to its width, grows by as many lines as it needs,
and fades out after a while, so a message is read whole and never outstays what it was about.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import pygame
import pygame_gui
from pygame_gui.core.interfaces import IContainerLikeInterface
from pygame_gui.elements import UIButton, UIDropDownMenu, UIImage, UILabel, UITextEntryLine
from pygame_gui.windows import UIFileDialog

ROW_HEIGHT = 30  # pixels
GAP = 6  # pixels between widgets
MENU_ITEM_HEIGHT = 20  # pixels per option of an open drop-down menu (pygame_gui's default)
MENU_FRAME = 8  # pixels of an open menu's border and shadow
OPEN_UP = "#open_up"  # theme id of a drop-down menu that opens upward (assets/theme.json)
STATUS_FONT = str(Path(pygame_gui.__file__).parent / "data" / "NotoSans-Regular.ttf")
STATUS_FONT_SIZE = 14  # points
STATUS_LINE = 19  # pixels per line
STATUS_PAD = 4  # pixels around the text
NOTICE_COLOUR = (240, 192, 64)
REFUSED_COLOUR = (255, 128, 128)
STATUS_BACKGROUND = (22, 24, 32, 235)
NOTICE_SECONDS = 4.0  # a notice stays this long
REFUSED_SECONDS = 8.0  # a refusal stays longer: it explains what to do
FADE_SECONDS = 1.0  # the last part of its time, a message fades out
FILE_DIALOG_SIZE = (520, 420)  # pixels


class Row:
    """Places widgets one after another along a line in a container."""

    def __init__(
        self,
        manager: pygame_gui.UIManager,
        container: IContainerLikeInterface | None,
        x: int,
        y: int,
    ) -> None:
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


class Flow(Row):
    """A :class:`Row` that goes on to a new line when a widget would pass ``width`` pixels;
    ``lines`` counts the lines used."""

    def __init__(
        self,
        manager: pygame_gui.UIManager,
        container: IContainerLikeInterface | None,
        x: int,
        y: int,
        width: int,
    ) -> None:
        super().__init__(manager, container, x, y)
        self.left, self.width, self.lines = x, width, 1

    def rect(self, width: int) -> pygame.Rect:
        if self.x > self.left and self.x + width > self.width:
            self.x = self.left
            self.y += ROW_HEIGHT + GAP
            self.lines += 1
        return super().rect(width)

    def new_line(self) -> None:
        if self.x > self.left:
            self.x = self.left + self.width  # the next widget starts a line


def item_list(labels: Sequence[str]) -> list[str | tuple[str, str]]:
    """Labels as the item list pygame_gui's lists and menus take (typed there as a list of
    labels or ``(label, id)`` pairs, and a list is invariant)."""
    return list(labels)


def dropdown(
    options: list[str],
    chosen: str,
    rect: pygame.Rect,
    manager: pygame_gui.UIManager,
    room: pygame.Rect,
    container: IContainerLikeInterface | None = None,
) -> UIDropDownMenu:
    """A drop-down menu that opens downward when its options fit below it, else toward the
    side with more room, never past ``room``.

    Args:
        options: the menu's entries.
        chosen: the entry shown at first.
        rect: the closed menu, in its container's coordinates (the window's when None).
        manager: the UI manager.
        room: where the open menu may lie, in the same coordinates as ``rect`` (the window,
            or the container's own area).
        container: the container the menu is placed in, or None for the window.
    """
    needed = MENU_ITEM_HEIGHT * len(options) + MENU_FRAME
    below = room.bottom - rect.bottom
    above = rect.top - room.top
    up = below < needed and above > below
    return UIDropDownMenu(
        item_list(options),
        chosen,
        rect,
        manager,
        container=container,
        object_id=OPEN_UP if up else None,
        expansion_height_limit=max(above if up else below, MENU_ITEM_HEIGHT),
    )


def over_open_list(menus: Sequence[UIDropDownMenu | None], pixel: tuple[int, int]) -> bool:
    """Whether ``pixel`` is over one of the menus while its list is open (the list, or the
    menu's own button): the mouse wheel there is the list's, never the world's."""
    for menu in menus:
        if menu is None or not menu.alive():
            continue
        state = menu.current_state
        if state is not menu.menu_states["expanded"]:
            continue
        listed = getattr(state, "options_selection_list", None)
        over_list = listed is not None and listed.rect.collidepoint(pixel)
        if over_list or menu.rect.collidepoint(pixel):
            return True
    return False


def chosen_option(menu: UIDropDownMenu) -> str:
    """The text of a menu's chosen entry."""
    chosen = menu.selected_option
    return chosen[0] if isinstance(chosen, tuple) else chosen


def wrap(font: pygame.font.Font, text: str, width: int) -> list[str]:
    """Lines of ``text`` no wider than ``width`` pixels, broken at spaces (a word longer than
    a line, a file path say, is broken where it must be)."""
    lines: list[str] = []
    for paragraph in text.split("\n"):
        line = ""
        for word in paragraph.split(" "):
            trial = f"{line} {word}" if line else word
            if font.size(trial)[0] <= width:
                line = trial
                continue
            if line:
                lines.append(line)
            while font.size(word)[0] > width and len(word) > 1:
                cut = len(word)
                while cut > 1 and font.size(word[:cut])[0] > width:
                    cut -= 1
                lines.append(word[:cut])
                word = word[cut:]
            line = word
        lines.append(line)
    return lines


class Status:
    """A message for the player: wrapped to its width, as many lines tall as it needs (growing
    down from its top, or up from its bottom), and faded out after a few seconds or cleared
    by the next action.

    Args:
        manager: the UI manager.
        x: left edge, pixels in the container.
        y: top edge (``grow="down"``) or bottom edge (``grow="up"``), pixels in the container.
        width: pixels.
        container: the container, or None for the window.
        grow: "down" or "up".
    """

    def __init__(
        self,
        manager: pygame_gui.UIManager,
        x: int,
        y: int,
        width: int,
        container: IContainerLikeInterface | None = None,
        grow: str = "down",
    ) -> None:
        self.font = pygame.font.Font(STATUS_FONT, STATUS_FONT_SIZE)
        self.x, self.y, self.width, self.grow = x, y, width, grow
        self.text = ""
        self.refused = False
        self.lines: list[str] = []
        self.left = 0.0  # seconds the message has still to show
        self._alpha = 0
        self.image = UIImage(
            pygame.Rect(x, y, width, 1),
            pygame.Surface((width, 1), pygame.SRCALPHA),
            manager,
            container=container,
        )
        self.image.hide()

    def say(self, text: str, refused: bool = False, hold: float | None = None) -> None:
        """Show a message (an empty one clears). ``hold``: seconds it stays; a notice stays
        :data:`NOTICE_SECONDS`, a refusal :data:`REFUSED_SECONDS`, ``math.inf`` until
        replaced."""
        self.text, self.refused = text, refused
        self.left = (REFUSED_SECONDS if refused else NOTICE_SECONDS) if hold is None else hold
        self.lines = wrap(self.font, text, self.width - 2 * STATUS_PAD) if text else []
        self._alpha = -1
        self._render()

    def clear(self) -> None:
        if self.text:
            self.say("")

    @property
    def fading(self) -> bool:
        """Whether the message is changing on screen (the window must keep drawing)."""
        return bool(self.text) and self.left <= FADE_SECONDS

    @property
    def height(self) -> int:
        """Pixels the message takes (0 when there is none)."""
        return len(self.lines) * STATUS_LINE + 2 * STATUS_PAD if self.lines else 0

    def update(self, seconds: float) -> None:
        if not self.text or math.isinf(self.left):
            return
        self.left -= seconds
        if self.left <= 0:
            self.say("")
        elif self.fading:
            self._render()

    def _render(self) -> None:
        if not self.lines:
            self.image.hide()
            return
        alpha = round(255 * min(1.0, self.left / FADE_SECONDS)) if self.left > 0 else 255
        if alpha == self._alpha:
            return
        self._alpha = alpha
        colour = REFUSED_COLOUR if self.refused else NOTICE_COLOUR
        texts = [self.font.render(line, True, colour) for line in self.lines]
        size = (max(t.get_width() for t in texts) + 2 * STATUS_PAD, self.height)
        surface = pygame.Surface(size, pygame.SRCALPHA)
        surface.fill(STATUS_BACKGROUND)
        for k, text in enumerate(texts):
            surface.blit(text, (STATUS_PAD, STATUS_PAD + k * STATUS_LINE))
        surface.set_alpha(alpha)
        faded = pygame.Surface(size, pygame.SRCALPHA)
        faded.blit(surface, (0, 0))
        top = self.y if self.grow == "down" else self.y - size[1]
        self.image.set_relative_position((self.x, top))
        self.image.set_dimensions(size)
        self.image.set_image(faded)
        self.image.show()

    def kill(self) -> None:
        self.image.kill()


#: What a :class:`Status` is saying: its text, whether it is a refusal, seconds left.
Said = tuple[str, bool, float]


def saying(status: Status) -> Said:
    """What ``status`` says now, to say again on a new one (a panel rebuilt by a new layout)."""
    return status.text, status.refused, status.left


def say_again(status: Status, said: Said) -> None:
    """Go on saying what another status said, for the time it had left (nothing if empty)."""
    text, refused, left = said
    if text:
        status.say(text, refused, hold=left)


def file_dialog(
    manager: pygame_gui.UIManager, window: tuple[int, int], title: str, initial: Path
) -> UIFileDialog:
    """pygame_gui's file dialog, in the middle of the window, opened at ``initial`` (its
    folder is made first, so the dialog can show it). It posts UI_FILE_DIALOG_PATH_PICKED."""
    initial.parent.mkdir(parents=True, exist_ok=True)
    w, h = FILE_DIALOG_SIZE
    rect = pygame.Rect((window[0] - w) // 2, (window[1] - h) // 2, w, h)
    return UIFileDialog(
        rect,
        manager,
        window_title=title,
        initial_file_path=str(initial),
        allowed_suffixes={".toml"},
    )
