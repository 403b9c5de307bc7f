"""Command lists as files: commands to apply at given motion steps (scripted live edits), the
same data a replay's command list holds.

A command file is TOML or JSON (by its suffix)::

    format = "vehicles-commands"
    version = 1

    [[commands]]
    step = 120                 # applied before motion step 121 (after 120 steps)
    command = "sensor"
    blueprint = "seeker"
    sensor = "left_range"
    field = "range"
    value = [0, 80]

Steps must not decrease. Every problem names the file, the path inside it and what was
expected (:class:`~vehicles.errors.InputError`).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import tomli_w

from vehicles.atomic import write_atomic
from vehicles.commands.base import command_from_data, command_to_data
from vehicles.commands.script import Timed
from vehicles.errors import InputError, Problem
from vehicles.reading import load_json, load_toml

FORMAT = "vehicles-commands"
VERSION = 1
STEP_KEY = "step"


def parse_commands(data: Any, source: str) -> list[Timed]:
    """Commands with their steps from a command file's data."""
    if not isinstance(data, dict):
        raise InputError(source, [Problem((), "expected a table")])
    problems: list[Problem] = []
    if data.get("format") != FORMAT:
        problems.append(Problem(("format",), f"expected {FORMAT!r}"))
    if data.get("version") != VERSION:
        problems.append(Problem(("version",), f"expected {VERSION} (this version reads {VERSION})"))
    extra = sorted(set(data) - {"format", "version", "commands"})
    problems += [Problem((k,), "unknown key") for k in extra]
    entries = data.get("commands", [])
    if not isinstance(entries, list):
        problems.append(Problem(("commands",), "expected a list of tables"))
        entries = []
    timed: list[Timed] = []
    last = 0
    for i, entry in enumerate(entries):
        path = ("commands", i)
        if not isinstance(entry, dict):
            problems.append(Problem(path, "expected a table"))
            continue
        fields = dict(entry)
        step = fields.pop(STEP_KEY, None)
        if not isinstance(step, int) or isinstance(step, bool) or step < 0:
            problems.append(Problem((*path, STEP_KEY), "expected a whole number of 0 or more"))
            continue
        if step < last:
            problems.append(Problem((*path, STEP_KEY), f"steps must not decrease ({last} before)"))
        last = step
        try:
            timed.append((step, command_from_data(fields, source, path)))
        except InputError as exc:
            problems += exc.problems
    if problems:
        raise InputError(source, problems)
    return timed


def load_commands(path: str | Path) -> list[Timed]:
    """Read a command file (``.json``, else TOML).

    Raises:
        InputError: the file cannot be read or its content does not fit (see the module).
    """
    source = str(path)
    data = load_json(path) if source.endswith(".json") else load_toml(path)
    return parse_commands(data, source)


def commands_data(commands: Sequence[Timed]) -> dict[str, Any]:
    """A command file's data for commands with their steps."""
    return {
        "format": FORMAT,
        "version": VERSION,
        "commands": [{STEP_KEY: step, **command_to_data(c)} for step, c in commands],
    }


def save_commands(commands: Sequence[Timed], path: str | Path) -> None:
    """Write a command file atomically (JSON for ``.json``, else TOML)."""
    data = commands_data(commands)
    text = json.dumps(data, indent=1) if str(path).endswith(".json") else tomli_w.dumps(data)
    write_atomic(path, text)


def _kind(source: str) -> str:
    return "JSON" if source.endswith(".json") else "TOML"
