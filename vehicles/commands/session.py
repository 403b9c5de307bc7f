"""A player's session on one level: the live world, the level as shipped, one edit history.

Every change the player makes is a command done through :meth:`Session.do`: it is applied to
the running world, recorded in the world's journal (stamped with its motion step, for replays)
and kept for undo with the commands that reverse it, so undo and redo are exact. Reset and
Restore are entries too: Reset starts the run again from t = 0 with the level as the player has
edited it; Restore starts it from the level as shipped. Undoing either brings back the world
that was running, as it was.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from vehicles.commands.base import Command, CommandError, command_to_data
from vehicles.level.schema import LevelSpec
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import NodeType
from vehicles.world.world import World

MAX_UNDO = 500  # entries kept; the oldest are forgotten past this


@dataclass
class Done:
    """A command done, and the commands that undo it."""

    command: Command
    undo: list[Command]

    def describe(self) -> str:
        return self.command.describe()


@dataclass
class Swap:
    """A new run (Reset or Restore); reversing it brings back ``other``, the world that ran
    on the other side of it, as it was."""

    label: str
    other: World

    def describe(self) -> str:
        return self.label


@dataclass
class Session:
    """The live world of one level and the player's history on it.

    Args:
        shipped: the level as its file gives it.
        start: the level to start from (the player's earlier work), default ``shipped``.
        seed: overrides the level's seed.
        registry: node types by name.
        running: a world to go on with instead of a new one (see :meth:`going_on`).
    """

    shipped: LevelSpec
    start: LevelSpec | None = None
    seed: int | None = None
    registry: Mapping[str, NodeType] = field(default_factory=lambda: NODE_TYPES)
    done: list[Done | Swap] = field(default_factory=list)
    undone: list[Done | Swap] = field(default_factory=list)
    running: World | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        self.world = self.running or World(self.start or self.shipped, self.seed, self.registry)
        self.running = None  # the session's world is ``world`` from here on

    @classmethod
    def going_on(cls, shipped: LevelSpec, world: World) -> Session:
        """A session on a world that is already running (a copy of a replay's world): its
        Reset starts from the level that world started from, with its seed."""
        return cls(shipped, seed=world.seed, registry=world.registry, running=world)

    # -- commands ------------------------------------------------------------------------

    def do(self, command: Command, merge: bool = False) -> None:
        """Apply a command to the running world and keep it for undo.

        Args:
            command: the change.
            merge: make it one history entry with the last one, when that is a command of the
                same kind (the moves of one drag): undo then goes back to before both.

        Raises:
            CommandError: the command cannot be applied; the world is unchanged.
        """
        undo = self._apply(command)
        last = self.done[-1] if self.done else None
        if merge and isinstance(last, Done) and type(last.command) is type(command):
            self.done[-1] = Done(command, last.undo)
        else:
            self._push(Done(command, undo))
        self.undone.clear()

    def undo(self) -> str | None:
        """Undo the last entry; returns what was undone, or None when there is nothing.

        Raises:
            CommandError: the entry cannot be undone now (it stays in the history).
        """
        if not self.done:
            return None
        entry = self.done.pop()
        try:
            self.undone.append(self._reverse(entry))
        except CommandError:
            self.done.append(entry)
            raise
        return entry.describe()

    def redo(self) -> str | None:
        """Redo the last undone entry; returns what was redone, or None."""
        if not self.undone:
            return None
        entry = self.undone.pop()
        try:
            self.done.append(self._reverse(entry))
        except CommandError:
            self.undone.append(entry)
            raise
        return entry.describe()

    def reset(self) -> None:
        """Start the run again from t = 0 with the level as the player has edited it."""
        self._new_run("reset", self.world.level)

    def restore(self) -> None:
        """Start again from the level as shipped, throwing the player's edits away (undoable)."""
        self._new_run("restore level", self.shipped)

    @property
    def edited(self) -> bool:
        """Whether the level the run starts from differs from the level as shipped."""
        return self.world.level != self.shipped

    # -- inside --------------------------------------------------------------------------

    def _apply(self, command: Command) -> list[Command]:
        try:
            undo = command.apply(self.world)
        except (KeyError, ValueError) as exc:  # a target or value the checks did not foresee
            raise CommandError(str(exc).strip("'\"")) from None
        self.world.journal.append((self.world.step_count, command_to_data(command)))
        return undo

    def _reverse(self, entry: Done | Swap) -> Done | Swap:
        """Undo (or redo) an entry; returns the entry that reverses it."""
        if isinstance(entry, Swap):
            current = self.world
            self.world = entry.other
            return Swap(entry.label, current)
        redo: list[Command] = []
        for command in entry.undo:
            try:
                redo = self._apply(command) + redo
            except CommandError as exc:
                for back in redo:  # put back what this entry's first commands changed
                    self._apply(back)
                raise CommandError(f"cannot undo {entry.describe()}: {exc.reason}") from None
        return Done(entry.command, redo)

    def _new_run(self, label: str, level: LevelSpec) -> None:
        before = self.world
        self.world = World(level, self.seed, self.registry)
        self._push(Swap(label, before))
        self.undone.clear()

    def _push(self, entry: Done | Swap) -> None:
        self.done.append(entry)
        del self.done[:-MAX_UNDO]
