"""Exporting a replay renders it headless to an animation paced by simulated time."""

import io
import itertools
import os
import signal
import subprocess
import sys
import time

import imageio.v3 as iio
import numpy as np
import pytest
from PIL import Image

from tests.conftest import ROOT
from tests.replay_util import LEVEL
from vehicles.commands import Session
from vehicles.errors import InputError
from vehicles.frontend.export import MAX_FPS, MAX_FRAMES, ExportOptions, export
from vehicles.frontend.gif import GifStream
from vehicles.level import load_level
from vehicles.replay import Recorder, save_replay

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

SIZE = (160, 128)
STOP_TIMEOUT_S = 60  # seconds for an export to start, or to stop when told
FLAT_KB = 12_000  # kilobytes a longer export may take more, at most


@pytest.fixture(scope="module")
def replay():
    """Four simulated seconds of the path-finding level."""
    session = Session(load_level(LEVEL))
    recorder = Recorder(session.world)
    for _ in range(200):
        session.world.step()
        recorder.after_step()
    return recorder.replay()


def test_a_gif_has_one_frame_per_frame_time_of_its_duration(replay, tmp_path):
    out = tmp_path / "run.gif"
    options = ExportOptions(size=SIZE, fps=10, start=50, stop=150)
    assert export(replay, out, options) == 20  # 100 steps of 0.02 s is 2 s, at 10 per second
    with Image.open(out) as gif:
        assert (gif.n_frames, gif.size, gif.info["duration"]) == (20, SIZE, 100)
    fast = ExportOptions(size=SIZE, fps=10, start=50, stop=150, speed=2.0)
    assert export(replay, out, fast) == 10


def test_the_frames_show_the_vehicles_moving(replay, tmp_path):
    out = tmp_path / "run.gif"
    export(replay, out, ExportOptions(size=SIZE, fps=5, trails=False, lines=False))
    frames = iio.imread(out, index=None)
    assert len(frames) == 20
    first, last = frames[0].astype(int), frames[-1].astype(int)
    assert np.abs(first - last).sum() > 0  # something moved
    followed = tmp_path / "follow.gif"
    export(replay, followed, ExportOptions(size=SIZE, fps=5, camera="follow:seeker1"))
    centre = iio.imread(followed, index=10)[
        SIZE[1] // 2 - 3 : SIZE[1] // 2 + 3, SIZE[0] // 2 - 3 : SIZE[0] // 2 + 3
    ]
    assert centre.max() > 100  # the vehicle is in the middle of the frame


@pytest.mark.parametrize("suffix", [".mp4", ".webm"])
def test_videos_are_written_through_the_shipped_ffmpeg(replay, tmp_path, suffix):
    out = tmp_path / f"run{suffix}"
    assert export(replay, out, ExportOptions(size=(160, 128), fps=10, stop=100)) == 20
    frames = iio.imread(out, index=None)
    assert frames.shape == (20, 128, 160, 3)


def test_export_from_the_command_line_is_headless_and_refuses_bad_options(replay, tmp_path):
    path = tmp_path / "run.replay.json.gz"
    save_replay(replay, path)
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path)}  # no DISPLAY
    cmd = [sys.executable, "main.py", "export", str(path)]
    out = subprocess.run(
        [*cmd, str(tmp_path / "a.gif"), "--size", "96x64", "--fps", "5", "--quiet"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env=env,
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == f"{tmp_path / 'a.gif'}: 20 frames at 5 per second"
    bad = {
        ("--size", "big"): "export: --size: expected WIDTHxHEIGHT, got 'big'",
        ("--stop", "999"): "export: --stop: expected a step up to 200, got 999",
        ("--camera", "follow:nobody"): "export: --camera: expected fit or follow:NAME",
    }
    for args, message in bad.items():
        out = subprocess.run(
            [*cmd, str(tmp_path / "b.gif"), *args], cwd=ROOT, capture_output=True, text=True
        )
        assert (out.returncode, out.stderr.splitlines()[0][: len(message)]) == (2, message)
    out = subprocess.run([*cmd, str(tmp_path / "b.avi")], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 2 and "expected a name ending in .gif, .mp4, .webm" in out.stderr


def _export_process(path, out, *extra):
    """``export`` in a fresh process of its own group, long enough to be stopped midway (its
    progress bar off: stderr is not a terminal)."""
    return subprocess.Popen(
        [sys.executable, "main.py", "export", str(path), str(out), "--speed", "0.05", *extra],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )


def _temporaries(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


def _wait_for(condition, what, timeout_s=STOP_TIMEOUT_S):
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, what
        time.sleep(0.05)


def _children(pid):
    with open(f"/proc/{pid}/task/{pid}/children") as handle:
        return [int(p) for p in handle.read().split()]


def _gone(pid):
    try:
        with open(f"/proc/{pid}/status") as handle:
            return "\nState:\tZ" in handle.read()
    except FileNotFoundError:
        return True


def test_export_writes_through_a_new_temporary_and_never_follows_a_link(replay, tmp_path):
    target = tmp_path / "victim.txt"
    target.write_text("keep me")
    out = tmp_path / "run.gif"
    (tmp_path / f".{out.name}.tmp.gif").symlink_to(target)  # the temporary's old fixed name
    options = ExportOptions(size=SIZE, fps=5, stop=100)
    assert export(replay, out, options) == 10
    assert target.read_text() == "keep me" and _temporaries(tmp_path) == []
    link = tmp_path / "link.gif"
    link.symlink_to(target)
    with pytest.raises(InputError, match="it is a symbolic link"):
        export(replay, link, options)
    assert target.read_text() == "keep me"


def test_a_gif_is_written_frame_by_frame_as_frames_come():
    handle = io.BytesIO()
    gif = GifStream(handle, 100, 64)
    written = []
    for k in range(5):
        frame = np.zeros((32, 48, 3), np.uint8)
        frame[4:10, 4 + 6 * k : 10 + 6 * k] = 255
        gif.add(frame)
        written.append(len(handle.getvalue()))
    assert all(a < b for a, b in itertools.pairwise(written))


MEMORY_RUN = """
import resource, sys
from vehicles.frontend.export import ExportOptions, export
from vehicles.replay import load_replay
replay = load_replay(sys.argv[1])
frames = export(replay, sys.argv[2], ExportOptions(size=(480, 360), fps=int(sys.argv[3]), stop=100))
print(frames, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


@pytest.mark.skipif(sys.platform != "linux", reason="ru_maxrss in kilobytes")
def test_an_exports_memory_does_not_grow_with_its_frames(replay, tmp_path):
    path = tmp_path / "run.replay.json.gz"
    save_replay(replay, path)
    peaks = {}
    for fps in (20, 100):
        out = subprocess.run(
            [sys.executable, "-c", MEMORY_RUN, str(path), str(tmp_path / "a.gif"), str(fps)],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=True,
        )
        frames, peak_kb = map(int, out.stdout.split())
        peaks[frames] = peak_kb
    assert sorted(peaks) == [40, 200]
    assert peaks[200] - peaks[40] < FLAT_KB  # 160 more frames held would be 27 MB


def test_too_many_frames_are_refused_before_any_is_drawn(replay, tmp_path):
    options = ExportOptions(size=SIZE, fps=MAX_FPS, speed=1e-6)
    with pytest.raises(InputError, match=f"an animation has at most {MAX_FRAMES:,}"):
        export(replay, tmp_path / "run.gif", options)


@pytest.mark.skipif(not os.path.isdir("/proc/self/task"), reason="reads /proc")
def test_a_killed_export_takes_ffmpeg_with_it_and_its_temporary_goes_next_time(replay, tmp_path):
    path = tmp_path / "run.replay.json.gz"
    save_replay(replay, path)
    folder = tmp_path / "out"
    folder.mkdir()
    exporting = _export_process(path, folder / "run.mp4", "--size", "320x240")
    _wait_for(lambda: _temporaries(folder) and _children(exporting.pid), "ffmpeg did not start")
    ffmpeg = _children(exporting.pid)
    os.kill(exporting.pid, signal.SIGKILL)
    exporting.wait()
    _wait_for(lambda: all(_gone(pid) for pid in ffmpeg), "ffmpeg outlived the export")
    assert len(_temporaries(folder)) == 1  # what a crash leaves, until the folder is written
    export(replay, folder / "again.gif", ExportOptions(size=SIZE, fps=5, stop=50))
    assert _temporaries(folder) == [] and not (folder / "run.mp4").exists()


@pytest.mark.skipif(not os.path.isdir("/proc/self/task"), reason="reads /proc")
@pytest.mark.parametrize("suffix", [".gif", ".mp4"])
def test_ctrl_c_ends_an_export_with_one_line_and_nothing_left(replay, tmp_path, suffix):
    path = tmp_path / "run.replay.json.gz"
    save_replay(replay, path)
    folder = tmp_path / "out"
    folder.mkdir()
    exporting = _export_process(path, folder / f"run{suffix}")
    _wait_for(lambda: _temporaries(folder), "the export did not start writing")
    children = _children(exporting.pid)
    os.killpg(exporting.pid, signal.SIGINT)  # what Ctrl+C in the terminal sends
    _, stderr = exporting.communicate(timeout=STOP_TIMEOUT_S)
    assert exporting.returncode == 130
    assert stderr.splitlines() == ["main.py export: interrupted (Ctrl+C)"]
    assert _temporaries(folder) == [] and list(folder.iterdir()) == []
    assert all(_gone(pid) for pid in children)
