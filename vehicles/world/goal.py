"""A level's goal: which vehicles must reach which region, in what time, how cleanly."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from vehicles.level.schema import GoalSpec
from vehicles.sensing.geometry import nearest_on_circles, nearest_on_polygons
from vehicles.sensing.shapes import CIRCLE, ShapeTable
from vehicles.world.collisions import CollisionEvent

GoalState = Literal["running", "met", "failed"]
#: Relative (and absolute, world units) widening of a region's bounding circle within which a
#: vehicle is tested against the region itself: far more than rounding of its vertices.
NEAR_SLACK = 1e-6
FEW_VEHICLES = 8  # up to this many counted vehicles, the nearness test is plain Python


@dataclass(frozen=True)
class GoalStatus:
    """Where a goal stands: running, met or failed and why.

    ``time`` is the simulated time (seconds) at which it was decided (None while running) and
    ``collisions`` how many times the counted vehicles have begun touching a solid so far.
    """

    state: GoalState
    reason: str = ""
    reached: tuple[str, ...] = ()
    time: float | None = None
    collisions: int = 0


class GoalMonitor:
    """Follows a goal step by step. A vehicle that has reached the region stays counted.

    Args:
        spec: the goal.
        vehicles: ``(name, body index)`` of every counted vehicle.
        region_row: the region's row in the shape table.
    """

    def __init__(
        self, spec: GoalSpec, vehicles: Sequence[tuple[str, int]], region_row: int
    ) -> None:
        self.spec = spec
        self.names = [n for n, _ in vehicles]
        self._counted = set(self.names)
        self.bodies = np.array([b for _, b in vehicles], dtype=np.intp)
        self._body_list = [int(b) for _, b in vehicles]
        self.region_row = region_row
        self.reached = np.zeros(len(vehicles), dtype=bool)
        self.collisions = 0  # counted vehicles' collisions with solids so far
        self.status = GoalStatus("running")

    def carry_over(self, previous: GoalMonitor) -> None:
        """Keep what an earlier monitor of the same goal saw: its outcome, and which of the
        vehicles still counted had reached the region (objects were added or removed)."""
        before = dict(zip(previous.names, previous.reached, strict=True))
        self.reached = np.array([before.get(n, False) for n in self.names], dtype=bool)
        self.status = previous.status

    def update(
        self,
        shapes: ShapeTable,
        body_position: np.ndarray,
        time: float,
        collisions: Sequence[CollisionEvent],
        solid: set[str],
    ) -> GoalStatus:
        if self.status.state != "running":
            return self.status
        spec = self.spec
        allowed = 0 if not spec.allow_collisions else spec.max_collisions
        for event in collisions:
            mine = counted_side(event, self._counted, solid)
            if mine is None:
                continue
            self.collisions += 1
            if allowed is not None and self.collisions > allowed:
                other = event.b if mine == event.a else event.a
                limit = "" if allowed == 0 else f" (collision {self.collisions}, {allowed} allowed)"
                self.status = self._decided("failed", f"{mine} collided with {other}{limit}", time)
                return self.status
        if self._near(shapes, body_position):
            self.reached |= self.distances(shapes, body_position) <= 0.0
        done = self.reached.all() if spec.require == "all" else self.reached.any()
        if done:
            self.status = self._decided("met", f"reached {spec.region}", time)
        elif spec.time_limit is not None and time >= spec.time_limit - 1e-9:
            missing = [n for n, r in zip(self.names, self.reached, strict=True) if not r]
            self.status = self._decided(
                "failed",
                f"the time limit of {spec.time_limit:g} s passed and {', '.join(missing)}"
                f" did not reach {spec.region}",
                time,
            )
        elif self.collisions != self.status.collisions:
            self.status = GoalStatus("running", collisions=self.collisions)
        return self.status

    def _near(self, shapes: ShapeTable, body_position: np.ndarray) -> bool:
        """Whether some counted vehicle's centre may be in the region: it lies within the
        region's bounding circle, widened by :data:`NEAR_SLACK` (one outside it is surely
        outside the region, so the exact test of :meth:`distances`, which costs a hundred
        times more for a polygon, is left out)."""
        j = self.region_row
        bound = float(shapes.radius[j]) * (1.0 + NEAR_SLACK) + NEAR_SLACK
        if len(self.bodies) > FEW_VEHICLES:
            offset = body_position[self.bodies] - shapes.centre[j]
            return bool((np.einsum("ij,ij->i", offset, offset) <= bound * bound).any())
        cx, cy = float(shapes.centre[j, 0]), float(shapes.centre[j, 1])
        for b in self._body_list:
            dx, dy = float(body_position[b, 0]) - cx, float(body_position[b, 1]) - cy
            if not dx * dx + dy * dy > bound * bound:  # NaN positions are tested in full
                return True
        return False

    def distances(self, shapes: ShapeTable, body_position: np.ndarray) -> np.ndarray:
        """Distance from each counted vehicle's centre to the region, world units; 0 or less
        inside it.

        Args:
            shapes: the world's shape table (the region's current pose).
            body_position: ``(B, 2)`` world-frame positions of the moving bodies.
        """
        points = body_position[self.bodies]
        j = self.region_row
        count = len(points)
        if shapes.kind[j] == CIRCLE:
            distance, _ = nearest_on_circles(
                points,
                np.repeat(shapes.centre[j : j + 1], count, 0),
                np.full(count, shapes.radius[j]),
            )
        else:
            distance, _ = nearest_on_polygons(
                points, np.repeat(shapes.vertices[j : j + 1], count, 0)
            )
        return distance

    def _decided(self, state: GoalState, reason: str, time: float) -> GoalStatus:
        return GoalStatus(state, reason, self._reached(), time, self.collisions)

    def _reached(self) -> tuple[str, ...]:
        return tuple(n for n, r in zip(self.names, self.reached, strict=True) if r)


def counted_side(event: CollisionEvent, counted: set[str], solid: set[str]) -> str | None:
    """The counted vehicle of a collision with a solid, or None when it involves none."""
    for mine, other in ((event.a, event.b), (event.b, event.a)):
        if mine in counted and other in solid:
            return mine
    return None
