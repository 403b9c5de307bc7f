"""The random node (paper 2.3): now and then, a positive signal.

At the start of each network tick, a vehicle whose node is quiet starts a pulse with
``probability``; a pulse outputs ``magnitude`` for ``hold`` ticks. Draws come from the world's
seeded generator (one per vehicle per tick, in the evaluator's fixed order), so runs repeat. It
can make motion less smooth and break up cycles a deterministic network falls into. It has no
inputs. The law is the kernel :func:`chance`; the draws are made with numpy's generator outside
it, in the same order as ever, and handed in.
"""

from __future__ import annotations

from typing import Annotated, Any

import numpy as np
from pydantic import Field

from vehicles.jit import inlined
from vehicles.network.registry import BEGIN, END, PULSE, NodeType
from vehicles.schema_types import PositiveNumber, Spec

MAX_HOLD_TICKS = 10_000  # ticks one pulse may last


class RandomParams(Spec):
    probability: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0, le=1)] = 0.05
    magnitude: PositiveNumber = 1.0
    hold: Annotated[int, Field(strict=True, ge=1, le=MAX_HOLD_TICKS)] = 1


@inlined
def chance(p, values, directions, state, draws, out, out_directions, phase):
    """A random node for every vehicle (row). ``p``: ``[probability, magnitude, hold]``;
    state: ``[ticks left in the current pulse]``; ``draws``: one per vehicle."""
    for v in range(state.shape[0]):
        if phase & BEGIN and state[v, 0] <= 0 and draws[v] < p[0]:
            state[v, 0] = p[2]
        if phase & PULSE:
            out[v, 0] = p[1] if state[v, 0] > 0 else 0.0
            out_directions[v, 0, 0] = 0.0
            out_directions[v, 0, 1] = 0.0
        if phase & END:
            state[v, 0] = max(state[v, 0] - 1, 0.0)


class RandomPulse(NodeType):
    name = "random"
    description = "Now and then emits a positive pulse, drawn from the world's seeded generator."
    Params = RandomParams
    draws = True
    kernel = staticmethod(chance)

    def inputs(self, params: Any) -> tuple[str, ...]:
        return ()

    def pack(self, prepared: RandomParams) -> np.ndarray:
        return np.array([prepared.probability, prepared.magnitude, prepared.hold], np.float64)

    def initial_state(self, prepared: RandomParams, count: int) -> np.ndarray:
        return np.zeros((count, 1))  # ticks left in the current pulse
