"""The library internals vehicles.internals relies on still work: each test fails on a pymunk
or numba upgrade that breaks the private part it uses."""

import gc
import weakref

import numpy as np
import pymunk
import pymunk.batch as batch

from vehicles import internals
from vehicles.jit import is_cached
from vehicles.world.bodies import _unpack


def two_bodies(gap=50.0):
    space = pymunk.Space()
    bodies = []
    for x in (0.0, gap):
        body = pymunk.Body(1.0, 1.0)
        body.position = (x, 10.0)
        space.add(body, pymunk.Circle(body, 10.0))
        bodies.append(body)
    return space, bodies


def test_batch_requests_read_and_write_every_body_in_one_call():
    space, bodies = two_bodies()
    fields = batch.BodyFields.POSITION | batch.BodyFields.VELOCITY
    layout = batch.get_body_layout(fields)
    buffer = internals.freeing_buffer()
    address, count = internals.get_bodies(space, internals.batched_request(fields, buffer), buffer)
    records = internals.float_view(address, count).reshape(-1, layout.float_stride)
    at = layout[batch.BodyFields.POSITION][0]
    assert sorted(records[:2, at].tolist()) == [0.0, 50.0]  # two dynamic bodies first
    motion = batch.BodyFields.VELOCITY
    out = np.zeros(3 * batch.get_body_layout(motion).float_stride)  # the static body's too
    out[: 2 * 2] = [1.0, 2.0, 3.0, 4.0]
    writer = internals.freeing_buffer(out)
    internals.set_bodies(space, internals.batched_request(motion, writer), writer, len(out))
    assert sorted(tuple(b.velocity) for b in bodies) == [(1.0, 2.0), (3.0, 4.0)]


def test_a_freeing_buffer_frees_its_arrays_when_it_goes():
    freed = []
    buffer = internals.freeing_buffer()
    weakref.finalize(buffer, freed.append, True)
    del buffer
    gc.collect()
    assert freed == [True]


def test_released_handlers_let_a_space_go_without_the_cycle_collector():
    space, _ = two_bodies()
    space.on_collision(0, 0, begin=lambda arbiter, space, data: None)
    gone = weakref.ref(space)
    internals.release_handlers(space)
    gc.disable()
    try:
        del space
        assert gone() is None
    finally:
        gc.enable()


def test_cached_contacts_name_the_two_shapes_of_each_contact():
    space, bodies = two_bodies(gap=15.0)  # overlapping circles
    assert list(internals.cached_contacts(space)) == []
    space.step(0.01)
    [(a, b)] = internals.cached_contacts(space)
    assert {a.body, b.body} == set(bodies)


def test_an_arbiters_shape_pointers_are_the_shapes_own():
    space, _ = two_bodies(gap=15.0)
    pointers = {internals.shape_pointer(s): s for s in space.shapes}
    seen = []
    pair = internals.pointer_pair()

    def begin(arbiter, space, data):
        seen.append({pointers[p] for p in internals.arbiter_shapes(arbiter, pair)})

    space.on_collision(0, 0, begin=begin)
    space.step(0.01)
    assert seen == [set(space.shapes)]


def test_numbas_cache_index_names_a_compiled_kernel_by_its_code():
    position, angle, velocity, spin = np.zeros((1, 2)), np.zeros(1), np.zeros((1, 2)), np.zeros(1)
    records, rows = np.arange(4.0), np.zeros(1, np.intp)
    _unpack(records, 4, rows, 0, 1, 2, 3, position, angle, velocity, spin)  # compiled or loaded
    assert velocity.tolist() == [[2.0, 3.0]]
    index = internals.cache_index(_unpack)
    assert index, "a cached kernel has an index entry"
    assert all(len(key) == 3 and len(key[2]) == 2 for key in index)
    assert is_cached(_unpack)
