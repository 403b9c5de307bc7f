"""What a sweep varies: a path into a level's data and the TOML values it takes.

A path is written with dots and names one value of the level:

- ``world.FIELD``: a key of the ``[world]`` table (``world.time_step``);
- ``BLUEPRINT.NODE.PARAM``: a parameter of the node of that id in the blueprint's network
  (``seeker.avoid.range``); vehicles of the blueprint with a private network that has a node of
  that id get the value too;
- ``BLUEPRINT.PART.FIELD``: a field of the sensor or effector of that name
  (``seeker.left_range.range``).

Further dotted keys reach into tables (``seeker.left_blue.filter.tolerance``). ``world`` is
always the world table, never a blueprint. Node ids, sensor and effector names share one
namespace per blueprint (:mod:`vehicles.network.model`), so the middle name is never ambiguous.

Each value is a TOML value (``0.5``, ``[0, 25]``, ``"average"``, ``true``), read with tomllib.
A value is written back, in results and plots, as its JSON text, which is also valid TOML for
numbers, lists, strings and booleans: ``[0, 25]``.
"""

from __future__ import annotations

import json
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from vehicles.level.schema import EffectorSpec, SensorSpec, WorldSpec
from vehicles.network.registry import NodeType

VALUE_SEPARATOR = ";"
WORLD = "world"


@dataclass(frozen=True)
class Vary:
    """One ``--vary PATH=V1;V2;...``: the path's parts and the values, in the order given."""

    path: str
    values: tuple[Any, ...]

    @property
    def texts(self) -> tuple[str, ...]:
        return tuple(value_text(v) for v in self.values)


class PathError(ValueError):
    """A path that names nothing in the level, or a ``--vary`` that cannot be read."""


def value_text(value: Any) -> str:
    """A value as one short line of TOML (its JSON text): ``[0, 25]``, ``0.5``, ``"x"``."""
    return json.dumps(value, separators=(", ", ": "))


def parse_vary(text: str) -> Vary:
    """Read ``PATH=V1;V2;...``; each value is a TOML value.

    Raises:
        PathError: no ``=``, an empty path or value, or a value that is not TOML.
    """
    path, equals, rest = text.partition("=")
    path = path.strip()
    if not equals or not path or not rest.strip():
        raise PathError(f"expected PATH=V1;V2;..., got {text!r}")
    if any(not part for part in path.split(".")):
        raise PathError(f"{path!r}: expected names joined by dots")
    values = []
    for raw in rest.split(VALUE_SEPARATOR):
        raw = raw.strip()
        if not raw:
            raise PathError(f"{path}: an empty value in {rest!r}")
        try:
            values.append(tomllib.loads(f"v = {raw}")["v"])
        except tomllib.TOMLDecodeError as exc:
            raise PathError(f"{path}: {raw!r} is not a TOML value ({exc})") from None
    return Vary(path, tuple(values))


def _fields(model: Any) -> set[str]:
    return {info.alias or name for name, info in model.model_fields.items()}


def assign(data: dict[str, Any], path: str, value: Any, registry: Mapping[str, NodeType]) -> None:
    """Set ``value`` at ``path`` in a level's data (the dict a level file reads as), in place.

    The value is not validated here: validate the data as a level afterwards.

    Raises:
        PathError: the path names no world key, blueprint, node, sensor, effector or field.
    """
    parts = path.split(".")
    if parts[0] == WORLD:
        if len(parts) < 2 or parts[1] not in _fields(WorldSpec):
            known = ", ".join(sorted(_fields(WorldSpec)))
            raise PathError(f"{path}: world has no key {'.'.join(parts[1:])!r} (keys: {known})")
        _set_in(data["world"], parts[1:], value, path)
        return
    blueprints = data.get("blueprints", {})
    if parts[0] not in blueprints:
        known = ", ".join(sorted(blueprints)) or "none"
        raise PathError(f"{path}: no blueprint {parts[0]!r} and not world (blueprints: {known})")
    if len(parts) < 3:
        raise PathError(f"{path}: expected BLUEPRINT.NODE.PARAM or BLUEPRINT.PART.FIELD")
    if not _assign_part(blueprints[parts[0]], parts, value, path):
        _assign_node(data, parts, value, path, registry)


def _assign_part(blueprint: dict[str, Any], parts: list[str], value: Any, path: str) -> bool:
    """Set a sensor's or effector's field; False when the blueprint has no part of that name."""
    target, field = parts[1], parts[2]
    for table, model in (("sensors", SensorSpec), ("effectors", EffectorSpec)):
        for part in blueprint.get(table, []):
            if part["name"] == target:
                fields = _fields(model) - {"name"}  # the network refers to the name
                if field not in fields:
                    known = ", ".join(sorted(fields))
                    raise PathError(
                        f"{path}: {table[:-1]} {target} has no field {field!r} (fields: {known})"
                    )
                _set_in(part, parts[2:], value, path)
                return True
    return False


def _assign_node(
    data: dict[str, Any],
    parts: list[str],
    value: Any,
    path: str,
    registry: Mapping[str, NodeType],
) -> None:
    """Set a node's parameter in the blueprint's network and its vehicles' private copies."""
    name, target, field = parts[0], parts[1], parts[2]
    blueprint = data["blueprints"][name]
    nodes = blueprint.get("network", {}).get("nodes", [])
    matches = [n for n in nodes if n["id"] == target]
    if not matches:
        names = [n["id"] for n in nodes] + [
            p["name"] for t in ("sensors", "effectors") for p in blueprint.get(t, [])
        ]
        raise PathError(
            f"{path}: blueprint {name} has no node, sensor or effector {target!r}"
            f" (it has: {', '.join(names) or 'none'})"
        )
    node_type = registry.get(matches[0]["type"])
    if node_type is not None and field not in _fields(node_type.Params):
        known = ", ".join(sorted(_fields(node_type.Params))) or "none"
        raise PathError(
            f"{path}: node {target} (type {matches[0]['type']}) has no parameter {field!r}"
            f" (parameters: {known})"
        )
    _set_in(matches[0], parts[2:], value, path)
    for vehicle in data.get("vehicles", []):
        private = vehicle.get("network")
        if vehicle.get("blueprint") == name and private is not None:
            for node in private.get("nodes", []):
                if node["id"] == target:
                    _set_in(node, parts[2:], value, path)


def _set_in(table: dict[str, Any], keys: list[str], value: Any, path: str) -> None:
    for key in keys[:-1]:
        inner = table.get(key)
        if not isinstance(inner, dict):
            raise PathError(f"{path}: there is no table {key!r} to set {keys[-1]!r} in")
        table = inner
    table[keys[-1]] = value
