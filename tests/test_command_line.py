"""The command line as a new user meets it: shipped levels, no display, bad levels."""

import os
import re
import subprocess
import sys

import pytest

from tests.conftest import LEVELS, ROOT
from vehicles.limits import WORK_BUDGET
from vehicles.run.cli import EXIT_BAD_INPUT, EXIT_INTERRUPTED, main, no_display


def command(*args, env=None, cwd=ROOT):
    return subprocess.run(
        [sys.executable, *args], cwd=cwd, capture_output=True, text=True, env=env, timeout=300
    )


def test_check_with_no_file_checks_every_shipped_level_one_line_each(tmp_path):
    out = command("-m", "vehicles", "check", cwd=tmp_path)  # from another folder
    assert out.returncode == 0, out.stderr
    lines = out.stdout.strip().splitlines()
    levels = sorted(p for p in LEVELS.glob("*.toml") if p.name != "campaign.toml")
    shipped = [*levels, LEVELS / "campaign.toml", *sorted(LEVELS.glob("campaign/*.toml"))]
    campaign = LEVELS / "campaign.toml"
    work = re.compile(r"^ok, work per step about [\d,]+ units of " + f"{WORK_BUDGET:,}$")
    assert [line.rpartition(": ")[0] for line in lines] == [str(p) for p in shipped]
    for path, line in zip(shipped, lines, strict=True):
        note = line.rpartition(": ")[2]
        assert note == "ok" if path == campaign else work.match(note), line


def test_ctrl_c_in_the_window_closes_it_and_says_so_in_one_line(monkeypatch, capsys):
    import pygame

    from vehicles.frontend import app as app_module

    def interrupted(self, seconds, events):
        raise KeyboardInterrupt

    monkeypatch.setattr(app_module.App, "frame", interrupted)
    assert main(["play", str(LEVELS / "braitenberg-2a.toml")]) == EXIT_INTERRUPTED
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 1 and lines[0].endswith(" play: interrupted (Ctrl+C)"), lines
    assert not pygame.display.get_init()  # the window was closed as on leaving


def test_the_window_commands_without_a_display_say_so_and_exit_2():
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env.pop("SDL_VIDEODRIVER", None)
    for args in (["main.py"], ["main.py", "play", "levels/braitenberg-2a.toml"]):
        out = command(*args, env=env)
        assert out.returncode == EXIT_BAD_INPUT
        lines = out.stderr.strip().splitlines()
        assert len(lines) == 1 and "no display" in lines[0]


def test_a_display_or_a_chosen_driver_lets_the_window_open():
    assert no_display({"DISPLAY": ":0"}, "linux") == ""
    assert no_display({"SDL_VIDEODRIVER": "dummy"}, "linux") == ""
    assert no_display({}, "win32") == ""
    assert "no display" in no_display({}, "linux")


def test_a_bad_level_opened_from_the_command_line_exits_2_after_its_error_screen(monkeypatch):
    from vehicles.frontend import app as app_module
    from vehicles.frontend.screens.error import ErrorScreen

    shown = []

    def close_at_once(self):
        shown.append(type(self.screen))
        return 0

    monkeypatch.setattr(app_module.App, "run", close_at_once)
    assert app_module.play("tests/data/bad_toml.toml") == EXIT_BAD_INPUT
    assert app_module.play(str(LEVELS / "braitenberg-2a.toml")) == 0
    assert shown[0] is ErrorScreen


def test_an_install_finds_the_shipped_folders_in_its_data_folder(tmp_path, monkeypatch):
    from vehicles import resources

    share = tmp_path / "env" / "share" / "vehicles"
    (share / "levels").mkdir(parents=True)
    (share / "assets").mkdir()
    (share / "assets" / "theme.json").write_text("{}")
    (tmp_path / "site-packages" / "levels").mkdir(parents=True)  # someone else's folder
    monkeypatch.setattr(resources, "PROJECT_ROOT", tmp_path / "site-packages")
    monkeypatch.setattr(resources.sysconfig, "get_path", lambda name: str(tmp_path / "env"))
    assert resources.shipped_root() == share


@pytest.mark.slow
def test_usage_lines_name_the_command_as_it_was_started():
    for args, name in ((["main.py"], "main.py"), (["-m", "vehicles"], "python -m vehicles")):
        out = command(*args, "--help")
        assert out.returncode == 0, out.stderr
        assert out.stdout.startswith(f"usage: {name} ")
        refused = command(*args, "run")  # no level: argparse's own refusal
        assert refused.returncode == EXIT_BAD_INPUT
        assert f"{name} run: error:" in refused.stderr
