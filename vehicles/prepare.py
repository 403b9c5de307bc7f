"""Preparing the compiled kernels before the first run, with progress.

The simulation's hot loops are numba kernels (:mod:`vehicles.jit`), compiled on first use and
then kept in numba's disk cache: beside the package's source (``__pycache__``) when that folder is
writable, else in the user's cache folder (numba's own fallback, ``~/.cache/numba`` on Linux;
``NUMBA_CACHE_DIR`` overrides both). Compiling them all takes about 20 s of processor time
once (``python -m benchmarks.startup --cold``); every later start loads them in milliseconds
each.

:func:`needs_preparing` says cheaply (it reads the caches' index files) whether that first
compile is still to come; :func:`prepare` does it one kernel family at a time on a small world
that has every node type, calling ``progress(done, total, what)`` before each, so that the
terminal (a rich bar on stderr, :mod:`vehicles.run.progressbar`) and the window (a line on
the title screen, ``vehicles.frontend.preparing``) can say what is happening. The game runs it
in a worker process while its window is already open (:mod:`vehicles.preparation`); a
headless run on a terminal runs it first, in its own process. Running a level without
preparing compiles the same kernels at its first step; preparing first only makes the wait
visible.
"""

from __future__ import annotations

import gc
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

import numpy as np

from vehicles import jit

#: ``progress(done, total, what)``: ``done`` of ``total`` parts are ready; ``what`` comes next.
Progress = Callable[[int, int, str], None]
#: A part of the preparation: what it is (as the progress says), and what compiles it.
Part = tuple[str, Callable[[], None]]

#: The collector's thresholds while compiling (objects allocated, then collections of the
#: younger generation, before the next collection of each generation; Python's defaults are
#: 700, 10, 10). numba's compiler makes millions of objects, most of which live until the
#: compile of a kernel ends, and the collector walks them again and again: with these
#: thresholds a cold :func:`prepare` took 19.8 s of processor time instead of 23.2 (the 2-core
#: test machine), for about 50 MB more memory at its peak.
COMPILING_THRESHOLDS = (50_000, 1_000, 1_000)


def _game_kernels() -> list[Any]:
    """The kernels a world step calls from Python or by address (whose machine code is
    cached); those that share rows among the cores only where there is more than one."""
    from vehicles.network import kernels
    from vehicles.world import bodies, dynamics, effectors

    sharing = _sharing_kernels()
    found = [kernels.settle_tick, kernels.pulse_rows]
    found += [effectors.act, dynamics.velocities, dynamics.contact_memory]
    found += [bodies._unpack, bodies._pack]
    found += [k for k in _entries_of(_sensing_modules()) if k not in sharing]
    return found + sharing if _shares() else found


def _sharing_kernels() -> list[Any]:
    """The kernels that share a world's rows among the cores (compiled only where they can
    run: see :func:`_shares`)."""
    from vehicles.network import kernels
    from vehicles.sensing import kernels as sensing

    return [jit.run_chunks, kernels.shared_tick, kernels._settle_task, sensing._read_task]


def _shares() -> bool:
    """Whether this process may share rows among cores (one thread: never)."""
    return bool(jit.numba.get_num_threads() > 1)


def _sensing_modules() -> list[Any]:
    import importlib
    import pkgutil

    import vehicles.sensing as sensing

    return [
        importlib.import_module(f"vehicles.sensing.{info.name}")
        for info in pkgutil.iter_modules(sensing.__path__)
    ]


def _entries_of(modules: Sequence[Any]) -> list[Any]:
    """Cached kernels defined in ``modules`` that are not compiled into their callers."""
    from numba.core.caching import FunctionCache
    from numba.core.registry import CPUDispatcher

    found = []
    for module in modules:
        for value in vars(module).values():
            if (
                isinstance(value, CPUDispatcher)
                and value.py_func.__module__ == module.__name__
                and value.targetoptions.get("inline", "never") == "never"
                and isinstance(getattr(value, "_cache", None), FunctionCache)  # cache=True
            ):
                found.append(value)
    return found


def needs_preparing() -> bool:
    """Whether some kernel of the world step is not in numba's cache yet (a first run)."""
    return not all(jit.is_cached(k) for k in _game_kernels())


def _small_level() -> Any:
    """A level with one vehicle whose network has every node type, and a few objects."""
    from vehicles.level.io import level_from_data
    from vehicles.network.nodes import NODE_TYPES

    nodes = [{"id": name, "type": name} for name in NODE_TYPES]
    data = {
        "format": "vehicles-level",
        "version": 1,
        "name": "preparing",
        "world": {"size": [200.0, 200.0], "max_speed": 100},
        "obstacles": [{"name": "rock", "shape": {"box": [20.0, 20.0]}, "position": [150.0, 100.0]}],
        "regions": [
            {"name": "food", "shape": {"circle": 10.0}, "colour": "#2040ff", "position": [50, 50]}
        ],
        "blueprints": {
            "probe": {
                "shape": {"circle": 5.0},
                "sensors": [
                    {
                        "name": "eye",
                        "kind": "quality",
                        "range": [0, 100],
                        "angle": 90,
                        "filter": {"colour": "#2040ff"},
                    },
                    {"name": "near", "kind": "proximity", "range": [0, 30], "angle": 60},
                ],
                "effectors": [
                    {"name": "left", "position": [-3, 2]},
                    {"name": "right", "position": [-3, -2]},
                ],
                "network": {
                    "nodes": nodes,
                    "connections": [
                        {"from": "eye", "to": "transfer"},
                        {"from": "transfer", "to": "left"},
                        {"from": "near", "to": "history"},
                        {"from": "history", "to": "right"},
                    ],
                },
            }
        },
        "vehicles": [{"name": "p", "blueprint": "probe", "position": [100.0, 100.0]}],
    }
    return level_from_data(data, "<preparing>")


@contextmanager
def _collecting_seldom() -> Iterator[None]:
    """The collector at :data:`COMPILING_THRESHOLDS` for the ``with`` block."""
    before = gc.get_threshold()
    gc.set_threshold(*COMPILING_THRESHOLDS)
    try:
        yield
    finally:
        gc.set_threshold(*before)


def prepare(
    progress: Progress | None = None, tiny: bool = False, also: Sequence[Part] = ()
) -> None:
    """Compile (or load) every kernel of the world step, one family at a time.

    Args:
        progress: called as ``progress(done, total, what)`` before each part and once at the
            end (``done == total``, ``what == ""``).
        tiny: prepare one small kernel only (the dynamics' contact memory: about a second
            cold), to try a first start quickly.
        also: parts to prepare after these (the window's drawing kernels).
    """
    report = progress or (lambda done, total, what: None)
    parts = [*(_tiny_parts() if tiny else _parts()), *also]
    with _collecting_seldom():
        for done, (what, part) in enumerate(parts):
            report(done, len(parts), what)
            part()
    report(len(parts), len(parts), "")


def _tiny_parts() -> list[Part]:
    from vehicles.world import dynamics

    def contact_memory() -> None:
        n = 3
        flat, pairs = np.zeros(n), np.zeros((n, 2))
        touching = np.ones(n, dtype=np.int64)
        dynamics.contact_memory(pairs, flat, touching, pairs.copy(), flat.copy(), pairs, flat)

    return [("the dynamics' contact memory", contact_memory)]


def _parts() -> list[Part]:
    """The parts of :func:`prepare`, in order, each a name and what compiles it."""
    from vehicles.cores import SHARED, CoreShare
    from vehicles.network import kernels
    from vehicles.world import World

    world: Any = None

    def laws() -> None:
        kernels.LAWS_AT()  # the address of the laws' machine code: compiled or loaded

    def build() -> None:
        nonlocal world
        world = World(_small_level())  # reads its sensors once: the sensing kernels

    def think() -> None:
        s, e = world.sensors, world.effectors
        world.evaluator.tick(s.values, s.directions, e.inputs, world.rng)
        pulses, world.evaluator.max_pulses = world.evaluator.max_pulses, 0
        world.evaluator.tick(s.values, s.directions, e.inputs, world.rng)  # settled by pulses
        world.evaluator.max_pulses = pulses

    def share() -> None:
        if not _shares():
            return
        s, e = world.sensors, world.effectors
        for group in world.evaluator.groups:
            group.cores = CoreShare(0, always=SHARED)
        world.evaluator.tick(s.values, s.directions, e.inputs, world.rng)
        s.cores = CoreShare(0, always=SHARED)
        s.read(world.bodies.position, world.bodies.angle)

    def act() -> None:
        push, turn = world.effectors.act()
        b = world.bodies
        v, w = world.dynamics.velocities(push, turn, b.angle, b.velocity, b.angular_velocity)
        b.set_velocities(v, w)

    def observe() -> None:
        b = world.bodies
        b.read()
        world.dynamics.after_step(b.velocity, b.angular_velocity, world.collisions.body_contacts)

    return [
        ("node laws", laws),
        ("sensors", build),
        ("network", think),
        ("sharing among the cores", share),
        ("effectors and dynamics", act),
        ("bodies", observe),
        ("a whole step", lambda: world.step(2)),
    ]
