"""Turning body-frame motor forces into the velocities one motion step moves by (paper 2.2).

Two laws, chosen per level:

- ``first_order`` (the paper's): velocity is force over mass, ``v = F / m``, and angular
  velocity torque over moment, ``w = tau / I``, with ``tau = p x F``. Nothing keeps moving once
  the motors stop.
- ``newtonian``: forces accelerate, ``dv/dt = F / m - c_lin v`` and ``dw/dt = tau / I - c_ang w``,
  with the damping rates ``c`` per second, stepped as ``v' = v exp(-c dt) + F dt / m``.

When motion happens: the paper's loop is sense, pulse, effectors, motion, all in one step, so
the velocity a step moves by is computed from *that step's* effector values and set on the
bodies before ``pymunk.Space.step`` (whose force and damping are left at zero and one). pymunk
integrates positions first, then finds contacts and solves them, so the contact response of a
step lands in the velocities it leaves behind. The Newtonian law starts from those velocities
and so carries every bounce on. The first-order law has no momentum, but it keeps the response
of the contacts a body is in: what the solver changed, ``v_after - v_set``, summed over the
steps of an unbroken contact, is added to ``F / m`` while the body touches something solid and
forgotten once it touches nothing, so a body driving into a wall is held at it (or, with an
elastic contact, thrown back) instead of sinking into it. Speeds are held to the
level's ``max_speed`` (world units per second) and ``max_angular_speed`` (degrees per second).
"""

from __future__ import annotations

import math

import numpy as np

from vehicles.level.schema import WorldSpec

SPACE_DAMPING = 1.0  # pymunk keeps v * damping**dt: 1 keeps the velocity the step was given


class Dynamics:
    """Velocities for pymunk from body-frame pushes, for one world's settings.

    Args:
        world: the level's world settings.
        mass: ``(B,)`` body masses.
        moment: ``(B,)`` moments of inertia.
    """

    space_damping = SPACE_DAMPING

    def __init__(self, world: WorldSpec, mass: np.ndarray, moment: np.ndarray) -> None:
        self.first_order = world.dynamics == "first_order"
        self.dt = world.time_step
        self.mass = mass
        self.moment = moment
        self.max_speed = world.max_speed
        self.max_spin = math.radians(world.max_angular_speed)
        self.linear_keep = math.exp(-world.linear_damping * self.dt)
        self.angular_keep = math.exp(-world.angular_damping * self.dt)
        # First-order law: what the contact solver changed in the last step (world frame).
        self.contact_velocity = np.zeros((len(mass), 2))
        self.contact_spin = np.zeros(len(mass))
        self._set_velocity = np.zeros((len(mass), 2))
        self._set_spin = np.zeros(len(mass))

    def splice(self, keep: np.ndarray, mass: np.ndarray, moment: np.ndarray) -> None:
        """Keep the bodies ``keep`` and append bodies of ``mass`` and ``moment`` (new bodies
        start with no contact memory)."""
        self.mass = np.concatenate((self.mass[keep], mass))
        self.moment = np.concatenate((self.moment[keep], moment))
        fresh = np.zeros((len(mass), 2))
        self.contact_velocity = np.concatenate((self.contact_velocity[keep], fresh))
        self._set_velocity = np.concatenate((self._set_velocity[keep], fresh))
        self.contact_spin = np.concatenate((self.contact_spin[keep], fresh[:, 0]))
        self._set_spin = np.concatenate((self._set_spin[keep], fresh[:, 0]))

    def velocities(
        self,
        body_force: np.ndarray,
        body_torque: np.ndarray,
        angle: np.ndarray,
        velocity: np.ndarray,
        angular_velocity: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """World-frame velocity ``(B, 2)`` and angular velocity ``(B,)`` to move by this step.

        Args:
            body_force: ``(B, 2)`` summed motor force, body frame.
            body_torque: ``(B,)`` summed motor torque.
            angle: ``(B,)`` headings, radians.
            velocity: ``(B, 2)`` velocities left by the last step, world frame, units/s.
            angular_velocity: ``(B,)`` angular velocities left by the last step, radians/s.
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
            # the motors' velocity is held to the maximum before the contacts act on it
            target_v, target_w = self._held(
                world_force / self.mass[:, None], body_torque / self.moment
            )
            target_v = target_v + self.contact_velocity
            target_w = target_w + self.contact_spin
        else:
            target_v = velocity * self.linear_keep + world_force * dt / self.mass[:, None]
            target_w = angular_velocity * self.angular_keep + body_torque * dt / self.moment
        target_v, target_w = self._held(target_v, target_w)
        self._set_velocity, self._set_spin = target_v, target_w
        return target_v, target_w

    def _held(self, velocity: np.ndarray, spin: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Velocities held to ``max_speed`` and spins to ``max_angular_speed``."""
        velocity = velocity.copy()
        speed = np.hypot(velocity[:, 0], velocity[:, 1])
        too_fast = speed > self.max_speed
        velocity[too_fast] *= (self.max_speed / speed[too_fast])[:, None]
        return velocity, np.clip(spin, -self.max_spin, self.max_spin)

    def after_step(
        self, velocity: np.ndarray, angular_velocity: np.ndarray, touching: np.ndarray
    ) -> None:
        """Note the contact response of the step just taken (used by the first-order law).

        Args:
            velocity: ``(B, 2)`` velocities after the pymunk step, world frame.
            angular_velocity: ``(B,)`` angular velocities after it, radians/s.
            touching: ``(B,)`` how many solid contacts each body is in after the step.
        """
        held = touching > 0
        self.contact_velocity = np.where(
            held[:, None], self.contact_velocity + velocity - self._set_velocity, 0.0
        )
        self.contact_spin = np.where(
            held, self.contact_spin + angular_velocity - self._set_spin, 0.0
        )

    def placed(self, body: int) -> None:
        """Forget the contact response of a body put somewhere by hand."""
        self.contact_velocity[body] = 0.0
        self.contact_spin[body] = 0.0
        self._set_velocity[body] = 0.0
        self._set_spin[body] = 0.0

    def carry_over(self, old: Dynamics) -> None:
        """Keep another law's contact memory (when the clock changes mid-run)."""
        self.contact_velocity, self.contact_spin = old.contact_velocity, old.contact_spin
        self._set_velocity, self._set_spin = old._set_velocity, old._set_spin
