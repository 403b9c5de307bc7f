"""Child processes that end when the process they work for ends, however it ends.

A process killed with ``kill -9`` runs no clean-up, so its helpers must notice on their own:

- :func:`die_with_parent` (for a child's ``preexec_fn``, such as the ffmpeg an export feeds)
  asks Linux to send the child SIGKILL when its parent dies (``prctl(PR_SET_PDEATHSIG)``);
- :func:`watch_process` (for a pool worker, whose parent is the pool's fork server and not the
  process it works for) starts a thread that waits for that process to end and then ends this
  one: on Linux by waiting on a pidfd, elsewhere by looking every :data:`POLL_SECONDS`.

Where neither is possible (Windows), nothing is done.
"""

from __future__ import annotations

import ctypes
import os
import select
import signal
import sys
import threading
import time

PR_SET_PDEATHSIG = 1  # prctl option: the signal a process gets when its parent dies
POLL_SECONDS = 0.5  # between looks at the watched process, where it cannot be waited on
ORPHANED_EXIT = 3  # exit status of a process whose master has gone
# The C library, opened now: a child between fork and exec must not look for it.
_LIBC = ctypes.CDLL(None, use_errno=True) if sys.platform.startswith("linux") else None


def die_with_parent() -> None:
    """Have the kernel kill this process when its parent dies (Linux; elsewhere nothing).

    Fit for a ``preexec_fn``: it only calls ``prctl`` (the C library was opened at import),
    and exits at once if the parent is already gone (it would never get the signal then).
    """
    if _LIBC is None:
        return
    parent = os.getppid()
    _LIBC.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if os.getppid() != parent:  # the parent died before the request took hold
        os._exit(ORPHANED_EXIT)


def watch_process(pid: int) -> threading.Thread | None:
    """End this process (exit status :data:`ORPHANED_EXIT`) as soon as process ``pid`` ends.

    Returns:
        The watching thread (a daemon), or None where processes cannot be watched.
    """
    if os.name != "posix":
        return None
    if not _exists(pid):
        os._exit(ORPHANED_EXIT)
    try:
        handle: int | None = os.pidfd_open(pid)  # Linux 5.3 and later
    except (AttributeError, OSError):
        handle = None
    thread = threading.Thread(
        target=_wait_for, args=(pid, handle), name=f"watch-{pid}", daemon=True
    )
    thread.start()
    return thread


def _wait_for(pid: int, handle: int | None) -> None:
    if handle is not None:
        select.select([handle], [], [])  # readable once the process has ended
    else:
        while _exists(pid):
            time.sleep(POLL_SECONDS)
    os._exit(ORPHANED_EXIT)


def _exists(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True
