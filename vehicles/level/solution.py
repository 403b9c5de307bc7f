"""A solution: a network for the level's wired blueprint, read, checked and applied by one rule.

``run --solution``, ``sweep --solution``, the campaign's reference solutions, the window's
puzzles and the audit all use this module, so the same file gives the same run everywhere:

- The network is for the level's *wired blueprint* (:func:`~vehicles.level.constraints.
  wired_blueprint`: the one the constraints name, else the level's only blueprint). A level
  with several blueprints and none named takes no solution.
- It replaces that blueprint's network: every vehicle of the blueprint drives it, but one the
  level gives a network of its own (a fork) keeps that one (a level's decoy, say).
- When the level has constraints, the network must keep them, as a finished network
  (:func:`~vehicles.level.constraints.check_finished`: what the editor refuses, and what a
  count needs); a broken rule is refused with its reason.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from vehicles.errors import InputError, Problem
from vehicles.level.constraints import check_finished, parts_used, wired_blueprint
from vehicles.level.schema import LevelSpec
from vehicles.network.files import load_network
from vehicles.network.model import Network
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.ports import PortMap
from vehicles.network.registry import NodeType
from vehicles.world.world import World


def solution_blueprint(level: LevelSpec, source: str = "<solution>") -> str:
    """The blueprint a solution rewires (the module's rule).

    Raises:
        InputError: naming ``source``: the level names no single blueprint to wire.
    """
    blueprint = wired_blueprint(level)
    if blueprint is None:
        known = ", ".join(sorted(level.blueprints)) or "none"
        raise InputError(
            source,
            [Problem((), f"the level does not say which blueprint it wires; blueprints: {known}")],
        )
    return blueprint


def check_solution(
    level: LevelSpec,
    network: Network,
    source: str = "<solution>",
    registry: Mapping[str, NodeType] = NODE_TYPES,
) -> None:
    """Check a network as the level's solution: it fits the wired blueprint's sensors and
    effectors, and keeps the level's rules.

    Raises:
        InputError: naming ``source`` and the path inside the network of each problem.
    """
    blueprint = solution_blueprint(level, source)
    own = level.blueprints[blueprint]
    sensors, effectors = [s.name for s in own.sensors], [e.name for e in own.effectors]
    problems = PortMap(network, sensors, effectors, registry).problems
    problems = problems or check_finished(level, blueprint, network)
    if problems:
        raise InputError(source, problems)


def load_solution(
    level: LevelSpec, path: str | Path, registry: Mapping[str, NodeType] = NODE_TYPES
) -> Network:
    """Read a network file as the level's solution and check it (:func:`check_solution`).

    Raises:
        InputError: naming the file: unreadable, not a network for the wired blueprint, or
            breaking a rule of the level.
    """
    blueprint = solution_blueprint(level, str(path))
    own = level.blueprints[blueprint]
    network = load_network(
        path, [s.name for s in own.sensors], [e.name for e in own.effectors], registry
    )
    check_solution(level, network, str(path), registry)
    return network


def apply_solution(level: LevelSpec, network: Network) -> LevelSpec:
    """The level with ``network`` as the wired blueprint's network (the level itself is
    unchanged). The network must have passed :func:`check_solution`."""
    blueprint = solution_blueprint(level)
    own = level.blueprints[blueprint].model_copy(update={"network": network})
    return level.model_copy(update={"blueprints": {**level.blueprints, blueprint: own}})


def starting_network(level: LevelSpec) -> Network:
    """The network the player starts from: the wired blueprint's network in the level."""
    return level.blueprints[solution_blueprint(level)].network


def solution_of(world: World) -> Network | None:
    """The player's network as the world runs it now: the network of the first vehicle of
    the wired blueprint; None when the level wires no blueprint or none of its vehicles is
    left."""
    wired = wired_blueprint(world.level)
    if wired is None:
        return None
    for obj in world.objects:
        if obj.blueprint == wired and obj.has_network:
            return world.network_of(obj.name)
    return None


def parts_of(world: World) -> int | None:
    """The parts (nodes plus connections) of :func:`solution_of`; None without one."""
    network = solution_of(world)
    return None if network is None else parts_used(network)
