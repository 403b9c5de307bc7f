"""A puzzle's rules: what the player may put in a network and which parts they may change.

A level's ``[constraints]`` table (:class:`~vehicles.level.schema.ConstraintSpec`) names the
blueprint the player wires and its limits. :func:`check_network` tells whether a network keeps
the rules every edit must keep (node types, the parts budget, kept nodes, wire bounds, the
most nodes of a type); :func:`check_requirements` whether a finished network has what the
level needs (the fewest nodes of a type), which a network being built may still lack;
:func:`check_finished` is both, for a network offered as a solution; :func:`check_part_edit`
tells whether a changed sensor or effector keeps the rules. All are pure and return every
broken rule as a :class:`~vehicles.errors.Problem` whose path lies inside the network (or part)
and whose message is the reason to show the player. The editor calls :func:`check_network` to
refuse an edit; ``run --solution`` checks a solution file. :func:`check_constraints` checks the
table itself when a level is loaded.
"""

from __future__ import annotations

from collections.abc import Mapping

from vehicles.errors import PathPart, Problem
from vehicles.level.bounds import PLAIN_WIRE, check_counts, check_wires
from vehicles.level.bounds import check_requirements as _requirements
from vehicles.level.kept import check_kept
from vehicles.level.schema import ConstraintSpec, EffectorSpec, LevelSpec, SensorSpec
from vehicles.level.wording import count
from vehicles.network.model import Network
from vehicles.network.registry import NodeType

#: Fields of a sensor or an effector that place it on the body; the rest tune it.
PLACEMENT_FIELDS = {"sensors": ("position", "orientation"), "effectors": ("position", "direction")}

NO_CONSTRAINTS = ConstraintSpec()


#: What of a sensor or an effector a level can keep (``keep``): its wires, exactly as given.
PART_WIRING = {"sensor": "outputs", "effector": "inputs"}


def parts_used(network: Network) -> int:
    """The parts a network spends against a budget: its nodes plus its connections."""
    return len(network.nodes) + len(network.connections)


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
    problems += check_kept(rules, start, network)
    problems += check_wires(rules, start, network)
    problems += check_counts(rules, network)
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


def check_requirements(level: LevelSpec, network: Network) -> list[Problem]:
    """Every node type the level needs more of in a finished network (``at_least``).

    A network being built may lack them, so the editor does not refuse an edit for these; a
    solution must have them (:func:`check_finished`)."""
    return _requirements(rules_of(level), network)


def check_finished(level: LevelSpec, blueprint: str, network: Network) -> list[Problem]:
    """Every rule a network offered as finished (a solution) breaks: :func:`check_network`
    and :func:`check_requirements`."""
    return check_network(level, blueprint, network) + check_requirements(level, network)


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
    sensors = {s.name for s in own.sensors}
    effectors = {e.name for e in own.effectors}
    for node_id, aspects in (rules.keep or {}).items():
        if node_id in start_ids:
            continue
        wiring = PART_WIRING["sensor" if node_id in sensors else "effector"]
        if node_id not in sensors | effectors:
            message = f"the starting network of {wired!r} has no node {node_id!r}"
        elif set(aspects) - {wiring}:
            kind = "a sensor" if node_id in sensors else "an effector"
            message = f"{node_id!r} is {kind}: only its {wiring!r} can be kept"
        else:
            continue
        problems.append(Problem((*path, "keep", node_id), message))
    problems += _check_count_rules(rules, own.network, registry)
    problems += _check_wire_rules(rules)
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


def _check_count_rules(
    rules: ConstraintSpec, start: Network, registry: Mapping[str, NodeType]
) -> list[Problem]:
    """Counts of known types, each needed node addable, all of them within the budget."""
    path: tuple[PathPart, ...] = ("constraints", "counts")
    problems = []
    given = {n.type for n in start.nodes}
    for node_type, rule in (rules.counts or {}).items():
        if node_type not in registry:
            problems.append(
                Problem(
                    (*path, node_type),
                    f"unknown node type {node_type!r}; known: {', '.join(sorted(registry))}",
                )
            )
        elif (
            rule.at_least > 0
            and rules.node_types is not None
            and node_type not in rules.node_types
            and node_type not in given
        ):
            problems.append(
                Problem(
                    (*path, node_type, "at_least"),
                    f"needs a {node_type} node, but node_types does not let the player add one",
                )
            )
    needed = sum(rule.at_least for rule in (rules.counts or {}).values())
    if rules.parts is not None and needed > rules.parts:
        problems.append(
            Problem(
                path,
                f"needs at least {count(needed, 'node')}, over the parts budget of {rules.parts}",
            )
        )
    return problems


def _check_wire_rules(rules: ConstraintSpec) -> list[Problem]:
    """Wire bounds that let a new wire be drawn: it starts as a plain wire."""
    if rules.wires is None:
        return []
    problems = []
    for field, plain in PLAIN_WIRE.items():
        bounds = getattr(rules.wires, field)
        if bounds is not None and not bounds[0] <= plain <= bounds[1]:
            problems.append(
                Problem(
                    ("constraints", "wires", field),
                    f"must allow {field} {plain:g}, which every new wire starts with",
                )
            )
    return problems
