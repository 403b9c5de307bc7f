"""A progress display for long jobs (runs, exports, campaign checks), drawn by rich.

Usage::

    with progress_bar(total=steps, label="run", stream=stderr_if_tty()) as advance:
        for _ in range(steps):
            ...
            advance(1)

With ``stream=None`` (not a terminal, ``--quiet``) or a job shorter than ``min_total`` units,
nothing is drawn and ``advance`` costs one call. The bar is redrawn a few times a second, never
per unit, and removed when the job ends, so the job's own output line stands alone.

The first compile has bars of its own: :func:`prepare_on_terminal` for a headless run (it
compiles in the run's process, before the run), :class:`PreparationBar` for the game's worker
(:mod:`vehicles.preparation`), whose lines it follows.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TextIO

MIN_TOTAL = 500  # jobs of fewer units than this show no bar
REFRESHES_PER_SECOND = 4

Advance = Callable[[int], None]


def _ignore(units: int) -> None:
    """Advance nothing (no bar is shown)."""


@contextmanager
def progress_bar(
    total: int, label: str, stream: TextIO | None, min_total: int = MIN_TOTAL
) -> Iterator[Advance]:
    """A bar of ``total`` units on ``stream`` for the duration of the ``with`` block.

    Args:
        total: how many units (steps, files, frames) the job has.
        label: what the job is, shown before the bar.
        stream: where to draw (a terminal), or None for no bar.
        min_total: below this many units no bar is shown.

    Yields:
        ``advance(units)``, to call as units are done.
    """
    if stream is None or total < min_total:
        yield _ignore
        return
    # rich is imported only when a bar is drawn, so quiet and piped runs start faster.
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeRemainingColumn,
    )

    console = Console(file=stream, force_terminal=True)
    columns = (
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
    )
    with Progress(
        *columns,
        console=console,
        transient=True,
        refresh_per_second=REFRESHES_PER_SECOND,
    ) as progress:
        task = progress.add_task(label, total=total)

        def advance(units: int) -> None:
            progress.advance(task, units)

        yield advance


def stderr_if_tty() -> TextIO | None:
    """Standard error if it is a terminal (where a bar belongs), else None."""
    return sys.stderr if sys.stderr.isatty() else None


PREPARING = "preparing (first run, compiling once)"
PREPARED = "prepared: the compiled kernels are cached for later runs"


class PreparationBar:
    """A bar on ``stream`` (a terminal) following the game's preparing worker: pass
    :meth:`update` and :meth:`close` to :class:`vehicles.preparation.Preparation` as its
    ``progress`` and ``end`` (they may be called from another thread; rich locks its own)."""

    def __init__(self, stream: TextIO) -> None:
        from rich.console import Console
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

        self._stream = stream
        columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn())
        console = Console(file=stream, force_terminal=True)
        self._bar = Progress(*columns, console=console, transient=True)
        self._task = self._bar.add_task(PREPARING, total=None)
        self._bar.start()

    def update(self, done: int, total: int, what: str) -> None:
        """The worker's progress line: ``done`` of ``total`` parts, ``what`` next."""
        label = f"{PREPARING}: {what}" if what else PREPARING
        self._bar.update(self._task, completed=done, total=total, description=label)

    def close(self, failure: str | None) -> None:
        """The worker has ended (``failure``: why it did not prepare everything, or None)."""
        self._bar.stop()
        line = PREPARED if failure is None else f"preparing failed: {failure}"
        print(line, file=self._stream, flush=True)


def prepare_on_terminal(stream: TextIO | None) -> None:
    """The first run ever: compile the simulation's kernels with a bar saying so on ``stream``
    (a terminal; None: say nothing, the first step compiles them silently). A no-op, costing a
    look at numba's cache index files, once they are cached (see :mod:`vehicles.prepare`)."""
    if stream is None:
        return
    from vehicles.prepare import needs_preparing, prepare

    if not needs_preparing():
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

    console = Console(file=stream, force_terminal=True)
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn())
    with Progress(*columns, console=console, transient=True) as bar:
        task = bar.add_task(PREPARING, total=1)

        def report(done: int, total: int, what: str) -> None:
            label = f"{PREPARING}: {what}" if what else "prepared"
            bar.update(task, completed=done, total=total, description=label)

        prepare(report)
    print(PREPARED, file=stream)
