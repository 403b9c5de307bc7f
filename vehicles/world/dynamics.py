"""Turning body-frame motor forces into what the pymunk step integrates (paper 2.2).

Two laws, chosen per level:

- ``first_order`` (the paper's): velocity is force over mass, ``v = F / m``, and angular
  velocity torque over moment, ``w = tau / I``, with ``tau = p x F``. Nothing keeps moving once
  the motors stop.
- ``newtonian``: forces accelerate, ``dv/dt = F / m - c_lin v`` and ``dw/dt = tau / I - c_ang w``,
  with the damping rates ``c`` per second.

Both are handed to pymunk as a force and a torque for its own velocity update (which runs inside
the step, before the contact solver, so collision response is never overwritten): the space's
damping is set so that pymunk's update ``v' = v d^dt + F dt / m`` lands exactly on the law. Speeds
are held to the level's ``max_speed`` (world units per second) and ``max_angular_speed`` (degrees
per second).
"""

from __future__ import annotations

import math

import numpy as np

from vehicles.level.schema import WorldSpec


class Dynamics:
    """Forces and torques for pymunk from body-frame pushes, for one world's settings.

    Args:
        world: the level's world settings.
        mass: ``(B,)`` body masses.
        moment: ``(B,)`` moments of inertia.
    """

    def __init__(self, world: WorldSpec, mass: np.ndarray, moment: np.ndarray) -> None:
        self.first_order = world.dynamics == "first_order"
        self.dt = world.time_step
        self.mass = mass
        self.moment = moment
        self.max_speed = world.max_speed
        self.max_spin = math.radians(world.max_angular_speed)
        # pymunk keeps v * damping**dt of the velocity each step; 0 forgets it entirely.
        self.space_damping = 0.0 if self.first_order else math.exp(-world.linear_damping)
        self.linear_keep = self.space_damping**self.dt
        self.angular_keep = 0.0 if self.first_order else math.exp(-world.angular_damping * self.dt)

    def splice(self, keep: np.ndarray, mass: np.ndarray, moment: np.ndarray) -> None:
        """Keep the bodies ``keep`` and append bodies of ``mass`` and ``moment``."""
        self.mass = np.concatenate((self.mass[keep], mass))
        self.moment = np.concatenate((self.moment[keep], moment))

    def forces(
        self,
        body_force: np.ndarray,
        body_torque: np.ndarray,
        angle: np.ndarray,
        velocity: np.ndarray,
        angular_velocity: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """World-frame force ``(B, 2)`` and torque ``(B,)`` to apply for one step.

        Args:
            body_force: ``(B, 2)`` summed motor force, body frame.
            body_torque: ``(B,)`` summed motor torque.
            angle: ``(B,)`` headings, radians.
            velocity: ``(B, 2)`` current velocities, world frame.
            angular_velocity: ``(B,)`` current angular velocities, radians per second.
        """
        c, s = np.cos(angle), np.sin(angle)
        world_force = np.stack(
            (
                c * body_force[:, 0] - s * body_force[:, 1],
                s * body_force[:, 0] + c * body_force[:, 1],
            ),
            axis=1,
        )
        dt = self.dt
        if self.first_order:
            target_v = world_force / self.mass[:, None]
            target_w = body_torque / self.moment
        else:
            target_v = velocity * self.linear_keep + world_force * dt / self.mass[:, None]
            target_w = angular_velocity * self.angular_keep + body_torque * dt / self.moment
        speed = np.hypot(target_v[:, 0], target_v[:, 1])
        too_fast = speed > self.max_speed
        target_v[too_fast] *= (self.max_speed / speed[too_fast])[:, None]
        target_w = np.clip(target_w, -self.max_spin, self.max_spin)
        # pymunk then computes v' = v * linear_keep + F * dt / m; solve for F.
        force = (target_v - velocity * self.linear_keep) * self.mass[:, None] / dt
        torque = (target_w - angular_velocity * self.linear_keep) * self.moment / dt
        return force, torque
