"""Commands: every change a player (or a script) makes to a running world, as plain data.

The front end turns input into these and applies them; nothing else changes a world while it
runs. Each command validates what it is given (so a bad value is refused with a reason and
changes nothing) and is a frozen dataclass, so a later replay recorder can log it with its tick.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

from pydantic import ValidationError

from vehicles.errors import InputError, Problem
from vehicles.network.edits import Edit, EditError, Wiring
from vehicles.network.model import Network
from vehicles.network.registry import problems_from_validation
from vehicles.schema_types import Colour, Spec
from vehicles.world.world import World


class CommandError(Exception):
    """A command that cannot be applied; ``reason`` says why, for the player."""

    def __init__(self, reason: str) -> None:
        self.reason = reason
        super().__init__(reason)


def _revalidated(spec: Any, changes: dict[str, Any]) -> Any:
    """A copy of a spec with changes, validated as if read from a file."""
    data = spec.model_dump(mode="json", by_alias=True, exclude_none=True)
    data.update(changes)
    try:
        return type(spec).model_validate(data)
    except ValidationError as exc:
        problems = problems_from_validation(exc)
        raise CommandError("; ".join(p.render("").lstrip(": ") for p in problems)) from None


@dataclass(frozen=True)
class Move:
    """Place a moving object at a world position (world units) and heading (degrees)."""

    name: str
    position: tuple[float, float]
    heading: float | None = None

    def apply(self, world: World) -> None:
        width, height = world.spec.size
        x, y = self.position
        if not (0 <= x <= width and 0 <= y <= height):
            raise CommandError(f"({x:g}, {y:g}) is outside the world (0..{width:g}, 0..{height:g})")
        world.move(self.name, self.position, self.heading)


@dataclass(frozen=True)
class SetColour:
    name: str
    colour: str

    def apply(self, world: World) -> None:
        _revalidated(_Colour(colour="#000000"), {"colour": self.colour})
        world.set_colour(self.name, self.colour)


@dataclass(frozen=True)
class SetSensor:
    """Change one parameter of a blueprint's sensor, for every vehicle of that blueprint."""

    blueprint: str
    index: int
    field: str
    value: Any

    def apply(self, world: World) -> None:
        old = world.level.blueprints[self.blueprint].sensors[self.index]
        world.replace_sensor(
            self.blueprint, self.index, _revalidated(old, {self.field: self.value})
        )


@dataclass(frozen=True)
class SetEffector:
    """Change one parameter of a blueprint's effector, for every vehicle of that blueprint."""

    blueprint: str
    index: int
    field: str
    value: Any

    def apply(self, world: World) -> None:
        old = world.level.blueprints[self.blueprint].effectors[self.index]
        new = _revalidated(old, {self.field: self.value})
        world.replace_effector(self.blueprint, self.index, new)


@dataclass(frozen=True)
class Retime:
    """Change the motion time step (seconds) and/or the network ticks per motion step."""

    time_step: float | None = None
    ticks_per_step: int | None = None

    def apply(self, world: World) -> None:
        try:
            world.retime(self.time_step, self.ticks_per_step)
        except InputError as exc:
            raise CommandError(_reasons(exc.problems)) from None


@dataclass(frozen=True)
class SetNetwork:
    """Rewire a vehicle alone or every vehicle sharing its network."""

    name: str
    network: Network
    scope: Literal["vehicle", "blueprint"] = "vehicle"

    def apply(self, world: World) -> None:
        try:
            world.set_network(self.name, self.network, self.scope)
        except InputError as exc:
            raise CommandError(_reasons(exc.problems)) from None


@dataclass(frozen=True)
class EditNetwork:
    """One edit (:mod:`vehicles.network.edits`) to a vehicle's network, for the vehicle alone
    (it gets a private copy) or for every vehicle sharing its network."""

    name: str
    edit: Edit
    scope: Literal["vehicle", "blueprint"] = "vehicle"

    def apply(self, world: World) -> tuple[Network, Network]:
        """Apply the edit; returns the network before and after it."""
        obj = world.by_name[self.name]
        before = world.network_of(self.name)
        wiring = Wiring(
            tuple(s.name for s in obj.sensors),
            tuple(e.name for e in obj.effectors),
            world.evaluator.registry,
        )
        try:
            after = self.edit.apply(before, wiring)
        except EditError as exc:
            raise CommandError(exc.reason) from None
        SetNetwork(self.name, after, self.scope).apply(world)
        return before, after


@dataclass(frozen=True)
class Replace(Edit):
    """The whole network exchanged for another (a fork or a loaded file)."""

    network: Network

    def change(self, network: Network, wiring: Wiring) -> Network:
        return self.network


@dataclass
class EditHistory:
    """Undo and redo of network edits, exactly: each entry keeps the networks before and
    after, and undoing puts the one from before back (itself a :class:`SetNetwork`)."""

    done: list[tuple[EditNetwork, Network, Network]] = field(default_factory=list)
    undone: list[tuple[EditNetwork, Network, Network]] = field(default_factory=list)

    def do(self, command: EditNetwork, world: World) -> None:
        before, after = command.apply(world)
        self.done.append((command, before, after))
        self.undone.clear()

    def replace(
        self,
        name: str,
        network: Network,
        scope: Literal["vehicle", "blueprint"],
        world: World,
    ) -> None:
        """Put a whole network in place (a fork, a loaded file) as one undoable entry."""
        before = world.network_of(name)
        command = SetNetwork(name, network, scope)
        command.apply(world)
        self.done.append((EditNetwork(name, Replace(network), scope), before, network))
        self.undone.clear()

    def undo(self, world: World) -> bool:
        if not self.done:
            return False
        command, before, after = self.done.pop()
        SetNetwork(command.name, before, command.scope).apply(world)
        self.undone.append((command, before, after))
        return True

    def redo(self, world: World) -> bool:
        if not self.undone:
            return False
        command, before, after = self.undone.pop()
        SetNetwork(command.name, after, command.scope).apply(world)
        self.done.append((command, before, after))
        return True


def _reasons(problems: list[Problem]) -> str:
    return "; ".join(p.render("").lstrip(": ") for p in problems)


class _Colour(Spec):
    """A colour quality alone, to check one with the schema's own rule."""

    colour: Colour
