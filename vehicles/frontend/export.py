"""Exporting a replay as an animation: GIF (Pillow), MP4 or WebM (imageio with the ffmpeg that
imageio-ffmpeg ships), rendered off-screen, headless.

The replay is re-simulated (:class:`~vehicles.replay.playback.Playback`) and drawn with the
game's own :class:`~vehicles.frontend.view.WorldView` (intensity lines, trails) on a plain
surface, so no window or display is needed (SDL's dummy video driver is used when no display
is set). Frames are paced by simulated time: frame ``k`` shows the world once the run has
reached ``start + k * speed / fps`` seconds, so an animation of ``D`` simulated seconds has
``round(D * fps / speed)`` frames whatever the motion time step, at most :data:`MAX_FRAMES`.

Each frame goes to its writer as it is drawn (:mod:`vehicles.frontend.gif`,
:mod:`vehicles.frontend.video`), so memory stays flat however many frames there are, and the
file is written through :func:`vehicles.atomic.atomic_output`: a new temporary beside it, put in
place at the end, removed on an error or Ctrl+C and, after a crash, by the next write into the
folder; ffmpeg ends with the export.
"""

from __future__ import annotations

import itertools
import math
import os
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from vehicles.atomic import atomic_output
from vehicles.commands.objects import AddObject
from vehicles.errors import InputError, Problem
from vehicles.frontend.gif import GifStream
from vehicles.frontend.video import video_stream
from vehicles.replay.format import Replay

FORMATS = {".gif": "gif", ".mp4": "libx264", ".webm": "libvpx-vp9"}  # suffix: encoder
FOLLOW_ZOOM = 2.5  # a followed vehicle's view, times the zoom that fits the world
GIF_TICK_MS = 10  # GIF frame delays are whole hundredths of a second
GIF_COLOURS = 64  # palette entries per GIF frame
MAX_FPS = 120  # frames per second, at most
MAX_FRAMES = 100_000  # frames of one animation, at most (83 minutes at 20 per second)
MAX_SIDE = 4096  # pixels: the largest frame side accepted
MIN_SIDE = 64  # pixels: the smallest
VIDEO_BLOCK = 16  # pixels: MP4 and WebM frame sides are rounded to a multiple of this


@dataclass(frozen=True)
class ExportOptions:
    """What to render.

    Attributes:
        size: frame width and height, pixels.
        fps: frames per second of the animation.
        start: first motion step shown.
        stop: last motion step shown (None: the end of the recording).
        camera: ``"fit"`` (the whole world) or ``"follow:NAME"`` (centred on that object).
        speed: simulated seconds per second of animation.
        trails: draw the trails.
        lines: draw the sensors' and effectors' intensity lines.
    """

    size: tuple[int, int] = (640, 480)
    fps: int = 20
    start: int = 0
    stop: int | None = None
    camera: str = "fit"
    speed: float = 1.0
    trails: bool = True
    lines: bool = True

    @classmethod
    def from_args(cls, args: Any, replay: Replay) -> ExportOptions:
        """Options from the command line's ``export`` arguments, checked against the replay.

        Raises:
            InputError: a size, step range, camera or speed that does not fit.
        """
        source = "export"
        try:
            w, h = (int(p) for p in str(args.size).lower().split("x"))
        except ValueError:
            raise InputError(
                source, [Problem(("--size",), f"expected WIDTHxHEIGHT, got {args.size!r}")]
            ) from None
        options = cls(
            (w, h),
            args.fps,
            args.start,
            args.stop,
            args.camera,
            args.speed,
            not args.no_trails,
            not args.no_lines,
        )
        problems = options.problems(replay)
        if problems:
            raise InputError(source, problems)
        return options

    def problems(self, replay: Replay) -> list[Problem]:
        """What does not fit the replay."""
        problems = []
        if not all(MIN_SIDE <= side <= MAX_SIDE for side in self.size):
            problems.append(Problem(("--size",), f"each side from {MIN_SIDE} to {MAX_SIDE} pixels"))
        stop = self.last_step(replay)
        if not 0 <= self.start < stop:
            problems.append(
                Problem(("--start",), f"expected a step from 0 to below {stop}, got {self.start}")
            )
        if self.stop is not None and not 0 < self.stop <= replay.end_step:
            problems.append(
                Problem(("--stop",), f"expected a step up to {replay.end_step}, got {self.stop}")
            )
        if not 1 <= self.fps <= MAX_FPS:
            problems.append(Problem(("--fps",), f"expected 1 to {MAX_FPS} frames a second"))
        if not (math.isfinite(self.speed) and self.speed > 0):
            problems.append(Problem(("--speed",), f"expected a number above 0, got {self.speed}"))
        elif 0 <= self.start < stop and self.frame_count(replay) > MAX_FRAMES:
            problems.append(
                Problem(
                    ("--speed",),
                    f"{self.frame_count(replay):,} frames; an animation has at most"
                    f" {MAX_FRAMES:,}: raise --speed, lower --fps or export fewer steps",
                )
            )
        kind, _, name = self.camera.partition(":")
        known = {o.name for o in replay.level.vehicles} | {p.name for p in replay.level.props}
        added = {
            c.spec.get("name")
            for _, c in replay.commands
            if isinstance(c, AddObject) and c.kind == "vehicle"
        }
        if kind not in ("fit", "follow") or (kind == "follow" and name not in known | added):
            problems.append(
                Problem(
                    ("--camera",),
                    f"expected fit or follow:NAME (one of {', '.join(sorted(known))}),"
                    f" got {self.camera!r}",
                )
            )
        return problems

    def last_step(self, replay: Replay) -> int:
        return replay.end_step if self.stop is None else min(self.stop, replay.end_step)

    def frame_count(self, replay: Replay) -> int:
        """Frames of the animation: its simulated duration times the frame rate, over the
        speed (at the level's motion time step)."""
        seconds = (self.last_step(replay) - self.start) * replay.level.world.time_step
        return max(1, round(seconds * self.fps / self.speed))


def export(
    replay: Replay,
    out: str | Path,
    options: ExportOptions,
    progress: Callable[[int], None] | None = None,
) -> int:
    """Render a replay to ``out`` (.gif, .mp4 or .webm); returns the number of frames.

    Args:
        replay: the recorded run.
        out: the animation file to write.
        options: what to render.
        progress: called with the number of frames rendered so far.

    Raises:
        InputError: an unknown suffix, bad options, or a file that cannot be written.
    """
    suffix = Path(out).suffix.lower()
    if suffix not in FORMATS:
        raise InputError(str(out), [Problem((), f"expected a name ending in {', '.join(FORMATS)}")])
    problems = options.problems(replay)
    if problems:
        raise InputError("export", problems)
    frames = _render(replay, options, progress)
    # The first frame before the temporary: by then every import the rendering needs is done,
    # so a Ctrl+C from the moment the file appears meets Python's own handler (one arriving
    # during an import can be swallowed where exceptions are ignored, and the export go on).
    first = next(frames, None)
    if first is not None:
        frames = itertools.chain([first], frames)
    try:
        with atomic_output(out) as handle:
            if suffix == ".gif":
                return _write_gif(frames, handle, options.fps)
            return _write_video(frames, handle, options, FORMATS[suffix])
    except OSError as exc:
        reason = exc.strerror if exc.strerror else str(exc)
        raise InputError(str(out), [Problem((), f"cannot write it: {reason}")]) from None


def _render(
    replay: Replay, options: ExportOptions, progress: Callable[[int], None] | None
) -> Iterator[np.ndarray]:
    """Frames as ``(height, width, 3)`` uint8 arrays, one at a time."""
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    import pygame

    from vehicles.frontend.camera import Camera
    from vehicles.frontend.view import WorldView
    from vehicles.replay.playback import Playback

    size = options.size
    surface = pygame.Surface(size)
    camera = Camera(viewport=(0, 0, *size))
    playback = Playback(replay)
    playback.seek(options.start)
    stop = options.last_step(replay)
    count = options.frame_count(replay)
    start_time = playback.world.time
    view = None
    revision = None
    kind, _, followed = options.camera.partition(":")
    for k in range(count):
        due = start_time + k * options.speed / options.fps
        while playback.step < stop and playback.world.time < due - 1e-9:
            if view is not None:
                view.before_step()
            playback.advance()
            if view is not None and revision == (id(playback.world), playback.world.revision):
                view.after_step()
        if revision != (id(playback.world), playback.world.revision):
            view = WorldView(playback.world, camera)
            view.options.trails, view.options.ranges = options.trails, False
            view.options.sensor_lines = view.options.effector_lines = options.lines
            revision = (id(playback.world), playback.world.revision)
        camera.fit(playback.world.spec.size)
        if kind == "follow" and followed in playback.world.by_name:
            camera.zoom *= FOLLOW_ZOOM
            camera.centre = playback.world.pose(followed)[0]
        assert view is not None
        view.draw(surface)
        yield np.ascontiguousarray(pygame.surfarray.array3d(surface).transpose(1, 0, 2))
        if progress is not None:
            progress(k + 1)


def _write_gif(frames: Iterable[np.ndarray], handle: BinaryIO, fps: int) -> int:
    delay = max(GIF_TICK_MS, round(1000 / fps / GIF_TICK_MS) * GIF_TICK_MS)
    gif = GifStream(handle, delay, GIF_COLOURS)
    for frame in frames:
        gif.add(frame)
    gif.close()
    return gif.count


def _write_video(
    frames: Iterable[np.ndarray], handle: BinaryIO, options: ExportOptions, codec: str
) -> int:
    with video_stream(handle, options.size, options.fps, codec, VIDEO_BLOCK) as video:
        for frame in frames:
            video.add(frame)
    return video.count
