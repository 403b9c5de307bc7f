"""The world: one level brought to life, stepped at a fixed motion time step.

A motion step (``world.time_step`` seconds) is:

1. sense: every sensor is read from the bodies' poses at the start of the step;
2. think: ``ticks_per_step`` network ticks run on those readings (the world does not move
   between the ticks of one step, so the readings stay the same), each pulsing the nodes until
   they settle (paper 3);
3. act: effector values from the last tick set colours and motor forces, and the dynamics law
   turns the forces into the velocities of this step (:mod:`vehicles.world.dynamics`);
4. move: one ``pymunk.Space.step`` moves every body by those velocities and solves the contacts
   it meets (their response carries into the next step), then the goal is checked.

So a stimulus sensed at the start of a step moves the body in that same step. Each contact's
restitution follows the rule in :mod:`vehicles.world.collisions`.

All randomness comes from ``World.rng``, seeded from the level (or the seed given), so the same
level, seed and commands give the same run bit for bit; :meth:`World.state_hash` fingerprints
the whole state to prove it. The world imports nothing of pygame: a front end reads its
state and calls its commands.
"""

from __future__ import annotations

import copy
import hashlib
import math
import time
import weakref
from collections.abc import Mapping

import numpy as np
import pymunk

from vehicles.internals import copy_space
from vehicles.level.schema import (
    LevelSpec,
)
from vehicles.network.evaluator import Evaluator
from vehicles.network.model import Network
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import NodeType
from vehicles.schema_types import rgb_colour
from vehicles.sensing.bank import DISTANCE
from vehicles.world.changes import WorldChanges
from vehicles.world.collisions import CollisionLog, ContactResponse, release
from vehicles.world.goal import GoalMonitor, GoalStatus, counted_side
from vehicles.world.keyframes import drive, pose_at
from vehicles.world.objects import (
    WorldObject,
    build_objects,
    level_networks,
    world_restitution,
)
from vehicles.world.readout import PartsReadout, WorldReadout
from vehicles.world.rows import WorldRows


class _PhaseClock:
    """Adds the seconds since the last lap to ``profile[phase]``; does nothing without one."""

    def __init__(self, profile: dict[str, float] | None) -> None:
        self.profile = profile
        self.last = time.perf_counter() if profile is not None else 0.0

    def lap(self, phase: str) -> None:
        if self.profile is None:
            return
        now = time.perf_counter()
        self.profile[phase] = self.profile.get(phase, 0.0) + now - self.last
        self.last = now


class World(WorldRows, WorldChanges):
    """A running level.

    ``level`` is the level as the player has edited it: the start state that Reset returns to
    and that saving writes (:mod:`vehicles.level.edit`). Every change goes through a method
    below, called by a command (:mod:`vehicles.commands`), and changes the live state in place:
    time, velocities, signals and node states and the generator go on.

    Args:
        level: a level as the level reader gives it (:mod:`vehicles.level.io`: validated,
            vehicles' own networks as forks).
        seed: overrides the level's seed.
        registry: node types by name.

    Raises:
        ValueError: a vehicle carries a network of its own (a level the reader did not give).
    """

    def __init__(
        self,
        level: LevelSpec,
        seed: int | None = None,
        registry: Mapping[str, NodeType] = NODE_TYPES,
    ) -> None:
        if any(v.network is not None for v in level.vehicles):
            raise ValueError("a vehicle's own network is read as a fork: load the level first")
        self.level = level
        #: The level this run started from (``level`` follows the player's edits).
        self.origin = level
        self.spec = level.world
        self.seed = level.world.seed if seed is None else seed
        self.rng = np.random.default_rng(self.seed)
        self.space = pymunk.Space(threaded=False)
        weakref.finalize(self, release, self.space)  # freed with the world (collisions.release)
        self.space.gravity = (0.0, 0.0)
        self.objects: list[WorldObject] = build_objects(level, self.space)
        self.networks: dict[str, Network] = level_networks(level)
        #: The blueprint of every fork in use (networks not named after a blueprint or prop).
        self.fork_blueprints = {name: fork.blueprint for name, fork in level.forks.items()}
        self.collisions = CollisionLog(self.space, {})
        self.contact_response = ContactResponse(self.space, world_restitution(self.spec))
        self.evaluator = Evaluator([], registry, self.spec.max_pulses)
        self.goal: GoalMonitor | None = None
        #: Collisions of vehicles with solids so far, counted when the level has no goal (a
        #: goal's monitor counts its own vehicles').
        self.vehicle_collisions = 0
        #: Counts changes to which objects exist; a front end redraws its caches when it moves.
        self.revision = 0
        #: The commands applied to this run, as ``(step, data)`` (see vehicles.commands).
        self.journal: list[tuple[int, dict]] = []
        self.step_count = 0
        self._time_offset = 0.0  # seconds, carried over when the time step changes
        #: Present time minus simulated time, seconds (set by the player, paper 3).
        self.present_offset = 0.0
        #: Set to a dict to have each step add its seconds per phase (sense, think, act, move).
        self.profile: dict[str, float] | None = None
        self._build()
        if self.keyframed:
            self.set_present(0.0)  # keyframed objects start on their keyframes

    @property
    def time(self) -> float:
        """Simulated time, seconds."""
        return self._time_offset + self.step_count * self.spec.time_step

    @property
    def goal_status(self) -> GoalStatus | None:
        return self.goal.status if self.goal is not None else None

    @property
    def decided(self) -> bool:
        """Whether the goal has been met or failed (never, for a level without a goal)."""
        return self.goal is not None and self.goal.status.state != "running"

    def step(self, count: int = 1) -> None:
        """Advance ``count`` motion steps."""
        for _ in range(count):
            self._step()

    def _step(self) -> None:
        bodies = self.bodies
        clock = _PhaseClock(self.profile)
        self.sensors.read(bodies.position, bodies.angle)
        clock.lap("sense")
        for _ in range(self.spec.ticks_per_step):
            self.evaluator.tick(
                self.sensors.values, self.sensors.directions, self.effectors.inputs, self.rng
            )
        clock.lap("think")
        effectors = self.effectors
        push, turn = effectors.act()
        if effectors.has_colour:
            for body, rgb in effectors.colour_changes():
                self.shapes.set_colour(body, rgb)
                self.moving[body].colour = rgb_colour(tuple(rgb))
        velocity, spin = self.dynamics.velocities(
            push, turn, bodies.angle, bodies.velocity, bodies.angular_velocity
        )
        bodies.set_velocities(velocity, spin)
        if self._may_keyframe:  # keyframed bodies: the velocity that lands on the keyframe
            self._drive_keyframed()
        clock.lap("act")
        self.collisions.begin_step(self.step_count + 1)
        self.space.step(self.spec.time_step)
        clock.lap("move")
        self.step_count += 1
        self._observe()
        self.dynamics.after_step(
            bodies.velocity, bodies.angular_velocity, self.collisions.body_contacts
        )
        events = self.collisions.events
        if self.goal is not None:
            self.goal.update(self.shapes, bodies.position, self.time, events, self.solid_names)
        elif events:
            solid, vehicles = self.solid_names, self._vehicle_names
            self.vehicle_collisions += sum(
                counted_side(e, vehicles, solid) is not None for e in events
            )
        clock.lap("observe")

    @property
    def present_time(self) -> float:
        """The time keyframes are read at (paper 3's present time), seconds."""
        return self.time + self.present_offset

    @property
    def keyframed(self) -> list[WorldObject]:
        """The moving objects under keyframe control."""
        return [o for o in self._may_keyframe if o.control == "keyframes"]

    def _drive_keyframed(self) -> None:
        """Set each keyframed body's velocity so this step ends on its keyframed pose."""
        dt = self.spec.time_step
        then = self.present_time + dt
        for obj in self.keyframed:
            body = obj.pm_body
            assert body is not None
            velocity, spin = drive(body.position, body.angle, pose_at(obj.keyframes, then), dt)
            body.velocity, body.angular_velocity = velocity, spin

    def _observe(self) -> None:
        self.bodies.read()
        self.shapes.update(self.bodies.position, self.bodies.angle)

    def _sense_now(self) -> None:
        """Read every sensor where the bodies are now, after a change between steps (an
        object added, removed or moved): what the panels show before the next step is what
        that step will sense. Reading draws nothing from the generator."""
        self.sensors.read(self.bodies.position, self.bodies.angle)

    def readout(self) -> WorldReadout:
        """The read-only view the front end draws from (see :mod:`vehicles.world.readout`)."""
        bank, eff = self.sensors, self.effectors
        nearness = 1.0 - bank.values / np.maximum(bank.range_max, 1e-12)
        sensed = np.where(bank.kind == DISTANCE, nearness, bank.values)
        motor_intensity = np.abs(eff.values) / np.maximum(eff.limit, 1e-12)
        acted = np.where(eff.motor, motor_intensity, eff.values)
        sensors = PartsReadout(
            body=bank.body,
            local_position=bank.local_position,
            local_angle=bank.orientation,
            value=bank.values,
            intensity=np.clip(np.nan_to_num(sensed), 0.0, 1.0),
            backward=np.zeros(bank.count, dtype=bool),
            motor=np.zeros(bank.count, dtype=bool),
        )
        effectors = PartsReadout(
            body=eff.body,
            local_position=eff.local_position,
            local_angle=np.arctan2(eff.local_direction[:, 1], eff.local_direction[:, 0]),
            value=eff.values,
            intensity=np.clip(np.nan_to_num(acted), 0.0, 1.0),
            backward=eff.motor & (eff.values >= 0),
            motor=eff.motor,
        )
        b = self.bodies
        return WorldReadout(
            self.time,
            self.step_count,
            b.position,
            b.angle,
            b.velocity,
            b.angular_velocity,
            sensors,
            effectors,
        )

    @property
    def registry(self) -> Mapping[str, NodeType]:
        """The node types this world's networks are built from, by name."""
        return self.evaluator.registry

    def network_signals(self, name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A vehicle's signals after the last tick, as copies: its network's output slots
        (sensors first, then node outputs, in :class:`~vehicles.network.ports.PortMap`
        order), node input slots, and each effector's summed input."""
        group, row = self.evaluator.group_of(self.by_name[name].controller)
        return (
            group.outputs[row].copy(),
            group.inputs[row].copy(),
            group.effector_inputs[row].copy(),
        )

    def name_of_shape(self, shape: pymunk.Shape) -> str:
        """The object name of one of the space's shapes."""
        return self.collisions.name_of(shape)

    def sensor_values(self, name: str) -> dict[str, float]:
        obj = self.by_name[name]
        start = obj.sensor_start
        return {s.name: float(self.sensors.values[start + k]) for k, s in enumerate(obj.sensors)}

    def effector_values(self, name: str) -> dict[str, float]:
        obj = self.by_name[name]
        start = obj.effector_start
        return {
            e.name: float(self.effectors.values[start + k]) for k, e in enumerate(obj.effectors)
        }

    def pose(self, name: str) -> tuple[tuple[float, float], float]:
        """World-frame position and heading (degrees) of an object."""
        obj = self.by_name[name]
        if not obj.moves:
            return obj.position, obj.heading
        p = self.bodies.position[obj.body_index]
        return (float(p[0]), float(p[1])), math.degrees(float(self.bodies.angle[obj.body_index]))

    def copy(self) -> World:
        """An independent copy of the whole world (space, signals, node states, generator).

        The copy and the original, given the same commands, run the same from here on: exactly
        when no two solid shapes touch, and during a contact too unless, after the copy, a body
        touches several things in one step (chipmunk solves those contacts in the order of its
        shape index, which a copy builds anew) or two shapes that have just separated touch
        again within the space's collision persistence; then they differ in the last digits
        of the contact solver's result at first (:func:`vehicles.internals.copy_space`, and
        the measured difference in :mod:`vehicles.explain.ghost`). Specs, networks and
        compiled networks are shared: they never change.
        """
        memo: dict[int, object] = {}
        copy_space(self.space, memo)  # pymunk's own copy, cheaper (vehicles.internals)
        twin = copy.deepcopy(self, memo)
        weakref.finalize(twin, release, twin.space)  # freed with the copy (collisions.release)
        for obj in twin.moving:  # a copied pymunk body has an id of its own
            if obj.pm_body is not None:
                obj.body_id = obj.pm_body.id
        return twin

    def state_hash(self) -> str:
        """SHA-256 of the whole state: bodies, colours, network signals and states, generator."""
        digest = hashlib.sha256()
        b = self.bodies
        for array in (b.position, b.angle, b.velocity, b.angular_velocity, self.shapes.rgb):
            digest.update(np.ascontiguousarray(array).tobytes())
        for group in self.evaluator.groups:
            digest.update(np.asarray(group.members).tobytes())
            digest.update(group.outputs.tobytes())
            for state in group.states:
                if state is not None:
                    digest.update(state.tobytes())
        digest.update(repr(self.rng.bit_generator.state).encode())
        digest.update(str(self.step_count).encode())
        if self.present_offset:  # the present time, once the player has set it
            digest.update(repr(self.present_offset).encode())
        return digest.hexdigest()
