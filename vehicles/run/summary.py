"""How a run went, in one type for every caller: the command line's line, a trace's and a
replay's outcome, the result card, the campaign's table and par, the sweep's row.

Two counts of touching, with two names:

- ``collisions``: how many times the counted vehicles began touching something solid (a wall,
  an obstacle, a prop, another vehicle): the goal's vehicles when the level has a goal, every
  vehicle otherwise. This is what a goal limits and what a puzzle scores.
- ``contacts``: every contact begun between two solid shapes, whoever they belong to.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any, Literal

from vehicles.level.constraints import count
from vehicles.level.solution import parts_of
from vehicles.world.world import World

#: ``none``: the level has no goal; ``running``: the goal was not decided in the steps run.
GoalState = Literal["met", "failed", "running", "none"]
Measure = Literal["time", "parts", "collisions"]
#: The measures a puzzle scores; lower is better for each.
MEASURES: tuple[Measure, ...] = ("time", "parts", "collisions")

_VERDICTS = {
    "met": "goal met",
    "failed": "goal failed",
    "running": "goal not met",
    "none": "no goal",
}


@dataclass(frozen=True)
class Summary:
    """One run, summed up. Times are seconds of simulated time.

    Attributes:
        goal: the goal's state when the run stopped.
        reason: why it was decided (``reached light``, ``the time limit ... passed``), or ``""``.
        steps: motion steps run.
        time: simulated seconds run.
        decided_at: when the goal was met or failed; None while undecided (or without a goal).
        parts: nodes plus connections of the network the player wires (None when the level
            names no blueprint to wire).
        collisions: the counted vehicles' collisions with solids (module docstring).
        contacts: every contact begun between two solid shapes.
    """

    goal: GoalState
    reason: str
    steps: int
    time: float
    decided_at: float | None = None
    parts: int | None = None
    collisions: int = 0
    contacts: int = 0

    @property
    def met(self) -> bool:
        return self.goal == "met"

    @property
    def decided(self) -> bool:
        return self.goal in ("met", "failed")

    @property
    def time_to_goal(self) -> float | None:
        """Seconds until the goal was met; None unless it was."""
        return self.decided_at if self.met else None

    @property
    def decision_time(self) -> float:
        """Seconds to the goal's decision, or the whole run when it was not decided: a
        puzzle's time measure."""
        return self.decided_at if self.decided_at is not None else self.time

    def measure(self, name: Measure) -> float:
        """A puzzle's measure (``time``, ``parts``, ``collisions``) of this run."""
        if name == "time":
            return self.decision_time
        value = getattr(self, name)
        return float(value if value is not None else 0)

    def line(self) -> str:
        """The command line's one line: ``goal met (reached light): 245 steps, ...``."""
        reason = f" ({self.reason})" if self.reason else ""
        parts = "" if self.parts is None else f", {count(self.parts, 'part')}"
        return (
            f"{_VERDICTS[self.goal]}{reason}: {count(self.steps, 'step')},"
            f" {self.time:.2f} s simulated{parts}, {count(self.collisions, 'collision')},"
            f" {count(self.contacts, 'contact')}"
        )

    def as_dict(self) -> dict[str, Any]:
        """Plain data for a trace's or a replay's ``outcome`` (JSON-safe)."""
        data = asdict(self)
        data["time_to_goal"] = self.time_to_goal
        return data

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Summary | None:
        """A summary from :meth:`as_dict`'s data (or an older file's subset of it); None when
        the data is not one."""
        goal = data.get("goal")
        if goal not in _VERDICTS:
            return None
        try:
            return cls(
                goal=goal,
                reason=str(data.get("reason", "")),
                steps=int(data.get("steps", 0)),
                time=float(data.get("time", 0.0)),
                decided_at=_number_or_none(data.get("decided_at")),
                parts=None if data.get("parts") is None else int(data["parts"]),
                collisions=int(data.get("collisions", 0)),
                contacts=int(data.get("contacts", 0)),
            )
        except (TypeError, ValueError):
            return None


def summarise(world: World) -> Summary:
    """How ``world``'s run stands now (its parts: :func:`vehicles.level.solution.parts_of`)."""
    parts = parts_of(world)
    status = world.goal_status
    time = world.time if math.isfinite(world.time) else 0.0
    if status is None:
        return Summary(
            "none",
            "",
            world.step_count,
            time,
            None,
            parts,
            world.vehicle_collisions,
            world.collisions.total,
        )
    return Summary(
        goal=status.state,
        reason=status.reason,
        steps=world.step_count,
        time=time,
        decided_at=status.time,
        parts=parts,
        collisions=status.collisions,
        contacts=world.collisions.total,
    )


def _number_or_none(value: object) -> float | None:
    if value is None:
        return None
    if not isinstance(value, int | float | str):
        raise TypeError(f"not a number: {value!r}")
    return float(value)
