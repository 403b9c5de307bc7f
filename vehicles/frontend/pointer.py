"""The mouse over the world view: pick, drag, place, pan and double-click.

A :class:`Pointer` turns the mouse's events over the view into calls of the callbacks it is
given; it keeps only what a gesture needs between events (what is being dragged or placed,
the last click).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import pygame

from vehicles.frontend.camera import Camera
from vehicles.level.edit import ObjectKind
from vehicles.world.world import World

DOUBLE_CLICK_MS = 400  # two clicks on one object within this make a double-click
PAN_BUTTONS = (2, 3)  # middle and right drag pan the view
LEFT = 1


@dataclass
class PointerActions:
    """What the pointer's gestures do.

    Attributes:
        world: gives the world shown now.
        pick: the object under a pixel, or None.
        select: make an object active (None: none).
        open_editor: open a vehicle's network editor (a double-click).
        drag: move an object to a world position; the flag says whether it goes on the same
            drag (one history entry); returns whether it moved.
        place: place the kind being placed at a world position.
        stop_placing: a right click ends placing.
        empty: a left click on no object, at a pixel; returns whether it was used (then
            nothing is selected).
    """

    world: Callable[[], World]
    pick: Callable[[tuple[int, int]], str | None]
    select: Callable[[str | None], None]
    open_editor: Callable[[str], None]
    drag: Callable[[str, tuple[float, float], bool], bool]
    place: Callable[[tuple[float, float]], None]
    stop_placing: Callable[[], None]
    empty: Callable[[tuple[int, int]], bool] | None = None


class Pointer:
    """The mouse over the world view of ``camera``.

    Args:
        camera: the view's camera (its viewport is where the pointer acts).
        actions: what its gestures do.
    """

    def __init__(self, camera: Camera, actions: PointerActions) -> None:
        self.camera = camera
        self.actions = actions
        self.placing: ObjectKind | None = None
        self.dragging: str | None = None
        self.panning = False
        self._dragged = False  # whether the current drag has moved its object yet
        self._last_click: tuple[str | None, int] = (None, -10_000)

    @property
    def busy(self) -> bool:
        """A drag or a pan is under way."""
        return self.dragging is not None or self.panning

    def handle(self, event: pygame.event.Event) -> bool:
        """A mouse event; returns whether it was used."""
        if event.type == pygame.MOUSEBUTTONDOWN:
            if event.button == PAN_BUTTONS[1] and self.placing:
                self.actions.stop_placing()
                return True
            return self._press(event)
        if event.type == pygame.MOUSEBUTTONUP:
            self.dragging = None
            self.panning = False
            return False
        if event.type == pygame.MOUSEMOTION:
            return self._motion(event)
        if event.type == pygame.MOUSEWHEEL:
            self.camera.zoom_at(pygame.mouse.get_pos(), event.precise_y or event.y)
            return True
        return False

    def in_view(self, pixel: tuple[int, int]) -> bool:
        return pygame.Rect(self.camera.viewport).collidepoint(pixel)

    def _press(self, event: pygame.event.Event) -> bool:
        if not self.in_view(event.pos):
            return False
        if event.button in PAN_BUTTONS:
            self.panning = True
            return True
        if event.button != LEFT:
            return False
        a = self.actions
        if self.placing is not None:
            a.place(self.camera.to_world(event.pos))
            return True
        name = a.pick(event.pos)
        if name is None and a.empty is not None and a.empty(event.pos):
            return True
        now = pygame.time.get_ticks()
        last, then = self._last_click
        double = name is not None and last == name and now - then <= DOUBLE_CLICK_MS
        self._last_click = (name, now)
        a.select(name)
        obj = a.world().by_name.get(name or "")
        if double and obj is not None and obj.has_network:
            a.open_editor(obj.name)
        elif obj is not None and obj.moves:
            self.dragging = obj.name
            self._dragged = False
        return True

    def _motion(self, event: pygame.event.Event) -> bool:
        if self.panning:
            self.camera.pan_pixels(*event.rel)
            return True
        if self.dragging is None:
            return False
        where = self.camera.to_world(event.pos)
        if self.actions.drag(self.dragging, where, self._dragged):
            self._dragged = True  # one drag is one entry in the history
        return True
