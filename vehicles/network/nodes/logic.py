"""The logic nodes (paper 2.3): and, or, not, on real values.

A zero input is false, any other value true. The output is ``value`` (default 1) when the
node's condition holds and 0 when it does not. ``and`` and ``or`` have ``inputs`` ports
``in0, in1, ...`` (default 2); ``not`` has one, ``in``. The three share the kernel
:func:`logic`.
"""

from __future__ import annotations

from typing import Annotated, Any, ClassVar

import numpy as np
from pydantic import BaseModel, Field

from vehicles.jit import inlined
from vehicles.network.registry import PULSE, NodeType
from vehicles.schema_types import Number, Spec

MAX_LOGIC_INPUTS = 8  # inputs of one and/or node


class NotParams(Spec):
    value: Number = 1.0


class GateParams(NotParams):
    inputs: Annotated[int, Field(strict=True, ge=1, le=MAX_LOGIC_INPUTS)] = 2


AND, OR, NOT = 0.0, 1.0, 2.0  # the condition, as packed


@inlined
def logic(p, values, directions, state, draws, out, out_directions, phase):
    """And, or and not for every vehicle (row). ``p``: ``[condition, value, inputs]``."""
    if not phase & PULSE:
        return
    condition, n = p[0], int(p[2])
    for v in range(values.shape[0]):
        any_true = False
        all_true = True
        for i in range(n):
            if values[v, i] != 0:
                any_true = True
            else:
                all_true = False
        if condition == AND:
            truth = all_true
        elif condition == OR:
            truth = any_true
        else:
            truth = not any_true
        out[v, 0] = p[1] if truth else 0.0
        out_directions[v, 0, 0] = 0.0
        out_directions[v, 0, 1] = 0.0


class _Gate(NodeType):
    Params: ClassVar[type[BaseModel]] = GateParams
    condition: ClassVar[float] = AND
    kernel = staticmethod(logic)

    def inputs(self, params: Any) -> tuple[str, ...]:
        return tuple(f"in{i}" for i in range(params.inputs))

    def pack(self, prepared: Any) -> np.ndarray:
        return np.array([self.condition, prepared.value, len(self.inputs(prepared))])


class And(_Gate):
    name = "and"
    description = "Outputs its value when every input is non-zero, else 0."


class Or(_Gate):
    name = "or"
    description = "Outputs its value when any input is non-zero, else 0."
    condition = OR


class Not(_Gate):
    name = "not"
    description = "Outputs its value when its input is zero, else 0."
    Params = NotParams
    condition = NOT

    def inputs(self, params: Any) -> tuple[str, ...]:
        return ("in",)
