"""Effectors of every body as arrays (paper 2.2): motors and colour effectors.

A motor's value is ``clamp(gain * input, -limit, limit)``, the input being the sum of its
connections; it pushes (pulls when negative) along its body-frame direction at its body-frame
point, so it adds ``value * direction`` to the body's force and ``p x (value * direction)`` to
its torque. A colour effector's value is ``clamp(gain * input, 0, 1)``; the body's colour is
its first colour blended toward its second by that value.

Values, forces and torques of every effector come from one compiled kernel, :func:`act`
(:mod:`vehicles.jit`), that follows numpy's order of operations and its ``clip`` exactly (a
body's force is summed over its motors in effector order, from zero, as ``np.bincount`` did).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from vehicles.jit import inlined, kernel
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


@inlined
def clip(x: float, low: float, high: float) -> float:
    """``np.clip`` of one value: NaN stays NaN, and ``low`` wins a tie of signed zeros."""
    x = x if (x > low or x != x) else low
    return x if (x < high or x != x) else high


@kernel
def act(enabled, motor, gain, limit, inputs, direction, position, body, values, force, torque):
    """Every effector's value from its summed input, and each body's summed motor force
    ``(B, 2)`` and torque ``(B,)``, body frame (see the module docstring)."""
    for b in range(force.shape[0]):
        force[b, 0] = 0.0
        force[b, 1] = 0.0
        torque[b] = 0.0
    for i in range(values.shape[0]):
        raw = gain[i] * inputs[i] if enabled[i] else 0.0
        value = clip(raw, -limit[i], limit[i]) if motor[i] else clip(raw, 0.0, 1.0)
        values[i] = value
        pushed = value if motor[i] else 0.0
        fx = direction[i, 0] * pushed
        fy = direction[i, 1] * pushed
        force[body[i], 0] += fx
        force[body[i], 1] += fy
        torque[body[i]] += position[i, 0] * fy - position[i, 1] * fx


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
        #: Whether any effector is a colour effector (else :meth:`colour_changes` is empty).
        self.has_colour = not self.motor.all()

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
        self.has_colour = not self.motor.all()

    def replace(self, rows: np.ndarray, spec: EffectorSpec) -> None:
        """Give the effectors at ``rows`` a new spec (one blueprint's effector)."""
        extra = EffectorBank([(0, spec)], 1)
        for name in ("motor", "local_position", "local_direction", "gain", "limit", "colours"):
            getattr(self, name)[rows] = getattr(extra, name)[0]
        self.has_colour = not self.motor.all()

    def act(self) -> tuple[np.ndarray, np.ndarray]:
        """Values from the summed ``inputs`` (see the module docstring; 0 where disabled), and
        each body's summed motor force ``(B, 2)`` and torque ``(B,)``, body frame."""
        self.values = np.empty(self.count)  # a new array: a readout keeps the last one
        force = np.empty((self.body_count, 2))
        torque = np.empty(self.body_count)
        act(
            self.enabled,
            self.motor,
            self.gain,
            self.limit,
            self.inputs,
            self.local_direction,
            self.local_position,
            self.body,
            self.values,
            force,
            torque,
        )
        return force, torque

    def colour_changes(self) -> list[tuple[int, np.ndarray]]:
        """``(body, rgb)`` for each enabled colour effector, from its current value."""
        if not self.has_colour:
            return []
        rows = np.flatnonzero(~self.motor & self.enabled)
        t = self.values[rows, None]
        rgb = self.colours[rows, 0] * (1.0 - t) + self.colours[rows, 1] * t
        return [(int(self.body[r]), rgb[k]) for k, r in enumerate(rows)]
