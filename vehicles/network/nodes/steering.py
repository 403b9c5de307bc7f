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
   urgency (1 for love and hate; for avoid, both parts scale by an urgency that grows from 0
   at the edge of its range, see :mod:`vehicles.network.nodes.avoid`) if its motor's torque
   turns the body the way it should turn. Which motor does what comes from the wiring
   (:class:`~vehicles.network.registry.NodeContext`), so any motor layout works.

With no input counting, every output is 0 and the turning memory is cleared.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Any

import numpy as np
from pydantic import Field, field_validator

from vehicles.network.registry import NodeContext, NodeType
from vehicles.schema_types import Number, Spec

MAX_STEERING_PORTS = 8  # inputs (and outputs) of one steering node
NOT_TURNING, TURN_LEFT, TURN_RIGHT = 0.0, 1.0, -1.0
BEHIND = math.radians(45.0)  # a goal this close to straight behind keeps the turn under way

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


class SteeringNode(NodeType):
    """Base of love, hate and avoid; subclasses say which way to go and how strongly."""

    Params = SteeringParams
    one_to_one = True
    uses_directions = True
    steers = True  # its outputs' turning signs come from the wiring (checked by the ports)
    away = False

    def inputs(self, params: Any) -> tuple[str, ...]:
        return tuple(f"in{i}" for i in range(params.ports))

    def outputs(self, params: Any) -> tuple[str, ...]:
        return tuple(f"out{i}" for i in range(params.ports))

    def prepare(self, params: Any, context: NodeContext) -> Steering:
        return Steering(
            params=params,
            forward_sign=np.sign(context.push[:, 0]),
            turn_sign=np.sign(context.push[:, 1]),
            threshold=math.radians(params.angular_threshold),
            away=self.away,
        )

    def initial_state(self, prepared: Steering, count: int) -> np.ndarray:
        # column 0: the turn of the last tick (committed); column 1: this tick's (scratch)
        return np.zeros((count, 2))

    def end_tick(self, prepared, values, outputs, state):
        state[:, 0] = state[:, 1]

    def strength(self, prepared: Steering, values: np.ndarray) -> np.ndarray:
        """``(V, n)`` how strongly each input counts (0 where it does not)."""
        low, high = prepared.params.range
        counts = (values >= low) & (values <= high) & (values != 0)
        return np.where(counts, np.abs(values), 0.0)

    def urgency(self, prepared: Steering, values: np.ndarray, strength: np.ndarray) -> np.ndarray:
        """``(V,)`` how hard to turn: 1 for love and hate whenever an input counts."""
        return (strength.sum(axis=1) > 0).astype(np.float64)

    def forward_urgency(self, urgency: np.ndarray) -> np.ndarray:
        """``(V,)`` how hard to push forward: 1 for love and hate (avoid: its urgency)."""
        return np.ones_like(urgency)

    def pulse(self, prepared, values, directions, state):
        strength = self.strength(prepared, values)
        summed = (strength[:, :, None] * directions).sum(axis=1)
        bearing = np.arctan2(summed[:, 1], summed[:, 0])
        if prepared.away:
            bearing = opposite(bearing)
        urgency = self.urgency(prepared, values, strength)
        sensed = (urgency > 0) & (np.hypot(summed[:, 0], summed[:, 1]) > 0)
        turn = _relay(bearing, state[:, 0], prepared.threshold)
        turn = np.where(sensed, turn, NOT_TURNING)
        state[:, 1] = turn
        p = prepared.params
        helps = (turn[:, None] * prepared.turn_sign[None, :]) > 0
        forward = self.forward_urgency(urgency)[:, None]
        out = p.forward_scale * prepared.forward_sign[None, :] * forward + (
            p.revolute_scale * urgency[:, None] * helps
        )
        return out * sensed[:, None], directions


def opposite(bearing: np.ndarray) -> np.ndarray:
    """The bearing turned half a circle, kept within (-pi, pi]."""
    return np.where(bearing > 0, bearing - math.pi, bearing + math.pi)


def _relay(error: np.ndarray, previous: np.ndarray, threshold: float) -> np.ndarray:
    """Turn +1 (left) above +threshold, -1 below -threshold, else as before (hysteresis).

    A turn already under way also goes on while the goal lies nearly behind (within
    :data:`BEHIND` of 180 degrees), where left and right are equally good and the sign of the
    error flips with every small wobble: without this, a vehicle facing a wall squarely would
    dither instead of turning away.
    """
    turning = previous != NOT_TURNING
    keep = np.where(turning, previous, np.sign(error))
    behind = turning & (np.abs(error) > math.pi - BEHIND)
    if threshold <= 0:
        return np.where(behind, previous, np.sign(error))
    turn = np.where(error > threshold, TURN_LEFT, np.where(error < -threshold, TURN_RIGHT, keep))
    return np.where(behind, previous, turn)


class Love(SteeringNode):
    name = "love"
    description = "Steers toward the stimulus its sensors feel, pushing forward while it does."


class Hate(SteeringNode):
    name = "hate"
    description = "Steers away from the stimulus its sensors feel, pushing forward while it does."
    away = True
