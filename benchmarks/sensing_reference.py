"""A brute-force sensor read, one sensor at a time, to check the compiled kernel against.

Not part of the game: :mod:`vehicles.sensing.kernels` reads every sensor; this module reads
the sensors asked for by testing each against every shape of the world with plain numpy, with
no neighbour search at all, so it shares nothing with the kernel but the laws
(:mod:`vehicles.sensing`) and the shape table. It is slow (every sensor times every shape) and
only ever used by tests and benchmarks (``tests/test_sensing_kernels.py``,
``python -m benchmarks.sensing``).

The nearest point of a shape inside a sensor's sector, for many (sensor, shape) pairs at once:
a sensor's *sector* is the set of points whose distance from the sensor lies within its linear
range ``[minimum, maximum]`` and whose bearing from its axis is at most its half-angle. How it
is found, for a convex shape ``K`` (circle, convex polygon, or the half plane beyond a border
wall) and a cone ``C`` (the sector without its range limits), both closed:

- the nearest point of ``K`` within ``C`` is either the nearest point of ``K`` overall, when its
  bearing lies in the cone (or the sensor is inside ``K``: distance 0, seen whatever the
  bearing), or the first point where one of the cone's two edge rays enters ``K``: the distance
  to a convex set has no other local minimum, and a minimum inside the cone would be the overall
  one. This gives ``near``, the distance to the nearest point of ``K`` in ``C``;
- the farthest point of ``K`` within ``C`` matters only when ``near`` is below the minimum
  range (elsewhere ``far`` is returned as infinite): the object is seen (at the minimum range)
  if some part of it in the cone reaches past the minimum range. That distance, ``far``, is
  the largest of: the polygon vertices in the cone, the circle's farthest point when in the
  cone, and the points where the edge rays leave ``K`` (infinite for a wall's half plane).

So the object is seen when ``near <= maximum`` and ``far >= minimum``, at the distance
``max(near, minimum)``, in the direction of the point found.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from vehicles.sensing.bank import DISTANCE, PROXIMITY, PROXIMITY_UNIT, SensorBank
from vehicles.sensing.geometry import nearest_on_circles, nearest_on_polygons, nearest_on_walls
from vehicles.sensing.shapes import CIRCLE, POLYGON, WALL, ShapeTable

BEARING_SLACK = 1e-12  # cosine slack, so a point exactly on the cone's edge counts as inside
WALL_NORMALS = np.array([[-1.0, 0.0], [1.0, 0.0], [0.0, -1.0], [0.0, 1.0]])  # outward, by wall


def nearest_points(
    points: np.ndarray, shape: np.ndarray, shapes: ShapeTable, world_size: tuple[float, float]
) -> tuple[np.ndarray, np.ndarray]:
    """Distance from each point to its shape (0 inside) and the nearest point, world frame.

    Args:
        points: ``(P, 2)`` world-frame points.
        shape: ``(P,)`` rows of the shape table.
        shapes: the world's shapes.
        world_size: width and height, world units (for the border walls).
    """
    distance = np.empty(len(points))
    nearest = np.empty((len(points), 2))
    kind = shapes.kind[shape]
    for code in (CIRCLE, POLYGON, WALL):
        rows = np.flatnonzero(kind == code)
        if not len(rows):
            continue
        j = shape[rows]
        if code == CIRCLE:
            d, q = nearest_on_circles(points[rows], shapes.centre[j], shapes.radius[j])
        elif code == POLYGON:
            d, q = nearest_on_polygons(points[rows], shapes.vertices[j])
        else:
            d, q = nearest_on_walls(points[rows], shapes.wall[j], world_size)
        distance[rows], nearest[rows] = d, q
    return distance, nearest


def ray_spans(
    points: np.ndarray,
    directions: np.ndarray,
    shape: np.ndarray,
    shapes: ShapeTable,
    world_size: tuple[float, float],
) -> tuple[np.ndarray, np.ndarray]:
    """Where rays enter and leave their shapes: ``(enter, leave)`` distances along each ray.

    Args:
        points: ``(P, 2)`` ray origins, world frame.
        directions: ``(P, 2)`` unit directions, world frame.
        shape: ``(P,)`` rows of the shape table.
        shapes: the world's shapes.
        world_size: width and height, world units.

    Returns:
        ``enter`` (0 when the origin is inside; ``inf`` when the ray misses) and ``leave``
        (``inf`` for a wall's half plane, ``-inf`` on a miss).
    """
    enter = np.full(len(points), np.inf)
    leave = np.full(len(points), -np.inf)
    kind = shapes.kind[shape]
    for code in (CIRCLE, POLYGON, WALL):
        rows = np.flatnonzero(kind == code)
        if not len(rows):
            continue
        j, p, u = shape[rows], points[rows], directions[rows]
        if code == CIRCLE:
            a, b = _ray_circle(p, u, shapes.centre[j], shapes.radius[j])
        elif code == POLYGON:
            a, b = _ray_polygon(p, u, shapes.vertices[j])
        else:
            a, b = _ray_wall(p, u, shapes.wall[j], world_size)
        enter[rows], leave[rows] = a, b
    return enter, leave


def _ray_circle(p, u, centre, radius):
    m = p - centre
    b = np.einsum("pc,pc->p", m, u)
    c = np.einsum("pc,pc->p", m, m) - radius * radius
    disc = b * b - c
    root = np.sqrt(np.maximum(disc, 0.0))
    first, last = -b - root, -b + root
    hit = (disc >= 0) & (last >= 0)
    return np.where(hit, np.maximum(first, 0.0), np.inf), np.where(hit, last, -np.inf)


def _ray_polygon(p, u, vertices):
    """Clip each ray against the half planes of its convex, counter-clockwise polygon."""
    a = vertices
    edge = np.roll(vertices, -1, axis=1) - a
    rel = p[:, None, :] - a
    start = edge[:, :, 0] * rel[:, :, 1] - edge[:, :, 1] * rel[:, :, 0]  # >= 0: inside
    rate = edge[:, :, 0] * u[:, None, 1] - edge[:, :, 1] * u[:, None, 0]
    degenerate = np.einsum("pkc,pkc->pk", edge, edge) <= 0
    with np.errstate(divide="ignore", invalid="ignore"):
        bound = -start / rate
    entering = (rate > 0) & ~degenerate
    leaving = (rate < 0) & ~degenerate
    parallel_out = (rate == 0) & (start < 0) & ~degenerate
    first = np.max(np.where(entering, bound, 0.0), axis=1, initial=0.0)
    last = np.min(np.where(leaving, bound, np.inf), axis=1, initial=np.inf)
    hit = (first <= last) & ~parallel_out.any(axis=1)
    return np.where(hit, first, np.inf), np.where(hit, last, -np.inf)


def _ray_wall(p, u, wall, size):
    gap, _ = nearest_on_walls(p, wall, size)
    rate = np.einsum("pc,pc->p", u, WALL_NORMALS[wall])
    inside = gap <= 0
    with np.errstate(divide="ignore"):
        reach = np.where(rate > 0, gap / np.where(rate > 0, rate, 1.0), np.inf)
    enter = np.where(inside, 0.0, reach)
    return enter, np.where(np.isfinite(enter), np.inf, -np.inf)


def in_cone(offset: np.ndarray, axis: np.ndarray, cos_half: np.ndarray) -> np.ndarray:
    """Whether world-frame offsets ``(..., 2)`` lie within the cones (axis radians)."""
    length = np.hypot(offset[..., 0], offset[..., 1])
    along = offset[..., 0] * np.cos(axis) + offset[..., 1] * np.sin(axis)
    return along >= (cos_half - BEARING_SLACK) * length


def sector_nearest(
    points: np.ndarray,
    shape: np.ndarray,
    axis: np.ndarray,
    half_angle: np.ndarray,
    range_min: np.ndarray,
    shapes: ShapeTable,
    world_size: tuple[float, float],
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per pair: ``near``, ``far`` (see the module docstring) and the unit direction, world
    frame, from the sensor toward the nearest point of the shape in the cone.

    Args:
        points: ``(P, 2)`` sensor positions, world frame.
        shape: ``(P,)`` shape rows.
        axis: ``(P,)`` sensor axes, radians, world frame.
        half_angle: ``(P,)`` half-angles of the cones, radians.
        range_min: ``(P,)`` minimum ranges, world units.
        shapes: the world's shapes.
        world_size: width and height, world units.
    """
    cos_half = np.cos(half_angle)
    distance, nearest = nearest_points(points, shape, shapes, world_size)
    toward = nearest - points
    touching = distance <= 0.0
    toward[touching] = (shapes.centre[shape] - points)[touching]
    norm = np.hypot(toward[:, 0], toward[:, 1])
    unit = np.divide(toward, norm[:, None], out=np.zeros_like(toward), where=norm[:, None] > 0)
    inside = touching | in_cone(unit, axis, cos_half)
    near = np.where(inside, distance, np.inf)
    # the edge rays matter only where the nearest point overall lies outside the cone
    edges = np.flatnonzero(~inside & (half_angle < np.pi))
    for side in (1.0, -1.0):
        ray = axis[edges] + side * half_angle[edges]
        u = np.stack((np.cos(ray), np.sin(ray)), axis=1)
        enter, _ = ray_spans(points[edges], u, shape[edges], shapes, world_size)
        closer = enter < near[edges]
        rows = edges[closer]
        near[rows], unit[rows] = enter[closer], u[closer]
    # how far the object reaches in the cone matters only where it starts below the minimum
    far = np.full(len(points), np.inf)
    low = np.flatnonzero((near < range_min) & np.isfinite(near))
    if len(low):
        reach = np.where(inside[low], distance[low], -np.inf)
        cones = half_angle[low] < np.pi
        for side in (1.0, -1.0):
            ray = axis[low] + side * half_angle[low]
            u = np.stack((np.cos(ray), np.sin(ray)), axis=1)
            _, leave = ray_spans(points[low], u, shape[low], shapes, world_size)
            reach = np.maximum(reach, np.where(cones, leave, -np.inf))
        far[low] = np.maximum(
            reach, _far_in_cone(points[low], shape[low], axis[low], cos_half[low], shapes)
        )
    return near, far, unit


def _far_in_cone(points, shape, axis, cos_half, shapes: ShapeTable) -> np.ndarray:
    """The farthest polygon vertex or circle point lying in the cone (``-inf`` if none);
    walls reach without end."""
    far = np.full(len(points), -np.inf)
    kind = shapes.kind[shape]
    rows = np.flatnonzero(kind == POLYGON)
    if len(rows):
        offset = shapes.vertices[shape[rows]] - points[rows, None, :]
        seen = in_cone(offset, axis[rows, None], cos_half[rows, None])
        length = np.hypot(offset[..., 0], offset[..., 1])
        far[rows] = np.max(np.where(seen, length, -np.inf), axis=1)
    rows = np.flatnonzero(kind == CIRCLE)
    if len(rows):
        j = shape[rows]
        offset = shapes.centre[j] - points[rows]
        length = np.hypot(offset[:, 0], offset[:, 1])
        safe = np.where(length > 0, length, 1.0)
        tip = offset * ((length + shapes.radius[j]) / safe)[:, None]
        far[rows] = np.where(
            in_cone(tip, axis[rows], cos_half[rows]), length + shapes.radius[j], -np.inf
        )
    far[kind == WALL] = np.inf
    return far


def reference_read(
    bank: SensorBank,
    body_position: np.ndarray,
    body_angle: np.ndarray,
    rows: Sequence[int] | np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Readings of the sensors ``rows`` of ``bank`` (default all): ``(values, directions)``,
    directions body frame, read at the bodies' poses against every shape of ``bank.shapes``.

    Args:
        bank: the sensors (only its per-sensor arrays, shape table and world size are used).
        body_position: ``(B, 2)`` world-frame centres of the moving bodies.
        body_angle: ``(B,)`` headings, radians.
        rows: which sensors.
    """
    rows = np.arange(bank.count) if rows is None else np.asarray(rows, dtype=np.intp)
    values = np.empty(len(rows))
    directions = np.zeros((len(rows), 2))
    for out, i in enumerate(rows):
        values[out], directions[out] = _read_one(bank, int(i), body_position, body_angle)
    return values, directions


def _read_one(
    bank: SensorBank, i: int, body_position: np.ndarray, body_angle: np.ndarray
) -> tuple[float, np.ndarray]:
    shapes, world_size = bank.shapes, bank.world_size
    body = bank.body[i]
    angle = body_angle[body]
    c, s = np.cos(angle), np.sin(angle)
    lx, ly = bank.local_position[i]
    position = body_position[body] + np.array([c * lx - s * ly, s * lx + c * ly])
    axis = angle + bank.orientation[i]
    rmin, rmax = bank.range_min[i], bank.range_max[i]
    match = shapes.match(bank.channel_keys[bank.channel[i]])
    width, height = world_size
    edge = np.array([0.0, width, 0.0, height])[np.maximum(shapes.wall, 0)]
    along = np.where(shapes.wall < 2, position[0], position[1])
    near_wall = (shapes.kind != WALL) | (np.abs(along - edge) <= rmax)
    shape = np.flatnonzero((match > 0) & (shapes.body != body) & near_wall)
    empty = (float(bank.empty_value[i]), np.zeros(2))
    if not len(shape):
        return empty
    count = len(shape)
    near, far, unit = sector_nearest(
        np.repeat(position[None, :], count, axis=0),
        shape,
        np.full(count, axis),
        np.full(count, bank.half_angle[i]),
        np.full(count, rmin),
        shapes,
        world_size,
    )
    sensed = (near <= rmax) & (far >= rmin)
    if not sensed.any():
        return empty
    shape, unit, distance = shape[sensed], unit[sensed], np.maximum(near[sensed], rmin)
    along = unit[:, 0] * np.cos(axis) + unit[:, 1] * np.sin(axis)
    across = -unit[:, 0] * np.sin(axis) + unit[:, 1] * np.cos(axis)
    bearing = np.abs(np.arctan2(across, along))
    t = (distance - rmin) / (rmax - rmin)
    scale = bank.scale_min[i] + (bank.scale_max[i] - bank.scale_min[i]) * t
    off_axis = 1.0 - bank.falloff[i] * np.minimum(bearing / bank.half_angle[i], 1.0)
    inverse = 1.0 / np.maximum(distance, PROXIMITY_UNIT)
    kind = bank.kind[i]
    if kind == DISTANCE:
        reading, weight = scale * distance, inverse
    else:
        other = inverse if kind == PROXIMITY else match[shape]
        reading = scale * off_axis * other
        weight = np.abs(reading)
    heading = axis - bank.orientation[i]
    ch, sh = np.cos(heading), np.sin(heading)
    body_unit = np.stack(
        (unit[:, 0] * ch + unit[:, 1] * sh, -unit[:, 0] * sh + unit[:, 1] * ch), axis=1
    )
    if not bank.average[i]:  # the smallest distance, ties to the lowest shape row
        k = int(np.flatnonzero(distance == distance.min())[0])
        return float(reading[k]), body_unit[k]
    # the mean in shape-row order (shape is ascending), each sum from first to last
    zero = np.zeros(len(shape), dtype=np.intp)
    total = float(np.bincount(zero, weights=reading)[0])
    summed = np.array([np.bincount(zero, weights=weight * body_unit[:, k])[0] for k in range(2)])
    norm = np.hypot(summed[0], summed[1])
    return total / len(shape), (summed / norm if norm > 0 else np.zeros(2))
