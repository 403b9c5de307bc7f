"""Saving: crashes leave no temporaries for long, special files are never replaced, and
autosaves that cannot be read are set aside without losing an earlier one."""

import os
import signal
import subprocess
import sys

import pytest

from tests.conftest import DATA, ROOT
from vehicles.atomic import NotWritableError, write_atomic
from vehicles.autosave import Autosaves
from vehicles.level.io import load_level

#: A child process that writes a file atomically but stalls before the rename.
STALLING_WRITER = """
import os, sys, time
from vehicles import atomic
os.fsync = lambda fd: (print("writing", flush=True), time.sleep(600))
atomic.write_atomic(sys.argv[1], b"new" * 100_000)
"""


@pytest.mark.skipif(not hasattr(signal, "SIGKILL"), reason="needs kill -9")
def test_a_writer_killed_mid_save_leaves_the_old_file_and_its_temporary_is_cleaned(tmp_path):
    target = tmp_path / "level.toml"
    target.write_text("old")
    child = subprocess.Popen(
        [sys.executable, "-c", STALLING_WRITER, str(target)],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert child.stdout.readline().strip() == "writing"
        temporaries = [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
        assert len(temporaries) == 1  # the half-done write is there while it runs
        os.kill(child.pid, signal.SIGKILL)
        child.wait(timeout=30)
    finally:
        if child.poll() is None:
            child.kill()
        child.stdout.close()
    assert target.read_text() == "old"
    assert temporaries[0].exists()  # the crash left it behind
    write_atomic(tmp_path / "other.toml", "next save in the same folder")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["level.toml", "other.toml"]


def test_a_temporary_of_a_running_writer_is_left_alone(tmp_path):
    mine = tmp_path / f".level.toml.{os.getppid()}.abc.tmp"  # the parent process is alive
    mine.write_text("partial")
    write_atomic(tmp_path / "level.toml", "saved")
    assert mine.exists()


@pytest.mark.parametrize("kind", ["fifo", "folder", "symlink", "device", "empty"])
def test_only_regular_or_new_files_are_written(tmp_path, kind):
    if kind == "fifo":
        if not hasattr(os, "mkfifo"):
            pytest.skip("needs FIFOs")
        path = tmp_path / "pipe"
        os.mkfifo(path)
    elif kind == "folder":
        path = tmp_path
    elif kind == "symlink":
        (tmp_path / "real.json").write_text("{}")
        path = tmp_path / "link.json"
        path.symlink_to(tmp_path / "real.json")
    elif kind == "device":
        if not os.path.exists("/dev/null"):
            pytest.skip("needs /dev/null")
        path = "/dev/null"
    else:
        path = ""
    with pytest.raises(NotWritableError):
        write_atomic(path, "data")


@pytest.mark.slow
@pytest.mark.parametrize("target", ["/dev/null", ""])
def test_run_refuses_a_trace_path_that_is_not_a_file_before_running(target):
    out = subprocess.run(
        [sys.executable, "main.py", "run", "levels/braitenberg-2a.toml", "--trace", target],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert out.returncode == 2
    assert out.stdout == ""  # it never ran
    assert out.stderr.strip().splitlines() == [
        f"{target or '--trace'}: cannot write the trace: "
        + ("it exists and is not a regular file" if target else "no file name given")
    ]


@pytest.mark.parametrize(
    "corrupt",
    [
        "deep = " + "[" * 50_000 + "]" * 50_000,
        "seed = " + "9" * 5000,
        "format = 'vehicles-level'\r",
        "\x00\x01\x02",
    ],
    ids=["deep", "huge-integer", "cr", "binary"],
)
def test_an_unreadable_autosave_is_set_aside_and_an_earlier_one_kept(tmp_path, corrupt):
    saves = Autosaves(tmp_path)
    source = str(DATA / "good_minimal.toml")
    path = saves.path_for(source)
    path.parent.mkdir(parents=True, exist_ok=True)
    for attempt in (1, 2):
        path.write_text(f"# attempt {attempt}\n{corrupt}\n")
        level, message = saves.find(source)
        assert level is None and "set aside" in message
        assert "\x00" not in message and "\r" not in message
    assert not path.exists()
    first = path.with_name(path.name + ".corrupt")
    second = path.with_name(path.name + ".corrupt-2")
    assert first.read_text().startswith("# attempt 1")
    assert second.read_text().startswith("# attempt 2")


def test_a_declined_autosave_is_not_offered_again_until_new_work(tmp_path):
    saves = Autosaves(tmp_path)
    source = str(DATA / "good_minimal.toml")
    level = load_level(source)
    saves.save(source, level)
    assert saves.find(source)[0] == level
    saves.decline(source)
    assert saves.find(source) == (None, "")
    saves.save(source, level)  # the next edit
    assert saves.find(source)[0] == level
