"""A solution: a network file applied to a level's vehicles before a sweep varies anything.

``run --solution`` (the campaign work) does the same for one run; the two are to share one
function, and :func:`apply_solution` is written to be that function: it takes a loaded level
and a network and returns the level that the vehicles would drive with it.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from vehicles.errors import InputError, Problem
from vehicles.level.io import level_from_data
from vehicles.level.schema import LevelSpec
from vehicles.network.files import load_network
from vehicles.network.model import Network
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import NodeType


def solution_blueprints(level: LevelSpec) -> list[str]:
    """The blueprints a solution rewires: those of the level's vehicles, in first-use order."""
    return list(dict.fromkeys(v.blueprint for v in level.vehicles))


def apply_solution(
    level: LevelSpec,
    network: Network,
    source: str = "<solution>",
    registry: Mapping[str, NodeType] = NODE_TYPES,
) -> LevelSpec:
    """The level with ``network`` driving every vehicle.

    Each blueprint used by a vehicle gets the network, and its vehicles drop any private copy,
    so that all of them drive with the solution. The result is validated as a level.

    Args:
        level: a validated level.
        network: the solution's network.
        source: names the solution in errors.
        registry: node types by name.

    Raises:
        InputError: the level has no vehicle, or the network does not fit a blueprint (its
            sensors and effectors) or breaks another rule of the level; the problems' paths are
            those of the level's keys.
    """
    targets = solution_blueprints(level)
    if not targets:
        raise InputError(source, [Problem((), "the level has no vehicle to apply it to")])
    data = level.model_dump(mode="json", by_alias=True, exclude_none=True)
    wiring = network.model_dump(mode="json", by_alias=True, exclude_none=True)
    for name in targets:
        data["blueprints"][name]["network"] = wiring
    for vehicle in data["vehicles"]:
        if vehicle["blueprint"] in targets:
            vehicle.pop("network", None)
    return level_from_data(data, source, registry)


def load_solution(
    path: str | Path, level: LevelSpec, registry: Mapping[str, NodeType] = NODE_TYPES
) -> LevelSpec:
    """Read a network file (``vehicles-network``) and apply it with :func:`apply_solution`.

    Raises:
        InputError: the file cannot be read, or does not fit the level.
    """
    targets = solution_blueprints(level)
    if not targets:
        raise InputError(str(path), [Problem((), "the level has no vehicle to apply it to")])
    first = level.blueprints[targets[0]]
    network = load_network(
        path,
        [s.name for s in first.sensors],
        [e.name for e in first.effectors],
        registry,
    )
    return apply_solution(level, network, str(path), registry)
