"""MP4 and WebM written frame by frame through the ffmpeg that imageio-ffmpeg ships.

Raw RGB frames go down ffmpeg's standard input as they come (memory stays flat); ffmpeg writes
the file handed to it as an open descriptor (``/dev/fd/N`` of the exporter's temporary, see
:func:`vehicles.atomic.descriptor_path`), so no name in the folder is followed. The child ends
with the export however it ends: killed with the exporter by the kernel
(:func:`vehicles.lifeline.die_with_parent`), and killed by :func:`video_stream` when the
export stops on an error or Ctrl+C (it runs in a process group of its own, so Ctrl+C reaches
the exporter alone, which decides). The encoding options are imageio-ffmpeg's quality 7 of 10:
``-crf 15`` for H.264, ``-qscale:v 10`` otherwise; sides are rounded up to a multiple of the
macro block.
"""

from __future__ import annotations

import contextlib
import subprocess
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from fractions import Fraction
from typing import BinaryIO

import numpy as np

from vehicles.atomic import descriptor_path
from vehicles.lifeline import die_with_parent

H264_CRF = 15  # constant rate factor of H.264 (0 best, 51 worst): imageio's quality 7
OTHER_QSCALE = 10  # -qscale:v of other encoders (1 best, 31 worst): imageio's quality 7
STOP_SECONDS = 5.0  # how long a killed ffmpeg may take to go
MUXERS = {"libx264": "mp4", "libvpx-vp9": "webm"}  # encoder: container
QUALITY = {"libx264": ["-crf", str(H264_CRF)], "other": ["-qscale:v", str(OTHER_QSCALE)]}


@contextmanager
def video_stream(
    handle: BinaryIO, size: tuple[int, int], fps: int, codec: str, block: int
) -> Iterator[VideoStream]:
    """An ffmpeg writing a video into ``handle`` as frames are added; the video is finished
    when the block ends, and ffmpeg killed at once if it ends on an error (Ctrl+C included).

    Args:
        handle: the open file the video goes to (a temporary of ``atomic_output``).
        size: frame width and height, pixels.
        fps: frames per second.
        codec: ``libx264`` (MP4) or ``libvpx-vp9`` (WebM).
        block: the frame sides are rounded up to a multiple of this, pixels.

    Raises:
        OSError: ffmpeg cannot be started, or fails (its last message is given).
    """
    with tempfile.TemporaryFile() as log:
        process = subprocess.Popen(
            _command(handle, size, fps, codec, block),
            stdin=subprocess.PIPE,
            stdout=subprocess.DEVNULL,
            stderr=log,
            pass_fds=(handle.fileno(),),
            process_group=0,  # Ctrl+C reaches the exporter alone, which decides
            preexec_fn=die_with_parent,
        )
        stream = VideoStream(process, log)
        try:
            yield stream
            stream.finish()
        finally:
            if process.poll() is None:
                process.kill()
            with contextlib.suppress(subprocess.TimeoutExpired):
                process.wait(STOP_SECONDS)


def _command(
    handle: BinaryIO, size: tuple[int, int], fps: int, codec: str, block: int
) -> list[str]:
    import imageio_ffmpeg

    width, height = size
    quality = QUALITY.get(codec, QUALITY["other"])
    padded = (-(-width // block) * block, -(-height // block) * block)
    scale = ["-vf", f"scale={padded[0]}:{padded[1]}"] if padded != size else []
    return [
        imageio_ffmpeg.get_ffmpeg_exe(),
        "-y",
        *("-f", "rawvideo", "-vcodec", "rawvideo", "-s", f"{width}x{height}"),
        *("-pix_fmt", "rgb24", "-r", str(Fraction(fps)), "-i", "-", "-an"),
        *("-vcodec", codec, "-pix_fmt", "yuv420p", *quality, *scale),
        *("-v", "error", "-f", MUXERS[codec], descriptor_path(handle) or handle.name),
    ]


class VideoStream:
    """The frames' way into a running ffmpeg (see :func:`video_stream`)."""

    def __init__(self, process: subprocess.Popen[bytes], log: BinaryIO) -> None:
        self.process = process
        self.log = log
        self.count = 0

    def add(self, frame: np.ndarray) -> None:
        """Append one ``(height, width, 3)`` uint8 frame.

        Raises:
            OSError: ffmpeg stopped (its message is given).
        """
        assert self.process.stdin is not None
        try:
            self.process.stdin.write(np.ascontiguousarray(frame).tobytes())
        except BrokenPipeError:
            raise OSError(f"ffmpeg stopped: {self._message()}") from None
        self.count += 1

    def finish(self) -> None:
        """End the input and wait for ffmpeg to write the rest.

        Raises:
            OSError: ffmpeg failed (its message is given).
        """
        assert self.process.stdin is not None
        with contextlib.suppress(BrokenPipeError):
            self.process.stdin.close()
        if self.process.wait() != 0:
            raise OSError(f"ffmpeg failed: {self._message()}")

    def _message(self) -> str:
        self.process.wait()
        self.log.seek(0)
        lines = self.log.read().decode("utf-8", "replace").strip().splitlines()
        return lines[-1] if lines else f"exit status {self.process.returncode}"
