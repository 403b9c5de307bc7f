"""What a level asks of each motion step, estimated before it runs, against
:data:`~vehicles.limits.WORK_BUDGET`; and how many steps its run may last.

The estimate counts *work units*, one unit being about one node or wire evaluated in one
pulse for one vehicle (13 to 25 ns on the development machine, where a step at the budget
takes 0.3 to 0.5 s):

- sensing: each sensor tests the objects within its range, :data:`SENSE_UNITS` units each.
  Objects are taken to be spread over the world, so a sensor of range ``r`` in a world of
  ``W`` by ``H`` reaches the fraction ``min(1, 2r / W) * min(1, 2r / H)`` of the placed objects
  (a range beyond the world's diagonal reaches all of them), plus the four walls;
- the networks: every vehicle and prop with a network evaluates its nodes and wires once per
  pulse, ``max_pulses`` pulses a tick (the most a tick may take), ``ticks_per_step`` ticks a
  step;
- the bodies: :data:`BODY_UNITS` for each moving body in the physics step.

The weights are measured by ``python -m benchmarks.budget``, which times worlds of many sensors
of long range and of large networks that never settle. A level over the budget is
refused with its estimate and what to change; commands that would put a running world over it
are refused the same way, so a world saved as a level always loads.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass

from vehicles.errors import PathPart, Problem
from vehicles.level.schema import LevelSpec, SensorSpec
from vehicles.limits import MAX_STEPS, WORK_BUDGET
from vehicles.network.model import Network

SENSE_UNITS = 6  # work units of one sensor testing one object (measured: 73 ns against 13)
BODY_UNITS = 25  # work units of one moving body in the physics step
WALLS = 4  # the border walls every sensor tests


@dataclass(frozen=True)
class Work:
    """A level's estimated work per motion step, in work units (see the module).

    Attributes:
        sensing: the sensors' tests of the objects they reach.
        network: the nodes and wires evaluated in every pulse of every tick.
        bodies: the moving bodies' share of the physics step.
        heaviest: where the largest part comes from (a path into the level).
        advice: what that part is and what to change, in the player's words.
    """

    sensing: float
    network: float
    bodies: float
    heaviest: tuple[PathPart, ...] = ()
    advice: str = ""

    @property
    def total(self) -> int:
        return math.ceil(self.sensing + self.network + self.bodies)

    @property
    def over(self) -> bool:
        return self.total > WORK_BUDGET

    def summary(self) -> str:
        """``work per step about 12,345 units of 20,000,000``."""
        return f"work per step about {self.total:,} units of {WORK_BUDGET:,}"


def reach(sensor: SensorSpec, size: tuple[float, float]) -> float:
    """The fraction of a world's objects within a sensor's range (see the module)."""
    width, height = size
    span = 2.0 * sensor.range[1]
    return min(1.0, span / width) * min(1.0, span / height)


def network_size(network: Network) -> int:
    """Nodes and wires: what one pulse of a network evaluates."""
    return len(network.nodes) + len(network.connections)


def estimate(level: LevelSpec) -> Work:
    """The level's work per motion step (see the module)."""
    world = level.world
    objects = len(level.obstacles) + len(level.props) + len(level.regions) + len(level.vehicles)
    count = Counter(v.blueprint for v in level.vehicles)
    sensing, heaviest, heaviest_sensor = 0.0, -1.0, ("", -1)
    for name, blueprint in level.blueprints.items():
        for i, sensor in enumerate(blueprint.sensors):
            part = count[name] * SENSE_UNITS * (objects * reach(sensor, world.size) + WALLS)
            sensing += part
            if part > heaviest:
                heaviest, heaviest_sensor = part, (name, i)
    pulses = world.ticks_per_step * world.max_pulses
    sizes = _network_sizes(level)
    network = float(pulses * sum(size for _, size in sizes))
    bodies = float(BODY_UNITS * (len(level.vehicles) + len(level.props)))
    if sensing >= network:
        path, advice = _sensing_advice(level, *heaviest_sensor, objects)
    else:
        path, advice = _network_advice(level, sizes, pulses)
    return Work(sensing, network, bodies, path, advice)


def _network_sizes(level: LevelSpec) -> list[tuple[tuple[PathPart, ...], int]]:
    """Each vehicle's and prop's network, by the path of its table, and its size."""
    sizes: list[tuple[tuple[PathPart, ...], int]] = []
    for i, vehicle in enumerate(level.vehicles):
        if vehicle.network is not None:
            sizes.append((("vehicles", i, "network"), network_size(vehicle.network)))
        elif vehicle.fork is not None and vehicle.fork in level.forks:
            fork = level.forks[vehicle.fork].network
            sizes.append((("forks", vehicle.fork, "network"), network_size(fork)))
        elif vehicle.blueprint in level.blueprints:
            network = level.blueprints[vehicle.blueprint].network
            sizes.append((("blueprints", vehicle.blueprint, "network"), network_size(network)))
    for i, prop in enumerate(level.props):
        sizes.append((("props", i, "network"), network_size(prop.network)))
    return sizes


def _sensing_advice(
    level: LevelSpec, name: str, index: int, objects: int
) -> tuple[tuple[PathPart, ...], str]:
    if index < 0:
        return (), ""
    blueprint = level.blueprints[name]
    sensor = blueprint.sensors[index]
    width, height = level.world.size
    vehicles = sum(1 for v in level.vehicles if v.blueprint == name)
    seen = objects * reach(sensor, level.world.size) + WALLS
    far = ""
    diagonal = math.hypot(width, height)
    if sensor.range[1] >= diagonal:
        far = f"; its range {sensor.range[1]:g} reaches past the world's diagonal ({diagonal:,.0f})"
    advice = (
        f"{vehicles:,} vehicles of {name} each read {len(blueprint.sensors)} sensors;"
        f" {sensor.name} alone reaches about {seen:,.0f} objects{far}: shorten the sensors'"
        " ranges, or use fewer sensors or vehicles"
    )
    return ("blueprints", name, "sensors", index, "range"), advice


def _network_advice(
    level: LevelSpec, sizes: list[tuple[tuple[PathPart, ...], int]], pulses: int
) -> tuple[tuple[PathPart, ...], str]:
    if not sizes:
        return (), ""
    runners = Counter(path for path, _ in sizes)
    size = dict(sizes)
    path = max(runners, key=lambda p: runners[p] * size[p])
    world = level.world
    advice = (
        f"{runners[path]:,} vehicles or props run this network of {size[path]:,} nodes and"
        f" wires, {world.ticks_per_step} ticks of up to {world.max_pulses} pulses a step:"
        " use fewer ticks or pulses (world.ticks_per_step, world.max_pulses), a smaller"
        " network, or fewer vehicles"
    )
    return path, advice


def work_problems(level: LevelSpec) -> list[Problem]:
    """The level's work per step over the budget, and a goal time limit longer than a run may
    last, each as a problem naming what to change."""
    problems = []
    work = estimate(level)
    if work.over:
        problems.append(Problem(work.heaviest, over_budget(work)))
    goal = level.goal
    if goal is not None and goal.time_limit is not None:
        steps = math.ceil(goal.time_limit / level.world.time_step - 1e-9)
        if steps > MAX_STEPS:
            problems.append(
                Problem(
                    ("goal", "time_limit"),
                    f"{goal.time_limit:g} s is {steps:,} motion steps of {level.world.time_step:g}"
                    f" s; a run has at most {MAX_STEPS:,}: shorten the time limit or lengthen"
                    " world.time_step",
                )
            )
    return problems


def growth_refusal(before: LevelSpec, after: LevelSpec) -> str:
    """Why a change from ``before`` to ``after`` is refused for its work per step (it puts a
    level within the budget over it, or one over it further over), or ``""``."""
    work = estimate(after)
    if not work.over or work.total <= estimate(before).total:
        return ""
    return over_budget(work)


def network_refusal(level: LevelSpec, runners: int, size: int, added: int) -> str:
    """Why having ``runners`` vehicles or props run a network of ``size`` nodes and wires,
    which adds ``added`` nodes and wires to what each pulse evaluates, is refused for its work
    per step, or ``""``."""
    world = level.world
    pulses = world.ticks_per_step * world.max_pulses
    if added <= 0:
        return ""
    work = estimate(level)
    grown = Work(work.sensing, work.network + pulses * added, work.bodies)
    if not grown.over:
        return ""
    advice = (
        f"{runners:,} vehicles or props would run a network of {size:,} nodes and wires,"
        f" {world.ticks_per_step} ticks of up to {world.max_pulses} pulses a step: use fewer"
        " ticks or pulses, a smaller network, or share it with fewer vehicles"
    )
    return over_budget(Work(grown.sensing, grown.network, grown.bodies, (), advice))


def over_budget(work: Work) -> str:
    """The refusal of work over the budget: the estimate and what to change."""
    return (
        f"the work per motion step is estimated at {work.total:,} units, over the budget of"
        f" {WORK_BUDGET:,} (levels/README.md, Limits): {work.advice}"
    )
