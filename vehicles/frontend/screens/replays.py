"""The replays kept in the user's data folder, newest first, to watch again.

A file that cannot be read (corrupt, hand-edited, over a limit, gone since the folder was
listed) is listed as one that cannot be read; listing never raises.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import pygame
import pygame_gui
from pygame_gui.elements import UIButton, UILabel, UISelectionList

from vehicles.errors import InputError, printable
from vehicles.frontend.screens.base import Screen
from vehicles.frontend.widgets import item_list
from vehicles.replay.format import Replay, load_replay
from vehicles.replay.store import REPLAY_SUFFIX, replay_folder, saved_replays

if TYPE_CHECKING:
    from vehicles.frontend.app import App

MARGIN = 40  # pixels
DETAILED = 100  # newest replays whose title says the level and the result (1-5 ms each)


def replay_title(path: Path, detailed: bool = True) -> str:
    """What the list shows for a replay file: when it was kept (local time), with
    ``detailed`` the level's title and how the run ended, and the file's name (which makes
    each title unique)."""
    import datetime

    name = printable(path.name.removesuffix(REPLAY_SUFFIX))
    try:
        moment = datetime.datetime.fromtimestamp(path.stat().st_mtime)
    except (OSError, ValueError, OverflowError):  # gone since listed, a time out of range
        return f"cannot be read  -  {name}"
    when = moment.strftime("%Y-%m-%d %H:%M")
    if not detailed:
        return f"{when}  -  {name}"
    try:
        replay = load_replay(path)
    except InputError:
        return f"{when}  -  cannot be read  -  {name}"
    return f"{when}  -  {printable(replay.level.name)}: {_result(replay)}  -  {name}"


def _result(replay: Replay) -> str:
    """How a recorded run ended, in a few words."""
    outcome = replay.outcome or {}
    seconds = f"{replay.end_step * replay.level.world.time_step:.2f} s"
    goal = outcome.get("goal")
    if goal == "met":
        return f"goal met in {seconds}"
    if goal == "failed":
        return f"goal failed at {seconds}"
    if goal == "running":
        return f"left at {seconds}, goal not decided"
    return f"{seconds}, no goal"


class ReplayListScreen(Screen):
    def __init__(self, app: App) -> None:
        super().__init__(app)
        self.paths = saved_replays()
        # the newest in full (each is read); older ones by name and time only
        self.titles = [replay_title(p, k < DETAILED) for k, p in enumerate(self.paths)]
        self.widgets: list = []

    def layout(self, size: tuple[int, int]) -> None:
        self.close()
        w, h = size
        m = self.app.manager
        heading = UILabel(
            pygame.Rect(MARGIN, MARGIN, w - 2 * MARGIN, 50),
            "Replays",
            m,
            object_id="#title_heading",
        )
        where = f"Every run is kept in {replay_folder()}"
        if not self.paths:
            where = f"No replays yet: play a level (F5 keeps one). Folder: {replay_folder()}"
        self.note = UILabel(pygame.Rect(MARGIN, MARGIN + 50, w - 2 * MARGIN, 24), where, m)
        list_height = h - 2 * MARGIN - 150
        self.list = UISelectionList(
            pygame.Rect(MARGIN, MARGIN + 90, w - 2 * MARGIN, list_height),
            item_list(self.titles),
            m,
        )
        y = MARGIN + 100 + list_height
        self.watch = UIButton(
            pygame.Rect(MARGIN, y, 160, 40), "Watch", m, tool_tip_text="Play the chosen replay"
        )
        self.back = UIButton(pygame.Rect(w - MARGIN - 120, y, 120, 40), "Back", m)
        self.widgets = [heading, self.note, self.list, self.watch, self.back]

    def chosen(self) -> Path | None:
        title = self.list.get_single_selection()
        return self.paths[self.titles.index(title)] if title in self.titles else None

    def handle(self, event: pygame.event.Event) -> None:
        watch = (
            event.type == pygame_gui.UI_BUTTON_PRESSED and event.ui_element is self.watch
        ) or event.type == pygame_gui.UI_SELECTION_LIST_DOUBLE_CLICKED_SELECTION
        chosen = self.chosen() if watch else None
        if chosen is not None:
            self.app.open_replay(chosen, back=self.app.show_replays)
        elif watch:
            self.note.set_text("Choose a replay in the list first, then Watch (or double-click it)")
        elif (event.type == pygame_gui.UI_BUTTON_PRESSED and event.ui_element is self.back) or (
            event.type == pygame.KEYDOWN and event.key == pygame.K_ESCAPE
        ):
            self.app.show_title()

    def close(self) -> None:
        for widget in self.widgets:
            widget.kill()
        self.widgets = []
