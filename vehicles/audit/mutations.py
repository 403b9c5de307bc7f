"""Changing a working network a little: mutations and retunings (of the reference solution,
or of the starting network).

A *mutation* is one to :data:`MAX_MUTATIONS` of: retune one parameter of a node, rescale a
wire, move one end of a wire, remove a wire, remove a node, add a wire, add a node. A
*retuning* keeps the structure and redraws or nudges every parameter and wire scale with some
chance: a number, a transfer function's points and a range are nudged (each number times
exp(N(0, sigma))) more often than redrawn, so a solution tuned by its shape is searched
around as closely as one tuned by a number. Protected nodes and wires (the search space's
base) are never touched.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from vehicles.audit.draft import Draft, DraftNode
from vehicles.audit.grow import add_random_node, add_random_wire, wire_node
from vehicles.audit.params import draw_field
from vehicles.audit.space import SearchSpace
from vehicles.audit.wires import nudged_wire, random_wire

MAX_MUTATIONS = 3  # changes in one mutation, at most
RETUNE_CHANCE = 0.5  # a parameter is redrawn or nudged in a retuning
RETUNE_WIRE_CHANCE = 0.3  # a wire's scale is nudged in a retuning
REDRAW_CHANCE = 0.3  # a retuned number is redrawn over its span rather than nudged
NUDGE_SIGMA = 0.4  # a nudged number is multiplied by exp(N(0, sigma))


def mutate(draft: Draft, space: SearchSpace, rng: np.random.Generator) -> None:
    """Apply 1 to :data:`MAX_MUTATIONS` random changes (module docstring)."""
    for _ in range(int(rng.integers(1, MAX_MUTATIONS + 1))):
        change = CHANGES[int(rng.integers(len(CHANGES)))]
        change(draft, space, rng)
    draft.repair_pairs()


def retune(draft: Draft, space: SearchSpace, rng: np.random.Generator) -> None:
    """Redraw or nudge parameters and wire scales, keeping the structure."""
    for node in draft.nodes:
        if node.protected:
            continue
        for name in node.type.Params.model_fields:
            if rng.random() < RETUNE_CHANCE:
                _retune_param(draft, node, name, space, rng)
    for wire in draft.wires:
        if not wire.protected and rng.random() < RETUNE_WIRE_CHANCE:
            wire.scale, wire.offset = nudged_wire(wire.scale, wire.offset, rng, space.wires)


def _retune_one(draft: Draft, space: SearchSpace, rng: np.random.Generator) -> None:
    free = [n for n in draft.nodes if not n.protected]
    if not free:
        return
    node = free[int(rng.integers(len(free)))]
    names = list(node.type.Params.model_fields)
    _retune_param(draft, node, names[int(rng.integers(len(names)))], space, rng)


def _retune_param(
    draft: Draft, node: DraftNode, name: str, space: SearchSpace, rng: np.random.Generator
) -> None:
    """Redraw or nudge one parameter of a node (its ports never change)."""
    info = node.type.Params.model_fields[name]
    current = node.params.get(name, info.default)
    if isinstance(current, float | int) and not isinstance(current, bool) and name != "ports":
        if rng.random() < REDRAW_CHANCE or current == 0:
            value = draw_field(node.type, name, info, rng, max(1, len(space.motors)))
        else:
            value = _scaled(current, rng)
            value = round(value) if isinstance(current, int) else round(value, 4)
    elif name in NUDGED_SHAPES and current and rng.random() >= REDRAW_CHANCE:
        value = NUDGED_SHAPES[name](current, rng)
    else:
        value = draw_field(node.type, name, info, rng, max(1, len(space.motors)))
    if value is None or name in ("ports", "inputs", "groups"):
        return  # the ports stay, so the wiring stays whole
    draft.set_params(node, {**node.params, name: value})


def _scaled(value: float, rng: np.random.Generator) -> float:
    """A number times exp(N(0, :data:`NUDGE_SIGMA`)) (0 stays 0)."""
    return float(value) * math.exp(rng.normal(0.0, NUDGE_SIGMA))


def _nudged(value: float, rng: np.random.Generator) -> float:
    """A number nudged (:func:`_scaled`), to four decimals."""
    return round(_scaled(value, rng), 4)


def _nudged_points(points: Any, rng: np.random.Generator) -> tuple[tuple[float, float], ...]:
    """A transfer function's points, each x and y nudged, put back in order of x."""
    moved = [(_nudged(x, rng), _nudged(y, rng)) for x, y in points]
    return tuple(sorted(moved, key=lambda p: p[0]))


def _nudged_range(pair: Any, rng: np.random.Generator) -> tuple[float, float]:
    """A ``[minimum, maximum]`` range with both ends nudged, the smaller first."""
    low, high = (_nudged(v, rng) for v in pair)
    return (min(low, high), max(low, high))


#: Parameters of more than one number that a retuning nudges (else redraws, as for the rest
#: that are not numbers): the shape of a transfer function, an avoid or sensor-like range.
NUDGED_SHAPES: dict[str, Callable[[Any, np.random.Generator], Any]] = {
    "points": _nudged_points,
    "range": _nudged_range,
}


def _rescale_wire(draft: Draft, space: SearchSpace, rng: np.random.Generator) -> None:
    free = [w for w in draft.wires if not w.protected]
    if free:
        wire = free[int(rng.integers(len(free)))]
        wire.scale, wire.offset = random_wire(rng, space.wires)


def _move_wire_end(draft: Draft, space: SearchSpace, rng: np.random.Generator) -> None:
    free = [w for w in draft.wires if not w.protected]
    if not free:
        return
    wire = free[int(rng.integers(len(free)))]
    if rng.random() < 0.5:
        sources = draft.outputs(excluding=wire.target.split(".")[0])
        if sources:
            wire.source = sources[int(rng.integers(len(sources)))]
    else:
        targets = draft.inputs(excluding=wire.source.split(".")[0])
        if targets:
            wire.target = targets[int(rng.integers(len(targets)))]


def _remove_wire(draft: Draft, space: SearchSpace, rng: np.random.Generator) -> None:
    free = [w for w in draft.wires if not w.protected]
    if free:
        draft.wires.remove(free[int(rng.integers(len(free)))])


def _remove_node(draft: Draft, space: SearchSpace, rng: np.random.Generator) -> None:
    free = [n for n in draft.nodes if not (n.protected or n.needed)]
    if free:
        draft.remove_node(free[int(rng.integers(len(free)))])


def _add_node(draft: Draft, space: SearchSpace, rng: np.random.Generator) -> None:
    node = add_random_node(draft, space, rng)
    if node is not None:
        wire_node(draft, node, space, rng)


CHANGES: tuple[Callable[[Draft, SearchSpace, np.random.Generator], None], ...] = (
    _retune_one,
    _rescale_wire,
    _move_wire_end,
    _remove_wire,
    _remove_node,
    add_random_wire,
    _add_node,
)
