"""A puzzle's rules: what the player may put in a network and which parts they may change.

A level's ``[constraints]`` table (:class:`~vehicles.level.schema.ConstraintSpec`) names the
blueprint the player wires and its limits. :func:`check_network` tells whether a network keeps
them and :func:`check_part_edit` whether a changed sensor or effector does; both are pure and
return every broken rule as a :class:`~vehicles.errors.Problem` whose path lies inside the
network (or part) and whose message is the reason to show the player. The editor calls them
to refuse an edit; ``run --solution`` calls :func:`check_network` on a solution file.
:func:`check_constraints` checks the table itself when a level is loaded.
"""

from __future__ import annotations

from collections.abc import Mapping

from vehicles.errors import PathPart, Problem
from vehicles.level.schema import ConstraintSpec, EffectorSpec, LevelSpec, SensorSpec
from vehicles.network.model import Connection, Network, split_port
from vehicles.network.registry import NodeType

#: Fields of a sensor or an effector that place it on the body; the rest tune it.
PLACEMENT_FIELDS = {"sensors": ("position", "orientation"), "effectors": ("position", "direction")}

NO_CONSTRAINTS = ConstraintSpec()


def parts_used(network: Network) -> int:
    """The parts a network spends against a budget: its nodes plus its connections."""
    return len(network.nodes) + len(network.connections)


def count(number: int, noun: str) -> str:
    """``3 parts``, ``1 part``."""
    return f"{number} {noun}" if number == 1 else f"{number} {noun}s"


def rules_of(level: LevelSpec) -> ConstraintSpec:
    """The level's constraints, or none (everything allowed) when it has no table."""
    return level.constraints or NO_CONSTRAINTS


def wired_blueprint(level: LevelSpec) -> str | None:
    """The blueprint the player wires: the one the constraints name, else the only one.

    Returns None when the level has no blueprint, or several and the constraints name none.
    """
    named = rules_of(level).blueprint
    if named is not None:
        return named
    if len(level.blueprints) == 1:
        return next(iter(level.blueprints))
    return None


def check_network(level: LevelSpec, blueprint: str, network: Network) -> list[Problem]:
    """Every rule of the level the network breaks, as the network of ``blueprint``.

    Args:
        level: a validated level.
        blueprint: the blueprint the network is for.
        network: the network to check (its ports are checked elsewhere, against the blueprint).

    Returns:
        Problems with paths inside the network (``nodes[2].type``; the empty path for the
        budget), each message the reason the network is refused; empty when it is allowed.
    """
    rules = rules_of(level)
    problems: list[Problem] = []
    wired = wired_blueprint(level)
    if level.constraints is not None and wired is not None and blueprint != wired:
        problems.append(
            Problem((), f"only blueprint {wired!r} may be rewired in this level, not {blueprint!r}")
        )
    start = level.blueprints[wired].network if wired is not None else Network()
    given = {(n.id, n.type) for n in start.nodes}  # the level's own nodes are always allowed
    if rules.node_types is not None:
        allowed = ", ".join(rules.node_types) or "none"
        for i, node in enumerate(network.nodes):
            if node.type not in rules.node_types and (node.id, node.type) not in given:
                problems.append(
                    Problem(
                        ("nodes", i, "type"),
                        f"node type {node.type!r} is not allowed in this level; allowed: {allowed}",
                    )
                )
    problems += _check_fixed(rules, start, network)
    used = parts_used(network)
    if rules.parts is not None and used > rules.parts:
        problems.append(
            Problem(
                (),
                f"{count(used, 'part')} ({count(len(network.nodes), 'node')} +"
                f" {count(len(network.connections), 'connection')}) is over the level's budget"
                f" of {rules.parts}",
            )
        )
    return problems


def _check_fixed(rules: ConstraintSpec, start: Network, network: Network) -> list[Problem]:
    """Fixed nodes stay as the starting network has them: type, parameters and inputs."""
    problems = []
    ids = [n.id for n in network.nodes]
    for node_id in rules.fixed:
        try:
            given = start.node(node_id)
        except KeyError:
            continue  # check_constraints reports a fixed id the start lacks
        if node_id not in ids:
            problems.append(Problem(("nodes",), f"the node {node_id!r} is fixed; keep it"))
            continue
        if network.node(node_id).model_copy(update={"at": given.at}) != given:
            problems.append(
                Problem(
                    ("nodes", ids.index(node_id)),
                    f"the node {node_id!r} is fixed; its type and parameters cannot change",
                )
            )
        for wire in start.connections:
            if split_port(wire.target)[0] == node_id and not _has_wire(network, wire):
                problems.append(
                    Problem(
                        ("connections",),
                        f"the fixed node {node_id!r} keeps its input {wire.source} ->"
                        f" {wire.target}",
                    )
                )
    return problems


def _has_wire(network: Network, wire: Connection) -> bool:
    return any(
        (c.source, c.target, c.scale, c.offset)
        == (wire.source, wire.target, wire.scale, wire.offset)
        for c in network.connections
    )


def check_part_edit(
    level: LevelSpec,
    blueprint: str,
    old: SensorSpec | EffectorSpec,
    new: SensorSpec | EffectorSpec,
) -> list[Problem]:
    """Every rule of the level broken by changing a sensor or effector from ``old`` to ``new``.

    Moving (position, orientation or direction) needs the part in ``constraints.movable``;
    changing anything else needs it in ``constraints.tunable``; its name never changes. A level
    without constraints allows every change.

    Returns:
        Problems with the path of the changed field (``range``), each with the reason.
    """
    if level.constraints is None:
        return []
    rules = level.constraints
    table = "sensors" if isinstance(old, SensorSpec) else "effectors"
    placement = PLACEMENT_FIELDS[table]
    kind = table[:-1]
    problems = []
    wired = wired_blueprint(level)
    if blueprint != wired:
        return [Problem((), f"the parts of blueprint {blueprint!r} are fixed in this level")]
    for field in type(old).model_fields:
        if getattr(old, field) == getattr(new, field):
            continue
        if field == "name":
            problems.append(Problem(("name",), f"a {kind}'s name cannot change"))
        elif field in placement and old.name not in rules.movable:
            problems.append(Problem((field,), f"the {kind} {old.name!r} may not be moved here"))
        elif field not in placement and old.name not in rules.tunable:
            problems.append(Problem((field,), f"the {kind} {old.name!r} may not be retuned here"))
    return problems


def check_constraints(level: LevelSpec, registry: Mapping[str, NodeType]) -> list[Problem]:
    """Problems of a level's constraints table itself (names it refers to, its own start)."""
    rules = level.constraints
    if rules is None:
        return []
    path: tuple[PathPart, ...] = ("constraints",)
    if rules.blueprint is not None and rules.blueprint not in level.blueprints:
        known = ", ".join(sorted(level.blueprints)) or "none"
        return [
            Problem(
                (*path, "blueprint"), f"no blueprint named {rules.blueprint!r}; blueprints: {known}"
            )
        ]
    wired = wired_blueprint(level)
    if wired is None:
        known = ", ".join(sorted(level.blueprints)) or "none"
        return [
            Problem(
                (*path, "blueprint"),
                f"expected the name of the blueprint the player wires; blueprints: {known}",
            )
        ]
    problems: list[Problem] = []
    for i, name in enumerate(rules.node_types or ()):
        if name not in registry:
            problems.append(
                Problem(
                    (*path, "node_types", i),
                    f"unknown node type {name!r}; known: {', '.join(sorted(registry))}",
                )
            )
    own = level.blueprints[wired]
    start_ids = {n.id for n in own.network.nodes}
    for i, node_id in enumerate(rules.fixed):
        if node_id not in start_ids:
            problems.append(
                Problem(
                    (*path, "fixed", i),
                    f"the starting network of {wired!r} has no node {node_id!r}",
                )
            )
    parts = {s.name for s in own.sensors} | {e.name for e in own.effectors}
    for key in ("movable", "tunable"):
        for i, name in enumerate(getattr(rules, key)):
            if name not in parts:
                problems.append(
                    Problem(
                        (*path, key, i),
                        f"blueprint {wired!r} has no sensor or effector named {name!r}",
                    )
                )
    start = ("blueprints", wired, "network")
    problems += [
        Problem((*start, *p.path), f"the starting network breaks the level's rules: {p.message}")
        for p in check_network(level, wired, own.network)
    ]
    return problems
