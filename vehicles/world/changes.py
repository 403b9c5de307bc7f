"""The changes a command makes to a running world: objects added and removed, control modes,
keyframes and the present time, networks and forks, colours, sensors and effectors, the
clock, moves. Each changes the live state in place (time, velocities, signals and node states
and the generator go on) and writes the start level it implies (:mod:`vehicles.level.edit`).
A command checks its change first (:mod:`vehicles.commands`).

:class:`WorldChanges` is a part of :class:`~vehicles.world.world.World` (its methods are the
world's).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Literal

import numpy as np
from pydantic import ValidationError

from vehicles.errors import InputError, Problem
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
    SensorSpec,
    VehicleSpec,
    WorldSpec,
)
from vehicles.network.model import Network
from vehicles.network.registry import problems_from_validation
from vehicles.schema_types import colour_rgb
from vehicles.world.dynamics import Dynamics
from vehicles.world.keyframes import pose_at
from vehicles.world.objects import (
    PROP_KEY_PREFIX,
    build_obstacle,
    build_prop,
    build_region,
    build_vehicle,
    set_body_control,
)
from vehicles.world.rows import effector_push
from vehicles.world.state import WorldState


class WorldChanges(WorldState):
    """The world's changes, each called by a command."""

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
