"""Shared field types for every file schema (levels, networks, traces).

All schemas are pydantic models that forbid unknown keys, refuse NaN and infinities, and are
frozen, so a loaded spec can be shared and compared but never changed in place; edits make new
specs (``model_copy(update=...)``).
"""

from __future__ import annotations

from typing import Annotated, Any, Self

from pydantic import AfterValidator, BaseModel, ConfigDict, Field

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
#: A point or vector ``[x, y]`` in world units.
Vec2 = tuple[Number, Number]
NAME_PATTERN = r"^[A-Za-z_][A-Za-z0-9_\-]*$"
COLOUR_PATTERN = r"^#[0-9a-fA-F]{6}$"
#: What to type, in a player's words, where a text does not match a pattern.
PATTERN_HINTS = {
    NAME_PATTERN: "use letters, digits, _ and -, starting with a letter or _ (for example"
    " left_eye)",
    COLOUR_PATTERN: "use #rrggbb, for example #ff8800",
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
