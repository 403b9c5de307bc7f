"""The transfer function node (paper 2.3, Figure 1).

The sum of the inputs is mapped through a piecewise-linear function through user-given points
``[[x0, y0], [x1, y1], ...]`` with strictly increasing x, and clamped at the ends: below x0 the
output is y0, above the last x the last y. One point gives a constant (a motor kept running);
the points may rise, fall or turn (monotonic or not), and may jump steeply to make thresholds.
The output's direction is the input's.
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
            if points[i][0] <= points[i - 1][0]:
                raise ValueError(
                    f"x must increase from point to point: point {i} has x={points[i][0]:g},"
                    f" not above point {i - 1}'s x={points[i - 1][0]:g}"
                )
        return points


class TransferFunction(NodeType):
    name = "transfer"
    description = "Maps the sum of its inputs through a piecewise-linear function of points."
    Params = TransferParams

    def routes(self, params: TransferParams) -> tuple[tuple[str, str], ...]:
        return (("in", "out"),)

    def prepare(
        self, params: TransferParams, context: NodeContext
    ) -> tuple[np.ndarray, np.ndarray]:
        points = np.asarray(params.points, dtype=np.float64)
        return points[:, 0].copy(), points[:, 1].copy()

    def pulse(self, prepared, values, directions, state):
        xs, ys = prepared
        out = np.interp(values[:, 0], xs, ys)
        return out[:, None], directions[:, :1, :]
