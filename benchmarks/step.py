"""Time per motion step, split into sensing, the network and the pymunk step.

Usage: ``python -m benchmarks.step [--vehicles N ...] [--steps S] [--warmup W]``

For each N it builds :func:`benchmarks.scenes.crowd_level` (N vehicles with three sensors each,
50 obstacles, a 4,000 x 4,000 world), runs ``warmup`` steps, then times ``steps`` steps one by
one and prints the median milliseconds per step of each phase:

- sensing: reading every sensor (neighbour search and nearest points);
- network: the network ticks of the shared evaluator;
- physics: ``pymunk.Space.step``;
- other: effectors, dynamics, moving state in and out of pymunk, the goal;
- total: the whole ``World.step``.

The last line is ``ratio=<(sensing+network)/physics> step_ms=<total>`` at N = 1000 (or at the
largest N run, when 1000 is not among them).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

from benchmarks.scenes import crowd_level
from vehicles.world import World

DEFAULT_VEHICLES = (100, 1000, 5000)
REFERENCE_N = 1000


def measure(vehicles: int, steps: int, warmup: int) -> dict[str, float]:
    world = World(crowd_level(vehicles))
    world.step(warmup)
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
    return {k: statistics.median(v) * 1000.0 for k, v in samples.items()}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.step", description=__doc__)
    parser.add_argument("--vehicles", type=int, nargs="+", default=list(DEFAULT_VEHICLES))
    parser.add_argument("--steps", type=int, default=50, help="timed steps per size")
    parser.add_argument("--warmup", type=int, default=10, help="untimed steps first")
    args = parser.parse_args(argv)
    print(
        f"{'N':>6} {'sensing':>9} {'network':>9} {'physics':>9} {'other':>9} {'total':>9}"
        f" {'ratio':>7}   (median ms per motion step)"
    )
    results = {}
    for n in args.vehicles:
        r = measure(n, args.steps, args.warmup)
        results[n] = r
        ratio = (r["sense"] + r["think"]) / r["move"]
        print(
            f"{n:>6} {r['sense']:>9.3f} {r['think']:>9.3f} {r['move']:>9.3f}"
            f" {r['other']:>9.3f} {r['total']:>9.3f} {ratio:>7.2f}",
            flush=True,
        )
    n = REFERENCE_N if REFERENCE_N in results else max(results)
    r = results[n]
    print(f"ratio={(r['sense'] + r['think']) / r['move']:.3f} step_ms={r['total']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
