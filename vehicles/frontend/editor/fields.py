"""The panel under the diagram that edits what is selected: what it is, in words wrapped to
the panel's width, an Apply button (and, for a node or a wire, Mute or Unmute), and a grid of
fields (each name above its entry, a slider beside a bounded number when the cell has room).

The panel is as tall as what it shows needs and grows up from the editor's bottom edge, so the
diagram above it keeps the rest; cells are as wide as the longest name needs, so every field
and button is whole at any width the editor has.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import pygame
import pygame_gui
from pygame_gui.elements import (
    UIButton,
    UIHorizontalSlider,
    UIImage,
    UILabel,
    UIPanel,
    UITextEntryLine,
)

from vehicles.frontend.widgets import GAP, ROW_HEIGHT, STATUS_FONT, STATUS_FONT_SIZE, wrap
from vehicles.play.params import Field
from vehicles.play.values import Value

LABEL_HEIGHT = 20  # pixels: a field's name above its entry
LABEL_PAD = 4  # pixels a cell is wider than its longest name
CELL_MIN = 96  # pixels: a field's cell at least
FIELD_HEIGHT = 28  # pixels: an entry or a slider
ENTRY_PAD = 12  # pixels of an entry's border and margins round its text
ENTRY_MIN = 56  # pixels: an entry beside a slider at least
SLIDER_MIN = 56  # pixels: a slider at least (narrower cells get none)
APPLY_WIDTH = 60  # pixels
MUTE_WIDTH = 70  # pixels: Mute or Unmute
MUTE_TIP = "Hold its output at 0, or let it through again (M)"
DESCRIPTION_LINE = 19  # pixels per line of the description
DESCRIPTION_COLOUR = (224, 226, 234)
PANEL_LAYER = 5  # the panel's starting height, as the toolbar's
LABEL_THEME = "#info_line"  # left-aligned text on no background (assets/theme.json)
LONG_LIST_DEPTH = 2  # a list of lists (a transfer function's points) takes two cells
SLIDER_COLUMNS = 4  # a grid this wide or wider gives a bounded number two cells and a slider


@dataclass(frozen=True)
class Cell:
    """Where one field goes in the grid: its column, row and how many columns it spans."""

    field: Field
    column: int
    row: int
    span: int


def grid(fields: list[Field], width: int, font: pygame.font.Font) -> tuple[list[Cell], int]:
    """The cells of ``fields`` in a grid ``width`` pixels wide, row by row; and the cell width.

    A cell is as wide as the longest name needs (at least :data:`CELL_MIN`); the columns
    share the width. A field whose text (or whose list of lists) would not fit its entry
    spans two columns when there are two; a bounded number spans two (for its slider) when
    there are :data:`SLIDER_COLUMNS` or more.
    """
    names = [font.size(f.label)[0] + LABEL_PAD for f in fields]
    wanted = max([CELL_MIN, *names])
    columns = max(1, (width + GAP) // (wanted + GAP))
    cell = (width - (columns - 1) * GAP) // columns
    cells: list[Cell] = []
    column = row = 0
    for f in fields:
        long = font.size(f.text)[0] > cell - ENTRY_PAD or _depth(f.value) >= LONG_LIST_DEPTH
        slider = f.bounds is not None and columns >= SLIDER_COLUMNS
        span = min(2 if long or slider else 1, columns)
        if column + span > columns:
            column, row = 0, row + 1
        cells.append(Cell(f, column, row, span))
        column += span
    return cells, cell


class FieldsPanel:
    """The selection's panel along the bottom of the editor.

    Args:
        manager: the UI manager.
        x: the editor's left edge, pixels.
        bottom: the editor's bottom edge, pixels (the panel grows up from it).
        width: pixels.
        on_apply: called when the player applies the values typed (Apply, or Enter in a
            field).
        on_mute: called when the player presses Mute (or Unmute).
    """

    def __init__(
        self,
        manager: pygame_gui.UIManager,
        x: int,
        bottom: int,
        width: int,
        on_apply: Callable[[], None],
        on_mute: Callable[[], None] | None = None,
    ) -> None:
        self.manager = manager
        self.x, self.bottom, self.width = x, bottom, width
        self.on_apply = on_apply
        self.on_mute = on_mute
        self.font = pygame.font.Font(STATUS_FONT, STATUS_FONT_SIZE)  # the theme's font
        self.panel: UIPanel | None = None
        self.fields: list[Field] = []
        self.entries: dict[str, UITextEntryLine] = {}
        self.sliders: dict[str, UIHorizontalSlider] = {}
        self.labels: dict[str, UILabel] = {}
        self.apply_button: UIButton | None = None
        self.mute_button: UIButton | None = None
        self.description: UIImage | None = None
        self.text = ""  # what the description says
        self.height = 0

    def show(
        self,
        description: str,
        fields: list[Field],
        apply_tip: str | None,
        muted: bool | None = None,
    ) -> None:
        """Show a description and fields (none: the description alone); an Apply button when
        ``apply_tip`` is given, and Mute (``muted`` False) or Unmute (True) when ``muted`` is
        given."""
        self.kill()
        self.text = description
        self.fields = list(fields)
        self.panel = UIPanel(
            pygame.Rect(self.x, self.bottom - ROW_HEIGHT, self.width, ROW_HEIGHT),
            starting_height=PANEL_LAYER,
            manager=self.manager,
        )
        inset = self.panel.get_container().get_rect().x - self.panel.rect.x  # border, shadow
        inner = self.width - 2 * GAP - 2 * inset
        text_width = inner - (APPLY_WIDTH + GAP if apply_tip is not None else 0)
        text_width -= MUTE_WIDTH + GAP if muted is not None else 0
        lines = wrap(self.font, description, text_width)
        top = max(ROW_HEIGHT, len(lines) * DESCRIPTION_LINE)
        cells, cell_width = grid(self.fields, inner, self.font)
        rows = max((c.row for c in cells), default=-1) + 1
        self.height = 2 * inset + 2 * GAP + top + rows * (LABEL_HEIGHT + FIELD_HEIGHT + GAP)
        self.panel.set_dimensions((self.width, self.height))
        self.panel.set_relative_position((self.x, self.bottom - self.height))
        self.description = self._description(lines, text_width, top)
        if apply_tip is not None:
            place = pygame.Rect(inner + GAP - APPLY_WIDTH, GAP, APPLY_WIDTH, ROW_HEIGHT)
            self.apply_button = UIButton(
                place, "Apply", self.manager, container=self.panel, tool_tip_text=apply_tip
            )
        if muted is not None:
            place = pygame.Rect(text_width + 2 * GAP, GAP, MUTE_WIDTH, ROW_HEIGHT)
            text = "Unmute" if muted else "Mute"
            self.mute_button = UIButton(
                place, text, self.manager, container=self.panel, tool_tip_text=MUTE_TIP
            )
        for c in cells:
            left = GAP + c.column * (cell_width + GAP)
            width = c.span * cell_width + (c.span - 1) * GAP
            y = 2 * GAP + top + c.row * (LABEL_HEIGHT + FIELD_HEIGHT + GAP)
            self._field(c.field, pygame.Rect(left, y, width, LABEL_HEIGHT + FIELD_HEIGHT))

    def _description(self, lines: list[str], width: int, height: int) -> UIImage:
        image = pygame.Surface((max(width, 1), height), pygame.SRCALPHA)
        for k, line in enumerate(lines):
            image.blit(self.font.render(line, True, DESCRIPTION_COLOUR), (0, k * DESCRIPTION_LINE))
        return UIImage(
            pygame.Rect(GAP, GAP, max(width, 1), height), image, self.manager, container=self.panel
        )

    def _field(self, field: Field, cell: pygame.Rect) -> None:
        m = self.manager
        name_rect = pygame.Rect(cell.x, cell.y, cell.width, LABEL_HEIGHT)
        self.labels[field.name] = UILabel(
            name_rect, field.label, m, container=self.panel, object_id=LABEL_THEME
        )
        slider = field.bounds is not None and cell.width >= ENTRY_MIN + GAP + SLIDER_MIN
        entry_width = max(ENTRY_MIN, (cell.width - GAP) // 2) if slider else cell.width
        row = pygame.Rect(cell.x, cell.y + LABEL_HEIGHT, entry_width, FIELD_HEIGHT)
        entry = UITextEntryLine(row, m, container=self.panel)
        entry.set_text(field.text)
        self.entries[field.name] = entry
        if slider and field.bounds is not None:
            rest = pygame.Rect(row.right + GAP, row.y, cell.right - row.right - GAP, FIELD_HEIGHT)
            self.sliders[field.name] = UIHorizontalSlider(
                rest, float(field.value), field.bounds, m, container=self.panel
            )

    def texts(self) -> dict[str, str]:
        """What each field holds now, by name."""
        return {name: entry.get_text() for name, entry in self.entries.items()}

    def widgets(self) -> list[pygame_gui.core.UIElement]:
        """Every widget in the panel (its description, button, names, entries, sliders)."""
        shown: list[pygame_gui.core.UIElement] = []
        if self.description is not None:
            shown.append(self.description)
        for button in (self.apply_button, self.mute_button):
            if button is not None:
                shown.append(button)
        for name in self.entries:
            shown += [self.labels[name], self.entries[name]]
            if name in self.sliders:
                shown.append(self.sliders[name])
        return shown

    def handle(self, event: pygame.event.Event) -> bool:
        """Apply, Enter in a field, or a slider moved; True when the event was the panel's."""
        pressed = event.type == pygame_gui.UI_BUTTON_PRESSED
        if pressed and self.apply_button is not None and event.ui_element is self.apply_button:
            self.on_apply()
            return True
        mute = self.mute_button
        if pressed and mute is not None and event.ui_element is mute and self.on_mute:
            self.on_mute()
            return True
        if event.type == pygame_gui.UI_TEXT_ENTRY_FINISHED and any(
            entry is event.ui_element for entry in self.entries.values()
        ):
            self.on_apply()  # Enter in a value field applies, as the Apply button does
            return True
        if event.type == pygame_gui.UI_HORIZONTAL_SLIDER_MOVED:
            for name, slider in self.sliders.items():
                if slider is event.ui_element:
                    self.entries[name].set_text(_slid(event.value, self._field_named(name)))
                    return True
        return False

    def _field_named(self, name: str) -> Field:
        return next(f for f in self.fields if f.name == name)

    def kill(self) -> None:
        if self.panel is not None:
            self.panel.kill()
        self.panel = None
        self.description = None
        self.apply_button = self.mute_button = None
        self.entries, self.sliders, self.labels = {}, {}, {}
        self.height = 0


def _slid(value: float, field: Field) -> str:
    """A slider's value as its field's text (a whole number for a whole field)."""
    return str(round(value)) if field.whole else f"{value:g}"


def _depth(value: Value) -> int:
    if not isinstance(value, list | tuple):
        return 0
    return 1 + max((_depth(v) for v in value), default=0)
