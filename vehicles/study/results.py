"""The results file: one CSV row per run, rewritten whole after every finished run.

Columns: one per varied path (named by the path, holding the value as TOML text), then
``seed``, ``met`` (``true``/``false``), ``outcome`` (``met``, ``failed``, ``running``, ``none``
or ``error``), ``reason``, ``steps``, ``time_to_goal`` (simulated seconds; empty unless met),
``collisions`` (of the counted vehicles with solids), ``contacts`` (every contact between two
solid shapes; see :mod:`vehicles.run.summary`), ``path_mean`` and ``path_max`` (world units),
``goal_distance`` (world units; empty without a goal), ``run_s`` (wall-clock seconds; the
only column that differs between two runs of the same row) and ``error`` (empty unless the
run failed). Numbers are written in full precision (``repr``), so rows from two sweeps compare
exactly.

The file is written atomically (:mod:`vehicles.atomic`) after each run, in plan order, so an
interrupted sweep leaves every finished row and never half a file. ``--resume`` reads it back
and runs only what is missing (rows with an error are run again), through the guarded reader
(:func:`vehicles.reading.read_text`): a regular file of at most :data:`MAX_RESULTS_BYTES`, never
a pipe or a device.
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from vehicles.atomic import write_atomic
from vehicles.errors import InputError, Problem
from vehicles.limits import MAX_RUNS
from vehicles.reading import read_text
from vehicles.study.measures import RunResult, Task
from vehicles.study.plan import Plan

MAX_ROW_BYTES = 640  # bytes of one row, at most, with a few varied values
MAX_RESULTS_BYTES = MAX_RUNS * MAX_ROW_BYTES  # bytes of a results file read back, at most
MEASURE_COLUMNS = (
    "seed",
    "met",
    "outcome",
    "reason",
    "steps",
    "time_to_goal",
    "collisions",
    "contacts",
    "path_mean",
    "path_max",
    "goal_distance",
    "run_s",
    "error",
)


def columns(paths: Sequence[str]) -> list[str]:
    return [*paths, *MEASURE_COLUMNS]


def _cell(value: object) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def to_row(result: RunResult) -> list[str]:
    measures = {
        "seed": result.seed,
        "met": None if result.outcome == "error" else result.met,
        "outcome": result.outcome,
        "reason": result.reason,
        "steps": result.steps,
        "time_to_goal": result.time_to_goal,
        "collisions": result.collisions,
        "contacts": result.contacts,
        "path_mean": result.path_mean,
        "path_max": result.path_max,
        "goal_distance": result.goal_distance,
        "run_s": result.run_s,
        "error": result.error,
    }
    return [*result.values, *(_cell(measures[c]) for c in MEASURE_COLUMNS)]


def write_results(path: str | Path, paths: Sequence[str], results: Iterable[RunResult]) -> None:
    """Write every result, one row each, atomically."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(columns(paths))
    writer.writerows(to_row(r) for r in results)
    write_atomic(path, buffer.getvalue())


def read_results(path: str | Path, paths: Sequence[str]) -> list[RunResult]:
    """Read a results file written for the same varied paths; a missing file has no rows.

    Raises:
        InputError: the file cannot be read, its columns are not those of this sweep, or a
            row cannot be read (the row's line is named).
    """
    source = str(path)
    if not os.path.lexists(path):
        return []
    text = read_text(path, MAX_RESULTS_BYTES)
    reader = csv.reader(io.StringIO(text))
    try:
        return _rows(reader, paths, source)
    except csv.Error as exc:  # a cell too long, a stray quote
        problem = Problem((f"line {reader.line_num}",), f"not a results row: {exc}")
        raise InputError(source, [problem]) from None


def _rows(reader: Any, paths: Sequence[str], source: str) -> list[RunResult]:
    header = next(reader, None)
    expected = columns(paths)
    if header != expected:
        raise InputError(
            source,
            [
                Problem(
                    ("line 1",),
                    f"expected the columns {','.join(expected)}, got {','.join(header or [])};"
                    " resume with the same --vary paths, or write to another --out",
                )
            ],
        )
    results = []
    for line, row in enumerate(reader, start=2):
        try:
            results.append(_from_row(row, len(paths)))
        except (ValueError, IndexError) as exc:
            problem = Problem((f"line {line}",), f"not a result row: {exc}")
            raise InputError(source, [problem]) from None
    return results


def _number(text: str, kind: type[int] | type[float]) -> int | float | None:
    return kind(text) if text != "" else None


def _from_row(row: list[str], count: int) -> RunResult:
    if len(row) != count + len(MEASURE_COLUMNS):
        raise ValueError(f"expected {count + len(MEASURE_COLUMNS)} cells, got {len(row)}")
    cells = dict(zip(MEASURE_COLUMNS, row[count:], strict=True))
    steps, collisions = _number(cells["steps"], int), _number(cells["collisions"], int)
    contacts = _number(cells["contacts"], int)
    return RunResult(
        values=tuple(row[:count]),
        seed=int(cells["seed"]),
        outcome=cells["outcome"],
        reason=cells["reason"],
        steps=None if steps is None else int(steps),
        time_to_goal=_number(cells["time_to_goal"], float),
        collisions=None if collisions is None else int(collisions),
        contacts=None if contacts is None else int(contacts),
        path_mean=_number(cells["path_mean"], float),
        path_max=_number(cells["path_max"], float),
        goal_distance=_number(cells["goal_distance"], float),
        run_s=float(cells["run_s"] or 0.0),
        error=cells["error"],
    )


class ResultsFile:
    """A sweep's results file: the rows kept from before (``--resume``) and the rows made now,
    written in plan order after every change; rows of other runs already in the file stay at the
    end.

    Args:
        path: the CSV file.
        plan: the sweep's plan.
        previous: rows read from the file (:func:`read_results`); rows with an error are
            dropped, so that they run again.
    """

    def __init__(self, path: str | Path, plan: Plan, previous: Sequence[RunResult] = ()) -> None:
        self.path = path
        self.plan = plan
        keys = [(t.values, t.seed) for t in plan.tasks]
        planned = set(keys)
        good = [r for r in previous if r.outcome != "error"]
        self.rows = {r.key: r for r in good if r.key in planned}
        self.extra = [r for r in good if r.key not in planned]
        self.order = keys
        self.made: list[RunResult] = []  # rows added by :meth:`add`, in the order they came

    @property
    def todo(self) -> list[Task]:
        """The plan's tasks that have no row yet."""
        return [t for t in self.plan.tasks if (t.values, t.seed) not in self.rows]

    def add(self, result: RunResult) -> None:
        """Keep a finished run's row and write the file."""
        self.rows[result.key] = result
        self.made.append(result)
        self.save()

    def save(self) -> None:
        """Write every row, atomically."""
        ordered = [self.rows[k] for k in self.order if k in self.rows]
        write_results(self.path, self.plan.paths, ordered + self.extra)
