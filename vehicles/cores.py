"""Whether a parallel kernel shares its rows among the cores, decided by measuring.

A :func:`vehicles.jit.parallel_kernel` gives the same results however its rows are split (see
:mod:`vehicles.jit`), so the split is only a matter of speed, and the faster one depends on the
machine's load more than on the work: on an idle machine two threads read 1,000 vehicles'
sensors in about half the time of one; on a machine whose cores are all busy (a build, a
browser, another simulation) the same read on two threads took 7 to 18 ms instead of 1, because
numba's OpenMP threads end every parallel region at a barrier, where the calling thread waits
(spinning) for a worker that the operating system has not given a core yet (up to a scheduler
tick, 4 ms here). Neither a fixed threshold nor a thread count chosen at start-up can know which
machine it will be.

So a :class:`CoreShare` times the calls it decides (two ``perf_counter`` readings, ~0.1 us) and
keeps the split that has been faster lately, on average: it runs one split and now and then
tries the other for a short burst of :data:`BURST` calls (a *probe*), more rarely each time the
other loses (from every :data:`FIRST_PROBE` calls up to every :data:`LAST_PROBE`), and takes the
other split when the probe's mean time beats the mean of the last :data:`WINDOW` calls of the
split it runs. Means, not medians: on a loaded machine a shared read is usually fast but now
and then waits a whole scheduler tick, and those waits are what it costs. The first call of a
probe is not counted: it wakes threads that went to sleep while unused, which a split in
steady use does not pay.

Written by hand: numba offers the thread count and chunk size, not a choice that follows the
load; a work-stealing threading layer (TBB) would avoid the wait, but its wheel is not found by
numba without changing the library path, which the two-command set-up cannot do.
"""

from __future__ import annotations

import statistics
from collections import deque
from collections.abc import Callable

import numba

WINDOW = 16  # calls of the running split whose mean time counts
BURST = 6  # calls of a probe (the first, which wakes the threads, not counted)
FIRST_PROBE = 32  # calls between probes, at first ...
LAST_PROBE = 1024  # ... and at most, after the other split has kept losing
ONE, SHARED = 0, 1  # the two splits: one chunk on the calling thread, or a chunk per thread


class CoreShare:
    """Chooses, call by call, how many chunks a parallel kernel's rows go in.

    Args:
        smallest: fewer rows than this always run as one chunk (a launch costs more than it
            saves; measured per kernel).
        threads: how many threads a shared call would run on (numba's current count).
        always: :data:`ONE` or :data:`SHARED` to use that split for every call of at least
            ``smallest`` rows instead of measuring (to compare the splits).

    Use: ``chunks = share.chunks(rows)``, run the kernel with ``chunks``, then
    ``share.took(seconds)`` with the call's wall-clock time.
    """

    def __init__(
        self,
        smallest: int,
        threads: Callable[[], int] = numba.get_num_threads,
        always: int | None = None,
    ) -> None:
        self.smallest = smallest
        self._threads = threads
        self._always = always
        self._best = ONE  # the split in use; the first probe (of SHARED) comes at once
        self._recent: deque[float] = deque(maxlen=WINDOW)  # its recent call times
        self._burst: list[float] = []  # the running probe's call times
        self._probing = False
        self._interval = 0  # calls between probes
        self._since_probe = 0
        self._running = ONE  # the split of the call being timed
        self._timed = False  # whether that call is one to time

    def chunks(self, rows: int) -> int:
        """How many chunks the next call of ``rows`` rows should use (1: not shared)."""
        threads = self._threads() if rows >= self.smallest else 1
        self._timed = threads > 1
        if not self._timed:
            return 1
        if self._always is not None:
            self._timed = False
            return threads if self._always == SHARED else 1
        self._running = self._next_split()
        return threads if self._running == SHARED else 1

    def took(self, seconds: float) -> None:
        """The wall-clock seconds the call :meth:`chunks` was asked for took."""
        if not self._timed:
            return
        if not self._probing:
            self._recent.append(seconds)
            return
        self._burst.append(seconds)
        if len(self._burst) < BURST:
            return
        self._probing = False
        probe = statistics.fmean(self._burst[1:])
        if probe < statistics.fmean(self._recent):
            self._best, self._interval = 1 - self._best, FIRST_PROBE
            self._recent = deque(self._burst[1:], maxlen=WINDOW)
        else:
            self._interval = min(max(2 * self._interval, FIRST_PROBE), LAST_PROBE)

    def _next_split(self) -> int:
        if not self._probing:
            self._since_probe += 1
            if self._since_probe > self._interval and len(self._recent) >= BURST:
                self._probing, self._burst, self._since_probe = True, [], 0
        return 1 - self._best if self._probing else self._best
