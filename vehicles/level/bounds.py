"""Bounds a level sets on a network: the scale and offset of wires, the count of each node type.

``[constraints.wires]`` bounds every wire the player draws or changes (a wire of the starting
network left as it is keeps its values); ``[constraints.counts]`` bounds how many nodes of a
type the network has (see :class:`~vehicles.level.schema.ConstraintSpec`). Upper bounds can be
kept at every edit (:func:`check_wires`, :func:`check_counts`); a lower bound (``at_least``) is
what a finished network needs, so it is checked apart (:func:`check_requirements`), never while
the player is still building.
"""

from __future__ import annotations

from vehicles.errors import Problem
from vehicles.level.kept import same_wire
from vehicles.level.schema import ConstraintSpec, CountRule
from vehicles.level.wording import bounds_text, count
from vehicles.network.model import Connection, Network

#: What a new wire carries: ``scale * value + offset`` with these (a plain wire).
PLAIN_WIRE: dict[str, float] = {
    field: float(Connection.model_fields[field].default) for field in ("scale", "offset")
}


def check_wires(rules: ConstraintSpec, start: Network, network: Network) -> list[Problem]:
    """Every wire drawn or changed whose scale or offset the level's bounds refuse."""
    if rules.wires is None:
        return []
    problems = []
    unused = list(start.connections)  # each of the level's own wires exempts one wire as it is
    for i, wire in enumerate(network.connections):
        given = next((g for g in unused if same_wire(wire, g)), None)
        if given is not None:
            unused.remove(given)
            continue
        for field in ("scale", "offset"):
            bounds = getattr(rules.wires, field)
            value = getattr(wire, field)
            if bounds is not None and not bounds[0] <= value <= bounds[1]:
                problems.append(
                    Problem(
                        ("connections", i, field),
                        f"the wire {wire.source} -> {wire.target} has {field} {value:g}; wires"
                        f" here keep {field} {bounds_text(bounds)}",
                    )
                )
    return problems


def _counted(network: Network, node_type: str) -> int:
    return sum(1 for n in network.nodes if n.type == node_type)


def _needed(rule: CountRule) -> str:
    if rule.at_most == rule.at_least:
        return f"exactly {rule.at_least}"
    return f"at least {rule.at_least}"


def check_counts(rules: ConstraintSpec, network: Network) -> list[Problem]:
    """Every node type the network has more of than the level allows."""
    problems = []
    for node_type, rule in (rules.counts or {}).items():
        have = _counted(network, node_type)
        if rule.at_most is not None and have > rule.at_most:
            limit = "none" if rule.at_most == 0 else f"at most {rule.at_most}"
            problems.append(
                Problem(
                    ("nodes",),
                    f"{count(have, f'{node_type} node')} is more than this level allows: {limit}",
                )
            )
    return problems


def check_requirements(rules: ConstraintSpec, network: Network) -> list[Problem]:
    """Every node type the network has fewer of than the level needs (``at_least``)."""
    problems = []
    for node_type, rule in (rules.counts or {}).items():
        have = _counted(network, node_type)
        if have < rule.at_least:
            problems.append(
                Problem(
                    ("nodes",),
                    f"this level needs {_needed(rule)} {node_type} node"
                    f"{'' if rule.at_least == 1 else 's'}; the network has {have or 'none'}",
                )
            )
    return problems
