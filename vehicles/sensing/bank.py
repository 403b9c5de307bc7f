"""All sensors of all bodies, read at once (the rules are in :mod:`vehicles.sensing`).

Neighbour search: sensors are split into *channels* (all distance and proximity sensors share
one; quality sensors share one per distinct filter), and each channel keeps only the shapes it
can sense at all (solid ones, or those whose match is above zero). Candidates come from k-d
trees over shape centres (scipy's ``cKDTree``): one per channel for fixed shapes, built once,
and one per channel for moving shapes, rebuilt each read in O(M log M) for M moving shapes.
Each sensor asks for the shapes whose centres lie within the channel's largest maximum range
plus the largest bounding radius in the tree, so a query costs O(log M + k) for k candidates
and the whole read O((S + M) log M + pairs) for S sensors, not O(S x M). The four border walls
are tested directly: a sensor is paired with a wall only when the wall is within its range.
Exact distances to the nearest points inside each sensor's sector are then computed for every
candidate pair at once (:mod:`vehicles.sensing.sector`). Memory is bounded: sensors are
queried in chunks small enough that a chunk can have at most :data:`PAIRS_PER_PASS` candidate
pairs, and pairs are reduced to readings whenever that many are held, so a crowd in which
every sensor sees every shape is slow but never runs out of memory.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from vehicles.level.schema import QualityFilter, SensorSpec
from vehicles.sensing.sector import sector_nearest
from vehicles.sensing.shapes import WALL, ShapeTable

DISTANCE, PROXIMITY, QUALITY = 0, 1, 2
KINDS = {"distance": DISTANCE, "proximity": PROXIMITY, "quality": QUALITY}
PROXIMITY_UNIT = 1.0  # world units: nearer than this, a proximity reads as at this distance
#: Candidate sensor-shape pairs handled at once, at most: a world in which every sensor is in
#: range of every shape takes longer to read, never more memory (about 400 bytes a pair).
PAIRS_PER_PASS = 500_000


#: The per-sensor arrays of a bank, one row per sensor (see :meth:`SensorBank.splice`).
ROW_ARRAYS = (
    "body",
    "local_position",
    "orientation",
    "range_min",
    "range_max",
    "half_angle",
    "cos_half",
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
    rows["orientation"] = np.radians(np.array([s.orientation for s in specs], dtype=np.float64))
    range_min = np.array([s.range[0] for s in specs], dtype=np.float64)
    range_max = np.array([s.range[1] for s in specs], dtype=np.float64)
    rows["range_min"], rows["range_max"] = range_min, range_max
    half_angle = np.radians(np.array([s.angle for s in specs], dtype=np.float64))
    rows["half_angle"], rows["cos_half"] = half_angle, np.cos(half_angle)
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
    range_min: np.ndarray
    range_max: np.ndarray
    half_angle: np.ndarray  # radians
    cos_half: np.ndarray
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
        self._fixed_rows = np.empty(0, dtype=np.intp)  # fixed shape rows the trees are over
        self._fixed_trees: dict[QualityFilter | None, _Candidates] = {}
        self._set_rows(_rows_from_specs(sensors))
        self.values = self.empty_value.copy()
        self.directions = np.zeros((self.count, 2))

    def _set_rows(self, rows: dict[str, Any]) -> None:
        for name, value in rows.items():
            setattr(self, name, value)
        self.count = len(self.body)
        self.channels: dict[QualityFilter | None, np.ndarray] = {
            key: np.flatnonzero(self.channel == code)
            for code, key in enumerate(self.channel_keys)
            if (self.channel == code).any()
        }
        self.refresh_shapes()
        # Filled by read(), for traces and the front end:
        self.world_position = np.zeros((self.count, 2))
        self.world_axis = np.zeros(self.count)

    def refresh_shapes(self) -> None:
        """Index the shape table again (after shapes were added or removed)."""
        shapes = self.shapes
        fixed = np.flatnonzero(~shapes.moving & (shapes.kind != WALL))
        known = self._fixed_trees
        same_rows = np.array_equal(fixed, self._fixed_rows)
        self._fixed_rows = fixed
        self._fixed_trees = {
            key: known[key]
            if same_rows and key in known
            else _Candidates(shapes, fixed[shapes.match(key, fixed) > 0])
            for key in self.channels
        }
        self._walls = np.flatnonzero(shapes.kind == WALL)
        self._moving = np.flatnonzero(shapes.moving)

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

    def read(self, body_position: np.ndarray, body_angle: np.ndarray) -> None:
        """Read every sensor; results land in ``values`` and ``directions`` (body frame).

        Args:
            body_position: ``(B, 2)`` world-frame centres of the moving bodies.
            body_angle: ``(B,)`` headings, radians.
        """
        if self.count == 0:
            return
        angle = body_angle[self.body]
        c, s = np.cos(angle), np.sin(angle)
        lp = self.local_position
        position = body_position[self.body] + np.stack(
            (c * lp[:, 0] - s * lp[:, 1], s * lp[:, 0] + c * lp[:, 1]), axis=1
        )
        self.world_position = position
        self.world_axis = angle + self.orientation
        values = self.empty_value.copy()
        directions = np.zeros((self.count, 2))
        parts: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        held = 0  # candidate pairs in parts
        shapes = self.shapes
        for key, members in self.channels.items():
            matches = shapes.match(key)  # every shape's match with this channel, once a read
            moving = _Candidates(shapes, self._moving[matches[self._moving] > 0])
            walls = self._walls[matches[self._walls] > 0]
            reach = len(self._fixed_trees[key].rows) + len(moving.rows) + len(walls)
            chunk = max(1, PAIRS_PER_PASS // max(1, reach))
            for start in range(0, len(members), chunk):
                part = self._candidates(
                    members[start : start + chunk], position, key, moving, walls
                )
                if held + len(part[0]) > PAIRS_PER_PASS and parts:
                    self._reduce_parts(parts, position, values, directions)
                    parts, held = [], 0
                parts.append((*part, matches[part[1]]))
                held += len(part[0])
        self._reduce_parts(parts, position, values, directions)
        self.values = values
        self.directions = directions

    def _candidates(
        self,
        members: np.ndarray,
        position: np.ndarray,
        key: QualityFilter | None,
        moving: _Candidates,
        walls: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Candidate ``(sensor, shape row)`` pairs of some sensors of one channel."""
        channel_sensors, channel_shapes = [], []
        for candidates in (self._fixed_trees[key], moving):
            si, sj = candidates.query(position[members], self.range_max[members])
            channel_sensors.append(members[si])
            channel_shapes.append(sj)
        for wall in walls:
            near = (
                self._wall_gap(position[members], self.shapes.wall[wall]) <= self.range_max[members]
            )
            channel_sensors.append(members[near])
            channel_shapes.append(np.full(int(near.sum()), wall, dtype=np.intp))
        return np.concatenate(channel_sensors), np.concatenate(channel_shapes)

    def _reduce_parts(
        self,
        parts: list[tuple[np.ndarray, np.ndarray, np.ndarray]],
        position: np.ndarray,
        values: np.ndarray,
        directions: np.ndarray,
    ) -> None:
        """Readings of the sensors in ``parts`` (each sensor's pairs all in them) into
        ``values`` and ``directions``."""
        if not parts:
            return
        sensor = np.concatenate([p[0] for p in parts])
        shape = np.concatenate([p[1] for p in parts])
        match = np.concatenate([p[2] for p in parts])
        own = self.shapes.body[shape] == self.body[sensor]
        sensor, shape, match = sensor[~own], shape[~own], match[~own]
        self._reduce(sensor, shape, match, position, values, directions)

    def _wall_gap(self, points: np.ndarray, wall: int) -> np.ndarray:
        """Distance from points to one border wall (0 left, 1 right, 2 bottom, 3 top)."""
        width, height = self.world_size
        axis = 0 if wall < 2 else 1
        edge = (0.0, width, 0.0, height)[wall]
        return np.abs(points[:, axis] - edge)

    def _reduce(
        self,
        sensor: np.ndarray,
        shape: np.ndarray,
        match: np.ndarray,
        position: np.ndarray,
        values: np.ndarray,
        directions: np.ndarray,
    ) -> None:
        rmin, rmax = self.range_min[sensor], self.range_max[sensor]
        axis = self.world_axis[sensor]
        near, far, unit = sector_nearest(
            position[sensor],
            shape,
            axis,
            self.half_angle[sensor],
            rmin,
            self.shapes,
            self.world_size,
        )
        sensed = (near <= rmax) & (far >= rmin) & (match > 0)
        distance = np.maximum(near, rmin)
        sensor, distance, unit, match, axis = (
            a[sensed] for a in (sensor, distance, unit, match, axis)
        )
        shape = shape[sensed]
        along = unit[:, 0] * np.cos(axis) + unit[:, 1] * np.sin(axis)
        across = -unit[:, 0] * np.sin(axis) + unit[:, 1] * np.cos(axis)
        bearing = np.abs(np.arctan2(across, along))
        rmin, rmax = self.range_min[sensor], self.range_max[sensor]
        t = (distance - rmin) / (rmax - rmin)
        scale = self.scale_min[sensor] + (self.scale_max[sensor] - self.scale_min[sensor]) * t
        off_axis = 1.0 - self.falloff[sensor] * np.minimum(bearing / self.half_angle[sensor], 1.0)
        kind = self.kind[sensor]
        inverse = 1.0 / np.maximum(distance, PROXIMITY_UNIT)
        reading = np.select(
            (kind == DISTANCE, kind == PROXIMITY),
            (scale * distance, scale * off_axis * inverse),
            scale * off_axis * match,
        )
        weight = np.where(kind == DISTANCE, inverse, np.abs(reading))
        # Body-frame unit vectors: rotate by minus the body's heading.
        heading = self.world_axis[sensor] - self.orientation[sensor]
        ch, sh = np.cos(heading), np.sin(heading)
        body_unit = np.stack(
            (unit[:, 0] * ch + unit[:, 1] * sh, -unit[:, 0] * sh + unit[:, 1] * ch), axis=1
        )
        average = self.average[sensor]
        # nearest mode: the pair with the smallest distance, ties to the lowest shape row
        near = ~average
        if near.any():
            ns, nj, nd = sensor[near], shape[near], distance[near]
            best = np.full(self.count, np.inf)
            np.minimum.at(best, ns, nd)
            tied = nd == best[ns]
            first = np.full(self.count, np.iinfo(np.intp).max)
            np.minimum.at(first, ns[tied], nj[tied])
            chosen = np.flatnonzero(near)[tied & (nj == first[ns])]
            values[sensor[chosen]] = reading[chosen]
            directions[sensor[chosen]] = body_unit[chosen]
        if average.any():
            rows = np.flatnonzero(average)
            ms = sensor[rows]
            count = np.bincount(ms, minlength=self.count)
            total = np.bincount(ms, weights=reading[rows], minlength=self.count)
            got = np.flatnonzero(count > 0)
            values[got] = total[got] / count[got]
            dx = np.bincount(ms, weights=weight[rows] * body_unit[rows, 0], minlength=self.count)
            dy = np.bincount(ms, weights=weight[rows] * body_unit[rows, 1], minlength=self.count)
            summed = np.stack((dx, dy), axis=1)[got]
            norm = np.hypot(summed[:, 0], summed[:, 1])[:, None]
            directions[got] = np.divide(summed, norm, out=np.zeros_like(summed), where=norm > 0)


class _Candidates:
    """Shapes one channel can sense, with a k-d tree over their centres.

    Queries ask the tree for the k nearest centres within the largest radius asked (one C call,
    fixed-size arrays, no Python lists) and double k until no point has k neighbours inside the
    bound, so the answer is always complete; the k that sufficed is kept as the next step's
    first guess. The exact per-sensor range is applied later, to the nearest points.
    """

    FIRST_K = 8  # neighbours asked for at first
    BRUTE_FORCE_SHAPES = 16  # with this few shapes, every pair is tested without a tree

    def __init__(self, shapes: ShapeTable, rows: np.ndarray) -> None:
        self.rows = rows
        self.reach = float(shapes.radius[rows].max()) if len(rows) else 0.0
        self.centres = shapes.centre[rows].copy()
        self.tree = cKDTree(self.centres) if len(rows) > self.BRUTE_FORCE_SHAPES else None
        self.k = self.FIRST_K

    def query(self, points: np.ndarray, radius: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pairs ``(index into points, shape row)`` whose centres are within reach."""
        count = len(self.rows)
        if not count or not len(points):
            return np.empty(0, dtype=np.intp), np.empty(0, dtype=np.intp)
        bound = float(radius.max()) + self.reach
        if self.tree is None:
            dx = points[:, 0, None] - self.centres[None, :, 0]
            dy = points[:, 1, None] - self.centres[None, :, 1]
            which, column = np.nonzero(dx * dx + dy * dy <= bound * bound)
            return which, self.rows[column]
        k = min(self.k, count)
        while True:
            distance, index = self.tree.query(points, k=k, distance_upper_bound=bound)
            distance = distance.reshape(len(points), k)
            index = index.reshape(len(points), k)
            if k >= count or not np.isfinite(distance[:, -1]).any():
                break
            k = min(2 * k, count)
        self.k = max(self.FIRST_K, k)
        which, column = np.nonzero(np.isfinite(distance))
        return which, self.rows[index[which, column]]
