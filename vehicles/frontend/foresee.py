"""The play screen's ghost of the future: which change is pending, asked every frame, and its
ghost drawn faint over the world.

While the world is paused, a change is pending when the player drags an object (the change:
moving it where the pointer is, from the world as it was before the drag, a copy taken when the
drag began), drags a transfer-function point, or has typed or slid a value into the network
editor's panel and not applied it (:meth:`~vehicles.frontend.editor.overlay.NetworkEditor.
pending`). :class:`~vehicles.play.ghosting.Ghosting` runs its futures on copies, at most 20
times a second; with no change pending, or the world running, nothing is computed. The look
ahead is the view's ``ghost_seconds`` (the control panel's Ghost button).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import pygame

from vehicles.commands import Command, Move
from vehicles.frontend.camera import Camera
from vehicles.frontend.editor.overlay import NetworkEditor
from vehicles.frontend.ghost_view import GhostLayer
from vehicles.play.ghosting import Ghosting
from vehicles.run.service import Run
from vehicles.world.world import World


@dataclass(frozen=True)
class ForeseeHooks:
    """What the ghost needs of the play screen.

    Attributes:
        run: gives the run now (its world, the commands it has scheduled).
        editor: gives the network editor, when open.
        paused: whether the world is paused.
        dragged: the object the pointer drags now, or None.
        seconds: the look-ahead chosen, simulated seconds (0: no ghost).
    """

    run: Callable[[], Run]
    editor: Callable[[], NetworkEditor | None]
    paused: Callable[[], bool]
    dragged: Callable[[], str | None]
    seconds: Callable[[], float]


class Foresee:
    """The ghost of the change the player is making, kept and drawn.

    Args:
        camera: the world view's camera.
        hooks: what it needs of the screen.
    """

    def __init__(self, camera: Camera, hooks: ForeseeHooks) -> None:
        self.camera = camera
        self.hooks = hooks
        self.ghosting = Ghosting(hooks.seconds())
        self.layer = GhostLayer()
        self._drag: tuple[World, str, tuple[float, float]] | None = None  # before, what, where

    @property
    def waiting(self) -> bool:
        """A change is pending whose ghost is not shown yet (the window must not sleep)."""
        return self.ghosting.waiting

    def drag(self, name: str, where: tuple[float, float], going_on: bool) -> None:
        """``name`` is dragged to ``where`` (world frame); called before the move is applied,
        so the first move of a drag (``going_on`` False) finds the world without it."""
        if not going_on:
            world = self.hooks.run().world
            self._drag = (world.copy(), name, where) if self.hooks.paused() else None
        elif self._drag is not None:
            self._drag = (self._drag[0], name, where)

    def pending(self) -> tuple[World, list[Command]] | None:
        """The world a change would be given to, and the change's commands; None when there
        is none."""
        drag = self._drag
        if drag is not None and self.hooks.dragged() == drag[1]:
            before, name, where = drag
            return before, [Move(name, where)]
        self._drag = None
        editor = self.hooks.editor()
        change = editor.pending() if editor is not None else None
        return (self.hooks.run().world, change) if change else None

    def update(self) -> None:
        """Ask for the ghost of the change pending now (paused only), a new one when due."""
        ghosting = self.ghosting
        ghosting.seconds = self.hooks.seconds()
        pending = self.pending() if self.hooks.paused() else None
        if pending is None:
            ghosting.clear()
            return
        world, change = pending
        ghosting.follow(world, change, self.hooks.run().script.pending)

    def draw(self, surface: pygame.Surface) -> None:
        """The ghost, when there is one, over the world view."""
        if self.ghosting.ghost is not None:
            self.layer.draw(surface, self.camera, self.ghosting.ghost)
