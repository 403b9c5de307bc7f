"""Watching a replay: run/stop, speed, single step and a scrub bar with the player's edits
marked; the active object's live values; the network editor read-only; Take over.

The screen holds a :class:`~vehicles.replay.playback.Playback` (the model: re-simulation and
seeking) and draws its world with the play screen's view. While it plays, the playback builds
its index of world copies a few milliseconds a frame; the scrub bar shows how far it reaches,
and a seek goes no further than that (it would have to simulate everything in between).
"Take over" turns the replay into a normal run from the step shown: a play screen whose
recording starts with the replay's commands up to there.

Why: a click on the scrub bar with a vehicle active, or on a point of the active vehicle's
trail, shows the Why panel (:mod:`vehicles.frontend.why_panel`) of that vehicle in that step,
with a line from each sensor to what it saw; while the playback stands still, the panel
explains the step shown (a single step explains the next one).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import pygame
import pygame_gui
from pygame_gui.elements import UIButton, UIPanel, UIWindow

from vehicles.commands import Command, CommandError
from vehicles.explain.at_step import why_at
from vehicles.frontend.camera import Camera
from vehicles.frontend.clock import SimulationClock
from vehicles.frontend.editor.overlay import NetworkEditor
from vehicles.frontend.hud import Hud
from vehicles.frontend.screens.base import Screen
from vehicles.frontend.screens.help import REPLAY_SHORTCUTS, toggle_help
from vehicles.frontend.trails import TRAIL_EVERY, TRAIL_POINTS
from vehicles.frontend.view import WorldView
from vehicles.frontend.why_panel import WhyPanel, draw_sight
from vehicles.frontend.why_trail import trail_step
from vehicles.frontend.widgets import GAP, ROW_HEIGHT, Row, wrap
from vehicles.play.describe import describe
from vehicles.replay.format import Replay
from vehicles.replay.playback import DivergenceError, Playback
from vehicles.world.world import World

if TYPE_CHECKING:
    from vehicles.frontend.app import App

SCRUB_HEIGHT = 18  # pixels
PANEL_HEIGHT = ROW_HEIGHT + 2 * GAP  # pixels: the row of controls
BAR_HEIGHT = PANEL_HEIGHT + SCRUB_HEIGHT + 2 * GAP  # pixels: the controls and the scrub bar
PANEL_WIDTH = 300  # pixels: the active object's values
INDEX_SECONDS = 0.008  # real seconds a frame spent indexing ahead
INFO_LINE = 18  # pixels
INFO_COLOUR = (224, 226, 234)
SCRUB_BACK = (40, 44, 58)
SCRUB_INDEXED = (70, 76, 100)
SCRUB_DONE = (120, 170, 255)
MARKER = (255, 190, 60)
END_MESSAGE = "The end of the replay: Take over to play on"
READ_ONLY = "a replay is read-only: press Take over to change it from here"
KEY_ACTIONS = {
    pygame.K_SPACE: "toggle_run",
    pygame.K_PERIOD: "single_step",
    pygame.K_HOME: "fit",
    pygame.K_n: "toggle_editor",
    pygame.K_F1: "toggle_help",
    pygame.K_ESCAPE: "escape",
    pygame.K_PLUS: "faster",
    pygame.K_EQUALS: "faster",
    pygame.K_KP_PLUS: "faster",
    pygame.K_MINUS: "slower",
    pygame.K_KP_MINUS: "slower",
}


class ReadOnlySession:
    """What the network editor sees of a replay: the world at the step shown, and a refusal
    for every change."""

    def __init__(self, playback: Playback) -> None:
        self.playback = playback

    @property
    def world(self) -> World:
        return self.playback.world

    def do(self, command: Command, merge: bool = False) -> None:
        raise CommandError(READ_ONLY)

    def undo(self) -> str | None:
        raise CommandError(READ_ONLY)

    def redo(self) -> str | None:
        raise CommandError(READ_ONLY)


class ReplayScreen(Screen):
    """One replay, played back.

    Args:
        app: the application.
        replay: the recorded run.
        source: the replay file.
        back: opens the screen Back returns to (default: the title screen).
    """

    def __init__(
        self,
        app: App,
        replay: Replay,
        source: str = "",
        back: Callable[[], None] | None = None,
    ) -> None:
        super().__init__(app)
        self.replay = replay
        self.source = source
        self._back = back or app.show_title
        self.playback = Playback(replay, positions_every=TRAIL_EVERY)
        self.hud = Hud()  # marks the goal region, as in play
        self.camera = Camera()
        self.view = WorldView(self.world, self.camera)
        self._shown = (id(self.world), self.world.revision)
        self.clock = SimulationClock(replay.level.world.time_step)
        self.editor: NetworkEditor | None = None
        self._editing: str | None = None  # the vehicle whose network the editor shows
        self.help: UIWindow | None = None
        self.scrubbing = False
        self.seek_to: int | None = None
        self.message = ""
        self._size = (0, 0)
        self._fitted = False
        self._font: pygame.font.Font | None = None
        self.widgets: list = []
        self.why = WhyPanel(app.manager)

    @property
    def world(self) -> World:
        return self.playback.world

    # -- layout --------------------------------------------------------------------------

    def layout(self, size: tuple[int, int]) -> None:
        self.close_widgets()
        w, h = size
        self._size = size
        self.camera.reframe((0, 0, max(w - PANEL_WIDTH, 100), max(h - BAR_HEIGHT, 100)))
        if not self._fitted:
            self.camera.fit(self.world.spec.size)
            self._fitted = True
        m = self.app.manager
        self.panel = UIPanel(pygame.Rect(0, h - PANEL_HEIGHT, w, PANEL_HEIGHT), manager=m)
        row = Row(m, self.panel, GAP, GAP)
        self.run = row.button("Run", 70, "Play or stop the replay (Space)")
        self.step = row.button("Step", 60, "One motion step (.)")
        self.slower_button = row.button("-", 30, "Slower (-)")
        self.speed = row.label("1x", 46)
        self.faster_button = row.button("+", 30, "Faster (+)")
        self.time = row.label("", 240)
        self.take = row.button("Take over", 100, "Play on from here as a normal run")
        self.network = row.button("Network", 80, "The active vehicle's network, read-only (N)")
        self.help_button = row.button("?", 30, "Keyboard shortcuts (F1)")
        self.back_button = row.button("Back", 60, "Back where you came from (Esc)")
        self.label = row.label("", max(w - row.x - GAP, 40), object_id="#message")
        self.label.set_text(self.message)
        self.widgets = [self.panel]
        self.why.place(pygame.Rect(w - PANEL_WIDTH, 0, PANEL_WIDTH, h - BAR_HEIGHT))
        self._build_editor()

    def scrub_rect(self) -> pygame.Rect:
        w, h = self._size
        return pygame.Rect(GAP, h - BAR_HEIGHT + GAP, w - 2 * GAP, SCRUB_HEIGHT)

    def close_widgets(self) -> None:
        for widget in self.widgets:
            widget.kill()
        self.widgets = []

    def close(self) -> None:
        self.close_widgets()
        self.close_editor()
        self.why.kill()
        if self.help is not None:
            self.help.kill()

    # -- the loop ------------------------------------------------------------------------

    def update(self, seconds: float) -> None:
        if self.seek_to is not None:
            self._seek(self.seek_to)
            self.seek_to = None
        for _ in range(self.clock.advance(seconds)):
            if self.playback.at_end:
                self.clock.paused = True
                self.say(END_MESSAGE)
                break
            self.view.before_step()
            self._advance()
            self._follow_world()  # a recorded command may have added or removed an object
            self.view.after_step()
        self._follow_world()
        self._explain_shown()
        self.playback.build_index(INDEX_SECONDS)
        self.run.set_text("Run" if self.clock.paused else "Stop")
        speed = self.clock.speed
        self.speed.set_text(f"{speed:g}x" if speed >= 1 else f"1/{round(1 / speed)}x")
        end = self.replay.end_step * self.replay.level.world.time_step
        self.time.set_text(
            f"t = {self.world.time:.2f} / {end:.2f} s, step {self.playback.step}"
            f" / {self.playback.end}"
        )

    def idle(self) -> bool:
        """Stopped, not scrubbing and the index built: the window may wait for input."""
        busy = self.scrubbing or self.seek_to is not None or self.clock.step_requested
        return self.clock.paused and not busy and self.playback.indexed

    def _advance(self) -> None:
        try:
            self.playback.advance()
        except DivergenceError as exc:
            self.clock.paused = True
            self.say(f"The replay cannot go on: {exc}")

    def _seek(self, step: int) -> None:
        step = min(step, max(self.playback.reach, self.playback.step))
        try:
            self.playback.seek(step)
        except DivergenceError as exc:
            self.say(f"The replay cannot go on: {exc}")
        else:
            if self.message == END_MESSAGE and not self.playback.at_end:
                self.say("")  # scrubbed back from the end: no longer true
        self._moved()

    def _moved(self) -> None:
        """After a seek: draw the world at the step now, its trails as they were there."""
        self._follow_world(force=True)
        names = [o.name for o in self.world.moving]
        playback = self.playback
        path = playback.path(names, TRAIL_POINTS)
        self.view.trails.fill(path, playback.path_steps(TRAIL_POINTS))

    def explain(self, name: str, step: int) -> None:
        """Show why vehicle ``name`` did what it did in motion step ``step`` (the playback
        goes there, and the vehicle becomes active)."""
        try:
            why = why_at(self.playback, step, name)
        except (KeyError, ValueError, DivergenceError) as exc:
            missing = isinstance(exc, KeyError)
            self.say(f"{name} is not there in step {step}" if missing else f"Cannot explain: {exc}")
            self.why.close()  # until asked again
            return
        finally:
            self._moved()
        self.select(name)
        self.why.show(why)

    def _explain_shown(self) -> None:
        """While the playback stands still, the Why panel (when wanted) explains the step
        shown, for the active vehicle."""
        name, why = self.why.wanted, self.why.why
        if name is None or not self.clock.paused or self.scrubbing or self.seek_to is not None:
            return
        if why is None or (why.object, why.step) != (name, self.playback.step):
            self.explain(name, self.playback.step)

    def _follow_world(self, force: bool = False) -> None:
        """After a seek or an added or removed object, draw the world as it is now."""
        now = (id(self.world), self.world.revision)
        if now == self._shown and not force:
            return
        self._shown = now
        options, selected = self.view.options, self.view.selected
        self.view = WorldView(self.world, self.camera)
        self.view.options = options
        self.view.selected = selected if selected in self.world.by_name else None
        self.clock.time_step = self.world.spec.time_step
        if self.editor is not None and self.editor.vehicle not in self.world.by_name:
            self.close_editor()

    def draw(self, surface: pygame.Surface) -> None:
        surface.fill((18, 20, 28))
        self.view.draw(surface, self.clock.fraction)
        self.hud.draw_goal(surface, self.world, self.camera, self.replay.level.goal)
        why = self.why.why
        if why is not None and why.step == self.playback.step:
            draw_sight(surface, self.view, why)
        if self.editor is not None:
            self.editor.draw(surface)
        self._draw_scrub(surface)
        if not self.why.shown:
            self._draw_info(surface)

    def _draw_scrub(self, surface: pygame.Surface) -> None:
        bar = self.scrub_rect()
        end = max(self.playback.end, 1)
        w, h = self._size
        surface.fill((18, 20, 28), pygame.Rect(0, h - BAR_HEIGHT, w, BAR_HEIGHT - PANEL_HEIGHT))
        pygame.draw.rect(surface, SCRUB_BACK, bar)
        indexed = bar.copy()
        indexed.width = round(bar.width * min(self.playback.reach / end, 1.0))
        pygame.draw.rect(surface, SCRUB_INDEXED, indexed)
        done = bar.copy()
        done.width = round(bar.width * self.playback.step / end)
        pygame.draw.rect(surface, SCRUB_DONE, done)
        for step in self.replay.marker_steps:
            x = bar.x + round(bar.width * step / end)
            pygame.draw.line(surface, MARKER, (x, bar.y - 3), (x, bar.bottom + 2), 2)

    def _draw_info(self, surface: pygame.Surface) -> None:
        if self._font is None:
            self._font = pygame.font.Font(None, 20)
        w, h = self._size
        x = w - PANEL_WIDTH + GAP
        lines = [f"Replay: {Path(self.source).name}", f"level: {self.replay.level.name}", ""]
        name = self.view.selected
        if name is None:
            lines.append("Click an object to see its values")
        else:
            lines += [name, *describe(self.world, name)]
        area = pygame.Rect(w - PANEL_WIDTH, 0, PANEL_WIDTH, h - BAR_HEIGHT)
        surface.fill((26, 28, 38), area)
        room = PANEL_WIDTH - 2 * GAP  # long names wrap instead of running off the window
        lines = [part for text in lines for part in (wrap(self._font, text, room) or [""])]
        for k, text in enumerate(lines[: (h - BAR_HEIGHT) // INFO_LINE]):
            surface.blit(self._font.render(text, True, INFO_COLOUR), (x, GAP + k * INFO_LINE))

    # -- input ---------------------------------------------------------------------------

    def handle(self, event: pygame.event.Event) -> None:
        if self.why.handle(event):
            return
        if event.type == pygame_gui.UI_BUTTON_PRESSED:
            self._button(event.ui_element)
            return
        if self.editor is not None and self.editor.handle(event):
            if self.editor.wants_close:
                self.close_editor()
            return
        if event.type == pygame.KEYDOWN:
            action = KEY_ACTIONS.get(event.key)
            if action is not None:
                getattr(self, action)()
        elif event.type == pygame.MOUSEBUTTONDOWN and event.button == 1:
            if self.scrub_rect().inflate(0, GAP).collidepoint(event.pos):
                self.scrubbing = True
                self.seek_to = self.step_at(event.pos[0])
                self.why.wanted = self._active_vehicle() or self.why.wanted
            elif pygame.Rect(self.camera.viewport).collidepoint(event.pos):
                self._click_world(event.pos)
        elif event.type == pygame.MOUSEMOTION and self.scrubbing:
            self.seek_to = self.step_at(event.pos[0])
        elif event.type == pygame.MOUSEBUTTONUP:
            self.scrubbing = False
        elif event.type == pygame.MOUSEWHEEL:
            self.camera.zoom_at(pygame.mouse.get_pos(), event.precise_y or event.y)

    def _button(self, element: object) -> None:
        actions = {
            self.run: self.toggle_run,
            self.step: self.single_step,
            self.slower_button: self.slower,
            self.faster_button: self.faster,
            self.take: self.take_over,
            self.network: self.toggle_editor,
            self.help_button: self.toggle_help,
            self.back_button: self.back,
        }
        action = actions.get(element) if isinstance(element, UIButton) else None
        if action is not None:
            action()

    def _active_vehicle(self) -> str | None:
        """The active object, when it is a vehicle (or a motorised prop)."""
        obj = self.world.by_name.get(self.view.selected or "")
        return obj.name if obj is not None and obj.has_network else None

    def _click_world(self, pixel: tuple[int, int]) -> None:
        """Make the object clicked active; a click on the active vehicle's trail explains
        the step it was there."""
        name = self.view.pick(pixel)
        active = self._active_vehicle()
        if name is None and active is not None:
            hit = trail_step(self.view, self.camera, pixel, {active})
            if hit is not None:
                self.explain(*hit)
                return
        self.select(name)

    def step_at(self, x: int) -> int:
        """The step a pixel column of the scrub bar stands for."""
        bar = self.scrub_rect()
        fraction = min(max((x - bar.x) / max(bar.width, 1), 0.0), 1.0)
        return round(fraction * self.playback.end)

    # -- actions -------------------------------------------------------------------------

    def say(self, text: str) -> None:
        self.message = text
        if self.widgets:
            self.label.set_text(text)

    def select(self, name: str | None) -> None:
        self.view.selected = name
        if self.why.wanted is not None and self._active_vehicle() is not None:
            self.why.wanted = name  # the panel explains the vehicle made active

    def toggle_run(self) -> None:
        if self.playback.at_end and self.clock.paused:
            self.seek_to = 0
        self.clock.toggle()

    def single_step(self) -> None:
        self.clock.paused = True
        self.clock.request_step()

    def faster(self) -> None:
        self.clock.faster()

    def slower(self) -> None:
        self.clock.slower()

    def fit(self) -> None:
        self.camera.fit(self.world.spec.size)

    def back(self) -> None:
        if self.help is not None:
            self.toggle_help()
            return
        self._back()

    def escape(self) -> None:
        """Esc closes the help, else the Why panel, else goes back."""
        if self.help is None and self.why.shown:
            self.why.close()
        else:
            self.back()

    def toggle_help(self) -> None:
        self.help = toggle_help(self.help, self.app.manager, self._size, REPLAY_SHORTCUTS)

    def toggle_editor(self) -> None:
        if self.editor is not None:
            self.close_editor()
            return
        obj = self.world.by_name.get(self.view.selected or "")
        if obj is None or not obj.has_network:
            self.say("Click a vehicle first, then press N to see its network")
            return
        self._editing = obj.name
        self._build_editor()

    def _build_editor(self) -> None:
        name = self._editing
        self.close_editor()
        if name is None or name not in self.world.by_name:
            return
        self._editing = name
        x, y, w, h = self.camera.viewport
        self.editor = NetworkEditor(
            ReadOnlySession(self.playback),
            name,
            self.app.manager,
            pygame.Rect(x, y, w, h),
            lambda: None,
        )
        self.say(f"{name}'s network at this step (read-only)")

    def close_editor(self) -> None:
        if self.editor is not None:
            self.editor.close()
            self.editor = None
            self._editing = None

    def take_over(self) -> None:
        """Play on from the step shown as a normal run, recorded as a new replay."""
        from vehicles.frontend.screens.play import PlayScreen

        session = self.playback.take_over()
        source = self.replay.source
        # a puzzle's run goes on as that puzzle (goal, rules, progress), without its briefing
        puzzle = self.app.puzzle_of(self.replay.level, source) if source else None
        screen = PlayScreen(
            self.app,
            self.replay.level,
            source,
            session=session,
            earlier=self.replay.hashes,
            puzzle=puzzle,
        )
        if screen.loop is not None:
            screen.loop.showing = None
        self.app.switch(screen)
        screen.control.say(f"Taken over at step {session.world.step_count}: a new run")
