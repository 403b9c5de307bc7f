"""The first start as a new player meets it: the title screen answers at once while the
kernels compile in a worker process behind it, saying how far along they are; a level started
before they are ready waits with that progress and then opens by itself.

The worker here is a stand-in that reports two parts and holds at the first until the test
lets it go (a file appears), so the window is seen mid-compile without compiling anything."""

import io
import subprocess
import sys

import pygame
import pytest

from tests.conftest import LEVELS, ROOT
from tests.frontend_util import frame, key, press
from vehicles.frontend import raster
from vehicles.frontend.app import TITLE, App
from vehicles.frontend.preparing import CAPTION, WORKER, PreparingScreen, status_line
from vehicles.frontend.screens.play import PlayScreen
from vehicles.frontend.screens.title import TitleScreen
from vehicles.preparation import Preparation, worker_command
from vehicles.prepare import prepare
from vehicles.run.progressbar import PREPARED

pytestmark = pytest.mark.slow  # drives a window and starts processes

SIZE = (1280, 720)
WAIT_SECONDS = 20.0  # for the stand-in worker's lines (a process start on a busy machine)

STAND_IN = """
import pathlib, sys, time
step, go = pathlib.Path(sys.argv[1] + ".step"), pathlib.Path(sys.argv[1])
print("progress 0 2 sensors", flush=True)
while not (step.exists() or go.exists()):
    time.sleep(0.01)
if sys.argv[2] == "fail":
    sys.exit("no compiler here")
print("progress 1 2 network", flush=True)
while not go.exists():
    time.sleep(0.01)
print("progress 2 2 ", flush=True)
print("prepared 0.25", flush=True)
"""


class Worker:
    """A stand-in worker and the file that lets it finish."""

    def __init__(self, tmp_path, fail=False):
        self.go = tmp_path / "go"
        command = [sys.executable, "-c", STAND_IN, str(self.go), "fail" if fail else "ok"]
        self.preparation = Preparation(command)
        self.started()

    def started(self):
        for _ in range(int(WAIT_SECONDS / 0.01)):
            if self.preparation.progress()[1]:
                return
            pygame.time.wait(10)
        raise AssertionError("the stand-in worker said nothing")

    def step(self):
        """Let the worker on to its second part."""
        self.go.with_name(self.go.name + ".step").touch()
        for _ in range(int(WAIT_SECONDS / 0.01)):
            if self.preparation.progress()[0] == 1:
                return
            pygame.time.wait(10)
        raise AssertionError("the stand-in worker did not go on")

    def finish(self):
        self.go.touch()
        assert self.preparation.wait(WAIT_SECONDS)


@pytest.fixture
def worker(tmp_path):
    made = Worker(tmp_path)
    yield made
    made.preparation.stop()


@pytest.fixture
def app(worker, monkeypatch):
    captions = []
    monkeypatch.setattr(pygame.display, "set_caption", captions.append)
    application = App(SIZE, preparing=lambda: worker.preparation)
    application.captions = captions
    yield application
    application.screen.close()
    application.stop_background()
    pygame.quit()


def test_the_title_screen_answers_while_the_kernels_compile_and_says_how_far_they_are(app, worker):
    title = app.screen
    assert isinstance(title, TitleScreen)
    frame(app)
    assert title.preparing.text == "Preparing the simulation (first run only): sensors (0/2)"
    assert app.captions[-1] == CAPTION
    # the player chooses another level while the worker runs: the screen answers at once
    press(app, title.list.item_list[0]["button_element"])
    assert title.chosen() == title.paths[0] and not worker.preparation.finished
    assert title.about.html_text == title.descriptions[0]
    worker.finish()
    frame(app)
    assert title.preparing.text == "" and app.captions[-1] == TITLE


def test_a_level_started_before_the_kernels_are_ready_waits_with_progress_then_opens(app, worker):
    press(app, app.screen.sandbox)
    waiting = app.screen
    assert isinstance(waiting, PreparingScreen)
    assert waiting.heading.text == "Sandbox: preparing first"
    assert waiting.line.text == status_line(worker.preparation)
    assert "sensors (0/2)" in waiting.line.text
    frame(app)
    assert isinstance(app.screen, PreparingScreen)  # still waiting: nothing opened early
    assert waiting.bar.status_text() == "0 of 2 parts"
    worker.step()
    frame(app)  # the bar and the line follow the worker
    assert waiting.line.text.endswith("network (1/2)") and waiting.bar.percent_full == 0.5
    assert waiting.bar.status_text() == "1 of 2 parts"
    worker.finish()
    frame(app)
    assert isinstance(app.screen, PlayScreen) and app.screen.world.level.name == "Sandbox"


def test_escape_while_waiting_goes_back_to_the_title_and_the_compile_goes_on(app, worker):
    app.open_level(LEVELS / "paper-path-finding.toml")
    assert isinstance(app.screen, PreparingScreen)
    key(app, pygame.K_ESCAPE)
    assert isinstance(app.screen, TitleScreen) and not worker.preparation.finished
    worker.finish()
    frame(app)
    assert app.open_level(LEVELS / "paper-path-finding.toml")
    assert isinstance(app.screen, PlayScreen)


def test_a_bad_level_is_refused_at_once_even_while_preparing(app, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('format = "vehicles-level"\nversion = 1\nworld = { size = [-1, 1] }\n')
    assert not app.open_level(bad)
    assert not isinstance(app.screen, PreparingScreen)


def test_a_failed_compile_is_said_and_levels_then_open_compiling_as_they_start(
    tmp_path, monkeypatch, capsys
):
    failing = Worker(tmp_path, fail=True)
    application = App(SIZE, preparing=lambda: failing.preparation)
    try:
        failing.finish()
        frame(application)
        title = application.screen
        assert title.preparing.text == (
            "Preparing failed (no compiler here); levels compile as they start."
        )
        assert "preparing failed: no compiler here" in capsys.readouterr().err
        application.open_level(LEVELS / "paper-path-finding.toml")
        assert isinstance(application.screen, PlayScreen)
    finally:
        application.screen.close()
        pygame.quit()


def test_closing_the_game_while_it_prepares_ends_the_worker(tmp_path):
    worker = Worker(tmp_path)
    application = App(SIZE, preparing=lambda: worker.preparation)
    application.running = False
    application.run()
    assert worker.preparation.finished and worker.preparation.failure is not None


def test_the_games_worker_prepares_the_drawing_kernels_last_and_says_only_its_lines():
    out = subprocess.run(
        worker_command(module=WORKER), cwd=ROOT, capture_output=True, text=True, check=True
    )
    *parts, last = out.stdout.splitlines()
    assert all(line.startswith("progress ") for line in parts)  # no banner among them
    assert parts[-2].endswith(" drawing") and last.startswith("prepared ")
    assert not raster.needs_preparing()


def test_a_first_run_starts_the_games_worker_and_a_cached_one_starts_nothing(monkeypatch):
    monkeypatch.undo()  # the real start (the tests' own stand-in is None)
    from vehicles.frontend import preparing

    prepare()  # cached by now: loads only
    raster.prepare_kernels()
    assert preparing.start_preparation() is None
    monkeypatch.setattr(preparing, "needs_preparing", lambda: True)
    started = []
    monkeypatch.setattr(
        preparing, "Preparation", lambda *args, **hooks: started.append((args, hooks))
    )
    preparing.start_preparation()  # standard error is no terminal here: no bar
    assert started == [((worker_command(module=WORKER),), {})]
    terminal = io.StringIO()
    monkeypatch.setattr(preparing, "stderr_if_tty", lambda: terminal)
    preparing.start_preparation()
    hooks = started[-1][1]
    assert hooks["progress"].__self__ is hooks["end"].__self__  # one bar, on the terminal
    hooks["progress"](3, 8, "network")
    hooks["end"](None)
    assert terminal.getvalue().endswith(PREPARED + "\n")
