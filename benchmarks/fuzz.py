"""Fuzzing the loaders: mutated copies of the shipped levels and their networks, of a replay
and of a command file.

``python -m benchmarks.fuzz --files 5000`` generates that many files, each a shipped level or one
of its blueprint networks (as a network file) with a few mutations (:mod:`benchmarks.mutations`):
keys deleted, values of the wrong type, tables nested in tables, huge and tiny and non-finite
numbers, integers of hundreds or thousands of digits, control characters, huge arrays, deep
nesting, CR line endings, cut-off or corrupted text. Each file is loaded as the game would; a
level (or a level with the network) that is accepted runs :data:`RUN_STEPS` steps and its state
must stay finite. ``--kind replay`` and ``--kind commands`` do the same for replays (gzipped or
not, gzip damage and bombs included) and command files (:mod:`benchmarks.fuzz_runs`). The last
line counts outcomes::

    fuzz: files=5000 accepted=… refused=… tracebacks=0 hangs=0 nan=0 slowest=…s

A *traceback* is any exception other than :class:`~vehicles.errors.InputError` (or a refused
command), or a message that is not one plain line in the player's words; a *hang* is a file
whose load and run take more than :data:`HANG_SECONDS`. The same mutations drive the Hypothesis
tests in ``tests/test_fuzz.py`` (a few hundred files, in the suite).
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
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import tomli_w

from benchmarks import fuzz_runs
from benchmarks.health import non_finite
from benchmarks.mutations import Chooser, mutate_data, mutate_text, seeded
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
KINDS = ("level", "replay", "commands")  # what --kind mutates (level: levels and networks)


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


class HangError(BaseException):
    """A file took longer than HANG_SECONDS (a BaseException: no checker may catch it)."""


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


def _generate(kind: str, choose: Chooser) -> Any:
    return generate(choose) if kind == "level" else fuzz_runs.generate(kind, choose)


def _check(sample: Any, folder: Path) -> str:
    if isinstance(sample, fuzz_runs.RunSample):
        return fuzz_runs.check(sample, folder)
    return check_sample(sample, folder)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--files", type=int, default=5000, help="files to generate")
    parser.add_argument("--kind", choices=KINDS, default="level", help="what files to mutate")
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
            sample = _generate(args.kind, seeded(rng))
            start = time.perf_counter()
            if can_alarm:
                signal.setitimer(signal.ITIMER_REAL, HANG_SECONDS)
            try:
                outcome = _check(sample, Path(folder))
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
