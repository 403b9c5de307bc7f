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
      "outcome": {"goal": "met", ...}                   # optional, as the runner reports it
    }

A command at step ``s`` was applied after ``s`` motion steps, before step ``s + 1`` (the same
data as a command file, :mod:`vehicles.commands.files`). Network ticks all fall inside a motion
step, with no change to the world between them, so the step alone places a command. A hash at
step ``s`` is the state right after that step, before the commands of step ``s``; the end hash
is taken after them.

Every part is validated on the way in (pydantic and the level's own checks); a problem names
the file and the path inside it (:class:`~vehicles.errors.InputError`). Gzip is recognised by
its first bytes, whatever the file's name; a truncated or corrupt file is reported, never run.
"""

from __future__ import annotations

import gzip
import json
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from vehicles.atomic import write_atomic
from vehicles.commands.files import Timed, commands_data, parse_commands
from vehicles.errors import InputError, Problem
from vehicles.level.io import level_from_data
from vehicles.level.schema import LevelSpec
from vehicles.network.registry import problems_from_validation

FORMAT = "vehicles-replay"
VERSION = 1
GZIP_MAGIC = b"\x1f\x8b"
HASH_PATTERN = r"^[0-9a-f]{64}$"  # a SHA-256 hex digest (World.state_hash)
COMMAND_FIELDS = ("format", "version", "commands")  # what a command file's data holds


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class _ReplayModel(_Strict):
    """The file's top level; ``level`` and ``commands`` are checked by their own readers."""

    format: Literal["vehicles-replay"]
    version: Literal[1]
    program: str = Field(max_length=64)
    recorded: str = Field(default="", max_length=64)
    source: str = Field(default="", max_length=4096)
    level: dict[str, Any]
    seed: int = Field(ge=0)
    every: int = Field(gt=0)
    commands: list[dict[str, Any]]
    hashes: list[tuple[int, str]]
    end: tuple[int, str]
    outcome: dict[str, Any] | None = None


class _Hash(_Strict):
    step: int = Field(ge=0)
    hash: str = Field(pattern=HASH_PATTERN)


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
        outcome: the run's outcome as the runner reports it, if known.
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
            file or a newer version, or any part of it breaks its schema.
    """
    source = str(path)
    try:
        raw = Path(path).read_bytes()
    except OSError as exc:
        raise InputError(source, [Problem((), f"cannot read the file: {exc.strerror}")]) from None
    return parse_replay(raw, source)


def parse_replay(raw: bytes, source: str) -> Replay:
    """Validate a replay file's bytes; ``source`` names it in errors."""
    if raw.startswith(GZIP_MAGIC):
        try:
            raw = gzip.decompress(raw)
        except (EOFError, OSError, zlib.error) as exc:
            reason = "it is cut short" if isinstance(exc, EOFError) else str(exc)
            raise InputError(source, [Problem((), f"not a readable gzip file: {reason}")]) from None
    try:
        data = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError(
            source, [Problem((), f"not a replay (expected JSON, gzipped or not): {exc}")]
        ) from None
    return replay_from_data(data, source)


def replay_from_data(data: Any, source: str) -> Replay:
    """A replay from a file's data (see the module), every part validated."""
    if not isinstance(data, dict):
        raise InputError(source, [Problem((), "expected a table (a JSON object)")])
    _check_kind(data, source)
    try:
        model = _ReplayModel.model_validate(data)
    except ValidationError as exc:
        raise InputError(source, problems_from_validation(exc)) from None
    problems: list[Problem] = []
    hashes: dict[int, str] = {}
    for i, (step, digest) in enumerate(model.hashes):
        problems += _hash_problems(step, digest, ("hashes", i))
        if step in hashes:
            problems.append(Problem(("hashes", i), f"step {step} is hashed twice"))
        hashes[step] = digest
    end_step, end_hash = model.end
    problems += _hash_problems(end_step, end_hash, ("end",))
    late = [s for s in hashes if s > end_step]
    if late:
        problems.append(Problem(("hashes",), f"step {min(late)} is after the end ({end_step})"))
    try:
        level = level_from_data(model.level, source, pairs=False)
    except InputError as exc:
        problems += [Problem(("level", *p.path), p.message) for p in exc.problems]
        level = None
    try:
        commands = parse_commands(
            {"format": "vehicles-commands", "version": 1, "commands": model.commands}, source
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
        outcome=model.outcome,
        path=source,
    )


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


def _hash_problems(step: int, digest: str, path: tuple[str | int, ...]) -> list[Problem]:
    try:
        _Hash(step=step, hash=digest)
    except ValidationError as exc:
        return problems_from_validation(exc, path)
    return []
