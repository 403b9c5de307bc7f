"""Fuzzing the loaders: mutated copies of the shipped levels and their networks.

``python -m benchmarks.fuzz --files 5000`` generates that many files, each a shipped level or one
of its blueprint networks (as a network file) with a few mutations: keys deleted, values of the
wrong type, tables nested in tables, huge and tiny and non-finite numbers, integers of hundreds
or thousands of digits, control characters, huge arrays, deep nesting, CR line endings, cut-off
or corrupted text. Each file is loaded as the game would; a level (or a level with the network)
that is accepted runs :data:`RUN_STEPS` steps and its state must stay finite. The last line
counts outcomes::

    fuzz: files=5000 accepted=… refused=… tracebacks=0 hangs=0 nan=0 slowest=…s

A *traceback* is any exception other than :class:`~vehicles.errors.InputError`; a *hang* is a
file whose load and run take more than :data:`HANG_SECONDS`. The same mutations drive the
Hypothesis test in ``tests/test_fuzz.py`` (a few hundred files, in the suite).
"""

from __future__ import annotations

import argparse
import copy
import random
import signal
import sys
import tempfile
import time
import tomllib
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import tomli_w

from benchmarks.health import non_finite
from vehicles.errors import InputError
from vehicles.level.io import level_from_data, load_level
from vehicles.network.files import load_network
from vehicles.network.nodes import NODE_TYPES
from vehicles.resources import shipped_levels
from vehicles.run.progressbar import progress_bar, stderr_if_tty
from vehicles.world import World

RUN_STEPS = 5  # steps an accepted level runs
HANG_SECONDS = 10.0  # a file taking longer than this to load and run counts as a hang
MUTATIONS = (1, 3)  # mutations per file, at least and at most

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


@dataclass
class Sample:
    """One generated file: its kind, bytes, and for a network the blueprint it is for."""

    kind: str  # "level" or "network"
    raw: bytes
    level_data: dict[str, Any] = field(default_factory=dict)
    blueprint: str = ""


def _sources() -> list[dict[str, Any]]:
    return [tomllib.loads(p.read_text(encoding="utf-8")) for p in shipped_levels()]


SOURCES: list[dict[str, Any]] = []


def generate(choose: Chooser) -> Sample:
    """A mutated level or network file."""
    if not SOURCES:
        SOURCES.extend(_sources())
    level = copy.deepcopy(choose.pick(SOURCES))
    blueprints = sorted(level.get("blueprints", {}))
    kind = "network" if blueprints and choose.integer(3) == 0 else "level"
    blueprint = ""
    if kind == "network":
        blueprint = choose.pick(blueprints)
        network = level["blueprints"][blueprint].get("network", {})
        data: Any = {"format": "vehicles-network", "version": 1, **copy.deepcopy(network)}
    else:
        data = copy.deepcopy(level)
    count = MUTATIONS[0] + choose.integer(MUTATIONS[1] - MUTATIONS[0] + 1)
    text_mutations = []
    for _ in range(count):
        if choose.integer(3) == 0:
            text_mutations.append(True)
        else:
            data = mutate_data(data, choose)
    try:
        text = tomli_w.dumps(data)
    except (TypeError, ValueError):  # a value TOML cannot hold: write something else
        text = tomli_w.dumps(level if kind == "level" else {"format": "vehicles-network"})
    for _ in text_mutations:
        text = mutate_text(text, choose)
    raw = text.encode("utf-8", errors="surrogatepass")
    return Sample(kind, raw, level, blueprint)


class HangError(Exception):
    """A file took longer than HANG_SECONDS."""


def check_sample(sample: Sample, folder: Path) -> str:
    """Load (and, if accepted, run) one sample; its outcome: ``accepted``, ``refused``,
    ``nan`` or ``traceback: ...``. Hangs raise :class:`HangError` through the caller's alarm."""
    path = folder / f"fuzz.{sample.kind}.toml"
    path.write_bytes(sample.raw)
    try:
        if sample.kind == "level":
            level = load_level(path)
        else:
            spec = sample.level_data["blueprints"][sample.blueprint]
            load_network(
                path,
                [s["name"] for s in spec.get("sensors", [])],
                [e["name"] for e in spec.get("effectors", [])],
                NODE_TYPES,
            )
            data = tomllib.loads(sample.raw.decode("utf-8"))
            data = {k: v for k, v in data.items() if k not in ("format", "version")}
            whole = copy.deepcopy(sample.level_data)
            whole["blueprints"][sample.blueprint]["network"] = data
            level = level_from_data(whole, str(path))
        world = World(level)
        world.step(RUN_STEPS)
    except InputError as exc:
        lines = exc.render().splitlines()
        if not lines or any("\x1b" in line or "\r" in line for line in lines):
            return "traceback: an error line holds a control character"
        return "refused"
    except HangError:
        raise
    except Exception:
        return "traceback: " + traceback.format_exc(limit=-3).strip().replace("\n", " | ")
    return "nan" if non_finite(world) else "accepted"


def _alarm(signum: int, frame: Any) -> None:
    raise HangError


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--files", type=int, default=5000, help="files to generate")
    parser.add_argument("--seed", type=int, default=0, help="seed of the generator")
    parser.add_argument("--show", type=int, default=5, help="failures to print in full")
    args = parser.parse_args(argv)
    rng = random.Random(args.seed)
    counts = {"accepted": 0, "refused": 0, "tracebacks": 0, "hangs": 0, "nan": 0}
    shown, slowest = 0, 0.0
    can_alarm = hasattr(signal, "setitimer")
    if can_alarm:
        signal.signal(signal.SIGALRM, _alarm)
    bar = progress_bar(args.files, "fuzz", stderr_if_tty(), min_total=1)
    with tempfile.TemporaryDirectory(prefix="vehicles-fuzz-") as folder, bar as advance:
        for i in range(args.files):
            advance(1)
            sample = generate(seeded(rng))
            start = time.perf_counter()
            if can_alarm:
                signal.setitimer(signal.ITIMER_REAL, HANG_SECONDS)
            try:
                outcome = check_sample(sample, Path(folder))
            except HangError:
                outcome = "hang"
            finally:
                if can_alarm:
                    signal.setitimer(signal.ITIMER_REAL, 0)
            slowest = max(slowest, time.perf_counter() - start)
            key = {"hang": "hangs"}.get(outcome, outcome)
            if outcome.startswith("traceback"):
                key = "tracebacks"
            counts[key] += 1
            if key in ("tracebacks", "hangs", "nan") and shown < args.show:
                shown += 1
                print(f"file {i} ({sample.kind}): {outcome}", file=sys.stderr)
    summary = " ".join(f"{k}={v}" for k, v in counts.items())
    print(f"fuzz: files={args.files} {summary} slowest={slowest:.2f}s")
    return 0 if counts["tracebacks"] == counts["hangs"] == counts["nan"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
