"""The neighbour search's grids, built each sensor read by one cached kernel,
:data:`build_grids`, which the read (:mod:`vehicles.sensing.kernels`, whose module docstring
says how the grids are sized and searched) calls by the address of its machine code
(:func:`vehicles.jit.by_address`), so that it is compiled once, not again inside the read.

The kernel reads the columns of the read's tables, which :mod:`vehicles.sensing.kernels`
defines; numba's cache watches only this file, so the kernel is built as a closure over those
columns' values (:data:`COLUMNS`), which key its cache entries: renumbering a column there
compiles it again instead of loading a stale one.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from vehicles.jit import Address, kernel
from vehicles.sensing.kernels import (
    GRID_BOX,
    GRIDS_TYPES,
    INVERSE_CELL,
    RANGE_MAX,
    SHAPE_BODY,
    SHAPE_KIND,
)
from vehicles.sensing.shapes import WALL

#: The columns :data:`build_grids` reads, as numbers (its cache key).
COLUMNS = (GRID_BOX, INVERSE_CELL, RANGE_MAX, SHAPE_BODY, SHAPE_KIND, WALL)


def _grids_kernel(layout: tuple[int, ...]) -> Callable[..., Any]:
    """The grids' kernel, keyed in numba's cache by ``layout``, the columns' numbers (see the
    module docstring)."""

    def build_grids(
        params: np.ndarray,
        order: np.ndarray,
        channel_start: np.ndarray,
        centre: np.ndarray,
        radius: np.ndarray,
        shape_ints: np.ndarray,
        match: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Every channel's two grids (fixed shapes, moving shapes) and its walls, in one set
        of arrays, so the search never copies an array variable (in compiled code each copy
        costs a reference count, more than the arithmetic of a cell). A grid sorts its shape
        rows into square cells by their centres (counting sort; rows stay in order within a
        cell).

        Args:
            params: ``(S, SENSOR_FLOATS)``; order, channel_start: as in
                :func:`~vehicles.sensing.kernels.read_sensors`.
            centre: ``(N, 2)`` shape centres, world frame; radius: ``(N,)`` bounding radii.
            shape_ints: ``(N, SHAPE_INTS)``; match: ``(C, N)``.

        Returns:
            ``(grid_box, grid_size, cell_base, cell_start, items, wall_start, walls)``: grid
            ``g`` (``2 c`` is channel ``c``'s fixed grid, ``2 c + 1`` its moving one) has the
            box ``grid_box[g]`` = ``(x0, y0, x1, y1, cell width, largest radius, 1 / cell
            width)`` (zeros for an empty grid) and the size ``grid_size[g]`` = ``(columns,
            rows)``, and its cells, numbered row by row, start at ``cell_start[cell_base[g]]``
            (the rows of a cell are ``items[cell_start[q]:cell_start[q + 1]]``); channel
            ``c``'s walls are ``walls[wall_start[c]:wall_start[c + 1]]``.
        """
        key = layout  # noqa: F841  (the closure's value keys numba's cache)
        channels = len(channel_start) - 1
        count = centre.shape[0]
        grids = 2 * channels
        rows = np.zeros(
            (3 * channels, count), dtype=np.int64
        )  # each channel's fixed, moving, walls
        held = np.zeros(3 * channels, dtype=np.int64)
        grid_box = np.zeros((grids, GRID_BOX))
        grid_size = np.zeros((grids, 2), dtype=np.int64)  # (columns, rows); 1 x 1 when empty
        cell_base = np.zeros(grids, dtype=np.int64)
        wall_start = np.zeros(channels + 1, dtype=np.int64)
        cells = 0  # every grid's cell starts, and one end each
        for ch in range(channels):
            first, last = channel_start[ch], channel_start[ch + 1]
            reach = np.inf  # the shortest range in the channel
            for k in range(first, last):
                reach = min(reach, params[order[k], RANGE_MAX])
            for j in range(count if first < last else 0):
                if not match[ch, j] > 0:
                    continue
                if shape_ints[j, SHAPE_KIND] == WALL:
                    group = 2
                elif math.isfinite(centre[j, 0]) and math.isfinite(centre[j, 1]):
                    group = 1 if shape_ints[j, SHAPE_BODY] >= 0 else 0
                else:
                    continue  # a shape nowhere is never seen
                rows[3 * ch + group, held[3 * ch + group]] = j
                held[3 * ch + group] += 1
            for group in range(2):
                g, m = 2 * ch + group, held[3 * ch + group]
                cell_base[g] = cells
                if m == 0:
                    grid_size[g, 0], grid_size[g, 1] = 1, 1
                    cells += 2  # one empty cell
                    continue
                x0, y0 = np.inf, np.inf
                x1, y1 = -np.inf, -np.inf
                largest = 0.0
                for k in range(m):
                    j = rows[3 * ch + group, k]
                    x, y = centre[j, 0], centre[j, 1]
                    x0, x1 = min(x0, x), max(x1, x)
                    y0, y1 = min(y0, y), max(y1, y)
                    largest = max(largest, radius[j])
                width, height = x1 - x0, y1 - y0
                cell = max(reach + largest, math.sqrt(width * height / m), width / m, height / m)
                grid_size[g, 0] = int(width / cell) + 1
                grid_size[g, 1] = int(height / cell) + 1
                grid_box[g, 0], grid_box[g, 1], grid_box[g, 2], grid_box[g, 3] = x0, y0, x1, y1
                grid_box[g, 4], grid_box[g, 5] = cell, largest
                grid_box[g, INVERSE_CELL] = 1.0 / cell
                cells += grid_size[g, 0] * grid_size[g, 1] + 1
            wall_start[ch + 1] = wall_start[ch] + held[3 * ch + 2]
        cell_start = np.zeros(cells, dtype=np.int64)
        gridded = 0  # shapes in the grids
        for g in range(grids):
            gridded += held[3 * (g // 2) + g % 2]
        items = np.zeros(gridded, dtype=np.int64)
        walls = np.zeros(wall_start[channels], dtype=np.int64)
        where = np.zeros(count, dtype=np.int64)
        placed = 0  # items so far
        for ch in range(channels):
            for group in range(2):
                g = 2 * ch + group
                m, base = held[3 * ch + group], cell_base[g]
                columns, lines = grid_size[g, 0], grid_size[g, 1]
                x0, y0, cell = grid_box[g, 0], grid_box[g, 1], grid_box[g, 4]
                for k in range(m):  # counting sort: the cells' sizes, then where each starts
                    j = rows[3 * ch + group, k]
                    cx = min(int((centre[j, 0] - x0) / cell), columns - 1)
                    cy = min(int((centre[j, 1] - y0) / cell), lines - 1)
                    where[k] = cy * columns + cx
                    cell_start[base + where[k] + 1] += 1
                cell_start[base] = placed
                for c in range(columns * lines):
                    cell_start[base + c + 1] += cell_start[base + c]
                for k in range(m):  # the rows in order, each after those already in its cell
                    q = cell_start[base + where[k]]
                    items[q] = rows[3 * ch + group, k]
                    cell_start[base + where[k]] = q + 1
                for c in range(columns * lines, 0, -1):  # back to where each cell starts
                    cell_start[base + c] = cell_start[base + c - 1]
                cell_start[base] = placed
                placed += m
            for k in range(held[3 * ch + 2]):
                walls[wall_start[ch] + k] = rows[3 * ch + 2, k]
        return grid_box, grid_size, cell_base, cell_start, items, wall_start, walls

    return kernel(build_grids)


build_grids = _grids_kernel(COLUMNS)
GRIDS_AT = Address(build_grids, GRIDS_TYPES)
