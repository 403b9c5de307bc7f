"""A vehicle's sensors and effectors in the editor: what their panel says, and the commands
that change them (for every vehicle of the blueprint), checked against a puzzle's rules."""

from __future__ import annotations

from collections.abc import Mapping

from vehicles.commands import Command, CommandError, SetEffector, SetSensor
from vehicles.commands.parts import revalidated
from vehicles.level.constraints import check_part_edit, rules_of
from vehicles.level.schema import EffectorSpec, LevelSpec, SensorSpec
from vehicles.play.params import gathered
from vehicles.play.values import Value

Part = SensorSpec | EffectorSpec


class PartError(Exception):
    """A change of a sensor or an effector is refused; the message says why."""


def describe_part(spec: Part, blueprint: str, level: LevelSpec | None) -> str:
    """What a part's panel says: its name and kind, and what the level's rules (``level``;
    None: no rules) let the player change; a change is for every vehicle of ``blueprint``."""
    noun = "sensor" if isinstance(spec, SensorSpec) else "effector"
    kind = f"{spec.kind} {noun}" if spec.kind != noun else noun
    head = f"{spec.name}: {kind}"
    if level is None or level.constraints is None:
        return f"{head}, for every {blueprint}"
    rules = rules_of(level)
    tunable, movable = spec.name in rules.tunable, spec.name in rules.movable
    if tunable and movable:
        return f"{head}; here you may retune and move it"
    if tunable:
        return f"{head}; here you may retune it, not move it"
    if movable:
        return f"{head}; here you may move it, not retune it"
    return f"{head}; read only in this level"


def part_commands(
    blueprint: str,
    spec: Part,
    changed: Mapping[str, Value],
    level: LevelSpec | None,
) -> list[Command]:
    """The commands that make the changes typed, one per field (a filter's keys gathered).

    Args:
        blueprint: the vehicle's blueprint.
        spec: the sensor or effector now.
        changed: the values typed that differ, by field (``range``, ``filter.colour``).
        level: the level whose rules apply, or None.

    Raises:
        PartError: the changed part is not valid, or the level's rules refuse it.
    """
    fields = gathered(changed, spec.model_dump(mode="json"))
    try:
        new = revalidated(spec, fields)
    except CommandError as exc:
        raise PartError(exc.reason) from None
    if level is not None:
        problems = check_part_edit(level, blueprint, spec, new)
        if problems:
            raise PartError(problems[0].message)
    make = SetSensor if isinstance(spec, SensorSpec) else SetEffector
    return [make(blueprint, spec.name, field, value) for field, value in fields.items()]
