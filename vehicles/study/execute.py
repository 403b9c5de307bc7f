"""Sending a sweep's runs to a backend and collecting each result as it finishes.

Both backends (:mod:`.pool`, :mod:`.cluster`) open a ``concurrent.futures.Executor``; this loop
submits every task, hands each result on as soon as it is done, in whatever order the workers
finish, and turns a run whose worker failed (a crashed process, a lost cluster worker) into a
result with its error, so the sweep always ends with one result per run. Ctrl+C halts the
backend and is raised again once the finished results have been handed on.

Each run also reports the processor seconds its worker spent on it (:func:`run_timed`): the
work that was done, whatever the number of workers taking turns on the cores, against which
the sweep measures its speed-up.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from concurrent.futures import Executor, Future, as_completed
from types import TracebackType
from typing import Protocol

from vehicles.study.measures import RunResult, Task, failed, run_task


class Backend(Protocol):
    """Where runs go: entering opens an executor, leaving closes it; ``halt`` stops it at once
    (leaving on an exception halts too)."""

    name: str
    workers: int

    def __enter__(self) -> Executor: ...

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None: ...

    def halt(self) -> None: ...


Timed = tuple[RunResult, float]


def run_timed(task: Task) -> Timed:
    """Run one task (in a worker); its result and the processor seconds it took."""
    start = time.process_time()
    result = run_task(task)
    return result, time.process_time() - start


def run_tasks(
    tasks: Sequence[Task],
    backend: Backend,
    on_result: Callable[[RunResult], None],
    on_cpu: Callable[[float], None] | None = None,
) -> None:
    """Run every task on the backend; ``on_result`` gets each result as it finishes, and
    ``on_cpu`` the processor seconds of each run that finished.

    Raises:
        KeyboardInterrupt: after halting the backend; results finished before it were handed on.
    """
    if not tasks:
        return
    with backend as executor:
        futures: dict[Future[Timed], Task] = {
            executor.submit(run_timed, task): task for task in tasks
        }
        for future in as_completed(futures):
            result, cpu = _result(future, futures[future])
            on_result(result)
            if on_cpu is not None:
                on_cpu(cpu)


def _result(future: Future[Timed], task: Task) -> Timed:
    if future.cancelled():
        return failed(task, "cancelled"), 0.0
    error = future.exception()
    if error is not None:
        return failed(task, f"worker failed: {type(error).__name__}: {error}"), 0.0
    return future.result()
