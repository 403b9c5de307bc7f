"""Steering nodes (paper 2.3): love and hate, and the machinery avoid shares with them.

Inputs and outputs are ordered and one to one: input i comes from a sensor, output i goes (often
through an arbitrate node) to a motor. Every output is computed from *all* the inputs and the
direction vectors that ride with them (body frame, from the sensors):

1. An input counts when its value lies within ``range = [minimum, maximum]`` and is not zero.
2. The stimulus direction is the sum of the counting inputs' directions weighted by their
   values; its bearing (radians, counter-clockwise from the body's +x) is the direction to go
   for love, and that plus 180 degrees for hate (and avoid).
3. Turning is a relay with hysteresis of ``angular_threshold`` degrees: turn left while the
   error exceeds +threshold, right below -threshold, and inside the band keep turning the way it
   was turning (also while the goal is nearly straight behind, where left and right tie).
   Threshold 0 corrects at once, flipping every step (jittery); a large threshold lets the
   error swing to the other side before the turn reverses (a zig-zag). The turning
   direction is the node's state, kept per vehicle and changed once per network tick.
4. Output i is ``forward_scale`` times the sign of the forward push its motor gives (so a
   positive push always drives the body forward), plus ``revolute_scale`` times the node's
   urgency (1 for love and hate; for avoid, both parts scale by an urgency that grows from 1
   at the edge of its range, see :mod:`vehicles.network.nodes.avoid`) if its motor's torque
   turns the body the way it should turn. Which motor does what comes from the wiring
   (:class:`~vehicles.network.registry.NodeContext`), so any motor layout works.

With no input counting, every output is 0 and the turning memory is cleared.

The law is one compiled kernel, :func:`steer`, shared by love, hate and avoid: its parameters
(:class:`SteeringNode.pack`) say which way to go and how the urgency is found. Its reference
loop (``benchmarks/reference.py``) computes every expression in the same order, so the two agree
to the last bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Any

import numpy as np
from pydantic import Field, field_validator

from vehicles.jit import helper, inlined
from vehicles.network.registry import END, PULSE, NodeContext, NodeType
from vehicles.schema_types import Number, Spec

MAX_STEERING_PORTS = 8  # inputs (and outputs) of one steering node
NOT_TURNING, TURN_LEFT, TURN_RIGHT = 0.0, 1.0, -1.0
BEHIND = math.radians(45.0)  # a goal this close to straight behind keeps the turn under way
# The packed parameters (SteeringNode.pack): a header, then per port the signs of its motor.
P_PORTS, P_LOW, P_HIGH, P_FORWARD, P_REVOLUTE, P_THRESHOLD, P_AWAY, P_AVOID, P_STEEPNESS = range(9)
P_SIGNS = 9  # forward signs from here, then turn signs

Ports = Annotated[int, Field(strict=True, ge=1, le=MAX_STEERING_PORTS)]
Threshold = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0, le=180)]


class SteeringParams(Spec):
    ports: Ports = 2
    range: tuple[Number, Number] = (0.0, 1.0e9)
    forward_scale: Number = 1.0
    revolute_scale: Number = 1.0
    angular_threshold: Threshold = 0.0

    @field_validator("range")
    @classmethod
    def _ordered(cls, value: tuple[float, float]) -> tuple[float, float]:
        if value[1] < value[0]:
            raise ValueError(f"maximum {value[1]:g} is below minimum {value[0]:g}")
        return value


@dataclass(frozen=True)
class Steering:
    """Prepared parameters: per output the forward sign and the turn it helps (+1 left)."""

    params: Any
    forward_sign: np.ndarray  # (n,)
    turn_sign: np.ndarray  # (n,)
    threshold: float  # radians
    away: bool  # steer away from the stimulus (hate, avoid)


@inlined
def _sign(x: float) -> float:
    return 1.0 if x > 0 else (-1.0 if x < 0 else 0.0)


@inlined
def relay(error: float, previous: float, threshold: float) -> float:
    """Turn +1 (left) above +threshold, -1 below -threshold, else as before (hysteresis).

    A turn already under way also goes on while the goal lies nearly behind (within
    :data:`BEHIND` of 180 degrees), where left and right are equally good and the sign of the
    error flips with every small wobble: without this, a vehicle facing a wall squarely would
    dither instead of turning away.
    """
    turning = previous != NOT_TURNING
    keep = previous if turning else _sign(error)
    behind = turning and abs(error) > math.pi - BEHIND
    if threshold <= 0:
        return previous if behind else _sign(error)
    if error > threshold:
        turn = TURN_LEFT
    elif error < -threshold:
        turn = TURN_RIGHT
    else:
        turn = keep
    return previous if behind else turn


@inlined
def steer(p, values, directions, state, draws, out, out_directions, phase):
    """Love, hate and avoid for every vehicle (row) of a group (see the module docstring and
    :mod:`vehicles.network.nodes.avoid`). State: ``[turn of the last tick, this tick's]``.

    The loops over vehicles are inside the helpers called here, never around a call: numba
    counts a reference to every array handed to an inlined function, so a call per vehicle
    would cost a dozen atomic operations per vehicle."""
    if phase & PULSE:
        _steer_pulse(p, values, directions, state, out, out_directions)
    if phase & END:
        for v in range(values.shape[0]):
            state[v, 0] = state[v, 1]


@helper
def _steer_pulse(p, values, directions, state, out, out_directions):
    n = int(p[P_PORTS])
    low, high = p[P_LOW], p[P_HIGH]
    avoid = p[P_AVOID] > 0
    for v in range(values.shape[0]):
        sx = 0.0
        sy = 0.0
        urgency = 0.0
        for i in range(n):
            x = values[v, i]
            if avoid:
                counts = x >= low and x < high  # the growth out of range is not needed
                strength = math.exp(p[P_STEEPNESS] * (1.0 - x / high)) if counts else 0.0
                urgency = max(urgency, strength)
            else:
                strength = abs(x) if (x >= low and x <= high and x != 0) else 0.0
                if strength > 0:
                    urgency = 1.0
            if i == 0:
                sx = strength * directions[v, i, 0]
                sy = strength * directions[v, i, 1]
            else:
                sx += strength * directions[v, i, 0]
                sy += strength * directions[v, i, 1]
        sensed = urgency > 0 and math.hypot(sx, sy) > 0
        turn = NOT_TURNING
        if sensed:  # the bearing only matters then (and atan2 is dear)
            bearing = math.atan2(sy, sx)
            if p[P_AWAY] > 0:
                bearing = bearing - math.pi if bearing > 0 else bearing + math.pi
            turn = relay(bearing, state[v, 0], p[P_THRESHOLD])
        state[v, 1] = turn
        forward = urgency if avoid else 1.0
        on = 1.0 if sensed else 0.0
        for i in range(n):
            helps = 1.0 if turn * p[P_SIGNS + n + i] > 0 else 0.0
            value = p[P_FORWARD] * p[P_SIGNS + i] * forward + p[P_REVOLUTE] * urgency * helps
            out[v, i] = value * on
            out_directions[v, i, 0] = directions[v, i, 0]
            out_directions[v, i, 1] = directions[v, i, 1]


class SteeringNode(NodeType):
    """Base of love, hate and avoid; subclasses say which way to go and how strongly."""

    Params = SteeringParams
    one_to_one = True
    uses_directions = True
    steers = True  # its outputs' turning signs come from the wiring (checked by the ports)
    away = False
    avoids = False  # the urgency grows as distances shrink (avoid) rather than being 1
    kernel = staticmethod(steer)

    def inputs(self, params: Any) -> tuple[str, ...]:
        return tuple(f"in{i}" for i in range(params.ports))

    def outputs(self, params: Any) -> tuple[str, ...]:
        return tuple(f"out{i}" for i in range(params.ports))

    def output_count(self, prepared: Steering) -> int:
        return int(prepared.params.ports)

    def prepare(self, params: Any, context: NodeContext) -> Steering:
        return Steering(
            params=params,
            forward_sign=np.sign(context.push[:, 0]),
            turn_sign=np.sign(context.push[:, 1]),
            threshold=math.radians(params.angular_threshold),
            away=self.away,
        )

    def pack(self, prepared: Steering) -> np.ndarray:
        p = prepared.params
        header = [
            p.ports,
            p.range[0],
            p.range[1],
            p.forward_scale,
            p.revolute_scale,
            prepared.threshold,
            float(prepared.away),
            float(self.avoids),
            getattr(p, "steepness", 0.0),
        ]
        return np.concatenate((header, prepared.forward_sign, prepared.turn_sign)).astype(
            np.float64
        )

    def initial_state(self, prepared: Steering, count: int) -> np.ndarray:
        # column 0: the turn of the last tick (committed); column 1: this tick's (scratch)
        return np.zeros((count, 2))


class Love(SteeringNode):
    name = "love"
    description = "Steers toward the stimulus its sensors feel, pushing forward while it does."


class Hate(SteeringNode):
    name = "hate"
    description = "Steers away from the stimulus its sensors feel, pushing forward while it does."
    away = True
