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
from typing import Literal

import numpy as np
import pymunk
from pydantic import ValidationError

from vehicles.errors import InputError, Problem
from vehicles.internals import copy_space
from vehicles.level.budget import network_refusal, network_size, work_problems
from vehicles.level.checks import check_speed
from vehicles.level.edit import (
    ObjectKind,
    Placeable,
    with_changed_object,
    with_networks,
    with_object,
    without_object,
)
from vehicles.level.schema import (
    ControlMode,
    EffectorSpec,
    KeyframeSpec,
    LevelSpec,
    SensorSpec,
    VehicleSpec,
    WorldSpec,
)
from vehicles.network.evaluator import Controller, Evaluator
from vehicles.network.model import Network
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import NodeType, problems_from_validation
from vehicles.schema_types import colour_rgb, rgb_colour
from vehicles.sensing.bank import DISTANCE, SensorBank
from vehicles.sensing.shapes import ShapeEntry, ShapeTable
from vehicles.world.bodies import BodyIO
from vehicles.world.collisions import CollisionLog, ContactResponse, release
from vehicles.world.dynamics import Dynamics
from vehicles.world.effectors import EffectorBank
from vehicles.world.goal import GoalMonitor, GoalStatus, counted_side
from vehicles.world.keyframes import drive, pose_at
from vehicles.world.objects import (
    PROP_KEY_PREFIX,
    WALL_NAMES,
    WorldObject,
    build_objects,
    build_obstacle,
    build_prop,
    build_region,
    build_vehicle,
    level_networks,
    set_body_control,
    world_restitution,
)
from vehicles.world.readout import PartsReadout, WorldReadout

SOLID_ROLES = ("wall", "obstacle", "prop", "vehicle")


def effector_push(effectors: tuple[EffectorSpec, ...]) -> np.ndarray:
    """``(E, 2)``: forward force and torque per unit value of each effector (colour: none)."""
    push = np.zeros((len(effectors), 2))
    for i, e in enumerate(effectors):
        if e.kind == "motor":
            dx, dy = math.cos(math.radians(e.direction)), math.sin(math.radians(e.direction))
            push[i] = (dx, e.position[0] * dy - e.position[1] * dx)
    return push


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


class World:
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

    def _build(self) -> None:
        """Every array over the objects, from ``objects`` and the bodies in the space."""
        self.by_name = {o.name: o for o in self.objects}
        self.moving = [o for o in self.objects if o.role in ("prop", "vehicle")]
        sensors: list[tuple[int, SensorSpec]] = []
        effectors: list[tuple[int, EffectorSpec]] = []
        controllers: list[Controller] = []
        for index, obj in enumerate(self.moving):
            obj.body_index = index
            if not (obj.sensors or obj.effectors):
                continue
            obj.controller = len(controllers)
            obj.sensor_start, obj.effector_start = len(sensors), len(effectors)
            sensors += [(index, s) for s in obj.sensors]
            effectors += [(index, e) for e in obj.effectors]
            controllers.append(self._controller_for(obj))
        self._note_keyframed()
        self.shapes = ShapeTable([self._shape_entry(o) for o in self.objects])
        self.sensors = SensorBank(sensors, self.shapes, self.spec.size)
        self.effectors = EffectorBank(effectors, len(self.moving))
        self.effectors.enabled = np.array(
            [o.behaviour for o in self.moving if o.has_network for _ in o.effectors],
            dtype=bool,
        ).reshape(-1)
        self.evaluator = Evaluator(controllers, self.evaluator.registry, self.spec.max_pulses)
        mass = np.array([o.mass for o in self.moving], dtype=np.float64)
        moment = np.array([o.moment for o in self.moving], dtype=np.float64)
        self.dynamics = Dynamics(self.spec, mass, moment)
        self.space.damping = self.dynamics.space_damping
        self.bodies = BodyIO(self.space, np.array([o.body_id for o in self.moving], np.uintp))
        self.collisions.name_shapes(
            {o.pm_shape: o.name for o in self.objects if o.pm_shape is not None}
        )
        self._number_bodies()
        for o in self.objects:
            if o.pm_shape is not None:
                self.contact_response.set_own(o.pm_shape, o.own_restitution)
        self._note_roles()
        self.goal = self._goal_monitor(None)
        self._observe()
        self._sense_now()

    def _controller_for(self, obj: WorldObject) -> Controller:
        """How the evaluator sees a body with sensors or effectors (``sensor_start`` and
        ``effector_start`` set)."""
        return Controller(
            blueprint=obj.blueprint or f"prop:{obj.name}",
            sensors=tuple(s.name for s in obj.sensors),
            effectors=tuple(e.name for e in obj.effectors),
            sensor_index=np.arange(obj.sensor_start, obj.sensor_start + len(obj.sensors)),
            effector_index=np.arange(obj.effector_start, obj.effector_start + len(obj.effectors)),
            network=self.networks[obj.network_key],
            effector_push=effector_push(obj.effectors),
            network_key=obj.network_key,
            name=obj.name,
        )

    def _enter(self, obj: WorldObject) -> None:
        """Add a built object (its body and shape already in the space) to every array, as the
        last object and, if it moves, the last body: nothing else is rebuilt."""
        self.objects.append(obj)
        self.by_name[obj.name] = obj
        if obj.pm_shape is not None:
            self.collisions.name_shape(obj.pm_shape, obj.name)
            self.contact_response.set_own(obj.pm_shape, obj.own_restitution)
        bodies = len(self.moving)
        same = np.arange(bodies)
        moving = obj.role in ("prop", "vehicle")
        if moving:
            obj.body_index = bodies
            self.moving.append(obj)
            if obj.sensors or obj.effectors:
                obj.controller = len(self.evaluator.controllers)
                obj.sensor_start, obj.effector_start = self.sensors.count, self.effectors.count
        self.shapes.splice(np.arange(len(self.shapes.names)), same, [self._shape_entry(obj)])
        if moving:
            b = obj.body_index
            self.sensors.splice(np.arange(self.sensors.count), same, [(b, s) for s in obj.sensors])
            self.effectors.splice(
                np.arange(self.effectors.count),
                same,
                bodies + 1,
                [(b, e) for e in obj.effectors],
            )
            self.effectors.enabled[obj.effector_start :] = obj.behaviour
            self.dynamics.splice(same, np.array([obj.mass]), np.array([obj.moment]))
            if obj.has_network:
                self.evaluator.append(self._controller_for(obj))
        else:
            self.sensors.refresh_shapes()
        self._after_change()

    def _leave(self, obj: WorldObject) -> None:
        """Take an object out of every array (its body and shape already out of the space);
        the rows after it move up, nothing else is rebuilt."""
        row = next(i for i, o in enumerate(self.objects) if o is obj)
        self.objects.pop(row)
        del self.by_name[obj.name]
        if obj.pm_shape is not None:
            self.collisions.forget(obj.pm_shape)
            self.contact_response.forget(obj.pm_shape)
        keep_shapes = np.flatnonzero(np.arange(len(self.shapes.names)) != row)
        bodies = len(self.moving)
        body_map = np.arange(bodies)
        b = obj.body_index
        if b < 0:
            self.shapes.splice(keep_shapes, body_map)
            self.sensors.refresh_shapes()
            self._after_change()
            return
        body_map[b] = -1
        body_map[b + 1 :] -= 1
        self.moving.pop(b)
        sn, en = (len(obj.sensors), len(obj.effectors)) if obj.has_network else (0, 0)
        for later in self.moving[b:]:
            later.body_index -= 1
            if obj.has_network and later.controller > obj.controller:
                later.controller -= 1
                later.sensor_start -= sn
                later.effector_start -= en
        self.shapes.splice(keep_shapes, body_map)
        keep_sensors = np.ones(self.sensors.count, dtype=bool)
        keep_effectors = np.ones(self.effectors.count, dtype=bool)
        if obj.has_network:
            keep_sensors[obj.sensor_start : obj.sensor_start + sn] = False
            keep_effectors[obj.effector_start : obj.effector_start + en] = False
            self.evaluator.remove(obj.controller, (obj.sensor_start, sn), (obj.effector_start, en))
        self.sensors.splice(np.flatnonzero(keep_sensors), body_map)
        self.effectors.splice(np.flatnonzero(keep_effectors), body_map, bodies - 1)
        self.dynamics.splice(np.flatnonzero(body_map >= 0), np.zeros(0), np.zeros(0))
        self._after_change()

    def _after_change(self) -> None:
        """What follows any change to which objects there are."""
        self.bodies = BodyIO(self.space, np.array([o.body_id for o in self.moving], np.uintp))
        self._number_bodies()
        self._note_keyframed()
        self._note_roles()
        self.goal = self._goal_monitor(self.goal)
        self.revision += 1
        self._observe()
        self._sense_now()

    # -- stepping ------------------------------------------------------------------------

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

    def _note_roles(self) -> None:
        """Which objects are solid and which are vehicles (after objects came or went)."""
        self.solid_names = {o.name for o in self.objects if o.role in SOLID_ROLES}
        self._vehicle_names = {o.name for o in self.moving if o.role == "vehicle"}

    def _number_bodies(self) -> None:
        """Tell the collision log each moving body's row (after bodies came or went)."""
        rows = {o.pm_shape: o.body_index for o in self.moving if o.pm_shape is not None}
        self.collisions.number_bodies(rows, len(self.moving))

    @property
    def present_time(self) -> float:
        """The time keyframes are read at (paper 3's present time), seconds."""
        return self.time + self.present_offset

    @property
    def keyframed(self) -> list[WorldObject]:
        """The moving objects under keyframe control."""
        return [o for o in self._may_keyframe if o.control == "keyframes"]

    def _note_keyframed(self) -> None:
        """Index the moving objects for the per-step bookkeeping: which are under keyframe
        control (so each step looks only at those, and at any put under it later, see
        :meth:`set_control`)."""
        self._may_keyframe = [o for o in self.moving if o.control == "keyframes"]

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

    # -- changes (each called by a command, which has checked it) ----------------------------

    def add_object(self, kind: ObjectKind, spec: Placeable, index: int | None = None) -> None:
        """Add an obstacle, region, prop or vehicle (of a blueprint, running its blueprint's
        network) to the running world and to its start level. The spec must be valid and its
        name new; a vehicle's blueprint must exist."""
        space, world = self.space, self.spec
        if kind == "obstacle":
            obj = build_obstacle(world, spec, space)  # type: ignore[arg-type]
        elif kind == "region":
            obj = build_region(spec, space)  # type: ignore[arg-type]
        elif kind == "prop":
            obj = build_prop(world, spec, space)  # type: ignore[arg-type]
            self.networks[obj.network_key] = obj.network
        else:
            vehicle: VehicleSpec = spec  # type: ignore[assignment]
            vehicle = vehicle.model_copy(update={"network": None, "fork": None})
            obj = build_vehicle(self.level, vehicle, space, self.networks[vehicle.blueprint])
            spec = vehicle
        self.level = with_object(self.level, kind, spec, index)
        self._enter(obj)

    def remove_object(self, name: str) -> None:
        """Take a placed object out of the running world and out of its start level."""
        obj = self.by_name[name]
        if obj.role == "wall":
            raise KeyError(f"{name} is a border wall")
        removed = [x for x in (obj.pm_body, obj.pm_shape) if x is not None]
        if obj.pm_body is self.space.static_body or obj.pm_body is None:
            removed = [obj.pm_shape] if obj.pm_shape is not None else []
        self.space.remove(*removed)
        self._leave(obj)
        if obj.role == "prop":
            self.networks.pop(obj.network_key, None)
        self.level = without_object(self.level, name)
        if obj.network_key in self.fork_blueprints:
            self._forget_unused_forks()
            self._write_networks()

    def set_behaviour(self, name: str, on: bool) -> None:
        """Put a moving object under behavioural control (its network drives its effectors) or
        take it off (a free body; its sensors still read). From the next step on."""
        self.set_control(name, "behaviour" if on else "free")

    def set_control(self, name: str, mode: ControlMode) -> None:
        """Drive a moving object by its network (``behaviour``), not at all (``free``) or by
        its keyframes (``keyframes``: a kinematic body, which must have keyframes). From the
        next step on; a body leaving keyframe control starts at rest."""
        obj = self.by_name[name]
        obj.control = mode
        if mode == "keyframes" and obj not in self._may_keyframe:
            self._may_keyframe.append(obj)
        set_body_control(obj)
        if obj.has_network:
            on = mode == "behaviour"
            self.effectors.enabled[obj.effector_start : obj.effector_start + len(obj.effectors)] = (
                on
            )
        self.level = with_changed_object(
            self.level,
            name,
            behaviour=mode != "free",
            control="keyframes" if mode == "keyframes" else None,
        )
        self._observe()

    def set_keyframes(self, name: str, keyframes: tuple[KeyframeSpec, ...]) -> None:
        """Give a moving object keyframes (its poses at present times), in increasing time."""
        obj = self.by_name[name]
        obj.keyframes = tuple(keyframes)
        self.level = with_changed_object(self.level, name, keyframes=obj.keyframes or None)

    def set_present(self, time: float) -> None:
        """Set the present time (seconds) keyframes are read at; keyframed objects jump to
        their poses then, at rest."""
        self.present_offset = time - self.time
        for obj in self.keyframed:
            body = obj.pm_body
            assert body is not None
            x, y, heading = pose_at(obj.keyframes, time)
            body.position, body.angle = (x, y), math.radians(heading)
            body.velocity, body.angular_velocity = (0.0, 0.0), 0.0
            self.space.reindex_shapes_for_body(body)
        self._observe()
        self._sense_now()

    def network_key_of(self, name: str) -> str:
        """The name of the network a vehicle or prop runs (its blueprint's, a fork's)."""
        return self.by_name[name].network_key

    def sharing(self, key: str) -> list[str]:
        """The objects that run the network ``key``, in world order."""
        return [o.name for o in self.moving if o.network_key == key]

    def set_network(
        self, name: str, network: Network, scope: Literal["vehicle", "blueprint"] = "vehicle"
    ) -> None:
        """Rewire a vehicle (``scope="vehicle"``: it runs a fork of its own, named after it) or
        every vehicle that shares its network (``scope="blueprint"``). Takes effect at the next
        network tick.

        Raises:
            KeyError: no controlled object of that name.
            InputError: the network does not fit the blueprint; nothing changes.
        """
        obj = self.by_name[name]
        if not obj.has_network:
            raise KeyError(f"{name} has no network")
        key = obj.network_key
        if scope == "vehicle" and obj.role == "vehicle" and self.sharing(key) != [name]:
            key = name
        self.set_keyed_network(key, network, [name] if key != obj.network_key else None)

    def set_keyed_network(
        self, key: str, network: Network, members: list[str] | None = None
    ) -> None:
        """Make ``key`` name ``network`` and have ``members`` run it (by default, the objects
        already running ``key``). A vehicle that leaves a fork no one else runs drops it.

        Raises:
            InputError: the network does not fit the members' blueprint, or running it would
                put the world's work per step over the budget; nothing changes.
        """
        sharers = self.sharing(key)
        already = set(sharers)
        joining = [n for n in members or () if n not in already]
        names = sharers + joining
        added = sum(network_size(network) - network_size(self.by_name[n].network) for n in names)
        refusal = network_refusal(self.level, len(names), network_size(network), added)
        if refusal:
            raise InputError("<world>", [Problem((), refusal)])
        rows = [self.by_name[n].controller for n in names]
        if rows:
            self.evaluator.set_network(rows, network, key)
        self.networks[key] = network
        for n in names:
            self.by_name[n].network = network
            self.by_name[n].network_key = key
        if names and key not in self.level.blueprints and not key.startswith(PROP_KEY_PREFIX):
            self.fork_blueprints[key] = self.by_name[names[0]].blueprint or ""
        self._forget_unused_forks()
        self._write_networks({n: key for n in joining})

    def _forget_unused_forks(self) -> None:
        used = {o.network_key for o in self.objects} | set(self.level.blueprints)
        for key in [k for k in self.networks if k not in used]:
            del self.networks[key]
            self.fork_blueprints.pop(key, None)

    def _write_networks(self, moved: Mapping[str, str] | None = None) -> None:
        """Write the networks back into the start level; ``moved``: vehicles whose network key
        changed, with the new key."""
        self.level = with_networks(self.level, self.networks, self.fork_blueprints, moved)

    def set_colour(self, name: str, colour: str, start: bool = True) -> None:
        """Change a moving object's colour quality (``#rrggbb``); others' sensors see it. With
        ``start`` it is also the colour it starts with."""
        obj = self.by_name[name]
        if not obj.moves:
            raise KeyError(f"{name} is fixed; its colour cannot change")
        obj.colour = colour
        self.shapes.set_colour(obj.body_index, np.array(colour_rgb(colour)))
        if not start:
            return
        if obj.role == "vehicle" and self.level.blueprints[obj.blueprint or ""].colour == colour:
            self.level = with_changed_object(self.level, name, colour=None)
        else:
            self.level = with_changed_object(self.level, name, colour=colour)

    def replace_sensor(self, blueprint: str, index: int, sensor: SensorSpec) -> None:
        """Give every vehicle of a blueprint a changed sensor (same name) from the next step."""
        old = self.level.blueprints[blueprint].sensors[index]
        if sensor.name != old.name:
            raise ValueError("a sensor keeps its name (the network refers to it)")
        self._replace_part(blueprint, "sensors", index, sensor)
        rows = [o.sensor_start + index for o in self.moving if o.blueprint == blueprint]
        self.sensors.replace(np.array(rows, dtype=np.intp), sensor)

    def replace_effector(self, blueprint: str, index: int, effector: EffectorSpec) -> None:
        """Give every vehicle of a blueprint a changed effector (same name and kind)."""
        old = self.level.blueprints[blueprint].effectors[index]
        if (effector.name, effector.kind) != (old.name, old.kind):
            raise ValueError("an effector keeps its name and kind (the network refers to it)")
        self._replace_part(blueprint, "effectors", index, effector)
        mine = [o for o in self.moving if o.blueprint == blueprint and o.has_network]
        rows = np.array([o.effector_start + index for o in mine], dtype=np.intp)
        self.effectors.replace(rows, effector)
        if mine:
            push = effector_push(mine[0].effectors)  # the same for every vehicle of a blueprint
            self.evaluator.set_effector_push({o.controller: push for o in mine})

    def _replace_part(self, blueprint: str, table: str, index: int, spec: object) -> None:
        old = self.level.blueprints[blueprint]
        parts = list(getattr(old, table))
        parts[index] = spec
        new = old.model_copy(update={table: tuple(parts)})
        self.level = self.level.model_copy(
            update={"blueprints": {**self.level.blueprints, blueprint: new}}
        )
        for o in self.moving:
            if o.blueprint == blueprint:
                setattr(o, table, tuple(parts))

    def retime(
        self,
        time_step: float | None = None,
        ticks_per_step: int | None = None,
        max_pulses: int | None = None,
    ) -> None:
        """Change the motion time step (seconds), the network ticks per motion step or the
        largest number of pulses per tick.

        Raises:
            InputError: the new clock breaks the level's checks (for example a step so long
                that bodies could tunnel); nothing changes.
        """
        changes = {
            k: v
            for k, v in (
                ("time_step", time_step),
                ("ticks_per_step", ticks_per_step),
                ("max_pulses", max_pulses),
            )
            if v is not None
        }
        data = self.spec.model_dump(mode="json", by_alias=True, exclude_none=True)
        data.update(changes)
        try:
            spec = WorldSpec.model_validate(data)
        except ValidationError as exc:
            raise InputError("<world>", problems_from_validation(exc, ("world",))) from None
        level = self.level.model_copy(update={"world": spec})
        problems = check_speed(level) + work_problems(level)
        if problems:
            raise InputError("<world>", problems)
        elapsed = self.time
        self.level, self.spec = level, level.world
        self.evaluator.max_pulses = self.spec.max_pulses
        dynamics = Dynamics(self.spec, self.dynamics.mass, self.dynamics.moment)
        dynamics.carry_over(self.dynamics)
        self.dynamics = dynamics
        self.space.damping = self.dynamics.space_damping
        self._time_offset = elapsed - self.step_count * self.spec.time_step

    def network_of(self, name: str) -> Network:
        """The network a vehicle or prop runs."""
        return self.networks[self.by_name[name].network_key]

    def move(
        self,
        name: str,
        position: tuple[float, float],
        heading: float | None = None,
        keep_start: bool = False,
    ) -> None:
        """Place a moving object at a world position (and heading, degrees), at rest. Before
        the first step (unless ``keep_start``) this is also where it starts; later it is a
        nudge of the run alone."""
        obj = self.by_name[name]
        if obj.pm_body is None or not obj.moves:
            raise KeyError(f"{name} cannot be moved")
        obj.pm_body.position = position
        if heading is not None:
            obj.pm_body.angle = math.radians(heading)
        obj.pm_body.velocity = (0.0, 0.0)
        obj.pm_body.angular_velocity = 0.0
        self.dynamics.placed(obj.body_index)
        self.space.reindex_shapes_for_body(obj.pm_body)
        self._observe()
        self._sense_now()
        if self.step_count == 0 and not keep_start:
            pose: dict[str, object] = {"position": (float(position[0]), float(position[1]))}
            if heading is not None:
                pose["heading"] = float(heading)
            self.level = with_changed_object(self.level, name, **pose)

    def refresh_bodies(self) -> None:
        """Read the bodies' state again after a change made to them directly."""
        self._observe()

    # -- reading -------------------------------------------------------------------------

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

    # -- building ------------------------------------------------------------------------

    def _shape_entry(self, obj: WorldObject) -> ShapeEntry:
        return ShapeEntry(
            name=obj.name,
            shape=obj.shape,
            body=obj.body_index,
            solid=obj.role in SOLID_ROLES,
            colour=obj.colour,
            tags=obj.tags,
            position=obj.position,
            heading_rad=math.radians(obj.heading),
            wall=WALL_NAMES.index(obj.name) if obj.role == "wall" else -1,
        )

    def _goal_monitor(self, previous: GoalMonitor | None) -> GoalMonitor | None:
        """The goal's monitor over the vehicles there are now; what ``previous`` had seen
        (vehicles that reached the region, the outcome) carries over."""
        goal = self.level.goal
        if goal is None or goal.region not in self.shapes.names:
            return None
        counted = [
            (o.name, o.body_index)
            for o in self.moving
            if o.role == "vehicle"
            and (goal.vehicles is None or o.name in goal.vehicles)
            and (goal.blueprint is None or o.blueprint == goal.blueprint)
        ]
        region_row = self.shapes.names.index(goal.region)
        monitor = GoalMonitor(goal, counted, region_row)
        if previous is not None:
            monitor.carry_over(previous)
        return monitor
