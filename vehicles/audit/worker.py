"""What a worker process runs: batches of tries, and lists of given runs.

A search's :class:`Job` (the level, its reference, the seed) is pickled once by the audit and
sent as bytes with each task; a worker unpickles it the first time it sees its key and keeps
the search space (:class:`~vehicles.audit.space.SearchSpace`) for the tasks after, so a
worker never parses a level, never validates it again, and builds each try's world from the
level spec with ``model_copy``. The cache (:data:`_SPACES`) is per process and holds the
last few jobs; it is the one piece of state a worker keeps between tasks.

A :class:`Batch` is the tries of consecutive candidate indices; a :class:`Given` is a list of
runs named by the audit (ablations, moved starts, seeds).
"""

from __future__ import annotations

import pickle
import time
from collections import OrderedDict
from dataclasses import dataclass, field

from vehicles.audit.candidates import candidate
from vehicles.audit.runs import Outcome, run_level, run_network
from vehicles.audit.space import SearchSpace
from vehicles.level.schema import LevelSpec
from vehicles.network.model import Network

CACHED_JOBS = 4  # search spaces a worker keeps


@dataclass(frozen=True)
class Job:
    """What every task of one audit shares.

    Attributes:
        key: names the job in the workers' caches (unique per audit).
        level: the level.
        reference: its reference solution, if any.
        seed: the search's seed (candidate ``i`` draws from ``(seed, i)``).
    """

    key: str
    level: LevelSpec
    reference: Network | None
    seed: int


@dataclass(frozen=True)
class Try:
    """One candidate's try: its index and kind, the draws it took, the run's outcome, when it
    met the goal its network, and the CPU seconds the worker spent on it (drawing and
    running)."""

    index: int
    kind: str
    draws: int
    outcome: Outcome
    network: Network | None
    cpu_s: float = field(default=0.0, compare=False)


@dataclass(frozen=True)
class Batch:
    """The candidates ``start`` to ``stop - 1`` of a job (``job`` is the pickled :class:`Job`)."""

    key: str
    job: bytes
    start: int
    stop: int


@dataclass(frozen=True)
class Given:
    """Runs named by the audit: ``(label, level with its networks applied, seed)`` each."""

    runs: tuple[tuple[str, LevelSpec, int | None], ...]


_SPACES: OrderedDict[str, tuple[Job, SearchSpace]] = OrderedDict()


def job_space(key: str, blob: bytes) -> tuple[Job, SearchSpace]:
    """The job and its search space, from this process's cache or unpickled now."""
    hit = _SPACES.get(key)
    if hit is not None:
        _SPACES.move_to_end(key)
        return hit
    job: Job = pickle.loads(blob)
    made = (job, SearchSpace.of(job.level, job.reference))
    _SPACES[key] = made
    while len(_SPACES) > CACHED_JOBS:
        _SPACES.popitem(last=False)
    return made


def run_batch(batch: Batch) -> list[Try | int]:
    """Each candidate of the batch tried; an index whose draws the rules all refused is
    returned as that index alone."""
    job, space = job_space(batch.key, batch.job)
    results: list[Try | int] = []
    for index in range(batch.start, batch.stop):
        began = time.process_time()
        found = candidate(space, job.seed, index)
        if found is None:
            results.append(index)
            continue
        outcome = run_network(job.level, found.network)
        network = found.network if outcome.met else None
        cpu = time.process_time() - began
        results.append(Try(index, found.kind, found.draws, outcome, network, cpu))
    return results


def run_given(given: Given) -> list[tuple[str, Outcome]]:
    """Each named run, in order."""
    return [(label, run_level(level, seed)) for label, level, seed in given.runs]
