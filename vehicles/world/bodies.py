"""Moving bodies' state in and out of the pymunk space in bulk, through ``pymunk.batch``.

Reading positions one ``Body`` at a time costs about a microsecond and a half per body in
Python; the batch functions copy every body's state in one C call. Bodies come in the space's
own iteration order (dynamic bodies first, in the order they were added, then the static body);
:class:`BodyIO` maps that order to the world's body indices once, by body id. The records are
unpacked into the world's arrays by a compiled kernel, and velocities go out through one record
array and buffer kept for the space's lifetime, so a step costs two calls into pymunk and one
kernel each way. Those two calls go straight to the C loop ``batch.get_space_bodies`` and
``set_space_bodies`` run (``cpSpaceEachBody`` with pymunk's batched iterators), with their
argument records built once: the wrappers' own Python (a new record, an enum's value, a new
buffer view each read) cost more than the loop itself in a world of a few bodies.

The batch internals this needs (records built once, the C loop called directly, buffers that
free their arrays) are in :mod:`vehicles.internals`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pymunk
import pymunk.batch as batch

from vehicles.internals import (
    batched_request,
    float_view,
    freeing_buffer,
    get_bodies,
    set_bodies,
)
from vehicles.jit import kernel

# What a step reads: no ids (each field costs about 7 ns a body), since the order is mapped once
_STATE = (
    batch.BodyFields.POSITION
    | batch.BodyFields.ANGLE
    | batch.BodyFields.VELOCITY
    | batch.BodyFields.ANGULAR_VELOCITY
)
_MOTION = batch.BodyFields.VELOCITY | batch.BodyFields.ANGULAR_VELOCITY


@kernel
def _unpack(data, stride, rows, p, a, v, w, position, angle, velocity, angular_velocity):
    """Each body's fields from its record ``rows[b]`` of the flat float ``data``."""
    for b in range(rows.shape[0]):
        at = rows[b] * stride
        position[b, 0] = data[at + p]
        position[b, 1] = data[at + p + 1]
        angle[b] = data[at + a]
        velocity[b, 0] = data[at + v]
        velocity[b, 1] = data[at + v + 1]
        angular_velocity[b] = data[at + w]


@kernel
def _pack(records, stride, rows, v, w, velocity, angular_velocity):
    """Each body's velocity and angular velocity into its record ``rows[b]``."""
    for b in range(rows.shape[0]):
        at = rows[b] * stride
        records[at + v] = velocity[b, 0]
        records[at + v + 1] = velocity[b, 1]
        records[at + w] = angular_velocity[b]


class BodyIO:
    """Bulk access to the moving bodies of one space, in the world's body order.

    Args:
        space: the space.
        bodies: the world's moving bodies, in world body order, or their ``Body.id`` values
            (reading ``id`` costs a foreign call; a caller that keeps them passes them).
    """

    def __init__(self, space: pymunk.Space, bodies: Sequence[pymunk.Body] | np.ndarray) -> None:
        self.space = space
        self.count = len(bodies)
        ids_buffer = freeing_buffer()
        self._layout = batch.get_body_layout(_STATE)
        self._motion_layout = batch.get_body_layout(_MOTION)
        batch.get_space_bodies(space, batch.BodyFields.BODY_ID, ids_buffer)
        ids = np.frombuffer(ids_buffer.int_buf(), dtype=np.uintp).copy()
        order = np.argsort(ids, kind="stable")
        if isinstance(bodies, np.ndarray):
            wanted = bodies.astype(np.uintp)
        else:
            wanted = np.array([b.id for b in bodies], dtype=np.uintp)
        self._rows = order[np.searchsorted(ids[order], wanted)].astype(np.intp)
        self._total = len(ids)
        self.position = np.zeros((self.count, 2))
        self.angle = np.zeros(self.count)
        self.velocity = np.zeros((self.count, 2))
        self.angular_velocity = np.zeros(self.count)
        layout = self._layout
        self._fields = (
            layout.float_stride,
            layout[batch.BodyFields.POSITION][0],
            layout[batch.BodyFields.ANGLE][0],
            layout[batch.BodyFields.VELOCITY][0],
            layout[batch.BodyFields.ANGULAR_VELOCITY][0],
        )
        motion = self._motion_layout
        self._motion_fields = (
            motion.float_stride,
            motion[batch.BodyFields.VELOCITY][0],
            motion[batch.BodyFields.ANGULAR_VELOCITY][0],
        )
        # the static body's record stays at rest
        self._records = np.zeros(self._total * motion.float_stride)
        self._native()

    def _native(self) -> None:
        """The buffers and the calls' argument records (cffi objects, made anew by a copy)."""
        self._buffer = freeing_buffer()
        self._motion_buffer = freeing_buffer(self._records)
        self._get = batched_request(_STATE, self._buffer)
        self._set = batched_request(_MOTION, self._motion_buffer)
        self._data: np.ndarray | None = None  # a view of the read buffer's floats
        self._data_at: Any = None  # the address that view is of

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        for name in ("_buffer", "_motion_buffer", "_get", "_set", "_data", "_data_at"):
            del state[name]
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._native()

    def _read_records(self) -> np.ndarray:
        """Every body's float record, as one flat view of the read buffer (made again only
        when pymunk moved or resized that buffer)."""
        at, count = get_bodies(self.space, self._get, self._buffer)
        data = self._data
        if data is None or at != self._data_at or len(data) != count:
            data = float_view(at, count)
            self._data, self._data_at = data, at
        return data

    def read(self) -> None:
        """Copy every moving body's position, angle (radians), velocity and angular velocity
        (into new arrays: a readout taken before keeps its values)."""
        data = self._read_records()
        stride, p, a, v, w = self._fields
        count = self.count
        self.position = np.empty((count, 2))
        self.angle = np.empty(count)
        self.velocity = np.empty((count, 2))
        self.angular_velocity = np.empty(count)
        _unpack(
            data,
            stride,
            self._rows,
            p,
            a,
            v,
            w,
            self.position,
            self.angle,
            self.velocity,
            self.angular_velocity,
        )

    def set_velocities(self, velocity: np.ndarray, angular_velocity: np.ndarray) -> None:
        """Set every moving body's velocity (world frame, units/s) and angular velocity
        (radians/s) for the next step; the static body's record stays at rest."""
        stride, v, w = self._motion_fields
        _pack(self._records, stride, self._rows, v, w, velocity, angular_velocity)
        set_bodies(self.space, self._set, self._motion_buffer, len(self._records))
