"""The ghost of the future in the window: how often it follows a change being dragged, and what
that costs a frame.

Usage: ``python -m benchmarks.ghost_window [--level 10-narrow-gap] [--seconds 4]``

Opens a campaign level in the play screen with the dummy video driver at 1280 x 720, wires its
reference solution, plays 2 s, pauses, opens the network editor on the avoid node and types a
new avoid range into its field every frame (what dragging its slider does) for ``--seconds``
of real time, frames run back to back. Prints how many ghosts were made a second, the median
and longest ghost (wall clock, and this process's CPU time), and the median frame with and
without a ghost. The last line is ``ghost_window: level=NAME per_s=… ms=… cpu_ms=…
frame_ms=…``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")

from vehicles.campaign.entries import load_campaign
from vehicles.commands import SetNetwork
from vehicles.explain.ghost import Foresight
from vehicles.frontend.app import App
from vehicles.frontend.screens.play import PlayScreen
from vehicles.resources import CAMPAIGN_FILE

LEVEL = "10-narrow-gap"
PLAYED = 100  # motion steps played before the change (2 s)
RANGES = (20, 120)  # the avoid range typed, world units, one a frame round this span
FRAME_SECONDS = 1 / 60
SCREEN = (1280, 720)
MS = 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--level", default=LEVEL, help="a campaign level's name")
    parser.add_argument("--seconds", type=float, default=4.0, help="real seconds of dragging")
    args = parser.parse_args()
    entries = load_campaign(CAMPAIGN_FILE)
    index = next(i for i, e in enumerate(entries) if e.key.endswith(f"{args.level}.toml"))
    app = App(SCREEN)
    app.open_campaign(index)
    screen = app.screen
    assert isinstance(screen, PlayScreen)
    if screen.loop is not None:
        screen.loop.show_card(False)
    vehicle = screen.play.vehicle_to_wire()
    assert vehicle is not None
    screen.play.session.do(SetNetwork(vehicle, entries[index].solution, "blueprint"))
    screen.play.step(PLAYED)
    screen.open_editor(vehicle)
    editor = screen.editor
    assert editor is not None
    editor.selection.choose({"avoid"})
    app.frame(FRAME_SECONDS, [])
    cpu: list[float] = []
    ghost = Foresight.ghost

    def timed(self, *args, **kwargs):
        start = time.process_time()
        try:
            return ghost(self, *args, **kwargs)
        finally:
            cpu.append((time.process_time() - start) * MS)

    Foresight.ghost = timed
    ghosting = screen.foresee.ghosting
    walls, frames, plain, busy = [], [], [], []
    low, high = RANGES
    start, made, k = time.perf_counter(), ghosting.made, 0
    while time.perf_counter() - start < args.seconds:
        k += 1
        editor.fields.entries["range"].set_text(f"[0, {low + k % (high - low)}]")
        began = time.perf_counter()
        app.frame(FRAME_SECONDS, [])
        frames.append((time.perf_counter() - began) * MS)
        if ghosting.made != made:
            made = ghosting.made
            walls.append(ghosting.took * MS)
            busy.append(frames[-1])
        else:
            plain.append(frames[-1])
    elapsed = time.perf_counter() - start
    per_s = len(walls) / elapsed
    print(f"level {args.level}: {len(walls)} ghosts in {elapsed:.2f} s, {per_s:.1f} a second")
    print(f"ghost: median {statistics.median(walls):.1f} ms, longest {max(walls):.1f} ms,"
          f" median CPU {statistics.median(cpu):.1f} ms")  # fmt: skip
    without, with_one = statistics.median(plain), statistics.median(busy)
    print(f"frames: {len(frames) / elapsed:.0f} a second; median without a ghost {without:.1f}"
          f" ms, with one {with_one:.1f} ms")  # fmt: skip
    print(f"load (1, 5, 15 min): {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print(
        f"ghost_window: level={args.level} per_s={per_s:.1f} ms={statistics.median(walls):.1f}"
        f" cpu_ms={statistics.median(cpu):.1f} frame_ms={without:.1f}"
    )


if __name__ == "__main__":
    main()
