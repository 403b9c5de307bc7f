"""The play controller: what a player's intents do to one level's run, without pygame.

The play screen maps keys, clicks and fields to the methods here and shows what they answer.
Every change is a command on the live world, done through the :class:`~vehicles.run.service.
Run` (the one history: undo and redo, Reset and Restore included); the work is autosaved after
every change; every world the run shows is recorded and kept as a replay (at the level's end,
on demand, on leaving). A puzzle's rules refuse what they forbid, and its result is taken once
when the goal is decided.

Each intent answers with a :class:`Reply`: what to tell the player, and whether it was refused.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from vehicles.autosave import Autosaves, data_folder, in_folder
from vehicles.campaign.progress import AttemptRecord
from vehicles.commands import (
    AddObject,
    Command,
    CommandError,
    Move,
    RemoveObject,
    Retime,
    Session,
    SetBehaviour,
    SetColour,
    SetControl,
    SetEffector,
    SetPresent,
    SetSensor,
)
from vehicles.errors import InputError
from vehicles.level.constraints import check_part_edit, wired_blueprint
from vehicles.level.edit import ObjectKind
from vehicles.level.io import level_from_data, save_level
from vehicles.level.schema import ControlMode, LevelSpec
from vehicles.network.model import Network
from vehicles.play.describe import part_spec
from vehicles.play.params import part_fields
from vehicles.play.puzzle import Puzzle
from vehicles.play.values import parse_number
from vehicles.replay.store import Recordings
from vehicles.run.service import Run
from vehicles.run.summary import Summary
from vehicles.world.world import World

LEVELS_FOLDER = "levels"  # in the user's data folder: where the player's levels go
DEFAULT_SAVE = "my-level.toml"
#: What a new object placed by the player is, besides its name and position.
NEW_OBJECTS: dict[str, dict[str, object]] = {
    "obstacle": {"shape": {"box": [40.0, 40.0]}},
    "prop": {"shape": {"box": [24.0, 24.0]}, "mass": 1.0},
    "region": {"shape": {"circle": 40.0}, "colour": "#40e060"},  # a puzzle's goal
}
MIN_TIME_STEP, MAX_TIME_STEP = 1e-4, 1.0  # seconds: what the clock field accepts
MAX_CLOCK_COUNT = 64  # ticks per step and pulses per tick the clock fields accept
NOT_SAVED = "This level is not editable, so it is not saved as a level (your network is kept)"
RESET_SAID = "Reset: the run starts again with your edits (Ctrl+Z undoes it)"


@dataclass(frozen=True)
class Reply:
    """What an intent answers: words for the player (empty: nothing to say) and whether the
    intent was refused."""

    text: str = ""
    refused: bool = False

    @classmethod
    def no(cls, reason: str) -> Reply:
        return cls(f"Refused: {reason}", refused=True)


@dataclass(frozen=True)
class Result:
    """A puzzle run's result, as taken when its goal was decided.

    Attributes:
        summary: the run's figures.
        earlier: the attempts recorded before this one (for the histogram).
        said: what to tell the player about keeping it (a failure to write progress).
    """

    summary: Summary
    earlier: tuple[AttemptRecord, ...]
    said: Reply


class PlayController:
    """One level being played: its run, its history, its autosave, recordings and puzzle.

    Args:
        level: the level as opened.
        source: its file (names the autosave and the replays; saving goes beside it).
        session: a session to go on with (a replay taken over), instead of a new one.
        earlier: the state hashes its run had before (a replay taken over).
        puzzle: the level's goal, rules and progress, when it is played as a puzzle.
        autosaves: where the player's work is kept (default: the data folder's).
        on_new_run: called with the run each time one is made (the screen hooks its view).
    """

    def __init__(
        self,
        level: LevelSpec,
        source: str = "",
        session: Session | None = None,
        earlier: dict[int, str] | None = None,
        puzzle: Puzzle | None = None,
        autosaves: Autosaves | None = None,
        on_new_run: Callable[[Run], None] | None = None,
    ) -> None:
        self.start_level = level
        self.source = source
        self.puzzle = puzzle
        # A puzzle with rules is solved by wiring, not by building: no objects placed.
        self.editable = level.editable and (puzzle is None or level.constraints is None)
        self.autosaves = autosaves or Autosaves()
        self.restorable: LevelSpec | None = None
        self.decided = False  # the current run's result has been taken
        self._on_new_run = on_new_run
        self.run = self._new_run(session or Session(level), earlier)

    @property
    def session(self) -> Session:
        return self.run.session

    @property
    def world(self) -> World:
        """The running world (Reset and undo may put another one in its place)."""
        return self.run.world

    def _new_run(self, session: Session, earlier: dict[int, str] | None = None) -> Run:
        run = Run(
            session,
            record=True,
            source=self.source,
            earlier=earlier,
            stop_at_decision=self.puzzle is not None,
        )
        self.recordings = Recordings(run)
        if self._on_new_run is not None:
            self._on_new_run(run)
        return run

    def step(self, count: int) -> int:
        """Make up to ``count`` motion steps (a puzzle stops at its decision)."""
        return self.run.step(count)

    # -- changes -------------------------------------------------------------------------

    def do(self, command: Command, merge: bool = False) -> Reply:
        """Apply a command; a refusal says why. Applied, the work is autosaved.

        Args:
            command: the change.
            merge: one history entry with the last one (the moves of one drag).
        """
        try:
            self.run.do(command, merge=merge)
        except CommandError as exc:
            return Reply.no(exc.reason)
        return self.autosave()

    def step_history(self, redo: bool = False) -> Reply:
        """Undo (or redo) the last change of any kind, Reset included."""
        try:
            what = self.run.redo() if redo else self.run.undo()
        except CommandError as exc:
            return Reply.no(exc.reason)
        if what is None:
            return Reply(f"Nothing to {'redo' if redo else 'undo'}", refused=True)
        saved = self.autosave()
        return saved if saved.refused else Reply(f"{'Redone' if redo else 'Undone'}: {what}")

    def reset(self, said: str = RESET_SAID) -> Reply:
        """Start the run again from t = 0 with the level as the player has edited it."""
        self.run.reset()
        return self._after_new_run(said)

    def restore(self) -> Reply:
        """Back to the level as shipped (the screen asks first; undoable)."""
        self.run.restore()
        return self._after_new_run("Level restored as shipped (Ctrl+Z brings your work back)")

    @property
    def edited(self) -> bool:
        """Whether the run starts from a level the player has changed."""
        return self.session.edited

    def _after_new_run(self, said: str) -> Reply:
        saved = self.autosave()
        return saved if saved.refused else Reply(said)

    def retime(
        self, time_step: str | None = None, ticks: str | None = None, pulses: str | None = None
    ) -> Reply:
        """Change the motion time step (seconds), the ticks per step or the pulses per tick,
        from what the player typed."""
        try:
            if time_step is not None:
                step = parse_number(time_step, MIN_TIME_STEP, MAX_TIME_STEP)
                command = Retime(time_step=step)
            elif ticks is not None:
                count = parse_number(ticks, 1, MAX_CLOCK_COUNT, whole=True)
                command = Retime(ticks_per_step=count)
            else:
                count = parse_number(pulses or "", 1, MAX_CLOCK_COUNT, whole=True)
                command = Retime(max_pulses=count)
        except ValueError as exc:
            return Reply.no(str(exc))
        done = self.do(command)
        return done if done.refused else Reply("Clock changed")

    def edit_pose(self, name: str, x: str, y: str, heading: str, colour: str) -> Reply:
        """Move, turn (degrees) and recolour a moving object, from what the player typed."""
        obj = self.world.by_name[name]
        if not obj.moves:
            return Reply("Fixed objects stay where the level puts them", refused=True)
        try:
            move = Move(name, (parse_number(x), parse_number(y)), parse_number(heading))
        except ValueError as exc:
            return Reply.no(str(exc))
        done = self.do(move)
        if done.refused:
            return done
        if colour.strip() != obj.colour:
            done = self.do(SetColour(name, colour.strip()))
            if done.refused:
                return done
        return Reply("Changed")

    def set_behaviour(self, name: str, on: bool) -> Reply:
        """Put an object under behavioural control, or take it off."""
        done = self.do(SetBehaviour(name, on))
        if done.refused:
            return done
        state = "under behavioural control" if on else "a free body: its network is off"
        return Reply(f"{name} is {state}")

    def toggle_keyframe_control(self) -> Reply:
        """Every object with keyframes follows them, or goes back under behavioural control
        (paper 3)."""
        keyed = any(o.control == "keyframes" for o in self.world.moving)
        mode: ControlMode = "behaviour" if keyed else "keyframes"
        done = self.do(SetControl(mode))
        if done.refused:
            return done
        return Reply(f"The world is under {'behavioural' if keyed else 'keyframe'} control")

    def set_present(self, text: str) -> Reply:
        """Set the present time keyframes are read at, seconds."""
        try:
            command = SetPresent(parse_number(text, low=0.0))
        except ValueError as exc:
            return Reply.no(str(exc))
        done = self.do(command)
        return done if done.refused else Reply(f"Present time {command.time:g} s")

    def edit_part(self, name: str | None, part: str, field: str, text: str) -> Reply:
        """Set a field of a vehicle's sensor or effector (for its whole blueprint), from
        what the player typed; a puzzle's rules may refuse it."""
        spec = part_spec(self.world, name, part)
        obj = self.world.by_name.get(name or "")
        if spec is None or obj is None or obj.blueprint is None:
            return Reply("Only a vehicle's sensors and effectors can be set", refused=True)
        typed = next((f for f in part_fields(spec) if f.name == field), None)
        if typed is None:
            return Reply.no(f"a {part.partition(':')[0]} has no field {field!r}")
        try:
            value = typed.read(text)
        except ValueError as exc:
            return Reply.no(str(exc))
        if self.puzzle is not None and self.rules_apply:
            changed = spec.model_copy(update={field: value})
            refusals = check_part_edit(self.puzzle.level, obj.blueprint, spec, changed)
            if refusals:
                return Reply.no(refusals[0].message)
        kind = part.partition(":")[0]
        command = (SetSensor if kind == "sensor" else SetEffector)(
            obj.blueprint, spec.name, field, value
        )
        done = self.do(command)
        return done if done.refused else Reply(f"{part} {field} set for every {obj.blueprint}")

    # -- building ------------------------------------------------------------------------

    def place(
        self, kind: ObjectKind, where: tuple[float, float], blueprint: str = ""
    ) -> tuple[str | None, Reply]:
        """Place a new obstacle, prop, vehicle (of ``blueprint``) or goal region at a world
        position; returns its name (None when refused) and the reply."""
        if kind == "vehicle" and blueprint not in self.world.level.blueprints:
            return None, Reply("This level has no blueprints to build from", refused=True)
        base = {"vehicle": blueprint, "region": "goal"}.get(kind, kind)
        name = self.new_name(base)
        placed = {"name": name, "position": [where[0], where[1]]}
        spec = {"blueprint": blueprint} if kind == "vehicle" else NEW_OBJECTS[kind]
        done = self.do(AddObject(kind, {**placed, **spec}))
        if done.refused:
            return None, done
        more = "" if kind == "region" else "; click again for another, Esc or right click stops"
        return name, Reply(f"Placed {name} (Ctrl+Z undoes it{more})")

    def new_name(self, base: str) -> str:
        """``base1``, or the first of ``base2``, ``base3``... not yet taken."""
        number = 1
        while f"{base}{number}" in self.world.by_name:
            number += 1
        return f"{base}{number}"

    def delete(self, name: str | None) -> Reply:
        """Delete an object (undoable)."""
        if name is None:
            return Reply("Click an object first", refused=True)
        done = self.do(RemoveObject(name))
        return done if done.refused else Reply(f"Deleted {name} (Ctrl+Z brings it back)")

    def level_path(self, text: str) -> Path:
        """The level file the player named; a bare name is in their levels folder."""
        return in_folder(data_folder(LEVELS_FOLDER), text.strip() or DEFAULT_SAVE)

    def save(self, path_text: str) -> Reply:
        """Save the world's start state (never the positions of the moment) as a level."""
        if not self.editable:
            return Reply(NOT_SAVED, refused=True)
        path = self.level_path(path_text)
        if path.suffix != ".toml":
            return Reply.no("a level file name ends in .toml")
        level = self.world.level
        try:
            check = level.model_dump(mode="json", by_alias=True, exclude_none=True)
            level_from_data(check, str(path))  # refuse before writing anything
            path.parent.mkdir(parents=True, exist_ok=True)
            save_level(level, path)
        except InputError as exc:
            return Reply.no(f"not saved, {exc.problems[0].render('').lstrip(': ')}")
        except OSError as exc:
            return Reply.no(f"cannot save {path}: {exc.strerror}")
        return Reply(f"Saved the level as {path}")

    # -- autosave, replays ---------------------------------------------------------------

    def autosave(self) -> Reply:
        """Keep the player's work (atomically, in the data folder); says only if it failed."""
        try:
            self.autosaves.save(self.source, self.world.level)
        except OSError as exc:
            return Reply(f"Could not autosave: {exc.strerror}", refused=True)
        return Reply()

    def offer_work(self) -> Reply:
        """Whether earlier work on this level was autosaved (then :attr:`restorable` holds it,
        for the screen to offer back), or why it could not be read."""
        level, message = self.autosaves.find(self.source)
        self.restorable = level
        if level is None:
            return Reply(message, refused=bool(message))
        return Reply(message)

    def restore_work(self) -> Reply:
        """Take the autosaved work back: a new run from it."""
        if self.restorable is None:
            return Reply("There is no earlier work to restore", refused=True)
        self.run = self._new_run(Session(self.start_level, start=self.restorable))
        self.restorable = None
        return Reply("Your work is back")

    def decline_work(self) -> None:
        """The player declined the autosaved work: it is not offered again."""
        self.restorable = None
        self.autosaves.decline(self.source)

    def keep_replay(self) -> Reply:
        """Keep the run's replay now (F5) and say where."""
        try:
            path = self.recordings.keep()
        except OSError as exc:
            return Reply(f"Could not keep the replay: {exc.strerror}", refused=True)
        if path is None:
            return Reply("Nothing to keep yet: run the world first", refused=True)
        return Reply(f"Replay kept in {path}")

    def keep_at_end(self) -> Reply:
        """When the level ends (its goal met or failed), keep the run's replay once."""
        try:
            path = self.recordings.keep_at_end()
        except OSError as exc:
            return Reply(f"Could not keep the replay: {exc.strerror}", refused=True)
        if path is None:
            return Reply()
        status = self.world.goal_status
        over = f"Level over ({status.state})" if status is not None else "Level over"
        return Reply(f"{over}; replay kept in {path}")

    def leave(self) -> None:
        """Leaving the level (or quitting): keep every run's replay. If that fails there is
        no one left to tell."""
        with contextlib.suppress(OSError):
            self.recordings.keep_all()

    def leaving_note(self) -> str | None:
        """What to say on leaving: that the player's edits are kept, if any."""
        if self.world.level == self.start_level:
            return None
        return f"Your edits of {self.level_name()} are kept: open it again to get them back"

    def level_name(self) -> str:
        """The level as the player knows it: its name, else its file's name."""
        if self.start_level.name:
            return f"\u201c{self.start_level.name}\u201d"
        return Path(self.source).name if self.source else "this level"

    # -- a puzzle ------------------------------------------------------------------------

    @property
    def rules_apply(self) -> bool:
        """Whether the level has rules the editors keep (a puzzle's constraints)."""
        return self.puzzle is not None and self.puzzle.level.constraints is not None

    def network_refusals(self, vehicle: str, network: Network) -> list[str]:
        """Why the level's rules refuse ``network`` for ``vehicle`` (empty: allowed)."""
        if self.puzzle is None:
            return []
        return self.puzzle.refusals(self.world.by_name[vehicle].blueprint, network)

    def vehicle_to_wire(self) -> str | None:
        """The vehicle the network editor opens on when none is active: a puzzle's first
        vehicle of the wired blueprint, else the level's only vehicle with a network."""
        world = self.world
        if self.puzzle is not None:
            wired = wired_blueprint(world.level)
            for obj in world.objects:
                if obj.has_network and (wired is None or obj.blueprint == wired):
                    return obj.name
            return None
        vehicles = [obj.name for obj in world.objects if obj.has_network]
        return vehicles[0] if len(vehicles) == 1 else None

    def take_result(self) -> Result | None:
        """A puzzle's result, once per run: when the goal has just been decided, its summary,
        recorded in the player's progress. None before the decision, once taken, or without
        a puzzle; a new run (Reset, undo) is decided afresh."""
        if self.puzzle is None or not self.world.decided:
            self.decided = False
            return None
        if self.decided:
            return None
        self.decided = True
        summary = self.puzzle.score(self.world)
        if summary is None:
            return None
        earlier = self.puzzle.progress().attempts
        said = Reply()
        try:
            self.puzzle.record(summary, self.puzzle.solution(self.world))
        except OSError as exc:
            said = Reply(f"Could not keep your result: {exc.strerror}", refused=True)
        return Result(summary, earlier, said)
