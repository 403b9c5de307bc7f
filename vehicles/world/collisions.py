"""Counting collision events: every new contact between two solid objects (paper 2.4)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import pymunk


@dataclass(frozen=True)
class CollisionEvent:
    """Two objects that started touching during a step (``step`` counts from 1)."""

    step: int
    a: str
    b: str


class CollisionLog:
    """Records a :class:`CollisionEvent` each time two solid shapes begin to touch.

    Args:
        space: the space to watch (pymunk 7's ``Space.on_collision``, all collision types).
        names: the object name of every shape.
    """

    def __init__(self, space: pymunk.Space, names: Mapping[pymunk.Shape, str]) -> None:
        self._names = dict(names)
        self.step = 0
        self.events: list[CollisionEvent] = []  # events of the last step
        self.total = 0
        space.on_collision(begin=self._begin)

    def name_shapes(self, names: Mapping[pymunk.Shape, str]) -> None:
        """The object name of every shape, after objects were added or removed."""
        self._names = dict(names)

    def name_shape(self, shape: pymunk.Shape, name: str) -> None:
        self._names[shape] = name

    def forget(self, shape: pymunk.Shape) -> None:
        self._names.pop(shape, None)

    def name_of(self, shape: pymunk.Shape) -> str:
        return self._names.get(shape, "a wall")

    def begin_step(self, step: int) -> None:
        self.step = step
        self.events = []

    def _begin(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        first, second = arbiter.shapes
        if first.sensor or second.sensor:
            return
        a, b = sorted((self._names[first], self._names[second]))
        self.events.append(CollisionEvent(self.step, a, b))
        self.total += 1
