"""Preparing the compiled kernels before the first run, with progress.

The simulation's hot loops are numba kernels (:mod:`vehicles.jit`), compiled on first use and
then kept in numba's disk cache: beside the package's source (``__pycache__``) when that folder is
writable, else in the user's cache folder (numba's own fallback, ``~/.cache/numba`` on Linux;
``NUMBA_CACHE_DIR`` overrides both). Compiling them all takes tens of seconds once; every later
start loads them in milliseconds each.

:func:`needs_preparing` says cheaply (it reads the caches' index files) whether that first
compile is still to come; :func:`prepare` does it one kernel family at a time on a small world
that has every node type, calling ``progress(done, total, what)`` before each, so the terminal
(:func:`vehicles.run.cli` draws a rich bar on stderr) and the window (a loading line, see
``vehicles.frontend``) can say what is happening instead of hanging. Running a level without
preparing compiles the same kernels at its first step; preparing first only makes the wait
visible.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from vehicles import jit

#: ``progress(done, total, what)``: ``done`` of ``total`` parts are ready; ``what`` comes next.
Progress = Callable[[int, int, str], None]


def _game_kernels() -> list[Any]:
    """The kernels a world step calls from Python (the entries whose machine code is cached)."""
    from vehicles.network import kernels
    from vehicles.world import bodies, dynamics, effectors

    found = [kernels.tick, effectors.act, dynamics.velocities, dynamics.contact_memory]
    found += [bodies._unpack, bodies._pack]
    found += _entries_of(_sensing_modules())
    return found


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


def prepare(progress: Progress | None = None) -> None:
    """Compile (or load) every kernel of the world step, one family at a time.

    Args:
        progress: called as ``progress(done, total, what)`` before each part and once at the
            end (``done == total``, ``what == ""``).
    """
    from vehicles.world import World

    report = progress or (lambda done, total, what: None)
    world: Any = None
    parts: list[tuple[str, Callable[[], None]]] = []

    def build() -> None:
        nonlocal world
        world = World(_small_level())  # reads its sensors once: the sensing kernels

    def think() -> None:
        s, e = world.sensors, world.effectors
        world.evaluator.tick(s.values, s.directions, e.inputs, world.rng)
        world.evaluator.max_pulses = 1  # a network with a cycle or a short pulse limit
        world.evaluator.tick(s.values, s.directions, e.inputs, world.rng)

    def act() -> None:
        push, turn = world.effectors.act()
        b = world.bodies
        v, w = world.dynamics.velocities(push, turn, b.angle, b.velocity, b.angular_velocity)
        b.set_velocities(v, w)

    def observe() -> None:
        b = world.bodies
        b.read()
        world.dynamics.after_step(b.velocity, b.angular_velocity, np.zeros(b.count, dtype=bool))

    parts = [
        ("sensors", build),
        ("network", think),
        ("effectors and dynamics", act),
        ("bodies", observe),
        ("a whole step", lambda: world.step(2)),
    ]
    for done, (what, part) in enumerate(parts):
        report(done, len(parts), what)
        part()
    report(len(parts), len(parts), "")
