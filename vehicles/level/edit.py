"""The level as the player has edited it: pure functions from a level and a change to a level.

A running world keeps the level it would start from again (``World.level``): every command
changes it alongside the live state, so Reset restarts from the player's work and saving writes
that start state, never the positions of the moment. None of these functions validate; the
commands check a change before they make it.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal

from pydantic import BaseModel

from vehicles.level.schema import (
    ForkSpec,
    LevelSpec,
    ObstacleSpec,
    PropSpec,
    RegionSpec,
    VehicleSpec,
)
from vehicles.network.model import Network

ObjectKind = Literal["obstacle", "prop", "region", "vehicle"]
TABLES: dict[ObjectKind, str] = {
    "obstacle": "obstacles",
    "prop": "props",
    "region": "regions",
    "vehicle": "vehicles",
}
SPEC_TYPES: dict[ObjectKind, type[BaseModel]] = {
    "obstacle": ObstacleSpec,
    "prop": PropSpec,
    "region": RegionSpec,
    "vehicle": VehicleSpec,
}
Placeable = ObstacleSpec | PropSpec | RegionSpec | VehicleSpec


def find_object(level: LevelSpec, name: str) -> tuple[ObjectKind, Placeable] | None:
    """The kind and spec of the placed object called ``name``, if the level has one."""
    for kind, table in TABLES.items():
        for spec in getattr(level, table):
            if spec.name == name:
                return kind, spec
    return None


def with_object(
    level: LevelSpec, kind: ObjectKind, spec: Placeable, index: int | None = None
) -> LevelSpec:
    """The level with one more object, at ``index`` in its table (default: last)."""
    table = list(getattr(level, TABLES[kind]))
    table.insert(len(table) if index is None else index, spec)
    return level.model_copy(update={TABLES[kind]: tuple(table)})


def without_object(level: LevelSpec, name: str) -> LevelSpec:
    """The level without the placed object ``name`` (and without a fork only it used)."""
    found = find_object(level, name)
    if found is None:
        return level
    table = TABLES[found[0]]
    kept = tuple(o for o in getattr(level, table) if o.name != name)
    return level.model_copy(update={table: kept})


def with_changed_object(level: LevelSpec, name: str, **changes: Any) -> LevelSpec:
    """The level with fields of the placed object ``name`` changed (not validated)."""
    found = find_object(level, name)
    if found is None:
        return level
    table = TABLES[found[0]]
    specs = tuple(
        o.model_copy(update=changes) if o.name == name else o for o in getattr(level, table)
    )
    return level.model_copy(update={table: specs})


def with_networks(
    level: LevelSpec,
    networks: Mapping[str, Network],
    forks: Mapping[str, str],
    moved: Mapping[str, str] | None = None,
) -> LevelSpec:
    """The level with the networks the world runs written back.

    Args:
        level: the level.
        networks: every network by key (blueprint names, fork names, ``prop:NAME``).
        forks: the blueprint of every fork in use, by fork name.
        moved: vehicles whose network key changed, with their new key (default: every
            vehicle is looked at, and the keys are its fork or blueprint as the level says).
    """
    blueprints = {
        name: bp.model_copy(update={"network": networks[name]})
        if networks.get(name, bp.network) is not bp.network
        else bp
        for name, bp in level.blueprints.items()
    }
    vehicles = level.vehicles
    if moved:
        changed = []
        for v in vehicles:
            key = moved.get(v.name)
            if key is not None:
                fork = None if key == v.blueprint else key
                v = v.model_copy(update={"fork": fork, "network": None})
            changed.append(v)
        vehicles = tuple(changed)
    update: dict[str, Any] = {
        "blueprints": blueprints,
        "vehicles": vehicles,
        "forks": {
            name: ForkSpec(blueprint=blueprint, network=networks[name])
            for name, blueprint in forks.items()
        },
    }
    props = level.props
    if any(networks.get(f"prop:{p.name}", p.network) is not p.network for p in props):
        update["props"] = tuple(
            p.model_copy(update={"network": networks.get(f"prop:{p.name}", p.network)})
            for p in props
        )
    return level.model_copy(update=update)


def with_own_networks_as_forks(level: LevelSpec) -> LevelSpec:
    """Older files give a vehicle a network of its own (``network`` in its table); the level
    reader turns each into a fork named after the vehicle, the form every other part of the
    game reads. A level without such vehicles is returned as it is."""
    own = [v for v in level.vehicles if v.network is not None]
    if not own:
        return level
    forks = dict(level.forks)
    forks.update({v.name: ForkSpec(blueprint=v.blueprint, network=v.network) for v in own})
    vehicles = tuple(
        v.model_copy(update={"fork": v.name, "network": None}) if v.network is not None else v
        for v in level.vehicles
    )
    return level.model_copy(update={"vehicles": vehicles, "forks": forks})
