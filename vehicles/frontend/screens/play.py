"""Playing a level: the graphics view with the control and active object panels.

The screen is input mapping and layout over a :class:`~vehicles.play.controller.
PlayController`, which decides what every intent does (commands, the one history, Reset and
Restore, autosave, replays, a puzzle's rules and result) and answers in words; the screen
shows the answer on the panel the intent came from. Keys are one table
(:data:`vehicles.frontend.keys.PLAY_KEYS`) of the same actions the control panel's buttons do
(:meth:`PlayScreen.act`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import pygame
from pygame_gui.elements import UIWindow

from vehicles.commands import Command, Move, Session
from vehicles.frontend.building import Builder, BuilderHooks
from vehicles.frontend.camera import Camera
from vehicles.frontend.clock import SimulationClock
from vehicles.frontend.editor.overlay import NetworkEditor
from vehicles.frontend.editor_dock import DockHooks, EditorDock
from vehicles.frontend.foresee import Foresee, ForeseeHooks
from vehicles.frontend.keys import HELP_KEYS, NEW_ACTIONS, PAN_STEPS, play_action
from vehicles.frontend.panels import CONTROL_HEIGHT, INSPECTOR_WIDTH, ControlPanel, Inspector
from vehicles.frontend.play_loop import PlayLoop
from vehicles.frontend.play_panels import PlayPanels
from vehicles.frontend.pointer import Pointer, PointerActions
from vehicles.frontend.puzzle_maker import PuzzleDraft, PuzzleMaker
from vehicles.frontend.questions import Answer, Questions
from vehicles.frontend.screens.base import Screen
from vehicles.frontend.screens.help import toggle_help
from vehicles.frontend.view import WorldView
from vehicles.frontend.why_trail import explain_trail
from vehicles.frontend.widgets import GAP
from vehicles.level.schema import LevelSpec
from vehicles.play.controller import DEFAULT_SAVE, PlayController, Reply
from vehicles.play.puzzle import Puzzle
from vehicles.run.service import Run
from vehicles.world import World

if TYPE_CHECKING:
    from vehicles.autosave import Autosaves
    from vehicles.frontend.app import App

MIN_AREA = 100  # pixels: the world view's smallest side


class PlayScreen(Screen):
    """One level, running. Its panels exist from the first ``layout`` on.

    Args:
        app: the application.
        level: the validated level.
        source: where it came from (for saving next to it).
        session: a session to go on with (a replay taken over), instead of a new one.
        earlier: the state hashes its run had before (a replay taken over).
        puzzle: the level's goal, rules and progress when it is played as a puzzle.
        autosaves: where the player's work is kept (default: the data folder's).
    """

    def __init__(
        self,
        app: App,
        level: LevelSpec,
        source: str = "",
        session: Session | None = None,
        earlier: dict[int, str] | None = None,
        puzzle: Puzzle | None = None,
        autosaves: Autosaves | None = None,
    ) -> None:
        super().__init__(app)
        self.camera = Camera()
        self.play = PlayController(
            level, source, session, earlier, puzzle, autosaves, on_new_run=self._watch_run
        )
        self.view = WorldView(self.world, self.camera)
        self._revision = (id(self.world), self.world.revision)
        self.clock = SimulationClock(level.world.time_step)
        self.save_path = str(self.play.level_path(DEFAULT_SAVE))
        self.help: UIWindow | None = None
        self.dock = EditorDock(
            app.manager,
            self.camera,
            app.editor_mode,
            DockHooks(
                editing=lambda: self.play.run,
                area=self.world_area,
                world_size=lambda: self.world.spec.size,
                autosave=lambda: self.tell(self.play.autosave()),
                refusals=self.play.network_refusals if self.play.rules_apply else None,
                view_narrowed=self._fit_messages,
                mode_chosen=lambda mode: setattr(app, "editor_mode", mode),
            ),
        )
        self.panels = PlayPanels(
            app.manager,
            self.play,
            self.clock,
            lambda: self.view,
            self.act,
            lambda: self.view.before_step(),
        )
        self._size = (0, 0)
        self.pointer = Pointer(
            self.camera,
            PointerActions(
                world=lambda: self.world,
                pick=lambda pixel: self.view.pick(pixel),
                select=self.select,
                open_editor=self.open_editor,
                drag=self._drag,
                place=lambda where: self.builder.place(where),
                stop_placing=self.stop_placing,
                empty=lambda pixel: explain_trail(self, pixel),  # a trail's step: why
            ),
        )
        self.questions = Questions(app.manager, lambda: self._size)
        self.builder = Builder(
            self.play,
            self.pointer,
            BuilderHooks(
                tell=self.tell,
                say=lambda text: self.control.say(text, hold=math.inf),
                selected=lambda: self.view.selected,
                select=self.select,
                path_text=lambda: self.control.save_path.get_text(),
                set_path=lambda text: self.control.save_path.set_text(text),
                blueprint=lambda: self.control.chosen_blueprint(),
                choose_file=self.questions.choose_file,
                open_level=self.app.open_level,
                open_maker=self.open_maker,
            ),
        )
        self._fitted = False
        self.maker: PuzzleMaker | None = None  # the sandbox's puzzle maker, when open
        self.maker_draft: PuzzleDraft | None = None  # what was typed in it before
        self.loop = PlayLoop(self, puzzle) if puzzle is not None else None
        self.actions = self._action_table()
        self.foresee = Foresee(  # the ghost of a change being made
            self.camera,
            ForeseeHooks(
                run=lambda: self.play.run,
                editor=lambda: self.editor,
                paused=lambda: self.clock.paused,
                dragged=lambda: self.pointer.dragging,
                seconds=lambda: self.view.options.ghost_seconds,
            ),
        )

    def _watch_run(self, run: Run) -> None:
        """Draw every run the controller makes step by step (trails and lines)."""
        run.before_step.append(lambda: self.view.before_step())
        run.observers.append(lambda _world: self.view.after_step())

    @property
    def world(self) -> World:
        """The running world (Reset and undo may put another one in its place)."""
        return self.play.world

    @property
    def puzzle(self) -> Puzzle | None:
        return self.play.puzzle

    # -- layout --------------------------------------------------------------------------

    def layout(self, size: tuple[int, int]) -> None:
        self._size = size
        self.panels.build(size, self.save_path)  # first: the controls' height is the width's
        area = self.world_area()
        self.camera.reframe((area.x, area.y, area.width, area.height))
        if not self._fitted:
            self.camera.fit(self.world.spec.size)
            self._fitted = True
        self.dock.relayout()
        if self.loop is not None:
            self.loop.layout()

    def world_area(self) -> pygame.Rect:
        """Where the world is drawn: left of the active object panel, above the controls."""
        top = self.control.rect.top if self.panels.built else self._size[1] - CONTROL_HEIGHT
        return pygame.Rect(
            0, 0, max(self._size[0] - INSPECTOR_WIDTH, MIN_AREA), max(int(top), MIN_AREA)
        )

    def close(self) -> None:
        self.play.leave()
        if self.panels.built:
            self.panels.kill()
        if self.help is not None:
            self.help.kill()
        self.close_editor()
        if self.loop is not None:
            self.loop.close()
        self.close_maker()

    def open_maker(self) -> None:
        """The sandbox's puzzle maker (its window), with what was typed in it before."""
        self.close_maker()
        self.maker = PuzzleMaker(self, self.maker_draft)

    def close_maker(self) -> None:
        """Close the puzzle maker, keeping what was typed in it for the next time."""
        if self.maker is not None:
            if self.maker.alive():
                self.maker_draft = self.maker.draft()
            self.maker.kill()
            self.maker = None

    # -- the network editor and autosaves ------------------------------------------------

    def open_editor(self, name: str | None = None) -> None:
        """Open the network editor on vehicle ``name``, else on the active object, else on the
        level's only vehicle, or on the one a puzzle has the player wire."""
        name = name or self.view.selected or self.play.vehicle_to_wire()
        obj = self.world.by_name.get(name or "")
        if obj is None or not obj.has_network:
            self.control.say("Make a vehicle active first (click it), then press N", refused=True)
            return
        self.dock.open(obj.name)

    @property
    def editor(self) -> NetworkEditor | None:
        """The network editor, when open."""
        return self.dock.editor

    def close_editor(self) -> None:
        self.dock.close()

    def _fit_messages(self) -> None:
        """Messages over the world view wrap to its width (narrower beside a docked editor)."""
        self.control.message.width = max(int(self.camera.viewport[2]) - 2 * GAP, MIN_AREA)

    def offer_autosave(self) -> None:
        """If earlier work on this level was autosaved, offer it back."""
        reply = self.play.offer_work()
        if self.play.restorable is None:
            self.tell(reply)
            return
        if self.loop is not None:
            self.loop.show_card(False)  # the question first; the briefing after it
        self.questions.ask_restore_work(self.play.level_name())

    # -- the loop ------------------------------------------------------------------------

    def update(self, seconds: float) -> None:
        self._follow_world()
        self.play.step(self.clock.advance(seconds))  # a puzzle stops at its decision
        self.tell(self.play.keep_at_end())
        if self.loop is not None:
            self.loop.update()
        self.panels.update(seconds)
        for part in (self.editor, self.maker):
            if part is not None:
                part.update(seconds)
        self.foresee.update()

    def _follow_world(self) -> None:
        """After Reset, undo or an added or removed object, draw the world as it is now."""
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
            self.pointer.placing = None
        if self.editor is not None:
            obj = self.world.by_name.get(self.editor.vehicle)
            if obj is None or not obj.has_network:
                self.close_editor()
        self.inspector.show(self.view.selected)

    def draw(self, surface: pygame.Surface) -> None:
        self._follow_world()
        surface.fill((18, 20, 28))
        self.view.draw(surface, self.clock.fraction)
        self.foresee.draw(surface)
        if self.loop is not None:
            self.loop.draw_world(surface)
        if self.editor is not None:
            self.editor.draw(surface)
        if self.loop is not None:
            self.loop.draw_figures(surface)

    def idle(self) -> bool:
        """Nothing moves and nothing is fading: the window may wait for input."""
        statuses = [self.control.message, self.inspector.message]
        if self.editor is not None:
            statuses.append(self.editor.message)
        busy = self.pointer.busy or self.foresee.waiting or any(m.fading for m in statuses)
        return self.clock.paused and not self.clock.step_requested and not busy

    # -- input ---------------------------------------------------------------------------

    def handle(self, event: pygame.event.Event) -> None:
        if event.type in NEW_ACTIONS:
            self.clear_messages()
        escape = event.type == pygame.KEYDOWN and event.key == pygame.K_ESCAPE
        if escape and self._close_topmost():
            return
        if (answer := self.questions.answer(event)) is not None:
            self._answered(answer)  # a question the screen asked: restore work, a file...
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
        if self.dock.handle(event):
            return
        if event.type == pygame.KEYDOWN:
            self._key(event)
        else:
            self.pointer.handle(event)

    def _answered(self, answer: Answer) -> None:
        question, said = answer
        if question == "work":
            if said == "yes":
                self.tell(self.play.restore_work())
                self._follow_world()
            else:
                self.play.decline_work()
            if self.loop is not None:
                self.loop.show_card(True)
        elif question == "level":
            if said == "yes":
                self._after_new_run(self.play.restore())
        elif said:
            self.control.save_path.set_text(said)
            self.control.say(f"Save and Open use {said}")

    def _close_topmost(self) -> bool:
        """Esc closes the topmost thing first: the help, a question (as its close button
        does), the puzzle maker, the editor, then placing stops; whether it closed one."""
        if self.help is not None and self.help.alive():
            self.toggle_help()
        elif (answer := self.questions.dismiss()) is not None:
            self._answered(answer)
        elif self.maker is not None and self.maker.alive():
            self.close_maker()
        elif self.editor is not None:
            self.close_editor()
        elif self.pointer.placing is not None:
            self.stop_placing()
        else:
            return False
        return True

    def clear_messages(self) -> None:
        """A new action: what was said about the last one no longer applies."""
        self.panels.clear()
        if self.editor is not None:
            self.editor.message.clear()

    def _key(self, event: pygame.event.Event) -> None:
        if self.help is not None and self.help.alive():
            if event.key in HELP_KEYS or event.unicode == "?":
                self.toggle_help()
            else:
                self.control.say("Close the help first (Esc or F1)", refused=True)
            return
        action = play_action(event)
        if action is not None:
            self.act(action)

    def _action_table(self) -> dict[str, Callable[[], object]]:
        """What each action (a key's, a control panel button's) does."""
        return {
            "run": self.clock.toggle,
            "step": self.clock.step_once,
            "reset": self.reset,
            "restore": self.restore_level,
            "undo": lambda: self.step_history(redo=False),
            "redo": lambda: self.step_history(redo=True),
            "slower": self.clock.slower,
            "faster": self.clock.faster,
            "help": self.toggle_help,
            "menu": self.back_to_menu,
            "keyframes": lambda: self.tell(self.play.toggle_keyframe_control()),
            "fit": lambda: self.camera.fit(self.world.spec.size),
            "keep_replay": lambda: self.tell(self.play.keep_replay()),
            "editor": self.open_editor,
            "escape": self.back_to_menu,  # Esc with nothing open (_close_topmost)
            "save": lambda: self.builder.tool("save"),
            "puzzle": self.open_maker,
            "briefing": self.reopen_briefing,
            "ghost": lambda: self.view.options.next_ghost(),
        }

    def reopen_briefing(self) -> None:
        """A puzzle's briefing card (and hint, once asked for) again, mid-level."""
        if self.loop is not None:
            self.loop.reopen_briefing()
        else:
            self.control.say("This level has no briefing: it is not a puzzle", refused=True)

    def act(self, name: str) -> None:
        """Do an action by name (:mod:`vehicles.frontend.keys`); a tool's name uses it."""
        kind, _, arg = name.partition(":")
        if kind == "toggle":  # a display option: trails, lines, ranges, labels
            options = self.view.options
            setattr(options, arg, not getattr(options, arg))
        elif kind == "pan":
            self.camera.pan_pixels(*PAN_STEPS[arg])
        elif name in self.actions:
            self.actions[name]()
        else:
            self.builder.tool(name)

    def toggle_help(self) -> None:
        self.help = toggle_help(self.help, self.app.manager, self._size)

    def _drag(self, name: str, where: tuple[float, float], going_on: bool) -> bool:
        """Move a dragged object (one history entry for the whole drag)."""
        self.foresee.drag(name, where, going_on)  # before it moves: the world without it
        moved = self.do(Move(name, where), quiet=True, merge=going_on)
        if moved:
            self.view.before_step()
        return moved

    # -- actions -------------------------------------------------------------------------

    @property
    def control(self) -> ControlPanel:
        return self.panels.control

    @property
    def inspector(self) -> Inspector:
        return self.panels.inspector

    def tell(self, reply: Reply | None, panel: ControlPanel | Inspector | None = None) -> bool:
        """Say a reply on a panel (default the control panel); whether it was no refusal."""
        return self.panels.tell(reply, panel)

    def select(self, name: str | None) -> None:
        self.view.selected = name
        self.inspector.show(name)

    def do(
        self,
        command: Command,
        panel: ControlPanel | Inspector | None = None,
        quiet: bool = False,
        merge: bool = False,
    ) -> bool:
        """Apply a command; a refusal is shown with its reason. Returns whether it was
        applied. ``quiet``: say nothing when it is; ``merge``: one history entry with the
        last one (the moves of one drag)."""
        reply = self.play.do(command, merge=merge)
        if not reply.refused and not quiet:
            (panel or self.control).say("")
        ok = self.tell(reply, panel)
        self._follow_world()
        return ok

    def step_history(self, redo: bool = False) -> None:
        """Undo (or redo) the last change of any kind, Reset included."""
        self.tell(self.play.step_history(redo))
        self._follow_world()

    def reset(self) -> None:
        """Start the run again from t = 0 with the player's edits."""
        self._after_new_run(self.play.reset())

    def restore_level(self) -> None:
        """Ask, then go back to the level as shipped."""
        if not self.play.edited:
            self.control.say("The level is as shipped already")
            return
        self.questions.ask_restore_level()

    def _after_new_run(self, reply: Reply) -> None:
        self.stop_placing()
        self._follow_world()  # a new world: a new view, its trails empty
        self.clock.paused = True
        self.tell(reply)

    def stop_placing(self) -> None:
        if self.pointer.placing is not None:
            self.pointer.placing = None
            self.control.say("")

    def back_to_menu(self) -> None:
        """Back to the title screen, saying that the player's edits are kept, if any."""
        self.app.show_title(self.play.leaving_note())
