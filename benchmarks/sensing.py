"""Time of the sensor read alone, at fixed world size and at fixed density.

Usage: ``python -m benchmarks.sensing [--vehicles N ...] [--reads R] [--tiny]``

For each N it lays out the scene of :func:`benchmarks.scenes.crowd_level` (every vehicle a
seeker with two quality eyes of range 400 and one proximity sensor of range 60, among box
obstacles and blue beacons, inside the four border walls) twice:

- *fixed size*: the 4,000 x 4,000 world with 50 obstacles and 8 beacons, as the scene has;
- *fixed density*: the world's side grows with the square root of N (4,000 at N = 1,000), and
  obstacles and beacons grow with N, so every sensor has as many neighbours at every N.

The shape table and the sensor bank are built directly (the level schema allows at most 5,000
vehicles), the bodies put at random poses, and :meth:`~vehicles.sensing.bank.SensorBank.read`
timed ``R`` times after one untimed read (which compiles the kernel in a fresh cache). Before
printing, a sample of sensors is read again by the brute-force reference
(:mod:`benchmarks.sensing_reference`) and must agree within :data:`AGREEMENT`.

It prints one line per N and layout: the median wall-clock milliseconds per read and their
range over the reads, the median CPU milliseconds (the process's own time, steadier on a busy
machine) and the wall-clock microseconds per sensor. ``--tiny`` runs a small world a few
times (for CI).
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from dataclasses import dataclass

import numpy as np

from benchmarks.scenes import BEACONS, OBSTACLES, WORLD_SIZE, crowd_level
from vehicles.level.schema import LevelSpec, ShapeSpec
from vehicles.sensing.bank import SensorBank
from vehicles.sensing.shapes import ShapeEntry, ShapeTable

DEFAULT_VEHICLES = (1000, 5000, 10000, 20000)
DENSITY_VEHICLES = 1000  # at fixed density, the scene's density at this many vehicles
MARGIN = 100.0  # world units kept free along the walls
WALLS = ("wall_left", "wall_right", "wall_bottom", "wall_top")
AGREEMENT = 1e-9  # largest difference from the reference that still counts as the same
CHECKED_SENSORS = 60  # sensors compared with the reference per layout


@dataclass
class Scene:
    """A laid-out crowd: the shapes, the sensors and the bodies' poses."""

    bank: SensorBank
    position: np.ndarray  # (N, 2) world frame
    angle: np.ndarray  # (N,) radians
    side: float  # world units


def scene(vehicles: int, fixed_density: bool, seed: int = 1) -> Scene:
    """The crowd of ``vehicles`` seekers (see the module docstring)."""
    level: LevelSpec = crowd_level(1, seed)
    blueprint = level.blueprints["seeker"]
    scale = vehicles / DENSITY_VEHICLES if fixed_density else 1.0
    side = WORLD_SIZE * math.sqrt(scale)
    obstacles, beacons = max(1, round(OBSTACLES * scale)), max(1, round(BEACONS * scale))
    rng = np.random.default_rng(seed)
    entries = [
        ShapeEntry(name, None, -1, True, level.world.wall_colour, {"wall": 1.0}, wall=k)
        for k, name in enumerate(WALLS)
    ]
    rock = level.obstacles[0]
    for i in range(obstacles):
        x, y = rng.uniform(MARGIN, side - MARGIN, 2)
        box = ShapeSpec(box=(float(rng.uniform(30, 120)), float(rng.uniform(30, 120))))
        heading = math.radians(float(rng.uniform(0, 90)))
        entries.append(
            ShapeEntry(f"rock{i}", box, -1, True, rock.colour, {}, (x, y), heading_rad=heading)
        )
    beacon = level.regions[0]
    for i in range(beacons):
        x, y = rng.uniform(MARGIN, side - MARGIN, 2)
        entries.append(ShapeEntry(f"beacon{i}", beacon.shape, -1, False, beacon.colour, {}, (x, y)))
    position = rng.uniform(MARGIN, side - MARGIN, (vehicles, 2))
    angle = rng.uniform(-math.pi, math.pi, vehicles)
    for i in range(vehicles):
        entries.append(
            ShapeEntry(
                f"v{i}",
                blueprint.shape,
                i,
                True,
                blueprint.colour,
                {},
                (float(position[i, 0]), float(position[i, 1])),
                float(angle[i]),
            )
        )
    shapes = ShapeTable(entries)
    sensors = [(i, s) for i in range(vehicles) for s in blueprint.sensors]
    bank = SensorBank(sensors, shapes, (side, side))
    return Scene(bank, position, angle, side)


def time_reads(s: Scene, reads: int) -> tuple[list[float], list[float]]:
    """Wall-clock and CPU seconds per read, ``reads`` of each after one untimed read."""
    s.bank.read(s.position, s.angle)
    wall, cpu = [], []
    for _ in range(reads):
        start, start_cpu = time.perf_counter(), time.process_time()
        s.bank.read(s.position, s.angle)
        wall.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    return wall, cpu


def disagreement(s: Scene, seed: int = 0) -> float:
    """Largest difference between the bank's readings and the reference, over a sample."""
    from benchmarks.sensing_reference import reference_read

    bank = s.bank
    rows = np.random.default_rng(seed).choice(
        bank.count, min(CHECKED_SENSORS, bank.count), replace=False
    )
    values, directions = reference_read(bank, s.position, s.angle, rows)
    worst = np.abs(values - bank.values[rows]).max(initial=0.0)
    return float(max(worst, np.abs(directions - bank.directions[rows]).max(initial=0.0)))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m benchmarks.sensing",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--vehicles", type=int, nargs="+", default=list(DEFAULT_VEHICLES))
    parser.add_argument("--reads", type=int, default=20, help="timed reads per size")
    parser.add_argument("--tiny", action="store_true", help="50 vehicles, 3 reads (for CI)")
    parser.add_argument("--no-check", action="store_true", help="skip the reference check")
    args = parser.parse_args(argv)
    if args.tiny:
        args.vehicles, args.reads = [50], 3
    print(
        f"{'layout':>13} {'N':>6} {'side':>7} {'sensors':>8} {'read ms':>9} {'range':>15}"
        f" {'cpu ms':>8} {'us/sensor':>10}   (median over {args.reads} reads)"
    )
    for fixed_density in (False, True):
        layout = "fixed density" if fixed_density else "fixed size"
        for n in args.vehicles:
            s = scene(n, fixed_density)
            wall, cpu = time_reads(s, args.reads)
            times = [t * 1000.0 for t in wall]
            if not args.no_check:
                worst = disagreement(s)
                if worst > AGREEMENT:
                    print(f"the read and the reference disagree by {worst:g} ({layout}, N={n})")
                    return 1
            median = statistics.median(times)
            span = f"{min(times):.2f}-{max(times):.2f}"
            print(
                f"{layout:>13} {n:>6} {s.side:>7.0f} {s.bank.count:>8} {median:>9.2f}"
                f" {span:>15} {statistics.median(cpu) * 1000.0:>8.2f}"
                f" {1000.0 * median / s.bank.count:>10.3f}",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
