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
(avoid only turns; make it negative to brake). The law is the steering kernel
(:func:`vehicles.network.nodes.steering.steer`) with the urgency above.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from vehicles.network.nodes.steering import SteeringNode, SteeringParams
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
    avoids = True
