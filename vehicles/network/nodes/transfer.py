"""The transfer function node (paper 2.3, Figure 1).

The sum of the inputs is mapped through a piecewise-linear function through user-given points
``[[x0, y0], [x1, y1], ...]`` with x never decreasing, and clamped at the ends: below x0 the
output is y0, above the last x the last y. One point gives a constant (a motor kept running);
the points may rise, fall or turn (monotonic or not). Two neighbouring points may share an x: a
vertical step, a threshold (paper 2.3), whose first y is the value just left of it and whose
second y the value at and right of it; at most two points share an x. The output's direction
is the input's.
"""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import Field, field_validator

from vehicles.network.registry import NodeContext, NodeType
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


def transfer(xs: np.ndarray, ys: np.ndarray, values: np.ndarray) -> np.ndarray:
    """The piecewise-linear function through ``(xs, ys)`` (x never decreasing, steps allowed)
    at each of ``values``, clamped at the ends; at a step, the value right of it."""
    right = np.searchsorted(xs, values, side="right")  # points at or left of each value
    k = np.clip(right - 1, 0, len(xs) - 1)
    after = np.minimum(k + 1, len(xs) - 1)
    span = xs[after] - xs[k]
    fraction = np.divide(values - xs[k], span, out=np.zeros_like(values), where=span > 0)
    out = ys[k] + (ys[after] - ys[k]) * np.clip(fraction, 0.0, 1.0)
    return np.where(right == 0, ys[0], out)


class TransferFunction(NodeType):
    name = "transfer"
    description = "Maps the sum of its inputs through a piecewise-linear function of points."
    Params = TransferParams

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

    def pulse(self, prepared, values, directions, state):
        xs, ys = prepared
        out = transfer(xs, ys, values[:, 0])
        return out[:, None], directions[:, :1, :]
