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

Both laws run as compiled kernels over every body at once (:func:`velocities`,
:func:`contact_memory`), keeping numpy's order of operations, so runs repeat bit for bit.
"""

from __future__ import annotations

import math

import numpy as np

from vehicles.jit import inlined, kernel
from vehicles.level.schema import WorldSpec

SPACE_DAMPING = 1.0  # pymunk keeps v * damping**dt: 1 keeps the velocity the step was given


#: Below this fraction of the squared top speed, a velocity's squared length (rounded in two
#: products and a sum) proves its ``math.hypot`` (rounded once) is under the top speed.
SLOW_FRACTION = 1.0 - 1e-9
SLOW_SPEED_FLOOR = 1e-100  # below it a squared speed could be subnormal: no shortcut


def slow_square(max_speed: float) -> float:
    """The squared speed under which a velocity surely needs no holding to ``max_speed`` (0,
    so no shortcut, for a top speed so small its square loses precision)."""
    return max_speed * max_speed * SLOW_FRACTION if max_speed > SLOW_SPEED_FLOOR else 0.0


@inlined
def _held(vx: float, vy: float, spin: float, max_speed: float, max_spin: float, slow: float):
    """A velocity held to ``max_speed`` and a spin to ``max_spin`` (``np.clip``'s rule).

    ``math.hypot`` is computed only when the cheap squared length does not already prove the
    velocity slower than ``max_speed`` (``slow``: :func:`slow_square`), which gives the same
    result: such a velocity is never scaled. NaN and overflowing values take the full test.
    """
    if not vx * vx + vy * vy < slow:
        speed = math.hypot(vx, vy)
        if speed > max_speed:
            scale = max_speed / speed
            vx *= scale
            vy *= scale
    spin = spin if (spin > -max_spin or spin != spin) else -max_spin
    spin = spin if (spin < max_spin or spin != spin) else max_spin
    return vx, vy, spin


@kernel
def velocities(
    first_order,
    dt,
    mass,
    moment,
    max_speed,
    max_spin,
    slow,
    linear_keep,
    angular_keep,
    body_force,
    body_torque,
    angle,
    velocity,
    angular_velocity,
    contact_velocity,
    contact_spin,
    set_velocity,
    set_spin,
):
    """The velocity and spin each body moves by this step, into ``set_velocity`` and
    ``set_spin`` (see the module docstring and :meth:`Dynamics.velocities`)."""
    for b in range(mass.shape[0]):
        c = math.cos(angle[b])
        s = math.sin(angle[b])
        fx = c * body_force[b, 0] - s * body_force[b, 1]
        fy = s * body_force[b, 0] + c * body_force[b, 1]
        if first_order:
            # the motors' velocity is held to the maximum before the contacts act on it
            vx, vy, w = _held(
                fx / mass[b], fy / mass[b], body_torque[b] / moment[b], max_speed, max_spin, slow
            )
            vx = vx + contact_velocity[b, 0]
            vy = vy + contact_velocity[b, 1]
            w = w + contact_spin[b]
        else:
            vx = velocity[b, 0] * linear_keep + fx * dt / mass[b]
            vy = velocity[b, 1] * linear_keep + fy * dt / mass[b]
            w = angular_velocity[b] * angular_keep + body_torque[b] * dt / moment[b]
        vx, vy, w = _held(vx, vy, w, max_speed, max_spin, slow)
        set_velocity[b, 0] = vx
        set_velocity[b, 1] = vy
        set_spin[b] = w


@kernel
def contact_memory(
    velocity, spin, touching, set_velocity, set_spin, contact_velocity, contact_spin
):
    """Add what the contact solver changed in the last step to each touching body's memory,
    and forget it for bodies touching nothing (in place)."""
    for b in range(touching.shape[0]):
        if touching[b]:
            contact_velocity[b, 0] = contact_velocity[b, 0] + velocity[b, 0] - set_velocity[b, 0]
            contact_velocity[b, 1] = contact_velocity[b, 1] + velocity[b, 1] - set_velocity[b, 1]
            contact_spin[b] = contact_spin[b] + spin[b] - set_spin[b]
        else:
            contact_velocity[b, 0] = 0.0
            contact_velocity[b, 1] = 0.0
            contact_spin[b] = 0.0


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
        self.dt = float(world.time_step)
        self.mass = mass
        self.moment = moment
        self.max_speed = float(world.max_speed)
        self.max_spin = math.radians(world.max_angular_speed)
        self.slow = slow_square(self.max_speed)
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
        count = len(self.mass)
        set_velocity, set_spin = np.empty((count, 2)), np.empty(count)
        velocities(
            self.first_order,
            self.dt,
            self.mass,
            self.moment,
            self.max_speed,
            self.max_spin,
            self.slow,
            self.linear_keep,
            self.angular_keep,
            body_force,
            body_torque,
            angle,
            velocity,
            angular_velocity,
            self.contact_velocity,
            self.contact_spin,
            set_velocity,
            set_spin,
        )
        self._set_velocity, self._set_spin = set_velocity, set_spin
        return set_velocity, set_spin

    def after_step(
        self, velocity: np.ndarray, angular_velocity: np.ndarray, touching: np.ndarray
    ) -> None:
        """Note the contact response of the step just taken (used by the first-order law).

        Args:
            velocity: ``(B, 2)`` velocities after the pymunk step, world frame.
            angular_velocity: ``(B,)`` angular velocities after it, radians/s.
            touching: ``(B,)`` whether each body touches something solid after the step (or
                how many solid contacts it is in: any nonzero count is touching).
        """
        contact_memory(
            velocity,
            angular_velocity,
            touching,
            self._set_velocity,
            self._set_spin,
            self.contact_velocity,
            self.contact_spin,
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
