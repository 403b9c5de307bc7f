"""Commands on a blueprint's sensors and effectors, and on the world's clock."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from pydantic import ValidationError

from vehicles.commands.base import Command, CommandError, reasons
from vehicles.errors import InputError
from vehicles.level.budget import growth_refusal
from vehicles.network.registry import problems_from_validation
from vehicles.schema_types import Name, Number, PositiveInt

if TYPE_CHECKING:
    from vehicles.world.world import World


def revalidated(spec: Any, changes: dict[str, Any]) -> Any:
    """A copy of a spec with changes, validated as if read from a file."""
    data = spec.model_dump(mode="json", by_alias=True, exclude_none=True)
    data.update(changes)
    try:
        return type(spec).model_validate(data)
    except ValidationError as exc:
        raise CommandError(reasons(problems_from_validation(exc))) from None


def _part(world: World, blueprint: str, table: str, part: str) -> tuple[int, Any]:
    spec = world.level.blueprints.get(blueprint)
    if spec is None:
        raise CommandError(f"there is no blueprint named {blueprint!r}")
    names = [p.name for p in getattr(spec, table)]
    if part not in names:
        kind = table[:-1]
        raise CommandError(f"{blueprint} has no {kind} named {part!r}")
    index = names.index(part)
    return index, getattr(spec, table)[index]


def _set_field(world: World, blueprint: str, table: str, part: str, field: str, value: Any) -> Any:
    """Change one field of a blueprint's sensor or effector; returns its value before."""
    index, old = _part(world, blueprint, table, part)
    data = old.model_dump(mode="json", by_alias=True)
    if field not in data:
        raise CommandError(f"{old.name} has no field {field!r}")
    new = revalidated(old, {field: value})
    if table == "sensors":  # what a sensor reaches is part of the work per step
        spec = world.level.blueprints[blueprint]
        sensors = list(spec.sensors)
        sensors[index] = new
        changed = {blueprint: spec.model_copy(update={"sensors": tuple(sensors)})}
        after = world.level.model_copy(update={"blueprints": {**world.level.blueprints, **changed}})
        refusal = growth_refusal(world.level, after)
        if refusal:
            raise CommandError(refusal)
    replace = world.replace_sensor if table == "sensors" else world.replace_effector
    replace(blueprint, index, new)
    return data[field]


@dataclass(frozen=True)
class SetSensor(Command):
    """Change one field of a blueprint's sensor, for every vehicle of that blueprint."""

    name = "sensor"
    blueprint: Name
    sensor: Name
    field: Name
    value: Any

    def apply(self, world: World) -> list[Command]:
        before = _set_field(world, self.blueprint, "sensors", self.sensor, self.field, self.value)
        return [SetSensor(self.blueprint, self.sensor, self.field, before)]

    def describe(self) -> str:
        return f"{self.blueprint} {self.sensor} {self.field}"


@dataclass(frozen=True)
class SetEffector(Command):
    """Change one field of a blueprint's effector, for every vehicle of that blueprint."""

    name = "effector"
    blueprint: Name
    effector: Name
    field: Name
    value: Any

    def apply(self, world: World) -> list[Command]:
        before = _set_field(
            world, self.blueprint, "effectors", self.effector, self.field, self.value
        )
        return [SetEffector(self.blueprint, self.effector, self.field, before)]

    def describe(self) -> str:
        return f"{self.blueprint} {self.effector} {self.field}"


@dataclass(frozen=True)
class Retime(Command):
    """Change the motion time step (seconds), the network ticks per motion step and/or the
    largest number of pulses per network tick."""

    name = "clock"
    time_step: Number | None = None
    ticks_per_step: PositiveInt | None = None
    max_pulses: PositiveInt | None = None

    def apply(self, world: World) -> list[Command]:
        spec = world.spec
        undo = Retime(
            spec.time_step if self.time_step is not None else None,
            spec.ticks_per_step if self.ticks_per_step is not None else None,
            spec.max_pulses if self.max_pulses is not None else None,
        )
        try:
            world.retime(self.time_step, self.ticks_per_step, self.max_pulses)
        except InputError as exc:
            raise CommandError(reasons(exc.problems)) from None
        return [undo]

    def describe(self) -> str:
        return "clock"
