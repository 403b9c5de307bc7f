"""The warm start of ``python main.py run``: how long a whole run of a few steps takes, as a
process, once the kernels are in numba's cache.

Each run is a fresh process, timed from outside (start to exit: the interpreter's start, the
imports, numba setting up its CPU target and loading each cached kernel, the steps, and the
exit); one unmeasured run first makes sure the kernels are compiled and cached. Standard error
is not a terminal, so no progress bar is drawn and the start does not look whether the kernels
need preparing (a terminal adds that look: a few milliseconds). The children run without
``PYTHONDONTWRITEBYTECODE``, so they read compiled bytecode as a user's Python does. Prints
each run's wall and CPU seconds, the median and range, the machine's load before and after,
and then, with ``--breakdown``, where one run's CPU time goes; the last line is
``startup: warm_s=… runs=…`` (``warm_s``: the median wall seconds).

    python -m benchmarks.startup --runs 9
    python -m benchmarks.startup --level levels/paper-path-finding.toml --breakdown

The issue's figure (a warm start adds at most 0.3 s to ``python main.py run``) is this median
less that of the last commit before numba (``3d056e1^``) run the same way, interleaved.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

from vehicles.resources import LEVELS_DIR

MAIN = Path(__file__).resolve().parent.parent / "main.py"
DEFAULT_LEVEL = LEVELS_DIR / "braitenberg-2b.toml"
DEFAULT_RUNS = 9
DEFAULT_STEPS = 10  # a few steps: the start, not the simulation

# A child that times, in CPU seconds, the parts of the same run: what vehicles.run.entry and
# vehicles.run.cli do for a plain run, step by step; the parent adds the exit.
BREAKDOWN = """
import gc, sys, time
T = time.process_time
marks = [("interpreter start", T())]
gc.disable()
import vehicles.run.cli
from vehicles.level.io import load_level
from vehicles.world.world import World
gc.freeze(); gc.enable()
marks.append(("imports (numba among them)", T()))
level = load_level(sys.argv[1])
marks.append(("level read", T()))
world = World(level)
marks.append(("world built (numba's target set-up, first kernel loads)", T()))
world.step()
marks.append(("first step (the other kernels' loads)", T()))
for _ in range(int(sys.argv[2]) - 1):
    world.step()
marks.append(("the other steps", T()))
start = 0.0
for what, at in marks:
    print(f"  {at - start:7.3f} s  {what}")
    start = at
print(start)
gc.freeze()
"""


def _child_env() -> dict[str, str]:
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def time_run(command: list[str]) -> tuple[float, float]:
    """Wall and CPU seconds (user + system) of one run of ``command`` as a whole process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, env=_child_env())
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode not in (0, 1):  # 1: the goal was not met in so few steps
        sys.exit(f"{' '.join(command)} failed ({done.returncode}):\n{done.stderr}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def _load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def _spread(values: list[float]) -> str:
    return f"median {statistics.median(values):.3f} (min {min(values):.3f}, max {max(values):.3f})"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=DEFAULT_RUNS, help="measured runs")
    parser.add_argument("--level", default=str(DEFAULT_LEVEL), help="a level file (TOML)")
    parser.add_argument("--steps", type=int, default=DEFAULT_STEPS, help="motion steps a run")
    parser.add_argument(
        "--breakdown", action="store_true", help="also time the parts of one run (CPU seconds)"
    )
    args = parser.parse_args(argv)
    command = [sys.executable, str(MAIN), "run", args.level, "--steps", str(args.steps)]
    print(f"python main.py run {args.level} --steps {args.steps}; load before: {_load()}")
    time_run(command)  # compiles and caches the kernels if they are not yet
    walls, cpus = [], []
    for k in range(args.runs):
        wall, cpu = time_run(command)
        walls.append(wall)
        cpus.append(cpu)
        print(f"run {k + 1}: {wall:.3f} s wall, {cpu:.3f} s CPU")
    print(f"wall s: {_spread(walls)}")
    print(f"CPU s:  {_spread(cpus)}")
    print(f"load after: {_load()}")
    if args.breakdown:
        print("one run, in CPU seconds:")
        child = [sys.executable, "-c", BREAKDOWN, args.level, str(args.steps)]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        done = subprocess.run(child, capture_output=True, text=True, env=_child_env())
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if done.returncode != 0:
            sys.exit(f"the breakdown failed:\n{done.stderr}")
        *parts, measured = done.stdout.splitlines()
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        print("\n".join(parts))
        print(f"  {cpu - float(measured):7.3f} s  exit")
    print(f"startup: warm_s={statistics.median(walls):.3f} runs={args.runs}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
