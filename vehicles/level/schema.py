"""The level file schema, version 1: the one place that defines what a level may say.

Every model forbids unknown keys and refuses NaN and infinite numbers. Units: lengths in world
units, times in seconds of simulated time, angles in degrees (counter-clockwise; 0 is the +x
axis of the frame named). Positions of objects are world-frame centres; positions of sensors and
effectors are body-frame points (+x forward, +y left). The annotated example in
``levels/README.md`` shows every key. Checks that span several tables (names that must exist,
ports, the world's bounds, the no-tunnelling bound) live in :mod:`vehicles.level.checks`.
"""

from __future__ import annotations

import math
from itertools import pairwise
from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator

from vehicles.network.model import Network
from vehicles.schema_types import (
    Colour,
    Flag,
    Name,
    NonNegativeNumber,
    Number,
    PositiveInt,
    PositiveNumber,
    Spec,
    Vec2,
    Version1,
)

LEVEL_FORMAT = "vehicles-level"
LEVEL_VERSION = 1
MAX_POLYGON_VERTICES = 16  # vertices of one convex polygon shape
MAX_PULSES_LIMIT = 64  # pulses per network tick, at most
MAX_TICKS_PER_STEP = 64  # network ticks per motion step, at most
# Sizes, so that loading and every step stay bounded (levels/README.md, "Limits"):
MAX_OBJECTS = 5_000  # entries in each of obstacles, props, regions and vehicles, at most
MAX_BLUEPRINTS = 256  # blueprints in one level, at most
MAX_SENSORS = 64  # sensors of one blueprint, at most
MAX_EFFECTORS = 64  # effectors of one blueprint or prop, at most
MAX_TAGS = 32  # tags of one object, at most
MAX_TEXT = 10_000  # characters of a level's name or description, at most

Degrees = Number
HalfAngle = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0, le=180)]
Fraction = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0, le=1)]
CollisionMode = Literal["inelastic", "elastic"]


def _cross(o: Vec2, a: Vec2, b: Vec2) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


class ShapeSpec(Spec):
    """Exactly one of: ``circle = radius``, ``box = [width, height]``, ``polygon = [[x, y], ...]``.

    Polygon vertices are body-frame points around the object's centre, convex, in either
    winding; they are stored counter-clockwise.
    """

    circle: PositiveNumber | None = None
    box: tuple[PositiveNumber, PositiveNumber] | None = None
    polygon: (
        Annotated[tuple[Vec2, ...], Field(min_length=3, max_length=MAX_POLYGON_VERTICES)] | None
    ) = None

    @model_validator(mode="after")
    def _exactly_one(self) -> ShapeSpec:
        given = [k for k in ("circle", "box", "polygon") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(
                "expected exactly one of circle, box or polygon"
                + (f", got {' and '.join(given)}" if given else "")
            )
        return self

    @field_validator("polygon")
    @classmethod
    def _convex(cls, vertices: tuple[Vec2, ...] | None) -> tuple[Vec2, ...] | None:
        if vertices is None:
            return None
        n = len(vertices)
        turns = [
            _cross(vertices[i], vertices[(i + 1) % n], vertices[(i + 2) % n]) for i in range(n)
        ]
        if all(t <= 0 for t in turns):
            vertices = tuple(reversed(vertices))
            turns = [-t for t in reversed(turns)]
        if not all(t > 0 for t in turns):
            raise ValueError("expected a convex polygon with no three points in a line")
        return vertices

    def vertices(self) -> tuple[Vec2, ...]:
        """Body-frame vertices, counter-clockwise (boxes too); empty for a circle."""
        if self.box is not None:
            w, h = self.box[0] / 2.0, self.box[1] / 2.0
            return ((-w, -h), (w, -h), (w, h), (-w, h))
        return self.polygon or ()

    def bounding_radius(self) -> float:
        """Distance from the centre to the farthest point of the shape, world units."""
        if self.circle is not None:
            return self.circle
        return max(math.hypot(x, y) for x, y in self.vertices())

    def half_size(self) -> float:
        """Half the shape's smallest width: how far it can move in one step without tunnelling."""
        if self.circle is not None:
            return self.circle
        verts = self.vertices()
        n = len(verts)
        widths = []
        for i in range(n):
            a, b = verts[i], verts[(i + 1) % n]
            length = math.hypot(b[0] - a[0], b[1] - a[1])
            if length > 0:  # a convex polygon has none of length 0; a box so small may
                widths.append(max(abs(_cross(a, b, v)) / length for v in verts))
        return min(widths, default=0.0) / 2.0


class QualityFilter(Spec):
    """What a quality sensor responds to: a colour or a named tag, and how tolerant it is.

    The match of an object is ``max(0, 1 - difference / tolerance)``: for a colour, the
    difference is the distance between the two colours in RGB space, scaled so that black to
    white is 1; for a tag, it is ``|tag value - value|`` (an object without the tag never
    matches).
    """

    colour: Colour | None = None
    tag: Name | None = None
    value: Number = 1.0
    tolerance: PositiveNumber = 0.25

    @model_validator(mode="after")
    def _one_target(self) -> QualityFilter:
        if (self.colour is None) == (self.tag is None):
            raise ValueError("expected exactly one of colour or tag")
        return self


class SensorSpec(Spec):
    """A sensor on a body (paper 2.1); see :mod:`vehicles.sensing` for what each kind reads."""

    name: Name
    kind: Literal["distance", "proximity", "quality"]
    position: Vec2 = (0.0, 0.0)
    orientation: Degrees = 0.0
    range: tuple[NonNegativeNumber, PositiveNumber] = (0.0, 200.0)
    angle: HalfAngle = 180.0
    scale: tuple[Number, Number] | None = None
    falloff: Fraction = 0.0
    mode: Literal["nearest", "average"] = "nearest"
    filter: QualityFilter | None = None

    @field_validator("range")
    @classmethod
    def _ordered(cls, value: tuple[float, float]) -> tuple[float, float]:
        if value[1] < value[0]:
            raise ValueError(f"maximum {value[1]:g} is below minimum {value[0]:g}")
        if value[1] == value[0]:
            raise ValueError(f"maximum {value[1]:g} equals minimum {value[0]:g}; it must be above")
        return value

    @model_validator(mode="after")
    def _filter_for_quality(self) -> SensorSpec:
        if self.kind == "quality" and self.filter is None:
            raise ValueError("a quality sensor needs a filter (colour or tag)")
        if self.kind != "quality" and self.filter is not None:
            raise ValueError(f"a {self.kind} sensor takes no filter")
        return self

    @model_validator(mode="after")
    def _kind_laws(self) -> SensorSpec:
        if self.kind == "distance" and self.falloff != 0:
            raise ValueError(
                f"falloff weakens a stimulus off the axis; a distance sensor reads a distance,"
                f" so it takes no falloff (got {self.falloff:g}): remove it or use a proximity"
                f" sensor"
            )
        if self.kind == "proximity" and self.scale is not None:
            near, far = self.scale
            if near < 0 or far < 0 or far > near:
                raise ValueError(
                    f"a proximity sensor is the inverse of distance, so its scale must be"
                    f" [at minimum, at maximum] with both >= 0 and the second not above the"
                    f" first (got [{near:g}, {far:g}])"
                )
        return self

    def scales(self) -> tuple[float, float]:
        """Scale at the minimum and at the maximum range (defaults: distance and proximity
        1, 1; quality 1, 0)."""
        if self.scale is not None:
            return self.scale
        return (1.0, 0.0) if self.kind == "quality" else (1.0, 1.0)


class EffectorSpec(Spec):
    """An effector (paper 2.2): a ``motor`` pushing at a body point, or a ``colour`` changer.

    A motor's value is ``clamp(gain * sum of inputs, -limit, limit)``; it pushes along
    ``direction`` (degrees, body frame) at ``position`` (body frame), pulling when negative. A
    colour effector sets the body's colour to ``colours[0]`` blended toward ``colours[1]`` by
    ``clamp(gain * sum of inputs, 0, 1)``.
    """

    name: Name
    kind: Literal["motor", "colour"] = "motor"
    position: Vec2 = (0.0, 0.0)
    direction: Degrees = 0.0
    gain: Number = 1.0
    limit: PositiveNumber = 1000.0
    colours: tuple[Colour, Colour] | None = None

    @model_validator(mode="after")
    def _kind_fields(self) -> EffectorSpec:
        if self.kind == "colour" and self.colours is None:
            raise ValueError('a colour effector needs colours = ["#rrggbb", "#rrggbb"]')
        if self.kind == "motor" and self.colours is not None:
            raise ValueError("a motor takes no colours")
        return self


class BodySpec(Spec):
    """What every object shares: a shape, a pose and qualities (colour and named tags)."""

    shape: ShapeSpec
    colour: Colour = "#c8c8c8"
    tags: dict[Name, Number] = Field(default_factory=dict, max_length=MAX_TAGS)


class Placed(Spec):
    """An object placed in the world: a unique name, a world-frame centre and a heading."""

    name: Name
    position: Vec2
    heading: Degrees = 0.0


class ObstacleSpec(BodySpec, Placed):
    """A static obstacle: box, circle or convex polygon."""

    colour: Colour = "#707070"
    collision: CollisionMode | None = None
    restitution: Fraction | None = None


class RegionSpec(BodySpec, Placed):
    """A goal region: sensed by quality sensors, passed through by everything."""

    colour: Colour = "#ffffff"


class MovingSpec(BodySpec):
    """A dynamic body: mass and, unless given, a moment of inertia from its shape."""

    mass: PositiveNumber = 1.0
    moment: PositiveNumber | None = None
    collision: CollisionMode | None = None
    restitution: Fraction | None = None
    effectors: Annotated[tuple[EffectorSpec, ...], Field(max_length=MAX_EFFECTORS)] = ()
    network: Network = Network()


ControlMode = Literal["behaviour", "free", "keyframes"]
MAX_KEYFRAMES = 100_000  # keyframes of one object, at most


class KeyframeSpec(Spec):
    """Where an object is at one moment of the present time (paper 3): a world-frame centre
    and a heading, degrees, at ``time`` seconds of simulated time."""

    time: NonNegativeNumber
    position: Vec2
    heading: Degrees = 0.0


class Controlled(Spec):
    """How a moving object is driven (paper 3: "running under behavioral or keyframe
    control").

    ``control`` is ``behaviour`` (its network drives its effectors), ``free`` (a free body: its
    sensors read, its effectors push nothing) or ``keyframes`` (it follows its ``keyframes``,
    interpolated, as a kinematic body that still collides and is seen by sensors). Without
    ``control``, ``behaviour = false`` means ``free``. Keyframe times must increase.
    """

    behaviour: Flag = True
    control: ControlMode | None = None
    keyframes: Annotated[tuple[KeyframeSpec, ...], Field(max_length=MAX_KEYFRAMES)] | None = None

    @field_validator("keyframes")
    @classmethod
    def _times_increase(
        cls, keyframes: tuple[KeyframeSpec, ...] | None
    ) -> tuple[KeyframeSpec, ...] | None:
        frames = keyframes or ()
        for before, after in pairwise(frames):
            if after.time <= before.time:
                raise ValueError(
                    f"keyframe times must increase ({after.time:g} s after {before.time:g} s)"
                )
        return keyframes

    @model_validator(mode="after")
    def _mode_fits(self) -> Controlled:
        if self.control == "keyframes" and not self.keyframes:
            raise ValueError("control = 'keyframes' needs keyframes")
        if self.control not in (None, "free") and not self.behaviour:
            raise ValueError(f"behaviour = false contradicts control = {self.control!r}")
        return self

    @property
    def control_mode(self) -> ControlMode:
        """The mode it starts in."""
        if self.control is not None:
            return self.control
        return "behaviour" if self.behaviour else "free"


class PropSpec(Controlled, MovingSpec, Placed):
    """A dynamic object without sensors; it may carry effectors and a network driving them.

    ``behaviour = false`` starts it off behavioural control (paper 3): a free body that its
    network does not drive.
    """

    colour: Colour = "#b0b0ff"


class BlueprintSpec(MovingSpec):
    """A kind of vehicle: body, sensors, effectors and the network its vehicles share."""

    colour: Colour = "#e8c040"
    sensors: Annotated[tuple[SensorSpec, ...], Field(max_length=MAX_SENSORS)] = ()


class VehicleSpec(Controlled, Placed):
    """One vehicle from a blueprint.

    Which network it runs is named: its blueprint's (the default), or ``fork``, a key of the
    level's ``forks`` table that other vehicles of the blueprint may share too. ``network``
    (older files) gives it a private network of its own, as a fork named after the vehicle.
    ``behaviour = false`` starts it off behavioural control (paper 3): a free body whose sensors
    still read but whose effectors push nothing.
    """

    blueprint: Name
    colour: Colour | None = None
    network: Network | None = None
    fork: Name | None = None


class ForkSpec(Spec):
    """A named network that some vehicles of one blueprint share instead of the blueprint's."""

    blueprint: Name
    network: Network = Network()


class GoalSpec(Spec):
    """Which vehicles must reach which region, within what time, and whether they may collide.

    ``vehicles`` lists names; ``blueprint`` picks all vehicles of that blueprint; with neither,
    every vehicle counts. A vehicle reaches the region when its centre is inside it. With
    ``allow_collisions = false`` a counted vehicle touching an obstacle, wall, prop or vehicle
    fails the goal; with ``max_collisions = n`` the goal fails at the counted vehicles'
    ``n + 1``-th collision with a solid.
    """

    region: Name
    vehicles: tuple[Name, ...] | None = None
    blueprint: Name | None = None
    require: Literal["all", "any"] = "all"
    time_limit: PositiveNumber | None = None
    allow_collisions: Flag = True
    max_collisions: Annotated[int, Field(strict=True, ge=0)] | None = None


#: What of a kept node stays as the starting network has it (its id and type always do).
KeptAspect = Literal["parameters", "inputs", "outputs"]
KEPT_ASPECTS: tuple[KeptAspect, ...] = ("parameters", "inputs", "outputs")
#: ``fixed`` keeps these of each node it names.
FIXED_ASPECTS: tuple[KeptAspect, ...] = ("parameters", "inputs")


def _ordered_pair(value: tuple[float, float] | None) -> tuple[float, float] | None:
    if value is not None and value[1] < value[0]:
        raise ValueError(f"maximum {value[1]:g} is below minimum {value[0]:g}")
    return value


def _number_as_pair(value: object) -> object:
    """A number fixes a value: ``1`` is the bounds ``[1, 1]``."""
    if isinstance(value, int | float) and not isinstance(value, bool):
        return (value, value)
    return value


class WireRules(Spec):
    """Bounds on the wires the player draws or changes (a wire of the starting network left as
    it is keeps its values): each of ``scale`` and ``offset`` is a number (fixed) or
    ``[minimum, maximum]`` (inclusive); left out, it is free."""

    scale: tuple[Number, Number] | None = None
    offset: tuple[Number, Number] | None = None

    @field_validator("scale", "offset", mode="before")
    @classmethod
    def _fixed(cls, value: object) -> object:
        return _number_as_pair(value)

    @field_validator("scale", "offset")
    @classmethod
    def _ordered(cls, value: tuple[float, float] | None) -> tuple[float, float] | None:
        return _ordered_pair(value)


class CountRule(Spec):
    """How many nodes of one type the network has: at least ``at_least`` (default 0) and at
    most ``at_most`` (default: no limit). In a file a number N means exactly N."""

    at_least: Annotated[int, Field(strict=True, ge=0)] = 0
    at_most: Annotated[int, Field(strict=True, ge=0)] | None = None

    @model_validator(mode="after")
    def _ordered(self) -> CountRule:
        if self.at_most is not None and self.at_most < self.at_least:
            raise ValueError(f"at_most {self.at_most} is below at_least {self.at_least}")
        return self


class ConstraintSpec(Spec):
    """What the player may change to solve a level: one blueprint's network, within limits.

    The blueprint's network in the level is the starting network (empty or partly wired); the
    player rewires it. ``node_types`` lists the node types the player may add (all when left
    out; the starting network's own nodes are always allowed); ``parts`` caps nodes plus
    connections; ``counts`` bounds the nodes of each type named (``{ love = 1, random = {
    at_least = 1 } }``); ``wires`` bounds the scale and offset of every wire the player draws
    or changes. ``fixed`` names nodes of the starting network whose type, parameters and inputs
    stay; ``keep`` names nodes that stay and what else of each (``parameters``, ``inputs``,
    ``outputs``: the wires into or out of it, exactly as given), or a sensor's ``outputs`` or an
    effector's ``inputs`` (its wires, exactly as given). ``movable`` names the sensors
    and effectors the player may move (position and orientation or direction) and ``tunable``
    those whose other parameters may be retuned; every other part stays as the level has it.
    """

    blueprint: Name | None = None
    node_types: tuple[Name, ...] | None = None
    parts: Annotated[int, Field(strict=True, ge=0)] | None = None
    fixed: tuple[Name, ...] = ()
    keep: dict[Name, tuple[KeptAspect, ...]] | None = None
    counts: dict[Name, CountRule] | None = None
    wires: WireRules | None = None
    movable: tuple[Name, ...] = ()
    tunable: tuple[Name, ...] = ()

    @field_validator("counts", mode="before")
    @classmethod
    def _exactly(cls, value: object) -> object:
        if not isinstance(value, dict):
            return value
        exact = {k: n for k, n in value.items() if isinstance(n, int) and not isinstance(n, bool)}
        return {**value, **{k: {"at_least": n, "at_most": n} for k, n in exact.items()}}

    def kept(self) -> dict[str, tuple[KeptAspect, ...]]:
        """Every node that stays, with what of it stays: ``fixed`` and ``keep`` together."""
        kept: dict[str, tuple[KeptAspect, ...]] = {n: FIXED_ASPECTS for n in self.fixed}
        for node_id, aspects in (self.keep or {}).items():
            both = set(kept.get(node_id, ())) | set(aspects)
            kept[node_id] = tuple(a for a in KEPT_ASPECTS if a in both)
        return kept


class WorldSpec(Spec):
    """The world: its size, clocks, dynamics, collision response and seed."""

    size: tuple[PositiveNumber, PositiveNumber]
    time_step: PositiveNumber = 0.02
    ticks_per_step: Annotated[PositiveInt, Field(le=MAX_TICKS_PER_STEP)] = 1
    max_pulses: Annotated[PositiveInt, Field(le=MAX_PULSES_LIMIT)] = 8
    dynamics: Literal["first_order", "newtonian"] = "first_order"
    linear_damping: NonNegativeNumber = 1.0
    angular_damping: NonNegativeNumber = 2.0
    collision: CollisionMode = "inelastic"
    restitution: Fraction = 0.8
    friction: NonNegativeNumber = 0.0
    max_speed: PositiveNumber = 400.0
    max_angular_speed: PositiveNumber = 720.0
    wall_thickness: PositiveNumber = 50.0
    wall_colour: Colour = "#404040"
    seed: Annotated[int, Field(strict=True, ge=0)] = 0


class LevelSpec(Spec):
    """A whole level file."""

    format: Literal["vehicles-level"]
    version: Version1
    name: Annotated[str, Field(max_length=MAX_TEXT)] = ""
    description: Annotated[str, Field(max_length=MAX_TEXT)] = ""
    editable: Flag = True  # whether the player may add and delete objects while playing
    world: WorldSpec
    obstacles: Annotated[tuple[ObstacleSpec, ...], Field(max_length=MAX_OBJECTS)] = ()
    props: Annotated[tuple[PropSpec, ...], Field(max_length=MAX_OBJECTS)] = ()
    regions: Annotated[tuple[RegionSpec, ...], Field(max_length=MAX_OBJECTS)] = ()
    blueprints: dict[Name, BlueprintSpec] = Field(default_factory=dict, max_length=MAX_BLUEPRINTS)
    vehicles: Annotated[tuple[VehicleSpec, ...], Field(max_length=MAX_OBJECTS)] = ()
    forks: dict[Name, ForkSpec] = Field(default_factory=dict, max_length=MAX_OBJECTS)
    goal: GoalSpec | None = None
    briefing: str = ""  # a few sentences shown before a puzzle starts
    hint: str | None = None
    constraints: ConstraintSpec | None = None
