"""Seeing that a run can no longer change: its whole state repeats, and nothing touches.

A world is stepped by a fixed function of its state, so a state that comes back exactly comes
back for ever, and the goal, not met on the way round, is never met: the run will end failed
at the time limit. The audit stops such a run there (most blind networks leave the vehicle
standing still), with the same verdict as running it out.

The state compared every :data:`WINDOW` motion steps is every array a step reads and writes:
the bodies' poses and velocities, the shapes' colours, every network group's signals and node
states, the generator's state (a random node draws every tick, so a world with one never
repeats), the first-order law's contact memory, and the goal monitor's counts. What pymunk
keeps beyond the bodies (cached contacts and their impulses) exists only while shapes touch,
so a repeat counts only when nothing solid touched anything for two windows in a row (no
contact at either end of a window and none begun in it; :data:`WINDOW` is longer than
pymunk's ``collision_persistence`` of 3 steps). A world with
keyframed objects (moved by the clock) is never taken as frozen.
"""

from __future__ import annotations

import numpy as np

from vehicles.world.world import World

WINDOW = 8  # motion steps between two looks at the state


class FrozenWatch:
    """Watches one run: :meth:`frozen` every :data:`WINDOW` motion steps.

    Args:
        world: the run's world.
    """

    def __init__(self, world: World) -> None:
        self.possible = not world.keyframed
        self._begun = -1  # contacts begun at the last look (-1: none yet)
        self._clean_before = False  # whether the window before the last look was untouched
        self._last: bytes | None = None

    def frozen(self, world: World) -> bool:
        """Whether the state now is the state of the last look, with nothing touching in the
        two windows up to now."""
        if not self.possible:
            return False
        log = world.collisions
        clean = log.total == self._begun and not log.contacts
        now = fingerprint(world) if clean else None
        repeated = clean and self._clean_before and now == self._last
        self._last, self._clean_before, self._begun = now, clean, log.total
        return repeated


def fingerprint(world: World) -> bytes:
    """Every part of the state a step depends on, as bytes (the module docstring)."""
    b = world.bodies
    parts = [b.position, b.angle, b.velocity, b.angular_velocity, world.shapes.rgb]
    for group in world.evaluator.groups:
        parts += [group.outputs, group.directions, group.inputs, group.effector_inputs]
        parts.append(group.state)
    dynamics = world.dynamics
    parts += [dynamics.contact_velocity, dynamics.contact_spin]
    goal = world.goal
    if goal is not None:
        parts += [goal.reached, np.array([goal.collisions])]
    data = b"".join(np.ascontiguousarray(p).tobytes() for p in parts)
    return data + repr(world.rng.bit_generator.state).encode()
