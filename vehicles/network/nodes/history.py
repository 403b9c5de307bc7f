"""The history node (paper 2.3): a gain that changes with the signals received.

The output is ``gain * input``. After each network tick the gain moves with what arrived:
``habit`` (habit formation) raises it by ``rate * |input|``, so the node reacts more strongly to
familiar signals; ``accommodation`` lowers it by the same, so it grows less sensitive. Without
input the gain returns toward ``initial`` by ``recovery`` per tick (default 0: it never
forgets). The gain stays within ``bounds``. The gain is the node's state, per vehicle, part of
the world's state.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, model_validator

from vehicles.network.registry import NodeType
from vehicles.schema_types import NonNegativeNumber, Number, Spec

Rate = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0, le=1)]


class HistoryParams(Spec):
    mode: Literal["habit", "accommodation"] = "accommodation"
    rate: Rate = 0.01
    recovery: Rate = 0.0
    initial: Number = 1.0
    bounds: tuple[NonNegativeNumber, NonNegativeNumber] = (0.0, 4.0)

    @model_validator(mode="after")
    def _within(self) -> HistoryParams:
        low, high = self.bounds
        if high < low:
            raise ValueError(f"bounds: maximum {high:g} is below minimum {low:g}")
        if not low <= self.initial <= high:
            raise ValueError(f"initial gain {self.initial:g} is outside bounds [{low:g}, {high:g}]")
        return self


class History(NodeType):
    name = "history"
    description = "Scales its input by a gain that habit raises or accommodation lowers."
    Params = HistoryParams

    def routes(self, params: Any) -> tuple[tuple[str, str], ...]:
        return (("in", "out"),)

    def initial_state(self, prepared: HistoryParams, count: int) -> np.ndarray:
        return np.full((count, 1), prepared.initial)

    def pulse(self, prepared, values, directions, state):
        return state[:, :1] * values[:, :1], directions[:, :1]

    def end_tick(self, prepared, values, outputs, state):
        signal = np.abs(values[:, 0])
        sign = 1.0 if prepared.mode == "habit" else -1.0
        gain = state[:, 0] + sign * prepared.rate * signal
        quiet = signal == 0
        gain[quiet] += prepared.recovery * (prepared.initial - gain[quiet])
        low, high = prepared.bounds
        state[:, 0] = np.clip(gain, low, high)
