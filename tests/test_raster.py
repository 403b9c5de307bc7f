"""The batched drawing gives exactly the pixels of pygame's own one-at-a-time drawing."""

import os
import subprocess
import sys

import numpy as np
import pygame
import pytest

from vehicles.frontend.raster import draw_segments, stamp_pictures
from vehicles.frontend.sprites import SpriteCache, disc_corners

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

SIZE = (120, 90)
BACKGROUND = (18, 20, 28)
CLIP = pygame.Rect(10, 5, 90, 70)
CASES = 300  # random scenes per test


def _pair(clip: pygame.Rect | None) -> tuple[pygame.Surface, pygame.Surface]:
    surfaces = pygame.Surface(SIZE), pygame.Surface(SIZE)
    for s in surfaces:
        s.fill(BACKGROUND)
        s.set_clip(clip)
    return surfaces


def _same(a: pygame.Surface, b: pygame.Surface) -> bool:
    return bool(np.array_equal(pygame.surfarray.array2d(a), pygame.surfarray.array2d(b)))


@pytest.mark.parametrize("width", [1, 2, 3, 4])
def test_segments_are_pygames_lines(width):
    """Segments of any slope, points, off-surface and clipped ends: the pixels of
    ``pygame.draw.line`` drawn in the same order."""
    rng = np.random.default_rng(width)
    drawn = 0
    for case in range(CASES):
        count = int(rng.integers(1, 6))
        start = rng.uniform(-40, 160, (count, 2))
        end = start if case % 7 == 0 else start + rng.uniform(-30, 30, (count, 2))
        colours = rng.integers(1, 256, (count, 3))
        ours, theirs = _pair(CLIP if case % 2 else None)
        for a, b, c in zip(start.tolist(), end.tolist(), colours.tolist(), strict=True):
            pygame.draw.line(theirs, c, a, b, width)
        draw_segments(ours, start, end, colours, width)
        assert _same(ours, theirs), f"case {case}: {start.tolist()} to {end.tolist()}"
        drawn += not _same(theirs, _pair(None)[0])
    assert drawn > CASES // 2  # most scenes drew something to compare


def test_discs_with_noses_are_circles_then_lines_in_turn():
    """Vehicle discs (of several colours and radii) each followed by its nose line: the pixels
    of ``pygame.draw.circle`` then ``pygame.draw.line`` per vehicle, later over earlier."""
    rng = np.random.default_rng(7)
    cache = SpriteCache()
    for case in range(CASES):
        count = 6
        centre = rng.uniform(-10, 130, (count, 2))
        radius = rng.uniform(2.0, 16.0, count)
        angle = rng.uniform(0, 2 * np.pi, count)
        nose = centre + np.stack((np.cos(angle), np.sin(angle)), axis=1) * radius[:, None]
        colours = [tuple(int(v) for v in rng.integers(0, 256, 3)) for _ in range(count)]
        ours, theirs = _pair(CLIP if case % 2 else None)
        for c, p, q, r in zip(colours, centre.tolist(), nose.tolist(), radius, strict=True):
            pygame.draw.circle(theirs, c, p, r)
            pygame.draw.line(theirs, BACKGROUND, p, q, 2)
        whole = radius.astype(np.int64)
        pictures = [cache.disc(c, int(r)) for c, r in zip(colours, whole, strict=True)]
        stamp_pictures(
            ours,
            pictures,
            np.arange(count),
            disc_corners(centre, whole),
            then=(centre, nose, BACKGROUND, 2),
        )
        assert _same(ours, theirs), f"case {case}"


def test_icons_are_pygames_outlined_circles_and_squares():
    """A sensor's eye (outlined circle) and a motor's square, stamped: the pixels of the
    ``pygame.draw`` calls (squares kept inside the clip, where pygame's outline of a clipped
    rectangle would move onto the clip's edge)."""
    rng = np.random.default_rng(3)
    cache = SpriteCache()
    eye, square = (120, 220, 255), (255, 150, 60)
    edge, radius, side = (10, 12, 16), 4, 8
    for case in range(CASES):
        at = rng.uniform(-10, 130, (5, 2))
        ours, theirs = _pair(CLIP if case % 2 else None)
        for p in at.tolist():
            pygame.draw.circle(theirs, eye, p, radius)
            pygame.draw.circle(theirs, edge, p, radius, 1)
        picture = cache.disc(eye, radius, edge)
        stamp_pictures(ours, [picture], np.zeros(5, dtype=np.int64), disc_corners(at, radius))
        assert _same(ours, theirs), f"eyes, case {case}"
        inside = rng.uniform(CLIP.left + side, CLIP.right - side, (5, 2))
        inside[:, 1] = rng.uniform(CLIP.top + side, CLIP.bottom - side, 5)
        for p in inside.tolist():
            box = (p[0] - side / 2, p[1] - side / 2, side, side)
            theirs.fill(square, box)
            pygame.draw.rect(theirs, edge, box, 1)
        corners = np.trunc(inside - side / 2).astype(np.int64)
        picture = cache.square(square, side, edge)
        stamp_pictures(ours, [picture], np.zeros(5, dtype=np.int64), corners)
        assert _same(ours, theirs), f"squares, case {case}"


COLD_DRAW = """
import numpy as np, pygame
from vehicles.frontend.raster import draw_segments, stamp_pictures
from vehicles.frontend.sprites import SpriteCache, disc_corners
pygame.display.init()
window = pygame.display.set_mode((200, 200))
at = np.array([[20.0, 20.0], [60.0, 50.0]])
draw_segments(window, at, at + 15, np.array([200, 100, 50]), 2)
disc = SpriteCache().disc((200, 100, 50), 5)
stamp_pictures(window, [disc], np.zeros(2, dtype=np.int64), disc_corners(at, 5),
               then=(at, at + 5, (1, 2, 3), 2))
window.blit(pygame.Surface((10, 10)), (0, 0))  # refused if the drawing left it locked
print(window.get_locked())
"""


def test_drawing_leaves_the_surface_unlocked_when_the_kernels_compile(tmp_path):
    """The first drawing ever compiles the kernels (an empty numba cache); the window must
    not stay locked afterwards, or pygame refuses every later blit onto it."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path), "SDL_VIDEODRIVER": "dummy"}
    run = subprocess.run(
        [sys.executable, "-c", COLD_DRAW], env=env, capture_output=True, text=True, check=False
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.split()[-1] == "False"
