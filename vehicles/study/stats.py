"""Statistics over the seeds of each combination: success rate, mean and standard deviation.

The standard deviation is the sample one (``ddof=1``), 0 for a single run. Runs that failed
with an error count in ``errors`` and in no measure; ``time_to_goal`` averages the runs that met
the goal only.
"""

from __future__ import annotations

import statistics
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from vehicles.study.measures import RunResult

#: The measures summarised, with the words shown for each (units in brackets).
MEASURES: dict[str, str] = {
    "steps": "steps",
    "time_to_goal": "time to goal [s]",
    "collisions": "collisions",
    "path_mean": "mean path length",
    "path_max": "longest path",
    "goal_distance": "final distance to goal",
}


@dataclass(frozen=True)
class Spread:
    """Mean and sample standard deviation of a measure over ``count`` runs."""

    mean: float
    sd: float
    count: int


@dataclass(frozen=True)
class Summary:
    """One combination: its values, how many runs, how many met the goal, each measure."""

    values: tuple[str, ...]
    runs: int
    errors: int
    met: int
    measures: dict[str, Spread | None]

    @property
    def success_rate(self) -> float:
        """Goals met over runs that did not fail; 0 when every run failed."""
        done = self.runs - self.errors
        return self.met / done if done else 0.0

    @property
    def success_sd(self) -> float:
        """Sample standard deviation of met (1) or not (0) over the runs that did not fail."""
        done = self.runs - self.errors
        return _spread([1.0] * self.met + [0.0] * (done - self.met)).sd if done else 0.0


def _spread(numbers: Sequence[float]) -> Spread:
    # statistics sums exactly, so equal numbers have exactly that mean and a spread of 0.
    sd = statistics.stdev(numbers) if len(numbers) > 1 else 0.0
    return Spread(statistics.fmean(numbers), sd, len(numbers))


def summarise(
    results: Iterable[RunResult], combinations: Sequence[tuple[str, ...]]
) -> list[Summary]:
    """One summary per combination (in the order given) that has at least one result."""
    by_values: dict[tuple[str, ...], list[RunResult]] = {c: [] for c in combinations}
    for result in results:
        if result.values in by_values:
            by_values[result.values].append(result)
    summaries = []
    for values, rows in by_values.items():
        if not rows:
            continue
        good = [r for r in rows if r.outcome != "error"]
        measures: dict[str, Spread | None] = {}
        for measure in MEASURES:
            numbers = [getattr(r, measure) for r in good if getattr(r, measure) is not None]
            measures[measure] = _spread(numbers) if numbers else None
        summaries.append(
            Summary(values, len(rows), len(rows) - len(good), sum(r.met for r in good), measures)
        )
    return summaries
