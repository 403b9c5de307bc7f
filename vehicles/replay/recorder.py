"""Recording a run: the state hash every K motion steps while it runs, and the replay on demand.

The run's commands are already journaled by the world (:class:`~vehicles.commands.Session`
stamps each with its motion step), and the level it started from is ``world.origin``; the
recorder adds the proof, a state hash every ``every`` steps, and puts it all in a
:class:`~vehicles.replay.format.Replay`.
"""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Any

from vehicles import __version__
from vehicles.commands.base import command_from_data
from vehicles.replay.format import Replay
from vehicles.world.world import World

HASH_SECONDS = 1.0  # simulated seconds between state hashes by default


def default_every(world: World) -> int:
    """Motion steps in :data:`HASH_SECONDS` of simulated time (at least 1)."""
    return max(1, round(HASH_SECONDS / world.spec.time_step))


class Recorder:
    """Follows one world (one run) and makes its replay.

    Args:
        world: the run, at any step (the hashes of steps before this one are ``earlier``).
        every: motion steps between hashes (default: one simulated second).
        source: where the level came from, a label for the file.
        earlier: hashes known for this run up to now (a replay taken over part way); those
            of later steps are left out.
    """

    def __init__(
        self,
        world: World,
        every: int | None = None,
        source: str = "",
        earlier: dict[int, str] | None = None,
    ) -> None:
        self.world = world
        self.every = every or default_every(world)
        self.source = source
        now = world.step_count
        self.hashes = {s: h for s, h in (earlier or {}).items() if s <= now}
        #: When the recording began (names its file).
        self.began = datetime.now(UTC)
        self.after_step()

    def after_step(self) -> None:
        """Call after every motion step (and before that step's commands)."""
        step = self.world.step_count
        if step % self.every == 0 and step not in self.hashes:
            self.hashes[step] = self.world.state_hash()

    @property
    def eventful(self) -> bool:
        """Whether there is anything to watch: a step run (edits made before the first step
        are in the next run that steps; a run of none would replay as one still frame)."""
        return self.world.step_count > 0

    def replay(self, outcome: dict[str, Any] | None = None) -> Replay:
        """The run so far as a replay (its end is the world as it is now)."""
        w = self.world
        commands = [(step, command_from_data(data)) for step, data in w.journal]
        return Replay(
            level=w.origin,
            seed=w.seed,
            every=self.every,
            commands=commands,
            hashes={s: h for s, h in self.hashes.items() if s <= w.step_count},
            end_step=w.step_count,
            end_hash=w.state_hash(),
            program=__version__,
            recorded=datetime.now(UTC).isoformat(timespec="seconds"),
            source=self.source,
            outcome=outcome,
        )
