"""Commands on objects: add, remove, move, recolour, and behavioural control on or off.

Each names its object; a command whose object no longer exists is refused with the reason.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import pymunk
from pydantic import ValidationError

from vehicles.commands.base import Command, CommandError, reasons
from vehicles.level.budget import growth_refusal
from vehicles.level.checks import shape_extent
from vehicles.level.edit import SPEC_TYPES, TABLES, ObjectKind, Placeable, find_object, with_object
from vehicles.network.registry import problems_from_validation
from vehicles.schema_types import Colour, Count, Flag, Name, Number, Spec, Vec2
from vehicles.world.objects import make_shape

if TYPE_CHECKING:
    from vehicles.world.world import World

SOLID_KINDS = ("obstacle", "prop", "vehicle")  # kinds that may not be placed on a solid


def object_of(world: World, name: str, moving: bool = False) -> Any:
    """The world object called ``name``, or a refusal saying there is none."""
    obj = world.by_name.get(name)
    if obj is None or obj.role == "wall":
        raise CommandError(f"there is no object named {name!r} (it may have been deleted)")
    if moving and not obj.moves:
        raise CommandError(f"{name} is fixed where the level puts it")
    return obj


@dataclass(frozen=True)
class AddObject(Command):
    """Add an obstacle, region, prop or vehicle of a blueprint (running the blueprint's
    network) to the running world; it is part of the level from then on (Reset keeps it).

    Attributes:
        kind: obstacle, region, prop or vehicle.
        spec: the object as a level file writes it (name, position, heading, shape...; a
            vehicle names its ``blueprint``).
        index: its place in the level's table (default: last).
        velocity: world-frame velocity to start with, units/s (undo of a removal).
        angular_velocity: radians/s.
        live_pose: where it is now if not at the spec's start pose: ``(x, y, heading deg)``.
    """

    name = "add"
    kind: ObjectKind
    spec: dict[str, Any]
    index: Count | None = None
    velocity: Vec2 | None = None
    angular_velocity: Number | None = None
    live_pose: tuple[Number, Number, Number] | None = None

    def apply(self, world: World) -> list[Command]:
        spec = self._validated(world)
        if self.live_pose is None:
            _refuse_overlap(world, self.kind, spec, spec.position, spec.heading)
        world.add_object(self.kind, spec, self.index)
        obj = world.by_name[spec.name]
        if obj.pm_body is not None and obj.moves:
            if self.live_pose is not None:
                x, y, heading = self.live_pose
                world.move(spec.name, (x, y), heading, keep_start=True)
            body = obj.pm_body
            body.velocity = self.velocity or (0.0, 0.0)
            body.angular_velocity = self.angular_velocity or 0.0
            world.refresh_bodies()
        return [RemoveObject(spec.name)]

    def _validated(self, world: World) -> Placeable:
        try:
            spec: Placeable = SPEC_TYPES[self.kind].model_validate(self.spec)  # type: ignore
        except ValidationError as exc:
            raise CommandError(reasons(problems_from_validation(exc))) from None
        if spec.name in world.by_name:
            raise CommandError(f"the name {spec.name!r} is taken")
        blueprint = getattr(spec, "blueprint", None)
        if self.kind == "vehicle" and blueprint not in world.level.blueprints:
            known = ", ".join(sorted(world.level.blueprints)) or "none"
            raise CommandError(f"no blueprint named {blueprint!r}; blueprints: {known}")
        shape = _shape_of(world, self.kind, spec)
        x0, y0, x1, y1 = shape_extent(shape, spec.position, spec.heading)
        width, height = world.spec.size
        if x0 < 0 or y0 < 0 or x1 > width or y1 > height:
            raise CommandError(
                f"({spec.position[0]:g}, {spec.position[1]:g}) puts {spec.name} outside the"
                f" world, which is {width:g} by {height:g}"
            )
        refusal = growth_refusal(world.level, with_object(world.level, self.kind, spec, self.index))
        if refusal:
            raise CommandError(refusal)
        return spec

    def describe(self) -> str:
        return f"add {self.spec.get('name', self.kind)}"


@dataclass(frozen=True)
class RemoveObject(Command):
    """Take an object out of the running world and out of the level."""

    name = "remove"
    object: Name

    def apply(self, world: World) -> list[Command]:
        obj = object_of(world, self.object)
        goal = world.level.goal
        if goal is not None and (
            goal.region == self.object or self.object in (goal.vehicles or ())
        ):
            raise CommandError(f"{self.object} is part of the level's goal and stays")
        found = find_object(world.level, self.object)
        assert found is not None  # every placed object is in the level
        kind, spec = found
        index = [o.name for o in getattr(world.level, TABLES[kind])].index(self.object)
        undo: list[Command] = [
            AddObject(kind, spec.model_dump(mode="json", exclude_none=True), index)
        ]
        if obj.moves:
            (x, y), heading = world.pose(self.object)
            v = world.bodies.velocity[obj.body_index]
            undo = [
                AddObject(
                    kind,
                    spec.model_dump(mode="json", exclude_none=True),
                    index,
                    (float(v[0]), float(v[1])),
                    float(world.bodies.angular_velocity[obj.body_index]),
                    (x, y, heading),
                )
            ]
            colour = obj.colour
            if kind == "vehicle" and obj.network_key != obj.blueprint:
                from vehicles.commands.networks import AssignNetwork

                undo.append(AssignNetwork(obj.network_key, obj.network, (self.object,)))
            if colour != _start_colour(world, kind, spec):
                undo.append(SetColour(self.object, colour, live_only=True))
        world.remove_object(self.object)
        return undo

    def describe(self) -> str:
        return f"delete {self.object}"


@dataclass(frozen=True)
class Move(Command):
    """Place a moving object at a world position (world units) and heading (degrees), at
    rest. Before the first step it also moves where the object starts."""

    name = "move"
    object: Name
    position: Vec2
    heading: Number | None = None

    def apply(self, world: World) -> list[Command]:
        obj = object_of(world, self.object, moving=True)
        width, height = world.spec.size
        x, y = self.position
        if not (math.isfinite(x) and math.isfinite(y)):
            raise CommandError("a position needs two finite numbers")
        if self.heading is not None and not math.isfinite(self.heading):
            raise CommandError("a heading is a finite number of degrees")
        if not (0 <= x <= width and 0 <= y <= height):
            raise CommandError(
                f"({x:g}, {y:g}) is outside the world: x 0 to {width:g}, y 0 to {height:g}"
            )
        shape = obj.shape
        heading = self.heading if self.heading is not None else world.pose(self.object)[1]
        x0, y0, x1, y1 = shape_extent(shape, (x, y), heading)
        if x0 < 0 or y0 < 0 or x1 > width or y1 > height:
            raise CommandError(f"{self.object} would stick out of the world there")
        (ox, oy), old_heading = world.pose(self.object)
        world.move(self.object, self.position, self.heading)
        return [Move(self.object, (ox, oy), old_heading)]

    def describe(self) -> str:
        return f"move {self.object}"


@dataclass(frozen=True)
class SetColour(Command):
    """Change a moving object's colour quality (``#rrggbb``), which others' sensors see."""

    name = "colour"
    object: Name
    colour: str
    live_only: Flag = False  # the run alone (undo of a removal), not the level

    def apply(self, world: World) -> list[Command]:
        obj = object_of(world, self.object, moving=True)
        try:
            _Colour(colour=self.colour)
        except ValidationError:
            raise CommandError(
                f"colour {self.colour!r}: use #rrggbb, for example #ff8800"
            ) from None
        old = obj.colour
        world.set_colour(self.object, self.colour, start=not self.live_only)
        return [SetColour(self.object, old, self.live_only)]

    def describe(self) -> str:
        return f"recolour {self.object}"


@dataclass(frozen=True)
class SetBehaviour(Command):
    """Put a moving object under behavioural control or take it off (paper 3): off, it is a
    free body, its sensors still read and its effectors push nothing."""

    name = "behaviour"
    object: Name
    on: Flag

    def apply(self, world: World) -> list[Command]:
        obj = object_of(world, self.object, moving=True)
        old = obj.behaviour
        world.set_behaviour(self.object, self.on)
        return [SetBehaviour(self.object, old)]

    def describe(self) -> str:
        return f"{self.object} behaviour {'on' if self.on else 'off'}"


class _Colour(Spec):
    """A colour quality alone, to check one with the schema's own rule."""

    colour: Colour


def _shape_of(world: World, kind: ObjectKind, spec: Placeable) -> Any:
    if kind == "vehicle":
        return world.level.blueprints[spec.blueprint].shape  # type: ignore[union-attr]
    return spec.shape  # type: ignore[union-attr]


def _start_colour(world: World, kind: ObjectKind, spec: Placeable) -> str:
    colour = spec.colour
    if kind == "vehicle":
        return colour or world.level.blueprints[spec.blueprint].colour  # type: ignore
    return str(colour)


def _refuse_overlap(
    world: World, kind: ObjectKind, spec: Placeable, position: tuple[float, float], heading: float
) -> None:
    """Refuse to place a solid object where it would overlap another solid one."""
    if kind not in SOLID_KINDS:
        return
    probe = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
    probe.position = position
    probe.angle = math.radians(heading)
    shape = make_shape(probe, _shape_of(world, kind, spec))
    for hit in world.space.shape_query(shape):
        other = hit.shape
        if other is None or other.sensor:
            continue
        name = world.name_of_shape(other)
        raise CommandError(f"{spec.name} would overlap {name}; place it in a free spot")
