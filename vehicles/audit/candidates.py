"""The audit's candidates: one network per index, drawn from ``(seed, index)`` alone.

Candidate ``index`` of a search seeded ``seed`` draws from ``numpy.random.default_rng([seed,
index])``, so it is the same network whichever worker draws it, in whatever order. Its *kind*
says how it is drawn:

- ``wiring``: the base (the fixed nodes) and wires straight from sensors to effectors;
- ``nodes``: the base and one to :data:`MAX_NEW_NODES` nodes of the allowed types (each alone,
  or a small combination), random parameters, wired at random, with some direct wires;
- ``mirrored``: the base and every motor wired alike from its own sensor, through a plain wire,
  a node each of one allowed type with the same parameters, or one steering node
  (:func:`~vehicles.audit.grow.add_mirrored`);
- ``start``: the starting network, grown or changed by a mutation;
- ``mutation``: the reference solution with one to three changes (:mod:`.mutations`);
- ``retune``: the reference solution's structure with its parameters and scales redrawn.

The first four are *blind* (they know nothing of the answer); the last two only exist when
there is a reference. Where the rules count nodes of a type, every draw gets as many as
they want at least (:func:`~vehicles.audit.grow.top_up`) and no more than they allow. Every
draw is checked by :func:`~vehicles.level.solution.check_solution`
(the level's rules, whatever they are): a refused draw is drawn again from the same generator,
up to :data:`MAX_DRAWS` times, after which the index has no candidate; so is a ``start``,
``mutation`` or ``retune`` draw that leaves its network as it was (:func:`same_network`), which
would count the reference's own run as a try.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from vehicles.audit.draft import Draft
from vehicles.audit.grow import (
    add_direct_wires,
    add_mirrored,
    add_random_node,
    complete_pairs,
    draft_in,
    top_up,
    trim,
    wire_node,
)
from vehicles.audit.mutations import mutate, retune
from vehicles.audit.space import SearchSpace
from vehicles.errors import InputError
from vehicles.level.kept import same_wire
from vehicles.level.solution import check_solution
from vehicles.network.model import Network

BLIND_KINDS = ("wiring", "nodes", "mirrored", "start")
REFERENCE_KINDS = ("mutation", "retune")
KINDS = BLIND_KINDS + REFERENCE_KINDS
#: Chances of each kind without a reference, and with one.
BLIND_CHANCES = {"wiring": 0.25, "nodes": 0.35, "mirrored": 0.25, "start": 0.15}
WITH_REFERENCE_CHANCES = {
    "wiring": 0.15,
    "nodes": 0.2,
    "mirrored": 0.15,
    "start": 0.15,
    "mutation": 0.2,
    "retune": 0.15,
}
MAX_NEW_NODES = 3  # nodes a ``nodes`` candidate adds, at most
NEW_NODE_CHANCES = (0.5, 0.3, 0.2)  # of adding 1, 2 or 3 nodes
MAX_DRAWS = 64  # draws of one index before it is given up


@dataclass(frozen=True)
class Candidate:
    """One network to try.

    Attributes:
        index: its index in the search.
        kind: how it was drawn (module docstring).
        network: the network, accepted by the level's rules.
        draws: how many draws it took (the rules refused ``draws - 1``).
    """

    index: int
    kind: str
    network: Network
    draws: int


def kind_chances(space: SearchSpace) -> dict[str, float]:
    """The chance of each kind in this space (no reference: blind kinds only)."""
    return dict(WITH_REFERENCE_CHANCES if space.reference is not None else BLIND_CHANCES)


def candidate(space: SearchSpace, seed: int, index: int) -> Candidate | None:
    """Candidate ``index`` of the search seeded ``seed``; None when :data:`MAX_DRAWS` draws
    were all refused by the level's rules."""
    rng = np.random.default_rng([seed, index])
    chances = kind_chances(space)
    kinds = list(chances)
    kind = kinds[int(rng.choice(len(kinds), p=list(chances.values())))]
    build = BUILDERS[kind]
    for draw in range(1, MAX_DRAWS + 1):
        draft = build(space, rng)
        top_up(draft, space, rng)
        trim(draft, space.budget, rng)
        if draft.parts() > space.budget:
            continue
        network = draft.network()
        if kind in UNCHANGED_REDRAWN and same_network(
            network, UNCHANGED_REDRAWN[kind](space), space
        ):
            continue  # the network it started from, unchanged: not a try of its own
        try:
            check_solution(space.level, network, registry=space.registry)
        except InputError:
            continue
        return Candidate(index, kind, network, draw)
    return None


def _base(space: SearchSpace) -> Draft:
    return _of(space, space.base)


def _of(space: SearchSpace, network: Network) -> Draft:
    return draft_in(space, network)


def _wiring(space: SearchSpace, rng: np.random.Generator) -> Draft:
    draft = _base(space)
    complete_pairs(draft, space, rng)
    add_direct_wires(draft, space, rng)
    if len(draft.wires) == len(space.base.connections):  # not one wire drawn: draw again
        add_direct_wires(draft, space, rng)
    draft.repair_pairs()
    return draft


def _nodes(space: SearchSpace, rng: np.random.Generator) -> Draft:
    draft = _base(space)
    count = 1 + int(rng.choice(MAX_NEW_NODES, p=NEW_NODE_CHANCES))
    added = [add_random_node(draft, space, rng) for _ in range(count)]
    # routing nodes first, so that steering nodes may be wired into them
    fresh = [n for n in added if n is not None]
    fresh.sort(key=lambda n: n.type.one_to_one)
    for node in fresh:
        wire_node(draft, node, space, rng)
    complete_pairs(draft, space, rng)
    add_direct_wires(draft, space, rng)
    draft.repair_pairs()
    return draft


def _mirrored(space: SearchSpace, rng: np.random.Generator) -> Draft:
    draft = _base(space)
    add_mirrored(draft, space, rng)
    complete_pairs(draft, space, rng)
    draft.repair_pairs()
    return draft


def _start(space: SearchSpace, rng: np.random.Generator) -> Draft:
    draft = _of(space, space.start)
    mutate(draft, space, rng)
    complete_pairs(draft, space, rng)
    draft.repair_pairs()
    return draft


def _mutation(space: SearchSpace, rng: np.random.Generator) -> Draft:
    assert space.reference is not None
    draft = _of(space, space.reference)
    mutate(draft, space, rng)
    return draft


def _retune(space: SearchSpace, rng: np.random.Generator) -> Draft:
    assert space.reference is not None
    draft = _of(space, space.reference)
    retune(draft, space, rng)
    return draft


def same_network(a: Network, b: Network | None, space: SearchSpace) -> bool:
    """Whether two networks are the same: the same nodes (id, type, muted, and parameters
    with their defaults filled in; placement aside) and the same wires (ports, scale,
    offset, muted; a node's only port named or not), in any order."""
    if b is None or len(a.nodes) != len(b.nodes) or len(a.connections) != len(b.connections):
        return False

    def nodes(network: Network) -> dict[str, tuple[str, bool, str]]:
        out = {}
        for n in network.nodes:
            kind = space.registry.get(n.type)
            params = kind.Params.model_validate(n.params).model_dump() if kind else n.params
            out[n.id] = (n.type, n.muted, repr(sorted(params.items())))
        return out

    if nodes(a) != nodes(b):
        return False
    left = list(b.connections)
    for wire in a.connections:
        match = next((i for i, w in enumerate(left) if same_wire(wire, w)), None)
        if match is None:
            return False
        left.pop(match)
    return True


#: Kinds drawn from a network, each with it: a draw that leaves it unchanged is drawn again.
UNCHANGED_REDRAWN: dict[str, Callable[[SearchSpace], Network | None]] = {
    "start": lambda space: space.start,
    "mutation": lambda space: space.reference,
    "retune": lambda space: space.reference,
}

BUILDERS: dict[str, Callable[[SearchSpace, np.random.Generator], Draft]] = {
    "wiring": _wiring,
    "nodes": _nodes,
    "mirrored": _mirrored,
    "start": _start,
    "mutation": _mutation,
    "retune": _retune,
}
