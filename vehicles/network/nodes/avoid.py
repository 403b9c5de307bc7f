"""The avoid node (paper 2.3): like hate, fed by distance, growing exponentially when close.

Its inputs are distances (from distance sensors). An input counts when it is within ``range``
(its maximum ``R``, world units, is the distance at which avoidance starts; beyond it the
outputs vanish). The nearer an object, the harder the node pushes: its *urgency* is

    ``u = exp(steepness * (1 - d / R))``

where ``d`` is the smallest counting distance: 1 at the edge of the range, ``exp(steepness)``
at contact, going up exponentially as ``d`` shrinks. Both parts of every output scale by it:
output i is ``u * (forward_scale * forward sign + revolute_scale * [its motor turns the body
away])``. The direction to steer away from is that of the inputs, each weighted by its own
``u``. Turning follows :mod:`vehicles.network.nodes.steering`. The law is the steering kernel
(:func:`vehicles.network.nodes.steering.steer`) with the urgency above.

Why the urgency is 1, not 0, at the edge: the paper's avoid "acts much like hate nodes but
passes output values that go up exponentially as objects approach". Hate answers anything in
its range with its full scale factors; so does avoid at the edge of its range, and more as the
object nears. An avoid signal is then never present without strength, which matters beside
``arbitrate``, where "the presence of an avoid signal takes precedence over all other signals"
(paper 2.3): while avoid speaks the pull toward the goal is off, so avoid itself must move the
vehicle. An urgency fading to 0 at the edge (``exp(...) - 1``) did not: under first-order
motion (``v = F / m``) the speed near the edge shrank with the urgency, each step closed a fixed
fraction of the gap, and the vehicle stopped for ever just inside the range, love switched
off. With 1 at the edge a vehicle inside the range moves at a speed bounded away from zero and
leaves it, or turns, in finite time.

Defaults: ``forward_scale = 0.3``, so that like hate avoid keeps the vehicle under way while it
turns away (with 0 it pivots on one motor, and with arbitrate switching love's push off nothing
else drives it along the obstacle); ``steepness = 2``, so that the forward part at contact
(``0.3 * exp(2)``, about 2.2) stays below the turning part and a motor limit clips the push
into the obstacle before it clips the turn. A negative ``forward_scale`` brakes.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from vehicles.network.nodes.steering import SteeringNode, SteeringParams
from vehicles.schema_types import Number

DEFAULT_AVOID_RANGE = 100.0  # world units
DEFAULT_AVOID_FORWARD = 0.3  # forward push per unit of urgency
DEFAULT_STEEPNESS = 2.0  # urgency at contact: exp(2), about 7.4 times its value at the edge


class AvoidParams(SteeringParams):
    range: tuple[Number, Number] = (0.0, DEFAULT_AVOID_RANGE)
    forward_scale: Number = DEFAULT_AVOID_FORWARD
    steepness: Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0, le=20)] = (
        DEFAULT_STEEPNESS
    )


class Avoid(SteeringNode):
    name = "avoid"
    description = "Steers away from near objects, harder and harder as their distance shrinks."
    Params = AvoidParams
    away = True
    avoids = True
