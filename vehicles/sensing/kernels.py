"""The sensor read as one compiled kernel over flat arrays, for every sensor at once.

The laws are those of :mod:`vehicles.sensing`; this module is how they are computed fast.
Written by hand (compiled through :func:`vehicles.jit.kernel`) because no library answers
"nearest point of a shape inside a sensor's sector" for tens of thousands of sensors per step:
pymunk answers one point at a time through Python objects, and numpy spends most of its time
on the small temporary arrays such a batched query needs.

Neighbour search (a uniform grid, or *cell list*): sensors are split into *channels* (all
distance and proximity sensors share one; quality sensors share one per distinct filter), and
each channel looks only at the shapes it can sense at all (solid ones, or those whose match is
above zero). Each read, for each channel, the kernel sorts the centres of those shapes into two
grids, one of fixed shapes and one of moving shapes, by counting sort (two passes over the
shapes, no comparison sort). A grid spans the box around its shapes' centres; its square cells
are as wide as the channel's smallest sensor range plus the grid's largest shape radius, but
never narrower than the mean spacing of the shapes (the square root of the box's area per
shape), so a grid has at most about three cells per shape, and at least one. A sensor of range
``r`` then visits the cells around the disc of radius ``r + R`` (``R`` the largest bounding
radius in the grid), row by row: a disc spanning at most :data:`SQUARE_ROWS` + 1 rows (the
common case, as cells are sized by the shortest range) visits the whole square of cells around
it, which costs less than trimming each row to the disc (a square root per row; measured on the
1,000-vehicle benchmark scene, one thread, interleaved runs: 0.36 ms a read before, 0.29
after); a wider one trims each row to the disc. It computes the exact sector geometry only for
shapes whose own bounding circle comes within ``r``; of those, when the sensor's cone is convex
(half-angle below 90 degrees), a shape whose bounding circle lies wholly outside the cone (by
more than rounding) is dropped with a few products, before any square root. The four border
walls are tested directly: a sensor is paired with a wall when the wall is within its range.

Sharing the read among the cores: the grids are built first, all channels' at once, on the
calling thread (``O(M)``, a small part of a read). The sensors, in channel order, are then
cut into blocks of :data:`SENSOR_BLOCK` and the blocks dealt round-robin to ``chunks`` chunks
(one per thread, so each gets its share of every channel), which run in parallel
(``numba.prange``). A chunk computes whole sensors, its
own rows only (their world poses, then their readings), with its own scratch arrays; nothing
is summed across sensors, so the readings are the same to the last bit whatever the number of
threads or chunks. Small banks (below ``PARALLEL_SENSORS`` in :mod:`vehicles.sensing.bank`)
run as one chunk on the calling thread, as waking the other cores would cost more than they
save. The read (:func:`_read`) calls the grids' kernel (:mod:`vehicles.sensing.grids`) and
the chunk's kernel by the address of their machine code (:func:`vehicles.jit.by_address`),
and shares the chunks out through the one small parallel kernel
(:func:`vehicles.jit.run_chunks`), so that none of them is compiled again inside another.

Per sensor, the trigonometry is one sine and cosine of its body's heading (shared by the
body's sensors): the sensor's axis and the edge rays of its cone are that heading turned by
the sensor's orientation and half-angle, whose sines and cosines the bank keeps. The inner
helpers take shapes and cones as tuples of numbers rather than arrays, so that the compiled
inner loop does no reference counting.

What it costs, with ``S`` sensors, ``M`` shapes in a channel and ``k`` shapes a sensor's disc
reaches: building the grids is ``O(M)`` time and memory each read; a sensor costs ``O(k)``
candidate tests plus the cells it visits, at most about ``k`` plus its disc's perimeter in cells
(cells are at least as wide as the mean spacing of the shapes), so a read is ``O(M + S k)``.

- Fixed world size, more vehicles: ``k`` grows with the density, so the read grows as
  ``S x M``: twice the vehicles, about four times the pairs (as every sensor really has twice
  the neighbours).
- Fixed density (the world grows with the vehicles): ``k`` stays the same, so the read grows
  linearly, ``O(S + M)``.
- A crowd in which every sensor's range covers every shape is ``O(S x M)`` in time, like brute
  force, but still ``O(S + M)`` in memory: nothing is ever held per sensor-shape pair.
- A shape much larger than the others (a long obstacle) widens the reach of every sensor over
  its grid (fixed shapes and moving shapes have separate grids, so a big obstacle does not make
  sensors visit more vehicles).

On ``T`` threads the ``S k`` part takes about ``1 / T`` of the time, the grids' ``O(M)`` does
not (it is the smaller part in every benchmark scene).

Memory: the grids, the per-shape match table and, per chunk, the buffers for one sensor's
candidates and objects are ``O(M)``; the readings are ``O(S)``. There is no per-pair storage,
so however crowded a world, sensing needs a few numbers per sensor and per shape (times the
threads, for the buffers), and the level limits (:mod:`vehicles.level.schema`) bound those.

Order of sums: the nearest mode is a minimum (ties to the lowest shape row), independent of the
order shapes are visited; the average mode sums its objects in shape-row order (the order of the
world's objects), so a reading never depends on the grid.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba.core import types

from vehicles.jit import (
    CHUNK_TYPES,
    RUN_CHUNKS_AT,
    Address,
    by_address,
    helper,
    kernel,
    sharing,
)
from vehicles.sensing.shapes import CIRCLE, POLYGON, WALL

DISTANCE, PROXIMITY, QUALITY = 0, 1, 2
PROXIMITY_UNIT = 1.0  # world units: nearer than this, a proximity reads as at this distance
BEARING_SLACK = 1e-12  # cosine slack, so a point exactly on the cone's edge counts as inside
#: Relative slack of the search radius (times the coordinates' size), so rounding never drops a
#: shape the exact test would see; it only adds candidates that the exact test then refuses.
SEARCH_SLACK = 1e-9
CONVEX_CONE = 0.5 * math.pi  # half-angles below this make a convex cone (radians)
WALL_NORMALS = np.array([[-1.0, 0.0], [1.0, 0.0], [0.0, -1.0], [0.0, 1.0]])  # outward, by wall

# Columns of the per-sensor float table (see SensorBank):
LOCAL_X, LOCAL_Y, ORIENTATION, COS_ORIENTATION, SIN_ORIENTATION = range(5)
RANGE_MIN, RANGE_MAX, HALF_ANGLE, COS_HALF, SIN_HALF = range(5, 10)
SCALE_MIN, SCALE_MAX, FALLOFF, EMPTY_VALUE = range(10, 14)
SENSOR_FLOATS = 14
# Columns of the per-sensor integer table:
BODY, KIND, AVERAGE = range(3)
SENSOR_INTS = 3
# Columns of the per-shape integer table:
SHAPE_KIND, SHAPE_BODY, SHAPE_WALL = range(3)
SHAPE_INTS = 3
#: Numbers in a grid's box (see :data:`vehicles.sensing.grids.build_grids`), and where 1 / cell is.
GRID_BOX, INVERSE_CELL = 7, 6
#: A search spanning at most this many rows more than one visits the whole square of cells
#: around its disc; a wider one trims each row to the disc (a square root per row).
SQUARE_ROWS = 2
#: Sensors per block of a chunk (see :func:`read_sensors`).
SENSOR_BLOCK = 64


#: The small functions the kernel is made of are inlined into their callers (numba's IR
#: inlining): they have no dispatcher or cache of their own, and a call costs nothing (a
#: compiled call passing arrays costs about 100 ns in reference counting, more than the
#: geometry it does). The exception is :func:`_sector_nearest`, a
#: :func:`~vehicles.jit.helper` called once per (sensor, shape) pair: numba copies an inlined
#: function's intermediate code into its caller whole, once per level of inlining, and this
#: one, with everything inlined into it, cost seconds of the first compile that way (measured:
#: 5.8 s of processor time for the search and the pair's geometry, 4.4 s with it called).
inline = numba.njit(inline="always")


# -- nearest points, ray spans and cones for one (point, shape) pair -------------------------


@inline
def _nearest_on_wall(px, py, side, width, height):
    """Distance from a point to border wall ``side`` (0 left, 1 right, 2 bottom, 3 top; 0
    beyond it) and the nearest point on it, world frame."""
    if side == 0:
        return max(px, 0.0), 0.0, py
    if side == 1:
        return max(width - px, 0.0), width, py
    if side == 2:
        return max(py, 0.0), px, 0.0
    return max(height - py, 0.0), px, height


@inline
def _nearest_on_shape(px, py, shape, vertices, j, width, height):
    """Distance from a point to a shape (0 inside) and the nearest point, world frame.

    The same arithmetic, in the same order, as :mod:`vehicles.sensing.geometry`.

    Args:
        shape: ``(kind, centre x, centre y, bounding radius, wall number)`` of shape row
            ``j``, whose world-frame polygon vertices (if a polygon) are ``vertices[j]``.
    """
    kind, cx, cy, r, side = shape
    if kind == CIRCLE:
        ox, oy = px - cx, py - cy
        length = math.hypot(ox, oy)
        distance = max(length - r, 0.0)
        if distance <= 0.0:
            return distance, px, py
        safe = length if length > 0 else 1.0
        k = r / safe
        return distance, cx + ox * k, cy + oy * k
    if kind == POLYGON:
        count = vertices.shape[1]
        best = np.inf
        qx, qy = px, py
        inside = True
        for k in range(count):
            ax, ay = vertices[j, k, 0], vertices[j, k, 1]
            n = k + 1 if k + 1 < count else 0
            ex, ey = vertices[j, n, 0] - ax, vertices[j, n, 1] - ay
            rx, ry = px - ax, py - ay
            length2 = ex * ex + ey * ey
            t = (rx * ex + ry * ey) / (length2 if length2 > 0 else 1.0)
            if t < 0.0:
                t = 0.0
            elif t > 1.0:
                t = 1.0
            fx, fy = ax + ex * t, ay + ey * t
            gx, gy = px - fx, py - fy
            dist2 = gx * gx + gy * gy
            if k == 0 or dist2 < best:
                best, qx, qy = dist2, fx, fy
            if not (ex * ry - ey * rx >= 0 or length2 <= 0):
                inside = False
        if inside:
            return 0.0, px, py
        return math.sqrt(best), qx, qy
    return _nearest_on_wall(px, py, side, width, height)


@inline
def _ray_span(px, py, ux, uy, shape, vertices, j, width, height):
    """Where a ray (origin, unit direction) enters and leaves a shape (``shape``,
    ``vertices`` and ``j`` as for :func:`_nearest_on_shape`).

    Returns ``(enter, leave)``: ``enter`` is 0 when the origin is inside and ``inf`` when the
    ray misses; ``leave`` is ``inf`` for a wall's half plane and ``-inf`` on a miss.
    """
    kind, cx, cy, r, side = shape
    if kind == CIRCLE:
        mx, my = px - cx, py - cy
        b = mx * ux + my * uy
        c = (mx * mx + my * my) - r * r
        disc = b * b - c
        root = math.sqrt(max(disc, 0.0))
        first, last = -b - root, -b + root
        if disc >= 0 and last >= 0:
            return max(first, 0.0), last
        return np.inf, -np.inf
    if kind == POLYGON:
        count = vertices.shape[1]
        first, last = 0.0, np.inf
        parallel_out = False
        for k in range(count):
            ax, ay = vertices[j, k, 0], vertices[j, k, 1]
            n = k + 1 if k + 1 < count else 0
            ex, ey = vertices[j, n, 0] - ax, vertices[j, n, 1] - ay
            if ex * ex + ey * ey <= 0:
                continue
            start = ex * (py - ay) - ey * (px - ax)  # >= 0: inside this edge's half plane
            rate = ex * uy - ey * ux
            if rate > 0:
                first = max(first, -start / rate)
            elif rate < 0:
                last = min(last, -start / rate)
            elif start < 0:
                parallel_out = True
        if first <= last and not parallel_out:
            return first, last
        return np.inf, -np.inf
    gap = _nearest_on_wall(px, py, side, width, height)[0]
    rate = ux * WALL_NORMALS[side, 0] + uy * WALL_NORMALS[side, 1]
    if gap <= 0:
        return 0.0, np.inf
    if rate > 0:
        return gap / rate, np.inf
    return np.inf, -np.inf


@inline
def _in_cone(ox, oy, ca, sa, cos_half):
    """Whether a world-frame offset lies within the cone of axis ``(cos, sin)``."""
    length = math.hypot(ox, oy)
    return ox * ca + oy * sa >= (cos_half - BEARING_SLACK) * length


@inline
def _far_in_cone(px, py, shape, vertices, j, ca, sa, cos_half):
    """The farthest polygon vertex or circle point lying in the cone (``-inf`` if none);
    walls reach without end."""
    kind, cx, cy, r, _ = shape
    if kind == POLYGON:
        far = -np.inf
        for k in range(vertices.shape[1]):
            ox, oy = vertices[j, k, 0] - px, vertices[j, k, 1] - py
            if _in_cone(ox, oy, ca, sa, cos_half):
                far = max(far, math.hypot(ox, oy))
        return far
    if kind == CIRCLE:
        ox, oy = cx - px, cy - py
        length = math.hypot(ox, oy)
        safe = length if length > 0 else 1.0
        k = (length + r) / safe
        if _in_cone(ox * k, oy * k, ca, sa, cos_half):
            return length + r
        return -np.inf
    return np.inf


@helper
def _sector_nearest(px, py, shape, vertices, j, cone, range_min, size):
    """``near``, ``far`` and the unit direction (world frame) toward the nearest point of a
    shape inside a sensor's sector (see :mod:`vehicles.sensing`).

    Args:
        px: the sensor's position, world frame (with ``py``).
        shape: the shape, with ``vertices`` and ``j``, as for :func:`_nearest_on_shape`.
        cone: the unit vectors (world frame) of the sensor's axis, of the axis plus the
            half-angle and of the axis minus it, then the half-angle (radians) and its cosine:
            ``(ca, sa, c1, s1, c2, s2, half_angle, cos_half)``.
        range_min: world units.
        size: the world's width and height (for the walls), world units.
    """
    width, height = size
    ca, sa, c1, s1, c2, s2, half_angle, cos_half = cone
    distance, qx, qy = _nearest_on_shape(px, py, shape, vertices, j, width, height)
    touching = distance <= 0.0
    if touching:
        tx, ty = shape[1] - px, shape[2] - py
    else:
        tx, ty = qx - px, qy - py
    norm = math.hypot(tx, ty)
    ux, uy = (tx / norm, ty / norm) if norm > 0 else (0.0, 0.0)
    inside = touching or _in_cone(ux, uy, ca, sa, cos_half)
    near = distance if inside else np.inf
    reach = distance if inside else -np.inf  # how far the shape reaches in the cone, so far
    if half_angle < np.pi and (not inside or distance < range_min):
        # the nearest point overall is off the cone (try where its edge rays enter the
        # shape), or the shape starts below the minimum range (how far do the rays reach?)
        for edge in range(2):
            rx, ry = (c1, s1) if edge == 0 else (c2, s2)
            enter, leave = _ray_span(px, py, rx, ry, shape, vertices, j, width, height)
            if not inside and enter < near:
                near, ux, uy = enter, rx, ry
            reach = max(reach, leave)
    far = np.inf
    if near < range_min and math.isfinite(near):  # does it reach past the minimum range?
        far = max(reach, _far_in_cone(px, py, shape, vertices, j, ca, sa, cos_half))
    return near, far, ux, uy


# -- the grid ------------------------------------------------------------------------------


@inline
def _cell_index(value, origin, per_cell, count):
    """The cell (0 to count - 1) a coordinate falls in, clamped (``per_cell``: the inverse of
    the cell width; a search only ever asks for cells with a margin, so its rounding never
    matters)."""
    f = (value - origin) * per_cell
    if not f >= 0.0:
        return 0
    if f >= count:
        return count - 1
    return min(int(f), count - 1)


# -- one sensor ----------------------------------------------------------------------------


@inline
def _pair_reading(px, py, sensor, kind, shape, vertices, j, cone, match, size):
    """Whether a sensor (at ``px, py``) senses a shape and, if so, the distance, the reading,
    its weight in the average and the unit direction (world frame).

    Args:
        sensor: the sensor's ``(range_min, range_max, scale_min, scale_max, falloff)``.
        kind: the sensor's kind.
        shape: the shape, with ``vertices`` and ``j``, as for :func:`_nearest_on_shape`.
        cone: as for :func:`_sector_nearest`.
        match: the shape's match with the sensor's channel.
        size: the world's width and height.
    """
    rmin, rmax, smin, smax, falloff = sensor
    near, far, ux, uy = _sector_nearest(px, py, shape, vertices, j, cone, rmin, size)
    if not (near <= rmax and far >= rmin and match > 0):
        return False, 0.0, 0.0, 0.0, 0.0, 0.0
    distance = max(near, rmin)
    t = (distance - rmin) / (rmax - rmin)
    scale = smin + (smax - smin) * t
    off_axis = 1.0  # 1 - falloff * (bearing / half, at most 1) is exactly 1 without falloff
    if falloff != 0.0:
        ca, sa, half = cone[0], cone[1], cone[6]
        along = ux * ca + uy * sa
        across = -ux * sa + uy * ca
        bearing = abs(math.atan2(across, along))
        off_axis = 1.0 - falloff * min(bearing / half, 1.0)
    inverse = 1.0 / max(distance, PROXIMITY_UNIT)
    if kind == DISTANCE:
        reading = scale * distance
        weight = inverse
    elif kind == PROXIMITY:
        reading = scale * off_axis * inverse
        weight = abs(reading)
    else:
        reading = scale * off_axis * match
        weight = abs(reading)
    return True, distance, reading, weight, ux, uy


@inline
def _heap_sort(keys, n):
    """Sort ``keys[:n]`` in place, ascending (a small sort that compiles quickly)."""
    for start in range(n // 2 - 1, -1, -1):
        _sift_down(keys, start, n)
    for end in range(n - 1, 0, -1):
        keys[0], keys[end] = keys[end], keys[0]
        _sift_down(keys, 0, end)


@inline
def _sift_down(keys, root, end):
    while True:
        child = 2 * root + 1
        if child >= end:
            return
        if child + 1 < end and keys[child + 1] > keys[child]:
            child += 1
        if keys[root] >= keys[child]:
            return
        keys[root], keys[child] = keys[child], keys[root]
        root = child


@kernel
def _read_chunk(
    chunk,
    chunks,
    params,
    ints,
    order,
    channel_start,
    body_position,
    body_angle,
    centre,
    radius,
    vertices,
    shape_ints,
    match,
    width,
    height,
    grid_box,
    grid_size,
    cell_base,
    cell_start,
    items,
    wall_start,
    walls,
    values,
    directions,
    world_position,
    world_axis,
):
    """Read the sensors of chunk ``chunk`` of ``chunks``: the blocks of :data:`SENSOR_BLOCK`
    rows of ``order`` numbered ``chunk``, ``chunk + chunks``, ... (so every chunk gets its
    share of every channel). It writes only its own sensors' rows and has its own scratch."""
    count = centre.shape[0]
    shape_body = np.zeros(count, dtype=np.int64)  # the columns, contiguous
    wall = np.zeros(count, dtype=np.int64)
    for j in range(count):
        shape_body[j], wall[j] = shape_ints[j, SHAPE_BODY], shape_ints[j, SHAPE_WALL]
    found = np.zeros(count, dtype=np.int64)  # one sensor's candidates
    held_row = np.zeros(count, dtype=np.int64)  # an average-mode sensor's objects
    held = np.zeros((count, 3))  # their readings and weighted directions, body frame
    size = (width, height)
    total_rows = len(order)
    ch = 0
    last_body, c, s = -1, 1.0, 0.0
    for start in range(chunk * SENSOR_BLOCK, total_rows, chunks * SENSOR_BLOCK):
        for k in range(start, min(start + SENSOR_BLOCK, total_rows)):
            while k >= channel_start[ch + 1]:
                ch += 1
            i = order[k]
            b = ints[i, BODY]
            angle = body_angle[b]
            if b != last_body:  # a body's sensors are neighbours within a channel
                c, s = math.cos(angle), math.sin(angle)
                last_body = b
            lx, ly = params[i, LOCAL_X], params[i, LOCAL_Y]
            px = body_position[b, 0] + (c * lx - s * ly)
            py = body_position[b, 1] + (s * lx + c * ly)
            world_position[i, 0], world_position[i, 1] = px, py
            axis = angle + params[i, ORIENTATION]
            world_axis[i] = axis
            values[i] = params[i, EMPTY_VALUE]
            directions[i, 0] = directions[i, 1] = 0.0
            if not (math.isfinite(px) and math.isfinite(py)):
                continue
            rmax = params[i, RANGE_MAX]
            slack = SEARCH_SLACK * (abs(px) + abs(py) + rmax)
            n = 0
            for g in range(
                2 * ch, 2 * ch + 2
            ):  # the shapes whose bounding circles come within rmax
                base = cell_base[g]
                columns, lines = grid_size[g, 0], grid_size[g, 1]
                if cell_start[base + columns * lines] == cell_start[base]:
                    continue  # an empty grid
                x0, y0, x1, y1 = grid_box[g, 0], grid_box[g, 1], grid_box[g, 2], grid_box[g, 3]
                cell, largest = grid_box[g, 4], grid_box[g, 5]
                search = rmax + largest + slack + SEARCH_SLACK * cell
                if px + search < x0 or px - search > x1 or py + search < y0 or py - search > y1:
                    continue
                per_cell = grid_box[g, INVERSE_CELL]
                row_lo = _cell_index(py - search, y0, per_cell, lines)
                row_hi = _cell_index(py + search, y0, per_cell, lines)
                col_lo = _cell_index(px - search, x0, per_cell, columns)
                col_hi = _cell_index(px + search, x0, per_cell, columns)
                disc = row_hi - row_lo > SQUARE_ROWS  # trim each row to the disc, or not
                for row in range(row_lo, row_hi + 1):
                    first_cell = base + row * columns
                    lo, hi = first_cell + col_lo, first_cell + col_hi
                    if disc:
                        gap = max(0.0, y0 + row * cell - py, py - (y0 + (row + 1) * cell))
                        if gap > search:
                            continue
                        half_x = math.sqrt(search * search - gap * gap)  # the disc's half-width
                        lo = first_cell + _cell_index(px - half_x, x0, per_cell, columns)
                        hi = first_cell + _cell_index(px + half_x, x0, per_cell, columns)
                    for q in range(cell_start[lo], cell_start[hi + 1]):  # cells run by row
                        j = items[q]
                        dx, dy = centre[j, 0] - px, centre[j, 1] - py
                        bound = rmax + radius[j] + slack
                        if dx * dx + dy * dy <= bound * bound and shape_body[j] != b:
                            found[n] = j
                            n += 1
            for q in range(wall_start[ch], wall_start[ch + 1]):
                j = walls[q]
                edge = (0.0, width, 0.0, height)[wall[j]]
                if abs(px - edge if wall[j] < 2 else py - edge) <= rmax:
                    found[n] = j
                    n += 1
            if n == 0:
                continue
            # The axis and the edge rays as unit vectors: the body's heading turned by the
            # sensor's orientation, then by plus and minus its half-angle (no sine or cosine
            # per sensor; the directions turn back into the body frame by the heading).
            co, so = params[i, COS_ORIENTATION], params[i, SIN_ORIENTATION]
            ca, sa = c * co - s * so, s * co + c * so
            half, cos_half = params[i, HALF_ANGLE], params[i, COS_HALF]
            sin_half = params[i, SIN_HALF]
            c1 = s1 = c2 = s2 = 0.0  # none for a full circle
            if half < np.pi:
                c1, s1 = ca * cos_half - sa * sin_half, sa * cos_half + ca * sin_half
                c2, s2 = ca * cos_half + sa * sin_half, sa * cos_half - ca * sin_half
            cone = (ca, sa, c1, s1, c2, s2, half, cos_half)
            sensor = (
                params[i, RANGE_MIN], rmax, params[i, SCALE_MIN], params[i, SCALE_MAX],
                params[i, FALLOFF],
            )  # fmt: skip
            kind, average = ints[i, KIND], ints[i, AVERAGE] != 0
            best, best_row = np.inf, -1
            n_held = 0
            for q in range(n):
                j = found[q]
                shape_kind = shape_ints[j, SHAPE_KIND]
                if half < CONVEX_CONE and shape_kind != WALL:
                    # A shape whose bounding circle lies wholly outside the (convex) cone, by
                    # more than rounding, is never sensed: skip its exact geometry.
                    ox, oy = centre[j, 0] - px, centre[j, 1] - py
                    along = ox * ca + oy * sa
                    across = abs(oy * ca - ox * sa)
                    outside = across * cos_half - along * sin_half  # beyond the edge ray's line
                    clear = radius[j] * (1.0 + SEARCH_SLACK) + slack
                    if outside > clear and (
                        along * cos_half + across * sin_half > 0.0
                        or ox * ox + oy * oy > clear * clear
                    ):
                        continue
                shape = (shape_kind, centre[j, 0], centre[j, 1], radius[j], wall[j])
                seen, distance, reading, weight, ux, uy = _pair_reading(
                    px, py, sensor, kind, shape, vertices, j, cone, match[ch, j], size
                )
                if not seen:
                    continue
                if average:
                    held_row[n_held] = j
                    held[n_held, 0] = reading
                    held[n_held, 1] = weight * (ux * c + uy * s)
                    held[n_held, 2] = weight * (-ux * s + uy * c)
                    n_held += 1
                elif distance < best or (distance == best and j < best_row):
                    best, best_row = distance, j
                    values[i] = reading
                    directions[i, 0] = ux * c + uy * s
                    directions[i, 1] = -ux * s + uy * c
            if n_held:  # the mean, summed in shape-row order
                for q in range(n_held):  # the row and the place in held, in one key
                    held_row[q] = held_row[q] * count + q
                _heap_sort(held_row, n_held)
                total = dx = dy = 0.0
                for r in range(n_held):
                    q = held_row[r] % count
                    total += held[q, 0]
                    dx += held[q, 1]
                    dy += held[q, 2]
                values[i] = total / n_held
                norm = math.hypot(dx, dy)
                if norm > 0:
                    directions[i, 0], directions[i, 1] = dx / norm, dy / norm


_INT1, _FLOAT1 = types.Array(types.int64, 1, "C"), types.Array(types.float64, 1, "C")
_INT2, _FLOAT2 = types.Array(types.int64, 2, "C"), types.Array(types.float64, 2, "C")
_FLOAT3 = types.Array(types.float64, 3, "C")
#: The numba types of :func:`_read_chunk`'s parameters, as :func:`_read` passes them.
READ_CHUNK_TYPES = (
    *(types.int64, types.int64, _FLOAT2, _INT2, _INT1, _INT1),  # chunk, chunks, sensors, order
    *(_FLOAT2, _FLOAT1, _FLOAT2, _FLOAT1, _FLOAT3, _INT2, _FLOAT2),  # bodies, shapes, matches
    *(types.float64, types.float64),  # the world's size
    *(_FLOAT2, _INT2, _INT1, _INT1, _INT1, _INT1, _INT1),  # the grids and walls
    *(_FLOAT1, _FLOAT2, _FLOAT2, _FLOAT1),  # the readings out
)
_call_read_chunk = by_address(READ_CHUNK_TYPES)
#: The numba types of the grids' kernel's parameters and what it returns
#: (:data:`vehicles.sensing.grids.build_grids`).
GRIDS_TYPES = (_FLOAT2, _INT1, _INT1, _FLOAT2, _FLOAT1, _INT2, _FLOAT2)
GRIDS = types.Tuple((_FLOAT2, _INT2, _INT1, _INT1, _INT1, _INT1, _INT1))
_call_build_grids = by_address(GRIDS_TYPES, GRIDS)


#: What a shared read hands its chunks (:func:`_read_task`): the chunk kernel's address and
#: its arguments after the chunk's number and count.
READ_ARGUMENTS = types.Tuple((types.int64, *READ_CHUNK_TYPES[2:]))
_share_read, _load_read = sharing(READ_ARGUMENTS)


@kernel
def _read_task(chunk, chunks, arguments):
    """One chunk of a shared read (a chunks' kernel for :func:`vehicles.jit.run_chunks`):
    :func:`_read_chunk` with the arguments at ``arguments``."""
    given = _load_read(arguments)
    _call_read_chunk(given[0], (chunk, chunks, *given[1:]))


@kernel
def _read(
    grids_at,
    chunk_at,
    task_at,
    chunks_at,
    chunks,
    params,
    ints,
    order,
    channel_start,
    body_position,
    body_angle,
    centre,
    radius,
    vertices,
    shape_ints,
    match,
    width,
    height,
    values,
    directions,
    world_position,
    world_axis,
):
    """The grids (:data:`~vehicles.sensing.grids.build_grids`, at ``grids_at``), then
    :func:`_read_chunk` (at ``chunk_at``) for each of ``chunks`` chunks: on this thread alone
    for one chunk, else shared among the cores by :func:`vehicles.jit.run_chunks` (at
    ``chunks_at``), each chunk run by :func:`_read_task` (at ``task_at``)."""
    grid_box, grid_size, cell_base, cell_start, items, wall_start, walls = _call_build_grids(
        grids_at, (params, order, channel_start, centre, radius, shape_ints, match)
    )
    arguments = (
        params, ints, order, channel_start, body_position, body_angle, centre, radius,
        vertices, shape_ints, match, width, height, grid_box, grid_size, cell_base, cell_start,
        items, wall_start, walls, values, directions, world_position, world_axis,
    )  # fmt: skip
    if chunks <= 1:
        _call_read_chunk(chunk_at, (np.int64(0), np.int64(1), *arguments))
    else:
        _share_read(chunks_at, task_at, np.int64(chunks), (chunk_at, *arguments))


def read_sensors(
    params: np.ndarray,
    ints: np.ndarray,
    order: np.ndarray,
    channel_start: np.ndarray,
    body_position: np.ndarray,
    body_angle: np.ndarray,
    centre: np.ndarray,
    radius: np.ndarray,
    vertices: np.ndarray,
    shape_ints: np.ndarray,
    match: np.ndarray,
    width: float,
    height: float,
    chunks: int,
    values: np.ndarray,
    directions: np.ndarray,
    world_position: np.ndarray,
    world_axis: np.ndarray,
) -> None:
    """Read every sensor (see the module docstring); fills the last four arrays.

    Args:
        params: ``(S, SENSOR_FLOATS)`` per-sensor floats (body frame, radians, world units).
        ints: ``(S, SENSOR_INTS)`` per-sensor body, kind and average flag.
        order: ``(S,)`` sensor rows grouped by channel; channel ``c`` is
            ``order[channel_start[c]:channel_start[c + 1]]``.
        channel_start: ``(C + 1,)``.
        body_position: ``(B, 2)`` body centres, world frame.
        body_angle: ``(B,)`` body headings, radians.
        centre: ``(N, 2)`` shape centres, world frame.
        radius: ``(N,)`` bounding radii, world units.
        vertices: ``(N, K, 2)`` polygon vertices, world frame, counter-clockwise.
        shape_ints: ``(N, SHAPE_INTS)`` shape kind, body (-1 fixed) and wall number.
        match: ``(C, N)`` each shape's match with each channel, 0 to 1.
        width: the world's width, world units.
        height: the world's height, world units.
        chunks: how many chunks the sensors are split into, at least 1 (1: all on this
            thread; more: the chunks are shared among the cores). The readings do not depend
            on it.
        values: ``(S,)`` out: the readings.
        directions: ``(S, 2)`` out: unit directions toward the stimulus, body frame.
        world_position: ``(S, 2)`` out: the sensors' positions, world frame.
        world_axis: ``(S,)`` out: the sensors' axes, radians, world frame.
    """
    from vehicles.sensing.grids import GRIDS_AT  # (it reads this module's columns)

    shared = chunks > 1  # (the sharing kernels are compiled or loaded only when they run)
    task_at, chunks_at = (READ_TASK_AT(), RUN_CHUNKS_AT()) if shared else (0, 0)
    _read(
        GRIDS_AT(), READ_CHUNK_AT(), task_at, chunks_at, chunks, params, ints, order,
        channel_start, body_position, body_angle, centre, radius, vertices, shape_ints, match,
        width, height, values, directions, world_position, world_axis,
    )  # fmt: skip


READ_CHUNK_AT = Address(_read_chunk, READ_CHUNK_TYPES)
READ_TASK_AT = Address(_read_task, CHUNK_TYPES)
