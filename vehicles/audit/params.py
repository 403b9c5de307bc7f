"""Random node parameters, drawn within each node type's ``Params`` bounds.

Each parameter keeps its type's default with :data:`KEEP_DEFAULT`, else it is drawn:

- a number: uniformly over its span (:data:`SPANS`, by ``type.field`` then ``field``, or the
  ``Params`` bounds when both ends are given), clipped to the ``Params`` bounds (``ge``, ``gt``,
  ``le``, ``lt``), so every draw is a value the editor would accept;
- a whole number: uniformly over its span, clipped the same way (``ports`` to the motors there
  are);
- a choice (``Literal``): any of its values;
- a ``[minimum, maximum]`` pair (``range``, ``bounds``): minimum 0, maximum log-uniform over
  its span;
- a transfer function's ``points``: :func:`random_points`;
- arbitrate's ``priority``: its groups in order or reversed; ``groups`` keeps its default.

Draws come from the generator handed in, so a candidate's seed gives its parameters.
"""

from __future__ import annotations

import math
import typing
from collections.abc import Mapping
from typing import Any

import annotated_types
import numpy as np
from pydantic.fields import FieldInfo

from vehicles.network.registry import NodeType

KEEP_DEFAULT = 0.3  # chance that a parameter keeps its default
#: Spans of numbers (and of a pair's maximum) that the ``Params`` bound loosely or not at all.
SPANS: dict[str, tuple[float, float]] = {
    "forward_scale": (-1.0, 2.0),
    "revolute_scale": (0.0, 3.0),
    "angular_threshold": (0.0, 30.0),  # degrees
    "steepness": (0.5, 6.0),
    "pass_through": (0.0, 1.0),
    "value": (0.1, 2.0),
    "probability": (0.0, 0.3),  # per tick
    "magnitude": (0.1, 2.0),
    "hold": (1, 50),  # ticks
    "rate": (0.0, 0.05),  # gain per tick per unit of input
    "recovery": (0.0, 0.05),  # fraction per tick
    "initial": (0.0, 2.0),
    "ports": (1, 2),
    "inputs": (1, 3),
    "range": (0.01, 1000.0),  # the maximum: any sensor's values (log-uniform)
    "avoid.range": (5.0, 200.0),  # the maximum: world units, where avoidance starts
    "bounds": (1.0, 8.0),  # the maximum gain
}
#: Transfer functions: how many points, and the spans of their x (log-uniform end) and y.
POINTS_COUNT = (1, 4)
POINTS_X_END = (0.01, 300.0)  # the last point's x: 0.01 suits proximities, 300 distances
POINTS_Y = (-1.5, 1.5)
STEP_CHANCE = 0.2  # chance that two points share an x (a threshold)
DEFAULT_PRIORITY_CHANCE = 0.5  # arbitrate keeps its groups' order


def random_params(
    node_type: NodeType, rng: np.random.Generator, max_ports: int = 2
) -> dict[str, Any]:
    """Parameters for a new node of ``node_type``: only those that differ from the defaults
    are given (the file form).

    Args:
        node_type: the type.
        rng: the candidate's generator.
        max_ports: the most ports a steering or arbitrate node may have (the motors there are).
    """
    params: dict[str, Any] = {}
    for name, info in node_type.Params.model_fields.items():
        if rng.random() < KEEP_DEFAULT:
            continue
        value = draw_field(node_type, name, info, rng, max_ports)
        if value is not None and value != info.default:
            params[name] = value
    if node_type.name == "history":
        _initial_within(params, node_type, rng)
    return params


def draw_field(
    node_type: NodeType,
    name: str,
    info: FieldInfo,
    rng: np.random.Generator,
    max_ports: int = 2,
) -> Any:
    """One parameter's new value (see the module docstring); None keeps the default."""
    if name == "points":
        return random_points(rng)
    if name == "groups":
        return None
    if name == "priority":
        return None if rng.random() < DEFAULT_PRIORITY_CHANCE else "reversed"
    annotation = info.annotation
    origin = typing.get_origin(annotation)
    if origin is typing.Literal:
        choices = typing.get_args(annotation)
        return choices[int(rng.integers(len(choices)))]
    low, high = _span(node_type.name, name, info)
    if annotation is int:
        if name == "ports":
            high = min(high, max(1, max_ports))
        return int(rng.integers(math.ceil(low), math.floor(high) + 1))
    if annotation is float:
        return float(_clip(rng.uniform(low, high), info))
    if origin is tuple and len(typing.get_args(annotation)) == 2:
        return (0.0, float(math.exp(rng.uniform(math.log(low), math.log(high)))))
    return None


def random_points(rng: np.random.Generator) -> tuple[tuple[float, float], ...]:
    """A transfer function: 1 to 4 points, x never decreasing (sometimes a step), y anywhere
    in :data:`POINTS_Y`; one point is a constant."""
    count = int(rng.integers(POINTS_COUNT[0], POINTS_COUNT[1] + 1))
    end = math.exp(rng.uniform(math.log(POINTS_X_END[0]), math.log(POINTS_X_END[1])))
    xs = sorted(float(x) for x in rng.uniform(0.0, end, count))
    xs[0] = 0.0
    if count >= 3 and rng.random() < STEP_CHANCE:
        k = int(rng.integers(1, count - 1))
        xs[k + 1] = xs[k]
    ys = [round(float(y), 3) for y in rng.uniform(*POINTS_Y, count)]
    return tuple((round(x, 4), y) for x, y in zip(xs, ys, strict=True))


def resolve(params: dict[str, Any], groups: tuple[str, ...]) -> dict[str, Any]:
    """Arbitrate's ``"reversed"`` priority as its groups reversed (the only deferred draw)."""
    if params.get("priority") == "reversed":
        return {**params, "priority": tuple(reversed(params.get("groups", groups)))}
    return params


def _initial_within(params: dict[str, Any], node_type: NodeType, rng: np.random.Generator) -> None:
    """A history node's initial gain inside its bounds (the ``Params`` cross-check)."""
    fields = node_type.Params.model_fields
    low, high = params.get("bounds", fields["bounds"].default)
    initial = params.get("initial", fields["initial"].default)
    if not low <= initial <= high:
        params["initial"] = float(rng.uniform(low, high))


def _span(type_name: str, name: str, info: FieldInfo) -> tuple[float, float]:
    """Where a number is drawn: its named span, else its ``Params`` bounds, else around its
    default."""
    span = SPANS.get(f"{type_name}.{name}") or SPANS.get(name)
    if span is not None:
        return span
    low, high = _bounds(info.metadata)
    if math.isfinite(low) and math.isfinite(high):
        return low, high
    default = float(info.default) if isinstance(info.default, int | float) else 1.0
    return -2.0 * abs(default) - 1.0, 2.0 * abs(default) + 1.0


def _bounds(metadata: list[Any]) -> tuple[float, float]:
    """``[low, high]`` from pydantic's ``ge``/``gt``/``le``/``lt`` (open ends nudged in)."""
    low, high = -math.inf, math.inf
    for item in metadata:
        if isinstance(item, annotated_types.Ge):
            low = max(low, float(item.ge))  # type: ignore[arg-type]
        elif isinstance(item, annotated_types.Gt):
            low = max(low, math.nextafter(float(item.gt), math.inf))  # type: ignore[arg-type]
        elif isinstance(item, annotated_types.Le):
            high = min(high, float(item.le))  # type: ignore[arg-type]
        elif isinstance(item, annotated_types.Lt):
            high = min(high, math.nextafter(float(item.lt), -math.inf))  # type: ignore[arg-type]
    return low, high


def _clip(value: float, info: FieldInfo) -> float:
    low, high = _bounds(info.metadata)
    return min(max(round(value, 4), low), high) if low <= high else value


def defaults(node_type: NodeType) -> Mapping[str, Any]:
    """Every parameter's default (the ablations' reset)."""
    return {name: info.default for name, info in node_type.Params.model_fields.items()}
