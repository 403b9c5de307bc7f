"""A small read-only view of a running world, for drawing and inspecting it.

The front end reads a world only through :meth:`World.readout` (and the per-object readings
:meth:`World.pose`, :meth:`World.sensor_values`, :meth:`World.effector_values` and
:meth:`World.network_signals`), never through the sensor bank, the effector bank or the
evaluator. Arrays are the world's own current values: read them, do not write them.

Frames and units: positions are world frame, world units; ``angle`` is radians,
counter-clockwise from the world x axis. Parts (sensors, effectors) are given in their body's
frame, with :func:`vehicles.world.frames.body_to_world` to place them on (possibly
interpolated) body poses.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PartsReadout:
    """Sensors or effectors of every body.

    Attributes:
        body: ``(P,)`` row of each part's body in :attr:`WorldReadout.position`.
        local_position: ``(P, 2)`` body-frame points, world units.
        local_angle: ``(P,)`` body-frame axis (a sensor's orientation, an effector's
            direction), radians.
        value: ``(P,)`` the current reading or effector value, in the level's units.
        intensity: ``(P,)`` 0 to 1, how strongly it feels or acts (paper 3's intensity lines):
            a distance sensor's nearness ``1 - reading / maximum range``, a proximity or
            quality sensor's reading, a motor's ``|value| / limit``, a colour effector's value.
        backward: ``(P,)`` True where the line is drawn against the axis (a pushing motor's
            jet points backward).
        motor: ``(P,)`` True for motors (effectors only; all False for sensors).
    """

    body: np.ndarray
    local_position: np.ndarray
    local_angle: np.ndarray
    value: np.ndarray
    intensity: np.ndarray
    backward: np.ndarray
    motor: np.ndarray

    @property
    def count(self) -> int:
        return len(self.body)


@dataclass(frozen=True)
class WorldReadout:
    """The moving bodies' poses and every part's intensity, after the last step.

    Attributes:
        time: simulated seconds.
        step: motion steps since the run began.
        position: ``(B, 2)`` world-frame centres of the moving bodies, in world body order.
        angle: ``(B,)`` their headings, radians.
        velocity: ``(B, 2)`` world-frame velocities, units per second.
        angular_velocity: ``(B,)`` radians per second, counter-clockwise.
        sensors: every sensor.
        effectors: every effector.
    """

    time: float
    step: int
    position: np.ndarray
    angle: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray
    sensors: PartsReadout
    effectors: PartsReadout
