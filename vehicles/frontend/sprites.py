"""Small pictures drawn once by pygame and stamped many times: vehicle discs and part icons.

A crowd of vehicles is a few thousand equal discs and icons a frame. Drawing each with
``pygame.draw`` costs a Python call apiece; instead each distinct picture (a disc of one colour
and radius, a sensor's eye, a motor's square) is drawn once, by the same ``pygame.draw`` calls,
on a small colour-keyed surface, and every copy is stamped in one call
(:func:`vehicles.frontend.raster.stamp_pictures`), which copies only the painted pixels.
pygame's drawing truncates centres, corners and radii to whole pixels, so a picture drawn at a
whole pixel and stamped at the truncated point gives the same pixels (``tests/test_raster.py``
checks it).
"""

from __future__ import annotations

from collections.abc import Callable, Hashable

import numpy as np
import pygame

from vehicles.frontend.raster import Sprite

MAX_SPRITES = 512  # pictures kept before the cache starts again (zooming makes new radii)
# A picture's background is a colour key (the stamping copies only the other pixels),
# the first of these that the picture does not paint.
KEY_COLOURS = ((255, 0, 255), (0, 255, 1), (1, 2, 3))

Colour = tuple[int, int, int]
Painter = Callable[[pygame.Surface], None]


class SpriteCache:
    """Pictures by key, painted the first time they are asked for."""

    def __init__(self) -> None:
        self._sprites: dict[Hashable, Sprite] = {}

    def get(self, key: Hashable, size: int, colours: tuple[Colour, ...], paint: Painter) -> Sprite:
        """The picture for ``key``: a transparent square ``size`` pixels across that
        ``paint`` draws on in ``colours``, the first time only."""
        sprite = self._sprites.get(key)
        if sprite is None:
            if len(self._sprites) >= MAX_SPRITES:
                self._sprites.clear()
            picture = pygame.Surface((size, size))
            background = next(c for c in KEY_COLOURS if c not in colours)
            picture.fill(background)
            paint(picture)
            picture.set_colorkey(background)
            sprite = Sprite(picture)
            self._sprites[key] = sprite
        return sprite

    def disc(
        self, colour: Colour, radius: int, edge: Colour | None = None, edge_width: int = 1
    ) -> Sprite:
        """A filled circle of ``radius`` whole pixels centred on pixel ``(radius + 1,
        radius + 1)`` (``pygame.draw.circle``), with an outline in ``edge`` if given."""

        def paint(surface: pygame.Surface) -> None:
            centre = (radius + 1, radius + 1)
            pygame.draw.circle(surface, colour, centre, radius)
            if edge is not None:
                pygame.draw.circle(surface, edge, centre, radius, edge_width)

        key = ("disc", colour, radius, edge, edge_width)
        return self.get(key, 2 * radius + 3, (colour, edge or colour), paint)

    def square(self, colour: Colour, side: int, edge: Colour) -> Sprite:
        """A filled square of ``side`` pixels from pixel ``(0, 0)``, outlined in ``edge``."""

        def paint(surface: pygame.Surface) -> None:
            box = (0, 0, side, side)
            surface.fill(colour, box)
            pygame.draw.rect(surface, edge, box, 1)

        return self.get(("square", colour, side, edge), side, (colour, edge), paint)


def disc_corners(centres: np.ndarray, radius: np.ndarray | int) -> np.ndarray:
    """``(N, 2)`` top-left pixels to stamp :meth:`SpriteCache.disc` pictures of ``radius``
    whole pixels so that their centres fall where ``pygame.draw.circle`` puts ``centres``
    (screen pixels, floats)."""
    return np.trunc(centres).astype(np.int64) - (np.asarray(radius, dtype=np.int64) + 1)[..., None]
