"""The nearest point of each shape inside a sensor's sector, for many (sensor, shape) pairs.

A sensor's *sector* is the set of points whose distance from the sensor lies within its linear
range ``[minimum, maximum]`` and whose bearing from its axis is at most its half-angle. What a
sensor reads of an object comes from the nearest point of the object that lies inside the
sector; an object wholly outside the sector is not seen.

How it is found, for a convex shape ``K`` (circle, convex polygon, or the half plane beyond a
border wall) and a cone ``C`` (the sector without its range limits), both closed:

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
``max(near, minimum)``, in the direction of the point found. Written by hand for the same reason
as :mod:`vehicles.sensing.geometry`: batched over every pair at once.
"""

from __future__ import annotations

import numpy as np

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
