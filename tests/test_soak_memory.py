"""A dropped world gives its physics memory back at once, not when the cycle collector runs.

pymunk's collision handlers hold their space back, so before ``vehicles.world.collisions.release``
every dead world's space (about 400 KiB of chipmunk memory even for a small level) waited for a
full collection, which a process running world after world (the soak benchmark, a campaign
check, a sweep's worker, a replay's snapshots) rarely gets. The collector is switched off here
to stand for "not yet".
"""

from __future__ import annotations

import ctypes
import ctypes.util
import gc
import weakref
from collections.abc import Callable, Iterator
from contextlib import contextmanager

import numpy as np
import pytest

from benchmarks.soak import RADIUS, WORLD_SIZE, random_level
from vehicles.level.io import level_from_data
from vehicles.level.schema import LevelSpec
from vehicles.world import World

VEHICLES = 10  # per level: every node type, collisions and both collision handlers
STEPS = 50  # per world: vehicles meet obstacles and each other, contacts are made
WORLDS = 5  # run one after another
#: In-use heap a dead world may leave behind while the collector is off: its pymunk bodies and
#: shapes, which only the collector frees (about 20 KiB for these levels). A space that
#: outlived its world left about 400 KiB.
LEFT_PER_WORLD = 100 * 1024  # bytes
SPACING = 1.5 * RADIUS  # between vehicles' centres, world units: each overlaps the next


def soak_level(seed: int) -> LevelSpec:
    """A soak level (every node type, random wiring) with its vehicles packed in a row, each
    overlapping the next, so that contacts begin on the first step."""
    data = random_level(np.random.default_rng(seed), VEHICLES)
    for k, vehicle in enumerate(data["vehicles"]):
        vehicle["position"] = [WORLD_SIZE / 2 + k * SPACING, WORLD_SIZE / 2]
    return level_from_data(data, "<soak level>")


@contextmanager
def collector_off() -> Iterator[None]:
    was_on = gc.isenabled()
    gc.collect()
    gc.disable()
    try:
        yield
    finally:
        if was_on:
            gc.enable()


def test_a_dropped_world_frees_its_space_at_once() -> None:
    world = World(soak_level(1))
    world.step(STEPS)
    with collector_off():
        space = weakref.ref(world.space)
        del world
        assert space() is None


def test_a_dropped_copy_frees_its_space_and_the_original_runs_on() -> None:
    world, untouched = World(soak_level(2)), World(soak_level(2))
    world.step(STEPS)
    untouched.step(STEPS)
    twin = world.copy()
    twin.step(STEPS)
    with collector_off():
        space = weakref.ref(twin.space)
        del twin
        assert space() is None
    world.step(STEPS)  # its own handlers still count contacts and set restitutions
    untouched.step(STEPS)
    assert untouched.collisions.total > 0
    assert world.collisions.total == untouched.collisions.total
    assert world.state_hash() == untouched.state_hash()


class _MallInfo2(ctypes.Structure):
    """glibc's ``struct mallinfo2``: every field a ``size_t``, in bytes or counts."""

    _fields_ = [
        (field, ctypes.c_size_t)
        for field in (
            "arena",
            "ordblks",
            "smblks",
            "hblks",
            "hblkhd",  # bytes in blocks mapped on their own
            "usmblks",
            "fsmblks",
            "uordblks",  # bytes in use in the heap
            "fordblks",
            "keepcost",
        )
    ]


def _glibc_heap_in_use() -> Callable[[], int] | None:
    """Bytes of native heap in use now, read from glibc (None elsewhere)."""
    name = ctypes.util.find_library("c")
    libc = ctypes.CDLL(name) if name else None
    if libc is None or not hasattr(libc, "mallinfo2"):  # glibc 2.33 and later
        return None
    libc.mallinfo2.restype = _MallInfo2

    def in_use() -> int:
        info = libc.mallinfo2()
        return int(info.uordblks + info.hblkhd)

    return in_use


def test_worlds_run_one_after_another_give_their_physics_memory_back() -> None:
    in_use = _glibc_heap_in_use()
    if in_use is None:
        pytest.skip("needs glibc's mallinfo2 to read the native heap")
    levels = [soak_level(10 + k) for k in range(WORLDS)]
    World(levels[0]).step(STEPS)  # first use: caches and chipmunk's own pools filled
    spaces = []
    with collector_off():
        before = in_use()
        for level in levels:
            world = World(level)
            world.step(STEPS)
            spaces.append(weakref.ref(world.space))
            del world
        left = in_use() - before
        assert [s for s in spaces if s() is not None] == []
        assert left < WORLDS * LEFT_PER_WORLD
