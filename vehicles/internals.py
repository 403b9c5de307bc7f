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
- Copying a space (:func:`copy_space`): pymunk's own ``__getstate__`` and ``__setstate__``, in
  the order ``copy.deepcopy`` calls them, but the state's values (numbers, vectors, filters:
  all immutable) are shared instead of deep-copied, which was most of a world copy's time; and
  each body's *bias velocities* (chipmunk's ``cpBody.v_bias`` and ``w_bias``, the pseudo
  velocities by which the contact solver pushes overlapping bodies apart, applied at the next
  step), which pymunk's state leaves out, are copied too, read in the C struct at
  :data:`BODY_BIAS` (checked against the fields pymunk does read, :func:`bias_layout_holds`).
  Without them a copy made during a contact did not go on as the original. A contact whose
  shapes have just separated (kept by chipmunk for ``collision_persistence`` steps in case they
  touch again) is left out of the copy: pymunk restores every cached contact as one of the
  last step's, which would make the copy report its separation twice and treat its shapes
  touching again as a contact going on rather than a new one; left out, the copy differs from
  the original only if they touch again within those steps (it starts their contact afresh,
  without the impulses of the one before).

numba 0.6x:

- The disk cache's index (``Dispatcher._cache._cache_file._load_index``): whether a kernel is
  cached, without setting numba up (:func:`cache_index`).
"""

from __future__ import annotations

import copy
import weakref
from collections.abc import Iterable
from functools import cache
from types import MethodType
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


# -- copying a space -------------------------------------------------------------------------

#: Where chipmunk 7's ``cpBody`` keeps ``v_bias.x``, ``v_bias.y`` and ``w_bias``, in doubles
#: from the start of the struct (two function pointers, mass, its inverse, moment, its
#: inverse, centre of gravity, position, velocity, force, angle, angular velocity, torque, a
#: transform of six, the user data pointer, then the biases).
BODY_BIAS = (24, 25, 26)
#: chipmunk's ``CP_ARBITER_STATE_CACHED``: a contact whose shapes separated in the last
#: ``collision_persistence`` steps, kept in case they touch again.
ARBITER_CACHED = 3
#: Fields pymunk reads, at their places in the same count: how the layout is checked.
BODY_KNOWN = {"mass": (2,), "position": (8, 9), "velocity": (10, 11), "angle": (14,)}
BODY_KNOWN_TOO = {"angular_velocity": (15,), "torque": (16,)}


def _doubles(body: pymunk.Body) -> Any:
    return ffi.cast("double *", body._body)


@cache
def bias_layout_holds() -> bool:
    """Whether ``cpBody`` is laid out as :data:`BODY_BIAS` assumes: a probe body's fields that
    pymunk reads sit where the layout puts them."""
    probe = pymunk.Body(3.5, 7.25)
    probe.position, probe.velocity, probe.angle = (11.5, -2.25), (0.125, 9.0), 0.75
    probe.angular_velocity, probe.torque = -1.5, 4.0
    raw = _doubles(probe)
    for field, places in {**BODY_KNOWN, **BODY_KNOWN_TOO}.items():
        value = getattr(probe, field)
        values = tuple(value) if isinstance(value, tuple) else (value,)
        if tuple(raw[k] for k in places) != values:
            return False
    return True


#: Types of pymunk state values that are immutable: shared by a copy as they are.
_KEPT = frozenset({float, int, bool, str, type(None), pymunk.Vec2d, pymunk.ShapeFilter})


def _shared(value: Any, memo: dict[int, Any]) -> Any:
    """A pymunk state value for a copy: bodies and shapes as their copies (made on first
    meeting), callbacks through ``copy.deepcopy`` (their owners are copied with ``memo``),
    containers rebuilt, everything else (numbers, vectors, filters) shared as it is."""
    if type(value) in _KEPT:
        return value
    if isinstance(value, pymunk.Body | pymunk.Shape):
        found = memo.get(id(value))
        return found if found is not None else _copied(value, memo)
    if isinstance(value, list):
        return [_shared(v, memo) for v in value]
    if isinstance(value, dict):
        return {k: _shared(v, memo) for k, v in value.items()}
    if type(value) is tuple:
        return tuple(_shared(v, memo) for v in value)
    if isinstance(value, MethodType):
        return copy.deepcopy(value, memo)
    return value


def _state(state: dict[str, list[tuple[str, Any]]], memo: dict[int, Any]) -> dict[str, Any]:
    """A pymunk object's state (``{part: [(name, value), ...]}``) for its copy."""
    return {
        part: [(name, _shared(value, memo)) for name, value in entries]
        for part, entries in state.items()
    }


def _copied(obj: pymunk.Body | pymunk.Shape, memo: dict[int, Any]) -> Any:
    """A copy of a pymunk body or shape, by its own state (as ``copy.deepcopy`` makes it)."""
    state = obj.__getstate__()
    kind = type(obj)
    twin = kind.__new__(kind)
    memo[id(obj)] = twin
    twin.__setstate__(_state(state, memo))
    return twin


def copy_space(space: pymunk.Space, memo: dict[int, Any]) -> pymunk.Space:
    """A copy of ``space`` that goes on as the original does (see the module docstring): its
    bodies and shapes, and the owners of its collision callbacks, copied with ``memo`` (so a
    ``copy.deepcopy(..., memo)`` after it shares them)."""
    state = space.__getstate__()
    special = state["special"]
    for k, (name, value) in enumerate(special):
        if name == "arbiters":  # a separated contact is left out (module docstring)
            special[k] = (name, [d for d in value if d["state"] != ARBITER_CACHED])
    twin = pymunk.Space.__new__(pymunk.Space)
    memo[id(space)] = twin
    twin.__setstate__(_state(state, memo))
    if bias_layout_holds():
        for body in space.bodies:  # (a static body's biases stay 0: it takes no impulse)
            source, target = _doubles(body), _doubles(memo[id(body)])
            for k in BODY_BIAS:
                target[k] = source[k]
    return twin


# -- numba -----------------------------------------------------------------------------------


def cache_index(dispatcher: Any) -> Any:
    """The disk cache index of a numba dispatcher: its keys are ``(signature, target,
    (code hash, closure hash))``. Reads one file; numba is not set up."""
    return dispatcher._cache._cache_file._load_index()
