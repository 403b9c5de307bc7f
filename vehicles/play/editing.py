"""What an editor needs of a run: the world it shows and the one edit history.

The play screen's :class:`~vehicles.run.service.Run` and a replay's read-only stand-in both
have this shape, so the network editor and the panels edit either without knowing which.
"""

from __future__ import annotations

from typing import Protocol

from vehicles.commands.base import Command
from vehicles.world.world import World


class Editing(Protocol):
    """A world and its edit history."""

    @property
    def world(self) -> World:
        """The world running now."""
        ...

    def do(self, command: Command, merge: bool = False) -> None:
        """Apply a command (raises ``CommandError`` when refused)."""
        ...

    def undo(self) -> str | None:
        """Undo the last change; what was undone, or None."""
        ...

    def redo(self) -> str | None:
        """Redo the last undone change; what was redone, or None."""
        ...
