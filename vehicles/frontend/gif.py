"""A GIF written frame by frame as frames come, so memory stays flat however long the animation.

Pillow's ``save(save_all=True)`` holds every frame until the end (to merge and compare them);
this writer uses Pillow's own encoder one frame at a time instead
(``GifImagePlugin.getheader`` and ``getdata``): the header, with the first frame's palette as the
global one and a loop forever, then each frame quantised to its own palette of ``colours``
entries, cropped to the box that changed since the frame before (an unchanged frame is one
pixel), each shown for ``delay_ms``. Only the previous frame is kept.
"""

from __future__ import annotations

from typing import BinaryIO

import numpy as np
from PIL import GifImagePlugin, Image

GIF_TRAILER = b";"  # the byte that ends a GIF file


class GifStream:
    """Frames into an open binary file, as a looping GIF.

    Args:
        handle: where the GIF goes.
        delay_ms: how long each frame shows, milliseconds (GIF keeps hundredths).
        colours: palette entries per frame, at most 256.
    """

    def __init__(self, handle: BinaryIO, delay_ms: int, colours: int) -> None:
        self.handle = handle
        self.delay_ms = delay_ms
        self.colours = colours
        self.count = 0
        self._previous: np.ndarray | None = None

    def add(self, frame: np.ndarray) -> None:
        """Append one ``(height, width, 3)`` uint8 frame."""
        previous = self._previous
        self._previous = frame
        image = Image.fromarray(frame)
        if previous is None:
            first = image.quantize(self.colours, method=Image.Quantize.MEDIANCUT)
            header, _ = GifImagePlugin.getheader(first, info={"loop": 0})
            self.handle.write(b"".join(header))
            self._write(first, (0, 0), local_palette=False)
            return
        x0, y0, x1, y1 = _changed_box(previous, frame)
        part = image.crop((x0, y0, x1, y1))
        self._write(part.quantize(self.colours, method=Image.Quantize.MEDIANCUT), (x0, y0))

    def close(self) -> None:
        """End the file (the handle stays open)."""
        self.handle.write(GIF_TRAILER)

    def _write(
        self, image: Image.Image, offset: tuple[int, int], local_palette: bool = True
    ) -> None:
        data = GifImagePlugin.getdata(
            image, offset, duration=self.delay_ms, include_color_table=local_palette
        )
        self.handle.write(b"".join(data))
        self.count += 1


def _changed_box(before: np.ndarray, after: np.ndarray) -> tuple[int, int, int, int]:
    """The smallest ``(x0, y0, x1, y1)`` box holding every pixel that differs (one pixel at
    the corner when none does)."""
    changed = np.any(before != after, axis=2)
    rows, cols = np.flatnonzero(changed.any(axis=1)), np.flatnonzero(changed.any(axis=0))
    if rows.size == 0:
        return 0, 0, 1, 1
    return int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1
