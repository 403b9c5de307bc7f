"""Effectors of every body as arrays (paper 2.2): motors and colour effectors.

A motor's value is ``clamp(gain * input, -limit, limit)``, the input being the sum of its
connections; it pushes (pulls when negative) along its body-frame direction at its body-frame
point, so it adds ``value * direction`` to the body's force and ``p x (value * direction)`` to
its torque. A colour effector's value is ``clamp(gain * input, 0, 1)``; the body's colour is
its first colour blended toward its second by that value.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from vehicles.level.schema import EffectorSpec
from vehicles.schema_types import colour_rgb

#: The per-effector arrays of a bank, one row per effector.
EFFECTOR_ROWS = (
    "body",
    "motor",
    "local_position",
    "local_direction",
    "gain",
    "limit",
    "colours",
    "inputs",
    "values",
    "enabled",
)


class EffectorBank:
    """All effectors, in controller order.

    Args:
        effectors: ``(body index, effector spec)`` for every effector.
        body_count: how many moving bodies the world has.
    """

    def __init__(self, effectors: Sequence[tuple[int, EffectorSpec]], body_count: int) -> None:
        specs = [e for _, e in effectors]
        self.count = len(specs)
        self.body_count = body_count
        self.body = np.array([b for b, _ in effectors], dtype=np.intp)
        self.motor = np.array([e.kind == "motor" for e in specs], dtype=bool)
        self.local_position = np.array([e.position for e in specs], dtype=np.float64).reshape(-1, 2)
        angle = np.radians([e.direction for e in specs])
        self.local_direction = np.stack((np.cos(angle), np.sin(angle)), axis=1).reshape(-1, 2)
        self.gain = np.array([e.gain for e in specs], dtype=np.float64)
        self.limit = np.array([e.limit for e in specs], dtype=np.float64)
        self.colours = np.zeros((self.count, 2, 3))
        for i, e in enumerate(specs):
            if e.colours is not None:
                self.colours[i] = [colour_rgb(e.colours[0]), colour_rgb(e.colours[1])]
        self.inputs = np.zeros(self.count)
        self.values = np.zeros(self.count)
        #: False for the effectors of a body off behavioural control: their value stays 0.
        self.enabled = np.ones(self.count, dtype=bool)

    def splice(
        self,
        keep: np.ndarray,
        body_map: np.ndarray,
        body_count: int,
        added: Sequence[tuple[int, EffectorSpec]] = (),
        at: int | None = None,
    ) -> None:
        """Change which effectors there are without rebuilding the others: keep the rows
        ``keep`` (with their values), renumber their bodies through ``body_map``, and insert
        ``added`` at row ``at`` (default: the end)."""
        extra = EffectorBank(added, body_count)
        where = len(keep) if at is None else at
        body = body_map[self.body[keep]]
        for name in EFFECTOR_ROWS:
            kept = body if name == "body" else getattr(self, name)[keep]
            setattr(self, name, np.concatenate((kept[:where], getattr(extra, name), kept[where:])))
        self.count = len(self.body)
        self.body_count = body_count

    def replace(self, rows: np.ndarray, spec: EffectorSpec) -> None:
        """Give the effectors at ``rows`` a new spec (one blueprint's effector)."""
        extra = EffectorBank([(0, spec)], 1)
        for name in ("motor", "local_position", "local_direction", "gain", "limit", "colours"):
            getattr(self, name)[rows] = getattr(extra, name)[0]

    def set_values(self) -> None:
        """Values from the summed ``inputs`` (see the module docstring); 0 where disabled."""
        raw = np.where(self.enabled, self.gain * self.inputs, 0.0)
        self.values = np.where(
            self.motor, np.clip(raw, -self.limit, self.limit), np.clip(raw, 0.0, 1.0)
        )

    def body_push(self) -> tuple[np.ndarray, np.ndarray]:
        """Each body's summed motor force ``(B, 2)`` and torque ``(B,)``, body frame."""
        value = np.where(self.motor, self.values, 0.0)
        force = self.local_direction * value[:, None]
        torque = self.local_position[:, 0] * force[:, 1] - self.local_position[:, 1] * force[:, 0]
        fx = np.bincount(self.body, weights=force[:, 0], minlength=self.body_count)
        fy = np.bincount(self.body, weights=force[:, 1], minlength=self.body_count)
        tz = np.bincount(self.body, weights=torque, minlength=self.body_count)
        return np.stack((fx, fy), axis=1), tz

    def colour_changes(self) -> list[tuple[int, np.ndarray]]:
        """``(body, rgb)`` for each enabled colour effector, from its current value."""
        rows = np.flatnonzero(~self.motor & self.enabled)
        t = self.values[rows, None]
        rgb = self.colours[rows, 0] * (1.0 - t) + self.colours[rows, 1] * t
        return [(int(self.body[r]), rgb[k]) for k, r in enumerate(rows)]
