"""Where the network editor stands over the world view: covering it, seen through, or docked
beside it (the world view then narrows), and opening, closing and reopening it there.

:class:`EditorDock` holds the play screen's one editor; it is given the camera of the world
view (a docked editor narrows its viewport) and what else it needs as callbacks.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import pygame
import pygame_gui

from vehicles.frontend.camera import Camera
from vehicles.frontend.editor.overlay import NetworkEditor
from vehicles.frontend.widgets import say_again, saying
from vehicles.network.model import Network
from vehicles.play.editing import Editing

DOCK_SHARE = 0.6  # of the world view's width, for a docked network editor
DOCK_MIN_WIDTH = 520  # pixels of a docked network editor at least, when there is room
DOCK_WORLD_MIN = 300  # pixels of the world view beside a docked editor at least, the same
DOCKED = "docked"


def dock_width(area_width: int) -> int:
    """Pixels of a docked network editor beside the world view in an area ``area_width``
    wide: :data:`DOCK_SHARE` of it and at least :data:`DOCK_MIN_WIDTH`, but never so much
    that the world view keeps less than :data:`DOCK_WORLD_MIN` (the editor gives way first).
    """
    wanted = max(DOCK_MIN_WIDTH, round(area_width * DOCK_SHARE))
    return max(min(wanted, area_width - DOCK_WORLD_MIN), round(area_width * (1 - DOCK_SHARE)))


@dataclass
class DockHooks:
    """What the dock needs of the play screen.

    Attributes:
        editing: gives the run the editor edits (its world and history).
        area: gives the world view's whole area, pixels.
        world_size: gives the world's size, world units (the view is fitted to it).
        autosave: called after every edit.
        refusals: why a puzzle's rules refuse a network for a vehicle (None: no rules).
        view_narrowed: called when the world view's width changes (messages rewrap).
        mode_chosen: called with the view mode the player picked in the editor.
    """

    editing: Callable[[], Editing]
    area: Callable[[], pygame.Rect]
    world_size: Callable[[], tuple[float, float]]
    autosave: Callable[[], object]
    refusals: Callable[[str, Network], list[str]] | None
    view_narrowed: Callable[[], None]
    mode_chosen: Callable[[str], None]


class EditorDock:
    """The play screen's network editor, when open.

    Args:
        manager: the UI manager.
        camera: the world view's camera.
        mode: ``overlay``, ``translucent`` or ``docked``.
        hooks: what the dock needs of the screen.
    """

    def __init__(
        self, manager: pygame_gui.UIManager, camera: Camera, mode: str, hooks: DockHooks
    ) -> None:
        self.manager = manager
        self.camera = camera
        self.mode = mode
        self.hooks = hooks
        self.editor: NetworkEditor | None = None

    def open(self, vehicle: str) -> NetworkEditor:
        """Open the editor on ``vehicle`` (closing one already open)."""
        self.close()
        h = self.hooks
        area = rect = h.area()
        if self.mode == DOCKED:
            width = dock_width(area.width)
            rect = pygame.Rect(area.right - width, area.y, width, area.height)
            self.camera.viewport = (area.x, area.y, area.width - width, area.height)
            self.camera.fit(h.world_size())
            h.view_narrowed()
        self.editor = NetworkEditor(
            h.editing(), vehicle, self.manager, rect, h.autosave, h.refusals, self.mode
        )
        return self.editor

    def close(self) -> None:
        if self.editor is None:
            return
        self.editor.close()
        self.editor = None
        area = self.hooks.area()
        whole = (area.x, area.y, area.width, area.height)
        if tuple(self.camera.viewport) != whole:
            self.camera.viewport = whole  # no longer docked
            self.camera.fit(self.hooks.world_size())
            self.hooks.view_narrowed()

    def relayout(self) -> None:
        """Open the editor again in the area as it is now (the window changed size), saying
        what it said."""
        if self.editor is None:
            return
        what = saying(self.editor.message)
        say_again(self.open(self.editor.vehicle).message, what)

    def handle(self, event: pygame.event.Event) -> bool:
        """N or Esc closes the editor; else the editor's own events (its View button reopens
        it in another mode). Returns whether the event was used."""
        if self.editor is None:
            return False
        plain = event.type == pygame.KEYDOWN and not event.mod & pygame.KMOD_CTRL
        if plain and event.key in (pygame.K_n, pygame.K_ESCAPE):
            self.close()
            return True
        if not self.editor.handle(event):
            return False
        if self.editor.wants_close:
            self.close()
        elif self.editor.wants_mode is not None:
            self.mode = self.editor.wants_mode
            self.hooks.mode_chosen(self.mode)
            self.open(self.editor.vehicle)
        return True
