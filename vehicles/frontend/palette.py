"""Colour qualities (``#rrggbb`` strings) as RGB arrays, for drawing many objects at once.

Objects carry their colour as a string that colour effectors change while the world runs, so
the view reads it every frame; :class:`Palette` remembers each string's RGB, so a frame costs
one dictionary look-up per object instead of parsing a colour.
"""

from __future__ import annotations

import numpy as np
import pygame

MAX_COLOURS = 4096  # strings remembered before the palette starts again


class Palette:
    """RGB of colour strings, remembered."""

    def __init__(self) -> None:
        self._rgb: dict[str, tuple[int, int, int]] = {}
        self._last: tuple[list[str], np.ndarray] = ([], np.zeros((0, 3), dtype=np.int64))

    def rgb(self, colour: str) -> tuple[int, int, int]:
        """The ``(r, g, b)`` (0 to 255) of a colour string pygame understands."""
        known = self._rgb.get(colour)
        if known is None:
            if len(self._rgb) >= MAX_COLOURS:
                self._rgb.clear()
            c = pygame.Color(colour)
            known = (c.r, c.g, c.b)
            self._rgb[colour] = known
        return known

    def array(self, colours: list[str]) -> np.ndarray:
        """``(N, 3)`` int RGB of ``N`` colour strings (the same array as last time when they
        are the same strings: do not write to it)."""
        last, known = self._last
        if colours == last:  # mostly the very same string objects: quick to compare
            return known
        rgb = [self.rgb(c) for c in colours]
        array = np.array(rgb, dtype=np.int64).reshape(len(rgb), 3)
        self._last = (colours, array)
        return array
