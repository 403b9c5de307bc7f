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
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from vehicles.atomic import write_atomic
from vehicles.errors import InputError, Problem
from vehicles.world.world import World

TRACE_FORMAT = "vehicles-trace"
TRACE_VERSION = 1


class TraceRecorder:
    """Collects a record of a world every ``every`` steps.

    Args:
        world: the world to follow.
        level_path: the level file, as given.
        every: record one step in this many (collisions of the skipped steps are kept).
    """

    def __init__(self, world: World, level_path: str, every: int = 1) -> None:
        self.world = world
        self.every = every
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
        self.data["steps"].append(
            {"step": w.step_count, "time": w.time, "objects": objects, "collisions": self._pending}
        )
        self._pending = []

    def finish(self, outcome: dict[str, Any]) -> dict[str, Any]:
        if self._pending or self.data["steps"][-1]["step"] != self.world.step_count:
            self.record()
        self.data["outcome"] = outcome
        return self.data

    def save(self, path: str | Path) -> None:
        """Write the trace atomically to ``path``.

        Raises:
            InputError: naming ``path`` when it cannot be written.
        """
        try:
            write_atomic(path, json.dumps(self.data, separators=(",", ":")))
        except OSError as exc:
            raise InputError(
                str(path), [Problem((), f"cannot write the trace: {exc.strerror}")]
            ) from None
