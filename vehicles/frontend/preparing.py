"""The window's first-run wait: while the simulation's kernels compile (once, see
:mod:`vehicles.prepare`), the window says so, with what is being prepared and how far along.

Compiling runs on a worker thread so the window keeps answering (it can be moved or closed);
nothing else happens until it is done. Once the kernels are cached this costs one look at
numba's cache index files.
"""

from __future__ import annotations

import threading

import pygame

from vehicles.prepare import needs_preparing, prepare

TITLE = "Vehicles: preparing (first run)"
BACKGROUND = (18, 22, 30)
TEXT = (220, 226, 235)
REDRAWS_PER_SECOND = 10


def prepare_in_window(window: pygame.Surface, title: str) -> bool:
    """Prepare the kernels if this is the first run, saying so in ``window``.

    Args:
        window: the display surface.
        title: the window title to put back afterwards.

    Returns:
        False if the player closed the window meanwhile.
    """
    if not needs_preparing():
        return True
    status = {"line": "preparing the simulation (first run only)", "done": False}

    def report(done: int, total: int, what: str) -> None:
        status["line"] = f"preparing the simulation (first run only): {what} ({done}/{total})"

    def work() -> None:
        try:
            prepare(report)
        finally:
            status["done"] = True

    worker = threading.Thread(target=work, name="prepare", daemon=True)
    worker.start()
    pygame.display.set_caption(TITLE)
    font = pygame.font.Font(None, 28)
    clock = pygame.time.Clock()
    open_ = True
    while not status["done"]:
        for event in pygame.event.get():
            if event.type == pygame.QUIT:
                open_ = False
        window.fill(BACKGROUND)
        text = font.render(str(status["line"]), True, TEXT)
        window.blit(text, text.get_rect(center=window.get_rect().center))
        pygame.display.flip()
        clock.tick(REDRAWS_PER_SECOND)
    worker.join()
    pygame.display.set_caption(title)
    return open_
