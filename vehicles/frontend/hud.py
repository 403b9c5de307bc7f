"""The puzzle's heads-up display over the world view: the goal region marked, and a strip
with the goal, the time against the limit and the parts used against the budget.

It reads the world (its time, its goal's status, the player's network through the puzzle)
and draws with pygame; it holds no state but its font.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pygame

from vehicles.frontend.camera import Camera
from vehicles.frontend.widgets import STATUS_FONT
from vehicles.level.schema import GoalSpec
from vehicles.play.puzzle import Puzzle
from vehicles.world.world import World

HUD_FONT_SIZE = 15  # points
HUD_PAD = 6  # pixels
HUD_BACKGROUND = (14, 16, 22, 215)
HUD_TEXT = (230, 232, 240)
OK_COLOUR = (120, 230, 120)
WARN_COLOUR = (240, 192, 64)
OVER_COLOUR = (255, 110, 110)
BAR_BACK = (60, 64, 80)
BAR_ROOM = 4  # pixels under a line of figures, for the time bar
WARN_FRACTION = 0.75  # of the time limit after which the time shows as running out
GOAL_COLOUR = (120, 255, 140)
GOAL_RING_PIXELS = 3  # width of the goal's outline
GOAL_HALO_PIXELS = 8  # how far outside the region its halo reaches
GOAL_DASHES = 24  # dashes of the goal's halo
GOAL_LABEL = "GOAL"


class Hud:
    """Draws a puzzle's goal and figures over a world view."""

    def __init__(self) -> None:
        self.font = pygame.font.Font(STATUS_FONT, HUD_FONT_SIZE)

    def draw_goal(
        self, surface: pygame.Surface, world: World, camera: Camera, goal: GoalSpec | None
    ) -> None:
        """Mark the goal region in the world view (nothing without a goal)."""
        surface.set_clip(pygame.Rect(camera.viewport))
        self._draw_goal(surface, world, camera, goal)
        surface.set_clip(None)

    def draw_strip(
        self, surface: pygame.Surface, world: World, puzzle: Puzzle, area: pygame.Rect, top: bool
    ) -> pygame.Rect:
        """The goal's figures in a strip centred at the top (or bottom) of ``area`` (pixels).

        The figures go on as many lines as ``area``'s width needs, so none is ever cut off.

        Returns:
            Where the strip was drawn, pixels.
        """
        strip = self._strip(world, puzzle, area.width)
        y = area.y + HUD_PAD if top else area.bottom - strip.get_height() - HUD_PAD
        x = max(area.x, area.x + (area.width - strip.get_width()) // 2)
        return surface.blit(strip, (x, y))

    def _draw_goal(
        self, surface: pygame.Surface, world: World, camera: Camera, goal: GoalSpec | None
    ) -> None:
        """A dashed halo and a label around the goal region (its outline is the view's)."""
        obj = world.by_name.get(goal.region) if goal is not None else None
        if obj is None or obj.shape is None:
            return
        centre = camera.point_to_screen((obj.position[0], obj.position[1]))
        corners = obj.shape.vertices()
        if corners:  # a polygon: its outline, pushed out by the halo's width
            turn = math.radians(obj.heading)
            c, s = math.cos(turn), math.sin(turn)
            outline = [
                (obj.position[0] + c * x - s * y, obj.position[1] + s * x + c * y)
                for x, y in corners
            ]
            points = camera.to_screen(np.array(outline))
            out = points - np.array(centre)
            length = np.maximum(np.hypot(out[:, 0], out[:, 1]), 1e-9)[:, None]
            halo = points + out / length * GOAL_HALO_PIXELS * math.sqrt(2)
            pygame.draw.polygon(surface, GOAL_COLOUR, halo.tolist(), GOAL_RING_PIXELS)
            top = float(halo[:, 1].min())
            label = self.font.render(GOAL_LABEL, True, GOAL_COLOUR)
            surface.blit(label, (centre[0] - label.get_width() / 2, top - 20))
            return
        radius = obj.shape.bounding_radius() * camera.zoom + GOAL_HALO_PIXELS
        for k in range(0, GOAL_DASHES, 2):
            a0 = 2 * math.pi * k / GOAL_DASHES
            a1 = 2 * math.pi * (k + 1) / GOAL_DASHES
            rect = pygame.Rect(0, 0, 2 * radius, 2 * radius)
            rect.center = (round(centre[0]), round(centre[1]))
            pygame.draw.arc(surface, GOAL_COLOUR, rect, a0, a1, GOAL_RING_PIXELS)
        label = self.font.render(GOAL_LABEL, True, GOAL_COLOUR)
        surface.blit(label, (centre[0] - label.get_width() / 2, centre[1] - radius - 20))

    def _strip(self, world: World, puzzle: Puzzle, max_width: int) -> pygame.Surface:
        status = world.goal_status
        pieces: list[tuple[str, tuple[int, int, int]]] = []
        limit = puzzle.time_limit
        decided = status is not None and status.time is not None
        shown = status.time if status is not None and status.time is not None else world.time
        digits = 2 if decided else 1
        if limit is not None:
            late = shown >= WARN_FRACTION * limit
            pieces.append(
                (f"Time {shown:.{digits}f} / {limit:g} s", WARN_COLOUR if late else HUD_TEXT)
            )
        else:
            pieces.append((f"Time {shown:.{digits}f} s", HUD_TEXT))
        used, budget = puzzle.parts(world), puzzle.budget
        if budget is not None:
            colour = OVER_COLOUR if used > budget else OK_COLOUR if used else HUD_TEXT
            pieces.append((f"Parts {used} / {budget}", colour))
        else:
            pieces.append((f"Parts {used}", HUD_TEXT))
        if status is not None:
            pieces.append((f"Collisions {status.collisions}", HUD_TEXT))
            verdict = {"running": "", "met": "GOAL MET", "failed": "FAILED"}[status.state]
            if verdict:
                colour = OK_COLOUR if status.state == "met" else OVER_COLOUR
                pieces.append((verdict, colour))
        texts = [self.font.render(text, True, colour) for text, colour in pieces]
        lines = fill_lines([t.get_width() for t in texts], max_width - 2 * HUD_PAD, 3 * HUD_PAD)
        line_height = self.font.get_linesize() + BAR_ROOM
        widths = [
            sum(texts[i].get_width() for i in line) + 3 * HUD_PAD * (len(line) - 1)
            for line in lines
        ]
        strip = pygame.Surface(
            (max(widths) + 2 * HUD_PAD, line_height * len(lines) + 2 * HUD_PAD), pygame.SRCALPHA
        )
        strip.fill(HUD_BACKGROUND)
        for row, line in enumerate(lines):
            x, y = HUD_PAD, HUD_PAD + row * line_height
            for i in line:
                strip.blit(texts[i], (x, y))
                x += texts[i].get_width() + 3 * HUD_PAD
        if limit is not None:  # the time bar, under the time (the first figure)
            bar_y = HUD_PAD + self.font.get_linesize()
            fraction = float(np.clip(shown / limit, 0.0, 1.0))
            pygame.draw.rect(strip, BAR_BACK, (HUD_PAD, bar_y, texts[0].get_width(), 3))
            done = round(texts[0].get_width() * fraction)
            late = fraction >= WARN_FRACTION
            pygame.draw.rect(strip, WARN_COLOUR if late else OK_COLOUR, (HUD_PAD, bar_y, done, 3))
        return strip


def fill_lines(widths: Sequence[int], room: int, gap: int) -> list[list[int]]:
    """Indices of pieces of the given widths (pixels) put on lines no wider than ``room``,
    in order, ``gap`` pixels apart; a piece wider than ``room`` takes a line of its own."""
    lines: list[list[int]] = []
    used = 0
    for i, width in enumerate(widths):
        if lines and used + gap + width <= room:
            lines[-1].append(i)
            used += gap + width
        else:
            lines.append([i])
            used = width
    return lines
