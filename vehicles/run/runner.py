"""Running a world headless until its goal is decided or a number of steps has passed."""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import TextIO

from vehicles.world.world import World

DEFAULT_STEPS = 3000  # motion steps for a level without a goal time limit
PROGRESS_MIN_STEPS = 500  # runs shorter than this show no progress bar
PROGRESS_WIDTH = 30  # characters in the progress bar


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
    replace the world."""
    bar = (
        _Progress(progress, steps) if progress is not None and steps >= PROGRESS_MIN_STEPS else None
    )
    for _ in range(steps):
        if before_step is not None:
            before_step()
        world.step()
        if after_step is not None:
            after_step()
        if bar is not None:
            bar.update(world.step_count)
        status = world.goal_status
        if status is not None and status.state != "running":
            break
    if bar is not None:
        bar.close()
    status = world.goal_status
    return Outcome(
        goal="none" if status is None else status.state,
        reason="" if status is None else status.reason,
        steps=world.step_count,
        time=world.time,
        collisions=world.collisions.total,
    )


class _Progress:
    """A one-line progress bar, redrawn at most once per percent."""

    def __init__(self, stream: TextIO, total: int) -> None:
        self.stream = stream
        self.total = total
        self.shown = -1

    def update(self, done: int) -> None:
        percent = done * 100 // self.total
        if percent == self.shown:
            return
        self.shown = percent
        filled = PROGRESS_WIDTH * done // self.total
        bar = "#" * filled + "-" * (PROGRESS_WIDTH - filled)
        self.stream.write(f"\r[{bar}] {percent:3d}% step {done}/{self.total}")
        self.stream.flush()

    def close(self) -> None:
        self.stream.write("\r" + " " * (PROGRESS_WIDTH + 30) + "\r")
        self.stream.flush()


def stderr_if_tty() -> TextIO | None:
    return sys.stderr if sys.stderr.isatty() else None


def _count(number: int, noun: str) -> str:
    """``1 step``, ``2 steps``."""
    return f"{number} {noun}{'' if number == 1 else 's'}"
