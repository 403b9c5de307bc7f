"""Exporting a replay renders it headless to an animation paced by simulated time."""

import subprocess
import sys

import imageio.v3 as iio
import numpy as np
import pytest
from PIL import Image

from tests.conftest import ROOT
from tests.replay_util import LEVEL
from vehicles.commands import Session
from vehicles.frontend.export import ExportOptions, export
from vehicles.level import load_level
from vehicles.replay import Recorder, save_replay

SIZE = (160, 128)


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
