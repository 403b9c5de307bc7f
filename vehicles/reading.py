"""The one guarded loader for every file the game reads: levels, networks, autosaves, and any
TOML or JSON document that comes later (campaigns, progress, replays).

Whatever the bytes, reading ends in a document (plain dicts, lists, strings and numbers) or in
an :class:`~vehicles.errors.InputError` naming the file, the path inside it and what was
expected; never in another exception, a hang or unbounded memory. In order:

1. only a regular file is read (a FIFO, a device such as ``/dev/zero`` or a folder is refused
   before anything is read; the file is opened without blocking), and at most
   :data:`MAX_FILE_BYTES` (:data:`MAX_REPLAY_BYTES` for a replay); a gzipped file (a replay,
   recognised by its first bytes) is unpacked a chunk at a time and refused as soon as it
   passes its limit, so a small file that unpacks to gigabytes never takes more memory than
   the limit;
2. the text must be UTF-8 and its line endings LF or CRLF (TOML refuses a bare CR, and so do we,
   for JSON too, so that one problem is one line);
3. the parser's own errors, nesting deep enough to exhaust Python's stack and integers too long
   for Python to convert become one problem each; the cyclic garbage collector is paused while
   the parser runs (:func:`_parse`), because a collection deep in its recursion would run
   pymunk's finalizers with no stack left for their callbacks, and cffi then frees a space with
   its shapes still in it (a segmentation fault, seen in the fuzz script);
4. :func:`check_document` walks the result without recursion and refuses nesting deeper than
   :data:`MAX_DEPTH`, more than :data:`MAX_VALUES` values (:data:`MAX_REPLAY_VALUES` in a
   replay), numbers that are not finite or whose
   size is outside :data:`MIN_MAGNITUDE` to :data:`MAX_MAGNITUDE` (zero is always fine),
   strings longer than :data:`MAX_STRING` and control characters in keys or strings (tab and
   newline are allowed in strings, not in keys).

The schemas (pydantic) then say what each key means; these limits only keep every later step
bounded in time and memory. ``levels/README.md`` lists them with the per-table limits.

Hand-written because no parsing library bounds the input like this: tomllib and json have no
size, depth or integer-length limits of their own and report those cases as other exceptions.
"""

from __future__ import annotations

import gc
import gzip
import io
import json
import math
import os
import re
import stat
import tomllib
import zlib
from collections.abc import Callable
from typing import Any

from vehicles.errors import InputError, PathPart, Problem, printable
from vehicles.schema_types import MAX_MAGNITUDE  # size of any number, at most

MAX_FILE_BYTES = 512 * 1024  # bytes in one file, at most (tomllib reads about 1 MB/s)
MAX_DEPTH = 24  # tables and lists nested in each other, at most
MAX_VALUES = 100_000  # values (tables, lists, strings, numbers) in one document, at most
MAX_STRING = 10_000  # characters in one string or key, at most
MIN_MAGNITUDE = 1e-9  # size of any number other than zero, at least
MAX_PROBLEMS = 20  # problems reported from one walk, at most
MAX_REPLAY_BYTES = 8 * 1024 * 1024  # bytes of a replay file, and of its JSON once unpacked
MAX_REPLAY_VALUES = 1_000_000  # values in one replay (its level, commands and hashes), at most
GZIP_MAGIC = b"\x1f\x8b"  # the first bytes of a gzip file
UNPACK_CHUNK = 256 * 1024  # bytes unpacked from a gzip file at a time
# Control characters (Unicode category Cc) and lone surrogates; a string may hold tab and newline.
_KEY_CONTROLS = re.compile("[\x00-\x1f\x7f-\x9f\ud800-\udfff]")
_STRING_CONTROLS = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\ud800-\udfff]")

Document = dict[str, Any]


def read_text(
    path: str | os.PathLike[str], max_bytes: int = MAX_FILE_BYTES, unpack: bool = False
) -> str:
    """The text of a regular file of at most ``max_bytes`` bytes, UTF-8, LF or CRLF lines.

    Args:
        path: the file.
        max_bytes: its size at most, and with ``unpack`` the size of its unpacked text too.
        unpack: a gzip file (recognised by its first bytes) is unpacked first.

    Raises:
        InputError: naming the file, for anything else.
    """
    source = str(path)
    raw = read_bytes(source, max_bytes, unpack)
    return decode_text(raw, source)


def read_bytes(source: str, max_bytes: int = MAX_FILE_BYTES, unpack: bool = False) -> bytes:
    """The bytes of a regular file of at most ``max_bytes``; with ``unpack``, a gzip file's
    unpacked bytes, also at most ``max_bytes`` (refused as soon as they pass it).

    Raises:
        InputError: naming the file: not a regular file, too big, not a readable gzip file.
    """
    raw = _read_bytes(source, max_bytes)
    return unpack_gzip(raw, source, max_bytes) if unpack else raw


def unpack_gzip(raw: bytes, source: str, max_bytes: int) -> bytes:
    """Bytes that start as a gzip file does, unpacked a chunk at a time (memory stays within
    ``max_bytes`` whatever the file would unpack to); other bytes as they are.

    Raises:
        InputError: naming the file: cut short, corrupt, or more than ``max_bytes`` unpacked.
    """
    if not raw.startswith(GZIP_MAGIC):
        return raw
    chunks, total = [], 0
    try:
        with gzip.GzipFile(fileobj=io.BytesIO(raw)) as packed:
            while chunk := packed.read(UNPACK_CHUNK):
                total += len(chunk)
                if total > max_bytes:
                    raise _error(
                        source,
                        (),
                        f"it unpacks to more than {max_bytes:,} bytes; at most {max_bytes:,}"
                        " are read",
                    )
                chunks.append(chunk)
    except (EOFError, OSError, zlib.error) as exc:
        reason = "it is cut short" if isinstance(exc, EOFError) else str(exc)
        raise _error(source, (), f"not a readable gzip file: {reason}") from None
    return b"".join(chunks)


def decode_text(raw: bytes, source: str) -> str:
    """Bytes as UTF-8 text with LF or CRLF line endings.

    Raises:
        InputError: naming the file, for bytes that are not UTF-8 or a bare carriage return.
    """
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise _error(source, (), f"not UTF-8 text: byte {exc.start} cannot be decoded") from None
    cr = text.find("\r")
    while cr != -1:
        if not text.startswith("\r\n", cr):
            line = text.count("\n", 0, cr) + 1
            raise _error(
                source, (), f"line {line}: a carriage return without a line feed; use LF or CRLF"
            )
        cr = text.find("\r", cr + 2)
    return text


def _read_bytes(source: str, max_bytes: int) -> bytes:
    if not source:
        raise _error(source or "''", (), "no file name given")
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)
    try:
        fd = os.open(source, flags)
    except OSError as exc:
        raise _error(source, (), f"cannot read the file: {exc.strerror or exc}") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise _error(source, (), f"not a regular file ({_file_kind(info.st_mode)})")
        if info.st_size > max_bytes:
            raise _error(source, (), _too_big(info.st_size, max_bytes))
        chunks, total = [], 0
        while total <= max_bytes:
            chunk = os.read(fd, max_bytes + 1 - total)
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
        if total > max_bytes:  # it grew while we read it
            raise _error(source, (), _too_big(total, max_bytes))
        return b"".join(chunks)
    except OSError as exc:
        raise _error(source, (), f"cannot read the file: {exc.strerror or exc}") from None
    finally:
        os.close(fd)


def _too_big(size: int, max_bytes: int) -> str:
    return f"the file has {size:,} bytes or more; at most {max_bytes:,} are read"


def _file_kind(mode: int) -> str:
    kinds = [
        (stat.S_ISDIR, "a folder"),
        (stat.S_ISFIFO, "a pipe"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISSOCK, "a socket"),
    ]
    return next((name for test, name in kinds if test(mode)), "a special file")


def parse_toml(text: str, source: str = "<string>") -> Document:
    """A TOML document checked by :func:`check_document`.

    Raises:
        InputError: for text that is not TOML or breaks a limit.
    """
    return _parse(tomllib.loads, "valid TOML", text, source)


def parse_json(
    text: str, source: str = "<string>", max_values: int = MAX_VALUES, kind: str = "valid JSON"
) -> Any:
    """A JSON document (``NaN`` and ``Infinity`` refused) checked by :func:`check_document`.

    Args:
        text: the document.
        source: names it in errors.
        max_values: values in it, at most.
        kind: what it should have been, for the error of text that is not JSON ("not ...").

    Raises:
        InputError: for text that is not JSON or breaks a limit.
    """

    def loads(raw: str) -> Any:
        return json.loads(raw, parse_constant=_refuse_constant)

    return _parse(loads, kind, text, source, max_values)


class _NotFiniteError(ValueError):
    """JSON's ``NaN``, ``Infinity`` or ``-Infinity``."""


def _refuse_constant(name: str) -> Any:
    raise _NotFiniteError(f"{name} is not a finite number")


def _parse(
    loads: Callable[[str], Any], kind: str, text: str, source: str, max_values: int = MAX_VALUES
) -> Any:
    collecting = gc.isenabled()
    gc.disable()  # no finalizer may run deep in the parser's recursion (module docstring)
    try:
        data = loads(text)
    except RecursionError:
        raise _error(
            source, (), f"nested too deeply to read (at most {MAX_DEPTH} levels)"
        ) from None
    except _NotFiniteError as exc:  # NaN and Infinity are not JSON, whatever the file
        raise _error(source, (), f"not valid JSON: {exc}") from None
    except (tomllib.TOMLDecodeError, json.JSONDecodeError) as exc:
        raise _error(source, (), f"not {kind}: {exc}") from None
    except (ValueError, OverflowError):  # int() of thousands of digits, float overflow
        raise _error(source, (), "a number has too many digits to read") from None
    finally:
        if collecting:
            gc.enable()
    problems = check_document(data, max_values)
    if problems:
        raise InputError(source, problems)
    return data


def load_toml(path: str | os.PathLike[str]) -> Document:
    """:func:`read_text` then :func:`parse_toml`."""
    return parse_toml(read_text(path), str(path))


def load_json(path: str | os.PathLike[str]) -> Any:
    """:func:`read_text` then :func:`parse_json`."""
    return parse_json(read_text(path), str(path))


def check_document(data: Any, max_values: int = MAX_VALUES) -> list[Problem]:
    """Every limit of the module docstring that ``data`` breaks (up to :data:`MAX_PROBLEMS`),
    with at most ``max_values`` values."""
    problems: list[Problem] = []
    stack: list[tuple[Any, tuple[PathPart, ...]]] = [(data, ())]
    seen = 0
    while stack and len(problems) < MAX_PROBLEMS:
        value, path = stack.pop()
        seen += 1
        if seen > max_values:
            problems.append(Problem((), f"more than {max_values:,} values in one file"))
            break
        if isinstance(value, dict | list) and len(path) >= MAX_DEPTH:
            problems.append(Problem(path, f"nested more than {MAX_DEPTH} deep"))
            continue
        if isinstance(value, dict):
            children: list[tuple[Any, tuple[PathPart, ...]]] = []
            for key, item in value.items():
                problem = _string_problem(str(key), key=True)
                if problem:
                    problems.append(Problem(path, f"key '{printable(str(key))}': {problem}"))
                    continue
                children.append((item, (*path, key)))
            stack.extend(reversed(children))
        elif isinstance(value, list):
            stack.extend((item, (*path, i)) for i, item in reversed(list(enumerate(value))))
        elif isinstance(value, str):
            problem = _string_problem(value, key=False)
            if problem:
                problems.append(Problem(path, problem))
        elif isinstance(value, bool):
            continue
        elif isinstance(value, int | float):
            problem = _number_problem(value)
            if problem:
                problems.append(Problem(path, problem))
    return problems


def _number_problem(value: int | float) -> str:
    if isinstance(value, float) and not math.isfinite(value):
        return f"expected a finite number, got {value!r}"
    size = abs(value)
    if size > MAX_MAGNITUDE:
        shown = f"{value:.3g}" if isinstance(value, float) or size < 10**30 else "a huge integer"
        return f"expected a number of size at most {MAX_MAGNITUDE:g}, got {shown}"
    if 0 < size < MIN_MAGNITUDE:
        return f"expected 0 or a number of size at least {MIN_MAGNITUDE:g}, got {value:.3g}"
    return ""


def _string_problem(text: str, key: bool) -> str:
    if len(text) > MAX_STRING:
        return f"{len(text):,} characters; at most {MAX_STRING:,} are allowed"
    found = (_KEY_CONTROLS if key else _STRING_CONTROLS).search(text)
    if found:
        return f"control character {printable(found.group())} is not allowed"
    return ""


def _error(source: str, path: tuple[PathPart, ...], message: str) -> InputError:
    return InputError(source, [Problem(path, message)])
