"""Moving bodies' state in and out of the pymunk space in bulk, through ``pymunk.batch``.

Reading positions one ``Body`` at a time costs about a microsecond and a half per body in
Python; the batch functions copy every body's state in one C call. Bodies come in the space's
own iteration order (dynamic bodies first, in the order they were added, then the static body);
:class:`BodyIO` maps that order to the world's body indices once, by body id.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pymunk
import pymunk.batch as batch

_STATE = (
    batch.BodyFields.BODY_ID
    | batch.BodyFields.POSITION
    | batch.BodyFields.ANGLE
    | batch.BodyFields.VELOCITY
    | batch.BodyFields.ANGULAR_VELOCITY
)
_MOTION = batch.BodyFields.VELOCITY | batch.BodyFields.ANGULAR_VELOCITY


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
        self._buffer = batch.Buffer()
        self._layout = batch.get_body_layout(_STATE)
        self._motion_layout = batch.get_body_layout(_MOTION)
        batch.get_space_bodies(space, _STATE, self._buffer)
        ids = np.frombuffer(self._buffer.int_buf(), dtype=np.uintp).copy()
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

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        del state["_buffer"]  # a cffi buffer: made anew by a copy
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._buffer = batch.Buffer()

    def read(self) -> None:
        """Copy every moving body's position, angle (radians), velocity and angular velocity."""
        self._buffer.clear()
        batch.get_space_bodies(self.space, _STATE, self._buffer)
        data = np.frombuffer(self._buffer.float_buf(), dtype=np.float64)
        data = data.reshape(-1, self._layout.float_stride)[self._rows]
        layout = self._layout
        p = layout[batch.BodyFields.POSITION][0]
        v = layout[batch.BodyFields.VELOCITY][0]
        self.position = data[:, p : p + 2].copy()
        self.angle = data[:, layout[batch.BodyFields.ANGLE][0]].copy()
        self.velocity = data[:, v : v + 2].copy()
        self.angular_velocity = data[:, layout[batch.BodyFields.ANGULAR_VELOCITY][0]].copy()

    def set_velocities(self, velocity: np.ndarray, angular_velocity: np.ndarray) -> None:
        """Set every moving body's velocity (world frame, units/s) and angular velocity
        (radians/s) for the next step; the static body's record stays at rest."""
        layout = self._motion_layout
        records = np.zeros((self._total, layout.float_stride))
        v = layout[batch.BodyFields.VELOCITY][0]
        records[self._rows, v : v + 2] = velocity
        records[self._rows, layout[batch.BodyFields.ANGULAR_VELOCITY][0]] = angular_velocity
        buffer = batch.Buffer()
        buffer.set_float_buf(records.tobytes())
        batch.set_space_bodies(self.space, _MOTION, buffer)
