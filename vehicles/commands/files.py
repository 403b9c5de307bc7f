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

Steps must not decrease; a step is a whole number from 0 to
:data:`~vehicles.limits.MAX_STEPS`, ``version`` the whole number 1, and a file holds at most
:data:`~vehicles.limits.MAX_COMMANDS` commands. Every problem names the file, the path inside
it and what was expected (:class:`~vehicles.errors.InputError`). A command timed after the run
ends is never applied; :func:`late_commands` names those for the run's report.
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
from vehicles.limits import MAX_COMMANDS, MAX_STEPS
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
    version = data.get("version")
    if type(version) is not int or version != VERSION:
        shown = "nothing" if version is None else repr(version)
        problems.append(Problem(("version",), f"expected the whole number {VERSION} (got {shown})"))
    extra = sorted(set(data) - {"format", "version", "commands"})
    problems += [Problem((k,), "unknown key") for k in extra]
    entries = data.get("commands", [])
    if not isinstance(entries, list):
        problems.append(Problem(("commands",), "expected a list of tables"))
        entries = []
    if len(entries) > MAX_COMMANDS:
        message = f"{len(entries):,} commands; a file holds at most {MAX_COMMANDS:,}"
        raise InputError(source, [*problems, Problem(("commands",), message)])
    timed: list[Timed] = []
    last = 0
    for i, entry in enumerate(entries):
        path = ("commands", i)
        if not isinstance(entry, dict):
            problems.append(Problem(path, "expected a table"))
            continue
        fields = dict(entry)
        step = fields.pop(STEP_KEY, None)
        if type(step) is not int or step < 0:
            problems.append(Problem((*path, STEP_KEY), "expected a whole number of 0 or more"))
            continue
        if step > MAX_STEPS:
            message = f"expected a step of at most {MAX_STEPS:,} (a run's length), got {step:,}"
            problems.append(Problem((*path, STEP_KEY), message))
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


def late_commands(
    commands: Sequence[Timed], applied: int, end_step: int, source: str
) -> InputError | None:
    """The commands a run never applied because it ended first, as one report naming each
    (a few lines at most: :meth:`~vehicles.errors.InputError.render`), or None.

    Args:
        commands: ``(step, command)`` in step order, as read from ``source``.
        applied: how many of them the run applied (the first ones).
        end_step: the motion step the run ended at.
        source: the command file, named in the report.
    """
    late = [
        Problem(("commands", i), f"at step {step}: not applied: the run ended at step {end_step}")
        for i, (step, _) in enumerate(commands)
        if i >= applied
    ]
    return InputError(source, late) if late else None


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
