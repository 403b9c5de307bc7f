"""All sensors of all bodies, read at once (the rules are in :mod:`vehicles.sensing`).

The bank keeps every sensor as rows of flat arrays and hands them, with the shape table, to
one compiled kernel (:func:`vehicles.sensing.kernels.read_sensors`; how its neighbour search
works and what it costs is said there). Sensors are split into *channels*: all distance and
proximity sensors share one, quality sensors share one per distinct filter; each channel's
match with every shape (1 for solid shapes in the distance and proximity channel) is computed
here with numpy, again only when the shape table changed. A bank of at least
``PARALLEL_SENSORS`` sensors may have the kernel share its sensors among numba's threads; a
:class:`~vehicles.cores.CoreShare` decides, read by read, by timing both ways (sharing is
slower on a machine whose cores are all busy; see :mod:`vehicles.cores`).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from vehicles.cores import CoreShare
from vehicles.level.schema import QualityFilter, SensorSpec
from vehicles.sensing import kernels
from vehicles.sensing.kernels import DISTANCE, PROXIMITY, PROXIMITY_UNIT, QUALITY
from vehicles.sensing.shapes import ShapeTable

__all__ = ["DISTANCE", "KINDS", "PROXIMITY", "PROXIMITY_UNIT", "QUALITY", "SensorBank"]

KINDS = {"distance": DISTANCE, "proximity": PROXIMITY, "quality": QUALITY}
#: Below this many sensors a read runs on the calling thread alone: waking the other cores
#: costs more than they would save (measured on 2 cores: a launch costs about 8 us and the
#: two break even at about 150 sensors of the benchmark crowd; this leaves a margin).
PARALLEL_SENSORS = 256


#: The per-sensor arrays of a bank, one row per sensor (see :meth:`SensorBank.splice`).
ROW_ARRAYS = (
    "body",
    "local_position",
    "orientation",
    "cos_orientation",
    "sin_orientation",
    "range_min",
    "range_max",
    "half_angle",
    "cos_half",
    "sin_half",
    "scale_min",
    "scale_max",
    "falloff",
    "kind",
    "average",
    "empty_value",
)


def _rows_from_specs(sensors: Sequence[tuple[int, SensorSpec]]) -> dict[str, Any]:
    """The per-sensor arrays (and channel keys) for sensors given as specs."""
    specs = [s for _, s in sensors]
    rows: dict[str, Any] = {}
    rows["body"] = np.array([b for b, _ in sensors], dtype=np.intp)
    rows["local_position"] = np.array([s.position for s in specs], dtype=np.float64).reshape(-1, 2)
    orientation = np.radians(np.array([s.orientation for s in specs], dtype=np.float64))
    rows["orientation"] = orientation
    rows["cos_orientation"], rows["sin_orientation"] = np.cos(orientation), np.sin(orientation)
    range_min = np.array([s.range[0] for s in specs], dtype=np.float64)
    range_max = np.array([s.range[1] for s in specs], dtype=np.float64)
    rows["range_min"], rows["range_max"] = range_min, range_max
    half_angle = np.radians(np.array([s.angle for s in specs], dtype=np.float64))
    rows["half_angle"], rows["cos_half"] = half_angle, np.cos(half_angle)
    rows["sin_half"] = np.sin(half_angle)
    scales = np.array([s.scales() for s in specs], dtype=np.float64).reshape(-1, 2)
    rows["scale_min"], rows["scale_max"] = scales[:, 0].copy(), scales[:, 1].copy()
    rows["falloff"] = np.array([s.falloff for s in specs], dtype=np.float64)
    kind = np.array([KINDS[s.kind] for s in specs], dtype=np.int8)
    rows["kind"] = kind
    rows["average"] = np.array([s.mode == "average" for s in specs], dtype=bool)
    rows["empty_value"] = np.where(kind == DISTANCE, range_max * scales[:, 1], 0.0)
    keys: list[QualityFilter | None] = []
    codes = []
    for s in specs:
        key = s.filter if s.kind == "quality" else None
        if key not in keys:
            keys.append(key)
        codes.append(keys.index(key))
    rows["channel"] = np.array(codes, dtype=np.intp)  # each sensor's channel, into the keys
    rows["channel_keys"] = keys
    return rows


class SensorBank:
    """Sensors of every body as arrays, in the order given.

    Args:
        sensors: ``(body index, sensor spec)`` for every sensor, grouped by body in world order.
        shapes: the world's shape table.
        world_size: width and height, world units.
    """

    # One row per sensor (ROW_ARRAYS, and each sensor's channel code):
    body: np.ndarray  # (S,) the body each sensor is on
    local_position: np.ndarray  # (S, 2) body frame
    orientation: np.ndarray  # (S,) body frame, radians
    cos_orientation: np.ndarray
    sin_orientation: np.ndarray
    range_min: np.ndarray
    range_max: np.ndarray
    half_angle: np.ndarray  # radians
    cos_half: np.ndarray
    sin_half: np.ndarray
    scale_min: np.ndarray
    scale_max: np.ndarray
    falloff: np.ndarray
    kind: np.ndarray
    average: np.ndarray
    empty_value: np.ndarray
    channel: np.ndarray  # (S,) index into channel_keys
    channel_keys: list[QualityFilter | None]  # None: the distance and proximity channel

    def __init__(
        self,
        sensors: Sequence[tuple[int, SensorSpec]],
        shapes: ShapeTable,
        world_size: tuple[float, float],
    ) -> None:
        self.shapes = shapes
        self.world_size = world_size
        #: Whether a read is shared among the cores (from PARALLEL_SENSORS sensors on).
        self.cores = CoreShare(PARALLEL_SENSORS)
        self._set_rows(_rows_from_specs(sensors))
        self.values = self.empty_value.copy()
        self.directions = np.zeros((self.count, 2))

    def _set_rows(self, rows: dict[str, Any]) -> None:
        for name, value in rows.items():
            setattr(self, name, value)
        self.count = len(self.body)
        # The kernel's tables (columns as named in vehicles.sensing.kernels):
        self._floats = np.ascontiguousarray(
            np.column_stack(
                (
                    self.local_position,
                    self.orientation,
                    self.cos_orientation,
                    self.sin_orientation,
                    self.range_min,
                    self.range_max,
                    self.half_angle,
                    self.cos_half,
                    self.sin_half,
                    self.scale_min,
                    self.scale_max,
                    self.falloff,
                    self.empty_value,
                )
            ).reshape(self.count, kernels.SENSOR_FLOATS),
            dtype=np.float64,
        )
        self._ints = np.ascontiguousarray(
            np.column_stack((self.body, self.kind, self.average)).reshape(
                self.count, kernels.SENSOR_INTS
            ),
            dtype=np.int64,
        )
        self._order = np.argsort(self.channel, kind="stable").astype(np.int64)
        self._channel_start = np.searchsorted(
            self.channel[self._order], np.arange(len(self.channel_keys) + 1)
        ).astype(np.int64)
        self.refresh_shapes()
        # Filled by read(), for traces and the front end:
        self.world_position = np.zeros((self.count, 2))
        self.world_axis = np.zeros(self.count)

    def refresh_shapes(self) -> None:
        """Index the shape table again (after shapes were added or removed)."""
        shapes = self.shapes
        self._shape_ints = np.ascontiguousarray(
            np.column_stack((shapes.kind, shapes.body, shapes.wall)).reshape(
                len(shapes.kind), kernels.SHAPE_INTS
            ),
            dtype=np.int64,
        )
        self._match: np.ndarray | None = None  # (C, N) each channel's match with each shape
        self._match_revision = -1

    def splice(
        self,
        keep: np.ndarray,
        body_map: np.ndarray,
        added: Sequence[tuple[int, SensorSpec]] = (),
        at: int | None = None,
    ) -> None:
        """Change which sensors there are without rebuilding the others: keep the rows
        ``keep`` (with their readings), renumber their bodies through ``body_map`` (old body
        index to new), and insert sensors ``added`` at row ``at`` (default: the end)."""
        extra = _rows_from_specs(added)
        keys = list(self.channel_keys)
        for key in extra["channel_keys"]:
            if key not in keys:
                keys.append(key)
        codes = np.array([keys.index(k) for k in extra["channel_keys"]], dtype=np.intp)
        extra["channel"] = codes[extra["channel"]] if len(codes) else extra["channel"]
        where = len(keep) if at is None else at
        rows: dict[str, Any] = {"channel_keys": keys}
        for name in (*ROW_ARRAYS, "channel"):
            kept = getattr(self, name)[keep]
            rows[name] = np.concatenate((kept[:where], extra[name], kept[where:]))
        body = rows["body"]
        assert isinstance(body, np.ndarray)
        moved = np.ones(len(body), dtype=bool)
        moved[where : where + len(added)] = False
        body[moved] = body_map[body[moved]]
        values = np.concatenate(
            (self.values[keep][:where], extra["empty_value"], self.values[keep][where:])
        )
        directions = np.concatenate(
            (
                self.directions[keep][:where],
                np.zeros((len(added), 2)),
                self.directions[keep][where:],
            )
        )
        self._set_rows(rows)
        self.values, self.directions = values, directions

    def replace(self, rows: np.ndarray, spec: SensorSpec) -> None:
        """Give the sensors at ``rows`` a new spec (one blueprint's sensor), keeping readings."""
        extra = _rows_from_specs([(0, spec)])
        for name in ROW_ARRAYS:
            if name != "body":
                getattr(self, name)[rows] = extra[name][0]
        keys = list(self.channel_keys)
        key = extra["channel_keys"][0]
        if key not in keys:
            keys.append(key)
        self.channel[rows] = keys.index(key)
        self._set_rows({"channel_keys": keys})

    @property
    def params(self) -> np.ndarray:
        """``(S, SENSOR_FLOATS)`` the kernel's per-sensor floats (columns named in
        :mod:`vehicles.sensing.kernels`)."""
        return self._floats

    @property
    def ints(self) -> np.ndarray:
        """``(S, SENSOR_INTS)`` the kernel's per-sensor body, kind and average flag."""
        return self._ints

    @property
    def shape_ints(self) -> np.ndarray:
        """``(N, SHAPE_INTS)`` the kernel's per-shape kind, body and wall number."""
        return self._shape_ints

    def matches(self) -> np.ndarray:
        """``(C, N)`` every channel's match with every shape, 0 to 1."""
        return self._matches()

    def _matches(self) -> np.ndarray:
        """``(C, N)`` every channel's match with every shape (kept until the table changes)."""
        shapes = self.shapes
        if self._match is None or self._match_revision != shapes.revision:
            table = np.zeros((len(self.channel_keys), len(shapes.kind)))
            for code, key in enumerate(self.channel_keys):
                table[code] = shapes.match(key)
            self._match, self._match_revision = table, shapes.revision
        return self._match

    def read(self, body_position: np.ndarray, body_angle: np.ndarray) -> None:
        """Read every sensor; results land in ``values`` and ``directions`` (body frame).

        Args:
            body_position: ``(B, 2)`` world-frame centres of the moving bodies.
            body_angle: ``(B,)`` headings, radians.
        """
        if self.count == 0:
            return
        shapes = self.shapes
        width, height = self.world_size
        values = np.empty(self.count)
        directions = np.empty((self.count, 2))
        position = np.empty((self.count, 2))
        axis = np.empty(self.count)
        chunks = self.cores.chunks(self.count)
        start = time.perf_counter()
        kernels.read_sensors(
            self._floats,
            self._ints,
            self._order,
            self._channel_start,
            plain(body_position),
            plain(body_angle),
            plain(shapes.centre),
            plain(shapes.radius),
            plain(shapes.vertices),
            self._shape_ints,
            self._matches(),
            float(width),
            float(height),
            chunks,
            values,
            directions,
            position,
            axis,
        )
        self.cores.took(time.perf_counter() - start)
        self.values, self.directions = values, directions
        self.world_position, self.world_axis = position, axis


def plain(array: np.ndarray) -> np.ndarray:
    """``array`` as the kernel was compiled for (float64, C order, writable), copied only when
    it is not already: any other layout would make numba compile the kernel again."""
    if array.dtype == np.float64 and array.flags.c_contiguous and array.flags.writeable:
        return array
    return np.array(array, dtype=np.float64, order="C")
