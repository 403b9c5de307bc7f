"""The history node (paper 2.3): a gain that changes with the signals received.

The output is ``gain * input``. After each network tick the gain moves with what arrived:
``habit`` (habit formation) raises it by ``rate * |input|``, so the node reacts more strongly to
familiar signals; ``accommodation`` lowers it by the same, so it grows less sensitive. Without
input the gain returns toward ``initial`` by ``recovery`` per tick (default 0: it never
forgets). The gain stays within ``bounds``. The gain is the node's state, per vehicle, part of
the world's state. The law is the kernel :func:`history`.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, model_validator

from vehicles.jit import inlined
from vehicles.network.registry import END, PULSE, NodeType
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


@inlined
def history(p, values, directions, state, draws, out, out_directions, phase):
    """A history node for every vehicle (row). ``p``: ``[sign (+1 habit, -1 accommodation),
    rate, recovery, initial, low, high]``; state: ``[gain]``."""
    for v in range(state.shape[0]):
        if phase & PULSE:
            out[v, 0] = state[v, 0] * values[v, 0]
            out_directions[v, 0, 0] = directions[v, 0, 0]
            out_directions[v, 0, 1] = directions[v, 0, 1]
        if phase & END:
            signal = abs(values[v, 0])
            gain = state[v, 0] + p[0] * p[1] * signal
            if signal == 0:
                gain += p[2] * (p[3] - gain)
            state[v, 0] = min(max(gain, p[4]), p[5])


class History(NodeType):
    name = "history"
    description = "Scales its input by a gain that habit raises or accommodation lowers."
    Params = HistoryParams
    kernel = staticmethod(history)

    def routes(self, params: Any) -> tuple[tuple[str, str], ...]:
        return (("in", "out"),)

    def pack(self, prepared: HistoryParams) -> np.ndarray:
        sign = 1.0 if prepared.mode == "habit" else -1.0
        low, high = prepared.bounds
        values = [sign, prepared.rate, prepared.recovery, prepared.initial, low, high]
        return np.array(values, dtype=np.float64)

    def initial_state(self, prepared: HistoryParams, count: int) -> np.ndarray:
        return np.full((count, 1), prepared.initial)
