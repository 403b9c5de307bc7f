"""The first compile in a worker process, so that the game's window keeps answering meanwhile.

numba compiles in Python, holding the interpreter's lock, so a compile on a thread of the
game's own process would stall its window; the worker is a separate process
(``python -m vehicles.preparation``, :func:`main`; the game runs ``vehicles.frontend.worker``,
which adds the window's drawing kernels), run at a slightly lower priority than the game, that
calls :func:`vehicles.prepare.prepare` and reports on its standard output, one line each:

- ``progress DONE TOTAL WHAT``: ``DONE`` of ``TOTAL`` parts are ready; ``WHAT`` comes next;
- ``prepared CPU``: all done, in ``CPU`` seconds of processor time (the worker's own).

The kernels it compiles land in numba's disk cache, shared by every process that uses the same
code, so the game's own process then loads them from there (milliseconds each) when a level
starts. :class:`Preparation` is the game's side: it starts the worker, reads its lines on a
thread of its own, and says how far it is, whether it is done and, if the worker failed, why
(the game then compiles as levels start, as it would without a worker). Nothing here draws:
the window and the terminal read a :class:`Preparation` (``vehicles.frontend.preparing``,
:class:`vehicles.run.progressbar.PreparationBar`).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from vehicles.prepare import Part

PROGRESS = "progress"  # first word of a progress line
PREPARED = "prepared"  # first word of the last line
#: How far below the game's priority the worker runs (POSIX), so that the window comes first.
#: Mild: far below, on a machine busy with other work, the worker waits and its first compile
#: took longer and more processor time (measured: 23.8 and 23.0 s at 10, 21.5 and 22.8 at 0).
NICENESS = 5
STOP_SECONDS = 5.0  # a worker asked to stop gets this long before it is killed
#: What a preparation is doing before the worker's first line arrives.
STARTING = "starting"

#: ``progress(done, total, what)``, as in :mod:`vehicles.prepare`.
Progress = Callable[[int, int, str], None]
#: ``end(failure)``: called once when the worker has ended; ``failure`` is None when it
#: prepared everything, else what went wrong (one line).
End = Callable[[str | None], None]


def worker_command(tiny: bool = False, module: str = "vehicles.preparation") -> list[str]:
    """The command that runs the worker with this interpreter: ``module``'s (the game's adds
    the window's own kernels, see ``vehicles.frontend.worker``); ``tiny``: see :func:`main`."""
    return [sys.executable, "-m", module, *(["--tiny"] if tiny else [])]


def _worker_environment() -> dict[str, str]:
    """This process's environment, with the folder this ``vehicles`` package was imported from
    first on the worker's module path, so the worker runs the same code (and compiles into
    the same cache) however the game was started."""
    here = str(Path(__file__).resolve().parent.parent)
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([here, *filter(None, [env.get("PYTHONPATH")])])
    return env


class Preparation:
    """The worker process compiling the kernels, and what it has said so far.

    Args:
        command: the worker's command line (default: :func:`worker_command`).
        progress: called (on the reading thread) for every progress line the worker writes.
        end: called (on the reading thread) once the worker has ended.
    """

    def __init__(
        self,
        command: Sequence[str] | None = None,
        progress: Progress | None = None,
        end: End | None = None,
    ) -> None:
        self._lock = threading.Lock()
        self._done, self._total, self._what = 0, 0, STARTING
        self._finished = threading.Event()
        self._progress = progress
        self._end = end
        #: What went wrong (one line), once the worker has ended without preparing everything.
        self.failure: str | None = None
        #: Processor seconds the worker says it took (None until it has finished).
        self.cpu_seconds: float | None = None
        # standard error goes to a file: a pipe the worker filled would block it
        self._errors = tempfile.TemporaryFile(mode="w+")  # noqa: SIM115  (closed by _read)
        self._process = subprocess.Popen(
            list(command) if command is not None else worker_command(),
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=self._errors,
            text=True,
            env=_worker_environment(),
        )
        self._reader = threading.Thread(target=self._read, name="preparation", daemon=True)
        self._reader.start()

    @classmethod
    def if_needed(
        cls, progress: Progress | None = None, end: End | None = None
    ) -> Preparation | None:
        """A running preparation if some kernel is not in numba's cache yet (a first run),
        else None (a look at the caches' index files)."""
        from vehicles.prepare import needs_preparing

        return cls(progress=progress, end=end) if needs_preparing() else None

    def _read(self) -> None:
        assert self._process.stdout is not None
        for line in self._process.stdout:
            word, _, rest = line.rstrip("\n").partition(" ")
            if word == PROGRESS:
                done, _, rest = rest.partition(" ")
                total, _, what = rest.partition(" ")
                with self._lock:
                    self._done, self._total, self._what = int(done), int(total), what
                if self._progress is not None:
                    self._progress(int(done), int(total), what)
            elif word == PREPARED:
                self.cpu_seconds = float(rest)
        status = self._process.wait()
        if status != 0 or self.cpu_seconds is None:
            self.failure = self._failure(status)
        self._errors.close()
        self._finished.set()
        if self._end is not None:
            self._end(self.failure)

    def _failure(self, status: int) -> str:
        """The worker's last line of standard error, or its exit status."""
        self._errors.seek(0)
        lines = [line.strip() for line in self._errors.read().splitlines() if line.strip()]
        return lines[-1] if lines else f"the preparing process ended with status {status}"

    @property
    def finished(self) -> bool:
        """Whether the worker has ended (prepared everything, failed or was stopped)."""
        return self._finished.is_set()

    def progress(self) -> tuple[int, int, str]:
        """``(done, total, what)`` as last reported (``total`` is 0 before the first line)."""
        with self._lock:
            return self._done, self._total, self._what

    def wait(self, timeout: float | None = None) -> bool:
        """Wait until the worker has ended (at most ``timeout`` seconds); whether it has."""
        return self._finished.wait(timeout)

    def stop(self) -> None:
        """End the worker if it is still running (the game is closing); what it compiled so
        far stays in the cache (numba writes each entry whole), the rest is compiled next
        time."""
        if self._process.poll() is None:
            self._process.terminate()
            try:
                self._process.wait(STOP_SECONDS)
            except subprocess.TimeoutExpired:
                self._process.kill()
        self._reader.join(STOP_SECONDS)


def main(argv: Sequence[str] | None = None, also: Sequence[Part] = ()) -> int:
    """The worker: prepare the kernels, writing the lines of the module docstring.

    Args:
        argv: ``--tiny`` prepares one small kernel only (about a second; to try the worker and
            the first start quickly, as the tests and ``benchmarks.startup --tiny`` do).
        also: parts to prepare after the simulation's (not with ``--tiny``).
    """
    parser = argparse.ArgumentParser(prog="python -m vehicles.preparation", description=__doc__)
    parser.add_argument("--tiny", action="store_true", help="prepare one small kernel only")
    args = parser.parse_args(argv)
    if hasattr(os, "nice"):
        os.nice(NICENESS)
    from vehicles.prepare import prepare

    def report(done: int, total: int, what: str) -> None:
        print(f"{PROGRESS} {done} {total} {what}", flush=True)

    prepare(report, tiny=args.tiny, also=() if args.tiny else also)
    print(f"{PREPARED} {time.process_time():.3f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
