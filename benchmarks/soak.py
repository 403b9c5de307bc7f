"""Soak: random networks with every node type, feedback wires and random scales, run long.

``python -m benchmarks.soak`` builds level after level, each with :data:`VEHICLES` vehicles of
:data:`BLUEPRINTS` blueprints, each blueprint with a random network holding every node type
(steering nodes fully paired, the rest wired at random), extra random wires including wires
from a node back into itself, and scales and offsets drawn up to :data:`MAX_SCALE`; and runs
each for ``--steps-per-level`` steps until ``--steps`` steps have run in all. After every step
it checks that the state is finite and every body inside the world; Ctrl+C stops it early with
the summary so far. The last line is::

    soak: steps=200000 nan=0 outside=0 exceptions=0 rss_growth=0.0%

``nan`` counts steps after which some state was NaN or infinite, ``outside`` steps after which
a body's centre was outside the world, ``exceptions`` levels that raised.

``rss_growth`` is the growth of the resident memory from the end of a warm-up, the first
:data:`WARM_UP` of the steps (caches filling, numba compiling, the allocator's pools and
chipmunk's contact buffers reaching their working size), to the end of the run, as a
percentage of the resident memory at the end of the warm-up. Both readings come after a full
garbage collection, so that the figure is memory still held, not garbage waiting for the
collector; nothing is trimmed or returned to the system by the script. ``--warm-up`` changes
the fraction (0 measures from the first step).

Each level's world is dropped and a full collection run before the next level is built (the
``rss`` of each level's line is read after it), as the game does when it changes screens.
pymunk's bodies and shapes each hold a handle to themselves, so only Python's cycle collector
frees them, and it makes a full pass only after ten of its middle-generation passes: a soak
step allocates so few Python objects that no full pass came in the first 10 levels, and the
dead levels' bodies and shapes (about 1,500 objects a level) piled up in between. Measured
over levels 4 to 10 of 5,000 steps (dead worlds' spaces freed with them by
:func:`vehicles.world.collisions.release`): +0.18 MiB a level without this collection,
+0.02 MiB a level with it. Before ``release``, the dead spaces (about 0.4 MiB of chipmunk
memory each) waited for the collector too: +0.66 MiB a level, and 7.6% at 200,000 steps.
"""

from __future__ import annotations

import argparse
import gc
import resource
import sys
import time
import traceback
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.health import non_finite, outside
from vehicles.errors import InputError
from vehicles.level.io import level_from_data
from vehicles.network.nodes import NODE_TYPES
from vehicles.world import World

VEHICLES = 80  # vehicles per level
BLUEPRINTS = 2  # blueprints per level, each with its own random network
EXTRA_WIRES = 10  # random wires per network besides those that wire every node
FEEDBACK_WIRES = 3  # wires from a node's output back into one of its own inputs
MAX_SCALE = 4.0  # wire scales are drawn from [-MAX_SCALE, MAX_SCALE]
WORLD_SIZE = 1500.0  # world units, square
RADIUS = 8.0  # vehicle radius, world units
MAX_PULSES = 3  # pulses per tick: feedback makes every tick use them all
WARM_UP = 0.1  # fraction of the steps run before the resident memory is first read
PARAMS: dict[str, dict[str, Any]] = {  # parameters that make each type do something
    "transfer": {"points": [[-1, -2], [0, 0], [1, 3], [2, -1]]},
    "arbitrate": {"groups": ["avoid", "seek"], "ports": 2},
    "history": {"mode": "habit", "rate": 0.5, "bounds": [0, 50]},
    "random": {"probability": 0.3, "magnitude": 5},
    "avoid": {"range": [0, 80]},
}
SENSORS = [
    {"name": "left_eye", "kind": "quality", "position": [6, 3], "orientation": 30,
     "range": [0, 400], "angle": 60, "filter": {"colour": "#2040ff", "tolerance": 0.3}},
    {"name": "right_eye", "kind": "quality", "position": [6, -3], "orientation": -30,
     "range": [0, 400], "angle": 60, "filter": {"colour": "#2040ff", "tolerance": 0.3}},
    {"name": "near", "kind": "proximity", "position": [7, 0], "range": [0, 80], "angle": 70},
    {"name": "far", "kind": "distance", "position": [7, 0], "range": [0, 300], "angle": 30},
]  # fmt: skip
EFFECTORS = [
    {"name": "left_motor", "position": [-5, 4], "gain": 40, "limit": 200},
    {"name": "right_motor", "position": [-5, -4], "gain": 40, "limit": 200},
    {"name": "paint", "kind": "colour", "gain": 1, "colours": ["#e8c040", "#2040ff"]},
]


def random_network(
    rng: np.random.Generator, effectors: list[dict[str, Any]] = EFFECTORS
) -> dict[str, Any]:
    """A network with one node of every registered type, wired at random."""
    outputs = [s["name"] for s in SENSORS]
    inputs = [e["name"] for e in effectors]
    # Love, hate and avoid learn from their wiring which motor turns the body which way, and a
    # level that sends their outputs through a node that does not pass a route on is refused
    # (levels/README.md, "Steering routes"): their outputs go straight to effectors.
    effector_names = [e["name"] for e in effectors]
    nodes, wires = [], []
    ports: dict[str, tuple[list[str], list[str]]] = {}
    for type_name in sorted(NODE_TYPES):
        node_type = NODE_TYPES[type_name]
        raw = PARAMS.get(type_name, {})
        params = node_type.parse(raw)
        node_id = f"n_{type_name}"
        nodes.append({"id": node_id, "type": type_name, **raw})
        ins = [f"{node_id}.{p}" for p in node_type.inputs(params)]
        outs = [f"{node_id}.{p}" for p in node_type.outputs(params)]
        ports[node_id] = (ins, outs)
        if node_type.one_to_one:  # every pair wired, as the checks ask
            for port in ins:
                wires.append((outputs[int(rng.integers(len(outputs)))], port))
            for port in outs:
                wires.append((port, effector_names[int(rng.integers(len(effector_names)))]))
        else:
            outputs += outs
        inputs += [p for p in ins if not node_type.one_to_one]
    for motor in ("left_motor", "right_motor"):
        wires.append((outputs[int(rng.integers(len(outputs)))], motor))
    for _ in range(EXTRA_WIRES):
        wires.append(
            (outputs[int(rng.integers(len(outputs)))], inputs[int(rng.integers(len(inputs)))])
        )
    loops = [n for n, (ins, outs) in ports.items() if ins and outs and n not in _paired(nodes)]
    for _ in range(FEEDBACK_WIRES):
        node_id = loops[int(rng.integers(len(loops)))]
        ins, outs = ports[node_id]
        wires.append((outs[int(rng.integers(len(outs)))], ins[int(rng.integers(len(ins)))]))
    connections = [
        {
            "from": source,
            "to": target,
            "scale": round(float(rng.uniform(-MAX_SCALE, MAX_SCALE)), 3),
            "offset": round(float(rng.normal(0, 0.2)), 3),
        }
        for source, target in wires
    ]
    return {"nodes": nodes, "connections": connections}


def _paired(nodes: list[dict[str, Any]]) -> set[str]:
    return {n["id"] for n in nodes if NODE_TYPES[n["type"]].one_to_one}


def random_level(rng: np.random.Generator, vehicles: int = VEHICLES) -> dict[str, Any]:
    margin = 60.0
    blueprints = {
        f"kind{b}": {
            "shape": {"circle": RADIUS},
            "sensors": SENSORS,
            "effectors": EFFECTORS if b == 0 else EFFECTORS[:2],  # one kind changes colour
            "network": random_network(rng, EFFECTORS if b == 0 else EFFECTORS[:2]),
        }
        for b in range(BLUEPRINTS)
    }
    positions = rng.uniform(margin, WORLD_SIZE - margin, (vehicles + 12, 2))
    return {
        "format": "vehicles-level",
        "version": 1,
        "world": {
            "size": [WORLD_SIZE, WORLD_SIZE],
            "max_speed": 200,
            "max_pulses": MAX_PULSES,
            "dynamics": str(rng.choice(["first_order", "newtonian"])),
            "collision": str(rng.choice(["inelastic", "elastic"])),
            "seed": int(rng.integers(1 << 30)),
        },
        "obstacles": [
            {"name": f"rock{i}", "shape": {"box": [40, 40]}, "position": list(map(float, p))}
            for i, p in enumerate(positions[vehicles : vehicles + 6])
        ],
        "regions": [
            {
                "name": f"beacon{i}",
                "shape": {"circle": 30},
                "colour": "#2040ff",
                "position": list(map(float, p)),
            }
            for i, p in enumerate(positions[vehicles + 6 :])
        ],
        "blueprints": blueprints,
        "vehicles": [
            {
                "name": f"v{i}",
                "blueprint": f"kind{i % BLUEPRINTS}",
                "position": list(map(float, positions[i])),
                "heading": float(rng.uniform(-180, 180)),
            }
            for i in range(vehicles)
        ],
    }


def rss_bytes() -> int:
    """Resident memory now (Linux), else the peak so far."""
    statm = Path("/proc/self/statm")
    if statm.exists():
        return int(statm.read_text().split()[1]) * resource.getpagesize()
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def settled_rss() -> int:
    """Resident memory after a full garbage collection."""
    gc.collect()
    return rss_bytes()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=200_000, help="steps in all")
    parser.add_argument("--steps-per-level", type=int, default=5_000, help="steps per level")
    parser.add_argument("--seed", type=int, default=0, help="seed of the level generator")
    parser.add_argument("--vehicles", type=int, default=VEHICLES, help="vehicles per level")
    parser.add_argument(
        "--warm-up", type=float, default=WARM_UP, help="fraction of the steps before measuring"
    )
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    done = nan = out = exceptions = levels = 0
    warm_up = int(args.warm_up * args.steps)
    first_rss = settled_rss() if warm_up <= 0 else 0
    start = time.perf_counter()
    stopped = False
    world: World | None = None
    try:
        while done < args.steps:
            steps = min(args.steps_per_level, args.steps - done)
            level_start = done
            try:
                world = World(
                    level_from_data(random_level(rng, args.vehicles), f"<soak level {levels}>")
                )
                for _ in range(steps):
                    world.step()
                    done += 1
                    nan += bool(non_finite(world))
                    out += outside(world) > 0
                    if done == warm_up:
                        first_rss = settled_rss()
            except InputError as exc:
                print(f"level {levels}: an invalid level: {exc.first_line}", file=sys.stderr)
                exceptions += 1
                done = level_start + steps
            except Exception:
                print(f"level {levels}: {traceback.format_exc(limit=-4)}", file=sys.stderr)
                exceptions += 1
                done = level_start + steps
            world = None  # the level is over: free it before the next (module docstring)
            gc.collect()
            levels += 1
            if not first_rss and done >= warm_up:  # a level that raised skipped the warm-up
                first_rss = settled_rss()
            print(
                f"after level {levels}: steps={done} nan={nan} outside={out}"
                f" exceptions={exceptions} rss={rss_bytes() / 2**20:.1f}MiB",
                flush=True,
            )
    except KeyboardInterrupt:  # Ctrl+C: the summary of the steps run so far
        stopped = True
    growth = 100.0 * (settled_rss() - first_rss) / first_rss if first_rss else float("nan")
    seconds = time.perf_counter() - start
    early = " (stopped early)" if stopped else ""
    print(f"levels={levels} vehicles={args.vehicles} seconds={seconds:.0f}{early}")
    counts = f"steps={done} nan={nan} outside={out} exceptions={exceptions}"
    print(f"soak: {counts} rss_growth={growth:.1f}%")
    return 0 if nan == out == exceptions == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
