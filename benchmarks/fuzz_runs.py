"""Fuzzing the run files: mutated replays and command files (``python -m benchmarks.fuzz --kind
replay`` or ``--kind commands``).

The base is a run of the path-finding level given every kind of command (:data:`SCRIPT`): its
command file (TOML or JSON) and its replay (JSON, gzipped or not). Each sample mutates the data
(:func:`benchmarks.mutations.mutate_data`), the text (:func:`benchmarks.mutations.mutate_text`)
or, for a gzipped replay, the packed bytes (cut short, corrupted, trailing bytes, a second
member, a bomb that unpacks far past the reader's limit). Each file is read as the game reads it;
an accepted replay is played to :data:`RUN_STEPS` steps past its last command, an accepted command
file has every command applied to a live session a step apart. A command a world refuses is
fine (that is a refusal with a reason); what counts as a failure is any exception other than
:class:`~vehicles.errors.InputError` or :class:`~vehicles.commands.CommandError`, a message that
is not one plain line in the player's words (control characters, pydantic's own text, a URL),
or a world whose state is no longer finite.
"""

from __future__ import annotations

import copy
import gzip
import json
import traceback
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import tomli_w

from benchmarks.health import non_finite
from benchmarks.mutations import Chooser, mutate_data, mutate_text
from vehicles.commands import (
    AddObject,
    AssignNetwork,
    CommandError,
    EditNetwork,
    Fork,
    Move,
    RemoveObject,
    Retime,
    Session,
    SetBehaviour,
    SetColour,
    SetControl,
    SetEffector,
    SetKeyframes,
    SetPresent,
    SetSensor,
)
from vehicles.commands.files import Timed, commands_data, load_commands
from vehicles.errors import InputError
from vehicles.level.io import load_level
from vehicles.level.schema import KeyframeSpec
from vehicles.network.edits import AddNode, Connect, SetParams
from vehicles.replay import DivergenceError, Playback, Recorder, load_replay, save_replay
from vehicles.resources import LEVELS_DIR

LEVEL = LEVELS_DIR / "paper-path-finding.toml"
RUN_STEPS = 5  # steps an accepted replay plays past its last command
RECORD_STEPS = 120  # steps of the base run
BOMB_BYTES = 64 * 1024 * 1024  # what the gzip bomb sample unpacks to (the reader stops at 8 MiB)
#: Words that only pydantic or a traceback would put in a message.
FOREIGN = ("validation error", "errors.pydantic.dev", "http://", "https://", "Traceback", "type=")


def _script() -> list[Timed]:
    """Every kind of command, at its step, for the path-finding level."""
    ghost = (
        KeyframeSpec(time=1.0, position=(300.0, 300.0), heading=0.0),
        KeyframeSpec(time=2.0, position=(500.0, 300.0), heading=90.0),
    )
    crate = {"name": "crate", "position": [400.0, 150.0], "shape": {"box": [20.0, 20.0]}}
    return [
        (0, Move("seeker2", (180.0, 90.0), 45.0)),
        (5, SetSensor("seeker", "left_range", "range", [0, 90])),
        (10, SetEffector("seeker", "right_motor", "gain", 45.0)),
        (15, EditNetwork("seeker1", AddNode("random", "chance", params={"probability": 0.3}))),
        (15, EditNetwork("seeker1", Connect("chance.out", "left_motor", scale=20.0))),
        (20, EditNetwork("seeker1", SetParams("avoid", {"range": [0, 40]}))),
        (25, AddObject("prop", crate)),
        (30, SetColour("seeker3", "#40ff40")),
        (35, SetBehaviour("seeker3", False)),
        (40, Fork("seeker2")),
        (50, AssignNetwork("seeker", _love(), ("seeker2",))),
        (55, Retime(ticks_per_step=2)),
        (60, RemoveObject("crate")),
        (65, SetBehaviour("seeker3", True)),
        (70, SetKeyframes("seeker2", ghost)),
        (75, SetControl("keyframes", "seeker2")),
        (80, SetPresent(1.5)),
        (90, SetControl("behaviour")),
    ]


def _love() -> Any:
    return load_level(LEVEL).blueprints["seeker"].network


@cache
def base_commands() -> dict[str, Any]:
    """The command file's data of :func:`_script`."""
    return commands_data(_script())


@cache
def base_replay() -> dict[str, Any]:
    """The replay's data of :func:`_script` played for :data:`RECORD_STEPS` steps."""
    session = Session(load_level(LEVEL))
    recorder = Recorder(session.world, every=25, source=str(LEVEL))
    script = _script()
    for step in range(RECORD_STEPS):
        for due, command in script:
            if due == step:
                session.do(command)
        session.world.step()
        recorder.after_step()
    return recorder.replay().to_data()


@cache
def _bomb() -> bytes:
    """A small gzip file that unpacks to :data:`BOMB_BYTES` of one JSON string."""
    return gzip.compress(b'{"format": "vehicles-replay", "x": "' + b"a" * BOMB_BYTES, 9, mtime=0)


@dataclass
class RunSample:
    """One generated replay or command file: its kind, its file name's suffix and its bytes."""

    kind: str  # "replay" or "commands"
    suffix: str
    raw: bytes


def generate(kind: str, choose: Chooser) -> RunSample:
    """A mutated replay (``kind="replay"``) or command file (``"commands"``)."""
    base = base_replay() if kind == "replay" else base_commands()
    data: Any = copy.deepcopy(base)
    text_mutations = 0
    for _ in range(1 + choose.integer(3)):
        if choose.integer(3) == 0:
            text_mutations += 1
        else:
            data = mutate_data(data, choose)
    as_json = kind == "replay" or choose.integer(2) == 0
    try:
        text = json.dumps(data) if as_json else tomli_w.dumps(data)
    except (TypeError, ValueError):  # a value the format cannot hold: write the base
        text = json.dumps(base) if as_json else tomli_w.dumps(base)
    for _ in range(text_mutations):
        text = mutate_text(text, choose)
    raw = text.encode("utf-8", errors="surrogatepass")
    suffix = ".json" if as_json else ".toml"
    if kind == "replay" and choose.integer(2) == 0:
        raw, suffix = _packed(gzip.compress(raw, mtime=0), choose), ".json.gz"
    return RunSample(kind, suffix, raw)


def _packed(raw: bytes, choose: Chooser) -> bytes:
    """Gzipped bytes, sometimes damaged."""
    operation = choose.integer(8)
    if operation == 0:  # cut short
        return raw[: choose.integer(len(raw))]
    if operation == 1:  # a corrupted byte
        i = 10 + choose.integer(len(raw) - 10)
        return raw[:i] + bytes([raw[i] ^ 0x5A]) + raw[i + 1 :]
    if operation == 2:  # trailing bytes
        return raw + choose.pick([b"\x00" * 8, b"junk", b"\x1f\x8b"])
    if operation == 3:  # a second member
        return raw + raw
    if operation == 4:  # a bomb
        return _bomb()
    return raw


def check(sample: RunSample, folder: Path) -> str:
    """Read (and, if accepted, run) one sample: ``accepted``, ``refused``, ``nan`` or
    ``traceback: ...``."""
    path = folder / f"fuzz.{sample.kind}{sample.suffix}"
    path.write_bytes(sample.raw)
    try:
        world = _replay(path) if sample.kind == "replay" else _commands(path)
    except InputError as exc:
        return _judged(exc.render().splitlines(), "refused")
    except Exception:
        return "traceback: " + traceback.format_exc(limit=-3).strip().replace("\n", " | ")
    if isinstance(world, str):
        return world
    return "nan" if non_finite(world) else "accepted"


def _replay(path: Path) -> Any:
    replay = load_replay(path)
    save_replay(replay, path.with_name("again.replay.json.gz"))  # what was read writes back
    try:
        playback = Playback(replay)
        last = replay.commands[-1][0] if replay.commands else 0
        playback.seek(min(last, replay.end_step))  # every command applied
        playback.advance(RUN_STEPS)
    except DivergenceError as exc:  # a command the re-run refuses: the replay diverges
        return _judged([exc.reason], "accepted")
    return playback.world


def _commands(path: Path) -> Any:
    session = Session(load_level(LEVEL))
    refusals: list[str] = []
    for _, command in load_commands(path):
        try:
            session.do(command)
        except CommandError as exc:
            refusals.append(exc.reason)
        session.world.step()
    judged = _judged(refusals, "")
    return judged or session.world


def _judged(lines: list[str], fine: str) -> str:
    """``fine`` when every line is one plain line in the player's words, else a failure."""
    for line in lines:
        if "\n" in line or "\x1b" in line or "\r" in line:
            return "traceback: a message holds a control character: " + repr(line[:200])
        if any(word in line for word in FOREIGN):
            return "traceback: a message is not in the player's words: " + line[:300]
    return fine
