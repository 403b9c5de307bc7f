"""The logic nodes (paper 2.3): and, or, not, on real values.

A zero input is false, any other value true. The output is ``value`` (default 1) when the
node's condition holds and 0 when it does not. ``and`` and ``or`` have ``inputs`` ports
``in0, in1, ...`` (default 2); ``not`` has one, ``in``.
"""

from __future__ import annotations

from typing import Annotated, Any, ClassVar

import numpy as np
from pydantic import BaseModel, Field

from vehicles.network.registry import NodeType
from vehicles.schema_types import Number, Spec

MAX_LOGIC_INPUTS = 8  # inputs of one and/or node


class NotParams(Spec):
    value: Number = 1.0


class GateParams(NotParams):
    inputs: Annotated[int, Field(strict=True, ge=1, le=MAX_LOGIC_INPUTS)] = 2


class _Gate(NodeType):
    Params: ClassVar[type[BaseModel]] = GateParams

    def inputs(self, params: Any) -> tuple[str, ...]:
        return tuple(f"in{i}" for i in range(params.inputs))

    def truth(self, true: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def pulse(self, prepared, values, directions, state):
        out = np.where(self.truth(values != 0), prepared.value, 0.0)
        return out[:, None], np.zeros((len(values), 1, 2))


class And(_Gate):
    name = "and"
    description = "Outputs its value when every input is non-zero, else 0."

    def truth(self, true: np.ndarray) -> np.ndarray:
        return np.asarray(true.all(axis=1))


class Or(_Gate):
    name = "or"
    description = "Outputs its value when any input is non-zero, else 0."

    def truth(self, true: np.ndarray) -> np.ndarray:
        return np.asarray(true.any(axis=1))


class Not(_Gate):
    name = "not"
    description = "Outputs its value when its input is zero, else 0."
    Params = NotParams

    def inputs(self, params: Any) -> tuple[str, ...]:
        return ("in",)

    def truth(self, true: np.ndarray) -> np.ndarray:
        return ~true[:, 0]
