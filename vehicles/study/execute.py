"""Sending a sweep's runs to a backend and collecting each result as it finishes.

Both backends (:mod:`.pool`, :mod:`.cluster`) open a ``concurrent.futures.Executor``; this loop
submits every task, hands each result on as soon as it is done, in whatever order the workers
finish, and turns a run whose worker failed (a crashed process, a lost cluster worker) into a
result with its error, so the sweep always ends with one result per run. Ctrl+C halts the
backend and is raised again once the finished results have been handed on.
"""

from __future__ import annotations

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


def run_tasks(
    tasks: Sequence[Task], backend: Backend, on_result: Callable[[RunResult], None]
) -> None:
    """Run every task on the backend; ``on_result`` gets each result as it finishes.

    Raises:
        KeyboardInterrupt: after halting the backend; results finished before it were handed on.
    """
    if not tasks:
        return
    with backend as executor:
        futures: dict[Future[RunResult], Task] = {
            executor.submit(run_task, task): task for task in tasks
        }
        for future in as_completed(futures):
            on_result(_result(future, futures[future]))


def _result(future: Future[RunResult], task: Task) -> RunResult:
    if future.cancelled():
        return failed(task, "cancelled")
    error = future.exception()
    if error is not None:
        return failed(task, f"worker failed: {type(error).__name__}: {error}")
    return future.result()
