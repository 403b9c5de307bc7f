"""Errors for bad input: each names the file, the path inside it and what was expected.

A path is written the way the file is read: ``blueprints.seeker.sensors[0].range``. The command
line turns :class:`InputError` into one line on stderr and exit status 2. Control characters
from a file (an escape sequence, a newline in a key) are shown escaped, so a problem is always
one line and never drives the terminal.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

PathPart = str | int
MAX_SHOWN = 10  # problems printed for one file, at most; a last line counts the others


def printable(text: str) -> str:
    """``text`` with control characters escaped (``\\x1b``, ``\\n``): safe as one terminal
    line."""
    if text.isprintable():
        return text
    return "".join(
        char if char.isprintable() or char == " " else char.encode("unicode_escape").decode()
        for char in text
    )


def format_path(path: Sequence[PathPart]) -> str:
    """Render a path of keys and list indices as ``a.b[0].c``."""
    text = ""
    for part in path:
        if isinstance(part, int):
            text += f"[{part}]"
        else:
            text += f".{part}" if text else str(part)
    return text


class Problem:
    """One problem found in an input: where it is and what was expected there."""

    __slots__ = ("message", "path")

    def __init__(self, path: Sequence[PathPart], message: str) -> None:
        self.path = tuple(path)
        self.message = message

    def render(self, source: str) -> str:
        where = printable(format_path(self.path))
        message, source = printable(self.message), printable(source)
        return f"{source}: {where}: {message}" if where else f"{source}: {message}"

    def __repr__(self) -> str:
        return f"Problem({format_path(self.path)!r}, {self.message!r})"


class InputError(Exception):
    """A file (level, trace, network, save) that cannot be used, with every problem found.

    Args:
        source: the file name as the user gave it, or a label such as ``<string>``.
        problems: what is wrong, each with its path inside the file.
    """

    def __init__(self, source: str, problems: Iterable[Problem]) -> None:
        self.source = source
        self.problems = list(problems)
        super().__init__(self.render())

    def render(self) -> str:
        """One line per problem, at most :data:`MAX_SHOWN` of them and a line counting the
        rest, so a file full of errors is still a few lines."""
        lines = [p.render(self.source) for p in self.problems[:MAX_SHOWN]]
        hidden = len(self.problems) - MAX_SHOWN
        if hidden > 0:
            more = "problem" if hidden == 1 else "problems"
            lines.append(f"{printable(self.source)}: and {hidden:,} more {more}")
        return "\n".join(lines)

    @property
    def first_line(self) -> str:
        return self.problems[0].render(self.source) if self.problems else printable(self.source)
