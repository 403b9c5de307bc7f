"""The ghost of a pending change, kept up to date while the change is made (pygame-free).

The window asks every frame with the change pending now (a value typed and not applied, a
slider or a transfer-function point being dragged, an object being dragged), or with none.
:class:`Ghosting` answers with the :class:`~vehicles.explain.ghost.Ghost` of the change as it
last computed it, and computes a new one when the change or the world differs from what that
one was made of, at most once every :data:`GHOST_EVERY` seconds of real time on average (a
ghost started a frame late does not put the next one off; and the window keeps
:data:`GHOST_REST` between two). With no change pending it calls nothing: no copy, no
future. The futures run on copies of the world (:class:`~vehicles.explain.ghost.Foresight`,
which keeps the future without the change while only the change varies); the world asked
about is never touched.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

from vehicles.commands.base import Command
from vehicles.commands.script import ScriptRefusedError, Timed
from vehicles.explain.ghost import DEFAULT_SECONDS, Foresight, Ghost
from vehicles.world.world import World

GHOST_EVERY = 0.05  # real seconds between two ghosts at least: 20 a second
GHOST_REST = 0.012  # real seconds left to the window after a ghost before the next: a frame
#: The look-ahead a player may choose, simulated seconds (0: no ghost).
GHOST_CHOICES = (0.0, 2.0, DEFAULT_SECONDS, 10.0)

#: What a ghost was made of: the world (by identity), its step and state hash, the change and
#: the commands scheduled anyway.
Asked = tuple[int, int, str, list[Command], list[Timed]]


def next_choice(seconds: float) -> float:
    """The look-ahead after ``seconds`` in :data:`GHOST_CHOICES` (round to the first)."""
    later = [s for s in GHOST_CHOICES if s > seconds]
    return later[0] if later else GHOST_CHOICES[0]


class Ghosting:
    """The ghost of the change pending now, recomputed as the change varies.

    Args:
        seconds: simulated seconds to look ahead (0: no ghost at all).
        clock: real seconds (injected by tests).
    """

    def __init__(
        self, seconds: float = DEFAULT_SECONDS, clock: Callable[[], float] = time.perf_counter
    ) -> None:
        self.clock = clock
        self.ghost: Ghost | None = None  #: the ghost of the change as last computed
        self.took = 0.0  #: real seconds the last ghost took
        self.made = 0  #: ghosts computed so far
        self._seconds = 0.0
        self._foresight: Foresight | None = None
        self._due = 0.0  # real time at which the next ghost may start
        self._shown: Asked | None = None  # what ``ghost`` was made of
        self.waiting = False  #: a change is pending that ``ghost`` does not show yet
        self.seconds = seconds

    @property
    def seconds(self) -> float:
        """Simulated seconds a ghost looks ahead (0: none is made)."""
        return self._seconds

    @seconds.setter
    def seconds(self, seconds: float) -> None:
        if seconds == self._seconds:
            return
        self._seconds = seconds
        self._foresight = Foresight(seconds) if seconds > 0 else None
        self._due = 0.0  # the first ghost of the new look-ahead at once
        self.clear()

    def clear(self) -> None:
        """Nothing is pending: no ghost."""
        self.ghost, self._shown, self.waiting = None, None, False

    def follow(
        self,
        world: World,
        change: Sequence[Command] | None,
        scheduled: Sequence[Timed] = (),
    ) -> Ghost | None:
        """The ghost of ``change`` given to ``world`` now (None or empty: nothing pending, and
        nothing is computed); a new one when it is due, else the last one made.

        Args:
            world: the world the change would be given to (a copy of the live world before a
                drag, or the live world itself: it is not touched).
            change: the commands of the change.
            scheduled: commands the run gives anyway at their steps, in both futures.

        A change the world refuses has no ghost.
        """
        if not change or self._foresight is None:
            self.clear()
            return None
        asked: Asked = (
            id(world),
            world.step_count,
            world.state_hash(),
            list(change),
            list(scheduled),
        )
        if asked == self._shown:
            self.waiting = False
            return self.ghost
        now = self.clock()
        if now < self._due:
            self.waiting = True
            return self.ghost
        try:
            ghost: Ghost | None = self._foresight.ghost(world, list(change), scheduled)
        except ScriptRefusedError:
            ghost = None
        done = self.clock()
        self.took, self.made = done - now, self.made + 1
        late = now - self._due  # a frame late, say: keep the cadence of GHOST_EVERY
        start = self._due if 0 <= late < GHOST_EVERY else now
        self._due = max(start + GHOST_EVERY, done + GHOST_REST)
        self.ghost, self._shown, self.waiting = ghost, asked, False
        return ghost
