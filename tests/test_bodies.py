"""Bulk body state through pymunk.batch: velocities land on the right bodies, copies work, and
stepping holds no native memory (pymunk 7.4's batch buffers are never freed by pymunk)."""

import copy
import ctypes
import ctypes.util
import platform

import numpy as np
import pymunk
import pytest

from vehicles.world.bodies import BodyIO

TIME_STEP = 0.01  # seconds
CALLS = 20_000  # set_velocities calls; a buffer lost per call loses about 3 MiB over them
REBUILDS = 5_000  # BodyIOs made and dropped; two buffers lost per BodyIO lose about 1.6 MiB
HELD_AT_MOST = 512 * 1024  # bytes the C heap may grow by over those calls or rebuilds


def space_with_bodies(count):
    space = pymunk.Space()
    bodies = []
    for i in range(count):
        body = pymunk.Body(1.0, 10.0)
        body.position = (100.0 * i, 0.0)
        space.add(body, pymunk.Circle(body, 5.0))
        bodies.append(body)
    return space, bodies


def test_velocities_land_on_their_bodies_in_world_order():
    space, bodies = space_with_bodies(3)
    world_order = [bodies[2], bodies[0], bodies[1]]
    io = BodyIO(space, world_order)
    velocity = np.array([[10.0, 0.0], [0.0, -20.0], [3.0, 4.0]])
    spin = np.array([1.0, 0.0, -2.0])
    io.set_velocities(velocity, spin)
    space.step(TIME_STEP)
    io.read()
    start = np.array([[200.0, 0.0], [0.0, 0.0], [100.0, 0.0]])
    np.testing.assert_allclose(io.position, start + velocity * TIME_STEP)
    np.testing.assert_allclose(io.angle, spin * TIME_STEP)
    for body, v in zip(world_order, velocity, strict=True):
        assert tuple(body.velocity) == pytest.approx(tuple(v))


def test_a_copy_sets_the_velocities_of_its_own_space():
    space, bodies = space_with_bodies(2)
    io = BodyIO(space, bodies)
    io.set_velocities(np.zeros((2, 2)), np.zeros(2))
    twin = copy.deepcopy(io)
    twin.set_velocities(np.array([[5.0, 0.0], [0.0, 5.0]]), np.zeros(2))
    twin.read()
    io.read()
    np.testing.assert_allclose(twin.velocity, [[5.0, 0.0], [0.0, 5.0]])
    np.testing.assert_allclose(io.velocity, 0.0)


def _c_heap_in_use():
    class MallInfo2(ctypes.Structure):
        names = ("arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks", "fsmblks")
        _fields_ = [
            (name, ctypes.c_size_t) for name in (*names, "uordblks", "fordblks", "keepcost")
        ]

    libc = ctypes.CDLL(ctypes.util.find_library("c"))
    libc.mallinfo2.restype = MallInfo2
    info = libc.mallinfo2()
    return info.uordblks + info.hblkhd


@pytest.mark.skipif(
    platform.system() != "Linux" or platform.libc_ver()[0] != "glibc",
    reason="reads glibc's heap statistics",
)
def test_reading_and_setting_velocities_holds_no_native_memory():
    space, bodies = space_with_bodies(80)
    io = BodyIO(space, bodies)
    velocity, spin = np.ones((80, 2)), np.zeros(80)
    for _ in range(100):  # the buffers reach their size
        io.read()
        io.set_velocities(velocity, spin)
    before = _c_heap_in_use()
    for _ in range(CALLS):
        io.read()
        io.set_velocities(velocity, spin)
    assert _c_heap_in_use() - before < HELD_AT_MOST


@pytest.mark.skipif(
    platform.system() != "Linux" or platform.libc_ver()[0] != "glibc",
    reason="reads glibc's heap statistics",
)
def test_a_body_io_given_up_frees_its_buffers():
    """A world rebuilds its BodyIO on every added or removed object."""
    space, bodies = space_with_bodies(80)
    for _ in range(100):
        BodyIO(space, bodies).set_velocities(np.ones((80, 2)), np.zeros(80))
    before = _c_heap_in_use()
    for _ in range(REBUILDS):
        BodyIO(space, bodies).set_velocities(np.ones((80, 2)), np.zeros(80))
    assert _c_heap_in_use() - before < HELD_AT_MOST
