"""The run service: one run of a level, stepped the same way for every caller.

The command line (``run``, ``campaign``, ``sweep``), the solver, replay verification and
playback, ``export``, ``keyframes`` and the game window all drive a :class:`Run`. It holds:

- a :class:`~vehicles.commands.session.Session`: the world and the one edit history;
- a :class:`~vehicles.commands.script.Script`: commands due at given steps (a command file, a
  replay's command list), applied as the run reaches them;
- optionally, a :class:`~vehicles.replay.recorder.Recorder` for each world the run shows
  (a Reset starts a new world, and so a new recording);
- observers, called with the world after every motion step (what must see the start state,
  a trace, is made on the session's world before the run: the run applies the commands due
  at the start when it is made);
- the rule for when it stops: at the step its goal is decided (:attr:`World.decided`), and
  at ``end`` when it has one.

One motion step of a run is: ``before_step`` hooks, ``World.step``, the recorder's hash, the
observers (they see the state before that step's commands), then the commands due at the new
step. So the world at step ``s`` is the state after ``s`` motion steps and the commands given
at ``s``, what a player saw when they stopped there.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, TextIO, TypedDict, Unpack

from vehicles.commands.base import Command
from vehicles.commands.script import Script, Timed
from vehicles.commands.session import Session
from vehicles.level.schema import LevelSpec
from vehicles.limits import MAX_STEPS
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import NodeType
from vehicles.run.progressbar import progress_bar
from vehicles.run.summary import Summary, summarise
from vehicles.world.world import World

if TYPE_CHECKING:  # recording is imported only by runs that record (a plain run starts faster)
    from vehicles.replay.format import Replay
    from vehicles.replay.recorder import Recorder

DEFAULT_STEPS = 3000  # motion steps of a level without a goal time limit
PROGRESS_CHUNK = 64  # motion steps between a progress bar's updates

#: Sees the world after every motion step (before that step's commands).
Observer = Callable[[World], None]


class RunOptions(TypedDict, total=False):
    """:class:`Run`'s options, for the constructors that build its session."""

    record: bool
    source: str
    earlier: Mapping[int, str] | None
    observers: Sequence[Observer]
    stop_at_decision: bool
    end: int | None


def steps_for(world: World, steps: int | None) -> int:
    """The steps a run makes: as asked, else the goal's time limit, else
    :data:`DEFAULT_STEPS`."""
    if steps is not None:
        return steps
    goal = world.level.goal
    if goal is not None and goal.time_limit is not None:
        return math.ceil(goal.time_limit / world.spec.time_step - 1e-9)
    return DEFAULT_STEPS


class Run:
    """One run: a session, its script and recorders, stepped by the module's rule.

    Args:
        session: the world and its history.
        script: commands due at their steps (none by default).
        record: keep a recorder for each world the run shows.
        source: the level's file, to name in recordings.
        earlier: state hashes known for the session's world before now (a replay taken over).
        observers: called with the world after every motion step.
        stop_at_decision: stop stepping at the step the goal is met or failed.
        end: stop stepping at this motion step (a replay's end); a run never goes past
            :data:`vehicles.limits.MAX_STEPS` (a window left running included), so its
            replay always reads back.

    Raises:
        ScriptRefusedError: a command due at the start is refused.
    """

    def __init__(
        self,
        session: Session,
        script: Script | None = None,
        *,
        record: bool = False,
        source: str = "",
        earlier: Mapping[int, str] | None = None,
        observers: Sequence[Observer] = (),
        stop_at_decision: bool = True,
        end: int | None = None,
    ) -> None:
        self.session = session
        self.script = script if script is not None else Script([])
        self.source = source
        self.record = record
        self.recorders: list[Recorder] = []
        self.observers = list(observers)
        #: Called before every motion step (the window's trails).
        self.before_step: list[Callable[[], None]] = []
        self.stop_at_decision = stop_at_decision
        self.end = MAX_STEPS if end is None else min(end, MAX_STEPS)
        if record:
            from vehicles.replay.recorder import Recorder

            self.recorders.append(
                Recorder(session.world, source=source, earlier=dict(earlier or {}))
            )
        self.settle()

    @classmethod
    def of_level(
        cls,
        level: LevelSpec,
        seed: int | None = None,
        commands: Sequence[Timed] = (),
        registry: Mapping[str, NodeType] = NODE_TYPES,
        **options: Unpack[RunOptions],
    ) -> Run:
        """A new run of ``level`` (with ``seed``), applying ``commands`` at their steps; the
        other options are :class:`Run`'s."""
        session = Session(level, seed=seed, registry=registry)
        return cls(session, Script(commands), **options)

    @classmethod
    def going_on(
        cls, world: World, commands: Sequence[Timed] = (), **options: Unpack[RunOptions]
    ) -> Run:
        """A run of a world that already exists (built, or copied, by the caller), applying
        ``commands`` at their steps; the other options are :class:`Run`'s."""
        return cls(Session.going_on(world.origin, world), Script(commands), **options)

    @property
    def world(self) -> World:
        """The world running now (Reset and undo may put another in its place)."""
        return self.session.world

    # -- stepping ------------------------------------------------------------------------

    @property
    def at_end(self) -> bool:
        """Whether the run has reached its ``end`` step."""
        return self.world.step_count >= self.end

    @property
    def stopped(self) -> bool:
        """Whether the run is over: its goal decided (when it stops at decisions) or its end
        reached."""
        return self.at_end or (self.stop_at_decision and self.world.decided)

    def step(self, count: int = 1) -> int:
        """Make up to ``count`` motion steps; returns how many were made. A run that stops
        at decisions stops at the step its goal is decided; asked to step once it is decided,
        it steps on (a player watching what follows). It never steps past its end.

        Raises:
            ScriptRefusedError: a command due at a step reached is refused (the steps made stand).
        """
        watching = self.stop_at_decision and not self.world.decided
        made = 0
        while made < count and not self.at_end:
            recorder = self.recorder
            for hook in self.before_step:
                hook()
            world = self.world
            world.step()
            made += 1
            if recorder is not None:
                recorder.after_step()
            for observe in self.observers:
                observe(world)
            self.settle()
            if watching and self.world.decided:
                break
        return made

    def finish(self, steps: int | None = None, progress: TextIO | None = None) -> Summary:
        """Step until the run stops or has made ``steps`` motion steps in all (default: the
        goal's time limit, else :data:`DEFAULT_STEPS`); returns its summary.

        Args:
            steps: motion steps from t = 0 at most.
            progress: where to draw a progress bar (a terminal), or None.
        """
        total = steps_for(self.world, steps)
        left = max(0, total - self.world.step_count)
        with progress_bar(left, "run", progress) as advance:
            while left > 0 and not self.stopped:
                made = self.step(min(left, PROGRESS_CHUNK))
                advance(made)
                left -= made
        return self.summary()

    def settle(self) -> int:
        """Apply the script's commands due at the current step; returns how many.

        Raises:
            ScriptRefusedError: one is refused.
        """
        if self.script.next >= len(self.script.commands):
            return 0
        self.recorder  # noqa: B018 - the run's state is recorded before its commands
        return self.script.apply_due(self.session)

    # -- the player's changes ------------------------------------------------------------

    def do(self, command: Command, merge: bool = False) -> None:
        """Apply a command to the running world, in the history (see ``Session.do``).

        Raises:
            CommandError: refused; nothing changed.
        """
        self.recorder  # noqa: B018 - the run's first state is recorded before its commands
        self.session.do(command, merge=merge)

    def undo(self) -> str | None:
        """Undo the last change of any kind (``Session.undo``)."""
        return self.session.undo()

    def redo(self) -> str | None:
        """Redo the last undone change (``Session.redo``)."""
        return self.session.redo()

    def reset(self) -> None:
        """Start again from t = 0 with the player's edits (``Session.reset``)."""
        self.session.reset()

    def restore(self) -> None:
        """Start again from the level as shipped (``Session.restore``)."""
        self.session.restore()

    # -- what it gives -------------------------------------------------------------------

    @property
    def recorder(self) -> Recorder | None:
        """The recorder of the world running now (made the first time that world is seen);
        None when the run is not recorded."""
        if not self.record:
            return None
        world = self.world
        for recorder in self.recorders:
            if recorder.world is world:
                return recorder
        from vehicles.replay.recorder import Recorder

        recorder = Recorder(world, source=self.source)
        self.recorders.append(recorder)
        return recorder

    def summary(self, world: World | None = None) -> Summary:
        """How the run (or another ``world`` it showed) stands now."""
        return summarise(world or self.world)

    def replay(self, recorder: Recorder | None = None) -> Replay:
        """The replay of the world running now (or of ``recorder``'s), with its summary.

        Raises:
            ValueError: the run is not recorded.
        """
        recorder = recorder or self.recorder
        if recorder is None:
            raise ValueError("the run is not recorded")
        return recorder.replay(self.summary(recorder.world).as_dict())
