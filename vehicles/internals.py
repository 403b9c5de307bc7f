"""Library internals used on purpose: the one module that reaches into pymunk's and numba's
private parts.

Each is here because no public API does the job, says why, and has a test in
``tests/test_internals.py`` that fails on an upgrade that breaks it; the version bounds in
``pyproject.toml`` pin both libraries. Nothing else in the package touches a library's private
attribute.

pymunk 7:

- Batch buffers (``pymunk.batch``): reading positions one ``Body`` at a time costs about
  1.5 us a body in Python; the batch functions copy every body in one C call, but their Python
  wrappers build an argument record and buffer view each call, which cost more than the loop
  in a world of a few bodies, and ``batch.Buffer()`` never frees its two C arrays. So the
  records are built once (:func:`batched_request`), the C loop is called directly
  (:func:`get_bodies`, :func:`set_bodies`) and buffers free their arrays
  (:func:`freeing_buffer`).
- Collision handlers (``Space._handlers``, ``CollisionHandler._space``): a handler and its
  space hold each other, so a dead world's space lives until a full cycle collection;
  :func:`release_handlers` breaks the cycle.
- Contacts (``Space._get_arbiters``, ``Arbiter._arbiter``, ``Shape._shape``): which contacts
  a space has cached (a world copy goes on exactly only without them), and the two shapes of
  a contact read as C pointers (``Arbiter.shapes`` costs about 8 us a contact).

numba 0.6x:

- The disk cache's index (``Dispatcher._cache._cache_file._load_index``): whether a kernel is
  cached, without setting numba up (:func:`cache_index`).
"""

from __future__ import annotations

import weakref
from collections.abc import Iterable
from typing import Any

import numpy as np
import pymunk
import pymunk.batch as batch
from pymunk._chipmunk import ffi, lib

_GET_EACH = ffi.addressof(lib, "pmSpaceBodyGetIteratorFuncBatched")
_SET_EACH = ffi.addressof(lib, "pmSpaceBodySetIteratorFuncBatched")
FLOAT = "cpFloat"  # chipmunk's float type (a C double)

# -- batch buffers ---------------------------------------------------------------------------


def freeing_buffer(records: np.ndarray | None = None) -> batch.Buffer:
    """A batch buffer whose two C arrays are freed with it (pymunk 7.4 never frees them).

    Args:
        records: float records the buffer is to hold in place of its own array (they must
            outlive it and never be resized); without them, it fills its own arrays.
    """
    buffer = batch.Buffer()
    own_floats = None
    if records is not None:  # the buffer's own array never grows: free it, not the records
        own_floats = buffer._float_arr.arr
        buffer.set_float_buf(records)
    weakref.finalize(buffer, _free_arrays, buffer._float_arr, own_floats, buffer._int_arr)
    return buffer


def _free_arrays(float_array: Any, own_floats: Any, int_array: Any) -> None:
    if own_floats is not None:
        float_array.arr = own_floats
    lib.pmFloatArrayFree(float_array)
    lib.pmIntArrayFree(int_array)


def batched_request(fields: batch.BodyFields, buffer: batch.Buffer) -> Any:
    """The argument record ``batch.get_space_bodies`` and ``set_space_bodies`` build at each
    call, built once for ``fields`` and ``buffer``."""
    data = ffi.new("pmBatchedData *")
    data.fields = fields.value
    data.floatArray = buffer._float_arr
    data.intArray = buffer._int_arr
    return data


def get_bodies(space: pymunk.Space, request: Any, buffer: batch.Buffer) -> tuple[Any, int]:
    """Read every body's float record into ``buffer`` (``request`` made for it); returns
    where the floats are now (pymunk moves them when they grow) and how many there are."""
    floats = buffer._float_arr
    floats.num = 0  # Buffer.clear() of the floats (the ids are not read)
    lib.cpSpaceEachBody(space._space, _GET_EACH, request)
    return floats.arr, floats.num


def float_view(address: Any, count: int) -> np.ndarray:
    """``count`` C doubles at ``address`` (:func:`get_bodies`'s), as a numpy array."""
    return np.frombuffer(ffi.buffer(address, ffi.sizeof(FLOAT) * count), np.float64)


def set_bodies(space: pymunk.Space, request: Any, buffer: batch.Buffer, count: int) -> None:
    """Write the ``count`` float records held by ``buffer`` (``request`` made for it) to the
    space's bodies."""
    floats = buffer._float_arr
    floats.num = 0  # the records are read from the start (as set_space_bodies does)
    lib.cpSpaceEachBody(space._space, _SET_EACH, request)
    floats.num = count


# -- collisions ------------------------------------------------------------------------------


def release_handlers(space: pymunk.Space) -> None:
    """Break the cycle between a space and its collision handlers, so the space is freed as
    soon as nothing else holds it; its callbacks no longer run."""
    for handler in space._handlers.values():
        handler.begin = handler.pre_solve = handler.post_solve = handler.separate = None
        handler._space = None  # type: ignore[assignment]


def cached_arbiters(space: pymunk.Space) -> list[Any]:
    """The contacts the space keeps between steps, as chipmunk's ``cpArbiter`` pointers
    (pymunk's own copy reads the same list)."""
    return space._get_arbiters()


def shape_pointer(shape: pymunk.Shape) -> Any:
    """A shape's C pointer, the key :func:`arbiter_shapes` gives it back by."""
    return shape._shape


def pointer_pair() -> Any:
    """Room for the two shape pointers of a contact (one per reader, reused)."""
    return ffi.new("cpShape *[2]")


def arbiter_shapes(arbiter: pymunk.Arbiter, pair: Any) -> tuple[Any, Any]:
    """The C pointers of a contact's two shapes, read into ``pair`` (:func:`pointer_pair`)."""
    lib.cpArbiterGetShapes(arbiter._arbiter, pair, pair + 1)
    return pair[0], pair[1]


def cached_contacts(space: pymunk.Space) -> Iterable[tuple[pymunk.Shape, pymunk.Shape]]:
    """The two shapes of each contact the space keeps between steps."""
    arbiters = cached_arbiters(space)
    if not arbiters:
        return
    shapes = {shape_pointer(s): s for s in space.shapes}
    for arbiter in arbiters:
        yield shapes[arbiter.a], shapes[arbiter.b]


# -- numba -----------------------------------------------------------------------------------


def cache_index(dispatcher: Any) -> Any:
    """The disk cache index of a numba dispatcher: its keys are ``(signature, target,
    (code hash, closure hash))``. Reads one file; numba is not set up."""
    return dispatcher._cache._cache_file._load_index()
