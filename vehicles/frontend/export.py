"""Exporting a replay as an animation: GIF (Pillow), MP4 or WebM (imageio with the ffmpeg that
imageio-ffmpeg ships), rendered off-screen, headless.

The replay is re-simulated (:class:`~vehicles.replay.playback.Playback`) and drawn with the
game's own :class:`~vehicles.frontend.view.WorldView` (intensity lines, trails) on a plain
surface, so no window or display is needed (SDL's dummy video driver is used when no display
is set). Frames are paced by simulated time: frame ``k`` shows the world once the run has
reached ``start + k * speed / fps`` seconds, so an animation of ``D`` simulated seconds has
``round(D * fps / speed)`` frames whatever the motion time step.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from vehicles.commands.objects import AddObject
from vehicles.errors import InputError, Problem
from vehicles.replay.format import Replay

FORMATS = {".gif": "gif", ".mp4": "libx264", ".webm": "libvpx-vp9"}  # suffix: encoder
FOLLOW_ZOOM = 2.5  # a followed vehicle's view, times the zoom that fits the world
GIF_TICK_MS = 10  # GIF frame delays are whole hundredths of a second
GIF_COLOURS = 64  # palette entries per GIF frame
MAX_SIDE = 4096  # pixels: the largest frame side accepted
MIN_SIDE = 64  # pixels: the smallest
VIDEO_BLOCK = 16  # pixels: MP4 and WebM frame sides are rounded to a multiple of this
VIDEO_QUALITY = 7  # imageio's ffmpeg quality, 0 to 10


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
        if not (math.isfinite(self.speed) and self.speed > 0):
            problems.append(Problem(("--speed",), f"expected a number above 0, got {self.speed}"))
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
    try:
        if suffix == ".gif":
            count = _write_gif(frames, out, options.fps)
        else:
            count = _write_video(frames, out, options.fps, FORMATS[suffix])
    except OSError as exc:
        raise InputError(str(out), [Problem((), f"cannot write it: {exc}")]) from None
    return count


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


def _write_gif(frames: Iterable[np.ndarray], out: str | Path, fps: int) -> int:
    from PIL import Image

    images = [
        Image.fromarray(f).quantize(GIF_COLOURS, method=Image.Quantize.MEDIANCUT) for f in frames
    ]
    delay = max(GIF_TICK_MS, round(1000 / fps / GIF_TICK_MS) * GIF_TICK_MS)
    tmp = Path(out).with_name(f".{Path(out).name}.tmp.gif")
    try:
        images[0].save(
            tmp, save_all=True, append_images=images[1:], duration=delay, loop=0, optimize=True
        )
        os.replace(tmp, out)
    finally:
        tmp.unlink(missing_ok=True)
    return len(images)


def _write_video(frames: Iterable[np.ndarray], out: str | Path, fps: int, codec: str) -> int:
    import imageio.v2 as imageio

    count = 0
    tmp = Path(out).with_name(f".{Path(out).name}.tmp{Path(out).suffix}")
    try:
        writer = imageio.get_writer(
            tmp,
            format="FFMPEG",
            fps=fps,
            codec=codec,
            quality=VIDEO_QUALITY,
            macro_block_size=VIDEO_BLOCK,
            ffmpeg_log_level="error",
        )
        with writer:
            for frame in frames:
                writer.append_data(frame)
                count += 1
        os.replace(tmp, out)
    finally:
        tmp.unlink(missing_ok=True)
    return count
