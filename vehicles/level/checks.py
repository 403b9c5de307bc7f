"""Checks that span several tables of a level: names, ports, bounds, the speed limit and the
work per step (:mod:`vehicles.level.budget`).

:func:`check_level` returns every problem it finds, each with the path of the key to fix.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping

from vehicles.errors import PathPart, Problem
from vehicles.level.budget import work_problems
from vehicles.level.constraints import check_constraints
from vehicles.level.schema import LevelSpec, Placed, ShapeSpec
from vehicles.network.model import Network
from vehicles.network.ports import PortMap
from vehicles.network.registry import NodeType

#: How much of the no-tunnelling distance one step may use (see :func:`check_speed`).
TUNNELLING_MARGIN = 0.5


def check_level(
    level: LevelSpec, registry: Mapping[str, NodeType], pairs: bool = True
) -> list[Problem]:
    """Every cross-table problem of a level; ``pairs=False`` lets one-to-one nodes be half
    wired (an autosave of work in progress)."""
    problems: list[Problem] = []
    problems += _check_names(level)
    problems += _check_blueprints(level, registry, pairs)
    problems += _check_bounds(level)
    problems += _check_goal(level)
    problems += check_constraints(level, registry)
    problems += check_speed(level)
    problems += _check_keyframes(level)
    problems += work_problems(level)
    return problems


def check_network(
    network: Network,
    sensors: Iterable[str],
    effectors: Iterable[str],
    registry: Mapping[str, NodeType],
    path: tuple[PathPart, ...],
    pairs: bool = True,
) -> list[Problem]:
    """Problems of one network wired to the given sensors and effectors."""
    return PortMap(network, list(sensors), list(effectors), registry, path, pairs).problems


def _placed(level: LevelSpec) -> Iterable[tuple[str, int, Placed]]:
    for table in ("obstacles", "props", "regions", "vehicles"):
        for i, obj in enumerate(getattr(level, table)):
            yield table, i, obj


def _check_names(level: LevelSpec) -> list[Problem]:
    problems = []
    seen: dict[str, str] = {}
    for table, i, obj in _placed(level):
        where = f"{table}[{i}]"
        if obj.name in seen:
            problems.append(
                Problem(
                    (table, i, "name"), f"name {obj.name!r} is already used by {seen[obj.name]}"
                )
            )
        else:
            seen[obj.name] = where
    for i, vehicle in enumerate(level.vehicles):
        if vehicle.blueprint not in level.blueprints:
            known = ", ".join(sorted(level.blueprints)) or "none"
            problems.append(
                Problem(
                    ("vehicles", i, "blueprint"),
                    f"no blueprint named {vehicle.blueprint!r}; blueprints: {known}",
                )
            )
    return problems


def _unique(names: Iterable[str], table: str, path: tuple[PathPart, ...]) -> list[Problem]:
    problems, seen = [], set()
    for i, name in enumerate(names):
        if name in seen:
            problems.append(Problem((*path, table, i, "name"), f"name {name!r} is used twice"))
        seen.add(name)
    return problems


def _check_blueprints(
    level: LevelSpec, registry: Mapping[str, NodeType], pairs: bool
) -> list[Problem]:
    problems: list[Problem] = []
    for name, blueprint in level.blueprints.items():
        path: tuple[PathPart, ...] = ("blueprints", name)
        sensors = [s.name for s in blueprint.sensors]
        effectors = [e.name for e in blueprint.effectors]
        problems += _unique(sensors, "sensors", path)
        problems += _unique(effectors, "effectors", path)
        for i, effector in enumerate(effectors):
            if effector in sensors:
                problems.append(
                    Problem((*path, "effectors", i, "name"), f"{effector!r} also names a sensor")
                )
        problems += check_network(
            blueprint.network, sensors, effectors, registry, (*path, "network"), pairs
        )
    for i, vehicle in enumerate(level.vehicles):
        own = level.blueprints.get(vehicle.blueprint)
        if vehicle.network is not None and own is not None:
            problems += check_network(
                vehicle.network,
                [s.name for s in own.sensors],
                [e.name for e in own.effectors],
                registry,
                ("vehicles", i, "network"),
                pairs,
            )
    problems += _check_forks(level, registry, pairs)
    for i, prop in enumerate(level.props):
        effectors = [e.name for e in prop.effectors]
        problems += _unique(effectors, "effectors", ("props", i))
        problems += check_network(
            prop.network, [], effectors, registry, ("props", i, "network"), pairs
        )
    return problems


def _check_forks(level: LevelSpec, registry: Mapping[str, NodeType], pairs: bool) -> list[Problem]:
    """Forks: named networks of one blueprint, each named apart from every blueprint and from
    every vehicle that carries a network of its own (that network is a fork of that name)."""
    problems: list[Problem] = []
    private = {v.name for v in level.vehicles if v.network is not None}
    for name, fork in level.forks.items():
        path: tuple[PathPart, ...] = ("forks", name)
        own = level.blueprints.get(fork.blueprint)
        if own is None:
            known = ", ".join(sorted(level.blueprints)) or "none"
            problems.append(
                Problem((*path, "blueprint"), f"no blueprint named {fork.blueprint!r}; {known}")
            )
            continue
        if name in level.blueprints or name in private:
            problems.append(Problem(path, f"fork {name!r} has the name of a blueprint or vehicle"))
        problems += check_network(
            fork.network,
            [s.name for s in own.sensors],
            [e.name for e in own.effectors],
            registry,
            (*path, "network"),
            pairs,
        )
    for i, vehicle in enumerate(level.vehicles):
        if vehicle.fork is None:
            continue
        where: tuple[PathPart, ...] = ("vehicles", i, "fork")
        shared = level.forks.get(vehicle.fork)
        if vehicle.network is not None:
            problems.append(Problem(where, "give a vehicle a fork or a network, not both"))
        elif shared is None:
            known = ", ".join(sorted(level.forks)) or "none"
            problems.append(Problem(where, f"no fork named {vehicle.fork!r}; forks: {known}"))
        elif shared.blueprint != vehicle.blueprint:
            problems.append(
                Problem(where, f"fork {vehicle.fork!r} is of blueprint {shared.blueprint!r}")
            )
    return problems


def shape_extent(shape: ShapeSpec, position: tuple[float, float], heading: float):
    """World-frame bounding box ``(xmin, ymin, xmax, ymax)`` of a shape at a pose (degrees)."""
    x, y = position
    if shape.circle is not None:
        r = shape.circle
        return x - r, y - r, x + r, y + r
    c, s = math.cos(math.radians(heading)), math.sin(math.radians(heading))
    xs = [x + c * vx - s * vy for vx, vy in shape.vertices()]
    ys = [y + s * vx + c * vy for vx, vy in shape.vertices()]
    return min(xs), min(ys), max(xs), max(ys)


def _check_bounds(level: LevelSpec) -> list[Problem]:
    problems = []
    width, height = level.world.size
    blueprints = level.blueprints
    for table, i, obj in _placed(level):
        shape = getattr(obj, "shape", None)
        if shape is None:
            blueprint = blueprints.get(getattr(obj, "blueprint", ""))
            if blueprint is None:
                continue
            shape = blueprint.shape
        x0, y0, x1, y1 = shape_extent(shape, obj.position, obj.heading)
        if x0 < 0 or y0 < 0 or x1 > width or y1 > height:
            problems.append(
                Problem(
                    (table, i, "position"),
                    f"the object spans x {x0:g} to {x1:g}, y {y0:g} to {y1:g}; it must lie"
                    f" inside the world, x 0 to {width:g} and y 0 to {height:g}",
                )
            )
    return problems


KEYFRAME_SLACK = 1.0  # world units a keyframed pose may reach past the walls (a recorded body
# touching a wall overlaps it by the contact solver's slop)


def _check_keyframes(level: LevelSpec) -> list[Problem]:
    """Keyframed poses must keep the object inside the world (a kinematic body is not stopped
    by the walls), give or take :data:`KEYFRAME_SLACK`."""
    problems = []
    width, height = level.world.size
    for table, i, obj in _placed(level):
        frames = getattr(obj, "keyframes", None) or ()
        shape = getattr(obj, "shape", None)
        if shape is None and frames:
            blueprint = level.blueprints.get(getattr(obj, "blueprint", ""))
            shape = blueprint.shape if blueprint is not None else None
        if shape is None:
            continue  # no keyframes, or a missing blueprint (reported by the name checks)
        for k, frame in enumerate(frames):
            x0, y0, x1, y1 = shape_extent(shape, frame.position, frame.heading)
            slack = KEYFRAME_SLACK
            if x0 < -slack or y0 < -slack or x1 > width + slack or y1 > height + slack:
                problems.append(
                    Problem(
                        (table, i, "keyframes", k, "position"),
                        f"the object would span x {x0:g} to {x1:g}, y {y0:g} to {y1:g}; keyframes"
                        f" must keep it inside the world, x 0 to {width:g} and y 0 to {height:g}",
                    )
                )
    return problems


def _check_goal(level: LevelSpec) -> list[Problem]:
    goal = level.goal
    if goal is None:
        return []
    problems = []
    regions = {r.name for r in level.regions}
    if goal.region not in regions:
        known = ", ".join(sorted(regions)) or "none"
        problems.append(
            Problem(("goal", "region"), f"no region named {goal.region!r}; regions: {known}")
        )
    if goal.vehicles is not None and goal.blueprint is not None:
        problems.append(Problem(("goal",), "give vehicles or blueprint, not both"))
    vehicles = {v.name for v in level.vehicles}
    for i, name in enumerate(goal.vehicles or ()):
        if name not in vehicles:
            problems.append(Problem(("goal", "vehicles", i), f"no vehicle named {name!r}"))
    if goal.blueprint is not None and goal.blueprint not in level.blueprints:
        problems.append(Problem(("goal", "blueprint"), f"no blueprint named {goal.blueprint!r}"))
    counted = (
        goal.vehicles
        if goal.vehicles is not None
        else [v.name for v in level.vehicles if goal.blueprint in (None, v.blueprint)]
    )
    if not counted and not problems:
        problems.append(Problem(("goal",), "the goal counts no vehicle"))
    if goal.max_collisions is not None and not goal.allow_collisions:
        problems.append(
            Problem(
                ("goal", "max_collisions"),
                "allow_collisions = false already allows none; give one or the other",
            )
        )
    return problems


def check_speed(level: LevelSpec) -> list[Problem]:
    """A body moving ``max_speed * time_step`` per step must not cross a solid between steps.

    pymunk detects collisions at discrete steps; a body is pushed back the right way only if
    its centre has not passed the middle of what it hit, so one step must stay below the half
    size of the smallest moving body plus the half size of the thinnest solid (obstacle, wall or
    moving body), times :data:`TUNNELLING_MARGIN`. Bodies are also held to ``max_speed``.
    """
    world = level.world
    used = {v.blueprint for v in level.vehicles}
    movers = [level.blueprints[b].shape.half_size() for b in used if b in level.blueprints]
    movers += [p.shape.half_size() for p in level.props]
    if not movers:
        return []
    solids = [o.shape.half_size() for o in level.obstacles] + [world.wall_thickness / 2.0]
    smallest_mover = min(movers)
    thinnest = min([*solids, smallest_mover])
    allowed = TUNNELLING_MARGIN * (smallest_mover + thinnest)
    step = world.max_speed * world.time_step
    if step > allowed:
        return [
            Problem(
                ("world", "max_speed"),
                f"{world.max_speed:g} units/s moves {step:g} per {world.time_step:g} s step, more"
                f" than the {allowed:g} allowed without tunnelling ({TUNNELLING_MARGIN:g} x"
                f" (smallest body half size {smallest_mover:g} + thinnest solid half size"
                f" {thinnest:g})); lower max_speed or time_step",
            )
        ]
    return []
