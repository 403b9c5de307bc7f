"""What a player types in a field, read as a value (placeholder until the editor's parser)."""

from __future__ import annotations

from typing import Literal, overload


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
    """A number typed by the player, or ValueError with a reason to show them."""
    try:
        value = int(text) if whole else float(text)
    except ValueError:
        kind = "a whole number" if whole else "a number"
        raise ValueError(f"{text!r} is not {kind}") from None
    if value != value or value in (float("inf"), float("-inf")):
        raise ValueError(f"{text!r} is not a finite number")
    if low is not None and value < low:
        raise ValueError(f"{value:g} is below {low:g}")
    if high is not None and value > high:
        raise ValueError(f"{value:g} is above {high:g}")
    return value


def parse_value(text: str, current: object) -> object:
    """The player's text as a value of the same kind as the current one."""
    text = text.strip()
    if isinstance(current, bool):
        if text.lower() not in ("true", "false"):
            raise ValueError(f"{text!r} is not true or false")
        return text.lower() == "true"
    if isinstance(current, int | float):
        return parse_number(text)
    if isinstance(current, list):
        parts = [p.strip() for p in text.replace("[", "").replace("]", "").split(",")]
        if len(parts) != len(current):
            raise ValueError(f"expected {len(current)} values separated by commas")
        return [parse_value(p, c) for p, c in zip(parts, current, strict=True)]
    return text
