"""The transfer function node (paper 2.3, Figure 1).

The sum of the inputs is mapped through a piecewise-linear function through user-given points
``[[x0, y0], [x1, y1], ...]`` with x never decreasing, and clamped at the ends: below x0 the
output is y0, above the last x the last y. One point gives a constant (a motor kept running);
the points may rise, fall or turn (monotonic or not). Two neighbouring points may share an x: a
vertical step, a threshold (paper 2.3), whose first y is the value just left of it and whose
second y the value at and right of it; at most two points share an x. The output's direction
is the input's. The law is the kernel :func:`transfer_kernel`.
"""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import Field, field_validator

from vehicles.jit import inlined
from vehicles.network.registry import PULSE, NodeContext, NodeType
from vehicles.schema_types import Spec, Vec2

MAX_POINTS = 64  # points in one transfer function


class TransferParams(Spec):
    points: Annotated[tuple[Vec2, ...], Field(min_length=1, max_length=MAX_POINTS)] = (
        (0.0, 0.0),
        (1.0, 1.0),
    )

    @field_validator("points")
    @classmethod
    def _increasing(cls, points: tuple[tuple[float, float], ...]) -> tuple:
        for i in range(1, len(points)):
            if points[i][0] < points[i - 1][0]:
                raise ValueError(
                    f"x must not decrease from point to point: point {i} has x={points[i][0]:g},"
                    f" below point {i - 1}'s x={points[i - 1][0]:g}"
                )
            if i >= 2 and points[i][0] == points[i - 1][0] == points[i - 2][0]:
                raise ValueError(
                    f"at most two points may share an x (a step): points {i - 2}, {i - 1} and {i}"
                    f" all have x={points[i][0]:g}"
                )
        return points


@inlined
def transfer(points: np.ndarray, n: int, values: np.ndarray, out: np.ndarray) -> None:
    """``out[v, 0]``: the piecewise-linear function through ``n`` points, x values
    ``points[1 : n + 1]`` (never decreasing, steps allowed) and y values ``points[n + 1 : 2n +
    1]``, at ``values[v, 0]``, clamped at the ends; at a step, the value right of it. The loop
    over the rows is inside: numba counts a reference to every array handed to an inlined
    function, a pair of atomic operations per call that would cost more than the search."""
    for v in range(values.shape[0]):
        value = values[v, 0]
        low, high = 0, n  # binary search: how many x are at or left of the value
        while low < high:
            middle = (low + high) // 2
            if points[1 + middle] <= value:
                low = middle + 1
            else:
                high = middle
        right = low
        if right == 0:
            out[v, 0] = points[1 + n]
            continue
        k = min(max(right - 1, 0), n - 1)
        after = min(k + 1, n - 1)
        span = points[1 + after] - points[1 + k]
        fraction = (value - points[1 + k]) / span if span > 0 else 0.0
        y_k = points[1 + n + k]
        out[v, 0] = y_k + (points[1 + n + after] - y_k) * min(max(fraction, 0.0), 1.0)


@inlined
def transfer_kernel(p, values, directions, state, draws, out, out_directions, phase):
    """A transfer node for every vehicle (row). ``p``: ``[n, x0..., y0...]``."""
    if not phase & PULSE:
        return
    transfer(p, int(p[0]), values, out)
    for v in range(values.shape[0]):
        out_directions[v, 0, 0] = directions[v, 0, 0]
        out_directions[v, 0, 1] = directions[v, 0, 1]


class TransferFunction(NodeType):
    name = "transfer"
    description = "Maps the sum of its inputs through a piecewise-linear function of points."
    Params = TransferParams
    kernel = staticmethod(transfer_kernel)

    def routes(self, params: TransferParams) -> tuple[tuple[str, str], ...]:
        return (("in", "out"),)

    def route_gain(self, params: TransferParams) -> float:
        rises = np.diff(np.asarray(params.points, dtype=np.float64)[:, 1])
        if (rises >= 0).all() and (rises > 0).any():
            return 1.0
        if (rises <= 0).all() and (rises < 0).any():
            return -1.0
        return 0.0

    def prepare(
        self, params: TransferParams, context: NodeContext
    ) -> tuple[np.ndarray, np.ndarray]:
        points = np.asarray(params.points, dtype=np.float64)
        return points[:, 0].copy(), points[:, 1].copy()

    def pack(self, prepared: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
        xs, ys = prepared
        return np.concatenate(([len(xs)], xs, ys)).astype(np.float64)
