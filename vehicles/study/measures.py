"""One run of a sweep and what it measures.

A :class:`Task` carries the level as TOML text, so that the process or cluster worker that runs
it builds its world from the text alone, as ``python main.py run`` builds it from the file: the
same level text and seed give the same run bit for bit, wherever it runs. The run itself is the
run service's (:class:`~vehicles.run.service.Run`) and its row starts from the run's
:class:`~vehicles.run.summary.Summary`; this module adds the measures a summary does not keep:
each vehicle's path length, summed from its positions step by step, and the final distance to
the goal region.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from vehicles.level.io import parse_level
from vehicles.run.service import Run
from vehicles.world.world import World


@dataclass(frozen=True)
class Task:
    """One run: a combination of varied values, a seed and the level those values make.

    Attributes:
        index: the run's place in the plan (results are written in this order).
        values: the varied values as TOML text, one per varied path, in the plan's order.
        seed: the world's seed.
        level_text: the level with the values applied, as TOML.
        source: names the level in errors.
        steps: motion steps (None: the goal's time limit, else the run service's default).
    """

    index: int
    values: tuple[str, ...]
    seed: int
    level_text: str
    source: str
    steps: int | None = None


@dataclass(frozen=True)
class RunResult:
    """What one run measured. Lengths are world units and times seconds of simulated time,
    except ``run_s``, the wall-clock seconds the run took (building the world included).

    Attributes:
        values: as in the task.
        seed: as in the task.
        outcome: the goal's state: ``met``, ``failed``, ``running`` (not decided in the steps
            run) or ``none`` (no goal); ``error`` when the run failed.
        reason: the goal's reason (``reached goal``, ``time limit 60 s passed; ...``).
        steps: motion steps run.
        time_to_goal: simulated seconds until the goal was met; None unless met.
        collisions: the counted vehicles' collisions with solids (see
            :mod:`vehicles.run.summary`).
        contacts: every contact begun between two solid shapes.
        path_mean: mean over the vehicles of the length of each one's path.
        path_max: the longest path of a vehicle.
        goal_distance: mean over the goal's vehicles of the final distance from its centre to
            the goal region (0 inside); None without a goal.
        run_s: wall-clock seconds.
        error: why the run failed; empty when it did not.
    """

    values: tuple[str, ...]
    seed: int
    outcome: str
    reason: str = ""
    steps: int | None = None
    time_to_goal: float | None = None
    collisions: int | None = None
    contacts: int | None = None
    path_mean: float | None = None
    path_max: float | None = None
    goal_distance: float | None = None
    run_s: float = 0.0
    error: str = ""

    @property
    def met(self) -> bool:
        return self.outcome == "met"

    @property
    def key(self) -> tuple[tuple[str, ...], int]:
        return self.values, self.seed


class _PathMeter:
    """Adds each vehicle's displacement every step: the length of its path, world units."""

    def __init__(self, world: World) -> None:
        self.bodies = np.array(
            [o.body_index for o in world.moving if o.role == "vehicle"], dtype=np.intp
        )
        self.last = world.bodies.position[self.bodies].copy()
        self.length = np.zeros(len(self.bodies))

    def observe(self, world: World) -> None:
        """A run's observer: the step just made."""
        now = world.bodies.position[self.bodies]
        self.length += np.hypot(*(now - self.last).T)
        self.last = now.copy()


def failed(task: Task, error: str, run_s: float = 0.0) -> RunResult:
    """The result of a run that could not be made: its error, no measures."""
    return RunResult(task.values, task.seed, "error", run_s=run_s, error=error or "failed")


def run_task(task: Task) -> RunResult:
    """Build the world from the task's level text and run it; never raises for a bad run.

    Any exception inside the run becomes a result with its error, so one failing run never
    loses the sweep.
    """
    start = time.perf_counter()
    try:
        return _measure(task, start)
    except Exception as exc:
        return failed(task, f"{type(exc).__name__}: {exc}", time.perf_counter() - start)


def _measure(task: Task, start: float) -> RunResult:
    run = Run.of_level(parse_level(task.level_text, task.source), task.seed)
    world = run.world
    meter = _PathMeter(world)
    run.observers.append(meter.observe)
    summary = run.finish(task.steps)
    goal_distance = None
    if world.goal is not None:
        distance = world.goal.distances(world.shapes, world.bodies.position)
        goal_distance = float(np.maximum(distance, 0.0).mean()) if len(distance) else 0.0
    lengths = meter.length
    return RunResult(
        values=task.values,
        seed=task.seed,
        outcome=summary.goal,
        reason=summary.reason,
        steps=summary.steps,
        time_to_goal=summary.time_to_goal,
        collisions=summary.collisions,
        contacts=summary.contacts,
        path_mean=float(lengths.mean()) if len(lengths) else 0.0,
        path_max=float(lengths.max()) if len(lengths) else 0.0,
        goal_distance=goal_distance,
        run_s=time.perf_counter() - start,
    )
