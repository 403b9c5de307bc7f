"""Frame time of the real render path, split into simulation and drawing.

Usage: ``python -m benchmarks.render [--vehicles N] [--frames F]``

Opens the play screen with the dummy video driver at 1280 x 720 on a crowd of N vehicles
(default 500) with trails, sensor lines, effector lines and ranges on and one vehicle selected,
runs at 1x for ``frames`` frames of 1/60 s each, and prints the median and 95th percentile of
the frame time, of the simulation (world steps) and of drawing (world view and widgets). The
last line is ``fps=<frames per second at the median frame time> p95_ms=<95th percentile>``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")

import numpy as np

from benchmarks.scenes import crowd_level
from vehicles.frontend.app import App
from vehicles.frontend.screens.play import PlayScreen

FRAME_SECONDS = 1 / 60
SCREEN = (1280, 720)
WARMUP_FRAMES = 30


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m benchmarks.render",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--vehicles", type=int, default=500)
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument(
        "--zoom",
        type=float,
        default=None,
        help="pixels per world unit (default: the whole world fitted)",
    )
    args = parser.parse_args(argv)
    app = App(SCREEN)
    level = crowd_level(args.vehicles).model_copy(update={"editable": True})
    screen = PlayScreen(app, level, "")
    app.switch(screen)
    options = screen.view.options
    options.trails = options.sensor_lines = options.effector_lines = options.ranges = True
    screen.select(screen.world.moving[0].name)
    if args.zoom is not None:
        screen.camera.zoom = args.zoom
    screen.clock.paused = False
    simulate, draw, total = [], [], []
    for frame in range(WARMUP_FRAMES + args.frames):
        start = time.perf_counter()
        screen.update(FRAME_SECONDS)
        app.manager.update(FRAME_SECONDS)
        middle = time.perf_counter()
        screen.draw(app.window)
        app.manager.draw_ui(app.window)
        end = time.perf_counter()
        if frame >= WARMUP_FRAMES:
            simulate.append((middle - start) * 1000)
            draw.append((end - middle) * 1000)
            total.append((end - start) * 1000)

    def p95(values: list[float]) -> float:
        return float(np.percentile(values, 95))

    print(
        f"vehicles={args.vehicles} frames={args.frames} at {SCREEN[0]}x{SCREEN[1]},"
        f" zoom {screen.camera.zoom:.3f} px per world unit"
    )
    for name, values in (("simulation", simulate), ("drawing", draw), ("frame", total)):
        print(f"{name:>10}: median {statistics.median(values):7.2f} ms   p95 {p95(values):7.2f} ms")
    print(f"fps={1000 / statistics.median(total):.1f} p95_ms={p95(total):.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
