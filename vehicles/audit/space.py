"""What the audit may put in a network: the level's wired blueprint and its rules, once.

A :class:`SearchSpace` is read from a level (and its reference solution, when there is one)
and handed to every candidate: the sensors and effectors to wire, the node types the rules let
the player add, the parts budget, and the *base* every candidate keeps: the starting network's
kept nodes (``fixed``, and ``keep`` where the level format has it), with the wires into them
(and, when the rules keep a node's outputs too, the wires out of it), and the nodes at the
other ends of those wires; and, where the rules
count nodes of a type, how many a candidate needs and may have. It only guides the draws;
whether a network is allowed is decided by
:func:`vehicles.level.solution.check_solution` alone, so rules the space does not know about
are respected too (a draw they refuse is drawn again).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from vehicles.level.constraints import rules_of
from vehicles.level.schema import LevelSpec
from vehicles.level.solution import solution_blueprint
from vehicles.network.model import Connection, Network, split_port
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import NodeType

DEFAULT_BUDGET = 16  # parts (nodes plus connections) of a candidate in a level without a budget
#: Wire scale and offset bounds when the rules give none: (low, high) each.
FREE_WIRES = ((-1e9, 1e9), (-1e9, 1e9))


@dataclass(frozen=True)
class SearchSpace:
    """The networks a level lets the player build, as the audit draws them.

    Attributes:
        level: the level (its wired blueprint's network is the starting network).
        blueprint: the wired blueprint.
        sensors: its sensor names, in blueprint order.
        motors: its motor effectors' names (what steering outputs drive).
        effectors: every effector's name (motors and colours).
        node_types: the node types a candidate may add.
        budget: parts a candidate may use at most.
        start: the starting network.
        base: the nodes and wires every candidate keeps (module docstring).
        protected: ids of the kept nodes whose parameters stay.
        closed_inputs: ids of the kept nodes whose inputs stay as given (no new wire in).
        closed_outputs: ids of the kept nodes whose outputs stay as given (no new wire out).
        needed: ids of the base's nodes: the kept ones, and those a kept wire comes from or
            goes to (which may be retuned, never removed).
        wires: ``((scale low, high), (offset low, high))`` the rules allow new wires.
        at_least: the fewest nodes of a type the rules want (``counts``), by type.
        at_most: the most nodes of a type they allow, by type.
        reference: the reference solution, when there is one.
        registry: node types by name.
    """

    level: LevelSpec
    blueprint: str
    sensors: tuple[str, ...]
    motors: tuple[str, ...]
    effectors: tuple[str, ...]
    node_types: tuple[str, ...]
    budget: int
    start: Network
    base: Network
    protected: frozenset[str]
    closed_inputs: frozenset[str]
    closed_outputs: frozenset[str]
    needed: frozenset[str]
    wires: tuple[tuple[float, float], tuple[float, float]]
    at_least: Mapping[str, int]
    at_most: Mapping[str, int]
    reference: Network | None
    registry: Mapping[str, NodeType]

    @classmethod
    def of(
        cls,
        level: LevelSpec,
        reference: Network | None = None,
        registry: Mapping[str, NodeType] = NODE_TYPES,
    ) -> SearchSpace:
        """The space of ``level``'s rules.

        Raises:
            InputError: the level names no single blueprint to wire.
        """
        blueprint = solution_blueprint(level, "<level>")
        own = level.blueprints[blueprint]
        rules = rules_of(level)
        allowed = rules.node_types if rules.node_types is not None else tuple(registry)
        start = own.network
        kept = _kept(rules, start)
        base_wires = tuple(c for c in start.connections if _keeps(c, kept))
        ends = {split_port(c.source)[0] for c in base_wires}
        ends |= {split_port(c.target)[0] for c in base_wires}
        base_nodes = tuple(n for n in start.nodes if n.id in kept or n.id in ends)
        return cls(
            level=level,
            blueprint=blueprint,
            sensors=tuple(s.name for s in own.sensors),
            motors=tuple(e.name for e in own.effectors if e.kind == "motor"),
            effectors=tuple(e.name for e in own.effectors),
            node_types=tuple(t for t in allowed if t in registry),
            budget=rules.parts if rules.parts is not None else DEFAULT_BUDGET,
            start=start,
            base=Network(nodes=base_nodes, connections=base_wires),
            protected=frozenset(n for n, aspects in kept.items() if "parameters" in aspects),
            closed_inputs=frozenset(n for n, aspects in kept.items() if "inputs" in aspects),
            closed_outputs=frozenset(n for n, aspects in kept.items() if "outputs" in aspects),
            needed=frozenset(n.id for n in base_nodes),
            wires=_wire_bounds(rules),
            at_least=_counts(rules, "at_least"),
            at_most=_counts(rules, "at_most"),
            reference=reference,
            registry=registry,
        )


def _kept(rules: object, start: Network) -> dict[str, tuple[str, ...]]:
    """The starting network's nodes that stay, with what else of each stays: ``fixed`` keeps
    parameters and inputs; a rules table that can say more (``kept()``) is asked."""
    ids = {n.id for n in start.nodes}
    kept_of = getattr(rules, "kept", None)
    if callable(kept_of):
        kept = dict(kept_of())
    else:
        kept = {n: ("parameters", "inputs") for n in getattr(rules, "fixed", ())}
    parts = set(getattr(rules, "keep", None) or {})  # a kept sensor's or effector's wiring
    return {n: tuple(aspects) for n, aspects in kept.items() if n in ids or n in parts}


def _keeps(wire: Connection, kept: Mapping[str, tuple[str, ...]]) -> bool:
    """Whether a starting wire stays: into a node whose inputs are kept, or out of one whose
    outputs are."""
    into, out_of = split_port(wire.target)[0], split_port(wire.source)[0]
    return "inputs" in kept.get(into, ()) or "outputs" in kept.get(out_of, ())


def _counts(rules: object, bound: str) -> dict[str, int]:
    """One bound of the rules' node counts (``counts``, where the rules set them), by type."""
    counts = getattr(rules, "counts", None) or {}
    found = {name: getattr(rule, bound, None) for name, rule in counts.items()}
    return {name: int(n) for name, n in found.items() if n}


def _wire_bounds(rules: object) -> tuple[tuple[float, float], tuple[float, float]]:
    """Bounds on new wires' scale and offset, where the rules set them (``wires``)."""
    wires = getattr(rules, "wires", None)
    scale = getattr(wires, "scale", None) or FREE_WIRES[0]
    offset = getattr(wires, "offset", None) or FREE_WIRES[1]
    return (float(scale[0]), float(scale[1])), (float(offset[0]), float(offset[1]))
