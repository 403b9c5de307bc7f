"""Nearest points on shapes, for many (point, shape) pairs at once.

Written by hand because the queries are batched over tens of thousands of pairs per step:
pymunk answers one point at a time (``Space.point_query``), through Python objects, which costs
more than the whole physics step at a thousand vehicles.

Shapes are circles (centre, radius), convex polygons (world-frame vertices counter-clockwise,
padded to a common count by repeating the last vertex) and the world's four border walls (half
planes). All coordinates are world frame, world units.
"""

from __future__ import annotations

import numpy as np


def nearest_on_circles(
    points: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Distance from each point to its circle's edge (0 inside) and the nearest point."""
    offset = points - centres
    length = np.hypot(offset[:, 0], offset[:, 1])
    distance = np.maximum(length - radii, 0.0)
    safe = np.where(length > 0, length, 1.0)
    nearest = centres + offset * (radii / safe)[:, None]
    inside = distance <= 0.0
    nearest[inside] = points[inside]
    return distance, nearest


def nearest_on_polygons(points: np.ndarray, vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distance from each point to its convex polygon (0 inside) and the nearest point.

    Args:
        points: ``(P, 2)``.
        vertices: ``(P, K, 2)``, counter-clockwise, padded by repeating the last vertex.
    """
    a = vertices
    b = np.roll(vertices, -1, axis=1)
    edge = b - a
    rel = points[:, None, :] - a
    length2 = np.einsum("pkc,pkc->pk", edge, edge)
    t = np.einsum("pkc,pkc->pk", rel, edge) / np.where(length2 > 0, length2, 1.0)
    t = np.clip(t, 0.0, 1.0)
    foot = a + edge * t[:, :, None]
    gap = points[:, None, :] - foot
    dist2 = np.einsum("pkc,pkc->pk", gap, gap)
    best = np.argmin(dist2, axis=1)
    rows = np.arange(len(points))
    nearest = foot[rows, best]
    distance = np.sqrt(dist2[rows, best])
    cross = edge[:, :, 0] * rel[:, :, 1] - edge[:, :, 1] * rel[:, :, 0]
    degenerate = length2 <= 0
    inside = np.all((cross >= 0) | degenerate, axis=1)
    distance[inside] = 0.0
    nearest[inside] = points[inside]
    return distance, nearest


def nearest_on_walls(
    points: np.ndarray, wall: np.ndarray, size: tuple[float, float]
) -> tuple[np.ndarray, np.ndarray]:
    """Distance from each point to one of the border walls and the nearest point on it.

    Args:
        wall: ``(P,)`` wall numbers: 0 left (x = 0), 1 right (x = width), 2 bottom (y = 0),
            3 top (y = height).
        size: the world's width and height.
    """
    width, height = size
    x, y = points[:, 0], points[:, 1]
    distance = np.choose(wall, [x, width - x, y, height - y])
    nearest = points.copy()
    nearest[:, 0] = np.choose(wall, [np.zeros_like(x), np.full_like(x, width), x, x])
    nearest[:, 1] = np.choose(wall, [y, y, np.zeros_like(y), np.full_like(y, height)])
    return np.maximum(distance, 0.0), nearest
