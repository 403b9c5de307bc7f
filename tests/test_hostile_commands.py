"""Hostile command files and commands: names are checked as names, versions and steps are whole
numbers, and every refusal is one line in the player's words."""

import subprocess
import sys

import pytest

from tests.conftest import LEVELS, ROOT
from vehicles.commands import CommandError, EditNetwork, Fork, Move, Session
from vehicles.commands.files import late_commands, parse_commands
from vehicles.errors import InputError
from vehicles.level import load_level
from vehicles.limits import MAX_COMMANDS, MAX_STEPS
from vehicles.network.edits import AddNode, Connect, Paste
from vehicles.network.model import Connection, Node

LEVEL = LEVELS / "paper-path-finding.toml"
FOREIGN = ("validation error", "pydantic", "http", "\n", "Input should")


def commands(*entries, version=1):
    return {"format": "vehicles-commands", "version": version, "commands": list(entries)}


def problems(data):
    with pytest.raises(InputError) as caught:
        parse_commands(data, "edits.toml")
    return caught.value.render().splitlines()


@pytest.mark.parametrize("version", [True, 1.0, "1", 2])
def test_the_version_is_the_whole_number_1(version):
    lines = problems(commands(version=version))
    assert lines == [f"edits.toml: version: expected the whole number 1 (got {version!r})"]


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        (
            {"command": "fork", "object": "seeker1", "fork": "../../../tmp/pwn"},
            "commands[0].fork: use",
        ),
        ({"command": "fork", "object": "seeker1", "fork": "x" * 5000}, "at most 64 characters"),
        ({"command": "share", "key": "a b", "network": {}}, "commands[0].key: use letters"),
        ({"command": "remove", "object": ""}, "commands[0].object: use letters"),
        ({"command": "behaviour", "object": "seeker1", "on": 1}, "on: expected true or false"),
        ({"command": "clock", "ticks_per_step": True}, "expected a whole number, got True"),
        ({"command": "move", "object": "seeker1", "position": [1e12, 0]}, "size at most 1e+09"),
    ],
)
def test_names_and_values_in_commands_are_checked_like_a_levels(entry, message):
    lines = problems(commands({"step": 1, **entry}))
    assert len(lines) == 1 and message in lines[0], lines


def test_steps_and_counts_are_bounded():
    late = problems(commands({"step": MAX_STEPS + 1, "command": "remove", "object": "seeker1"}))
    assert late == [
        f"edits.toml: commands[0].step: expected a step of at most {MAX_STEPS:,} (a run's"
        f" length), got {MAX_STEPS + 1:,}"
    ]
    many = problems(commands(*[{}] * (MAX_COMMANDS + 1)))
    assert many == [
        f"edits.toml: commands: {MAX_COMMANDS + 1:,} commands; a file holds at most"
        f" {MAX_COMMANDS:,}"
    ]


@pytest.mark.parametrize(
    ("command", "reason"),
    [
        (EditNetwork("seeker1", Connect("", "left_motor")), "source: expected at least 1"),
        (EditNetwork("seeker1", AddNode("transfer", "bad id!")), "id: use letters, digits"),
        (
            EditNetwork(
                "seeker1",
                Paste(
                    (Node(id="a", type="transfer"),),
                    (Connection(source="a", target="ghost"),),
                ),
            ),
            "the wire from a to ghost leaves the pasted nodes",
        ),
        (Move("seeker1", (100.0, 100.0), float("nan")), "a heading is a finite number"),
    ],
)
def test_a_refusal_is_one_line_in_the_players_words(command, reason):
    session = Session(load_level(LEVEL))
    before = session.world.state_hash()
    with pytest.raises(CommandError) as caught:
        session.do(command)
    assert reason in caught.value.reason
    assert not any(word in caught.value.reason for word in FOREIGN), caught.value.reason
    assert session.world.state_hash() == before


@pytest.mark.slow
def test_a_refused_command_from_a_file_is_one_line_on_the_command_line(tmp_path):
    path = tmp_path / "edits.toml"
    path.write_text(
        'format = "vehicles-commands"\nversion = 1\n[[commands]]\nstep = 1\ncommand = "edit"\n'
        'object = "seeker1"\nedit = { edit = "add_node", type = "transfer", id = "bad id!" }\n'
    )
    out = subprocess.run(
        [sys.executable, "main.py", "run", str(LEVEL), "--commands", str(path), "--quiet"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert out.returncode == 2
    assert out.stderr.splitlines() == [
        f"{path}: commands[0]: at step 1: refused: id: use letters, digits, _ and -, starting"
        " with a letter or _ (for example left_eye); got 'bad id!'"
    ]


def test_commands_a_run_never_reached_are_named():
    timed = [(5, Fork("seeker1")), (500, Fork("seeker2")), (900, Fork("seeker3"))]
    report = late_commands(timed, 1, 445, "edits.toml")
    assert report is not None
    assert report.render().splitlines() == [
        "edits.toml: commands[1]: at step 500: not applied: the run ended at step 445",
        "edits.toml: commands[2]: at step 900: not applied: the run ended at step 445",
    ]
    assert late_commands(timed, 3, 1000, "edits.toml") is None


@pytest.mark.slow
def test_run_reports_the_commands_timed_after_its_end(tmp_path):
    path = tmp_path / "edits.toml"
    path.write_text(
        'format = "vehicles-commands"\nversion = 1\n[[commands]]\nstep = 5000\n'
        'command = "remove"\nobject = "seeker3"\n'
    )
    out = subprocess.run(
        [sys.executable, "main.py", "run", str(LEVEL), "--commands", str(path), "--steps", "10"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert f"{path}: commands[0]: at step 5000: not applied: the run ended at step 10" in (
        out.stderr
    )
