"""Mutations of documents and their text, shared by the fuzz scripts (:mod:`benchmarks.fuzz`)
and the Hypothesis tests (``tests/test_fuzz.py``).

Structural mutations (:func:`mutate_data`): keys deleted, values of the wrong type, tables nested
in tables, huge arrays, duplicated entries, unknown keys, extreme numbers. Text mutations
(:func:`mutate_text`): deep nesting, integers of hundreds or thousands of digits, CR line
endings, cut-off or corrupted text, repeated lines, escape codes. Every choice comes from a
:class:`Chooser`: a seeded generator, or Hypothesis's ``data``.
"""

from __future__ import annotations

import copy
import random
from collections.abc import Callable
from typing import Any

#: Numbers a file may hold (within the limits) that stress the run: extreme gains, limits,
#: scales, masses and offsets.
EXTREME_NUMBERS: list[float] = [1e9, -1e9, 1e-9, -1e-9, 1e6, -1e6, 0.0, 2.0, -2.0, 1e3]

#: Values a mutation may put in place of another.
NASTY_VALUES: list[Any] = [
    0,
    -1,
    1e308,
    -1e308,
    5e-324,
    1e-300,
    1e12,
    2**63,
    10**400,
    float("nan"),
    float("inf"),
    "",
    "\x1b[2J",
    "a\nb",
    "name\x00",
    "#zzzzzz",
    True,
    [],
    {},
    [[0, 0]],
    {"circle": 0},
    {"box": [1e-12, 1e-12]},
    {"box": [1e300, 1e300]},
    {"polygon": [[0, 0], [0, 0], [0, 0]]},
    [0.0] * 3,
]


class Chooser:
    """Where a mutation's choices come from: a seeded generator, or Hypothesis's ``data``."""

    def __init__(self, integer: Callable[[int], int]) -> None:
        self.integer = integer  # integer(n) -> a choice in range(n)

    def pick(self, items: list[Any]) -> Any:
        return items[self.integer(len(items))]


def seeded(rng: random.Random) -> Chooser:
    return Chooser(lambda n: rng.randrange(n))


def _containers(data: Any, path: tuple = ()) -> list[tuple]:
    """Paths of every table and list in ``data``."""
    found = []
    if isinstance(data, dict):
        found.append(path)
        for key, value in data.items():
            found += _containers(value, (*path, key))
    elif isinstance(data, list):
        found.append(path)
        for i, value in enumerate(data):
            found += _containers(value, (*path, i))
    return found


def _at(data: Any, path: tuple) -> Any:
    for part in path:
        data = data[part]
    return data


def _numbers(data: Any, path: tuple = ()) -> list[tuple]:
    """Paths of every number in ``data``."""
    if isinstance(data, bool):
        return []
    if isinstance(data, int | float):
        return [path]
    items = (
        data.items()
        if isinstance(data, dict)
        else enumerate(data)
        if isinstance(data, list)
        else ()
    )
    return [found for key, value in items for found in _numbers(value, (*path, key))]


def mutate_number(data: Any, choose: Chooser) -> Any:
    """An extreme but valid number in place of one of the document's numbers (in place)."""
    paths = _numbers(data)
    if paths:
        path = choose.pick(paths)
        _at(data, path[:-1])[path[-1]] = choose.pick(EXTREME_NUMBERS)
    return data


def mutate_data(data: Any, choose: Chooser) -> Any:
    """One structural mutation of a document (in place), returned."""
    if choose.integer(2):
        return mutate_number(data, choose)
    target = _at(data, choose.pick(_containers(data)))
    keys = list(target.keys()) if isinstance(target, dict) else list(range(len(target)))
    operation = choose.integer(6)
    if not keys:
        operation = 5
    if operation == 0:  # delete a key or an item
        del target[choose.pick(keys)]
    elif operation == 1:  # a nasty value in place of another
        target[choose.pick(keys)] = copy.deepcopy(choose.pick(NASTY_VALUES))
    elif operation == 2:  # nest: the value inside a table or a list
        key = choose.pick(keys)
        target[key] = {"x": target[key]} if choose.integer(2) else [target[key]]
    elif operation == 3:  # a huge array
        key = choose.pick(keys)
        target[key] = [copy.deepcopy(target[key])] * (10 ** (1 + choose.integer(4)))
    elif operation == 4:  # duplicate an item or a value under a new key
        key = choose.pick(keys)
        if isinstance(target, list):
            target.append(copy.deepcopy(target[key]))
        else:
            target[f"{key}_copy"] = copy.deepcopy(target[key])
    else:  # an unknown key or item
        if isinstance(target, dict):
            target["unknown\x1b[31m"] = 1
        else:
            target.append(copy.deepcopy(choose.pick(NASTY_VALUES)))
    return data


def mutate_text(text: str, choose: Chooser) -> str:
    """One mutation of a document's text."""
    operation = choose.integer(7)
    lines = text.splitlines(keepends=True)
    if operation == 0:  # deep nesting
        depth = choose.pick([30, 500, 100_000])
        return text + f"\ndeep = {'[' * depth}{']' * depth}\n"
    if operation == 1:  # an integer too long to convert
        digits = choose.pick([400, 5000])
        return text.replace("= 1\n", f"= {'9' * digits}\n", 1) + f"\nbig = {'7' * digits}\n"
    if operation == 2:  # CR-only line endings
        return text.replace("\n", "\r")
    if operation == 3:  # cut off
        return text[: choose.integer(len(text) + 1)]
    if operation == 4:  # a corrupted character
        if not text:
            return "\x00"
        i = choose.integer(len(text))
        return (
            text[:i] + choose.pick(["\x00", "\x1b", "\r", "[", "{", '"', "\ud800"]) + text[i + 1 :]
        )
    if operation == 5:  # a line repeated
        if not lines:
            return text
        i = choose.integer(len(lines))
        return "".join([*lines[: i + 1], lines[i], *lines[i + 1 :]])
    return text + '\nkey_with_escape = "\x1b[2J"\n'
