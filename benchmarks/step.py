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
sensor readings, checks that both give the same effector inputs, and prints how many times
faster the shared evaluator is (at N up to ``--reference-max``, default 1,000).

The last line is ``ratio=<...> step_ms=<...> speedup=<...>`` for N = 1000 (or the largest N
run, when 1000 is not among them).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np

from benchmarks.reference import ReferenceEvaluator
from benchmarks.scenes import crowd_level
from vehicles.network.evaluator import Evaluator
from vehicles.network.nodes import NODE_TYPES
from vehicles.world import World

DEFAULT_VEHICLES = (100, 1000, 5000)
REFERENCE_N = 1000
COMPARED_TICKS = 20  # network ticks compared with the reference (and timed)
AGREEMENT = 1e-9  # largest difference in an effector input that still counts as the same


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
    out = np.zeros(world.effectors.count)
    fast, slow, worst = [], [], 0.0
    for values, directions in readings:
        start = time.perf_counter()
        shared.tick(values, directions, out, rng)
        fast.append(time.perf_counter() - start)
        start = time.perf_counter()
        expected = reference.tick(values[sensor_index].tolist(), directions[sensor_index].tolist())
        slow.append(time.perf_counter() - start)
        worst = max(worst, float(np.abs(out[effector_index] - np.array(expected)).max()))
    return statistics.median(slow) / statistics.median(fast), worst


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
    args = parser.parse_args(argv)
    print(
        f"{'N':>6} {'sensing':>9} {'network':>9} {'physics':>9} {'other':>9} {'total':>9}"
        f" {'ratio':>7} {'steps/s':>8} {'speedup':>8}   (median ms per motion step)"
    )
    results = {}
    for n in args.vehicles:
        world = World(crowd_level(n))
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
    n = REFERENCE_N if REFERENCE_N in results else max(results)
    r, ratio, speedup = results[n]
    shown = f"{speedup:.1f}" if speedup is not None else "nan"
    print(f"ratio={ratio:.3f} step_ms={r['total']:.3f} speedup={shown}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
