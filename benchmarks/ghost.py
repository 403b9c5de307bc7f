"""The ghost of the future on a campaign level: how long a 5 s ghost takes, and where it goes.

Usage: ``python -m benchmarks.ghost [--level 10-narrow-gap] [--seconds 5] [--repeats 15]
[--tiny]``

The level is played with its reference solution for 2 s (no contact then), and a pending change
is the one a player drags: the avoid node's range, a new value at every ghost
(:class:`~vehicles.explain.ghost.Foresight`, :mod:`vehicles.explain.ghost`). Timed, each
``--repeats`` times, median (wall clock, and this process's CPU time, which on a machine shared
with other work leaves out the waits for a core):

- the parts: one world copy; the steps of one future;
- a cold ghost: both futures run, with and without the change (the first ghost after the world
  moved on);
- a ghost while the change is dragged: the future without it kept, one future run (what the
  window does 20 times a second).

The last line is ``ghost: level=NAME steps=N ms=<dragged, wall> cold_ms=<cold, wall>``.
``--tiny`` runs 0.5 s futures and three repeats, for a quick check.

``--drift`` measures instead how far a ghost made during a contact strays from the world's real
future (the figures in :mod:`vehicles.explain.ghost`): on every shipped level (a campaign level
with its solution), at every fifth step with a solid contact cached, up to 12 a level, a 5 s
future of a copy against that of the same world built and run again from the start; its last
line is ``drift: copies=N exact=N max=<world units> same_outcome=N``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from collections.abc import Callable

from vehicles.commands import EditNetwork, Session
from vehicles.explain.ghost import Foresight, future, steps_ahead
from vehicles.level.io import load_level
from vehicles.level.solution import apply_solution, load_solution
from vehicles.network.edits import SetParams
from vehicles.resources import LEVELS_DIR
from vehicles.world.world import World

LEVEL = "10-narrow-gap"
PLAYED = 100  # motion steps played before the ghosts (2 s)
VEHICLE = "seeker"  # the level's one vehicle
RANGES = (20.0, 120.0)  # the avoid range dragged over, world units
MS = 1e3


def load() -> str:
    one, five, fifteen = os.getloadavg()
    return f"{one:.2f} {five:.2f} {fifteen:.2f}"


def timed(work: Callable[[int], object], repeats: int) -> tuple[float, float]:
    """Median wall and CPU milliseconds of ``work(k)`` for ``k`` in ``range(repeats)``."""
    walls, cpus = [], []
    for k in range(repeats):
        wall, cpu = time.perf_counter(), time.process_time()
        work(k)
        walls.append((time.perf_counter() - wall) * MS)
        cpus.append((time.process_time() - cpu) * MS)
    return statistics.median(walls), statistics.median(cpus)


def played(name: str) -> World:
    level = load_level(LEVELS_DIR / "campaign" / f"{name}.toml")
    solution = LEVELS_DIR / "solutions" / f"{name}.toml"
    if solution.exists():
        level = apply_solution(level, load_solution(level, solution))
    session = Session(level)
    session.world.step(PLAYED)
    return session.world


def dragged(world: World, k: int, repeats: int) -> list[EditNetwork]:
    """The ``k``-th value of the dragged avoid range, as the pending change."""
    low, high = RANGES
    value = low + (high - low) * k / max(1, repeats - 1)
    name = next(o.name for o in world.moving if o.role == "vehicle")
    edit = SetParams("avoid", {"range": [0.0, round(value, 3)]})
    return [EditNetwork(name, edit, scope="blueprint")]


DRIFT_EVERY = 5  # contact steps between measured copies
DRIFT_PER_LEVEL = 12  # copies measured on a level at most
DRIFT_STEPS = 1500  # motion steps a level is searched for contacts


def drift() -> None:
    """How far ghosts made during a contact stray (see the module docstring)."""
    import numpy as np

    from vehicles.replay.playback import copies_exactly

    paths = sorted((LEVELS_DIR / "campaign").glob("*.toml")) + [
        p for p in sorted(LEVELS_DIR.glob("*.toml")) if p.name != "campaign.toml"
    ]
    found = []
    for path in paths:
        level = load_level(path)
        solution = LEVELS_DIR / "solutions" / path.name
        if path.parent.name == "campaign" and solution.exists():
            level = apply_solution(level, load_solution(level, solution))
        world = Session(level).world
        measured = 0
        for step in range(1, DRIFT_STEPS):
            world.step()
            if copies_exactly(world) or step % DRIFT_EVERY or measured >= DRIFT_PER_LEVEL:
                continue
            ghost = future(world.copy(), steps_ahead(world, 5.0))
            again = Session(level).world
            again.step(step)
            real = future(again, steps_ahead(world, 5.0))
            common = min(ghost.made, real.made) + 1
            apart = float(np.nanmax(np.abs(ghost.paths[:common] - real.paths[:common])))
            found.append((apart, ghost.summary == real.summary))
            measured += 1
        print(f"{path.stem}: {measured} copies during a contact")
    apart = [a for a, _ in found]
    print(
        f"drift: copies={len(found)} exact={apart.count(0.0)} max={max(apart, default=0.0):.3g}"
        f" same_outcome={sum(same for _, same in found)}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--level", default=LEVEL, help="a campaign level's name")
    parser.add_argument("--seconds", type=float, default=5.0, help="simulated seconds ahead")
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--tiny", action="store_true", help="0.5 s futures, three repeats")
    parser.add_argument("--drift", action="store_true", help="ghosts made during contacts")
    args = parser.parse_args()
    if args.drift:
        drift()
        return
    seconds, repeats = (0.5, 3) if args.tiny else (args.seconds, args.repeats)
    world = played(args.level)
    steps = steps_ahead(world, seconds)
    print(f"load before (1, 5, 15 min): {load()}")
    print(f"level {args.level}: {len(world.moving)} moving, {len(world.objects)} objects,"
          f" {steps} steps ({seconds:g} s) ahead")  # fmt: skip
    Foresight(seconds).ghost(world, dragged(world, 0, repeats))  # compiled, cached, warm
    copy_ms = timed(lambda k: world.copy(), repeats)
    steps_ms = timed(lambda k: future(world.copy(), steps), repeats)
    cold = timed(lambda k: Foresight(seconds).ghost(world, dragged(world, k, repeats)), repeats)
    foresight = Foresight(seconds)
    foresight.ghost(world, dragged(world, repeats, repeats + 1))  # the future without, kept
    drag = timed(lambda k: foresight.ghost(world, dragged(world, k, repeats)), repeats)
    ghost = foresight.ghost(world, dragged(world, 0, repeats))
    print(f"one world copy: {copy_ms[0]:.2f} ms ({copy_ms[1]:.2f} ms CPU)")
    print(f"one future (a copy and {steps} steps): {steps_ms[0]:.2f} ms ({steps_ms[1]:.2f} ms CPU)")
    print(f"cold ghost, both futures run: {cold[0]:.2f} ms ({cold[1]:.2f} ms CPU)")
    print(f"ghost while dragging, the future without kept: {drag[0]:.2f} ms ({drag[1]:.2f} ms CPU)")
    print(f"at range {RANGES[0]:g} the paths part at step {ghost.first} (from {world.step_count})")
    print(f"load after (1, 5, 15 min): {load()}")
    print(f"ghost: level={args.level} steps={steps} ms={drag[0]:.2f} cold_ms={cold[0]:.2f}")


if __name__ == "__main__":
    main()
