"""The game's preparing worker (``python -m vehicles.frontend.worker``): the simulation's
kernels, as :mod:`vehicles.preparation`'s worker prepares them, and then the window's drawing
kernels (:func:`vehicles.frontend.raster.prepare_kernels`), in one process and one list of
parts, so that nothing is left to compile when a level opens.

It says its lines as that worker does (see :mod:`vehicles.preparation`); ``--tiny`` prepares
one small kernel only, as there.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")  # its standard output is for its lines


def main(argv: Sequence[str] | None = None) -> int:
    """The worker, with the drawing kernels as its last part."""
    from vehicles.frontend import raster
    from vehicles.preparation import main as prepare_main

    return prepare_main(argv, also=[("drawing", raster.prepare_kernels)])


if __name__ == "__main__":
    sys.exit(main())
