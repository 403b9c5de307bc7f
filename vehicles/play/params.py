"""The fields the editor's panel edits (no pygame): a node's parameters, a wire's scale and
offset, a sensor's or an effector's tuning and placement.

Each :class:`Field` shows its value with :func:`~vehicles.play.values.show_value` and reads
the player's text with :func:`~vehicles.play.values.parse_value`, its kind taken from the
value, or from the schema when the value is None (an optional field, shown blank). A quality
sensor's filter is a table of its own; its keys are fields ``filter.colour``, ``filter.tag``,
``filter.value`` and ``filter.tolerance``, gathered back into one change of ``filter``.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel

from vehicles.level.schema import EffectorSpec, QualityFilter, SensorSpec
from vehicles.network.model import Connection
from vehicles.network.registry import NodeType
from vehicles.play.values import Value, example_for, optional_in, parse_value, show_value

NESTED = "."  # between a table's name and its key: filter.colour
#: Keys a part's panel does not offer: its name and kind are what it is (the description
#: says them), the filter is offered key by key.
PART_FIXED = ("name", "kind", "filter")
#: Keys a kind of part refuses (see the laws in vehicles/level/schema.py): not offered.
NOT_FOR_KIND: dict[str, tuple[str, ...]] = {
    "distance": ("falloff",),
    "motor": ("colours",),
}


@dataclass(frozen=True)
class Field:
    """One value the player can type.

    Attributes:
        name: its key (``range``, ``filter.colour``).
        value: its value now, as a file writes it (lists for tuples).
        optional: the schema allows it to be left out: blank reads as None.
        example: a value of its kind, for reading it while its value is None.
        bounds: the lower and upper bounds of a number that has both (a slider), or None.
    """

    name: str
    value: Value
    optional: bool = False
    example: Value = None
    bounds: tuple[float, float] | None = None

    @property
    def label(self) -> str:
        """The field's name as the panel writes it (``filter colour``)."""
        return self.name.replace(NESTED, " ")

    @property
    def text(self) -> str:
        """What the field shows."""
        return show_value(self.value)

    @property
    def whole(self) -> bool:
        """Whether it holds a whole number."""
        return isinstance(self.value, int) and not isinstance(self.value, bool)

    def read(self, text: str) -> Value:
        """The value typed, or ValueError naming the field and the reason."""
        try:
            return parse_value(text, self.value, optional=self.optional, example=self.example)
        except ValueError as exc:
            raise ValueError(f"{self.name}: {exc}") from None


def fields_of(
    model: type[BaseModel],
    values: Mapping[str, Any],
    prefix: str = "",
    skip: Collection[str] = (),
) -> list[Field]:
    """A field for each key of ``values`` (a model dumped as JSON), in order, with what the
    model's schema says of it."""
    properties = model.model_json_schema().get("properties", {})
    fields = []
    for name, value in values.items():
        if name in skip:
            continue
        info = properties.get(name, {})
        fields.append(
            Field(
                prefix + name,
                value,
                optional=optional_in(info),
                example=example_for(info),
                bounds=_bounds(info) if _is_number(value) else None,
            )
        )
    return fields


def node_fields(node_type: NodeType, params: Mapping[str, Any]) -> list[Field]:
    """The fields of a node's parameters (every one, defaults filled in)."""
    current = node_type.parse(params).model_dump(mode="json")
    return fields_of(node_type.Params, current)


def wire_fields(wire: Connection) -> list[Field]:
    """A wire's scale and offset."""
    return [Field("scale", wire.scale), Field("offset", wire.offset)]


def part_fields(spec: SensorSpec | EffectorSpec) -> list[Field]:
    """The fields of a sensor or an effector its kind takes, its filter's keys last."""
    data = spec.model_dump(mode="json")
    skip = (*PART_FIXED, *NOT_FOR_KIND.get(spec.kind, ()))
    fields = fields_of(type(spec), data, skip=skip)
    if isinstance(data.get("filter"), dict):
        fields += fields_of(QualityFilter, data["filter"], prefix="filter" + NESTED)
    return fields


def changes(fields: list[Field], texts: Mapping[str, str]) -> dict[str, Value]:
    """The values typed that differ from the fields' values, by name.

    Raises:
        ValueError: a text does not read as its field's kind (the field named).
    """
    changed = {}
    for field in fields:
        value = field.read(texts[field.name])
        if value != field.value:
            changed[field.name] = value
    return changed


def gathered(changed: Mapping[str, Value], current: Mapping[str, Any]) -> dict[str, Value]:
    """Changes to keys of nested tables (``filter.colour``) as one change of each table,
    its other keys as they are in ``current`` (a part dumped as JSON)."""
    out: dict[str, Value] = {}
    for name, value in changed.items():
        table, nested, key = name.partition(NESTED)
        if not nested:
            out[name] = value
            continue
        merged = out.setdefault(table, dict(current.get(table) or {}))
        merged[key] = value
    return out


def _is_number(value: Value) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _bounds(info: Mapping[str, Any]) -> tuple[float, float] | None:
    """Both bounds of a number's schema, or None when it lacks one."""
    low = info.get("minimum", info.get("exclusiveMinimum"))
    high = info.get("maximum", info.get("exclusiveMaximum"))
    if low is None or high is None:
        return None
    return float(low), float(high)
