"""How long a start takes: warm, ``python main.py run`` once the kernels are in numba's cache;
cold, the game's first start with an empty cache (``--cold``).

Warm: each run is a fresh process, timed from outside (start to exit: the interpreter's start,
the imports, numba setting up its CPU target and loading each cached kernel, the steps, and the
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

Cold (``--cold``): each run starts the game's window (SDL's dummy video driver: no display
needed) in a fresh process with a fresh, empty ``NUMBA_CACHE_DIR`` and its own data folder,
as ``python main.py`` does, and reports, from the moment the process is started:

- ``title_s``: wall seconds until the title screen has handled an event (a key press posted
  to it), that is, until it answers the player, while the kernels compile behind it;
- ``ready_s``: wall seconds until the compile has ended;
- ``cold_cpu_s``: processor seconds the compile took (the preparing worker's own, as it
  reports them, imports included);

and the processor seconds of the whole start (the game's process and the worker). The last
line is ``startup: cold_cpu_s=… title_s=… runs=…`` (medians). ``--tiny`` has the worker
prepare one small kernel only, to try the measurement in a second or two (the tests do).

    python -m benchmarks.startup --cold
    python -m benchmarks.startup --cold --runs 3
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from vehicles.resources import LEVELS_DIR

MAIN = Path(__file__).resolve().parent.parent / "main.py"
DEFAULT_LEVEL = LEVELS_DIR / "braitenberg-2b.toml"
DEFAULT_RUNS = 9
DEFAULT_COLD_RUNS = 1  # a cold start compiles everything: tens of seconds of processor time
DEFAULT_STEPS = 10  # a few steps: the start, not the simulation
TITLE_LINE, READY_LINE = "title", "ready"  # what the cold child says, and when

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


# The cold child: the game as main.py starts it (the process entry, the command line, the
# window), with the window's loop replaced by one that posts a key press to the title screen
# and says "title" once the screen has handled it (and whether the compile was still running
# then), then "ready" with the worker's processor seconds once the compile has ended.
COLD = """
import sys
import pygame
from vehicles.frontend import app, preparing
from vehicles.preparation import Preparation, worker_command
from vehicles.run.entry import command_line

if sys.argv[1] == "tiny":
    preparing.start_preparation = lambda: Preparation(worker_command(tiny=True))


def measured(game):
    title, heard = game.screen, []
    answer = title.handle
    title.handle = lambda event: (heard.append(event), answer(event))
    pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=pygame.K_F12, mod=0, unicode=""))
    clock = pygame.time.Clock()

    def frame():
        game.frame(clock.tick(60) / 1000.0, game.events())
        pygame.display.flip()

    while not heard:
        frame()
    preparation = game.preparation
    print("title", int(preparation is not None and not preparation.finished), flush=True)
    while preparation is not None and not preparation.finished:
        frame()
    frame()
    if preparation is not None and preparation.failure is not None:
        sys.exit(f"preparing failed: {preparation.failure}")
    print("ready", preparation.cpu_seconds if preparation is not None else 0.0, flush=True)
    pygame.quit()
    return 0


app.App.run = measured
sys.exit(command_line([]))
"""


def cold_start(tiny: bool) -> dict[str, float]:
    """One cold start (see the module docstring): its seconds, by name."""
    cache = tempfile.mkdtemp(prefix="vehicles-cold-numba-")
    data = tempfile.mkdtemp(prefix="vehicles-cold-data-")
    env = _child_env()
    env.update(
        NUMBA_CACHE_DIR=cache,
        VEHICLES_DATA_DIR=data,
        SDL_VIDEODRIVER="dummy",
        SDL_AUDIODRIVER="dummy",
        PYTHONPATH=os.pathsep.join([str(MAIN.parent), *filter(None, [env.get("PYTHONPATH")])]),
    )
    command = [sys.executable, "-c", COLD, "tiny" if tiny else "all"]
    times: dict[str, float] = {}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    errors = tempfile.TemporaryFile(mode="w+")  # noqa: SIM115  (closed below)
    try:
        with subprocess.Popen(
            command, stdout=subprocess.PIPE, stderr=errors, text=True, env=env
        ) as child:
            assert child.stdout is not None
            for line in child.stdout:
                word, *values = line.split() or [""]
                if word == TITLE_LINE:
                    times["title_s"] = time.perf_counter() - start
                    times["compiling_then"] = float(values[0])
                elif word == READY_LINE:
                    times["ready_s"] = time.perf_counter() - start
                    times["cold_cpu_s"] = float(values[0])
        if child.returncode != 0 or "ready_s" not in times:
            errors.seek(0)
            sys.exit(f"the cold start failed ({child.returncode}):\n{errors.read()}")
    finally:
        errors.close()
        shutil.rmtree(cache, ignore_errors=True)
        shutil.rmtree(data, ignore_errors=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    times["all_cpu_s"] = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return times


def cold(runs: int, tiny: bool) -> int:
    """``runs`` cold starts, one after another; prints each and the medians."""
    print(f"cold starts of the game's window{' (tiny)' if tiny else ''}; load before: {_load()}")
    found = []
    for k in range(runs):
        times = cold_start(tiny)
        found.append(times)
        behind = "compiling behind it" if times["compiling_then"] else "compile already done"
        print(
            f"run {k + 1}: title answers after {times['title_s']:.2f} s ({behind}); ready after"
            f" {times['ready_s']:.2f} s; compile {times['cold_cpu_s']:.2f} s CPU, whole start"
            f" {times['all_cpu_s']:.2f} s CPU"
        )
    print(f"load after: {_load()}")
    cpu = statistics.median(t["cold_cpu_s"] for t in found)
    title = statistics.median(t["title_s"] for t in found)
    print(f"startup: cold_cpu_s={cpu:.2f} title_s={title:.2f} runs={runs}")
    return 0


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
    parser.add_argument(
        "--runs", type=int, help=f"measured runs ({DEFAULT_RUNS} warm, {DEFAULT_COLD_RUNS} cold)"
    )
    parser.add_argument("--level", default=str(DEFAULT_LEVEL), help="a level file (TOML)")
    parser.add_argument("--steps", type=int, default=DEFAULT_STEPS, help="motion steps a run")
    parser.add_argument(
        "--breakdown", action="store_true", help="also time the parts of one run (CPU seconds)"
    )
    parser.add_argument(
        "--cold", action="store_true", help="time the game's first start, with an empty cache"
    )
    parser.add_argument(
        "--tiny", action="store_true", help="with --cold: prepare one small kernel only"
    )
    args = parser.parse_args(argv)
    if args.cold:
        return cold(args.runs or DEFAULT_COLD_RUNS, args.tiny)
    args.runs = args.runs or DEFAULT_RUNS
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
