"""Time per motion step, split into sensing, the network and the pymunk step.

Usage: ``python -m benchmarks.step [--vehicles N ...] [--steps S] [--warmup W]``

For each N it builds :func:`benchmarks.scenes.crowd_level` (N vehicles, each with two quality
eyes and one proximity sensor wired through love, avoid and arbitrate to two motors, among 50
obstacles in a 4,000 x 4,000 world), runs ``warmup`` steps, then times ``steps`` steps one by
one and prints the median milliseconds per step of each phase:

- sensing: reading every sensor (neighbour search and nearest points);
- network: the network ticks of the shared evaluator;
- physics: ``pymunk.Space.step``;
- other: effectors, dynamics, moving state in and out of pymunk, the goal;
- total: the whole ``World.step``;

and the ratio (sensing + network) / physics. It then runs the plain reference evaluator of
:mod:`benchmarks.reference` (one Python loop per vehicle and per node) on the same recorded
sensor readings, checks that both give the same effector inputs (to within 1e-9; it stops with
exit status 1 before printing any speed-up if they do not), and prints how many times faster
the compiled network kernel is (at N up to ``--reference-max``, default 1,000).

Then it times a level with one vehicle (``--level``, default ``levels/braitenberg-2b.toml``)
headless: motion steps per second, the median of ``--repeats`` runs of 2,000 steps (the fixed
cost per step). Compiling the kernels is not timed: they are prepared first
(:mod:`vehicles.prepare`).

The last line is ``ratio=<...> step_ms=<...> speedup=<...> steps_per_s=<...>`` for N = 1000 (or
the largest N run, when 1000 is not among them), ``steps_per_s`` being that N's motion steps per
second.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np

from benchmarks.reference import ReferenceEvaluator
from benchmarks.scenes import crowd_level
from vehicles.level import load_level
from vehicles.level.schema import MAX_OBJECTS, LevelSpec
from vehicles.network.evaluator import Evaluator
from vehicles.network.nodes import NODE_TYPES
from vehicles.prepare import prepare
from vehicles.world import World

DEFAULT_VEHICLES = (100, 1000, 5000)
REFERENCE_N = 1000
COMPARED_TICKS = 20  # network ticks compared with the reference (and timed)
AGREEMENT = 1e-9  # largest difference in an effector input that still counts as the same
ONE_VEHICLE_LEVEL = "levels/braitenberg-2b.toml"
LEVEL_STEPS = 2000  # steps per timed run of the one-vehicle level


def crowd(vehicles: int) -> LevelSpec:
    """:func:`crowd_level` of any size: a level file holds at most ``MAX_OBJECTS`` vehicles, so
    a larger crowd joins several (copies of validated levels, the vehicles renamed)."""
    if vehicles <= MAX_OBJECTS:
        return crowd_level(vehicles)
    parts, batch = [], 0
    while sum(len(p.vehicles) for p in parts) < vehicles:
        count = min(MAX_OBJECTS, vehicles - sum(len(p.vehicles) for p in parts))
        level = crowd_level(count, seed=1 + batch)
        renamed = [v.model_copy(update={"name": f"b{batch}_{v.name}"}) for v in level.vehicles]
        parts.append(level.model_copy(update={"vehicles": tuple(renamed)}))
        batch += 1
    joined = tuple(v for p in parts for v in p.vehicles)
    return parts[0].model_copy(update={"vehicles": joined})


def measure(world: World, steps: int) -> dict[str, float]:
    samples: dict[str, list[float]] = {k: [] for k in ("sense", "think", "move", "other", "total")}
    for _ in range(steps):
        world.profile = {}
        start = time.perf_counter()
        world.step()
        total = time.perf_counter() - start
        p = world.profile
        samples["sense"].append(p["sense"])
        samples["think"].append(p["think"])
        samples["move"].append(p["move"])
        samples["other"].append(total - p["sense"] - p["think"] - p["move"])
        samples["total"].append(total)
    world.profile = None
    return {k: statistics.median(v) * 1000.0 for k, v in samples.items()}


def compare_with_reference(world: World) -> tuple[float, float]:
    """Speed-up of the shared evaluator over the reference, and their largest disagreement.

    Both start from rest and are fed the same sensor readings, recorded from ``world`` over
    :data:`COMPARED_TICKS` steps.
    """
    readings = []
    for _ in range(COMPARED_TICKS):
        world.step()
        readings.append((world.sensors.values.copy(), world.sensors.directions.copy()))
    controllers = world.evaluator.controllers
    shared = Evaluator(controllers, NODE_TYPES, world.spec.max_pulses)
    reference = ReferenceEvaluator.for_controllers(controllers, NODE_TYPES, world.spec.max_pulses)
    sensor_index = np.array([c.sensor_index for c in controllers])
    effector_index = np.array([c.effector_index for c in controllers])
    rng = np.random.default_rng(0)
    shared_rng = np.random.default_rng(0)
    out = np.zeros(world.effectors.count)
    fast, slow, worst = [], [], 0.0
    for values, directions in readings:
        start = time.perf_counter()
        shared.tick(values, directions, out, shared_rng)
        fast.append(time.perf_counter() - start)
        start = time.perf_counter()
        expected = reference.tick(
            values[sensor_index].tolist(), directions[sensor_index].tolist(), rng
        )
        slow.append(time.perf_counter() - start)
        worst = max(worst, float(np.abs(out[effector_index] - np.array(expected)).max()))
    return statistics.median(slow) / statistics.median(fast), worst


def level_steps_per_second(path: str, repeats: int) -> tuple[float, float, float]:
    """Median, lowest and highest motion steps per second of a level, headless."""
    world = World(load_level(path))
    world.step(100)
    rates = []
    for _ in range(repeats):
        start = time.perf_counter()
        world.step(LEVEL_STEPS)
        rates.append(LEVEL_STEPS / (time.perf_counter() - start))
    return statistics.median(rates), min(rates), max(rates)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m benchmarks.step",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--vehicles", type=int, nargs="+", default=list(DEFAULT_VEHICLES))
    parser.add_argument("--steps", type=int, default=50, help="timed steps per size")
    parser.add_argument("--warmup", type=int, default=10, help="untimed steps first")
    parser.add_argument(
        "--reference-max",
        type=int,
        default=REFERENCE_N,
        help="largest N to run the slow reference evaluator at",
    )
    parser.add_argument("--level", default=ONE_VEHICLE_LEVEL, help="the one-vehicle level")
    parser.add_argument("--repeats", type=int, default=5, help="timed runs of the level")
    args = parser.parse_args(argv)
    prepare()  # compile (or load) the kernels before anything is timed
    print(
        f"{'N':>6} {'sensing':>9} {'network':>9} {'physics':>9} {'other':>9} {'total':>9}"
        f" {'ratio':>7} {'steps/s':>8} {'speedup':>8}   (median ms per motion step)"
    )
    results = {}
    for n in args.vehicles:
        world = World(crowd(n))
        world.step(args.warmup)
        r = measure(world, args.steps)
        ratio = (r["sense"] + r["think"]) / r["move"]
        speedup = None
        if n <= args.reference_max:
            speedup, worst = compare_with_reference(world)
            if worst > AGREEMENT:
                print(f"the shared and reference evaluators disagree by {worst:g} at N={n}")
                return 1
        results[n] = (r, ratio, speedup)
        shown = f"{speedup:>7.0f}x" if speedup is not None else f"{'-':>8}"
        print(
            f"{n:>6} {r['sense']:>9.3f} {r['think']:>9.3f} {r['move']:>9.3f}"
            f" {r['other']:>9.3f} {r['total']:>9.3f} {ratio:>7.2f} {1000 / r['total']:>8.1f}"
            f" {shown}",
            flush=True,
        )
    if args.repeats > 0:
        median, low, high = level_steps_per_second(args.level, args.repeats)
        print(
            f"{args.level}: {median:.0f} steps/s headless (median of {args.repeats} runs of"
            f" {LEVEL_STEPS} steps; {low:.0f}-{high:.0f})"
        )
    n = REFERENCE_N if REFERENCE_N in results else max(results)
    r, ratio, speedup = results[n]
    shown = f"{speedup:.1f}" if speedup is not None else "nan"
    print(
        f"ratio={ratio:.3f} step_ms={r['total']:.3f} speedup={shown}"
        f" steps_per_s={1000 / r['total']:.1f}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
