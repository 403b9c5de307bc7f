"""Collisions (paper 2.4): counting every new contact, and each contact's restitution.

Restitution per contact: every solid object either follows the world (``world.collision`` and
``world.restitution``) or sets its own (an obstacle's or a blueprint's or prop's ``collision``
and ``restitution``). An object's own restitution is 0 when its mode is inelastic, else its
``restitution`` (the world's when it gives none). A contact takes:

- the world's restitution when neither object sets its own;
- the one object's own restitution when only one does (it overrides the world);
- the smaller of the two when both do (the softer surface decides: an elastic ball does not
  bounce off an inelastic pad, whatever the world says).

Shapes that follow the world carry elasticity ``sqrt(world restitution)`` (0 when the world is
inelastic), so pymunk's product of the two elasticities already gives the world's value; shapes
with their own setting carry :data:`OWN_RESPONSE` as collision type, and a ``pre_solve``
handler sets the arbiter's restitution by the rule above. Friction is the world's for every
contact.

pymunk keeps each collision handler in its space, and the handler holds the space back (a
reference cycle), so a space with handlers outlives its world until Python's cycle collector
runs a full collection, holding all of chipmunk's memory for it (contact buffers, arbiters,
spatial index: about 0.4 MiB, for a level of 10 vehicles as for one of 80). That collection is
scheduled by counts of Python objects, not bytes, so a process that runs world after world
(the soak benchmark, a campaign check, a sweep's worker) piled up dead spaces. The world calls
:func:`release` when it goes, which breaks the cycle, so its space is freed there and then.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import pymunk

OWN_RESPONSE = 1  # pymunk collision type of shapes that set their own collision response


def release(space: pymunk.Space) -> None:
    """Break the cycle between a space and its collision handlers (module docstring), so that
    the space is freed as soon as nothing else holds it. The space's callbacks no longer run
    (chipmunk calls its default, which does nothing); only for a space that is done with.

    pymunk 7 has no public way to reach a space's handlers: this reads ``Space._handlers`` and
    clears ``CollisionHandler._space``.
    """
    for handler in space._handlers.values():
        handler.begin = handler.pre_solve = handler.post_solve = handler.separate = None
        handler._space = None  # type: ignore[assignment]


@dataclass(frozen=True)
class CollisionEvent:
    """Two objects that started touching during a step (``step`` counts from 1)."""

    step: int
    a: str
    b: str


class CollisionLog:
    """Records a :class:`CollisionEvent` each time two solid shapes begin to touch, and which
    shapes are touching something solid now.

    Args:
        space: the space to watch (pymunk 7's ``Space.on_collision``, all collision types).
        names: the object name of every shape.
    """

    def __init__(self, space: pymunk.Space, names: Mapping[pymunk.Shape, str]) -> None:
        self._names = dict(names)
        self.step = 0
        self.events: list[CollisionEvent] = []  # events of the last step
        self.total = 0
        #: How many solid contacts each shape is in, for the shapes in at least one.
        self.contacts: dict[pymunk.Shape, int] = {}
        space.on_collision(begin=self._begin, separate=self._separate)

    def name_shapes(self, names: Mapping[pymunk.Shape, str]) -> None:
        """The object name of every shape, after objects were added or removed."""
        self._names = dict(names)

    def name_shape(self, shape: pymunk.Shape, name: str) -> None:
        self._names[shape] = name

    def forget(self, shape: pymunk.Shape) -> None:
        self._names.pop(shape, None)
        self.contacts.pop(shape, None)

    def name_of(self, shape: pymunk.Shape) -> str:
        return self._names.get(shape, "a wall")

    def begin_step(self, step: int) -> None:
        self.step = step
        self.events = []

    def touching(self) -> list[str]:
        """Names of the objects touching something solid now."""
        return [self._names[s] for s in self.contacts if s in self._names]

    def _begin(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        first, second = arbiter.shapes
        if first.sensor or second.sensor:
            return
        a, b = sorted((self.name_of(first), self.name_of(second)))
        self.events.append(CollisionEvent(self.step, a, b))
        self.total += 1
        for shape in (first, second):
            self.contacts[shape] = self.contacts.get(shape, 0) + 1

    def _separate(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        first, second = arbiter.shapes
        if first.sensor or second.sensor:
            return
        for shape in (first, second):
            left = self.contacts.get(shape, 0) - 1
            if left > 0:
                self.contacts[shape] = left
            else:
                self.contacts.pop(shape, None)


class ContactResponse:
    """Sets the restitution of every contact that involves an object with its own setting.

    Args:
        space: the space.
        world_restitution: the world's restitution (0 when the world is inelastic).
    """

    def __init__(self, space: pymunk.Space, world_restitution: float) -> None:
        self.world_restitution = world_restitution
        self.own: dict[pymunk.Shape, float] = {}
        space.on_collision(OWN_RESPONSE, None, pre_solve=self._pre_solve)

    def set_own(self, shape: pymunk.Shape, restitution: float | None) -> None:
        """Give a shape its own restitution (None: it follows the world)."""
        if restitution is None:
            self.forget(shape)
            return
        self.own[shape] = restitution
        shape.collision_type = OWN_RESPONSE

    def forget(self, shape: pymunk.Shape) -> None:
        self.own.pop(shape, None)

    def restitution(self, first: pymunk.Shape, second: pymunk.Shape) -> float:
        """The restitution of a contact between two shapes, by the rule of the module."""
        given = [self.own[s] for s in (first, second) if s in self.own]
        return min(given) if given else self.world_restitution

    def _pre_solve(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        arbiter.restitution = self.restitution(*arbiter.shapes)
