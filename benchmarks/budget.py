"""What a work unit of the per-step budget costs here (:mod:`vehicles.level.budget`).

``python -m benchmarks.budget`` builds two worlds that load just within the budget's rules, one
whose sensors each reach every object (sensing-heavy) and one whose networks never settle, so
every tick takes all its pulses (network-heavy), times their motion steps and prints the
nanoseconds per estimated work unit of each and the seconds a step at the budget would take.
The last line is ``budget: sensing_ns=… network_ns=… step_at_budget_s=…``; the weights of
:mod:`vehicles.level.budget` are right when the two figures are close.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from typing import Any

import numpy as np

from vehicles.level.budget import estimate
from vehicles.level.io import level_from_data
from vehicles.limits import WORK_BUDGET
from vehicles.world import World

STEPS = 3  # timed motion steps per world (after one untimed)
WORLD_SIZE = 4000.0  # world units, square


def _level(
    vehicles: int, sensors: list[dict[str, Any]], network: dict[str, Any], clock: dict
) -> Any:
    rng = np.random.default_rng(1)
    blueprint = {
        "shape": {"circle": 3.0},
        "sensors": sensors,
        "effectors": [{"name": "m", "position": [-3, 0], "gain": 1, "limit": 10}],
        "network": network,
    }
    positions = rng.uniform(50, WORLD_SIZE - 50, (vehicles, 2))
    data = {
        "format": "vehicles-level",
        "version": 1,
        "world": {"size": [WORLD_SIZE, WORLD_SIZE], "max_speed": 50, **clock},
        "blueprints": {"b": blueprint},
        "vehicles": [
            {"name": f"v{i}", "blueprint": "b", "position": [float(x), float(y)]}
            for i, (x, y) in enumerate(positions)
        ],
    }
    return level_from_data(data, "<budget benchmark>")


def sensing_level(vehicles: int) -> Any:
    """Four distance sensors per vehicle, each reaching every object."""
    sensors = [
        {"name": f"s{i}", "kind": "distance", "range": [0, 2 * WORLD_SIZE]} for i in range(4)
    ]
    return _level(vehicles, sensors, {}, {})


def network_level(vehicles: int, nodes: int) -> Any:
    """A ring of transfer nodes with a negative feedback, which never settles, 64 x 64."""
    ring = [{"from": f"n{i}", "to": f"n{i + 1}"} for i in range(nodes - 1)]
    ring += [{"from": f"n{nodes - 1}", "to": "n0", "scale": -1, "offset": 1}]
    network = {
        "nodes": [
            {"id": f"n{i}", "type": "transfer", "points": [[-10, -10], [10, 10]]}
            for i in range(nodes)
        ],
        "connections": [*ring, {"from": f"n{nodes - 1}", "to": "m"}],
    }
    sensors = [{"name": "s0", "kind": "distance", "range": [0, 10]}]
    return _level(vehicles, sensors, network, {"ticks_per_step": 64, "max_pulses": 64})


def ns_per_unit(level: Any) -> float:
    """Median nanoseconds of a motion step over its estimated work units."""
    world = World(level)
    world.step()
    times = []
    for _ in range(STEPS):
        start = time.perf_counter()
        world.step()
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1e9 / estimate(level).total


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tiny", action="store_true", help="small worlds, for a quick look")
    args = parser.parse_args(argv)
    crowd, networks = (200, 1) if args.tiny else (900, 4)  # within the budget
    sensing = ns_per_unit(sensing_level(crowd))
    network = ns_per_unit(network_level(networks, 512))
    at_budget = max(sensing, network) * WORK_BUDGET / 1e9
    print(f"sensing: {crowd} vehicles x 4 sensors reaching everything: {sensing:.1f} ns a unit")
    print(f"network: {networks} vehicles x 512 nodes, 64 ticks x 64 pulses: {network:.1f} ns")
    figures = f"sensing_ns={sensing:.1f} network_ns={network:.1f}"
    print(f"budget: {figures} step_at_budget_s={at_budget:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
