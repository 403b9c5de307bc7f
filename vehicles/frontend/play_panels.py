"""The play screen's two panels, the control panel and the active object panel, wired to the
level's controller: what is typed or pressed in them becomes an intent, and the answer is said
on the panel it came from.

:class:`PlayPanels` builds both again on every layout (what they were saying goes on being
said) and keeps them showing the world as it is.
"""

from __future__ import annotations

from collections.abc import Callable

import pygame
import pygame_gui

from vehicles.frontend.clock import SimulationClock
from vehicles.frontend.panels import (
    CONTROL_HEIGHT,
    INSPECTOR_WIDTH,
    ControlPanel,
    ControlSetup,
    Inspector,
)
from vehicles.frontend.view import WorldView
from vehicles.frontend.widgets import Said, say_again, saying
from vehicles.play.controller import PlayController, Reply


class PlayPanels:
    """The panels of one play screen.

    Args:
        manager: the UI manager.
        play: the level's controller.
        clock: the screen's simulation clock (the control panel shows and sets it).
        view: gives the world view shown now (its display options and active object).
        act: does a control panel button's action by name (the screen's).
        changed: called after a change made from a panel moved an object.
    """

    def __init__(
        self,
        manager: pygame_gui.UIManager,
        play: PlayController,
        clock: SimulationClock,
        view: Callable[[], WorldView],
        act: Callable[[str], None],
        changed: Callable[[], None],
    ) -> None:
        self.manager = manager
        self.play = play
        self.clock = clock
        self.view = view
        self.act = act
        self.changed = changed
        # made by the first build
        self.control: ControlPanel
        self.inspector: Inspector

    @property
    def built(self) -> bool:
        return hasattr(self, "control")

    def build(self, size: tuple[int, int], save_path: str) -> None:
        """Both panels for a window of ``size`` pixels; what they said goes on being said."""
        w, h = size
        said: list[Said] = []
        if self.built:
            said = [saying(self.control.message), saying(self.inspector.message)]
            self.kill()
        play, view = self.play, self.view()
        setup = ControlSetup.of(play.world, view.options, play.editable, play.puzzle, save_path)
        self.control = ControlPanel(
            self.manager,
            pygame.Rect(0, h - CONTROL_HEIGHT, w, CONTROL_HEIGHT),
            pygame.Rect(0, 0, w, h),
            setup,
            self.act,
            self._entered,
            lambda name, on: setattr(self.view().options, name, on),
        )
        self.inspector = Inspector(
            self.manager,
            pygame.Rect(w - INSPECTOR_WIDTH, 0, INSPECTOR_WIDTH, self.control.rect.top),
            lambda: self.play.world,
            self.edit_pose,
            self.edit_part,
            self.set_behaviour,
        )
        self.inspector.show(view.selected)
        messages = (self.control.message, self.inspector.message)
        for message, what in zip(messages, said, strict=False):
            say_again(message, what)

    def kill(self) -> None:
        self.control.kill()
        self.inspector.kill()

    def tell(self, reply: Reply | None, panel: ControlPanel | Inspector | None = None) -> bool:
        """Say a reply on a panel (default the control panel); whether it was no refusal."""
        if reply is None:
            return True
        if reply.text:
            (panel or self.control).say(reply.text, reply.refused)
        return not reply.refused

    def update(self, seconds: float) -> None:
        """Show the clock, the control mode and the options as they are; fade messages."""
        world, view = self.play.world, self.view()
        keyed = any(o.control == "keyframes" for o in world.moving)
        clock = self.clock
        self.control.refresh(clock.paused, clock.speed, world.time, keyed, view.options)
        self.control.message.update(seconds)
        self.inspector.update(seconds)

    def clear(self) -> None:
        """A new action: what was said about the last one no longer applies."""
        self.control.message.clear()
        self.inspector.message.clear()

    def retime(
        self, time_step: str | None = None, ticks: str | None = None, pulses: str | None = None
    ) -> None:
        """The clock fields: a refused value is put back as the world has it."""
        if not self.tell(self.play.retime(time_step, ticks, pulses)):
            self.control.show_clock(self.play.world.spec)
        self.clock.time_step = self.play.world.spec.time_step

    def edit_pose(self, name: str, x: str, y: str, heading: str, colour: str) -> None:
        """Move, turn and recolour an object as typed in the active object panel."""
        if self.tell(self.play.edit_pose(name, x, y, heading, colour), self.inspector):
            self.changed()

    def set_behaviour(self, name: str, on: bool) -> None:
        """Put an object under behavioural control, or take it off (the panel's box)."""
        self.tell(self.play.set_behaviour(name, on), self.inspector)

    def edit_part(self, name: str | None, part: str, field: str, text: str) -> None:
        """Set a sensor's or effector's field as typed in the active object panel."""
        self.tell(self.play.edit_part(name, part, field, text), self.inspector)

    def _entered(self, field: str, text: str) -> None:
        """A control panel field, entered: the clock or the present time."""
        if field == "present":
            self.tell(self.play.set_present(text))
        else:
            self.retime(**{field: text})
