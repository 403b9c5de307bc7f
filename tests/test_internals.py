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


class Touches:
    """Counts a space's contacts beginning and ending (its methods are the space's callbacks)."""

    def __init__(self, space):
        self.begun = self.ended = 0
        space.on_collision(0, 0, begin=self.begin, separate=self.separate)

    def begin(self, arbiter, space, data):
        self.begun += 1

    def separate(self, arbiter, space, data):
        self.ended += 1


def pressed_pair(overlap=4.0, speed=30.0):
    """Two circles driven into each other, overlapping: their contact has bias velocities."""
    space, bodies = two_bodies(gap=20.0 - overlap)
    bodies[0].velocity, bodies[1].velocity = (speed, 0.0), (-speed, 0.0)
    return space, bodies, Touches(space)


def state(space):
    return [(tuple(b.position), tuple(b.velocity), b.angle) for b in space.bodies]


def test_cpbody_is_laid_out_as_the_bias_copy_reads_it():
    assert internals.bias_layout_holds()
    space, bodies, _ = pressed_pair()
    space.step(0.02)
    bias = [internals._doubles(b)[k] for b in bodies for k in internals.BODY_BIAS]
    assert any(v != 0.0 for v in bias)  # the solver pushes the overlap apart through them


def test_a_copied_space_goes_on_as_the_original_during_a_contact():
    space, bodies, touches = pressed_pair()
    for _ in range(3):
        space.step(0.02)
    assert internals.cached_arbiters(space)
    memo = {}
    twin = internals.copy_space(space, memo)
    theirs = memo[id(touches)]
    assert theirs is not touches and memo[id(bodies[0])] in twin.bodies
    plain = space.copy()  # pymunk's own copy leaves the bias velocities out
    for s in (space, twin, plain):
        for _ in range(20):
            s.step(0.02)
    assert state(twin) == state(space)
    assert state(plain) != state(space)
    assert (theirs.begun, theirs.ended) == (touches.begun, touches.ended) == (1, 0)


def test_a_contact_that_just_ended_is_not_reported_again_by_a_copy():
    space, _, touches = pressed_pair(overlap=0.5, speed=200.0)
    for shape in space.shapes:
        shape.elasticity = 1.0
    for _ in range(40):
        space.step(0.02)
        if any(a.state == internals.ARBITER_CACHED for a in internals.cached_arbiters(space)):
            break
    else:
        raise AssertionError("the contact never ended")
    memo = {}
    twin = internals.copy_space(space, memo)
    theirs = memo[id(touches)]
    before = touches.ended
    for s in (space, twin):
        for _ in range(10):
            s.step(0.02)
    assert state(twin) == state(space)
    assert touches.ended == before and theirs.ended == before  # no second separation
