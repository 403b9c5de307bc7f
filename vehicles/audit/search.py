"""Running an audit's tries and given runs on every core, in batches, deterministically.

Candidate ``i`` depends on ``(seed, i)`` only (:mod:`.candidates`), so the tries are the same
whatever the workers: the search asks for indices ``0 .. tries - 1`` in batches of consecutive
indices (:func:`batch_size`: a few per task, so that a worker's cost per task is small beside
its runs and the last tasks still share the cores), and when the rules refused every draw of
some indices it asks for as many more, until ``tries`` candidates were tried (or
:data:`MAX_INDEX_FACTOR` times as many indices were drawn). The tries kept are the first
``tries`` by index.

``executor`` is a ``concurrent.futures.Executor`` (the sweep's process pool or Dask cluster,
:mod:`vehicles.study.pool`, :mod:`vehicles.study.cluster`), or None to run in this process.
"""

from __future__ import annotations

import math
import pickle
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Executor, Future, as_completed
from typing import Any, TypeVar

from vehicles.audit.runs import Outcome
from vehicles.audit.worker import Batch, Given, Job, Try, run_batch, run_given
from vehicles.level.schema import LevelSpec

BATCH_MAX = 16  # tries per task at most
TASKS_PER_WORKER = 4  # tasks per worker at least, where the tries allow
MAX_INDEX_FACTOR = 4  # indices drawn at most, per try asked for

#: Told ``(done, total)`` as tries finish.
Progress = Callable[[int, int], None]
T = TypeVar("T")


def batch_size(tries: int, workers: int) -> int:
    """Tries per task: at most :data:`BATCH_MAX`, and at least :data:`TASKS_PER_WORKER` tasks
    per worker."""
    return max(1, min(BATCH_MAX, math.ceil(tries / (max(1, workers) * TASKS_PER_WORKER))))


def search(
    job: Job,
    tries: int,
    executor: Executor | None = None,
    workers: int = 1,
    progress: Progress | None = None,
) -> tuple[list[Try], int]:
    """The first ``tries`` candidates of the job, tried; and how many indices had every draw
    refused by the rules.

    Args:
        job: the audit's job.
        tries: candidates to try.
        executor: where batches run (None: here).
        workers: the executor's workers (sets the batch size).
        progress: told ``(done, total)`` after every batch (here: after every try).
    """
    blob = pickle.dumps(job)
    found: dict[int, Try] = {}
    refused = 0
    start, limit = 0, max(tries, 1) * MAX_INDEX_FACTOR
    while len(found) < tries and start < limit:
        wanted = min(tries - len(found), limit - start)
        # in this process a batch costs nothing: one try each, so progress follows every try
        size = batch_size(wanted, workers) if executor is not None else 1
        batches = [
            Batch(job.key, blob, i, min(i + size, start + wanted))
            for i in range(start, start + wanted, size)
        ]
        start += wanted
        for results in _each(run_batch, batches, executor):
            for result in results:
                if isinstance(result, int):
                    refused += 1
                else:
                    found[result.index] = result
            if progress is not None:
                progress(min(len(found), tries), tries)
    kept = [found[i] for i in sorted(found)[:tries]]
    return kept, refused


def run_named(
    runs: Sequence[tuple[str, LevelSpec, int | None]], executor: Executor | None = None
) -> dict[str, Outcome]:
    """Named runs (each a level with its networks applied, and a seed), one task each."""
    tasks = [Given((run,)) for run in runs]
    outcomes: dict[str, Outcome] = {}
    for results in _each(run_given, tasks, executor):
        outcomes.update(results)
    return outcomes


def _each(work: Callable[[Any], T], tasks: Sequence[Any], executor: Executor | None) -> Iterator[T]:
    """``work`` of every task: here, in order, or on the executor as they finish."""
    if executor is None:
        for task in tasks:
            yield work(task)
        return
    futures: list[Future[T]] = [executor.submit(work, task) for task in tasks]
    for future in as_completed(futures):
        yield future.result()
