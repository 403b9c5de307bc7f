"""Writing files whole or not at all: write a temporary file beside the target, then rename.

The temporary file is named ``.{target}.{pid}.{random}.tmp`` and created anew (never opened if
something, a symlink say, is already there). A writer killed before the rename (``kill -9``, a
power cut) leaves it behind; the next write into the same folder removes every such file whose
process is gone, so crashes never pile up temporaries. Only regular files (or new ones) are ever
replaced: a path naming a device, a pipe, a folder or a symlink is refused, since renaming over
it would silently put a regular file in its place. :func:`write_atomic` writes bytes it has
whole; :func:`atomic_output` gives a file to write as one goes (an animation, frame by frame).
"""

from __future__ import annotations

import os
import stat
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import BinaryIO

FILE_MODE = 0o666  # before the umask, as open() would create it
TEMP_SUFFIX = ".tmp"


class NotWritableError(OSError):
    """A path that is not a regular file or a new one (see :func:`check_writable`)."""


def check_writable(path: str | os.PathLike[str]) -> None:
    """Refuse a target that is empty, or exists and is not a regular file.

    Raises:
        NotWritableError: with the reason in ``strerror``.
    """
    if not str(path):
        raise NotWritableError(0, "no file name given")
    try:
        info = os.lstat(path)
    except FileNotFoundError:
        return
    except OSError as exc:
        raise NotWritableError(exc.errno, exc.strerror or str(exc)) from None
    if stat.S_ISLNK(info.st_mode):
        raise NotWritableError(0, "it is a symbolic link; give the file it points to")
    if not stat.S_ISREG(info.st_mode):
        raise NotWritableError(0, "it exists and is not a regular file")


def write_atomic(path: str | os.PathLike[str], data: str | bytes) -> None:
    """Write ``data`` to ``path`` so that readers see the old file or the new one, never half.

    The temporary file is flushed and synced before ``os.replace``; on any error it is removed
    and the old file is left as it was. Stale temporaries of dead writers in the folder are
    removed first.

    Raises:
        NotWritableError: if ``path`` exists and is not a regular file (see :func:`check_writable`).
        OSError: if the folder cannot be written.
    """
    raw = data.encode("utf-8") if isinstance(data, str) else data
    with atomic_output(path) as handle:
        handle.write(raw)


@contextmanager
def atomic_output(path: str | os.PathLike[str]) -> Iterator[BinaryIO]:
    """A new temporary file beside ``path``, open for writing; when the block ends it is
    flushed, synced and renamed over ``path``; on any error (Ctrl+C included) it is removed and
    the old file is left as it was. Stale temporaries of dead writers in the folder are removed
    first. Another process may write the temporary too, through ``/dev/fd/N`` of the handle's
    descriptor (:func:`descriptor_path`).

    Raises:
        NotWritableError: if ``path`` exists and is not a regular file (see :func:`check_writable`).
        OSError: if the folder cannot be written.
    """
    check_writable(path)
    target = Path(path)
    folder = target.parent
    remove_stale_temporaries(folder)
    umask = os.umask(0)
    os.umask(umask)
    fd, tmp = tempfile.mkstemp(
        prefix=f".{target.name}.{os.getpid()}.", suffix=TEMP_SUFFIX, dir=folder
    )
    try:
        os.chmod(tmp, FILE_MODE & ~umask)
        with os.fdopen(fd, "wb") as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def descriptor_path(handle: BinaryIO) -> str | None:
    """A path by which a child process given the handle's descriptor (``pass_fds``) opens the
    very same file, whatever is renamed or planted in the folder meanwhile, or None where the
    system has no ``/dev/fd``."""
    path = f"/dev/fd/{handle.fileno()}"
    return path if os.path.exists(path) else None


def remove_stale_temporaries(folder: str | os.PathLike[str]) -> list[Path]:
    """Remove the temporaries of writers that no longer run; returns what was removed."""
    removed: list[Path] = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        pid = _writer_pid(entry.name)
        if pid is None or pid == os.getpid() or _alive(pid):
            continue
        try:
            if entry.is_file(follow_symlinks=False):
                os.unlink(entry.path)
                removed.append(Path(entry.path))
        except OSError:
            continue  # another process removed it first, or it is not ours to remove
    return removed


def _writer_pid(name: str) -> int | None:
    """The writer's process id in ``.{target}.{pid}.{random}.tmp``, else None."""
    if not (name.startswith(".") and name.endswith(TEMP_SUFFIX)):
        return None
    parts = name[: -len(TEMP_SUFFIX)].rsplit(".", 2)
    if len(parts) != 3 or not parts[1].isdigit():
        return None
    return int(parts[1])


def _alive(pid: int) -> bool:
    if os.name == "nt":  # os.kill(pid, 0) would end the process there: never clean
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):
        return True  # it exists (another user's), or we cannot tell: leave it
    return True
