"""The avoid node (paper 2.3): like hate, fed by distance, growing exponentially when close.

Its inputs are distances (from distance sensors). An input counts when it is within ``range``
(its maximum ``R`` is the distance at which avoidance starts; beyond it the outputs vanish). The
nearer an object, the harder the node pushes: its *urgency* is

    ``u = exp(steepness * (1 - d / R)) - 1``

where ``d`` is the smallest counting distance: 0 at the edge of the range (so the outputs grow
continuously from nothing as an object comes into range), ``exp(steepness) - 1`` at contact, and
going up exponentially as ``d`` shrinks (paper 2.3). Both parts of every output scale by it:
output i is ``u * (forward_scale * forward sign + revolute_scale * [its motor turns the body
away])``. The direction to steer away from is that of the inputs, each weighted by its own
``u``. Turning follows :mod:`vehicles.network.nodes.steering`; ``forward_scale`` defaults to 0
(avoid only turns; make it negative to brake).
"""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import Field

from vehicles.network.nodes.steering import Steering, SteeringNode, SteeringParams
from vehicles.schema_types import Number

DEFAULT_AVOID_RANGE = 100.0  # world units


class AvoidParams(SteeringParams):
    range: tuple[Number, Number] = (0.0, DEFAULT_AVOID_RANGE)
    forward_scale: Number = 0.0
    steepness: Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0, le=20)] = 3.0


class Avoid(SteeringNode):
    name = "avoid"
    description = "Steers away from near objects, harder and harder as their distance shrinks."
    Params = AvoidParams
    away = True

    def strength(self, prepared: Steering, values: np.ndarray) -> np.ndarray:
        low, high = prepared.params.range
        counts = (values >= low) & (values < high)
        growth = np.expm1(prepared.params.steepness * (1.0 - values / high))
        return np.where(counts, growth, 0.0)

    def urgency(self, prepared: Steering, values: np.ndarray, strength: np.ndarray) -> np.ndarray:
        return strength.max(axis=1, initial=0.0)

    def forward_urgency(self, urgency: np.ndarray) -> np.ndarray:
        return urgency
