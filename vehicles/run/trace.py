"""Traces: what happened in a run, step by step, as a documented JSON file.

Format ``vehicles-trace`` version 1::

    {
      "format": "vehicles-trace", "version": 1,
      "level": "levels/braitenberg-2b.toml", "seed": 1,
      "time_step": 0.02,            # seconds per motion step
      "every": 1,                   # a record every this many steps
      "objects": [{"name": "vehicle", "role": "vehicle", "blueprint": "braitenberg"}, ...],
      "steps": [
        {"step": 0, "time": 0.0,    # step 0 is the state before the first step
         "objects": {"vehicle": {
            "position": [x, y],     # world frame, world units
            "heading": 12.5,        # degrees, counter-clockwise from +x
            "velocity": [vx, vy],   # world units per second
            "angular_velocity": 3.1,  # degrees per second
            "sensors": {"left_eye": 0.41},    # scalars read at the start of the step
            "effectors": {"left_motor": 29.9} # values that drove the step
         }},
         "collisions": [["vehicle", "wall_top"]]},   # contacts begun during the step
        ...
      ],
      "outcome": {"goal": "met" | "failed" | "running" | "none", "reason": "...",
                  "steps": 120, "time": 2.4, "collisions": 3}
    }

Only moving objects (vehicles and props) are listed per step; fixed ones never move.

Given the file to write (``out``), the recorder writes each record as it is taken, into a
temporary beside the file (:func:`vehicles.atomic.atomic_output`) that :meth:`TraceRecorder.finish`
puts in place, so memory stays flat however long the run; without it, the records are kept in
``data`` and :meth:`TraceRecorder.save` writes them at the end.
"""

from __future__ import annotations

import json
import math
from contextlib import ExitStack
from pathlib import Path
from typing import Any, BinaryIO

from vehicles.atomic import atomic_output, write_atomic
from vehicles.errors import InputError, Problem
from vehicles.world.world import World

TRACE_FORMAT = "vehicles-trace"
TRACE_VERSION = 1
COMPACT = (",", ":")  # JSON separators: no spaces


class TraceRecorder:
    """Collects a record of a world every ``every`` steps.

    Args:
        world: the world to follow.
        level_path: the level file, as given.
        every: record one step in this many (collisions of the skipped steps are kept).
        out: the trace file to write as the run goes (None: keep the records in ``data``).

    Raises:
        InputError: naming ``out`` when it cannot be written.
    """

    def __init__(
        self, world: World, level_path: str, every: int = 1, out: str | Path | None = None
    ) -> None:
        self.world = world
        self.every = every
        self.out = out
        self.data: dict[str, Any] = {
            "format": TRACE_FORMAT,
            "version": TRACE_VERSION,
            "level": level_path,
            "seed": world.seed,
            "time_step": world.spec.time_step,
            "every": every,
            "objects": [
                {"name": o.name, "role": o.role, "blueprint": o.blueprint} for o in world.moving
            ],
            "steps": [],
        }
        self._pending: list[list[str]] = []
        self._last_step = -1
        self._records = 0
        self._open = ExitStack()
        self._handle: BinaryIO | None = None
        if out is not None:
            self._handle = self._guarded(lambda: self._open.enter_context(atomic_output(out)))
            head = json.dumps({**self.data, "steps": None}, separators=COMPACT)
            self._write(head[: -len("null}")] + "[")
        self.record()

    def observe(self, world: World) -> None:
        """A run's observer (:mod:`vehicles.run.service`): the step just made."""
        self.after_step()

    def after_step(self) -> None:
        self._pending += [[e.a, e.b] for e in self.world.collisions.events]
        if self.world.step_count % self.every == 0:
            self.record()

    def record(self) -> None:
        w = self.world
        b = w.bodies
        objects = {}
        for o in w.moving:
            i = o.body_index
            objects[o.name] = {
                "position": [float(b.position[i, 0]), float(b.position[i, 1])],
                "heading": math.degrees(float(b.angle[i])),
                "velocity": [float(b.velocity[i, 0]), float(b.velocity[i, 1])],
                "angular_velocity": math.degrees(float(b.angular_velocity[i])),
                "sensors": w.sensor_values(o.name),
                "effectors": w.effector_values(o.name),
            }
        entry = {
            "step": w.step_count,
            "time": w.time,
            "objects": objects,
            "collisions": self._pending,
        }
        if self._handle is None:
            self.data["steps"].append(entry)
        else:
            self._write(("," if self._records else "") + json.dumps(entry, separators=COMPACT))
        self._records += 1
        self._last_step = w.step_count
        self._pending = []

    def finish(self, outcome: dict[str, Any]) -> dict[str, Any]:
        """Take the last record and the outcome; a trace being written is put in place.

        Returns:
            The trace's data (its steps only when not written as it went).

        Raises:
            InputError: naming ``out`` when it cannot be written.
        """
        if self._pending or self._last_step != self.world.step_count:
            self.record()
        self.data["outcome"] = outcome
        if self._handle is not None:
            self._write('],"outcome":' + json.dumps(outcome, separators=COMPACT) + "}")
            self._handle = None
            self._guarded(self._open.close)
        return self.data

    def abort(self) -> None:
        """Throw away a trace being written (the run did not end)."""
        if self._handle is not None:
            self._handle = None
            self._open.__exit__(RuntimeError, RuntimeError("aborted"), None)

    def save(self, path: str | Path) -> None:
        """Write the trace atomically to ``path`` (nothing to do when it was written to
        ``path`` as the run went).

        Raises:
            InputError: naming ``path`` when it cannot be written.
        """
        if self.out is not None and str(path) == str(self.out):
            return
        self._guarded(
            lambda: write_atomic(path, json.dumps(self.data, separators=COMPACT)), str(path)
        )

    def _write(self, text: str) -> None:
        handle = self._handle
        assert handle is not None
        self._guarded(lambda: handle.write(text.encode("utf-8")))

    def _guarded(self, action: Any, path: str | None = None) -> Any:
        """``action()``, with an OSError turned into the trace's one line."""
        try:
            return action()
        except OSError as exc:
            where = path or str(self.out)
            reason = exc.strerror or str(exc)
            raise InputError(where, [Problem((), f"cannot write the trace: {reason}")]) from None
