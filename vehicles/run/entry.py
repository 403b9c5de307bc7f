"""The command line as a process: ``main.py``, ``python -m vehicles`` and the ``vehicles``
command call :func:`command_line`, which runs :func:`vehicles.run.cli.main` with CPython's
garbage collector set for a process that builds a great deal once and then exits.

Why: starting up makes about 120,000 objects (numba's typing and target tables, pydantic's
schemas, numpy's and the game's modules) that live until the process ends, and next to no
garbage. Left alone, the collector walks them again and again while they are being made, and
once more as the interpreter exits, when it also takes LLVM's objects apart one by one: on a
warm ``run`` of a shipped level that was about 0.1 s of CPU during start-up and 0.2 s at the
exit (``benchmarks/startup.py`` times it). So the collector is paused while the command line's
modules are imported; what they made is then frozen (:func:`gc.freeze`: left out of every later
collection, which it would survive anyway) and collection resumes, so the command's own garbage
is collected as usual; when the command is done everything is frozen again, and the exit hands
the process's memory back whole instead of collecting it first. Standard output and error are
still flushed at the exit; nothing the commands write is left open to a finaliser (files are
written and closed by :mod:`vehicles.atomic`).

Only the process's entry does this: :func:`vehicles.run.cli.main` itself (which tests call)
leaves the collector alone.
"""

from __future__ import annotations

import gc
from collections.abc import Sequence


def command_line(argv: Sequence[str] | None = None) -> int:
    """Run the command line (see :mod:`vehicles.run.cli`) and return its exit status.

    Args:
        argv: the arguments after the program's name (default: the process's own).
    """
    gc.disable()
    try:
        from vehicles.run.cli import main
    finally:
        gc.freeze()
        gc.enable()
    status = main(argv)
    gc.freeze()
    return status
