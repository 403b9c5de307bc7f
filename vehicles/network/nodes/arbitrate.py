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

from vehicles.jit import inlined
from vehicles.network.registry import PULSE, NodeContext, NodeType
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


@inlined
def arbitrate(p, values, directions, state, draws, out, out_directions, phase):
    """Arbitrate for every vehicle (row). ``p``: ``[groups, ports, pass_through, order...]``,
    the order being group indices, highest priority first."""
    if not phase & PULSE:
        return
    groups, ports, pass_through = int(p[0]), int(p[1]), p[2]
    for v in range(values.shape[0]):
        winner = 0  # rank of the first active group by priority
        active = False
        for rank in range(groups):
            g = int(p[3 + rank])
            for i in range(ports):
                if values[v, g * ports + i] != 0:
                    active = True
            if active:
                winner = rank
                break
        on = 1.0 if active else 0.0
        chosen = int(p[3 + winner])
        for i in range(ports):
            total = 0.0
            for rank in range(groups):
                g = int(p[3 + rank])
                if rank == winner:
                    weight = 1.0
                elif rank > winner:
                    weight = pass_through
                else:
                    weight = 0.0
                term = (weight * on) * values[v, g * ports + i]
                total = term if rank == 0 else total + term
            out[v, i] = total
            out_directions[v, i, 0] = directions[v, chosen * ports + i, 0]
            out_directions[v, i, 1] = directions[v, chosen * ports + i, 1]


class Arbitrate(NodeType):
    name = "arbitrate"
    description = (
        "Lets the highest-priority active group of signals through, holding back the rest."
    )
    Params = ArbitrateParams
    kernel = staticmethod(arbitrate)

    def inputs(self, params: Any) -> tuple[str, ...]:
        return tuple(f"{g}{i}" for g in params.groups for i in range(params.ports))

    def outputs(self, params: Any) -> tuple[str, ...]:
        return tuple(f"out{i}" for i in range(params.ports))

    def routes(self, params: Any) -> tuple[tuple[str, str], ...]:
        return tuple((f"{g}{i}", f"out{i}") for g in params.groups for i in range(params.ports))

    def output_count(self, prepared: Ranking) -> int:
        return prepared.ports

    def prepare(self, params: ArbitrateParams, context: NodeContext) -> Ranking:
        order = np.array([params.groups.index(g) for g in params.ranked()], dtype=np.intp)
        identity = bool(np.array_equal(order, np.arange(len(order))))
        return Ranking(order, params.ports, params.pass_through, identity)

    def pack(self, prepared: Ranking) -> np.ndarray:
        header = [len(prepared.order), prepared.ports, prepared.pass_through]
        return np.concatenate((header, prepared.order)).astype(np.float64)
