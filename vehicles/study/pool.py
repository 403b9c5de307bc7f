"""Every core: the runs of a sweep in a ``concurrent.futures`` process pool.

Workers are forked from a fork server (where the platform has one) that has imported the
simulation once: they start fast, and never inherit the threads of the sweep's own process (its
progress bar, a Dask client), which a plain fork would copy in whatever state they were.

Workers ignore SIGINT: Ctrl+C reaches the sweep's own process, which stops the workers (they are
terminated, not waited for) and keeps the rows already finished. Python 3.14's
``ProcessPoolExecutor.terminate_workers`` does that; before it there is no public way, so the
pool's worker processes are terminated one by one.

Workers end when the sweep's process ends, however it ends (``kill -9`` included): each watches
it (:func:`vehicles.lifeline.watch_process`; the fork server is their parent, not the sweep) and
exits when it is gone, after which the fork server and the resource tracker, which live as long
as any worker holds their pipes, end too. A worker's start method is set to spawn: numba takes a
start method with "fork" in its name as a reason to make a named semaphore for its threading
layer's start-up, which a terminated worker cannot remove (the resource tracker then warns of
leaked semaphores after a Ctrl+C); a worker starts no processes of its own.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
from concurrent.futures import Executor, ProcessPoolExecutor
from types import TracebackType

from vehicles.jit import one_thread
from vehicles.lifeline import watch_process

PRELOAD = ["vehicles.study.measures"]  # imported once by the fork server, shared by workers


def _context() -> multiprocessing.context.BaseContext:
    if "forkserver" in multiprocessing.get_all_start_methods():
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(PRELOAD)
        return context
    return multiprocessing.get_context()


def _start_worker(master: int) -> None:
    """Ignore SIGINT, end with the sweep's process ``master``, and run the kernels on one thread:
    the workers already share the cores."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    watch_process(master)
    multiprocessing.set_start_method("spawn", force=True)  # before numba starts (module doc)
    one_thread()


def default_workers() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on every platform
        return os.cpu_count() or 1


class PoolBackend:
    """A process pool of ``workers`` processes on this machine.

    Args:
        workers: processes to start.
    """

    name = "pool"

    def __init__(self, workers: int) -> None:
        self.workers = workers
        self._executor: ProcessPoolExecutor | None = None

    def __enter__(self) -> Executor:
        self._executor = ProcessPoolExecutor(
            self.workers,
            mp_context=_context(),
            initializer=_start_worker,
            initargs=(os.getpid(),),
        )
        return self._executor

    def halt(self) -> None:
        """Stop at once: cancel the runs not started, terminate the workers."""
        executor = self._executor
        if executor is None:
            return
        terminate = getattr(executor, "terminate_workers", None)
        if terminate is not None:
            terminate()
            return
        processes = list((getattr(executor, "_processes", None) or {}).values())
        executor.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            process.terminate()
        for process in processes:
            process.join()

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        if self._executor is not None:
            if kind is not None:
                self.halt()
            self._executor.shutdown(wait=True)
            self._executor = None
