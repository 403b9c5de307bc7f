"""The random node (paper 2.3): now and then, a positive signal.

At the start of each network tick, a vehicle whose node is quiet starts a pulse with
``probability``; a pulse outputs ``magnitude`` for ``hold`` ticks. Draws come from the world's
seeded generator (one per vehicle per tick, in the evaluator's fixed order), so runs repeat. It
can make motion less smooth and break up cycles a deterministic network falls into. It has no
inputs.
"""

from __future__ import annotations

from typing import Annotated, Any

import numpy as np
from pydantic import Field

from vehicles.network.registry import NodeType
from vehicles.schema_types import PositiveNumber, Spec

MAX_HOLD_TICKS = 10_000  # ticks one pulse may last


class RandomParams(Spec):
    probability: Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0, le=1)] = 0.05
    magnitude: PositiveNumber = 1.0
    hold: Annotated[int, Field(strict=True, ge=1, le=MAX_HOLD_TICKS)] = 1


class RandomPulse(NodeType):
    name = "random"
    description = "Now and then emits a positive pulse, drawn from the world's seeded generator."
    Params = RandomParams

    def inputs(self, params: Any) -> tuple[str, ...]:
        return ()

    def initial_state(self, prepared: RandomParams, count: int) -> np.ndarray:
        return np.zeros((count, 1))  # ticks left in the current pulse

    def begin_tick(self, prepared, state, rng):
        draws = rng.random(len(state))
        start = (state[:, 0] <= 0) & (draws < prepared.probability)
        state[start, 0] = prepared.hold

    def pulse(self, prepared, values, directions, state):
        out = np.where(state[:, 0] > 0, prepared.magnitude, 0.0)
        return out[:, None], np.zeros((len(state), 1, 2))

    def end_tick(self, prepared, values, outputs, state):
        state[:, 0] = np.maximum(state[:, 0] - 1, 0)
