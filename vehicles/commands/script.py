"""A script: commands due at given motion steps, applied to a session as its run reaches them.

A command file's list and a replay's list are both scripts. The command given at step ``s`` is
applied once the run has made ``s`` motion steps (so step 0's commands go in before the first
step). A command the world refuses stops the script with :class:`ScriptRefusedError`, naming the
command; the world is as it was before that command.
"""

from __future__ import annotations

from collections.abc import Sequence

from vehicles.commands.base import Command, CommandError
from vehicles.commands.session import Session

#: A command and the motion step it is due at.
Timed = tuple[int, Command]


class ScriptRefusedError(Exception):
    """A scripted command was refused.

    Attributes:
        index: its place in the script.
        step: the motion step it was due at.
        reason: why, for the player.
    """

    def __init__(self, index: int, step: int, reason: str) -> None:
        self.index = index
        self.step = step
        self.reason = reason
        super().__init__(f"command {index} at step {step}: {reason}")


class Script:
    """Commands due at their steps (in step order), and how far a run has got through them.

    Args:
        commands: ``(step, command)`` in step order.
        applied: how many of the first commands the run has applied already.
    """

    def __init__(self, commands: Sequence[Timed], applied: int = 0) -> None:
        self.commands = list(commands)
        self.next = applied  # index of the first command not applied yet

    def apply_due(self, session: Session) -> int:
        """Apply every command whose step the session's run has reached; returns how many.

        Raises:
            ScriptRefusedError: one was refused; the commands before it stay applied.
        """
        done = 0
        while self.next < len(self.commands):
            step, command = self.commands[self.next]
            if step > session.world.step_count:
                break
            try:
                session.do(command)
            except CommandError as exc:
                raise ScriptRefusedError(self.next, step, exc.reason) from None
            self.next += 1
            done += 1
        return done

    @property
    def pending(self) -> list[Timed]:
        """The commands not applied yet (after a run ends: those timed after its end)."""
        return self.commands[self.next :]
