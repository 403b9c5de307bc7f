"""Start-up: the kernels are compiled once and cached on disk (in the package's folder, or where
numba is told, or in the user's cache folder when the package is read-only), by a worker process
that reports its progress line by line (the window's side is in test_first_start.py); a first
run says that it is preparing, on the terminal and in the window."""

import json
import os
import shutil
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.conftest import ROOT
from vehicles import jit, preparation, prepare

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

# A small kernel of the world step, compiled in a fresh process (seconds, not the network's
# tens of seconds); then asked in a second process whether it is cached.
SCRIPT = """
import sys
import numpy as np
from vehicles import jit
from vehicles.world import dynamics
if sys.argv[1] == "call":
    n = 3
    dynamics.contact_memory(np.zeros((n, 2)), np.zeros(n), np.ones(n, dtype=bool),
                            np.zeros((n, 2)), np.zeros(n), np.zeros((n, 2)), np.zeros(n))
print(jit.is_cached(dynamics.contact_memory), dynamics.__file__)
"""


def _run(args, env, cwd):
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT, *args], env=env, cwd=cwd, capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr
    cached, source = out.stdout.split()
    return cached == "True", source


def _copy_of_the_package(tmp_path):
    target = tmp_path / "site"
    shutil.copytree(
        ROOT / "vehicles", target / "vehicles", ignore=shutil.ignore_patterns("__pycache__")
    )
    return target


def _clean_env(tmp_path, site, **extra):
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_")}
    env.update(PYTHONPATH=str(site), XDG_CACHE_HOME=str(tmp_path / "user-cache"), **extra)
    return env


def test_numba_cache_dir_holds_the_compiled_kernels_for_the_next_run(tmp_path):
    site = _copy_of_the_package(tmp_path)
    cache = tmp_path / "numba-cache"
    env = _clean_env(tmp_path, site, NUMBA_CACHE_DIR=str(cache))
    cached, source = _run(["ask"], env, tmp_path)
    assert Path(source).is_relative_to(site) and not cached
    _run(["call"], env, tmp_path)
    assert list(cache.rglob("dynamics.contact_memory-*.nbi"))
    assert not list((site / "vehicles").rglob("*.nbi"))  # nothing beside the source
    cached, _ = _run(["ask"], env, tmp_path)
    assert cached


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="root writes anywhere")
def test_a_read_only_package_caches_in_the_users_cache_folder(tmp_path):
    site = _copy_of_the_package(tmp_path)
    for path in [site, *site.rglob("*")]:
        path.chmod(path.stat().st_mode & ~(stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH))
    env = _clean_env(tmp_path, site)
    try:
        _run(["call"], env, tmp_path)
        assert list((tmp_path / "user-cache" / "numba").rglob("dynamics.contact_memory-*.nbi"))
        cached, _ = _run(["ask"], env, tmp_path)
        assert cached
    finally:
        for path in [site, *site.rglob("*")]:
            path.chmod(path.stat().st_mode | stat.S_IWUSR)


def test_prepare_reports_each_part_and_leaves_nothing_to_prepare():
    seen = []
    prepare.prepare(lambda done, total, what: seen.append((done, total, what)))
    total = seen[0][1]
    assert [d for d, _, _ in seen] == list(range(total + 1))
    assert all(what for _, _, what in seen[:-1]) and seen[-1][2] == ""
    assert not prepare.needs_preparing()
    assert all(jit.is_cached(k) for k in prepare._game_kernels())


def test_the_worker_reports_each_part_then_its_processor_time():
    # the kernels are cached by now (the test above), so the worker only loads them
    out = subprocess.run(
        preparation.worker_command(), cwd=ROOT, capture_output=True, text=True, check=True
    )
    *parts, last = out.stdout.splitlines()
    total = len(prepare._parts())
    assert parts[0] == f"progress 0 {total} node laws" and parts[-1] == f"progress {total} {total} "
    assert [int(line.split()[1]) for line in parts] == list(range(total + 1))
    word, cpu = last.split()
    assert word == "prepared" and 0 < float(cpu) < 60


# A stand-in worker: two parts, then the end (or a failure, or a long wait to be stopped).
STAND_IN = """
import sys, time
print("progress 0 2 sensors", flush=True)
print("progress 1 2 the network: its laws", flush=True)
if sys.argv[1] == "fail":
    print("a traceback...", file=sys.stderr)
    sys.exit("RuntimeError: no compiler")
if sys.argv[1] == "hang":
    time.sleep(60)
print("progress 2 2 ", flush=True)
print("prepared 1.5", flush=True)
"""


def _stand_in(how, **callbacks):
    return preparation.Preparation([sys.executable, "-c", STAND_IN, how], **callbacks)


def test_a_preparation_follows_its_worker_line_by_line():
    seen, ends = [], []
    running = _stand_in("ok", progress=lambda *line: seen.append(line), end=ends.append)
    assert running.wait(30) and running.finished
    assert seen == [(0, 2, "sensors"), (1, 2, "the network: its laws"), (2, 2, "")]
    assert running.progress() == (2, 2, "") and running.cpu_seconds == 1.5
    assert running.failure is None and ends == [None]


def test_a_failed_worker_says_why_in_one_line():
    ends = []
    failed = _stand_in("fail", end=ends.append)
    assert failed.wait(30)
    assert failed.failure == "RuntimeError: no compiler" == ends[0]
    assert failed.progress() == (1, 2, "the network: its laws") and failed.cpu_seconds is None


def test_stopping_a_preparation_ends_its_worker():
    hung = _stand_in("hang")
    for _ in range(3000):
        if hung.progress()[0] == 1:
            break
        time.sleep(0.01)
    hung.stop()
    assert hung.finished and hung.failure is not None


def test_the_worker_runs_this_packages_code_from_any_folder(tmp_path):
    # started from another folder, with nothing on the path: the worker still finds the
    # package the game was imported from
    env = preparation._worker_environment()
    assert env["PYTHONPATH"].split(os.pathsep)[0] == str(ROOT)
    script = "import vehicles, sys; print(vehicles.__file__)"
    env = {**env, "PYTHONPATH": env["PYTHONPATH"]}
    out = subprocess.run(
        [sys.executable, "-c", script], cwd=tmp_path, env=env, capture_output=True, text=True
    )
    assert Path(out.stdout.strip()).is_relative_to(ROOT / "vehicles")


def test_the_terminal_bar_follows_the_worker_and_says_when_it_is_done():
    import io

    from vehicles.run import progressbar

    stream = io.StringIO()
    bar = progressbar.PreparationBar(stream)
    bar.update(1, 7, "sensors")
    bar.update(7, 7, "")
    bar.close(None)
    drawn = stream.getvalue()
    assert progressbar.PREPARING in drawn and drawn.endswith(progressbar.PREPARED + "\n")
    failed = io.StringIO()
    bar = progressbar.PreparationBar(failed)
    bar.close("no compiler")
    assert failed.getvalue().endswith("preparing failed: no compiler\n")


def test_the_cold_start_benchmark_measures_a_tiny_first_start(capsys):
    from benchmarks import startup

    assert startup.main(["--cold", "--tiny"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[1].startswith("run 1: title answers after ")
    figures = dict(item.split("=") for item in out[-1].removeprefix("startup: ").split())
    assert set(figures) == {"cold_cpu_s", "title_s", "runs"} and figures["runs"] == "1"
    assert 0 < float(figures["cold_cpu_s"]) < 30 and 0 < float(figures["title_s"]) < 60


def test_a_run_on_a_terminal_says_it_is_preparing(monkeypatch, capsys):
    import io

    from vehicles.run import progressbar

    stream = io.StringIO()
    monkeypatch.setattr(prepare, "needs_preparing", lambda: True)
    monkeypatch.setattr(prepare, "prepare", lambda progress: progress(1, 1, ""))
    progressbar.prepare_on_terminal(stream)
    assert "prepared" in stream.getvalue()
    progressbar.prepare_on_terminal(None)  # not a terminal: nothing is said


# A fresh process steps the small world of every node type, then lists the cached kernels the
# step ran (their own machine code loaded or compiled: not inlined into a caller).
STEPPED = """
import json, sys
from numba.core.caching import FunctionCache
from numba.core.registry import CPUDispatcher
from vehicles import prepare
from vehicles.world import World

World(prepare._small_level()).step(3)
ran = {
    f"{value.py_func.__module__}.{value.py_func.__qualname__}"
    for name, module in list(sys.modules.items())
    if name.startswith("vehicles.")
    for value in vars(module).values()
    if isinstance(value, CPUDispatcher)
    and value.overloads
    and value.targetoptions.get("inline", "never") == "never"
    and isinstance(getattr(value, "_cache", None), FunctionCache)
}
watched = {f"{k.py_func.__module__}.{k.py_func.__qualname__}" for k in prepare._game_kernels()}
print(json.dumps({"ran": sorted(ran), "watched": sorted(watched), "modules": sorted(sys.modules)}))
"""


@pytest.fixture(scope="module")
def stepped():
    out = subprocess.run(
        [sys.executable, "-c", STEPPED], cwd=ROOT, capture_output=True, text=True, check=True
    )
    return json.loads(out.stdout)


def test_the_first_run_check_watches_every_cached_kernel_a_step_runs(stepped):
    ran = set(stepped["ran"])
    assert {"vehicles.sensing.kernels._read", "vehicles.world.effectors.act"} <= ran
    assert ran <= set(stepped["watched"])


def test_numba_sets_up_without_cffis_parser_and_cffi_still_imports(stepped):
    # numba's CFFI support would build a cffi.FFI() (cffi's C parser, 50-80 ms) at its first
    # kernel call; no kernel calls CFFI, so vehicles.jit leaves it out (see its docstring).
    assert "pycparser" not in stepped["modules"]
    check = "import vehicles.jit, cffi, pymunk; cffi.FFI().cdef('int f(int);'); pymunk.Space()"
    subprocess.run([sys.executable, "-c", check], cwd=ROOT, check=True)


# The process entry with a stand-in command: is the collector on while the command runs, and
# is a reference cycle the command drops collected?
ENTRY = """
import gc, sys, weakref
from vehicles.run import cli, entry

def command(argv):
    class Node:
        pass
    a, b = Node(), Node()
    a.other, b.other = b, a
    gone = weakref.ref(a)
    del a, b
    kept = [[] for _ in range(5000)]  # enough new objects for the collector to run by itself
    print(gc.isenabled(), gone() is None, list(argv))
    return 3 + 0 * len(kept)

cli.main = command
sys.exit(entry.command_line(["run", "x.toml"]))
"""


def test_the_command_line_process_collects_the_commands_garbage_and_keeps_its_status():
    out = subprocess.run([sys.executable, "-c", ENTRY], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 3, out.stderr
    assert out.stdout.split() == ["True", "True", "['run',", "'x.toml']"]
