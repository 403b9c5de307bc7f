"""Commands on networks: rewire a vehicle or every vehicle sharing its network, one edit at a
time or whole, fork a private copy, or have vehicles share a named network.

Which vehicles share a network is data: each runs the network its *key* names (its
blueprint's name, or a fork's). An edit for "this vehicle" alone gives it a fork named after
it; an edit for the "whole blueprint" changes the network of its key, for all who share it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import PlainSerializer, PlainValidator

from vehicles.commands.base import Command, CommandError, reasons
from vehicles.commands.objects import object_of
from vehicles.errors import InputError
from vehicles.network.edits import Edit, EditError, Wiring, edit_from_data, edit_to_data
from vehicles.network.model import Network
from vehicles.schema_types import Name

if TYPE_CHECKING:
    from vehicles.world.world import World

Scope = Literal["vehicle", "blueprint"]
EditField = Annotated[
    Edit, PlainValidator(edit_from_data), PlainSerializer(edit_to_data, return_type=dict)
]


def _controlled(world: World, name: str) -> Any:
    obj = object_of(world, name)
    if not obj.has_network:
        raise CommandError(f"{name} has no sensors or effectors, so no network")
    return obj


def _undo_rewire(world: World, name: str, scope: Scope) -> list[Command]:
    """What puts a vehicle's (or its sharers') network back as it is now."""
    obj = world.by_name[name]
    key = obj.network_key
    if scope == "vehicle" and world.sharing(key) != [name]:
        return [AssignNetwork(key, world.networks[key], (name,))]
    return [AssignNetwork(key, world.networks[key])]


@dataclass(frozen=True)
class SetNetwork(Command):
    """Give a vehicle alone (``scope="vehicle"``: it runs a fork named after it) or every
    vehicle sharing its network (``"blueprint"``) a whole network."""

    name = "network"
    object: Name
    network: Network
    scope: Scope = "vehicle"

    def apply(self, world: World) -> list[Command]:
        _controlled(world, self.object)
        undo = _undo_rewire(world, self.object, self.scope)
        try:
            world.set_network(self.object, self.network, self.scope)
        except InputError as exc:
            raise CommandError(reasons(exc.problems)) from None
        return undo

    def describe(self) -> str:
        return f"rewire {self.object}"


@dataclass(frozen=True)
class EditNetwork(Command):
    """One edit (:mod:`vehicles.network.edits`) to a vehicle's network, for the vehicle alone
    (it gets a fork of its own) or for every vehicle sharing its network."""

    name = "edit"
    object: Name
    edit: EditField
    scope: Scope = "vehicle"

    def apply(self, world: World) -> list[Command]:
        obj = _controlled(world, self.object)
        before = world.network_of(self.object)
        wiring = Wiring(
            tuple(s.name for s in obj.sensors),
            tuple(e.name for e in obj.effectors),
            world.evaluator.registry,
        )
        try:
            after = self.edit.apply(before, wiring)
        except EditError as exc:
            raise CommandError(exc.reason) from None
        return SetNetwork(self.object, after, self.scope).apply(world)

    def describe(self) -> str:
        return f"{self.edit.label} ({self.object})"


@dataclass(frozen=True)
class AssignNetwork(Command):
    """Make ``key`` name ``network``, run by every object already running it and by
    ``members`` (which leave the network they ran; a fork no one runs any more is dropped)."""

    name = "share"
    key: Name
    network: Network
    members: tuple[Name, ...] = ()

    def apply(self, world: World) -> list[Command]:
        objs = [_controlled(world, m) for m in self.members]
        sharers = world.sharing(self.key)
        if not sharers and not objs:
            raise CommandError(f"no vehicle runs the network {self.key!r}")
        blueprints = {world.by_name[n].blueprint for n in sharers} | {o.blueprint for o in objs}
        if len(blueprints) > 1:
            raise CommandError("only vehicles of one blueprint can share a network")
        if self.key in world.level.blueprints and blueprints != {self.key}:
            raise CommandError(f"{self.key!r} is the network of another blueprint")
        undo: list[Command] = []
        if sharers:
            undo.append(AssignNetwork(self.key, world.networks[self.key]))
        undo += [
            AssignNetwork(o.network_key, world.networks[o.network_key], (o.name,))
            for o in objs
            if o.network_key != self.key
        ]
        try:
            world.set_keyed_network(self.key, self.network, list(self.members))
        except InputError as exc:
            raise CommandError(reasons(exc.problems)) from None
        return undo[::-1]

    def describe(self) -> str:
        return f"share {self.key}"


@dataclass(frozen=True)
class Fork(Command):
    """Give a vehicle a private copy of its network, named ``fork`` (default: the vehicle's
    own name)."""

    name = "fork"
    object: Name
    fork: Name | None = None

    def apply(self, world: World) -> list[Command]:
        obj = _controlled(world, self.object)
        key = self.fork or self.object
        if key in world.networks and world.sharing(key) != [self.object]:
            raise CommandError(f"the network name {key!r} is taken")
        if key == obj.network_key:
            raise CommandError(f"{self.object} runs a network of its own already")
        return AssignNetwork(key, obj.network, (self.object,)).apply(world)

    def describe(self) -> str:
        return f"fork {self.object}"
