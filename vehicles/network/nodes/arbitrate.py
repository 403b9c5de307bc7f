"""The arbitrate node (paper 2.3): signals weighed by priority.

Inputs come in named *groups* of ``ports`` signals each: with ``groups = ["avoid", "seek"]``
and ``ports = 2`` the inputs are ``avoid0, avoid1, seek0, seek1`` and the outputs ``out0,
out1``. A group is *active* when any of its inputs is non-zero. Output i is input i of the
highest-priority active group, plus ``pass_through`` times input i of every lower group, so
with the default ``pass_through = 0`` a lower group is switched off entirely while a higher one
speaks. Priority follows ``priority`` (group names, highest first), or the order of ``groups``
when it is not given: by default the first group (avoid) takes precedence, as in the paper,
where "the presence of an avoid signal takes precedence over all other signals". With no group
active every output is 0.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Any

import numpy as np
from pydantic import Field, ValidationInfo, field_validator

from vehicles.network.registry import NodeContext, NodeType
from vehicles.schema_types import Name, Spec

MAX_GROUPS = 8  # input groups of one arbitrate node
MAX_ARBITRATE_PORTS = 8  # signals per group

Fraction = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0, le=1)]


class ArbitrateParams(Spec):
    groups: Annotated[tuple[Name, ...], Field(min_length=1, max_length=MAX_GROUPS)] = (
        "avoid",
        "seek",
    )
    ports: Annotated[int, Field(strict=True, ge=1, le=MAX_ARBITRATE_PORTS)] = 2
    priority: tuple[Name, ...] | None = None
    pass_through: Fraction = 0.0

    @field_validator("groups")
    @classmethod
    def _distinct(cls, groups: tuple[str, ...]) -> tuple[str, ...]:
        twice = sorted({g for g in groups if groups.count(g) > 1})
        if twice:
            raise ValueError(f"groups must have different names; given twice: {', '.join(twice)}")
        return groups

    @field_validator("priority")
    @classmethod
    def _resolves(
        cls, priority: tuple[str, ...] | None, info: ValidationInfo
    ) -> tuple[str, ...] | None:
        groups = info.data.get("groups")
        if priority is None or groups is None:
            return priority
        twice = sorted({g for g in priority if priority.count(g) > 1})
        unknown = [g for g in priority if g not in groups]
        missing = [g for g in groups if g not in priority]
        if twice or unknown or missing:
            parts = []
            if twice:
                parts.append(f"lists {', '.join(twice)} more than once")
            if unknown:
                parts.append(f"names {', '.join(unknown)}, which is not a group")
            if missing:
                parts.append(f"leaves out {', '.join(missing)}")
            raise ValueError("must rank every group exactly once; it " + " and ".join(parts))
        return priority

    def ranked(self) -> tuple[str, ...]:
        return self.priority if self.priority is not None else self.groups


@dataclass(frozen=True)
class Ranking:
    order: np.ndarray  # group indices, highest priority first
    ports: int
    pass_through: float
    identity: bool  # the priority is the order of the groups


class Arbitrate(NodeType):
    name = "arbitrate"
    description = (
        "Lets the highest-priority active group of signals through, holding back the rest."
    )
    Params = ArbitrateParams

    def inputs(self, params: Any) -> tuple[str, ...]:
        return tuple(f"{g}{i}" for g in params.groups for i in range(params.ports))

    def outputs(self, params: Any) -> tuple[str, ...]:
        return tuple(f"out{i}" for i in range(params.ports))

    def routes(self, params: Any) -> tuple[tuple[str, str], ...]:
        return tuple((f"{g}{i}", f"out{i}") for g in params.groups for i in range(params.ports))

    def prepare(self, params: ArbitrateParams, context: NodeContext) -> Ranking:
        order = np.array([params.groups.index(g) for g in params.ranked()], dtype=np.intp)
        identity = bool(np.array_equal(order, np.arange(len(order))))
        return Ranking(order, params.ports, params.pass_through, identity)

    def pulse(self, prepared, values, directions, state):
        v = len(values)
        grouped = values.reshape(v, -1, prepared.ports)  # (V, G, P), in ``groups`` order
        if not prepared.identity:
            grouped = grouped[:, prepared.order, :]  # highest priority first
        active = np.any(grouped != 0, axis=2)  # (V, G)
        winner = np.argmax(active, axis=1)  # first active group by priority
        rank = np.arange(grouped.shape[1])[None, :]
        weight = (rank == winner[:, None]) + prepared.pass_through * (rank > winner[:, None])
        weight = weight * active.any(axis=1, keepdims=True)
        out = (weight[:, :, None] * grouped).sum(axis=1)
        chosen = prepared.order[winner]  # the winning group, in ``groups`` order
        rows = np.arange(v)
        dirs = directions.reshape(v, -1, prepared.ports, 2)[rows, chosen]
        return out, dirs
