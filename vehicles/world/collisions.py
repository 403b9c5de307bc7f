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

Which contacts call into Python: pymunk calls every handler that matches a pair (the pair's
own, each type's wildcard, the default), so the log watches the pairs of solid types only
(:data:`SOLID`, :data:`OWN_RESPONSE`) and a region's shape carries :data:`REGION`, which no
begin or separate handler names: a vehicle crossing a region (a sensor shape, passed through)
costs no Python call. The log keeps, beside each shape's count of solid contacts, the count of
each moving body's shape (by body row, set by the world), so the bodies touching something
solid are an array read, not a list made per step.
"""

from __future__ import annotations

from array import array
from collections.abc import Mapping
from typing import Any, NamedTuple

import numpy as np
import pymunk

from vehicles.internals import arbiter_shapes, pointer_pair, release_handlers, shape_pointer

SOLID = 0  # pymunk collision type of solid shapes that follow the world (pymunk's default)
OWN_RESPONSE = 1  # pymunk collision type of shapes that set their own collision response
REGION = 2  # pymunk collision type of regions' sensor shapes: no begin or separate handler
SOLID_PAIRS = ((SOLID, SOLID), (SOLID, OWN_RESPONSE), (OWN_RESPONSE, OWN_RESPONSE))


def release(space: pymunk.Space) -> None:
    """Break the cycle between a space and its collision handlers (module docstring), so that
    the space is freed as soon as nothing else holds it. The space's callbacks no longer run
    (chipmunk calls its default, which does nothing); only for a space that is done with.
    (pymunk 7 has no public way to reach a space's handlers: :mod:`vehicles.internals`.)
    """
    release_handlers(space)


class CollisionEvent(NamedTuple):
    """Two objects that started touching during a step (``step`` counts from 1), ``a`` before
    ``b`` in name order. (A named tuple: one is made per contact, inside pymunk's step.)"""

    step: int
    a: str
    b: str


class CollisionLog:
    """Records a :class:`CollisionEvent` each time two solid shapes begin to touch, and which
    shapes are touching something solid now.

    Args:
        space: the space to watch (pymunk 7's ``Space.on_collision``, the pairs of
            :data:`SOLID_PAIRS`; shapes of other types, such as regions, are not watched).
        names: the object name of every shape.
    """

    def __init__(self, space: pymunk.Space, names: Mapping[pymunk.Shape, str]) -> None:
        self._names = dict(names)
        self.step = 0
        self.events: list[CollisionEvent] = []  # events of the last step
        self.total = 0
        #: How many solid contacts each shape is in, for the shapes in at least one.
        self.contacts: dict[pymunk.Shape, int] = {}
        self._rows: dict[pymunk.Shape, int] = {}
        # How many solid contacts each moving body's shape is in, by body row (an array of
        # Python ints: a callback's increment costs a third of a numpy element's).
        self._body_contacts = array("q")
        #: ``(B,)`` the same counts, as a numpy view of them (by :meth:`number_bodies` rows).
        self.body_contacts = np.frombuffer(self._body_contacts, dtype=np.int64)
        self._pair = pointer_pair()
        self._by_pointer: dict[Any, tuple[pymunk.Shape, str, int]] = {}
        for a, b in SOLID_PAIRS:
            space.on_collision(a, b, begin=self._begin, separate=self._separate)

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        del state["_pair"], state["_by_pointer"]  # cffi objects: made anew by a copy
        del state["body_contacts"]  # a view of _body_contacts
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self.body_contacts = np.frombuffer(self._body_contacts, dtype=np.int64)  # a view again
        self._pair = pointer_pair()
        self._by_pointer = {}  # indexed at the first callback, once the shapes are whole

    def name_shapes(self, names: Mapping[pymunk.Shape, str]) -> None:
        """The object name of every shape, after objects were added or removed."""
        self._names = dict(names)
        self._by_pointer = {}

    def name_shape(self, shape: pymunk.Shape, name: str) -> None:
        self._names[shape] = name
        self._by_pointer = {}

    def forget(self, shape: pymunk.Shape) -> None:
        self._names.pop(shape, None)
        self.contacts.pop(shape, None)
        self._rows.pop(shape, None)
        self._by_pointer = {}

    def number_bodies(self, rows: Mapping[pymunk.Shape, int], count: int) -> None:
        """The body row of each moving body's shape, after bodies were added or removed.

        Args:
            rows: body row (0 to ``count - 1``) by shape.
            count: how many moving bodies there are.
        """
        self._rows = dict(rows)
        self._body_contacts = array("q", bytes(8 * count))
        for shape, row in self._rows.items():
            self._body_contacts[row] = self.contacts.get(shape, 0)
        self.body_contacts = np.frombuffer(self._body_contacts, dtype=np.int64)
        self._by_pointer = {}

    def name_of(self, shape: pymunk.Shape) -> str:
        return self._names.get(shape, "a wall")

    def begin_step(self, step: int) -> None:
        self.step = step
        self.events = []

    def touching(self) -> list[str]:
        """Names of the objects touching something solid now."""
        return [self._names[s] for s in self.contacts if s in self._names]

    def _shapes(self, arbiter: pymunk.Arbiter) -> tuple[tuple[pymunk.Shape, str, int], ...]:
        """``(shape, name, body row or -1)`` of the arbiter's two shapes.

        ``Arbiter.shapes`` makes two cffi arrays and looks each shape up through its handle
        (about 8 us a contact, most of a callback); this reads the two shape pointers into one
        array kept for the log and looks them up in a table by pointer
        (:mod:`vehicles.internals`).
        """
        table = self._by_pointer
        if not table:
            rows = self._rows
            for shape in list(self._names) + [s for s in rows if s not in self._names]:
                table[shape_pointer(shape)] = (shape, self.name_of(shape), rows.get(shape, -1))
        first, second = arbiter_shapes(arbiter, self._pair)
        return (
            table.get(first) or self._unnamed(first, arbiter, 0),
            table.get(second) or self._unnamed(second, arbiter, 1),
        )

    @staticmethod
    def _unnamed(pointer: Any, arbiter: pymunk.Arbiter, k: int) -> tuple[pymunk.Shape, str, int]:
        """A shape the log was not told of: counted, and named "a wall"."""
        return (arbiter.shapes[k], "a wall", -1)

    def _begin(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        (first, a, row_a), (second, b, row_b) = self._shapes(arbiter)
        self.events.append(
            CollisionEvent(self.step, a, b) if a <= b else CollisionEvent(self.step, b, a)
        )
        self.total += 1
        contacts = self.contacts
        contacts[first] = contacts.get(first, 0) + 1
        contacts[second] = contacts.get(second, 0) + 1
        if row_a >= 0:
            self._body_contacts[row_a] += 1
        if row_b >= 0:
            self._body_contacts[row_b] += 1

    def _separate(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        contacts, counts = self.contacts, self._body_contacts
        for shape, _, row in self._shapes(arbiter):
            left = contacts.get(shape, 0) - 1
            if left > 0:
                contacts[shape] = left
            else:
                contacts.pop(shape, None)
            if row >= 0:
                counts[row] = left if left > 0 else 0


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
