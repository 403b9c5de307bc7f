"""The ghost of the future: where every moving object goes over the next seconds with a pending
change and without it, and the step where the two part.

Both futures run on copies of the world (:meth:`World.copy`) by the run service
(:class:`~vehicles.run.service.Run`), never on the world itself: the copy without the change
goes on by the run's own rule (it stops at the step its goal is decided, as the live run does,
and applies the commands already scheduled at their steps); the copy with it has the change's
commands applied first, as the player would give them now. Each records the world-frame
position of every moving object (vehicles and props) after every step, into one array made
before it starts: the ghost allocates nothing else per step (the world's step allocates what it
always does).

Cheap while a change is being dragged: :class:`Foresight` keeps the future without the change,
keyed by the world's state hash and step (and its level, which holds its networks and parts,
and the scheduled commands), so each new value of the change runs one future, one copy and at
most ``seconds / time_step`` steps. A change that leaves the world as it was (the same level and
state hash once applied: a slider dragged back to where it started) reuses that future and
runs nothing. A future stops early at the step its goal is decided.

Where a copy cannot go on bit for bit (:meth:`World.copy`,
:func:`vehicles.internals.copy_space`): a copy made with no solid contact cached goes on exactly
as the world does (the usual case, nothing touching when the player stops to change something;
replay seeking relies on it; 251 such copies, every 50th step of the shipped levels, all did
for 5 s), and so does one made during a contact, unless a body then touches several things
in one step (chipmunk solves those contacts in the order of its shape index, which a copy
builds anew) or two shapes that have just separated touch again within the space's collision
persistence: then the future without the change differs from the one the world really takes in
the last digits at first, growing with the contacts that follow. Measured over 5 s on every
shipped level (a campaign level with its solution), in 88 copies made during a contact (every
fifth contact step, up to 12 a level): 84 went on exactly, the others differed by at most
1.2e-4 world units, with the same outcome (pymunk's own copy, without the bias velocities and
with separated contacts restored as going on: 20 of 88 exact, up to 526 units apart, 16
outcomes changed). Two copies made at the same moment agree with each other, so
the ghost's two futures, and the step where they part, are exact whatever the world is doing.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from vehicles.commands.base import Command
from vehicles.commands.script import Timed
from vehicles.level.schema import LevelSpec
from vehicles.run.service import Run
from vehicles.run.summary import Summary
from vehicles.world.world import World

DEFAULT_SECONDS = 5.0  # simulated seconds a ghost looks ahead
#: World units by which a ghost's future may differ from the world's real future over 5 s when
#: its copy was made during a solid contact: the measured 1.2e-4 (module docstring) with a
#: margin; ``tests/test_ghost.py`` holds the ghost to it.
CONTACT_DRIFT = 1e-3


def steps_ahead(world: World, seconds: float) -> int:
    """Motion steps of ``seconds`` of simulated time at the world's time step (at least 1)."""
    return max(1, round(seconds / world.spec.time_step))


@dataclass(frozen=True)
class Future:
    """One future of a world.

    Attributes:
        start: the motion step it starts from.
        names: the moving objects (vehicles and props) at its start, in world order.
        paths: ``(steps + 1, objects, 2)`` world-frame positions, world units: row ``k`` is
            step ``start + k`` (row 0 the start, after the change); NaN past ``made`` and
            where an object is not in the world.
        made: motion steps made (fewer than asked when the run stopped at its goal's decision).
        summary: how the run stood at the end.
    """

    start: int
    names: tuple[str, ...]
    paths: np.ndarray
    made: int
    summary: Summary

    def path(self, name: str) -> np.ndarray:
        """``(made + 1, 2)`` one object's positions, world frame."""
        return self.paths[: self.made + 1, self.names.index(name)]


@dataclass(frozen=True)
class Ghost:
    """Two futures of a world, without a change and with it.

    Attributes:
        without: the future without the change.
        with_change: the future with it.
        parted: for every moving object, the first motion step at which its positions in the
            two futures differ (bit for bit), or None when they never do in the steps both
            made; an object in one future only parts at the start.
        first: the earliest of ``parted``, None when no object's paths part.
    """

    without: Future
    with_change: Future
    parted: dict[str, int | None]
    first: int | None


def part(without: Future, with_change: Future) -> Ghost:
    """The two futures, and where each object's paths part (see :class:`Ghost`)."""
    common = min(without.made, with_change.made) + 1
    parted: dict[str, int | None] = {}
    for name in dict.fromkeys(without.names + with_change.names):
        if name not in without.names or name not in with_change.names:
            parted[name] = with_change.start
            continue
        a = without.paths[:common, without.names.index(name)]
        b = with_change.paths[:common, with_change.names.index(name)]
        same = (a == b) | (np.isnan(a) & np.isnan(b))
        differs = np.flatnonzero(~same.all(axis=1))
        parted[name] = int(with_change.start + differs[0]) if len(differs) else None
    found = [s for s in parted.values() if s is not None]
    return Ghost(without, with_change, parted, min(found) if found else None)


class _Paths:
    """A run's observer: every moving object's position after every step, into one array."""

    def __init__(self, world: World, steps: int) -> None:
        self.names = tuple(o.name for o in world.moving)
        self.paths = np.full((steps + 1, len(self.names), 2), np.nan)
        self.row = 0
        self._revision = -1
        self._rows = np.zeros(0, dtype=np.intp)
        self._whole = True
        self.observe(world)

    def observe(self, world: World) -> None:
        if world.revision != self._revision:  # objects came or went: look the rows up again
            by_name = world.by_name
            self._rows = np.array(
                [by_name[n].body_index if n in by_name else -1 for n in self.names], np.intp
            )
            self._whole = bool((self._rows >= 0).all())
            self._revision = world.revision
        if self.row >= len(self.paths):
            return
        out = self.paths[self.row]
        if self._whole:
            np.take(world.bodies.position, self._rows, axis=0, out=out)
        else:
            there = self._rows >= 0
            out[there] = world.bodies.position[self._rows[there]]
        self.row += 1


def future(
    world: World,
    steps: int,
    script: Sequence[Timed] = (),
    stop_at_decision: bool = True,
) -> Future:
    """Run ``world`` (a copy: it is changed) ``steps`` motion steps by the run service.

    Args:
        world: the world to run, in place.
        steps: motion steps at most.
        script: commands due at their motion steps (step order); those due now are applied
            first.
        stop_at_decision: stop at the step the goal is decided (the live run's rule).

    Raises:
        ScriptRefusedError: a command is refused.
    """
    return _Running(world, steps, script, stop_at_decision).finish()


class _Running:
    """A future started (its commands due now applied, its start recorded), to be finished."""

    def __init__(
        self, world: World, steps: int, script: Sequence[Timed], stop_at_decision: bool
    ) -> None:
        self.start = world.step_count
        self.steps = steps
        self.run = Run.going_on(
            world, script, stop_at_decision=stop_at_decision, end=self.start + steps
        )
        self.paths = _Paths(self.run.world, steps)
        self.run.observers.append(self.paths.observe)

    def finish(self) -> Future:
        made = self.run.step(self.steps)
        paths = self.paths
        return Future(self.start, paths.names, paths.paths, made, self.run.summary())


def merged(scheduled: Sequence[Timed], change: Sequence[Timed]) -> list[Timed]:
    """The scheduled commands and a change's, in step order (the scheduled ones first at the
    same step)."""
    return sorted([*scheduled, *change], key=lambda timed: timed[0])


@dataclass
class _Kept:
    """The future without a change, and what it was made from."""

    key: tuple[str, int]
    level: LevelSpec
    scheduled: list[Timed]
    steps: int
    stop_at_decision: bool
    future: Future


class Foresight:
    """Ghosts of a world's futures, keeping the one without a change while the change varies.

    Args:
        seconds: simulated seconds to look ahead.
        stop_at_decision: stop a future at the step its goal is decided (as the live run does).
    """

    def __init__(self, seconds: float = DEFAULT_SECONDS, stop_at_decision: bool = True) -> None:
        if not (math.isfinite(seconds) and seconds > 0):
            raise ValueError(f"expected seconds above 0, got {seconds}")
        self.seconds = seconds
        self.stop_at_decision = stop_at_decision
        self._kept: _Kept | None = None

    def ghost(
        self,
        world: World,
        change: Sequence[Command | Timed],
        scheduled: Sequence[Timed] = (),
    ) -> Ghost:
        """Where every moving object of ``world`` goes over the next ``seconds`` without and
        with ``change``; ``world`` itself is not touched.

        Args:
            world: the live world.
            change: the pending change: commands to give now, or ``(step, command)`` to give at
                motion steps from now on.
            scheduled: commands the run will give anyway, ``(step, command)`` (a script's
                pending ones, a replay's later ones), in both futures.

        Raises:
            ScriptRefusedError: a command of the change (or a scheduled one) is refused.
        """
        now = world.step_count
        timed = [c if isinstance(c, tuple) else (now, c) for c in change]
        without = self.without(world, scheduled)
        if not timed:
            return part(without, without)
        steps = steps_ahead(world, self.seconds)
        running = _Running(world.copy(), steps, merged(scheduled, timed), self.stop_at_decision)
        if all(step == now for step, _ in timed) and self._unchanged(running.run.world):
            return part(without, without)  # the change left the world as it was
        return part(without, running.finish())

    def _unchanged(self, world: World) -> bool:
        """Whether ``world`` (a copy with a change applied) is the world the kept future was
        made from: the same level (networks, parts, clock) and the same state."""
        kept = self._kept
        return (
            kept is not None
            and world.level == kept.level
            and (world.state_hash(), world.step_count) == kept.key
        )

    def without(self, world: World, scheduled: Sequence[Timed] = ()) -> Future:
        """The future of ``world`` without a change (kept while the world stays as it is)."""
        steps = steps_ahead(world, self.seconds)
        key = (world.state_hash(), world.step_count)
        kept = self._kept
        if (
            kept is not None
            and kept.key == key
            and kept.level is world.level
            and kept.steps == steps
            and kept.stop_at_decision == self.stop_at_decision
            and kept.scheduled == list(scheduled)
        ):
            return kept.future
        made = future(world.copy(), steps, list(scheduled), self.stop_at_decision)
        self._kept = _Kept(key, world.level, list(scheduled), steps, self.stop_at_decision, made)
        return made

    def forget(self) -> None:
        """Drop the kept future (it is made again at the next ghost)."""
        self._kept = None
