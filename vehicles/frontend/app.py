"""The window and its loop: events to the UI first, then to the screen; update; draw.

A pygame_gui manager sees every event first (its ``process_events`` returns True when a widget
used it); the rest go to the current screen. The window is resizable and the screens lay
themselves out again when it changes size.

A campaign level's par comes from running its reference solution headless; that run happens on
one background thread when the level opens (it takes up to a few seconds), so the result card
rarely waits for it.

On a first run the simulation's kernels compile in a worker process behind the title screen
(:mod:`vehicles.frontend.preparing`); a level or replay opened before they are ready waits on
a screen of its own (:meth:`App.when_prepared`).
"""

from __future__ import annotations

import gc
import sys
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import TYPE_CHECKING

import pygame
import pygame_gui
from pygame_gui.elements import UITextEntryLine

from vehicles.campaign.entries import Entry, index_of_level, load_campaign, par
from vehicles.campaign.progress import ProgressStore
from vehicles.errors import InputError, Problem
from vehicles.frontend import preparing as first_run
from vehicles.frontend.preparing import CAPTION, PreparingScreen
from vehicles.frontend.screens.base import Screen
from vehicles.level import load_level
from vehicles.level.schema import LevelSpec
from vehicles.play.puzzle import Puzzle, puzzle_for
from vehicles.preparation import Preparation
from vehicles.replay.format import Replay
from vehicles.resources import ASSETS_DIR, CAMPAIGN_FILE
from vehicles.run.summary import Summary

if TYPE_CHECKING:
    from vehicles.frontend.screens.replay import ReplayScreen

WINDOW_SIZE = (1280, 720)  # pixels, at start
MIN_WINDOW = (960, 600)  # pixels
FRAME_RATE = 60  # frames per second aimed at
IDLE_WAIT_MS = 250  # while nothing moves, a frame waits this long for input at most
EXIT_BAD_INPUT = 2  # as vehicles.run.cli
THEME = ASSETS_DIR / "theme.json"
TITLE = "Vehicles"
PRELOADED_FONTS: list[dict[str, str | int | float]] = [  # fonts the theme and help text use
    {"name": "noto_sans", "point_size": 14, "style": "bold", "antialiased": "1"},
]


NOTE_SECONDS = 8.0  # how long the title screen shows a note about the screen just left


class App:
    """The game: one window, one UI manager, one screen at a time.

    Args:
        size: the window's size in pixels.
        preparing: starts the first run's compile and returns it (None: nothing to compile);
            default :func:`~vehicles.frontend.preparing.start_preparation`.
    """

    def __init__(
        self,
        size: tuple[int, int] = WINDOW_SIZE,
        preparing: Callable[[], Preparation | None] | None = None,
    ) -> None:
        #: The first run's compile in its worker process (None: the kernels are cached).
        self.preparation = (preparing or first_run.start_preparation)()
        self._noted = False  # whether the end of that compile has been seen to
        pygame.display.init()  # no mixer: the game makes no sound, and audio set-up is noisy
        pygame.font.init()
        pygame.display.set_caption(TITLE if self.preparation is None else CAPTION)
        self.window = pygame.display.set_mode(size, pygame.RESIZABLE)
        self.manager = pygame_gui.UIManager(size, THEME)
        self.manager.preload_fonts(PRELOADED_FONTS)
        self.running = True
        self.progress = ProgressStore()
        #: How the network editor stands over the world, as the player last chose (kept from
        #: level to level for the session): "overlay", "translucent" or "docked".
        self.editor_mode = "overlay"
        self._campaign: list[Entry] | None = None
        self._pars: dict[str, Future[Summary]] = {}  # campaign level's key: its par
        self._background: ThreadPoolExecutor | None = None  # runs reference solutions
        self.screen: Screen = Screen(self)
        self.show_title()

    # -- screens -------------------------------------------------------------------------

    def switch(self, screen: Screen) -> None:
        self.screen.close()
        self.manager.clear_and_reset()
        self.screen = screen
        screen.layout(self.window.get_size())
        # What a screen builds (widgets, the level, the world) lives as long as the screen.
        # Left in the collector's care, a full collection walks all of it and stalls a frame
        # for tens of milliseconds; frozen, collections only look at what frames allocate.
        # The last screen's objects are unfrozen first, so they can be collected.
        gc.unfreeze()
        gc.collect()
        gc.freeze()

    def show_title(self, note: str | None = None) -> None:
        """The title screen; ``note`` is said on it (a word about the screen just left)."""
        from vehicles.frontend.screens.title import TitleScreen

        screen = TitleScreen(self)
        self.switch(screen)
        if note and screen.campaign is not None:
            screen.campaign.message.say(note, hold=NOTE_SECONDS)

    def open_level(
        self, path: Path | str, sandbox: bool = False, campaign_index: int | None = None
    ) -> bool:
        """Play a level file, or show what is wrong with it; whether it opened. A level with
        a goal is played as a puzzle (briefing, result, progress); ``campaign_index`` says it
        is that level of the campaign (par, Next)."""
        from vehicles.frontend.screens.error import ErrorScreen

        try:
            level = load_level(path)
            if campaign_index is not None:
                self.campaign()
        except InputError as exc:
            self.switch(ErrorScreen(self, exc))
            return False
        if sandbox:
            level = level.model_copy(update={"editable": True})
        name = level.name or Path(path).stem
        self.when_prepared(lambda: self._play(level, path, sandbox, campaign_index), name)
        return True

    def _play(
        self, level: LevelSpec, path: Path | str, sandbox: bool, campaign_index: int | None
    ) -> None:
        from vehicles.frontend.screens.play import PlayScreen

        puzzle = None if sandbox else self.puzzle_of(level, path, campaign_index)
        screen = PlayScreen(self, level, str(path), puzzle=puzzle)
        self.switch(screen)
        screen.offer_autosave()

    def when_prepared(self, then: Callable[[], None], what: str) -> None:
        """Run ``then`` (it opens ``what``, which runs the simulation) now if the kernels are
        ready, else show a screen that waits for them with progress and then runs it."""
        if self.preparation is None or self.preparation.finished:
            then()
        else:
            self.switch(PreparingScreen(self, then, what))

    def puzzle_of(
        self, level: LevelSpec, path: Path | str, campaign_index: int | None = None
    ) -> Puzzle | None:
        """The puzzle a level from ``path`` is played as (None: it has no goal): the campaign's
        level ``campaign_index``, or the campaign's level of that file if it names it (its par,
        progress and Next), else a puzzle of its own."""
        if campaign_index is None:
            campaign_index = self._campaign_index(path)
        campaign = self._campaign if campaign_index is not None else None
        puzzle = puzzle_for(level, str(path), self.progress, campaign, campaign_index)
        if puzzle is not None and campaign is not None and campaign_index is not None:
            puzzle.par_future = self._par_of(campaign[campaign_index])
        return puzzle

    def open_replay(self, path: Path | str, back: Callable[[], None] | None = None) -> None:
        """Play a replay file back, or show what is wrong with it; ``back`` opens the screen
        its Back (and Esc) returns to (default: the title screen)."""
        from vehicles.frontend.screens.error import ErrorScreen
        from vehicles.frontend.screens.replay import ReplayScreen
        from vehicles.replay.format import load_replay
        from vehicles.replay.playback import DivergenceError

        try:
            replay = load_replay(path)
        except InputError as exc:
            self.switch(ErrorScreen(self, exc, "This replay cannot be played"))
            return

        def watch() -> None:
            try:
                screen = ReplayScreen(self, replay, str(path), back=back)
            except InputError as exc:
                self.switch(ErrorScreen(self, exc, "This replay cannot be played"))
                return
            except DivergenceError as exc:
                error = InputError(str(path), [Problem(("commands",), str(exc))])
                self.switch(ErrorScreen(self, error, "This replay cannot be played"))
                return
            self.switch(screen)

        self.when_prepared(watch, f"The replay {Path(path).name}")

    def watch(self, replay: Replay, source: str, back: Callable[[], None]) -> ReplayScreen:
        """Play a run just had back in the replay player; ``back`` returns from it. Returns
        the player, shown."""
        from vehicles.frontend.screens.replay import ReplayScreen

        screen = ReplayScreen(self, replay, source, back=back)
        self.switch(screen)
        return screen

    def show_replays(self) -> None:
        from vehicles.frontend.screens.replays import ReplayListScreen

        self.switch(ReplayListScreen(self))

    def campaign(self) -> list[Entry]:
        """The campaign's levels in order (read once).

        Raises:
            InputError: the campaign file or a level it names is bad.
        """
        if self._campaign is None:
            self._campaign = load_campaign(CAMPAIGN_FILE)
        return self._campaign

    def _campaign_index(self, path: Path | str) -> int | None:
        """Where a level file stands in the campaign (it is then played as that level: its
        par, its progress, Next), or None when the campaign does not name it or cannot be
        read (the level is then played on its own)."""
        index = index_of_level(CAMPAIGN_FILE, path)
        if index is None:
            return None
        try:
            self.campaign()
        except InputError:
            return None
        return index

    def _par_of(self, entry: Entry) -> Future[Summary]:
        """A campaign level's par, run once per session in the background."""
        if entry.key not in self._pars:
            if self._background is None:
                self._background = ThreadPoolExecutor(max_workers=1)
            self._pars[entry.key] = self._background.submit(par, entry)
        return self._pars[entry.key]

    def stop_background(self) -> None:
        """Drop the par runs not started yet; the one running finishes on its own."""
        if self._background is not None:
            self._background.shutdown(wait=False, cancel_futures=True)
            self._background = None
            self._pars = {k: f for k, f in self._pars.items() if f.done()}

    def open_campaign(self, index: int) -> None:
        """Play the campaign's level ``index`` (0 is the first)."""
        from vehicles.frontend.screens.error import ErrorScreen

        try:
            entry = self.campaign()[index]
        except InputError as exc:
            self.switch(ErrorScreen(self, exc))
            return
        self.open_level(entry.level_path, campaign_index=index)

    # -- the loop ------------------------------------------------------------------------

    def frame(self, seconds: float, events: list[pygame.event.Event]) -> None:
        """One frame: ``seconds`` of real time passed and these events arrived."""
        if self.preparation is not None and self.preparation.finished and not self._noted:
            self._prepared()
        for event in events:
            if event.type == pygame.QUIT:
                self.running = False
                continue
            if event.type == pygame.VIDEORESIZE:
                self.resize(event.size)
                continue
            if event.type == pygame.WINDOWSIZECHANGED:
                self.resize((event.x, event.y))
                continue
            if self.manager.process_events(event):
                continue
            if self._typing(event):
                continue
            self.screen.handle(event)
            if event.type == pygame_gui.UI_TEXT_ENTRY_FINISHED:
                self._done_typing(event.ui_element)
        self.manager.update(seconds)
        self.screen.update(seconds)
        self.screen.draw(self.window)
        self.manager.draw_ui(self.window)

    def _done_typing(self, entry: object) -> None:
        """Enter in a field ends typing there, taken or refused: the keyboard is the game's
        again (a refused value kept the field, and the next shortcut typed into it)."""
        if isinstance(entry, UITextEntryLine) and entry.is_focused:
            entry.unfocus()
            self.manager.set_focus_set(None)

    def _prepared(self) -> None:
        """The first run's compile has ended: the window's own title again, and the reason
        on standard error if it failed (the kernels then compile as levels start)."""
        assert self.preparation is not None
        if self.preparation.failure is not None:
            print(f"vehicles: preparing failed: {self.preparation.failure}", file=sys.stderr)
        pygame.display.set_caption(TITLE)
        self._noted = True

    def _typing(self, event: pygame.event.Event) -> bool:
        """While a text field has focus, keys are the field's: no shortcut fires. Esc leaves
        the field (and does nothing else)."""
        if event.type not in (pygame.KEYDOWN, pygame.KEYUP):
            return False
        focused = [e for e in self.manager.get_focus_set() or () if isinstance(e, UITextEntryLine)]
        if not focused:
            return False
        if event.type == pygame.KEYDOWN and event.key == pygame.K_ESCAPE:
            for entry in focused:
                entry.unfocus()
            self.manager.set_focus_set(None)
        return True

    def resize(self, size: tuple[int, int]) -> None:
        """Fit the window and the screen to a new size (the window's own events say when); a
        size the screen is already laid out for changes nothing (SDL also reports a window
        made at its size, and a new layout rebuilds every panel)."""
        size = (max(size[0], MIN_WINDOW[0]), max(size[1], MIN_WINDOW[1]))
        if size == self.window.get_size() and tuple(self.manager.window_resolution) == size:
            return
        if size != self.window.get_size():
            self.window = pygame.display.set_mode(size, pygame.RESIZABLE)
        self.manager.set_window_resolution(size)
        self.screen.layout(size)

    def events(self) -> list[pygame.event.Event]:
        """The events that arrived; when the screen is idle (paused, nothing animating) and
        none did, wait for one up to :data:`IDLE_WAIT_MS`, so an idle window uses almost no
        processor time and still answers input at once."""
        events = pygame.event.get()
        if events or not self.screen.idle():
            return events
        first = pygame.event.wait(IDLE_WAIT_MS)
        if first.type == pygame.NOEVENT:
            return []
        return [first, *pygame.event.get()]

    def run(self) -> int:
        """Run the window until it is closed; Ctrl+C in the terminal closes it the same way
        (the screen keeps what it must) and is raised again for the command line's one line."""
        clock = pygame.time.Clock()
        try:
            while self.running:
                events = self.events()
                seconds = clock.tick(FRAME_RATE) / 1000.0
                self.frame(seconds, events)
                pygame.display.flip()
        finally:
            self.screen.close()  # a screen keeps what it must (a play screen: its replays)
            self.stop_background()
            if self.preparation is not None:
                self.preparation.stop()
            pygame.quit()
        return 0


def play(path: str | None = None, sandbox: bool = False) -> int:
    """Open the game: the title screen, a level, or the sandbox. Exit status 2 (bad input)
    if the level given could not be opened, once the player closes its error screen."""
    from vehicles.frontend.screens.title import SANDBOX_LEVEL

    app = App()
    opened = True
    if sandbox:
        opened = app.open_level(SANDBOX_LEVEL, sandbox=True)
    elif path is not None:
        opened = app.open_level(path)
    status = app.run()
    return status if opened else EXIT_BAD_INPUT


def play_replay(path: str) -> int:
    """Open the game on a replay."""
    app = App()
    app.open_replay(path)
    return app.run()
