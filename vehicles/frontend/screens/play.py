"""Playing a level: the graphics view with the control and active object panels.

Input becomes commands (:mod:`vehicles.commands`) before it reaches the world: every change is
done through the screen's :class:`~vehicles.commands.Session`, which applies it to the running
world, keeps it in the one edit history (Ctrl+Z, Ctrl+Shift+Z) and journals it for replays.
Reset starts the run again with the player's edits; Restore level goes back to the level as
shipped, after a confirmation. Every run is recorded (:mod:`vehicles.replay.store`) and kept
as a replay when the level ends, on F5 and on leaving the screen.
"""

from __future__ import annotations

import contextlib
import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pygame
import pygame_gui
from pygame_gui.elements import UIWindow
from pygame_gui.windows import UIConfirmationDialog, UIFileDialog

from vehicles.autosave import Autosaves, data_folder, in_folder
from vehicles.commands import (
    AddObject,
    Command,
    CommandError,
    Move,
    RemoveObject,
    Retime,
    Session,
    SetBehaviour,
    SetColour,
    SetControl,
    SetEffector,
    SetPresent,
    SetSensor,
)
from vehicles.errors import InputError
from vehicles.frontend.camera import Camera
from vehicles.frontend.clock import SimulationClock
from vehicles.frontend.editor.overlay import NetworkEditor
from vehicles.frontend.panels import CONTROL_HEIGHT, INSPECTOR_WIDTH, ControlPanel, Inspector
from vehicles.frontend.play_loop import PlayLoop
from vehicles.frontend.puzzle import Puzzle
from vehicles.frontend.puzzle_maker import GOAL_REGION, PuzzleMaker
from vehicles.frontend.screens.base import Screen
from vehicles.frontend.screens.help import toggle_help
from vehicles.frontend.view import WorldView
from vehicles.frontend.widgets import (
    GAP,
    Said,
    chosen_option,
    file_dialog,
    parse_number,
    say_again,
    saying,
)
from vehicles.level.constraints import check_part_edit
from vehicles.level.io import level_from_data, save_level
from vehicles.level.schema import ControlMode, EffectorSpec, LevelSpec, SensorSpec
from vehicles.network.model import Network
from vehicles.replay.store import Recordings
from vehicles.world import World

if TYPE_CHECKING:
    from vehicles.frontend.app import App

PAN_PIXELS = 40  # per arrow key press
DOCK_SHARE = 0.6  # of the world view's width, for a docked network editor
DOCK_MIN_WIDTH = 520  # pixels of a docked network editor at least, when there is room
DOCK_WORLD_MIN = 300  # pixels of the world view beside a docked editor at least, the same
DOUBLE_CLICK_MS = 400  # two clicks on one object within this make a double-click
NEW_OBSTACLE = {"shape": {"box": [40.0, 40.0]}}
NEW_PROP = {"shape": {"box": [24.0, 24.0]}, "mass": 1.0}
DEFAULT_SAVE = "my-level.toml"
LEVELS_FOLDER = "levels"  # in the user's data folder: where the player's levels go
ACTIONS = {  # events that start something new: older messages are cleared
    pygame.KEYDOWN,
    pygame.MOUSEBUTTONDOWN,
    pygame_gui.UI_BUTTON_PRESSED,
    pygame_gui.UI_TEXT_ENTRY_FINISHED,
    pygame_gui.UI_DROP_DOWN_MENU_CHANGED,
    pygame_gui.UI_CHECK_BOX_CHECKED,
    pygame_gui.UI_CHECK_BOX_UNCHECKED,
}
NOT_SAVED = "This level is not editable, so it is not saved as a level (your network is kept)"
HELP_KEYS = (pygame.K_ESCAPE, pygame.K_F1)  # close the help (as does "?"); other keys wait
TOGGLE_KEYS = {
    pygame.K_t: "trails",
    pygame.K_s: "sensor_lines",
    pygame.K_e: "effector_lines",
    pygame.K_g: "ranges",
    pygame.K_l: "labels",
}


def dock_width(area_width: int) -> int:
    """Pixels of a docked network editor beside the world view in an area ``area_width``
    wide: :data:`DOCK_SHARE` of it and at least :data:`DOCK_MIN_WIDTH`, but never so much
    that the world view keeps less than :data:`DOCK_WORLD_MIN` (the editor gives way first).
    """
    wanted = max(DOCK_MIN_WIDTH, round(area_width * DOCK_SHARE))
    return max(min(wanted, area_width - DOCK_WORLD_MIN), round(area_width * (1 - DOCK_SHARE)))


class PlayScreen(Screen):
    """One level, running. Its panels exist from the first ``layout`` on.

    Args:
        app: the application.
        level: the validated level.
        source: where it came from (for saving next to it).
        session: a session to go on with (a replay taken over), instead of a new one.
        earlier: the state hashes its run had before (a replay taken over).
        puzzle: the level's goal, rules and progress when it is played as a puzzle (the
            briefing and result cards, the heads-up display, the editor's rules).
    """

    def __init__(
        self,
        app: App,
        level: LevelSpec,
        source: str = "",
        session: Session | None = None,
        earlier: dict[int, str] | None = None,
        puzzle: Puzzle | None = None,
    ) -> None:
        super().__init__(app)
        self.start_level = level
        self.source = source
        # A puzzle with rules is solved by wiring, not by building: no objects placed.
        self.editable = level.editable and (puzzle is None or level.constraints is None)
        self.save_path = str(data_folder(LEVELS_FOLDER) / DEFAULT_SAVE)
        self.file_dialog: UIFileDialog | None = None
        self.session = session or Session(level)
        self.recordings = Recordings(source)
        self.recordings.recorder(self.world, earlier)
        self.camera = Camera()
        self.view = WorldView(self.world, self.camera)
        self._revision = (id(self.world), self.world.revision)
        self.clock = SimulationClock(level.world.time_step)
        self.help: UIWindow | None = None
        self.editor: NetworkEditor | None = None
        # made by the first layout (checked with hasattr before that)
        self.control: ControlPanel
        self.inspector: Inspector
        self.autosaves = Autosaves()
        self.restore_dialog: UIConfirmationDialog | None = None
        self.restore_level_dialog: UIConfirmationDialog | None = None
        self.restorable: LevelSpec | None = None
        self._last_click: tuple[str | None, int] = (None, -10_000)
        self.placing: str | None = None
        self.dragging: str | None = None
        self._dragged = False  # whether the current drag has moved its object yet
        self.panning = False
        self._fitted = False
        self._size = (0, 0)
        self.puzzle = puzzle
        self.maker: PuzzleMaker | None = None  # the sandbox's puzzle maker, when open
        self.editor_mode = app.editor_mode  # how the network editor stands over the world
        self.loop = PlayLoop(self, puzzle) if puzzle is not None else None

    @property
    def world(self) -> World:
        """The running world (Reset and undo may put another one in its place)."""
        return self.session.world

    @property
    def history(self) -> Session:
        return self.session

    # -- layout --------------------------------------------------------------------------

    def layout(self, size: tuple[int, int]) -> None:
        self._size = size
        self._build_panels()  # first: the control panel's height depends on the width
        self.camera.reframe(self._world_viewport())
        if not self._fitted:
            self.camera.fit(self.world.spec.size)
            self._fitted = True
        if self.editor is not None:
            what = saying(self.editor.message)
            self.open_editor(self.editor.vehicle)
            if self.editor is not None:
                say_again(self.editor.message, what)
        if self.loop is not None:
            self.loop.layout()

    def _world_area(self) -> pygame.Rect:
        """Where the world is drawn: left of the active object panel, above the controls."""
        return pygame.Rect(
            0, 0, max(self._size[0] - INSPECTOR_WIDTH, 100), max(self._control_top(), 100)
        )

    def _world_viewport(self) -> tuple[int, int, int, int]:
        """:meth:`_world_area` as a camera's viewport ``(x, y, width, height)``, pixels."""
        area = self._world_area()
        return (area.x, area.y, area.width, area.height)

    def _control_top(self) -> int:
        """The top of the control panel (pixels), which takes as many lines as it needs."""
        if hasattr(self, "control"):
            return int(self.control.rect.top)
        return self._size[1] - CONTROL_HEIGHT

    def _build_panels(self) -> None:
        w, h = self._size
        said: list[Said] = []  # what the panels say goes on being said
        if hasattr(self, "control"):
            said = [saying(self.control.message), saying(self.inspector.message)]
            self.control.kill()
            self.inspector.kill()
        self.control = ControlPanel(self, pygame.Rect(0, h - CONTROL_HEIGHT, w, CONTROL_HEIGHT))
        top = self._control_top()
        self.inspector = Inspector(self, pygame.Rect(w - INSPECTOR_WIDTH, 0, INSPECTOR_WIDTH, top))
        self.inspector.show(self.view.selected)
        for message, what in zip(
            (self.control.message, self.inspector.message), said, strict=False
        ):
            say_again(message, what)

    def close(self) -> None:
        # Leaving (or quitting) keeps every run's replay; if that fails there is no one left
        # to tell, the window is going.
        with contextlib.suppress(OSError):
            self.recordings.keep_all()
        if hasattr(self, "control"):
            self.control.kill()
            self.inspector.kill()
        if self.help is not None:
            self.help.kill()
        self.close_editor()
        if self.loop is not None:
            self.loop.close()
        self.close_maker()

    def open_maker(self) -> None:
        """The sandbox's puzzle maker (its window), opened afresh."""
        self.close_maker()
        self.maker = PuzzleMaker(self)

    def close_maker(self) -> None:
        if self.maker is not None:
            self.maker.kill()
            self.maker = None

    # -- the network editor and autosaves --------------------------------------------------

    def open_editor(self, name: str | None = None) -> None:
        """Open the network editor on vehicle ``name``, else on the active object, else on the
        level's only vehicle, or on the one a puzzle has the player wire."""
        name = name or self.view.selected or self._vehicle_to_wire()
        obj = self.world.by_name.get(name or "")
        if obj is None or obj.controller < 0:
            self.control.say("Make a vehicle active first (click it), then press N", refused=True)
            return
        self.close_editor()
        area = self._world_area()
        rect = area
        if self.editor_mode == "docked":
            width = dock_width(area.width)
            rect = pygame.Rect(area.right - width, area.y, width, area.height)
            self.camera.viewport = (area.x, area.y, area.width - width, area.height)
            self.camera.fit(self.world.spec.size)
            self._fit_messages()
        self.editor = NetworkEditor(
            self.session,
            obj.name,
            self.app.manager,
            rect,
            self.autosave,
            self._network_refusals if self.rules_apply else None,
            self.editor_mode,
        )

    def _vehicle_to_wire(self) -> str | None:
        """The vehicle N opens when none is active: a puzzle's wired one, or the only one."""
        if self.loop is not None:
            return self.loop.wired_vehicle()
        vehicles = [obj.name for obj in self.world.objects if obj.controller >= 0]
        return vehicles[0] if len(vehicles) == 1 else None

    @property
    def rules_apply(self) -> bool:
        """Whether the level has rules the editors keep (a puzzle's constraints)."""
        return self.puzzle is not None and self.puzzle.level.constraints is not None

    def _network_refusals(self, vehicle: str, network: Network) -> list[str]:
        """Why the level's rules refuse ``network`` for ``vehicle`` (empty: allowed)."""
        assert self.puzzle is not None
        return self.puzzle.refusals(self.world.by_name[vehicle].blueprint, network)

    def close_editor(self) -> None:
        if self.editor is not None:
            self.editor.close()
            self.editor = None
            if tuple(self.camera.viewport) != self._world_viewport():
                self.camera.viewport = self._world_viewport()  # no longer docked
                self.camera.fit(self.world.spec.size)
                self._fit_messages()

    def _fit_messages(self) -> None:
        """Messages over the world view wrap to its width (narrower beside a docked editor)."""
        self.control.message.width = max(int(self.camera.viewport[2]) - 2 * GAP, 100)

    def autosave(self) -> None:
        """Keep the player's work after every edit (atomically, in the user's data folder)."""
        try:
            self.autosaves.save(self.source, self.world.level)
        except OSError as exc:
            self.control.say(f"Could not autosave: {exc.strerror}", refused=True)

    def offer_autosave(self) -> None:
        """If earlier work on this level was autosaved, offer it back."""
        level, message = self.autosaves.find(self.source)
        if level is None:
            if message:
                self.control.say(message, refused=True)
            return
        self.restorable = level
        self._show_card(False)  # the question first; the briefing after it
        w, h = self._size
        self.restore_dialog = UIConfirmationDialog(
            pygame.Rect((w - 420) // 2, (h - 200) // 2, 420, 200),
            f"Your last edits of {self._level_name()} were kept. Restore them?",
            self.app.manager,
            window_title="Restore your work?",
            action_short_name="Restore",
        )

    def _show_card(self, shown: bool) -> None:
        """Show or hide a puzzle's card (hidden while a dialog asks something over it)."""
        card = self.loop.card if self.loop is not None else None
        if card is None:
            return
        if shown:
            card.panel.show()
        else:
            card.panel.hide()

    def _level_name(self) -> str:
        """The level as the player knows it: its name, else its file's name."""
        if self.start_level.name:
            return f"\u201c{self.start_level.name}\u201d"
        return Path(self.source).name if self.source else "this level"

    # -- the loop ------------------------------------------------------------------------

    def update(self, seconds: float) -> None:
        self._follow_world()
        # a puzzle stops at the step its goal is decided (its card follows)
        stop_at_decision = self.loop is not None and self._goal_running()
        for _ in range(self.clock.advance(seconds)):
            self.view.before_step()
            self.world.step()
            self.recordings.recorder(self.world).after_step()
            self.view.after_step()
            if stop_at_decision and not self._goal_running():
                break
        self._keep_at_end()
        if self.loop is not None:
            self.loop.update()
        self.control.refresh()
        self.control.message.update(seconds)
        self.inspector.update(seconds)
        if self.editor is not None:
            self.editor.update(seconds)
        if self.maker is not None:
            self.maker.update(seconds)

    def _goal_running(self) -> bool:
        status = self.world.goal_status
        return status is not None and status.state == "running"

    def keep_replay(self) -> None:
        """Keep the run's replay now (F5) and say where."""
        try:
            path = self.recordings.keep(self.world)
        except OSError as exc:
            self.control.say(f"Could not keep the replay: {exc.strerror}", refused=True)
            return
        if path is None:
            self.control.say("Nothing to keep yet: run the world first", refused=True)
        else:
            self.control.say(f"Replay kept in {path}")

    def _keep_at_end(self) -> None:
        """When the level ends (its goal met or failed), keep the run's replay once."""
        try:
            path = self.recordings.keep_at_end(self.world)
        except OSError as exc:
            self.control.say(f"Could not keep the replay: {exc.strerror}", refused=True)
            return
        if path is not None:
            status = self.world.goal_status
            over = f"Level over ({status.state})" if status is not None else "Level over"
            self.control.say(f"{over}; replay kept in {path}")

    def _follow_world(self) -> None:
        """After Reset, undo or an added or removed object, draw the world as it is now."""
        self.recordings.recorder(self.world)  # a new run is recorded from its first state
        now = (id(self.world), self.world.revision)
        if now == self._revision:
            return
        swapped = now[0] != self._revision[0]
        self._revision = now
        options, selected = self.view.options, self.view.selected
        self.view = WorldView(self.world, self.camera)
        self.view.options = options
        self.view.selected = selected if selected in self.world.by_name else None
        self.clock.time_step = self.world.spec.time_step
        if swapped:
            self.placing = None
        if self.editor is not None:
            editing = self.editor.vehicle
            obj = self.world.by_name.get(editing)
            if obj is None or obj.controller < 0:
                self.close_editor()
        self.inspector.show(self.view.selected)

    def draw(self, surface: pygame.Surface) -> None:
        self._follow_world()
        surface.fill((18, 20, 28))
        self.view.draw(surface, self.clock.fraction)
        if self.loop is not None:
            self.loop.draw_world(surface)
        if self.editor is not None:
            self.editor.draw(surface)
        if self.loop is not None:
            self.loop.draw_figures(surface)

    # -- input ---------------------------------------------------------------------------

    def handle(self, event: pygame.event.Event) -> None:
        if event.type in ACTIONS:
            self.clear_messages()
        if event.type == pygame_gui.UI_CONFIRMATION_DIALOG_CONFIRMED and (
            event.ui_element is self.restore_dialog
        ):
            self.restore_dialog = None
            self.session = Session(self.start_level, start=self.restorable)
            self._follow_world()
            self._show_card(True)
            self.control.say("Your work is back")
            return
        if event.type == pygame_gui.UI_WINDOW_CLOSE and event.ui_element is self.restore_dialog:
            self.restore_dialog = None  # declined: not offered again
            self.autosaves.decline(self.source)
            self._show_card(True)
            return
        if event.type == pygame_gui.UI_CONFIRMATION_DIALOG_CONFIRMED and (
            event.ui_element is self.restore_level_dialog
        ):
            self.session.restore()
            self._after_new_run("Level restored as shipped (Ctrl+Z brings your work back)")
            return
        if event.type == pygame_gui.UI_FILE_DIALOG_PATH_PICKED and (
            event.ui_element is self.file_dialog
        ):
            self.control.save_path.set_text(event.text)
            self.control.say(f"Save and Open use {event.text}")
            return
        if self.loop is not None and self.loop.handle(event):
            return
        if self.maker is not None:
            if not self.maker.alive():
                self.maker = None
            elif self.maker.handle(event):
                return
        if self.control.handle(event) or self.inspector.handle(event):
            return
        if self.editor is not None:
            if (
                event.type == pygame.KEYDOWN
                and event.key in (pygame.K_n, pygame.K_ESCAPE)
                and (not event.mod & pygame.KMOD_CTRL)
            ):
                self.close_editor()
                return
            if self.editor.handle(event):
                if self.editor.wants_close:
                    self.close_editor()
                elif self.editor.wants_mode is not None:
                    self.editor_mode = self.app.editor_mode = self.editor.wants_mode
                    self.open_editor(self.editor.vehicle)
                return
        if event.type == pygame.KEYDOWN:
            self._key(event)
        elif event.type == pygame.MOUSEBUTTONDOWN and event.button == 3 and self.placing:
            self.stop_placing()
        elif event.type == pygame.MOUSEBUTTONDOWN:
            self._press(event)
        elif event.type == pygame.MOUSEBUTTONUP:
            self.dragging = None
            self.panning = False
        elif event.type == pygame.MOUSEMOTION:
            self._motion(event)
        elif event.type == pygame.MOUSEWHEEL:
            self.camera.zoom_at(pygame.mouse.get_pos(), event.precise_y or event.y)

    def clear_messages(self) -> None:
        """A new action: what was said about the last one no longer applies."""
        self.control.message.clear()
        self.inspector.message.clear()
        if self.editor is not None:
            self.editor.message.clear()

    def idle(self) -> bool:
        """Nothing moves and nothing is fading: the window may wait for input."""
        statuses = [self.control.message, self.inspector.message]
        if self.editor is not None:
            statuses.append(self.editor.message)
        busy = self.dragging is not None or self.panning or any(m.fading for m in statuses)
        return self.clock.paused and not self.clock.step_requested and not busy

    def in_view(self, pixel: tuple[int, int]) -> bool:
        return pygame.Rect(self.camera.viewport).collidepoint(pixel)

    def _key(self, event: pygame.event.Event) -> None:
        key, mods = event.key, event.mod
        ctrl = bool(mods & pygame.KMOD_CTRL)
        help_open = self.help is not None and self.help.alive()
        if help_open and (key in HELP_KEYS or event.unicode == "?"):
            self.toggle_help()
        elif help_open:
            self.control.say("Close the help first (Esc or F1)", refused=True)
        elif ctrl and key in (pygame.K_z, pygame.K_y):
            redo = key == pygame.K_y or bool(mods & pygame.KMOD_SHIFT)
            self.step_history(redo)
        elif ctrl and key == pygame.K_s:
            if self.editable:
                self.tool("save")
            else:
                self.control.say(NOT_SAVED, refused=True)
        elif ctrl:
            return  # no other shortcut has a Ctrl form: Ctrl+T is not T
        elif key == pygame.K_SPACE:
            self.toggle_run()
        elif key == pygame.K_PERIOD:
            self.single_step()
        elif key == pygame.K_r:
            self.reset()
        elif key in TOGGLE_KEYS:
            name = TOGGLE_KEYS[key]
            setattr(self.view.options, name, not getattr(self.view.options, name))
        elif key in (pygame.K_PLUS, pygame.K_EQUALS, pygame.K_KP_PLUS):
            self.clock.faster()
        elif key in (pygame.K_MINUS, pygame.K_KP_MINUS):
            self.clock.slower()
        elif key == pygame.K_HOME:
            self.camera.fit(self.world.spec.size)
        elif key in (pygame.K_LEFT, pygame.K_RIGHT, pygame.K_UP, pygame.K_DOWN):
            dx = {pygame.K_LEFT: PAN_PIXELS, pygame.K_RIGHT: -PAN_PIXELS}.get(key, 0)
            dy = {pygame.K_UP: PAN_PIXELS, pygame.K_DOWN: -PAN_PIXELS}.get(key, 0)
            self.camera.pan_pixels(dx, dy)
        elif key == pygame.K_F5:
            self.keep_replay()
        elif key == pygame.K_F1 or event.unicode == "?":
            self.toggle_help()
        elif key == pygame.K_n:
            self.open_editor()
        elif key == pygame.K_DELETE and self.editable:
            self.tool("delete")
        elif key == pygame.K_ESCAPE:
            if self.placing is not None:
                self.stop_placing()
            else:
                self.back_to_menu()

    def _press(self, event: pygame.event.Event) -> None:
        if not self.in_view(event.pos):
            return
        if event.button in (2, 3):
            self.panning = True
            return
        if event.button != 1:
            return
        if self.placing is not None:
            self._place(self.camera.to_world(event.pos))
            return
        name = self.view.pick(event.pos)
        now = pygame.time.get_ticks()
        double = (
            name is not None
            and self._last_click[0] == name
            and (now - self._last_click[1] <= DOUBLE_CLICK_MS)
        )
        self._last_click = (name, now)
        self.select(name)
        if double and name is not None and self.world.by_name[name].controller >= 0:
            self.open_editor(name)
            return
        if name is not None and self.world.by_name[name].body_index >= 0:
            self.dragging = name
            self._dragged = False

    def _motion(self, event: pygame.event.Event) -> None:
        if self.panning:
            self.camera.pan_pixels(*event.rel)
        elif self.dragging is not None:
            move = Move(self.dragging, self.camera.to_world(event.pos))
            if self.do(move, quiet=True, merge=self._dragged):
                self._dragged = True  # one drag is one entry in the history
                self.view.before_step()

    # -- actions -------------------------------------------------------------------------

    def select(self, name: str | None) -> None:
        self.view.selected = name
        self.inspector.show(name)

    def toggle_run(self) -> None:
        self.clock.toggle()

    def single_step(self) -> None:
        self.clock.paused = True
        self.clock.request_step()

    def do(
        self,
        command: Command,
        panel: ControlPanel | Inspector | None = None,
        quiet: bool = False,
        merge: bool = False,
    ) -> bool:
        """Apply a command through the session; a refusal is shown with its reason. Returns
        whether it was applied (and then the work is autosaved). ``merge``: one history entry
        with the last one (the moves of one drag)."""
        panel = panel or self.control
        self.recordings.recorder(self.world)
        try:
            self.session.do(command, merge=merge)
        except CommandError as exc:
            panel.say(f"Refused: {exc.reason}", refused=True)
            return False
        if not quiet:
            panel.say("")
        self.autosave()
        self._follow_world()
        return True

    def step_history(self, redo: bool = False) -> None:
        """Undo (or redo) the last change of any kind, Reset included."""
        try:
            what = self.session.redo() if redo else self.session.undo()
        except CommandError as exc:
            self.control.say(f"Refused: {exc.reason}", refused=True)
            return
        if what is None:
            self.control.say(f"Nothing to {'redo' if redo else 'undo'}", refused=True)
            return
        self.autosave()
        self._follow_world()
        self.control.say(f"{'Redone' if redo else 'Undone'}: {what}")

    def reset(
        self, said: str = "Reset: the run starts again with your edits (Ctrl+Z undoes it)"
    ) -> None:
        """Start the run again from t = 0 with the level as the player has edited it, and say
        ``said``."""
        self.session.reset()
        self._after_new_run(said)

    def restore_level(self) -> None:
        """Ask, then go back to the level as shipped."""
        if not self.session.edited:
            self.control.say("The level is as shipped already")
            return
        w, h = self._size
        self.restore_level_dialog = UIConfirmationDialog(
            pygame.Rect((w - 420) // 2, (h - 200) // 2, 420, 200),
            "Throw away your edits of this level (networks, parameters, placed and deleted"
            " objects) and start from the level as shipped? Ctrl+Z brings them back.",
            self.app.manager,
            window_title="Restore the level?",
            action_short_name="Restore",
        )

    def _after_new_run(self, message: str) -> None:
        self.stop_placing()
        self._follow_world()
        self.view.trails.clear()
        self.clock.paused = True
        self.autosave()
        self.control.say(message)

    def stop_placing(self) -> None:
        if self.placing is not None:
            self.placing = None
            self.control.say("")

    def back_to_menu(self) -> None:
        """Back to the title screen, saying that the player's edits are kept, if any."""
        edited = self.world.level != self.start_level
        note = f"Your edits of {self._level_name()} are kept: open it again to get them back"
        self.app.show_title(note if edited else None)

    def toggle_help(self) -> None:
        self.help = toggle_help(self.help, self.app.manager, self._size)

    def retime(
        self, time_step: str | None = None, ticks: str | None = None, pulses: str | None = None
    ) -> None:
        try:
            if time_step is not None:
                command = Retime(time_step=parse_number(time_step, low=1e-4, high=1.0))
            elif ticks is not None:
                command = Retime(ticks_per_step=parse_number(ticks, 1, 64, whole=True))
            else:
                command = Retime(max_pulses=parse_number(pulses or "", 1, 64, whole=True))
        except ValueError as exc:
            self.control.say(f"Refused: {exc}", refused=True)
            command = None
        if command is None or not self.do(command):
            self.control.show_clock(self.world.spec)
            return
        self.clock.time_step = self.world.spec.time_step
        self.control.say("Clock changed")

    def edit_pose(self, name: str | None, x: str, y: str, heading: str, colour: str) -> None:
        if name is None:
            return
        obj = self.world.by_name[name]
        if obj.body_index < 0:
            self.inspector.say("Fixed objects stay where the level puts them", refused=True)
            return
        try:
            move = Move(name, (parse_number(x), parse_number(y)), parse_number(heading))
        except ValueError as exc:
            self.inspector.say(f"Refused: {exc}", refused=True)
            return
        if not self.do(move, self.inspector):
            return
        if colour.strip() != obj.colour and not self.do(
            SetColour(name, colour.strip()), self.inspector
        ):
            return
        self.view.before_step()
        self.inspector.say("Changed")

    def set_behaviour(self, name: str | None, on: bool) -> None:
        """Put the active object under behavioural control, or take it off."""
        if name is not None and self.do(SetBehaviour(name, on), self.inspector):
            state = "under behavioural control" if on else "a free body: its network is off"
            self.inspector.say(f"{name} is {state}")

    def toggle_keyframe_control(self) -> None:
        """The control panel's switch: every object with keyframes follows them, or goes back
        under behavioural control (paper 3)."""
        keyed = any(o.control == "keyframes" for o in self.world.moving)
        mode: ControlMode = "behaviour" if keyed else "keyframes"
        if self.do(SetControl(mode)):
            self.control.say(f"The world is under {'behavioural' if keyed else 'keyframe'} control")

    def set_present(self, text: str) -> None:
        """Set the present time the keyframes are read at, seconds."""
        try:
            command = SetPresent(parse_number(text, low=0.0))
        except ValueError as exc:
            self.control.say(f"Refused: {exc}", refused=True)
            return
        if self.do(command):
            self.control.say(f"Present time {command.time:g} s")

    def part_spec(self, name: str | None, part: str) -> SensorSpec | EffectorSpec | None:
        """The sensor or effector spec a ``sensor:NAME`` / ``effector:NAME`` entry names."""
        if name is None or ":" not in part:
            return None
        obj = self.world.by_name[name]
        kind, _, part_name = part.partition(":")
        specs = obj.sensors if kind == "sensor" else obj.effectors
        return next((s for s in specs if s.name == part_name), None)

    def edit_part(self, name: str | None, part: str, field: str, text: str) -> None:
        spec = self.part_spec(name, part)
        obj = self.world.by_name.get(name or "")
        if spec is None or obj is None or obj.blueprint is None:
            self.inspector.say("Only a vehicle's sensors and effectors can be set", refused=True)
            return
        current = spec.model_dump(mode="json").get(field)
        try:
            value = _typed(text, current)
        except ValueError as exc:
            self.inspector.say(f"Refused: {exc}", refused=True)
            return
        kind, _, _ = part.partition(":")
        if self.puzzle is not None and self.rules_apply:
            changed = spec.model_copy(update={field: value})
            refusals = check_part_edit(self.puzzle.level, obj.blueprint, spec, changed)
            if refusals:
                self.inspector.say(f"Refused: {refusals[0].message}", refused=True)
                return
        command = (SetSensor if kind == "sensor" else SetEffector)(
            obj.blueprint, spec.name, field, value
        )
        if self.do(command, self.inspector):
            self.inspector.say(f"{part} {field} set for every {obj.blueprint}")

    def describe(self, name: str) -> list[str]:
        """The live values of an object, line by line, as the active object panel shows them."""
        w = self.world
        if name not in w.by_name:
            return []
        obj = w.by_name[name]
        (x, y), heading = w.pose(name)
        heading = (heading + 180.0) % 360.0 - 180.0
        lines = []
        if obj.blueprint:
            lines.append(f"blueprint: {obj.blueprint}, network: {obj.network_key}")
        if obj.body_index >= 0:
            control = {
                "behaviour": "behavioural",
                "free": "off (a free body)",
                "keyframes": f"keyframes ({len(obj.keyframes)})",
            }[obj.control]
            lines.append(f"mass: {obj.mass:g}; control: {control}")
        lines.append(f"position: {x:.1f}, {y:.1f}")
        lines.append(f"heading: {heading:.1f} deg")
        if obj.body_index >= 0:
            now = w.readout()
            v = now.velocity[obj.body_index]
            spin = math.degrees(now.angular_velocity[obj.body_index])
            lines.append(f"velocity: {v[0]:.1f}, {v[1]:.1f} ({np.hypot(*v):.1f}/s)")
            lines.append(f"angular velocity: {spin:.1f} deg/s")
        tags = ", ".join(f"{k}={v:g}" for k, v in obj.tags.items())
        lines.append(f"qualities: {obj.colour}" + (f", {tags}" if tags else ""))
        if obj.sensors:
            lines.append("sensors:")
            lines += [f"    {k}: {v:.3f}" for k, v in w.sensor_values(name).items()]
        if obj.effectors:
            lines.append("effectors:")
            lines += [f"    {k}: {v:.3f}" for k, v in w.effector_values(name).items()]
        return lines

    # -- building ------------------------------------------------------------------------

    def tool(self, which: str) -> None:
        if which == "restore":
            self.restore_level()
            return
        if which == "puzzle":
            self.open_maker()
            return
        if not self.editable:
            return
        if which in ("obstacle", "prop", "vehicle"):
            self.placing = which
            article = "an" if which[0] in "aeiou" else "a"
            self.control.say(
                f"Click in the world to place {article} {which} (Esc or right click to stop)",
                hold=math.inf,
            )
        elif which == "delete":
            self._delete(self.view.selected)
        elif which == "save":
            self._save(self.control.save_path.get_text())
        elif which == "open":
            self.app.open_level(self._level_path(self.control.save_path.get_text()))
        elif which == "choose":
            self.file_dialog = file_dialog(
                self.app.manager,
                self._size,
                "Save or open a level",
                self._level_path(self.control.save_path.get_text()),
            )

    def _level_path(self, text: str) -> Path:
        """The level file the player named; a bare name is in their levels folder."""
        return in_folder(data_folder(LEVELS_FOLDER), text.strip() or DEFAULT_SAVE)

    def _place(self, where: tuple[float, float]) -> None:
        kind = self.placing
        taken = set(self.world.by_name)
        menu = self.control.blueprint
        base = chosen_option(menu) if kind == "vehicle" and menu is not None else str(kind)
        if kind == "region":
            base = "goal"
        number = 1
        while f"{base}{number}" in taken:
            number += 1
        name = f"{base}{number}"
        placed = {"name": name, "position": [where[0], where[1]]}
        if kind == "region":
            command = AddObject("region", {**placed, **GOAL_REGION})
        elif kind == "obstacle":
            command = AddObject("obstacle", {**placed, **NEW_OBSTACLE})
        elif kind == "prop":
            command = AddObject("prop", {**placed, **NEW_PROP})
        else:
            if base not in self.world.level.blueprints:
                self.control.say("This level has no blueprints to build from", refused=True)
                return
            command = AddObject("vehicle", {**placed, "blueprint": base})
        if self.do(command):
            self.select(name)
            more = "" if kind == "region" else "; click again for another, Esc or right click stops"
            self.control.say(f"Placed {name} (Ctrl+Z undoes it{more})")
            if kind == "region":  # back to the puzzle maker, the new region chosen
                self.placing = None
                self.open_maker()

    def _delete(self, name: str | None) -> None:
        if name is None:
            self.control.say("Click an object first", refused=True)
            return
        if self.do(RemoveObject(name)):
            self.select(None)
            self.control.say(f"Deleted {name} (Ctrl+Z brings it back)")

    def _save(self, path_text: str) -> None:
        path = self._level_path(path_text)
        if path.suffix != ".toml":
            self.control.say("Refused: a level file name ends in .toml", refused=True)
            return
        level = self.world.level  # the start state, never the positions of the moment
        try:
            check = level.model_dump(mode="json", by_alias=True, exclude_none=True)
            level_from_data(check, str(path))  # refuse before writing anything
            path.parent.mkdir(parents=True, exist_ok=True)
            save_level(level, path)
        except InputError as exc:
            first = exc.problems[0].render("").lstrip(": ")
            self.control.say(f"Refused: not saved, {first}", refused=True)
            return
        except OSError as exc:
            self.control.say(f"Refused: cannot save {path}: {exc.strerror}", refused=True)
            return
        self.control.save_path.set_text(str(path))
        self.control.say(f"Saved the level as {path}")


def _typed(text: str, current: object) -> object:
    """The player's text as a value of the same kind as the current one."""
    text = text.strip()
    if isinstance(current, bool):
        if text.lower() not in ("true", "false"):
            raise ValueError(f"{text!r} is not true or false")
        return text.lower() == "true"
    if isinstance(current, int | float):
        return parse_number(text)
    if isinstance(current, list):
        parts = [p.strip() for p in text.replace("[", "").replace("]", "").split(",")]
        if len(parts) != len(current):
            raise ValueError(f"expected {len(current)} values separated by commas")
        return [_typed(p, c) for p, c in zip(parts, current, strict=True)]
    return text
