"""Running a world headless until its goal is decided or a number of steps has passed."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TextIO

from vehicles.run.progressbar import progress_bar, stderr_if_tty
from vehicles.world.world import World

DEFAULT_STEPS = 3000  # motion steps for a level without a goal time limit


@dataclass(frozen=True)
class Outcome:
    """How a run ended: the goal's state (``none`` without a goal) and the run's figures."""

    goal: str
    reason: str
    steps: int
    time: float
    collisions: int

    def line(self) -> str:
        goal = {
            "met": "goal met",
            "failed": "goal failed",
            "running": "goal not met",
            "none": "no goal",
        }[self.goal]
        reason = f" ({self.reason})" if self.reason else ""
        return (
            f"{goal}{reason}: {_count(self.steps, 'step')}, {self.time:.2f} s simulated,"
            f" {_count(self.collisions, 'collision')}"
        )

    def as_dict(self) -> dict[str, object]:
        return {
            "goal": self.goal,
            "reason": self.reason,
            "steps": self.steps,
            "time": self.time,
            "collisions": self.collisions,
        }


def steps_for(world: World, steps: int | None) -> int:
    """The steps to run: as asked, else the goal's time limit, else :data:`DEFAULT_STEPS`."""
    if steps is not None:
        return steps
    goal = world.level.goal
    if goal is not None and goal.time_limit is not None:
        return math.ceil(goal.time_limit / world.spec.time_step - 1e-9)
    return DEFAULT_STEPS


def run(
    world: World,
    steps: int,
    after_step: Callable[[], None] | None = None,
    progress: TextIO | None = None,
    before_step: Callable[[], None] | None = None,
) -> Outcome:
    """Step the world until the goal is met or failed, or ``steps`` steps have run.

    ``before_step`` runs before each step (a script applying its commands); it may not
    replace the world.

    Args:
        world: the world to step.
        steps: motion steps at most.
        after_step: called after every step (a trace recorder).
        progress: where to draw a progress bar (a terminal), or None.
    """
    with progress_bar(steps, "run", progress) as advance:
        for _ in range(steps):
            if before_step is not None:
                before_step()
            world.step()
            if after_step is not None:
                after_step()
            advance(1)
            status = world.goal_status
            if status is not None and status.state != "running":
                break
    status = world.goal_status
    return Outcome(
        goal="none" if status is None else status.state,
        reason="" if status is None else status.reason,
        steps=world.step_count,
        time=world.time,
        collisions=world.collisions.total,
    )


def _count(number: int, noun: str) -> str:
    """``1 step``, ``2 steps``."""
    return f"{number} {noun}{'' if number == 1 else 's'}"


__all__ = ["DEFAULT_STEPS", "Outcome", "run", "stderr_if_tty", "steps_for"]
