"""The puzzle's cards: the briefing before a level starts and the result when its goal is met
or failed.

A card is a panel over the middle of the world view: its text is drawn with a plain font into
an image (wrapped to the card's width, like the status line in :mod:`.widgets`), and its
buttons are pygame_gui buttons. The result card's histogram places this attempt among the
player's earlier ones (numpy bins them; a dozen bars are drawn with pygame).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pygame
import pygame_gui
from pygame_gui.elements import UIButton, UIImage, UIPanel

from vehicles.campaign.progress import AttemptRecord
from vehicles.frontend.widgets import GAP, ROW_HEIGHT, STATUS_FONT, wrap
from vehicles.play.puzzle import spoken
from vehicles.run.summary import Summary

CARD_WIDTH = 600  # pixels
CARD_PAD = 16  # pixels inside the card's edge
CARD_LAYER = 20  # pygame_gui layer: over the panels and the network editor
TITLE_SIZE = 24  # points
TEXT_SIZE = 15  # points
SMALL_SIZE = 13  # points
LINE_GAP = 6  # pixels between blocks of text
TITLE_COLOUR = (240, 192, 64)
TEXT_COLOUR = (224, 226, 234)
DIM_COLOUR = (160, 165, 185)
MET_COLOUR = (120, 230, 120)
FAILED_COLOUR = (255, 128, 128)
BUTTON_WIDTH = 106  # pixels
HISTOGRAM_SIZE = (CARD_WIDTH - 2 * CARD_PAD, 90)  # pixels
HISTOGRAM_BINS = 12
BAR_COLOUR = (90, 110, 150)
THIS_COLOUR = (240, 192, 64)
PAR_COLOUR = (120, 230, 120)


@dataclass(frozen=True)
class Block:
    """A paragraph of a card: its text, point size and colour."""

    text: str
    size: int = TEXT_SIZE
    colour: tuple[int, int, int] = TEXT_COLOUR


def render_blocks(blocks: Sequence[Block], width: int) -> pygame.Surface:
    """The blocks one under another, each wrapped to ``width`` pixels, on a clear surface."""
    fonts: dict[int, pygame.font.Font] = {}
    rendered: list[list[pygame.Surface]] = []
    for block in blocks:
        font = fonts.setdefault(block.size, pygame.font.Font(STATUS_FONT, block.size))
        wrapped = wrap(font, block.text, width)
        rendered.append([font.render(line, True, block.colour) for line in wrapped])
    height = sum(sum(s.get_height() for s in lines) + LINE_GAP for lines in rendered)
    surface = pygame.Surface((width, max(height, 1)), pygame.SRCALPHA)
    y = 0
    for lines in rendered:
        for line in lines:
            surface.blit(line, (0, y))
            y += line.get_height()
        y += LINE_GAP
    return surface


class Card:
    """A panel in the middle of ``view`` with text blocks, an optional picture and a row of
    buttons (name to label and tooltip). ``pressed(event)`` gives the name of its button an
    event pressed, or None; ``blocks`` are what it says."""

    def __init__(
        self,
        manager: pygame_gui.UIManager,
        view: pygame.Rect,
        blocks: Sequence[Block],
        buttons: Sequence[tuple[str, str, str]],
        picture: pygame.Surface | None = None,
    ) -> None:
        self.blocks = tuple(blocks)
        inner = CARD_WIDTH - 2 * CARD_PAD
        text = render_blocks(blocks, inner)
        picture_height = picture.get_height() + LINE_GAP if picture is not None else 0
        height = 2 * CARD_PAD + text.get_height() + picture_height + ROW_HEIGHT + 2 * GAP
        width = min(CARD_WIDTH, view.width)
        rect = pygame.Rect(0, 0, width, min(height, view.height))
        rect.center = view.center
        self.panel = UIPanel(rect, starting_height=CARD_LAYER, manager=manager)
        self.text = UIImage(
            pygame.Rect(CARD_PAD, CARD_PAD, *text.get_size()), text, manager, container=self.panel
        )
        y = CARD_PAD + text.get_height()
        if picture is not None:
            UIImage(
                pygame.Rect(CARD_PAD, y, *picture.get_size()),
                picture,
                manager,
                container=self.panel,
            )
            y += picture_height
        self.buttons: dict[UIButton, str] = {}
        x = CARD_PAD
        for name, label, tip in buttons:
            button = UIButton(
                pygame.Rect(x, y + GAP, BUTTON_WIDTH, ROW_HEIGHT),
                label,
                manager,
                container=self.panel,
                tool_tip_text=tip,
            )
            self.buttons[button] = name
            x += BUTTON_WIDTH + GAP
        self.by_name = {name: button for button, name in self.buttons.items()}

    def pressed(self, element: object) -> str | None:
        return self.buttons.get(element) if isinstance(element, UIButton) else None

    def kill(self) -> None:
        self.panel.kill()


def briefing_blocks(
    title: str, briefing: str, goal: str, rules: Sequence[str], hint: str | None
) -> list[Block]:
    """What the briefing card says: the level's title and briefing, its goal and rules."""
    blocks = [Block(title, TITLE_SIZE, TITLE_COLOUR), Block(briefing)]
    blocks.append(Block(f"Goal: {goal}", TEXT_SIZE, MET_COLOUR))
    blocks += [Block(line, SMALL_SIZE, DIM_COLOUR) for line in rules]
    if hint:
        blocks.append(Block(f"Hint: {hint}", SMALL_SIZE, DIM_COLOUR))
    return blocks


def result_blocks(
    title: str, score: Summary, par: Summary | None, budget: int | None
) -> list[Block]:
    """What the result card says: met or failed and why, the figures, and par beside them."""
    verdict = "Goal met!" if score.met else "Goal failed"
    colour = MET_COLOUR if score.met else FAILED_COLOUR
    blocks = [
        Block(f"{title}: {verdict}", TITLE_SIZE, colour),
        Block(f"Why: {spoken(score.reason)}."),
    ]
    parts = f"{score.parts}" + (f" of {budget}" if budget is not None else "")
    if score.met:
        timing = f"Time to goal: {score.decision_time:.2f} s" + _against(
            score.decision_time, par.decision_time if par else None, "s"
        )
    else:
        timing = f"Decided at: {score.decision_time:.2f} s" + _par_only(
            score.decision_time, par.decision_time if par else None, "s"
        )
    against = _against if score.met else _par_only  # a failed run is not "under par"
    lines = [
        timing,
        f"Parts used: {parts}"
        + against(score.measure("parts"), par.measure("parts") if par else None, ""),
        f"Collisions: {score.collisions}"
        + against(score.collisions, par.collisions if par else None, ""),
    ]
    blocks += [Block(line) for line in lines]
    if par is None:
        blocks.append(Block("This level has no par (no reference solution).", SMALL_SIZE))
    return blocks


def _amount(value: float, unit: str) -> str:
    """A figure as the card writes it: ``7.52 s`` with a unit (two decimals), ``7`` without."""
    return f"{value:.2f} {unit}" if unit else f"{value:g}"


def _par_only(value: float, par: float | None, unit: str) -> str:
    """`` (par 7)`` beside a figure of a run that failed: par for reference, no verdict."""
    return "" if par is None else f"   (par {_amount(par, unit)})"


def _against(value: float, par: float | None, unit: str) -> str:
    """`` (par 7.52 s: 0.40 s over)`` beside a figure; lower is better."""
    if par is None:
        return ""
    diff = value - par
    if abs(diff) < 1e-9:
        where = "on par"
    else:
        where = f"{_amount(abs(diff), unit)} {'over' if diff > 0 else 'under'}"
    return f"   (par {_amount(par, unit)}: {where})"


def histogram_caption(earlier: int, this: bool, par: bool) -> str:
    """What the histogram shows, in words: ``earlier`` earlier times to goal (bars), whether
    this attempt met the goal (a gold mark) and whether the level has a par (a green one)."""
    with_par = ", par (green)" if par else ""
    if earlier:
        times = "earlier time" if earlier == 1 else f"{earlier} earlier times"
        return f"Your {times} to goal (bars), this one (gold){with_par}"
    if this:
        return f"Your first time to goal (gold){with_par}: later ones add bars here"
    if par:
        return "Times to goal: par (green); yours will show here once you meet the goal"
    return "Times to goal: yours will show here once you meet the goal"


def histogram(
    attempts: Sequence[AttemptRecord],
    this: float | None,
    par: float | None,
    font_size: int = SMALL_SIZE,
) -> pygame.Surface:
    """The times of earlier attempts that met the goal as bars; this attempt's time and par as
    marks (gold and green). Seconds run left to right.

    Args:
        attempts: the player's earlier attempts at the level.
        this: this attempt's time to goal, seconds (None: it did not meet the goal).
        par: the level's par time, seconds (None: no mark).
        font_size: points of the caption.
    """
    w, h = HISTOGRAM_SIZE
    surface = pygame.Surface((w, h), pygame.SRCALPHA)
    font = pygame.font.Font(STATUS_FONT, font_size)
    times = np.array([a.time for a in attempts if a.met], dtype=float)
    caption = histogram_caption(len(times), this is not None, par is not None)
    surface.blit(font.render(caption, True, DIM_COLOUR), (0, 0))
    top, bottom = font.get_linesize() + 2, h - font.get_linesize()
    marks = [v for v in (this, par) if v is not None]
    if not marks and not len(times):
        return surface
    low = min([*times.tolist(), *marks])
    high = max([*times.tolist(), *marks])
    if high - low < 1e-6:
        low, high = low - 0.5, high + 0.5
    counts, edges = np.histogram(times, bins=HISTOGRAM_BINS, range=(low, high))
    peak = max(int(counts.max()) if len(counts) else 0, 1)
    bar = w / HISTOGRAM_BINS

    def x_of(seconds: float) -> float:
        return (seconds - low) / (high - low) * (w - 2) + 1

    for k, n in enumerate(counts.tolist()):
        if n:
            tall = (bottom - top) * n / peak
            pygame.draw.rect(
                surface, BAR_COLOUR, (k * bar + 1, bottom - tall, bar - 2, tall), border_radius=2
            )
    pygame.draw.line(surface, DIM_COLOUR, (0, bottom), (w, bottom), 1)
    if par is not None:
        pygame.draw.line(surface, PAR_COLOUR, (x_of(par), top), (x_of(par), bottom), 2)
    if this is not None:
        pygame.draw.line(surface, THIS_COLOUR, (x_of(this), top), (x_of(this), bottom), 3)
    for seconds, anchor in ((edges[0], "left"), (edges[-1], "right")):
        label = font.render(f"{seconds:.1f} s", True, DIM_COLOUR)
        x = 0 if anchor == "left" else w - label.get_width()
        surface.blit(label, (x, bottom + 1))
    return surface
