"""Shared field types for every file schema (levels, networks, traces).

All schemas are pydantic models that forbid unknown keys, refuse NaN and infinities, and are
frozen, so a loaded spec can be shared and compared but never changed in place; edits make new
specs (``model_copy(update=...)``).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, Self

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, StrictBool

from vehicles.limits import steps_problem

#: Every number a schema accepts is at most this in size, and every positive one at least
#: MIN_POSITIVE, so that products and quotients of them (force over mass, gain times signal)
#: stay finite; files are held to the same by vehicles.reading, typed values by these types.
MAX_MAGNITUDE = 1e9
MIN_POSITIVE = 1e-9


def _not_huge(value: float) -> float:
    # A validator rather than ge/le, so the editor does not take it for a slider's range.
    if abs(value) > MAX_MAGNITUDE:
        raise ValueError(f"expected a number of size at most {MAX_MAGNITUDE:g}, got {value:.3g}")
    return value


def _not_tiny(value: float) -> float:
    if value < MIN_POSITIVE:
        raise ValueError(f"expected a number of at least {MIN_POSITIVE:g}, got {value:g}")
    return value


_Finite = Field(strict=True, allow_inf_nan=False)
#: A finite real number; integers are accepted, strings and booleans are not.
Number = Annotated[float, _Finite, AfterValidator(_not_huge)]
PositiveNumber = Annotated[
    float, _Finite, Field(gt=0), AfterValidator(_not_huge), AfterValidator(_not_tiny)
]
NonNegativeNumber = Annotated[float, _Finite, Field(ge=0), AfterValidator(_not_huge)]
PositiveInt = Annotated[int, Field(strict=True, gt=0)]
#: A whole number of 0 or more (not a boolean, not 1.0).
Count = Annotated[int, Field(strict=True, ge=0)]
#: true or false, nothing else (not 0 or 1).
Flag = StrictBool


def _at_most_max_steps(value: int) -> int:
    problem = steps_problem(value)
    if problem:
        raise ValueError(problem)
    return value


#: A motion step or a number of them, within a run's limit (:data:`vehicles.limits.MAX_STEPS`).
Step = Annotated[int, Field(strict=True, ge=0), AfterValidator(_at_most_max_steps)]


def _whole_number(value: Any) -> Any:
    """Only a whole number can be a format version: ``true`` and ``1.0`` are not ``1``."""
    if type(value) is not int:
        shown = "a table" if isinstance(value, dict) else repr(value)
        raise ValueError(f"expected a whole number, got {shown}")
    return value


#: A file format's version 1, as a whole number.
Version1 = Annotated[Literal[1], BeforeValidator(_whole_number)]
#: A point or vector ``[x, y]`` in world units.
Vec2 = tuple[Number, Number]
NAME_PATTERN = r"^[A-Za-z_][A-Za-z0-9_\-]*$"
COLOUR_PATTERN = r"^#[0-9a-fA-F]{6}$"
HASH_PATTERN = r"^[0-9a-f]{64}$"  # a SHA-256 hex digest (World.state_hash)
#: What to type, in a player's words, where a text does not match a pattern.
PATTERN_HINTS = {
    NAME_PATTERN: "use letters, digits, _ and -, starting with a letter or _ (for example"
    " left_eye)",
    COLOUR_PATTERN: "use #rrggbb, for example #ff8800",
    HASH_PATTERN: "expected a state hash, 64 hexadecimal digits (0-9, a-f)",
}
#: An identifier: a sensor, effector, node, object or blueprint name.
Name = Annotated[str, Field(pattern=NAME_PATTERN, max_length=64)]
#: A colour as ``#rrggbb``.
Colour = Annotated[str, Field(pattern=COLOUR_PATTERN)]


class Spec(BaseModel):
    """Base of every schema model: frozen, no unknown keys, finite numbers.

    A frozen spec is never changed, so a deep copy of it is the spec itself: a copy of a world
    (:meth:`vehicles.world.world.World.copy`) shares its level, blueprints and networks with
    the original instead of copying them (most of the time such a copy took).
    """

    model_config = ConfigDict(
        extra="forbid", frozen=True, allow_inf_nan=False, populate_by_name=True
    )

    def __deepcopy__(self, memo: dict[int, Any] | None = None) -> Self:
        return self


def colour_rgb(colour: str) -> tuple[float, float, float]:
    """``#rrggbb`` as red, green and blue in [0, 1]."""
    return (
        int(colour[1:3], 16) / 255.0,
        int(colour[3:5], 16) / 255.0,
        int(colour[5:7], 16) / 255.0,
    )


def rgb_colour(rgb: tuple[float, float, float]) -> str:
    """Red, green and blue in [0, 1] as ``#rrggbb``; values outside are clamped, and a value
    that is not a number counts as 0."""
    r, g, b = (round(min(1.0, max(0.0, c)) * 255.0) if c == c else 0 for c in rgb)
    return f"#{r:02x}{g:02x}{b:02x}"
