"""The table of every sensable shape in a world, as arrays, kept in step with the bodies.

One row per object: vehicles and props (moving with their bodies), obstacles and goal regions
(fixed), and the four border walls. Rows hold the shape kind, world-frame geometry, the body the
shape belongs to (``-1`` for fixed ones), whether it is solid, and its qualities: colour (RGB in
[0, 1]) and tag values (NaN where an object lacks a tag).

Each step the moving rows follow their bodies in one compiled kernel (:func:`follow`); the
cosines and sines of the polygons' headings are numpy's (``np.cos``, ``np.sin``), computed
outside it, since the C library's need not match them bit for bit.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from vehicles.jit import kernel
from vehicles.level.schema import QualityFilter, ShapeSpec
from vehicles.schema_types import colour_rgb

CIRCLE, POLYGON, WALL = 0, 1, 2
COLOUR_SPAN = float(np.sqrt(3.0))  # RGB distance from black to white
_NONE = np.zeros(0)  # the cosines and sines of no polygons


@kernel
def follow(rows, body, position, heading, polygons, c, s, local, centre, angle, vertices):
    """Move the shapes ``rows`` to their bodies' poses and place the vertices of the polygon
    rows ``polygons`` (whose headings have cosines ``c`` and sines ``s``), in place.

    Args:
        rows: the moving rows.
        body: ``(n,)`` each row's body.
        position: ``(B, 2)`` body positions, world frame.
        heading: ``(B,)`` body headings, radians.
        polygons: the moving polygon rows.
        c: ``(P,)`` cosines of the polygons' headings.
        s: ``(P,)`` sines of them.
        local: ``(n, k, 2)`` body-frame vertices.
        centre: ``(n, 2)`` world-frame centres (written).
        angle: ``(n,)`` world-frame headings, radians (written).
        vertices: ``(n, k, 2)`` world-frame vertices (written).
    """
    for k in range(rows.shape[0]):
        j = rows[k]
        b = body[j]
        centre[j, 0] = position[b, 0]
        centre[j, 1] = position[b, 1]
        angle[j] = heading[b]
    for k in range(polygons.shape[0]):
        j = polygons[k]
        for v in range(local.shape[1]):
            x = local[j, v, 0]
            y = local[j, v, 1]
            vertices[j, v, 0] = centre[j, 0] + c[k] * x - s[k] * y
            vertices[j, v, 1] = centre[j, 1] + s[k] * x + c[k] * y


@dataclass(frozen=True)
class ShapeEntry:
    """How one object appears to sensors; ``body`` is -1 for a fixed object."""

    name: str
    shape: ShapeSpec | None  # None for a wall
    body: int
    solid: bool
    colour: str
    tags: dict[str, float]
    position: tuple[float, float] = (0.0, 0.0)
    heading_rad: float = 0.0
    wall: int = -1


class ShapeTable:
    """Arrays describing every sensable shape (see the module docstring)."""

    def __init__(self, entries: Sequence[ShapeEntry]) -> None:
        n = len(entries)
        k = max([len(e.shape.vertices()) for e in entries if e.shape is not None] + [1])
        self.names = [e.name for e in entries]
        self.kind = np.empty(n, dtype=np.int8)
        self.body = np.array([e.body for e in entries], dtype=np.intp)
        self.solid = np.array([e.solid for e in entries], dtype=bool)
        self.wall = np.array([e.wall for e in entries], dtype=np.intp)
        self.radius = np.zeros(n)
        self.local_vertices = np.zeros((n, k, 2))
        self.centre = np.zeros((n, 2))
        self.angle = np.zeros(n)
        self.rgb = np.array([colour_rgb(e.colour) for e in entries]).reshape(n, 3)
        self.tag_names = sorted({t for e in entries for t in e.tags})
        self.tags = np.full((n, len(self.tag_names)), np.nan)
        for j, e in enumerate(entries):
            for t, value in e.tags.items():
                self.tags[j, self.tag_names.index(t)] = value
            self.centre[j] = e.position
            self.angle[j] = e.heading_rad
            if e.shape is None:
                self.kind[j] = WALL
            elif e.shape.circle is not None:
                self.kind[j] = CIRCLE
                self.radius[j] = e.shape.circle
            else:
                self.kind[j] = POLYGON
                verts = np.array(e.shape.vertices())
                self.local_vertices[j, : len(verts)] = verts
                self.local_vertices[j, len(verts) :] = verts[-1]
                self.radius[j] = e.shape.bounding_radius()
        self.moving = self.body >= 0
        self.vertices = np.zeros_like(self.local_vertices)
        self._place(np.arange(n))
        self._index_moving()
        #: Counts changes to which shapes there are and to their qualities (not their poses).
        self.revision = 0

    def splice(
        self, keep: np.ndarray, body_map: np.ndarray, added: Sequence[ShapeEntry] = ()
    ) -> None:
        """Change which shapes there are without rebuilding the others: keep the rows
        ``keep``, renumber their bodies through ``body_map`` (old body index to new, -1 stays
        -1) and append the shapes ``added`` (whose ``body`` is already the new index)."""
        extra = ShapeTable(list(added))
        k = max(self.local_vertices.shape[1], extra.local_vertices.shape[1])
        tags = sorted(set(self.tag_names) | set(extra.tag_names))
        body = self.body[keep]
        moving = body >= 0
        body[moving] = body_map[body[moving]]
        self.names = [self.names[i] for i in keep] + extra.names
        for name in ("kind", "solid", "wall", "radius", "centre", "angle", "rgb"):
            setattr(self, name, np.concatenate((getattr(self, name)[keep], getattr(extra, name))))
        self.body = np.concatenate((body, extra.body))
        self.local_vertices = np.concatenate(
            (_widened(self.local_vertices[keep], k), _widened(extra.local_vertices, k))
        )
        self.tags = np.concatenate(
            (
                _tag_columns(self.tags[keep], self.tag_names, tags),
                _tag_columns(extra.tags, extra.tag_names, tags),
            )
        )
        self.tag_names = tags
        self.moving = self.body >= 0
        self.vertices = np.zeros_like(self.local_vertices)
        self._place(np.arange(len(self.names)))
        self._index_moving()
        self.revision += 1

    def _index_moving(self) -> None:
        """The moving rows, and the moving polygon rows and their bodies (for :meth:`update`)."""
        self._moving_rows = np.flatnonzero(self.moving)
        self._moving_polygons = self._moving_rows[self.kind[self._moving_rows] == POLYGON]
        self._polygon_bodies = self.body[self._moving_polygons]

    def update(self, body_position: np.ndarray, body_angle: np.ndarray) -> None:
        """Move the shapes of moving bodies to the bodies' poses (world frame, radians)."""
        polygons = self._moving_polygons
        if len(polygons):
            heading = body_angle[self._polygon_bodies]
            c, s = np.cos(heading), np.sin(heading)
        else:
            c = s = _NONE
        follow(
            self._moving_rows,
            self.body,
            body_position,
            body_angle,
            polygons,
            c,
            s,
            self.local_vertices,
            self.centre,
            self.angle,
            self.vertices,
        )

    def _place(self, rows: np.ndarray) -> None:
        c, s = np.cos(self.angle[rows]), np.sin(self.angle[rows])
        lv = self.local_vertices[rows]
        self.vertices[rows, :, 0] = (
            self.centre[rows, None, 0] + c[:, None] * lv[:, :, 0] - s[:, None] * lv[:, :, 1]
        )
        self.vertices[rows, :, 1] = (
            self.centre[rows, None, 1] + s[:, None] * lv[:, :, 0] + c[:, None] * lv[:, :, 1]
        )

    def match(self, quality: QualityFilter | None, rows: np.ndarray | None = None) -> np.ndarray:
        """How well each shape (or each of ``rows``) matches a filter, 0 to 1.

        ``None`` stands for the distance and proximity sensors' channel: 1 for solid shapes,
        0 for the rest.
        """
        rows = np.arange(len(self.kind)) if rows is None else rows
        if quality is None:
            return self.solid[rows].astype(np.float64)
        if quality.colour is not None:
            target = np.array(colour_rgb(quality.colour))
            difference = np.linalg.norm(self.rgb[rows] - target, axis=1) / COLOUR_SPAN
        else:
            if quality.tag not in self.tag_names:
                return np.zeros(len(rows))
            values = self.tags[rows, self.tag_names.index(quality.tag)]
            difference = np.where(np.isnan(values), np.inf, np.abs(values - quality.value))
        return np.maximum(0.0, 1.0 - difference / quality.tolerance)

    def set_colour(self, body: int, rgb: np.ndarray) -> None:
        self.rgb[self.body == body] = rgb
        self.revision += 1


def _widened(vertices: np.ndarray, k: int) -> np.ndarray:
    """``(n, j, 2)`` padded vertex rows widened to ``k`` by repeating each row's last vertex."""
    n, j, _ = vertices.shape
    if j >= k:
        return vertices
    pad = np.repeat(vertices[:, -1:, :], k - j, axis=1) if j else np.zeros((n, k, 2))
    return np.concatenate((vertices, pad), axis=1)


def _tag_columns(values: np.ndarray, names: Sequence[str], wanted: Sequence[str]) -> np.ndarray:
    """Tag values laid out for the tag names ``wanted`` (NaN where a row lacks one)."""
    out = np.full((len(values), len(wanted)), np.nan)
    for k, name in enumerate(names):
        out[:, wanted.index(name)] = values[:, k]
    return out
