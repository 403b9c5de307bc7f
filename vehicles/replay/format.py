"""The replay file: one run, self-contained, as versioned JSON (gzip allowed; never pickle).

Format ``vehicles-replay`` version 1::

    {
      "format": "vehicles-replay", "version": 1,
      "program": "0.1.0",          # the Vehicles version that recorded it
      "recorded": "2026-12-13T05:00:00+00:00",
      "source": "levels/paper-path-finding.toml",   # where the level came from (a label only)
      "level": {...},              # the level the run started from, in full (as a level file)
      "seed": 1,                   # the world's seed
      "every": 50,                 # a state hash every this many motion steps
      "commands": [{"step": 120, "command": "sensor", ...}, ...],
      "hashes": [[0, "9f2c..."], [50, "a01b..."], ...],  # state after that step
      "end": [1500, "77de..."],    # the step the run stopped at and its state then
      "outcome": {"goal": "met", ...}                   # optional: the run's summary
    }

A command at step ``s`` was applied after ``s`` motion steps, before step ``s + 1`` (the same
data as a command file, :mod:`vehicles.commands.files`). Network ticks all fall inside a motion
step, with no change to the world between them, so the step alone places a command. A hash at
step ``s`` is the state right after that step, before the commands of step ``s``; the end hash
is taken after them.

Every part is validated on the way in; a problem names the file and the path inside it
(:class:`~vehicles.errors.InputError`). The file is read by the guarded reader
(:mod:`vehicles.reading`): a regular file of at most :data:`~vehicles.reading.MAX_REPLAY_BYTES`,
gzip recognised by its first bytes whatever the file's name and unpacked a chunk at a time to at
most as many bytes, JSON with at most :data:`~vehicles.reading.MAX_REPLAY_VALUES` values and the
limits of every file (digits, nesting, strings, control characters); numbers are typed strictly
(``true`` is not ``1`` and ``1.0`` is no step), names are checked as names, and the run is held
to the limits of :mod:`vehicles.limits` (its steps, commands and hashes). The level in it is
held to every limit of a level file, its cost per step included. A truncated or corrupt file is
reported, never run.
"""

from __future__ import annotations

import gzip
import json
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from vehicles.atomic import write_atomic
from vehicles.commands.files import Timed, commands_data, parse_commands
from vehicles.errors import InputError, PathPart, Problem
from vehicles.level.io import level_from_data
from vehicles.level.schema import LevelSpec
from vehicles.limits import MAX_COMMANDS, MAX_HASHES
from vehicles.network.registry import problems_from_validation
from vehicles.reading import (
    MAX_REPLAY_BYTES,
    MAX_REPLAY_VALUES,
    check_document,
    decode_text,
    parse_json,
    read_bytes,
    unpack_gzip,
)
from vehicles.schema_types import (
    HASH_PATTERN,
    PATTERN_HINTS,
    Count,
    NonNegativeNumber,
    Step,
    Version1,
)

FORMAT = "vehicles-replay"
VERSION = 1
COMMAND_FIELDS = ("format", "version", "commands")  # what a command file's data holds
PROGRAM_PATTERN = r"^[0-9A-Za-z][0-9A-Za-z.+_\-]*$"  # a version such as 0.1.0
RECORDED_PATTERN = r"^[0-9T:.+\-Z ]*$"  # an ISO 8601 moment, or empty
MAX_LABEL = 64  # characters of the program version and the moment recorded, at most
MAX_SOURCE = 4096  # characters of the level's source label, at most
MAX_REASON = 1000  # characters of the outcome's reason, at most
NOT_A_REPLAY = "a replay (expected JSON, gzipped or not)"
_HASH = re.compile(HASH_PATTERN)


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class _Outcome(_Strict):
    """How the recorded run ended: its :class:`~vehicles.run.summary.Summary` (files from
    before the summary carry only the first five fields)."""

    goal: Literal["met", "failed", "running", "none"]
    reason: str = Field(max_length=MAX_REASON)
    steps: Step
    time: NonNegativeNumber
    collisions: Count
    decided_at: NonNegativeNumber | None = None
    time_to_goal: NonNegativeNumber | None = None
    parts: Count | None = None
    contacts: Count | None = None


class _ReplayModel(_Strict):
    """The file's top level; ``level``, ``commands`` and ``hashes`` are checked by their own
    readers."""

    format: Literal["vehicles-replay"]
    version: Version1
    program: str = Field(max_length=MAX_LABEL, pattern=PROGRAM_PATTERN)
    recorded: str = Field(default="", max_length=MAX_LABEL, pattern=RECORDED_PATTERN)
    source: str = Field(default="", max_length=MAX_SOURCE)
    level: dict[str, Any]
    seed: Count
    every: Annotated[Step, Field(gt=0)]
    commands: list[Any]
    hashes: list[Any]
    end: tuple[Step, str]
    outcome: _Outcome | None = None


@dataclass(frozen=True)
class Replay:
    """A recorded run, validated.

    Attributes:
        level: the level the run started from.
        seed: the world's seed.
        every: motion steps between state hashes.
        commands: ``(step, command)`` in step order.
        hashes: state hash after each hashed step, by step.
        end_step: the motion step the run stopped at.
        end_hash: the state then (after that step's commands).
        program: the version that recorded it.
        recorded: when (ISO 8601), or empty.
        source: where the level came from, or empty.
        outcome: the run's summary (vehicles.run.summary), if known.
    """

    level: LevelSpec
    seed: int
    every: int
    commands: list[Timed]
    hashes: dict[int, str]
    end_step: int
    end_hash: str
    program: str
    recorded: str = ""
    source: str = ""
    outcome: dict[str, Any] | None = None
    #: the file it was read from, to name in messages
    path: str = field(default="", compare=False)

    def to_data(self) -> dict[str, Any]:
        """The file's data (see the module)."""
        data: dict[str, Any] = {
            "format": FORMAT,
            "version": VERSION,
            "program": self.program,
            "recorded": self.recorded,
            "source": self.source,
            "level": self.level.model_dump(mode="json", by_alias=True, exclude_none=True),
            "seed": self.seed,
            "every": self.every,
            "commands": commands_data(self.commands)["commands"],
            "hashes": [[step, h] for step, h in sorted(self.hashes.items())],
            "end": [self.end_step, self.end_hash],
        }
        if self.outcome is not None:
            data["outcome"] = self.outcome
        return data

    @property
    def marker_steps(self) -> list[int]:
        """The steps at which the player gave a command (the scrub bar's markers)."""
        return sorted({step for step, _ in self.commands})


def replay_to_bytes(replay: Replay, compress: bool) -> bytes:
    """The file's bytes: compact JSON, gzipped when ``compress``."""
    text = json.dumps(replay.to_data(), separators=(",", ":")).encode("utf-8")
    # mtime 0: the same replay gives the same bytes
    return gzip.compress(text, mtime=0) if compress else text


def save_replay(replay: Replay, path: str | Path) -> None:
    """Write a replay atomically; gzipped unless the name ends in ``.json``."""
    write_atomic(path, replay_to_bytes(replay, compress=not str(path).endswith(".json")))


def load_replay(path: str | Path) -> Replay:
    """Read and validate a replay file.

    Raises:
        InputError: the file cannot be read, is truncated or corrupt, is another kind of
            file or a newer version, or any part of it breaks its schema or a limit.
    """
    source = str(path)
    return parse_replay(read_bytes(source, MAX_REPLAY_BYTES), source)


def parse_replay(raw: bytes, source: str) -> Replay:
    """Validate a replay file's bytes (gzipped or not); ``source`` names it in errors."""
    text = decode_text(unpack_gzip(raw, source, MAX_REPLAY_BYTES), source)
    return replay_from_data(parse_json(text, source, MAX_REPLAY_VALUES, NOT_A_REPLAY), source)


def replay_from_data(data: Any, source: str) -> Replay:
    """A replay from a file's data (see the module), every part validated."""
    if not isinstance(data, dict):
        raise InputError(source, [Problem((), "expected a table (a JSON object)")])
    _check_kind(data, source)
    _check_counts(data, source)
    try:
        model = _ReplayModel.model_validate(data)
    except ValidationError as exc:
        raise InputError(source, problems_from_validation(exc)) from None
    problems: list[Problem] = []
    hashes = _hashes(model.hashes, problems)
    end_step, end_hash = model.end
    if not _HASH.match(end_hash):
        problems.append(Problem(("end", 1), f"{PATTERN_HINTS[HASH_PATTERN]}; got {end_hash!r}"))
    late = [s for s in hashes if s > end_step]
    if late:
        problems.append(Problem(("hashes",), f"step {min(late)} is after the end ({end_step})"))
    level = _level(model.level, source, problems)
    try:
        commands = parse_commands(
            {"format": "vehicles-commands", "version": VERSION, "commands": model.commands}, source
        )
    except InputError as exc:
        problems += exc.problems
        commands = []
    if commands and commands[-1][0] > end_step:
        problems.append(
            Problem(("commands", len(commands) - 1, "step"), f"after the end ({end_step})")
        )
    if problems or level is None:
        raise InputError(source, problems)
    return Replay(
        level=level,
        seed=model.seed,
        every=model.every,
        commands=commands,
        hashes=hashes,
        end_step=end_step,
        end_hash=end_hash,
        program=model.program,
        recorded=model.recorded,
        source=model.source,
        outcome=None if model.outcome is None else model.outcome.model_dump(),
        path=source,
    )


def _check_counts(data: dict[str, Any], source: str) -> None:
    """Refuse more commands or hashes than a run may have, before reading any of them."""
    limits = (("commands", MAX_COMMANDS), ("hashes", MAX_HASHES))
    for key, limit in limits:
        items = data.get(key)
        if isinstance(items, list) and len(items) > limit:
            message = f"{len(items):,} entries; a replay holds at most {limit:,}"
            raise InputError(source, [Problem((key,), message)])


def _level(data: dict[str, Any], source: str, problems: list[Problem]) -> LevelSpec | None:
    """The level the run started from, held to every limit of a level file."""
    found = check_document(data)
    if not found:
        try:
            return level_from_data(data, source, pairs=False)
        except InputError as exc:
            found = exc.problems
    problems += [Problem(("level", *p.path), p.message) for p in found]
    return None


def _hashes(entries: list[Any], problems: list[Problem]) -> dict[int, str]:
    """The stored hashes by step: each ``[step, digest]``, steps rising, none twice."""
    hashes: dict[int, str] = {}
    last = -1
    for i, entry in enumerate(entries):
        path: tuple[PathPart, ...] = ("hashes", i)
        if not (isinstance(entry, list) and len(entry) == 2):
            problems.append(Problem(path, "expected [step, hash]"))
            continue
        step, digest = entry
        if type(step) is not int or step < 0:
            problems.append(Problem((*path, "step"), f"expected a step of 0 or more, got {step!r}"))
            continue
        if not (isinstance(digest, str) and _HASH.match(digest)):
            shown = repr(digest) if isinstance(digest, str | int | float) else "a table or list"
            problems.append(Problem((*path, "hash"), f"{PATTERN_HINTS[HASH_PATTERN]}; got {shown}"))
            continue
        if step in hashes:
            problems.append(Problem((*path, "step"), f"step {step} is hashed twice"))
        elif step < last:
            problems.append(Problem((*path, "step"), f"steps must rise ({last} before)"))
        hashes[step] = digest
        last = max(last, step)
    return hashes


def _check_kind(data: dict[str, Any], source: str) -> None:
    """A clear word for another kind of file or a newer version, before the details."""
    kind = data.get("format")
    if kind != FORMAT:
        what = f"a {kind} file" if isinstance(kind, str) else "not a replay"
        raise InputError(source, [Problem(("format",), f"expected {FORMAT!r}; this is {what}")])
    version = data.get("version")
    if isinstance(version, int) and not isinstance(version, bool) and version > VERSION:
        raise InputError(
            source,
            [
                Problem(
                    ("version",),
                    f"version {version} is newer than this program reads ({VERSION});"
                    " update Vehicles to play it",
                )
            ],
        )
