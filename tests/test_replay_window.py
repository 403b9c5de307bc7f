"""Replays in the window: every run is recorded and verifies; playback scrubs, shows the
network read-only, and Take over plays on from there."""

import subprocess
import sys

import numpy as np
import pygame
import pytest
from pygame_gui.elements import UITextBox

from tests.conftest import LEVELS, ROOT
from tests.frontend_util import click, frame, key, press, type_into
from vehicles.commands import RemoveObject, SetSensor
from vehicles.frontend.app import App
from vehicles.frontend.screens.error import ErrorScreen
from vehicles.frontend.screens.play import PlayScreen
from vehicles.frontend.screens.replay import ReplayScreen
from vehicles.frontend.screens.replays import ReplayListScreen
from vehicles.frontend.screens.title import TitleScreen
from vehicles.frontend.trails import TRAIL_EVERY, TRAIL_POINTS
from vehicles.level import load_level, save_level
from vehicles.level.io import level_from_data
from vehicles.network.edits import AddNode
from vehicles.replay import load_replay, verify
from vehicles.replay.store import replay_folder, saved_replays

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

SIZE = (1280, 720)


@pytest.fixture
def app():
    application = App(SIZE)
    yield application
    application.screen.close()
    pygame.quit()


def run_frames(app, count):
    for _ in range(count):
        frame(app)


def played(app) -> PlayScreen:
    """A run in the window with live edits: a sensor change, a drag, a deletion."""
    app.open_level(LEVELS / "paper-path-finding.toml")
    screen = app.screen
    assert isinstance(screen, PlayScreen)
    key(app, pygame.K_SPACE, " ")
    run_frames(app, 20)
    screen.do(SetSensor("seeker", "left_range", "range", [0, 70]))
    run_frames(app, 10)
    screen.do(RemoveObject("seeker3"))
    run_frames(app, 10)
    key(app, pygame.K_SPACE, " ")
    return screen


def test_f5_keeps_the_run_as_a_replay_that_verifies_and_says_where(app):
    screen = played(app)
    key(app, pygame.K_F5)
    [path] = saved_replays()
    assert path.parent == replay_folder()
    assert screen.control.message.text == f"Replay kept in {path}"
    replay = load_replay(path)
    assert [c.name for _, c in replay.commands] == ["sensor", "remove"]
    assert replay.end_step == screen.world.step_count > 30
    assert replay.level == screen.world.origin
    fresh = subprocess.run(
        [sys.executable, "main.py", "replay", str(path), "--verify"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert fresh.returncode == 0, fresh.stderr


def test_a_reset_starts_a_new_recording_and_leaving_keeps_both(app):
    screen = played(app)
    key(app, pygame.K_r, "r")
    key(app, pygame.K_PERIOD, ".")
    key(app, pygame.K_PERIOD, ".")
    assert screen.world.step_count == 2
    key(app, pygame.K_ESCAPE)
    assert isinstance(app.screen, TitleScreen)
    replays = [load_replay(p) for p in saved_replays()]
    assert sorted(r.end_step for r in replays)[0] == 2 and len(replays) == 2
    assert all(verify(r).ok for r in replays)
    # the reset run started from the level as edited, without seeker3
    short = min(replays, key=lambda r: r.end_step)
    assert "seeker3" not in [v.name for v in short.level.vehicles]


def test_a_run_that_never_stepped_is_not_kept(app):
    played(app)
    key(app, pygame.K_r, "r")  # a new run, edited and left before its first step
    app.screen.do(RemoveObject("seeker2"))
    key(app, pygame.K_ESCAPE)
    assert [load_replay(p).end_step > 0 for p in saved_replays()] == [True]


def test_the_level_end_keeps_the_replay(app):
    app.open_level(LEVELS / "braitenberg-2b.toml")
    screen = app.screen
    key(app, pygame.K_SPACE, " ")
    for _ in range(400):
        frame(app, seconds=0.25)
        if screen.world.goal_status.state != "running":
            break
    assert screen.world.goal_status.state == "met"
    [path] = saved_replays()
    assert "replay kept in" in screen.control.message.text
    assert load_replay(path).outcome["goal"] == "met"


def test_the_replays_list_plays_one_back_and_the_scrub_bar_seeks(app):
    played(app)
    key(app, pygame.K_F5)
    key(app, pygame.K_ESCAPE)
    press(app, app.screen.replays)
    assert isinstance(app.screen, ReplayListScreen) and len(app.screen.titles) == 1
    press(app, app.screen.list.item_list[0]["button_element"])
    press(app, app.screen.watch)
    screen = app.screen
    assert isinstance(screen, ReplayScreen)
    end = screen.playback.end
    for _ in range(200):  # let the index reach the end
        frame(app)
        if screen.playback.indexed:
            break
    bar = screen.scrub_rect()
    click(app, (bar.x + bar.width // 2, bar.centery))
    assert abs(screen.playback.step - end // 2) <= end / bar.width + 1
    click(app, (bar.right - 1, bar.centery))
    assert screen.playback.step == end
    key(app, pygame.K_SPACE, " ")  # at the end, Space plays it again from the start
    assert not screen.clock.paused and screen.playback.step < end
    for _ in range(200):
        frame(app)
        if screen.clock.paused:
            break
    assert screen.playback.step == end  # and it stops at the end
    assert screen.label.text.startswith("The end of the replay")
    click(app, (bar.x + bar.width // 2, bar.centery))  # scrubbed back: no longer the end
    assert screen.playback.step < end and screen.label.text == ""


def test_the_network_is_read_only_and_take_over_records_a_new_run(app):
    played(app)
    key(app, pygame.K_F5)
    [path] = saved_replays()
    (sensor_step, _), (remove_step, _) = load_replay(path).commands
    between = (sensor_step + remove_step) // 2
    app.open_replay(path)
    screen = app.screen
    screen.seek_to = between
    frame(app)
    assert screen.playback.step == between
    where = screen.camera.point_to_screen(screen.world.pose("seeker1")[0])
    click(app, where)
    assert screen.view.selected == "seeker1"
    key(app, pygame.K_n, "n")
    assert screen.editor is not None
    journal = list(screen.world.journal)
    assert not screen.editor.apply(AddNode("random"))
    assert screen.world.journal == journal  # nothing changed
    press(app, screen.take)
    play = app.screen
    assert isinstance(play, PlayScreen) and play.world.step_count == between
    key(app, pygame.K_PERIOD, ".")
    key(app, pygame.K_F5)
    kept = max(saved_replays(), key=lambda p: p.stat().st_mtime_ns)
    taken = load_replay(kept)
    assert taken.end_step == between + 1 and [c.name for _, c in taken.commands] == ["sensor"]
    assert verify(taken).ok


def test_a_bad_replay_opens_an_error_screen(app, tmp_path):
    bad = tmp_path / "bad.replay.json.gz"
    bad.write_bytes(b"\x1f\x8b\x08\x00 truncated")
    app.open_replay(bad)
    assert isinstance(app.screen, ErrorScreen)
    assert app.screen.heading == "This replay cannot be played"
    assert "not a readable gzip file" in app.screen.error.render()


def test_the_control_panel_switches_keyframe_control_and_sets_the_present_time(app, tmp_path):
    from tests.test_keyframes import GHOST

    level = load_level(LEVELS / "paper-path-finding.toml")
    data = level.model_dump(mode="json", by_alias=True, exclude_none=True)
    data["props"] = [
        {
            **GHOST,
            "position": [100.0, 400.0],
            "keyframes": [
                {"time": 0.0, "position": [100.0, 400.0]},
                {"time": 4.0, "position": [900.0, 400.0]},
            ],
        }
    ]
    path = tmp_path / "ghost.toml"
    save_level(level_from_data(data, str(path)), path)
    app.open_level(path)
    frame(app)
    screen = app.screen
    ghost = screen.world.by_name["ghost"]
    assert ghost.control == "keyframes" and screen.control.keyframes.text == "Behaviour"
    press(app, screen.control.keyframes)
    assert ghost.control == "behaviour" and screen.control.keyframes.text == "Keyframes"
    press(app, screen.control.keyframes)
    assert ghost.control == "keyframes"
    type_into(app, screen.control.present, "2")
    assert screen.world.present_time == 2.0
    assert screen.world.pose("ghost")[0] == (500.0, 400.0)
    assert screen.control.message.text == "Present time 2 s"
    type_into(app, screen.control.present, "-1")
    assert screen.control.message.text.startswith("Refused:")
    assert screen.world.present_time == 2.0
    key(app, pygame.K_PERIOD, ".")  # Enter gave the keyboard back: a shortcut again
    key(app, pygame.K_F5)
    [kept] = saved_replays()
    names = [c.name for _, c in load_replay(kept).commands]
    assert names == ["control", "control", "present"]
    assert verify(load_replay(kept)).ok


def replaying(app) -> ReplayScreen:
    """The replay of :func:`played`'s run (kept by F5), opened and drawn once."""
    played(app)
    key(app, pygame.K_F5)
    [path] = saved_replays()
    app.open_replay(path)
    frame(app)
    return app.screen


def test_the_replay_screens_keys_and_buttons(app):
    screen = replaying(app)
    key(app, pygame.K_PERIOD, ".")
    assert screen.playback.step == 1 and screen.clock.paused
    press(app, screen.step)
    assert screen.playback.step == 2
    speed = screen.clock.speed
    key(app, pygame.K_PLUS, "+")
    press(app, screen.faster_button)
    assert screen.clock.speed == 4 * speed
    key(app, pygame.K_MINUS, "-")
    assert screen.clock.speed == 2 * speed
    key(app, pygame.K_n, "n")
    assert screen.editor is None and screen.label.text.startswith("Click a vehicle first")
    for _ in range(200):
        frame(app)
        if screen.playback.indexed:
            break
    assert screen.idle()  # stopped and indexed: the window may wait for input
    press(app, screen.run)
    assert not screen.clock.paused and not screen.idle()
    key(app, pygame.K_ESCAPE)
    assert isinstance(app.screen, TitleScreen)


def test_watch_with_nothing_chosen_says_so_and_back_returns_to_the_list(app):
    played(app)
    key(app, pygame.K_F5)
    key(app, pygame.K_ESCAPE)
    [path] = saved_replays()
    seconds = load_replay(path).end_step * 0.02  # the level's time step
    (replay_folder() / "broken.replay.json.gz").write_bytes(b"not a replay")
    press(app, app.screen.replays)
    listing = app.screen
    kept = next(t for t in listing.titles if "broken" not in t)
    assert f"Path finding: left at {seconds:.2f} s, goal not decided" in kept
    assert any("cannot be read" in t for t in listing.titles if "broken" in t)
    press(app, listing.watch)
    assert app.screen is listing and "Choose a replay" in listing.note.text
    press(app, listing.list.item_list[listing.titles.index(kept)]["button_element"])
    press(app, listing.watch)
    assert isinstance(app.screen, ReplayScreen)
    key(app, pygame.K_F1)
    help_text = help_shown(app.screen.help)
    assert "Take over" in help_text and "Ctrl+S" not in help_text  # what applies here only
    key(app, pygame.K_ESCAPE)  # closes the help
    key(app, pygame.K_ESCAPE)
    assert isinstance(app.screen, ReplayListScreen)


def help_shown(window) -> str:
    """The text of a help window."""
    [box] = [e for e in window.get_container().elements if isinstance(e, UITextBox)]
    return box.html_text


def test_the_replay_marks_the_goal_region_as_play_does(app):
    from vehicles.frontend.hud import GOAL_COLOUR

    screen = replaying(app)
    goal = screen.world.by_name[screen.replay.level.goal.region]
    cx, cy = screen.camera.point_to_screen(goal.position)
    reach = round(goal.shape.bounding_radius() * screen.camera.zoom) + 30
    window = app.window
    w, h = window.get_size()
    ring = [
        (x, y)
        for x in range(max(round(cx) - reach, 0), min(round(cx) + reach, w))
        for y in range(max(round(cy) - reach, 0), min(round(cy) + reach, h))
        if window.get_at((x, y))[:3] == GOAL_COLOUR
    ]
    assert len(ring) > 50  # the goal's halo, in the goal's colour, around the region


def test_the_replays_long_file_name_wraps_inside_its_panel(app):
    replaying(app)
    frame(app)
    window = app.window
    w, _ = window.get_size()
    edge = [window.get_at((x, y))[:3] for x in range(w - 4, w) for y in range(0, 60)]
    assert set(edge) == {(26, 28, 38)}  # the panel's colour only: no text ran past its edge


def test_trails_are_drawn_as_they_were_after_a_seek(app):
    played(app)
    key(app, pygame.K_F5)
    [path] = saved_replays()
    app.open_replay(path)
    screen = app.screen
    screen.playback.build_index()  # what a while of playing does
    middle = screen.playback.end // 2
    screen.seek_to = middle
    frame(app)
    assert screen.playback.step == middle
    trails = screen.view.trails
    kept = min(middle // TRAIL_EVERY + 1, TRAIL_POINTS)  # the path that led here
    assert trails.filled == kept > 2
    names = [o.name for o in screen.world.moving]
    last = trails.ordered()[-1]
    here = np.array([screen.world.pose(n)[0] for n in names])
    assert np.abs(last - here).max() < 30.0  # the trail ends where the vehicles are
