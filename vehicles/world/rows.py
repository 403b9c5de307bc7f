"""Where every object's rows are in the world's arrays (bodies, shapes, sensors, effectors,
the evaluator's controllers, the dynamics): built once when a world is made, and spliced in
place when objects come and go, so nothing else is rebuilt (a property test compares the
spliced arrays with a fresh build: ``tests/test_world_edits_agree.py``).

:class:`WorldRows` is a part of :class:`~vehicles.world.world.World` (its methods are the
world's).
"""

from __future__ import annotations

import math

import numpy as np

from vehicles.level.schema import EffectorSpec, SensorSpec
from vehicles.network.evaluator import Controller, Evaluator
from vehicles.sensing.bank import SensorBank
from vehicles.sensing.shapes import ShapeEntry, ShapeTable
from vehicles.world.bodies import BodyIO
from vehicles.world.dynamics import Dynamics
from vehicles.world.effectors import EffectorBank
from vehicles.world.goal import GoalMonitor
from vehicles.world.objects import WALL_NAMES, WorldObject
from vehicles.world.state import WorldState

SOLID_ROLES = ("wall", "obstacle", "prop", "vehicle")


def effector_push(effectors: tuple[EffectorSpec, ...]) -> np.ndarray:
    """``(E, 2)``: forward force and torque per unit value of each effector (colour: none)."""
    push = np.zeros((len(effectors), 2))
    for i, e in enumerate(effectors):
        if e.kind == "motor":
            dx, dy = math.cos(math.radians(e.direction)), math.sin(math.radians(e.direction))
            push[i] = (dx, e.position[0] * dy - e.position[1] * dx)
    return push


class WorldRows(WorldState):
    """The world's arrays over its objects: building and splicing them."""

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

    def _note_roles(self) -> None:
        """Which objects are solid and which are vehicles (after objects came or went)."""
        self.solid_names = {o.name for o in self.objects if o.role in SOLID_ROLES}
        self._vehicle_names = {o.name for o in self.moving if o.role == "vehicle"}

    def _number_bodies(self) -> None:
        """Tell the collision log each moving body's row (after bodies came or went)."""
        rows = {o.pm_shape: o.body_index for o in self.moving if o.pm_shape is not None}
        self.collisions.number_bodies(rows, len(self.moving))

    def _note_keyframed(self) -> None:
        """Index the moving objects for the per-step bookkeeping: which are under keyframe
        control (so each step looks only at those, and at any put under it later, see
        :meth:`set_control`)."""
        self._may_keyframe = [o for o in self.moving if o.control == "keyframes"]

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
