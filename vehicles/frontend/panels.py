"""The animation control panel (paper Figure 3) and the active object panel (Figure 4).

Panels build pygame_gui widgets and turn their events into calls of the callbacks they are
given (the play screen's, which become the controller's intents); they hold no world state of
their own.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import pygame
import pygame_gui
from pygame_gui.elements import (
    UIButton,
    UICheckBox,
    UIDropDownMenu,
    UIImage,
    UIPanel,
    UITextEntryLine,
)

from vehicles.frontend.widgets import (
    GAP,
    ROW_HEIGHT,
    STATUS_LINE,
    STATUS_PAD,
    Flow,
    Row,
    Status,
    chosen_option,
    dropdown,
    over_open_list,
)
from vehicles.play.describe import describe, part_spec
from vehicles.play.values import show_value

if TYPE_CHECKING:
    from vehicles.frontend.view import DisplayOptions
    from vehicles.level.schema import WorldSpec
    from vehicles.world.world import World

CONTROL_LINES = 2  # lines of the control panel at least


def control_height(lines: int) -> int:
    """Pixels of a control panel with ``lines`` lines of widgets."""
    return lines * ROW_HEIGHT + (lines + 1) * GAP + 2


CONTROL_HEIGHT = control_height(CONTROL_LINES)  # pixels, the least the control panel takes
INSPECTOR_WIDTH = 330  # pixels
TOGGLES = (
    ("trails", "Trails", "T"),
    ("sensor_lines", "Sensor lines", "S"),
    ("effector_lines", "Effector lines", "E"),
    ("ranges", "Ranges", "G"),
    ("labels", "Labels", "L"),
)
REFRESH_SECONDS = 0.2  # how often the live values are redrawn
INFO_LINES = 15  # lines of live values in the active object panel, when there is room
MIN_INFO_LINES = 4  # ... and at least
FIELD_ROWS = 5  # rows of fields under the live values
MESSAGE_ROOM = 2 * STATUS_LINE + 2 * STATUS_PAD  # pixels under the fields for a message
INFO_LINE = 20  # pixels per line
INFO_FONT = str(Path(pygame_gui.__file__).parent / "data" / "NotoSans-Regular.ttf")
INFO_FONT_SIZE = 14  # points
INFO_COLOUR = (224, 226, 234)
TOGGLE_BOX = 18  # pixels of a display toggle's box
TOGGLE_CHAR = 8  # pixels per character of its text, about
PATH_WIDTH = 120  # pixels of the level file's name in the control panel
GHOST_WIDTH = 84  # pixels: the Ghost button
GHOST_TIP = "How far ahead the ghost of a change you are making looks (paused): off, 2, 5, 10 s"


def ghost_text(seconds: float) -> str:
    """The Ghost button's text for a look-ahead of ``seconds`` (0: off)."""
    return f"Ghost {seconds:g} s" if seconds > 0 else "Ghost off"


def keep_together(row: Flow, *widths: int) -> None:
    """Start a new line now unless widgets of these widths (pixels) all fit on this one, so
    a label stays with its field."""
    needed = sum(widths) + GAP * (len(widths) - 1)
    if row.x > row.left and row.x + needed > row.width:
        row.new_line()


@dataclass(frozen=True)
class ControlSetup:
    """What the control panel offers and shows at first.

    Attributes:
        spec: the world's clock settings.
        options: the view's display options (the toggles).
        puzzle_maker: offer Make puzzle (a sandbox).
        keyframes: some object has keyframes (the Keyframes switch and the present time).
        present_time: seconds.
        building: the level is editable (place, delete, save and open).
        briefing: the level is a puzzle (its briefing card can be opened again).
        save_path: the level file Save and Open use.
        blueprints: what + Vehicle places.
    """

    spec: WorldSpec
    options: DisplayOptions
    puzzle_maker: bool = False
    keyframes: bool = False
    present_time: float = 0.0
    building: bool = False
    briefing: bool = False
    save_path: str = ""
    blueprints: tuple[str, ...] = ()

    @classmethod
    def of(
        cls,
        world: World,
        options: DisplayOptions,
        editable: bool,
        puzzle: object | None,
        save_path: str,
    ) -> ControlSetup:
        """The setup of a play screen's panel: the building tools where the level is
        editable, Make puzzle where it is not a puzzle already."""
        return cls(
            spec=world.spec,
            options=options,
            puzzle_maker=editable and puzzle is None,
            keyframes=any(o.keyframes for o in world.moving),
            present_time=world.present_time,
            building=editable,
            briefing=puzzle is not None,
            save_path=save_path,
            blueprints=tuple(world.level.blueprints),
        )


class ControlPanel:
    """Run/stop, step, reset, speed, the clocks, the present time and the display toggles.

    Its widgets flow left to right onto as many lines as the window's width needs, so every
    button stays in view however narrow the window; the panel grows upward from the bottom of
    ``rect`` to hold them, and :attr:`rect` is where it ended up.

    Args:
        manager: the UI manager.
        rect: the strip along the bottom of the window, pixels; its height is the least the
            panel takes (two lines).
        window: the whole window, pixels (the blueprint menu opens inside it).
        setup: what it offers.
        act: called with a button's name when it is pressed: ``run``, ``step``, ``reset``,
            ``restore``, ``undo``, ``redo``, ``slower``, ``faster``, ``help``, ``menu``,
            ``keyframes``, ``puzzle``, ``obstacle``, ``prop``, ``vehicle``, ``delete``,
            ``choose``, ``save``, ``open``, ``ghost``.
        enter: called with a field's name (``time_step``, ``ticks``, ``pulses``,
            ``present``) and the text typed in it, when it is entered.
        toggle: called with a display option's name and whether it is now on.
    """

    def __init__(
        self,
        manager: pygame_gui.UIManager,
        rect: pygame.Rect,
        window: pygame.Rect,
        setup: ControlSetup,
        act: Callable[[str], None],
        enter: Callable[[str, str], None],
        toggle: Callable[[str, bool], None],
    ) -> None:
        self._act, self._enter, self._toggle = act, enter, toggle
        m = manager
        self.panel = UIPanel(rect, manager=m)
        inner = self.panel.get_container().get_rect()
        row = Flow(m, self.panel, GAP, GAP, inner.width - GAP)
        self.run = row.button("Run", 70, "Run or stop the world (Space)")
        self.step = row.button("Step", 60, "One motion step (.)")
        self.reset = row.button(
            "Reset", 60, "Start the run again from t = 0, keeping your edits (R)"
        )
        self.restore = row.button(
            "Restore", 70, "Back to the level as shipped, throwing your edits away (asks first)"
        )
        self.undo = row.button("Undo", 50, "Undo the last change, Reset included (Ctrl+Z)")
        self.redo = row.button("Redo", 50, "Redo (Ctrl+Shift+Z or Ctrl+Y)")
        keep_together(row, 30, 46, 30)
        self.slower = row.button("-", 30, "Slower (-)")
        self.speed = row.label("1x", 46)
        self.faster = row.button("+", 30, "Faster (+)")
        self.time = row.label("t = 0.00 s", 110)
        spec = setup.spec
        keep_together(row, 48, 64)
        row.label("step s", 48)
        self.time_step = row.entry(f"{spec.time_step:g}", 64)
        keep_together(row, 40, 40)
        row.label("ticks", 40)
        self.ticks = row.entry(str(spec.ticks_per_step), 40)
        keep_together(row, 48, 40)
        row.label("pulses", 48)
        self.pulses = row.entry(str(spec.max_pulses), 40)
        self.help = row.button("?", 30, "Keyboard shortcuts (F1 or ?)")
        self.menu = row.button("Levels", 64, "Back to level select (Esc)")
        self.tools: dict[str, UIButton] = {}
        if setup.briefing:
            self.tools["briefing"] = row.button(
                "Briefing", 76, "The puzzle's briefing, goal, rules and hint again (B)"
            )
        if setup.puzzle_maker:
            self.tools["puzzle"] = row.button(
                "Make puzzle", 100, "Set a goal, a time limit and rules; save as a level"
            )
        row.new_line()
        self.toggles: dict[str, UICheckBox] = {}
        for key, text, shortcut in TOGGLES:
            place = row.rect(TOGGLE_BOX + TOGGLE_CHAR * len(text) + TOGGLE_CHAR)
            box = UICheckBox(
                pygame.Rect(place.x, place.y, TOGGLE_BOX, ROW_HEIGHT),
                text,
                m,
                container=self.panel,
                initial_state=getattr(setup.options, key),
                tool_tip_text=f"{text} ({shortcut})",
            )
            self.toggles[key] = box
        ghost = ghost_text(setup.options.ghost_seconds)
        self.tools["ghost"] = row.button(ghost, GHOST_WIDTH, GHOST_TIP)
        self.keyframes: UIButton | None = None
        self.present: UITextEntryLine | None = None
        if setup.keyframes:  # paper 3: keyframe control
            keep_together(row, 80, 44)
            self.keyframes = row.button(
                "Keyframes", 80, "Switch the world between behavioural and keyframe control"
            )
            self.present = row.entry(f"{setup.present_time:g}", 44)
            self.present.set_tooltip("The present time, s: keyframed objects go where it says")
        menu_place: pygame.Rect | None = None
        if setup.building:
            self.tools["obstacle"] = row.button("+ Obstacle", 90, "Click in the world to place")
            self.tools["prop"] = row.button("+ Prop", 64, "Click in the world to place")
            keep_together(row, 110, 80)
            menu_place = row.rect(110)
            self.tools["vehicle"] = row.button("+ Vehicle", 80, "Click in the world to place")
            self.tools["delete"] = row.button("Delete", 60, "Delete the active object (Del)")
            keep_together(row, PATH_WIDTH, 30, 50, 50)
            self.save_path = row.entry(setup.save_path, PATH_WIDTH)
            self.tools["choose"] = row.button("...", 30, "Choose the level file (a file dialog)")
            self.tools["save"] = row.button("Save", 50, "Save the world as a level (Ctrl+S)")
            self.tools["open"] = row.button("Open", 50, "Open the level file named")
        # As many lines as the widgets took, growing up from the bottom of the window.
        height = max(rect.height, control_height(row.lines))
        self.rect = pygame.Rect(rect.x, rect.bottom - height, rect.width, height)
        self.panel.set_dimensions(self.rect.size)
        self.panel.set_relative_position(self.rect.topleft)
        # Messages stand over the bottom of the world view, as many lines as they need.
        view_width = max(self.rect.width - INSPECTOR_WIDTH, 100)
        self.message = Status(
            m, self.rect.x + GAP, self.rect.y - GAP, view_width - 2 * GAP, grow="up"
        )
        self.blueprint: UIDropDownMenu | None = None
        if menu_place is not None:
            # In the window, not the panel: the panel would clip the open menu to its rows.
            blueprints = sorted(setup.blueprints) or ["(none)"]
            place = menu_place.move(self.panel.get_container().get_rect().topleft)
            self.blueprint = dropdown(blueprints, blueprints[0], place, m, window)

    def kill(self) -> None:
        self.panel.kill()
        self.message.kill()
        if self.blueprint is not None:
            self.blueprint.kill()

    def chosen_blueprint(self) -> str:
        """The blueprint + Vehicle places (``""`` where the panel has no such menu)."""
        return chosen_option(self.blueprint) if self.blueprint is not None else ""

    def show_clock(self, spec: WorldSpec) -> None:
        """Show the world's clock settings (after a refused change)."""
        self.time_step.set_text(f"{spec.time_step:g}")
        self.ticks.set_text(str(spec.ticks_per_step))
        self.pulses.set_text(str(spec.max_pulses))

    def refresh(
        self, paused: bool, speed: float, time: float, keyed: bool, options: DisplayOptions
    ) -> None:
        """Show the clock (paused or not, speed, simulated seconds), the control mode (some
        object under keyframe control) and the display options as they are."""
        self.run.set_text("Run" if paused else "Stop")
        self.speed.set_text(f"{speed:g}x" if speed >= 1 else f"1/{round(1 / speed)}x")
        self.time.set_text(f"t = {time:.2f} s")
        if self.keyframes is not None:
            text = "Behaviour" if keyed else "Keyframes"  # what pressing it switches to
            if self.keyframes.text != text:
                self.keyframes.set_text(text)
        for key, box in self.toggles.items():
            want = getattr(options, key)
            if box.is_checked != want:
                box.set_state(want)
        if self.tools["ghost"].text != (ghost := ghost_text(options.ghost_seconds)):
            self.tools["ghost"].set_text(ghost)

    def say(self, text: str, refused: bool = False, hold: float | None = None) -> None:
        self.message.say(text, refused, hold)

    def handle(self, event: pygame.event.Event) -> bool:
        if event.type == pygame.MOUSEWHEEL and over_open_list(
            [self.blueprint], pygame.mouse.get_pos()
        ):
            return True  # the open list's, never the world's
        if event.type == pygame_gui.UI_BUTTON_PRESSED:
            buttons = {
                self.run: "run",
                self.step: "step",
                self.reset: "reset",
                self.restore: "restore",
                self.undo: "undo",
                self.redo: "redo",
                self.slower: "slower",
                self.faster: "faster",
                self.help: "help",
                self.menu: "menu",
                **{b: k for k, b in self.tools.items()},
            }
            if self.keyframes is not None:
                buttons[self.keyframes] = "keyframes"
            name = buttons.get(event.ui_element)
            if name is not None:
                self._act(name)
                return True
        if event.type in (pygame_gui.UI_CHECK_BOX_CHECKED, pygame_gui.UI_CHECK_BOX_UNCHECKED):
            for key, box in self.toggles.items():
                if event.ui_element is box:
                    self._toggle(key, event.type == pygame_gui.UI_CHECK_BOX_CHECKED)
                    return True
        if event.type == pygame_gui.UI_TEXT_ENTRY_FINISHED:
            fields = {self.time_step: "time_step", self.ticks: "ticks", self.pulses: "pulses"}
            if self.present is not None:
                fields[self.present] = "present"
            name = fields.get(event.ui_element)
            if name is not None:
                self._enter(name, event.text)
                return True
        return False


NOTHING_ACTIVE = (  # the panel's lines while no object is active
    "Click an object in the world to see",
    "what it senses and does, and to",
    "move, turn, recolour or tune it.",
)


class Inspector:
    """The active object: what it is, where, how fast, what it senses and does, live; fields
    to change its pose, colour and its blueprint's sensor and effector parameters.

    Args:
        manager: the UI manager.
        rect: where it stands, pixels.
        world: gives the world shown now.
        on_pose: called with the object's name and the typed x, y, heading and colour
            (Apply).
        on_part: called with the object's name, the part (``sensor:NAME``), the field and
            the typed value (Set).
        on_behaviour: called with the object's name and whether it goes under behavioural
            control.
    """

    def __init__(
        self,
        manager: pygame_gui.UIManager,
        rect: pygame.Rect,
        world: Callable[[], World],
        on_pose: Callable[[str, str, str, str, str], None],
        on_part: Callable[[str, str, str, str], None],
        on_behaviour: Callable[[str, bool], None],
    ) -> None:
        self._world = world
        self._on_pose, self._on_part, self._on_behaviour = on_pose, on_part, on_behaviour
        self.manager = m = manager
        self.panel = UIPanel(rect, manager=m)
        width = rect.width - 2 * GAP - 4
        self.title = Row(m, self.panel, GAP, GAP).label("Click an object", width)
        top = GAP * 2 + ROW_HEIGHT
        # The live values take what the fields and the message leave of the panel's height.
        below = GAP + FIELD_ROWS * (ROW_HEIGHT + GAP) + MESSAGE_ROOM
        room = (rect.height - top - below) // INFO_LINE
        self.info_lines = max(MIN_INFO_LINES, min(INFO_LINES, room))
        self.info_size = (width, self.info_lines * INFO_LINE)
        self.info = UIImage(
            pygame.Rect((GAP, top), self.info_size),
            pygame.Surface(self.info_size, pygame.SRCALPHA),
            m,
            container=self.panel,
        )
        self.font = pygame.font.Font(INFO_FONT, INFO_FONT_SIZE)
        self._lines: list[str] = []
        y = top + self.info_lines * INFO_LINE + GAP
        before = len(list(self.panel))  # the fields from here on, hidden while none is active
        row = Row(m, self.panel, GAP, y)
        row.label("x", 14)
        self.x = row.entry("", 70)
        row.label("y", 14)
        self.y = row.entry("", 70)
        row.label("deg", 30)
        self.heading = row.entry("", 60)
        row = Row(m, self.panel, GAP, y + ROW_HEIGHT + GAP)
        row.label("colour", 50)
        self.colour = row.entry("", 90)
        self.apply = row.button("Apply", 70, "Move, turn and recolour the active object")
        self.behaviour = UICheckBox(
            row.rect(18),
            "Behaviour",
            m,
            container=self.panel,
            initial_state=True,
            tool_tip_text="Under behavioural control: its network drives its effectors."
            " Off, it is a free body whose sensors still read.",
        )
        # A row each for the part and its field, so that names such as
        # "effector:right_motor" are read whole.
        self._menu_rects = {
            "part": Row(m, self.panel, GAP, y + 2 * (ROW_HEIGHT + GAP)).rect(width),
            "field": Row(m, self.panel, GAP, y + 3 * (ROW_HEIGHT + GAP)).rect(width),
        }
        self.part = self._menu("part", ["(none)"])
        self.field = self._menu("field", ["(none)"])
        row = Row(m, self.panel, GAP, y + 4 * (ROW_HEIGHT + GAP))
        self.value = row.entry("", width - 76)
        self.set = row.button("Set", 70, "Change this parameter for the whole blueprint")
        fields = list(self.panel)[before:]
        self._fields = [f for f in fields if f not in (self.part, self.field)]  # menus: rebuilt
        self.message = Status(m, GAP, y + 5 * (ROW_HEIGHT + GAP), width, container=self.panel)
        self._shown: str | None = None
        self._since = math.inf
        self._written: dict[int, str] = {}  # what the panel last put in each field

    def kill(self) -> None:
        self.panel.kill()

    def say(self, text: str, refused: bool = False, hold: float | None = None) -> None:
        self.message.say(text, refused, hold)

    def show(self, name: str | None) -> None:
        """Make an object the active one (None: nothing, and the fields are emptied)."""
        self._shown = name
        self._since = math.inf
        world = self._world()
        if name is None or name not in world.by_name:
            self._shown = None
            self.title.set_text("Click an object")
            self._set_lines(list(NOTHING_ACTIVE))
            for entry in (self.x, self.y, self.heading, self.colour, self.value):
                entry.set_text("")
            self._rebuild_menu("part", ["(none)"])
            self._rebuild_menu("field", ["(none)"])
            for widget in (*self._fields, self.part, self.field):
                widget.hide()
            return
        obj = world.by_name[name]
        for widget in self._fields:
            widget.show()
        if not obj.has_network:  # no network: behaviour means nothing for it
            self.behaviour.hide()
        self.title.set_text(f"{obj.name}  ({obj.role})")
        if obj.behaviour != self.behaviour.is_checked:
            self.behaviour.set_state(obj.behaviour)
        self._follow(force=True)
        parts = [f"sensor:{s.name}" for s in obj.sensors]
        parts += [f"effector:{e.name}" for e in obj.effectors] if obj.blueprint else []
        self._rebuild_menu("part", parts or ["(none)"])
        self._choose_part(parts[0] if parts else "(none)")
        if not parts:  # nothing to tune: no sensor or effector menus and fields
            for widget in (self.part, self.field, self.value, self.set):
                widget.hide()

    def _follow(self, force: bool = False) -> None:
        """Put the active object's pose and colour in the fields, except in a field the
        player is typing in or has typed in (until Apply, or another object is active)."""
        world = self._world()
        if self._shown is None or self._shown not in world.by_name:
            return
        (x, y), heading = world.pose(self._shown)
        heading = (heading + 180.0) % 360.0 - 180.0
        values = (
            (self.x, f"{x:.1f}"),
            (self.y, f"{y:.1f}"),
            (self.heading, f"{heading:.1f}"),
            (self.colour, world.by_name[self._shown].colour),
        )
        for entry, text in values:
            typed = entry.is_focused or entry.get_text() != self._written.get(id(entry))
            if force or not typed:
                entry.set_text(text)
                self._written[id(entry)] = text

    def _menu(self, which: str, options: list[str]) -> UIDropDownMenu:
        room = pygame.Rect((0, 0), self.panel.get_container().get_rect().size)
        return dropdown(
            options,
            options[0],
            self._menu_rects[which],
            self.manager,
            room,
            container=self.panel,
        )

    def _rebuild_menu(self, which: str, options: list[str]) -> None:
        getattr(self, which).kill()
        setattr(self, which, self._menu(which, options))

    def _choose_part(self, part: str) -> None:
        spec = part_spec(self._world(), self._shown, part)
        fields = []
        if spec is not None:
            fields = [
                k
                for k, v in spec.model_dump(mode="json").items()
                if k != "name" and k != "kind" and not isinstance(v, dict)
            ]
        self._rebuild_menu("field", fields or ["(none)"])
        self._choose_field(fields[0] if fields else "(none)")

    def _choose_field(self, field: str) -> None:
        spec = part_spec(self._world(), self._shown, chosen_option(self.part))
        value = spec.model_dump(mode="json").get(field, "") if spec is not None else ""
        self.value.set_text(show_value(value))

    def update(self, seconds: float) -> None:
        self.message.update(seconds)
        self._since += seconds
        if self._since < REFRESH_SECONDS or self._shown is None:
            return
        self._since = 0.0
        self._set_lines(describe(self._world(), self._shown))
        self._follow()

    def _set_lines(self, lines: list[str]) -> None:
        """Draw the live values with a plain font: pygame_gui labels cost a millisecond or more
        each to re-render, and these change every refresh."""
        shown = self.info_lines
        if len(lines) > shown:
            lines = [*lines[: shown - 1], f"... and {len(lines) - shown + 1} more"]
        if lines == self._lines:
            return
        self._lines = lines
        image = pygame.Surface(self.info_size, pygame.SRCALPHA)
        for k, text in enumerate(lines):
            image.blit(self.font.render(text, True, INFO_COLOUR), (2, k * INFO_LINE))
        self.info.set_image(image)

    def handle(self, event: pygame.event.Event) -> bool:
        menus = [self.part, self.field]
        if event.type == pygame.MOUSEWHEEL and over_open_list(menus, pygame.mouse.get_pos()):
            return True  # the open list's, never the world's
        if self._shown is None:
            return False
        if event.type == pygame_gui.UI_BUTTON_PRESSED and event.ui_element is self.apply:
            self._on_pose(
                self._shown,
                self.x.get_text(),
                self.y.get_text(),
                self.heading.get_text(),
                self.colour.get_text(),
            )
            return True
        if event.type == pygame_gui.UI_BUTTON_PRESSED and event.ui_element is self.set:
            self._on_part(
                self._shown,
                chosen_option(self.part),
                chosen_option(self.field),
                self.value.get_text(),
            )
            return True
        if (
            event.type in (pygame_gui.UI_CHECK_BOX_CHECKED, pygame_gui.UI_CHECK_BOX_UNCHECKED)
            and event.ui_element is self.behaviour
        ):
            self._on_behaviour(self._shown, event.type == pygame_gui.UI_CHECK_BOX_CHECKED)
            return True
        if event.type == pygame_gui.UI_DROP_DOWN_MENU_CHANGED:
            if event.ui_element is self.part:
                self._choose_part(event.text)
                return True
            if event.ui_element is self.field:
                self._choose_field(event.text)
                return True
        return False
