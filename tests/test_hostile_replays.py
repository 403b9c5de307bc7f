"""Hostile replay files: every one is refused in a line or a few naming the file and the path
inside it, exit 2, quickly and in bounded memory; the Replays list shows it as unreadable."""

import gzip
import json
import os
import subprocess
import sys

import pytest

from tests.conftest import ROOT
from tests.replay_util import LEVEL
from vehicles.commands import Session
from vehicles.errors import MAX_SHOWN, InputError
from vehicles.level import load_level
from vehicles.limits import MAX_COMMANDS, MAX_STEPS
from vehicles.reading import MAX_REPLAY_BYTES
from vehicles.replay import Recorder, load_replay
from vehicles.replay.store import saved_replays

TIMEOUT_S = 120  # seconds any refusal may take at most (they take well under one)


@pytest.fixture(scope="module")
def data():
    """A short recorded run of the path-finding level, as a replay file's data."""
    session = Session(load_level(LEVEL))
    recorder = Recorder(session.world, every=10)
    for _ in range(30):
        session.world.step()
        recorder.after_step()
    return recorder.replay().to_data()


def verify(path):
    """``replay PATH --verify`` in a fresh process: (exit status, stderr lines)."""
    out = subprocess.run(
        [sys.executable, "main.py", "replay", str(path), "--verify", "--quiet"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=TIMEOUT_S,
    )
    return out.returncode, out.stderr.strip().splitlines()


def refused(path, data, *parts):
    """Write ``data`` as a replay file and expect exactly one refusal naming ``parts``."""
    path.write_text(json.dumps(data) if not isinstance(data, str) else data)
    with pytest.raises(InputError) as caught:
        load_replay(path)
    lines = caught.value.render().splitlines()
    assert len(lines) == 1, lines
    for part in parts:
        assert part in lines[0], lines[0]
    assert lines[0].startswith(f"{path}: ")


@pytest.mark.slow
def test_a_gzip_bomb_is_refused_without_unpacking_it_whole(tmp_path):
    bomb = tmp_path / "bomb.replay.json.gz"
    bomb.write_bytes(gzip.compress(b"[" + b" " * (MAX_REPLAY_BYTES + 1) + b"]", 9))
    assert bomb.stat().st_size < 100_000
    status, lines = verify(bomb)
    assert status == 2
    assert lines == [
        f"{bomb}: it unpacks to more than {MAX_REPLAY_BYTES:,} bytes; at most"
        f" {MAX_REPLAY_BYTES:,} are read"
    ]


@pytest.mark.slow
@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs named pipes")
def test_pipes_devices_and_folders_are_refused_without_reading(tmp_path):
    fifo = tmp_path / "pipe.replay.json.gz"
    os.mkfifo(fifo)
    for path, kind in ((fifo, "a pipe"), ("/dev/zero", "a character device"), (tmp_path, "")):
        status, lines = verify(path)
        assert status == 2 and len(lines) == 1, lines
        assert lines[0].startswith(f"{path}: ") and ("not a regular file" in lines[0])
        assert kind in lines[0]


def test_huge_numbers_and_deep_nesting_are_one_line(tmp_path, data):
    digits = json.dumps(data).replace('"seed": 7', '"seed": ' + "9" * 5000)
    refused(tmp_path / "digits.json", digits, "too many digits")
    deep = json.dumps({**data, "outcome": "PLACE"}).replace('"PLACE"', "[" * 1000 + "]" * 1000)
    refused(tmp_path / "deep.json", deep, "nested")


@pytest.mark.parametrize(
    ("change", "where"),
    [
        ({"version": True}, "version: expected a whole number, got True"),
        ({"version": 1.0}, "version: expected a whole number, got 1.0"),
        ({"seed": True}, "seed: expected a whole number, got True"),
        ({"every": 10.0}, "every: expected a whole number"),
        ({"end": [True, "0" * 64]}, "end[0]: expected a whole number"),
        ({"end": [MAX_STEPS + 1, "0" * 64]}, f"a run has at most {MAX_STEPS:,}"),
        ({"program": "0.1\u202e"}, "program:"),
    ],
)
def test_numbers_are_typed_strictly_and_runs_are_bounded(tmp_path, data, change, where):
    refused(tmp_path / "bad.json", {**data, **change}, where)


def test_nan_anywhere_is_refused(tmp_path, data):
    command = {"step": 3, "command": "move", "object": "seeker1", "position": [100, 100]}
    text = json.dumps({**data, "commands": [{**command, "heading": "NAN"}]})
    refused(tmp_path / "nan.json", text.replace('"NAN"', "NaN"), "NaN is not a finite number")


def test_names_in_commands_are_checked_as_names(tmp_path, data):
    for name in ("../../../tmp/pwn", "x" * 5000):
        fork = {"step": 3, "command": "fork", "object": "seeker1", "fork": name}
        refused(tmp_path / "fork.json", {**data, "commands": [fork]}, "commands[0].fork:")
    escape = {"step": 3, "command": "remove", "object": "\x1b[2J"}
    refused(tmp_path / "esc.json", {**data, "commands": [escape]}, "control character \\x1b")


def test_a_file_full_of_errors_is_a_few_lines(tmp_path, data):
    path = tmp_path / "twice.json"
    path.write_text(json.dumps({**data, "hashes": [data["hashes"][0]] * 50_000}))
    with pytest.raises(InputError) as caught:
        load_replay(path)
    lines = caught.value.render().splitlines()
    assert len(lines) == MAX_SHOWN + 1
    assert "is hashed twice" in lines[0] and lines[-1] == f"{path}: and 49,989 more problems"


@pytest.mark.slow
def test_more_commands_than_a_run_may_hold_are_refused_before_reading_them(tmp_path, data):
    many = tmp_path / "many.replay.json.gz"
    many.write_bytes(
        gzip.compress(json.dumps({**data, "commands": [{}] * (MAX_COMMANDS + 1)}).encode())
    )
    status, lines = verify(many)
    assert status == 2
    assert lines == [
        f"{many}: commands: {MAX_COMMANDS + 1:,} entries; a replay holds at most {MAX_COMMANDS:,}"
    ]


def test_the_replays_list_shows_an_unreadable_file_and_leaves_out_what_is_no_file(tmp_path):
    from vehicles.frontend.screens.replays import replay_title

    bomb = tmp_path / "bomb.replay.json.gz"
    bomb.write_bytes(gzip.compress(b" " * (MAX_REPLAY_BYTES + 1)))
    (tmp_path / "folder.replay.json.gz").mkdir()
    (tmp_path / "link.replay.json.gz").symlink_to("/dev/zero")
    if hasattr(os, "mkfifo"):
        os.mkfifo(tmp_path / "pipe.replay.json.gz")
    assert saved_replays(tmp_path) == [bomb]
    assert "cannot be read  -  bomb" in replay_title(bomb)
    bomb.unlink()  # gone between listing and reading
    assert replay_title(bomb) == "cannot be read  -  bomb"
