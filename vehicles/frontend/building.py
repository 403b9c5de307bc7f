"""The play screen's building tools: place obstacles, props, vehicles and a goal region,
delete, and save or open the level the control panel's file field names.

:class:`Builder` turns a tool's name into the controller's intent and the screen's reaction,
through the callbacks it is given.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from vehicles.frontend.pointer import Pointer
from vehicles.level.edit import ObjectKind
from vehicles.play.controller import PlayController, Reply

PLACEABLE: dict[str, ObjectKind] = {"obstacle": "obstacle", "prop": "prop", "vehicle": "vehicle"}


@dataclass
class BuilderHooks:
    """What building needs of the screen.

    Attributes:
        tell: show a reply (on the control panel); returns whether it was not a refusal.
        say: say something that stays (placing goes on until Esc).
        selected: the active object's name.
        select: make an object active (None: none).
        path_text: the control panel's level file field, and ``set_path`` to change it.
        blueprint: the blueprint + Vehicle places.
        choose_file: ask for a level file, starting at a path.
        open_level: open a level file.
        open_maker: open the puzzle maker (after a goal region is placed).
    """

    tell: Callable[[Reply], bool]
    say: Callable[[str], None]
    selected: Callable[[], str | None]
    select: Callable[[str | None], None]
    path_text: Callable[[], str]
    set_path: Callable[[str], None]
    blueprint: Callable[[], str]
    choose_file: Callable[[Path], None]
    open_level: Callable[[Path], object]
    open_maker: Callable[[], None]


class Builder:
    """The building tools of one play screen.

    Args:
        play: the level's controller.
        pointer: the world view's pointer (what it places).
        hooks: what building needs of the screen.
    """

    def __init__(self, play: PlayController, pointer: Pointer, hooks: BuilderHooks) -> None:
        self.play = play
        self.pointer = pointer
        self.hooks = hooks

    def tool(self, which: str) -> None:
        """A building tool by name: ``obstacle``, ``prop``, ``vehicle``, ``delete``,
        ``save``, ``open``, ``choose``. Nothing where the level is not editable, but Save
        says why not."""
        h, play = self.hooks, self.play
        if not play.editable:
            if which == "save":
                h.tell(play.save(""))
            return
        if which in PLACEABLE:
            self.start_placing(PLACEABLE[which])
        elif which == "delete":
            if h.tell(play.delete(h.selected())):
                h.select(None)
        elif which == "save":
            if h.tell(play.save(h.path_text())):
                h.set_path(str(play.level_path(h.path_text())))
        elif which == "open":
            h.open_level(play.level_path(h.path_text()))
        elif which == "choose":
            h.choose_file(play.level_path(h.path_text()))

    def start_placing(self, kind: ObjectKind) -> None:
        """Clicks in the world place ``kind`` until Esc or a right click."""
        self.pointer.placing = kind
        if kind == "region":
            said = "Click in the world to place the goal region (Esc stops)"
        else:
            article = "an" if kind[0] in "aeiou" else "a"
            said = f"Click in the world to place {article} {kind} (Esc or right click to stop)"
        self.hooks.say(said)

    def place(self, where: tuple[float, float]) -> None:
        """Place what is being placed at a world position."""
        kind = self.pointer.placing
        if kind is None:
            return
        h = self.hooks
        name, reply = self.play.place(kind, where, h.blueprint())
        if not h.tell(reply) or name is None:
            return
        h.select(name)
        if kind == "region":  # back to the puzzle maker, the new region chosen
            self.pointer.placing = None
            h.open_maker()
