"""Playing a replay back: the recorded run re-simulated, with seeking to any step.

A replay holds no states, only the level, the seed and the commands; the run is simulated
again, which gives the same states bit for bit. To seek quickly, copies of the world
(:meth:`World.copy`) are kept every :data:`SNAPSHOT_SECONDS` of simulated time as the run is
first simulated; a seek starts from the nearest copy at or before the step and runs forward.
:meth:`Playback.build_index` simulates ahead to make those copies, a little at a time.

"The world at step ``s``" is the state after ``s`` motion steps and after the commands given
at step ``s`` (what the player saw when they stopped there).

A copy is only kept at a step where no two solid shapes touch: a copy made during a contact
goes on exactly as the original does in most cases but not in all (when a body then touches
several things in one step, the contact solver's result may differ in the last digits; see
:func:`vehicles.internals.copy_space`; two copies agree with each other), while one made
without contacts always does. Overlapping a region (a sensor shape, which the solver leaves
alone) does not count. During a long contact the copies wait for it to end, and a seek there
simulates further; :meth:`Playback.run_at` gives a run of its own at any step that way.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from vehicles.commands.script import Script, ScriptRefusedError
from vehicles.commands.session import Session
from vehicles.internals import cached_contacts
from vehicles.replay.format import Replay
from vehicles.run.service import Run
from vehicles.world.world import World

SNAPSHOT_SECONDS = 0.5  # simulated seconds between kept copies of the world
INDEX_CHUNK = 16  # motion steps the index is built by between looks at the clock


class DivergenceError(Exception):
    """The re-run cannot follow the recording: a recorded command is refused at its step."""

    def __init__(self, step: int, reason: str) -> None:
        self.step = step
        self.reason = reason
        super().__init__(f"step {step}: {reason}")

    @classmethod
    def of(cls, refusal: ScriptRefusedError) -> DivergenceError:
        return cls(refusal.step, f"command {refusal.index} refused: {refusal.reason}")


@dataclass
class _Snapshot:
    world: World  # the world after a step, before that step's commands
    next_command: int  # index of the first command not applied in ``world``


def replay_run(replay: Replay, world: World | None = None, applied: int = 0) -> Run:
    """A re-run of ``replay`` by the run service: from its start, or going on from ``world``
    (a copy of the re-run's world) with its first ``applied`` commands applied.

    Raises:
        DivergenceError: a command due now is refused.
    """
    if world is None:
        session = Session(replay.level, seed=replay.seed)
    else:
        session = Session.going_on(replay.level, world)
    try:
        return Run(
            session,
            Script(replay.commands, applied),
            stop_at_decision=False,
            end=replay.end_step,
        )
    except ScriptRefusedError as exc:
        raise DivergenceError.of(exc) from None


class Playback:
    """A replay, re-simulated, at one step at a time (``world``), seekable.

    Args:
        replay: the recorded run.
        snapshot_seconds: simulated seconds between kept copies of the world.
        positions_every: keep every moving object's position every this many motion steps
            as the run is simulated (:meth:`path`; a window draws trails from them after a
            seek), or None.

    Raises:
        DivergenceError: a command at step 0 is refused.
    """

    def __init__(
        self,
        replay: Replay,
        snapshot_seconds: float = SNAPSHOT_SECONDS,
        positions_every: int | None = None,
    ) -> None:
        self.replay = replay
        self.snapshot_every = max(1, round(snapshot_seconds / replay.level.world.time_step))
        self.snapshots: dict[int, _Snapshot] = {}
        self.positions_every = positions_every
        # each moving object's world position (world units), by name, at the steps kept
        self._positions: dict[int, dict[str, tuple[float, float]]] = {}
        self.run = self._watched(replay_run(replay))
        self._keep(self.run)
        self._indexed = False
        self._indexer: Run | None = None

    @property
    def world(self) -> World:
        """The world at the current step (replaced by a seek)."""
        return self.run.world

    @property
    def step(self) -> int:
        return self.world.step_count

    @property
    def end(self) -> int:
        return self.replay.end_step

    @property
    def at_end(self) -> bool:
        return self.step >= self.end

    def advance(self, steps: int = 1) -> int:
        """Play ``steps`` steps forward (not past the end); returns how many ran.

        Raises:
            DivergenceError: a recorded command is refused.
        """
        return _step(self.run, steps)

    def seek(self, step: int) -> None:
        """Put the world at ``step`` (clamped to the recording), from the nearest kept copy."""
        step = max(0, min(step, self.end))
        here = self.step
        start = max((s for s in self.snapshots if s <= step), default=0)
        if not (start <= here <= step):
            self.run = self._from_snapshot(start)
        self.advance(step - self.step)

    def build_index(self, seconds: float | None = None) -> bool:
        """Simulate ahead of the furthest kept copy, keeping copies, for at most ``seconds``
        of real time (None: to the end). Returns whether the whole run is indexed."""
        deadline = None if seconds is None else time.perf_counter() + seconds
        if self.indexed:
            return True
        if self._indexer is None:
            self._indexer = self._from_snapshot(max(self.snapshots))
        indexer = self._indexer
        while not indexer.at_end:
            _step(indexer, INDEX_CHUNK)
            if deadline is not None and time.perf_counter() > deadline:
                return False
        self._indexer = None
        self._indexed = True
        return True

    @property
    def indexed(self) -> bool:
        """Whether the run has been simulated to the end, keeping copies, once."""
        return self._indexed or self.end == 0

    @property
    def indexed_to(self) -> int:
        """The furthest step with a kept copy."""
        return max(self.snapshots)

    @property
    def reach(self) -> int:
        """The furthest step a seek gets to without simulating more than one interval
        between copies: the end once the whole run is indexed."""
        if self.indexed:
            return self.end
        return min(self.indexed_to + self.snapshot_every, self.end)

    def run_at(self, step: int) -> Run:
        """A re-run of its own at ``step`` (clamped to the recording), made from the nearest
        kept copy at or before it and run forward: exact even where a copy of the world at
        ``step`` would not be (during a contact), and independent of :attr:`world`.

        Raises:
            DivergenceError: a recorded command is refused.
        """
        step = max(0, min(step, self.end))
        run = self._from_snapshot(max(s for s in self.snapshots if s <= step))
        run.observers.clear()  # it keeps no copies for the playback
        _step(run, step - run.world.step_count)
        return run

    def take_over(self) -> Session:
        """A session that goes on from the current step as a normal run: its world is a copy
        of the world here, with the journal of the commands that led to it."""
        return Session.going_on(self.replay.level, self.world.copy())

    def _from_snapshot(self, step: int) -> Run:
        snap = self.snapshots[step]
        return self._watched(replay_run(self.replay, snap.world.copy(), snap.next_command))

    def _watched(self, run: Run) -> Run:
        """``run``, keeping copies of its world as it goes."""
        run.observers.append(lambda _world: self._keep(run))
        return run

    def path(self, names: list[str], points: int) -> np.ndarray:
        """``(k, len(names), 2)``: the objects' kept positions (world units) at the last
        ``k <= points`` kept steps up to the current one, oldest first; an object not there
        at a step is where it is now."""
        now = self.world.bodies.position
        here = {o.name: now[o.body_index] for o in self.world.moving}
        kept = self.path_steps(points)
        path = np.empty((len(kept), len(names), 2))
        for k, step in enumerate(kept):
            at = self._positions[step]
            path[k] = [at.get(name, here[name]) for name in names]
        return path

    def path_steps(self, points: int) -> list[int]:
        """The motion steps of :meth:`path`'s rows (for the same ``points``), oldest first."""
        return sorted(s for s in self._positions if s <= self.step)[-points:]

    def _keep(self, run: Run) -> None:
        """Keep a copy of the run's world if one is due (and it can be copied exactly), and
        its positions if they are kept and due."""
        world = run.world
        step = world.step_count
        every = self.positions_every
        if every is not None and step % every == 0 and step not in self._positions:
            at = world.bodies.position
            self._positions[step] = {o.name: tuple(at[o.body_index]) for o in world.moving}
        last = max((s for s in self.snapshots if s <= step), default=None)
        due = last is None or step - last >= self.snapshot_every
        if due and step not in self.snapshots and copies_exactly(world):
            self.snapshots[step] = _Snapshot(world.copy(), run.script.next)


def _step(run: Run, steps: int) -> int:
    try:
        return run.step(steps)
    except ScriptRefusedError as exc:
        raise DivergenceError.of(exc) from None


def copies_exactly(world: World) -> bool:
    """Whether a copy of the world goes on exactly as it does: no contact between solid shapes
    is cached in its space (see the module; overlaps with a region, a sensor shape that the
    solver leaves alone, do not count)."""
    return all(a.sensor or b.sensor for a, b in cached_contacts(world.space))
