"""The world's objects as records, and building their pymunk bodies and shapes.

The space is built in one fixed order (walls, obstacles, regions, props, vehicles, each in file
order) with one thread, so the same level always gives the same space and the same run.

Collision response (paper 2.4) is pymunk's, with each contact's restitution chosen by the rule
in :mod:`vehicles.world.collisions`: shapes that follow the world get elasticity
``sqrt(world restitution)`` (so pymunk's product of two gives the world's), and every object that
sets its own ``collision`` or ``restitution`` says so in :attr:`WorldObject.own_restitution`.
Friction is the world's for every contact (each shape carries its square root).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from typing import Any, Literal

import pymunk

from vehicles.level.schema import (
    ControlMode,
    EffectorSpec,
    KeyframeSpec,
    LevelSpec,
    MovingSpec,
    ObstacleSpec,
    Placed,
    PropSpec,
    RegionSpec,
    SensorSpec,
    ShapeSpec,
    VehicleSpec,
    WorldSpec,
)
from vehicles.network.model import Network
from vehicles.world.collisions import REGION

Role = Literal["wall", "obstacle", "region", "prop", "vehicle"]
WALL_NAMES = ("wall_left", "wall_right", "wall_bottom", "wall_top")


@dataclass(eq=False)
class WorldObject:
    """One object of the world.

    Attributes:
        name: unique in the level (walls are ``wall_left`` and so on).
        role: wall, obstacle, region, prop or vehicle.
        shape: its shape spec (None for a wall).
        colour: its current colour quality, ``#rrggbb``.
        tags: its named numeric qualities.
        body_index: its row in the world's moving-body arrays, or -1 for a fixed object.
        controller: its row in the evaluator's controllers, or -1 without effectors.
        blueprint: the vehicle's blueprint name.
        sensors: the sensors' specs (vehicles only).
        effectors: the effectors' specs.
        network: the network it was built with.
        network_key: the name of the network it runs: its blueprint's, a fork's, or for a prop
            ``prop:NAME``; vehicles with the same key share one network.
        control: how it is driven (paper 3): ``behaviour`` (its network drives its
            effectors), ``free`` (a free body: its sensors still read, its effectors push
            nothing) or ``keyframes`` (a kinematic body following ``keyframes``).
        keyframes: poses at times of the present time (:mod:`vehicles.world.keyframes`).
    """

    name: str
    role: Role
    shape: ShapeSpec | None
    colour: str
    tags: dict[str, float]
    position: tuple[float, float] = (0.0, 0.0)
    heading: float = 0.0
    body_index: int = -1
    controller: int = -1
    blueprint: str | None = None
    sensors: tuple[SensorSpec, ...] = ()
    effectors: tuple[EffectorSpec, ...] = ()
    network: Network = field(default_factory=Network)
    mass: float = 0.0
    moment: float = 0.0
    pm_body: pymunk.Body | None = None
    pm_shape: pymunk.Shape | None = None
    sensor_start: int = 0
    effector_start: int = 0
    network_key: str = ""
    body_id: int = 0  # pymunk's Body.id of a moving object, kept (reading it is slow)
    own_restitution: float | None = None  # set when the object overrides the world's response
    control: ControlMode = "behaviour"
    keyframes: tuple[KeyframeSpec, ...] = ()

    def __deepcopy__(self, memo: dict[int, Any]) -> WorldObject:
        """A copy for a copy of its world: its pymunk body and shape copied through ``memo``
        (a world's copy has made them already) and its tags, the one mutable field, anew; the
        rest (names, numbers, specs) is shared."""
        twin = copy.copy(self)
        memo[id(self)] = twin
        twin.pm_body = copy.deepcopy(self.pm_body, memo)
        twin.pm_shape = copy.deepcopy(self.pm_shape, memo)
        twin.tags = dict(self.tags)
        return twin

    @property
    def behaviour(self) -> bool:
        """Under behavioural control: its network drives its effectors."""
        return self.control == "behaviour"

    @behaviour.setter
    def behaviour(self, on: bool) -> None:
        self.control = "behaviour" if on else "free"

    @property
    def moves(self) -> bool:
        """Whether it is a moving body (a vehicle or a prop), not a fixed object."""
        return self.body_index >= 0

    @property
    def has_network(self) -> bool:
        """Whether it runs a network: it has sensors or effectors (a vehicle, a motorised
        prop)."""
        return self.controller >= 0


def world_restitution(world: WorldSpec) -> float:
    """The restitution of a contact between two objects that follow the world."""
    return 0.0 if world.collision == "inelastic" else world.restitution


def own_restitution(world: WorldSpec, mode: str | None, restitution: float | None) -> float | None:
    """An object's own restitution, or None when it sets neither ``collision`` nor
    ``restitution`` (it follows the world). Inelastic is 0; elastic is its restitution, or the
    world's when it gives none."""
    if mode is None and restitution is None:
        return None
    if (mode or world.collision) == "inelastic":
        return 0.0
    return world.restitution if restitution is None else restitution


def make_shape(body: pymunk.Body, spec: ShapeSpec, offset: bool = False) -> pymunk.Shape:
    """A pymunk shape for a spec, in the body's frame."""
    if spec.circle is not None:
        return pymunk.Circle(body, spec.circle)
    return pymunk.Poly(body, list(spec.vertices()))


def moment_for(spec: ShapeSpec, mass: float) -> float:
    if spec.circle is not None:
        return pymunk.moment_for_circle(mass, 0.0, spec.circle)
    return pymunk.moment_for_poly(mass, list(spec.vertices()))


def _add_fixed(space: pymunk.Space, spec: ObstacleSpec | RegionSpec) -> pymunk.Shape:
    """A static body and shape for an obstacle or region, added to the space."""
    body = pymunk.Body(body_type=pymunk.Body.STATIC)
    body.position = spec.position
    body.angle = math.radians(spec.heading)
    shape = make_shape(body, spec.shape)
    space.add(body, shape)
    return shape


def _fixed_object(spec: ObstacleSpec | RegionSpec, role: Role, shape: pymunk.Shape) -> WorldObject:
    return WorldObject(
        spec.name,
        role,
        spec.shape,
        spec.colour,
        dict(spec.tags),
        spec.position,
        spec.heading,
        pm_body=shape.body,
        pm_shape=shape,
    )


PROP_KEY_PREFIX = "prop:"


def prop_key(name: str) -> str:
    """The network key of a prop (props never share a network)."""
    return f"{PROP_KEY_PREFIX}{name}"


def vehicle_key(vehicle: VehicleSpec) -> str:
    """The network key of a vehicle as a level gives it (see :class:`WorldObject`)."""
    return vehicle.fork if vehicle.fork is not None else vehicle.blueprint


def build_walls(world: WorldSpec, space: pymunk.Space) -> list[WorldObject]:
    """The four border walls, just outside the world, as static shapes."""
    friction = math.sqrt(world.friction)
    objects: list[WorldObject] = []
    width, height = world.size
    t = world.wall_thickness
    wall_boxes = (
        (-t / 2, height / 2, t, height + 2 * t),
        (width + t / 2, height / 2, t, height + 2 * t),
        (width / 2, -t / 2, width + 2 * t, t),
        (width / 2, height + t / 2, width + 2 * t, t),
    )
    for name, (x, y, w, h) in zip(WALL_NAMES, wall_boxes, strict=True):
        wall = pymunk.Poly(
            space.static_body,
            [
                (x - w / 2, y - h / 2),
                (x + w / 2, y - h / 2),
                (x + w / 2, y + h / 2),
                (x - w / 2, y + h / 2),
            ],
        )
        wall.elasticity = math.sqrt(world_restitution(world))
        wall.friction = friction
        space.add(wall)
        objects.append(
            WorldObject(name, "wall", None, world.wall_colour, {"wall": 1.0}, pm_shape=wall)
        )
    return objects


def build_obstacle(world: WorldSpec, obstacle: ObstacleSpec, space: pymunk.Space) -> WorldObject:
    solid = _add_fixed(space, obstacle)
    solid.elasticity = math.sqrt(world_restitution(world))
    solid.friction = math.sqrt(world.friction)
    obj = _fixed_object(obstacle, "obstacle", solid)
    obj.own_restitution = own_restitution(world, obstacle.collision, obstacle.restitution)
    return obj


def build_region(region: RegionSpec, space: pymunk.Space) -> WorldObject:
    area = _add_fixed(space, region)
    area.sensor = True  # passed through, seen only by quality sensors
    area.collision_type = REGION  # no collision handler calls into Python for its pairs
    return _fixed_object(region, "region", area)


def build_prop(world: WorldSpec, prop: PropSpec, space: pymunk.Space) -> WorldObject:
    obj = _build_mover(world, prop, prop, "prop", space)
    obj.network, obj.network_key = prop.network, prop_key(prop.name)
    _set_control(obj, prop)
    return obj


def build_vehicle(
    level: LevelSpec, vehicle: VehicleSpec, space: pymunk.Space, network: Network
) -> WorldObject:
    """A vehicle of its blueprint, running ``network`` (the one its network key names)."""
    blueprint = level.blueprints[vehicle.blueprint]
    obj = _build_mover(level.world, vehicle, blueprint, "vehicle", space)
    obj.colour = vehicle.colour or blueprint.colour
    obj.blueprint = vehicle.blueprint
    obj.sensors = tuple(blueprint.sensors)
    obj.network, obj.network_key = network, vehicle_key(vehicle)
    _set_control(obj, vehicle)
    return obj


def _set_control(obj: WorldObject, spec: PropSpec | VehicleSpec) -> None:
    obj.control, obj.keyframes = spec.control_mode, tuple(spec.keyframes or ())
    set_body_control(obj)


def set_body_control(obj: WorldObject) -> None:
    """Make the object's pymunk body kinematic under keyframe control, else dynamic (with its
    mass and moment, at rest)."""
    body = obj.pm_body
    if body is None:
        return
    kinematic = obj.control == "keyframes"
    if kinematic == (body.body_type == pymunk.Body.KINEMATIC):
        return
    if kinematic:
        body.body_type = pymunk.Body.KINEMATIC
    else:
        body.body_type = pymunk.Body.DYNAMIC
        body.mass, body.moment = obj.mass, obj.moment
    body.velocity, body.angular_velocity = (0.0, 0.0), 0.0


def level_networks(level: LevelSpec) -> dict[str, Network]:
    """Every network of a level by key: blueprints', forks' and props'."""
    networks = {name: bp.network for name, bp in level.blueprints.items()}
    networks.update({name: fork.network for name, fork in level.forks.items()})
    networks.update({prop_key(p.name): p.network for p in level.props})
    return networks


def _build_mover(
    world: WorldSpec, placed: Placed, body_spec: MovingSpec, role: Role, space: pymunk.Space
) -> WorldObject:
    mass = body_spec.mass
    moment = body_spec.moment or moment_for(body_spec.shape, mass)
    body = pymunk.Body(mass, moment)
    body.position = placed.position
    body.angle = math.radians(placed.heading)
    shape = make_shape(body, body_spec.shape)
    shape.elasticity = math.sqrt(world_restitution(world))
    shape.friction = math.sqrt(world.friction)
    space.add(body, shape)
    return WorldObject(
        placed.name,
        role,
        body_spec.shape,
        body_spec.colour,
        dict(body_spec.tags),
        placed.position,
        placed.heading,
        effectors=tuple(body_spec.effectors),
        mass=mass,
        moment=moment,
        pm_body=body,
        pm_shape=shape,
        body_id=body.id,
        own_restitution=own_restitution(world, body_spec.collision, body_spec.restitution),
    )


def build_objects(level: LevelSpec, space: pymunk.Space) -> list[WorldObject]:
    """Create every object's pymunk body and shape, in the fixed order, and return them."""
    world = level.world
    networks = level_networks(level)
    objects = build_walls(world, space)
    objects += [build_obstacle(world, o, space) for o in level.obstacles]
    objects += [build_region(r, space) for r in level.regions]
    objects += [build_prop(world, p, space) for p in level.props]
    objects += [build_vehicle(level, v, space, networks[vehicle_key(v)]) for v in level.vehicles]
    return objects
