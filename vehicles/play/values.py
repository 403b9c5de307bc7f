"""Values a player types: one parser and one way of showing a value, for every field.

A field shows a value as text (:func:`show_value`) and reads the player's text back as a value
of the kind it showed (:func:`parse_value`), so that ``parse_value(show_value(v), v) == v`` for
every value of these kinds: ``true`` and ``false``; whole and real numbers (finite); names and
other text; ``None``, shown blank (an optional field); and lists or tuples of any of them,
nested (``[0, 200]``, ``[avoid, seek]``, ``[[0, 0], [1, 1]]``). In a list a name is written
bare; text that would not read back bare (empty, with a comma, a bracket or a leading quote,
or with spaces at its ends) is written in double quotes, as JSON writes it, and JSON's quoted
form is read everywhere (``["avoid", "seek"]``).

:func:`parse_number` reads one number within bounds. :func:`example_for` and
:func:`optional_in` read a field's kind from its JSON schema (pydantic's
``model_json_schema``), for a field whose value is ``None`` now.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal, overload

#: What a field holds: bool, int, float, str, None, or a list or tuple of values.
Value = Any
LIST_OPEN, LIST_CLOSE, SEPARATOR, QUOTE = "[", "]", ",", '"'
TRUE, FALSE = "true", "false"
_BARE_STOPS = frozenset((LIST_OPEN, LIST_CLOSE, SEPARATOR))
_SCHEMA_EXAMPLES: dict[str, Value] = {"boolean": False, "integer": 0, "number": 0.0, "string": ""}


@overload
def parse_number(
    text: str, low: float | None = None, high: float | None = None, *, whole: Literal[True]
) -> int: ...


@overload
def parse_number(
    text: str,
    low: float | None = None,
    high: float | None = None,
    whole: Literal[False] = False,
) -> float: ...


def parse_number(
    text: str, low: float | None = None, high: float | None = None, whole: bool = False
) -> float | int:
    """A number typed by the player, or ValueError with a reason to show them.

    Args:
        text: what the player typed.
        low: the smallest value allowed, or None.
        high: the largest value allowed, or None.
        whole: read a whole number (``int``), else a real one (``float``).
    """
    try:
        value = int(text) if whole else float(text)
    except ValueError:
        kind = "a whole number" if whole else "a number"
        raise ValueError(f"{text!r} is not {kind}") from None
    if not math.isfinite(value):
        raise ValueError(f"{text!r} is not a finite number")
    if low is not None and value < low:
        raise ValueError(f"{value:g} is below {low:g}")
    if high is not None and value > high:
        raise ValueError(f"{value:g} is above {high:g}")
    return value


def show_value(value: Value) -> str:
    """What a field shows for ``value`` (blank for None); :func:`parse_value` reads it back."""
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False) if _quoted_alone(value) else value
    return _shown(value)


def parse_value(
    text: str, current: Value, *, optional: bool = False, example: Value = None
) -> Value:
    """The player's text as a value of the same kind as the one the field holds.

    Args:
        text: what the player typed.
        current: the field's value; its kind is the kind read (a real number field reads
            ``3`` as ``3.0``, a list's elements are read as its elements are).
        optional: blank text reads as None (the schema allows the field to be left out).
        example: a value of the field's kind, read by when ``current`` is None (see
            :func:`example_for`); with neither, the text's own kind (a number, true or
            false, a list in brackets, else text).

    Raises:
        ValueError: with a reason to show the player.
    """
    stripped = text.strip()
    if not stripped:
        if optional or current is None:
            return None
        raise ValueError("a value is needed")
    kind = current if current is not None else example
    if isinstance(kind, list | tuple):
        items = _Reader(stripped).items()
        single = len(items) == 1 and isinstance(items[0], list)
        whole = single and _raw_depth(items[0]) >= _depth(kind)
        return _as_kind(items[0] if whole else items, kind)
    if isinstance(kind, str):
        return _text(stripped)
    if kind is None:
        items = _Reader(stripped).items()
        return _as_kind(items if len(items) > 1 else items[0], None)
    return _atom(_Atom(stripped, quoted=False), kind)


def example_for(schema: Mapping[str, Any]) -> Value:
    """A value of the kind a JSON-schema property describes: the first kind of an ``anyOf``
    that is not null, elements for an array; None when the kind cannot be told (an object).
    """
    for branch in schema.get("anyOf", ()):
        if branch.get("type") != "null":
            return example_for(branch)
    kind = schema.get("type")
    if kind == "array":
        if "prefixItems" in schema:
            return [example_for(item) for item in schema["prefixItems"]]
        items = schema.get("items")
        return [example_for(items)] if isinstance(items, Mapping) else []
    return _SCHEMA_EXAMPLES.get(str(kind))


def optional_in(schema: Mapping[str, Any]) -> bool:
    """Whether a JSON-schema property may be left out: it allows null."""
    return any(branch.get("type") == "null" for branch in schema.get("anyOf", ()))


# -- showing ----------------------------------------------------------------------------------


def _shown(value: Value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return TRUE if value else FALSE
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        shortest = repr(value)  # the shortest text that reads back as the same float
        return shortest.removesuffix(".0")
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False) if _quoted_in_list(value) else value
    if isinstance(value, list | tuple):
        return LIST_OPEN + ", ".join(_shown(v) for v in value) + LIST_CLOSE
    raise TypeError(f"a field cannot show {type(value).__name__} values")


def _quoted_alone(text: str) -> bool:
    """Whether text standing alone in a field must be quoted to read back as itself."""
    return not text or text != text.strip() or text.startswith(QUOTE)


def _quoted_in_list(text: str) -> bool:
    """Whether text in a list must be quoted to read back as itself."""
    return _quoted_alone(text) or any(c in _BARE_STOPS for c in text)


# -- reading ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Atom:
    """One value of a list as typed, before its kind is known."""

    text: str
    quoted: bool


_Raw = _Atom | list[Any]  # an atom or a list of raws


class _Reader:
    """Reads comma-separated values, nested in brackets, from the player's text."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.at = 0

    def items(self) -> list[_Raw]:
        """The values at the top level of the text (one, or several between commas)."""
        return self._sequence(closing=None)

    def _peek(self) -> str | None:
        while self.at < len(self.text) and self.text[self.at].isspace():
            self.at += 1
        return self.text[self.at] if self.at < len(self.text) else None

    def _sequence(self, closing: str | None) -> list[_Raw]:
        values: list[_Raw] = []
        if closing is not None and self._peek() == closing:
            self.at += 1
            return values
        while True:
            values.append(self._value())
            following = self._peek()
            if following == SEPARATOR:
                self.at += 1
            elif following == closing:
                self.at += 1
                return values
            elif following is None:
                raise ValueError(f"{self.text!r} has a [ without its ]")
            elif following == LIST_CLOSE:
                raise ValueError(f"{self.text!r} has a ] without its [")
            else:
                rest = self.text[self.at :]
                raise ValueError(f"{self.text!r} needs a comma before {rest!r}")

    def _value(self) -> _Raw:
        first = self._peek()
        if first == LIST_OPEN:
            self.at += 1
            return self._sequence(closing=LIST_CLOSE)
        if first == QUOTE:
            try:
                value, self.at = json.JSONDecoder().raw_decode(self.text, self.at)
            except json.JSONDecodeError:
                raise ValueError(f"{self.text!r} has a quote without its end") from None
            return _Atom(str(value), quoted=True)
        start = self.at
        while self.at < len(self.text) and self.text[self.at] not in _BARE_STOPS:
            self.at += 1
        bare = self.text[start : self.at].strip()
        if not bare:
            raise ValueError(f"{self.text!r} has a value missing (two commas, or a bracket)")
        return _Atom(bare, quoted=False)


def _text(stripped: str) -> str:
    """Text standing alone in a field: as typed, or JSON's quoted form read."""
    if not stripped.startswith(QUOTE):
        return stripped
    try:
        value, end = json.JSONDecoder().raw_decode(stripped)
    except json.JSONDecodeError:
        raise ValueError(f"{stripped!r} has a quote without its end") from None
    if end != len(stripped) or not isinstance(value, str):
        raise ValueError(f"{stripped!r} has more after its closing quote")
    return value


def _depth(value: Value) -> float:
    """How deeply a value's lists nest: 0 for one value, 1 for a flat list, ..."""
    if not isinstance(value, list | tuple):
        return 0
    return 1 + max((_depth(v) for v in value), default=0)


def _raw_depth(raw: _Raw) -> float:
    """As :func:`_depth`, for what was typed; an empty list fits any depth."""
    if not isinstance(raw, list):
        return 0
    if not raw:
        return math.inf
    return 1 + max(_raw_depth(r) for r in raw)


def _typed_again(raw: _Raw) -> str:
    """What was typed, for a message."""
    if isinstance(raw, list):
        return LIST_OPEN + ", ".join(_typed_again(r) for r in raw) + LIST_CLOSE
    return json.dumps(raw.text) if raw.quoted else raw.text


def _as_kind(raw: _Raw, kind: Value) -> Value:
    """What was typed as a value of the kind of ``kind`` (None: its own kind)."""
    if isinstance(kind, list | tuple):
        if not isinstance(raw, list):
            like = show_value(kind) if kind else "[1, 2]"
            raise ValueError(f"{_typed_again(raw)!r} is not a list like {like}")
        values = [_as_kind(r, _element(kind, k)) for k, r in enumerate(raw)]
        return tuple(values) if isinstance(kind, tuple) else values
    if isinstance(raw, list):
        if kind is None:
            return [_as_kind(r, None) for r in raw]
        raise ValueError(f"{_typed_again(raw)!r} is a list; one value is needed here")
    return _atom(raw, kind)


def _element(kind: list[Value] | tuple[Value, ...], k: int) -> Value:
    """The kind of a list's ``k``-th element: that of the element shown there, or of the last
    one for an element added (a point, a group); None for an empty list."""
    return kind[min(k, len(kind) - 1)] if kind else None


def _atom(atom: _Atom, kind: Value) -> Value:
    """One typed value as the kind of ``kind`` (None: a number, true or false, else text)."""
    if isinstance(kind, bool):
        word = atom.text.lower()
        if word not in (TRUE, FALSE):
            raise ValueError(f"{atom.text!r} is not true or false")
        return word == TRUE
    if isinstance(kind, int):
        return parse_number(atom.text, whole=True)
    if isinstance(kind, float):
        return parse_number(atom.text)
    if isinstance(kind, str) or atom.quoted:
        return atom.text
    return _own_kind(atom.text)


def _own_kind(text: str) -> Value:
    """A bare value read by its look: true or false, a whole or real number, else text."""
    if text.lower() in (TRUE, FALSE):
        return text.lower() == TRUE
    try:
        return parse_number(text, whole=True)
    except ValueError:
        pass
    try:
        return parse_number(text)
    except ValueError:
        return text
