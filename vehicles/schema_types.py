"""Shared field types for every file schema (levels, networks, traces).

All schemas are pydantic models that forbid unknown keys, refuse NaN and infinities, and are
frozen, so a loaded spec can be shared and compared but never changed in place; edits make new
specs (``model_copy(update=...)``).
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

#: A finite real number; integers are accepted, strings and booleans are not.
Number = Annotated[float, Field(strict=True, allow_inf_nan=False)]
PositiveNumber = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0)]
NonNegativeNumber = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0)]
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
    """Base of every schema model: frozen, no unknown keys, finite numbers."""

    model_config = ConfigDict(
        extra="forbid", frozen=True, allow_inf_nan=False, populate_by_name=True
    )


def colour_rgb(colour: str) -> tuple[float, float, float]:
    """``#rrggbb`` as red, green and blue in [0, 1]."""
    return (
        int(colour[1:3], 16) / 255.0,
        int(colour[3:5], 16) / 255.0,
        int(colour[5:7], 16) / 255.0,
    )


def rgb_colour(rgb: tuple[float, float, float]) -> str:
    """Red, green and blue in [0, 1] as ``#rrggbb``."""
    r, g, b = (max(0, min(255, round(c * 255.0))) for c in rgb)
    return f"#{r:02x}{g:02x}{b:02x}"
