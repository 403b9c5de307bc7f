"""One run of a network on a level, on the run service, to its goal's decision.

:func:`run_network` applies the network by the one rule of :mod:`vehicles.level.solution` and
steps a :class:`~vehicles.run.service.Run` as ``Run.finish`` does, to the goal's decision or
the time limit, so a run that meets the goal is the very run of ``python main.py run LEVEL
--solution FILE``. One thing is added: a run whose whole state has stopped changing
(:mod:`.frozen`) is stopped there, since its verdict, not met, can no longer change.
"""

from __future__ import annotations

from dataclasses import dataclass

from vehicles.audit.frozen import WINDOW, FrozenWatch
from vehicles.level.schema import LevelSpec
from vehicles.level.solution import apply_solution
from vehicles.network.model import Network
from vehicles.run.service import Run, steps_for


@dataclass(frozen=True)
class Outcome:
    """How one run went. Times are seconds of simulated time.

    Attributes:
        met: the goal was met.
        time: when the goal was decided, or when the run stopped.
        parts: nodes plus connections of the network.
        collisions: the counted vehicles' collisions with solids.
        steps: motion steps run.
        frozen: the run was stopped early because its state no longer changed.
        reason: why the goal was decided, or that the run stopped changing.
    """

    met: bool
    time: float
    parts: int
    collisions: int
    steps: int
    frozen: bool
    reason: str


def run_network(
    level: LevelSpec, network: Network, seed: int | None = None, stop_when_frozen: bool = True
) -> Outcome:
    """Run ``level`` with ``network`` driving its wired blueprint (already checked by
    :func:`~vehicles.level.solution.check_solution`).

    Args:
        level: the level.
        network: the network.
        seed: the world's seed (default: the level's).
        stop_when_frozen: stop a run whose state no longer changes (:mod:`.frozen`).
    """
    return run_level(apply_solution(level, network), seed, stop_when_frozen)


def run_level(level: LevelSpec, seed: int | None = None, stop_when_frozen: bool = True) -> Outcome:
    """Run a level as it is (its networks applied) to its goal's decision."""
    run = Run.of_level(level, seed)
    world = run.world
    total = steps_for(world, None)
    watch = FrozenWatch(world) if stop_when_frozen else None
    frozen = False
    while world.step_count < total and not run.stopped:
        run.step(min(WINDOW, total - world.step_count))
        if watch is not None and not run.stopped and watch.frozen(world):
            frozen = True
            break
    summary = run.summary()
    return Outcome(
        met=summary.met,
        time=summary.decision_time,
        parts=summary.parts or 0,
        collisions=summary.collisions,
        steps=summary.steps,
        frozen=frozen,
        reason=f"nothing changes after {summary.time:.2f} s" if frozen else summary.reason,
    )
