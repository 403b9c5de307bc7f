"""The network editor's toolbar: node types to add, the view, whom edits touch, undo and redo,
the network file, and closing.

A wide editor gets a button for everything. A narrow one (docked beside the world, or a small
window) gets two rows: the node types in a "+ node" menu, short buttons with tooltips, and the
less used actions (fork, whom edits touch, choosing a file, fitting) in a "More" menu; the
menus lie in a see-through container above the toolbar, so an open list is not cut off at the
toolbar's edge. The toolbar acts through the callbacks it is given.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import pygame
import pygame_gui
from pygame_gui.core import UIContainer
from pygame_gui.elements import UIButton, UIDropDownMenu, UIPanel, UITextEntryLine

from vehicles.commands.networks import Scope
from vehicles.frontend.widgets import GAP, ROW_HEIGHT, Flow, Row, dropdown, over_open_list
from vehicles.network.model import Network, Node
from vehicles.network.registry import NodeType

#: How the editor stands over the world: covering it, see-through, or docked beside it.
VIEW_MODES = ("overlay", "translucent", "docked")
VIEW_MODE_TEXT = {
    "overlay": "View: cover",
    "translucent": "View: see-through",
    "docked": "View: docked",
}
#: The view button's text in the compact toolbar.
VIEW_MODE_SHORT = {"overlay": "Cover", "translucent": "See-thru", "docked": "Docked"}
VIEW_TIP = "Cover the world, see it through the editor, or dock the editor beside it"
SCOPE_TEXT: dict[str, str] = {
    "blueprint": "Edits: whole blueprint",
    "vehicle": "Edits: this vehicle",
}
SCOPE_TIP = "Who an edit touches: this vehicle, or its whole group"
FORK_TIP = "Give this vehicle a private copy of its network"
UNDO_TIP = "Undo (Ctrl+Z)"
REDO_TIP = "Redo (Ctrl+Shift+Z or Ctrl+Y)"
CHOOSE_TIP = "Choose the network file (a file dialog)"
SAVE_TIP = "Save this network as a file"
LOAD_TIP = "Load a network file into this vehicle"
CLOSE_TIP = "Close the editor (N or Esc)"
COMPACT_WIDTH = 700  # pixels: a narrower editor (docked) gets the two-row toolbar
COMPACT_BUTTON = 46  # pixels: Undo, Redo, Save, Load in the compact toolbar
VIEW_BUTTON = 74  # pixels
CLOSE_BUTTON = 30  # pixels
MORE_BUTTON = 116  # pixels: its open list is as wide, less the arrow, for the options
TYPE_BUTTON = 78  # pixels: a node type's button in the full toolbar
# pixels: the full toolbar's other buttons and its path entry
WIDE = {"view": 130, "scope": 160, "fork": 50, "step": 56, "path": 180, "choose": 30, "file": 50}
ADD_NODE = "+ node"  # the compact toolbar's menu of node types
LOCKED = "Others?"  # the "+ node" menu's last entry when the level's rules refuse some types
LOCKED_TIP = "Which node types this level allows (its rules keep the others out)"
MORE = "More"  # ... and of the less used actions:
FORK_OPTION = "Fork vehicle"
SCOPE_OPTION: dict[str, str] = {  # the option switches to the other scope
    "blueprint": "Edit: 1 vehicle",
    "vehicle": "Edit: blueprint",
}
CHOOSE_OPTION = "Choose file"
FIT_OPTION = "Fit (Home)"
TOOLBAR_LAYER = 5  # the toolbar panel's starting height
MENU_LAYER = 7  # the toolbar's menus lie above the toolbar panel and its widgets


@dataclass(frozen=True)
class ToolbarActions:
    """What the toolbar's buttons and menu options do."""

    add_node: Callable[[str], None]
    say_allowed: Callable[[], None]  # which node types the level allows
    switch_scope: Callable[[], Scope]  # returns whom edits touch now
    say: Callable[[str], None]
    fork: Callable[[], None]
    undo: Callable[[], None]
    redo: Callable[[], None]
    save: Callable[[], None]
    load: Callable[[], None]
    choose_file: Callable[[], None]
    fit: Callable[[], None]
    close: Callable[[], None]
    next_view: Callable[[], None]


@dataclass(frozen=True)
class NodeTypes:
    """The node types the toolbar offers: all of them, those the level allows, and the tip
    each type's button shows."""

    every: Sequence[str]
    allowed: Sequence[str]
    tip: Callable[[str], str]

    @classmethod
    def of(
        cls,
        registry: Mapping[str, NodeType],
        refusals: Callable[[Network], list[str]] | None,
    ) -> NodeTypes:
        """The registry's types, those a level's rules (``refusals``: why a network is
        refused, None when every network is allowed) let a network have."""

        def refusal(node_type: str) -> str | None:
            if refusals is None:
                return None
            probe = Network(nodes=(Node(id="__probe", type=node_type),))  # that node alone
            reasons = [r for r in refusals(probe) if "node type" in r]
            return reasons[0] if reasons else None

        def tip(node_type: str) -> str:
            why = refusal(node_type)
            description = registry[node_type].description
            return description + (f" (not allowed here: {why})" if why else "")

        allowed = [n for n in registry if refusal(n) is None]
        return cls(list(registry), allowed, tip)


class PassThrough(UIContainer):
    """A container that is never hovered itself, so the widgets and the diagram under it
    still get the pointer; only the elements it holds do."""

    def check_hover(self, time_delta: float, hovered_higher_element: bool) -> bool:
        return False


class Toolbar:
    """The toolbar across the top of the editor.

    Args:
        manager: the UI manager.
        rect: the editor's screen rectangle (the toolbar spans its width).
        view_mode: one of :data:`VIEW_MODES`.
        scope: whom edits touch now.
        types: the node types to offer.
        path: the network file's path shown at first.
        actions: what the buttons do.
    """

    def __init__(
        self,
        manager: pygame_gui.UIManager,
        rect: pygame.Rect,
        view_mode: str,
        scope: Scope,
        types: NodeTypes,
        path: str,
        actions: ToolbarActions,
    ) -> None:
        self.manager = manager
        self.rect = pygame.Rect(rect)
        self.view_mode = view_mode
        self.scope = scope
        self.types = types
        self.actions = actions
        self.height = 2 * ROW_HEIGHT + 3 * GAP  # pixels; more when the toolbar wraps
        self.panel = UIPanel(
            pygame.Rect(self.rect.x, self.rect.y, self.rect.width, self.height),
            starting_height=TOOLBAR_LAYER,
            manager=manager,
        )
        self.widgets: list[pygame_gui.core.UIElement] = [self.panel]
        self.palette: dict[UIButton, str] = {}
        self.locked_button: UIButton | None = None
        self.add_menu: UIDropDownMenu | None = None
        self.more_menu: UIDropDownMenu | None = None
        self.menus: UIContainer | None = None
        self.scope_button: UIButton | None = None
        self.fork: UIButton | None = None
        self.choose_button: UIButton | None = None
        compact = self.rect.width < COMPACT_WIDTH
        lines = self._compact_tools(path) if compact else self._full_tools(path)
        self.height = lines * (ROW_HEIGHT + GAP) + GAP
        self.panel.set_dimensions((self.rect.width, self.height))

    @property
    def locked(self) -> bool:
        """Whether the level's rules keep some node types out."""
        return len(self.types.allowed) < len(self.types.every)

    def _full_tools(self, path: str) -> int:
        """A button for everything (a wide editor); the lines it takes."""
        row = Flow(self.manager, self.panel, GAP, GAP, self.rect.width - 2 * GAP)
        for name in self.types.allowed:  # only these have buttons; Others? says why
            self.palette[row.button(f"+ {name}", TYPE_BUTTON, self.types.tip(name))] = name
        if self.locked:
            self.locked_button = row.button(LOCKED, TYPE_BUTTON, LOCKED_TIP)
        row.new_line()
        self.view_button = row.button(VIEW_MODE_TEXT[self.view_mode], WIDE["view"], VIEW_TIP)
        self.scope_button = row.button(SCOPE_TEXT[self.scope], WIDE["scope"], SCOPE_TIP)
        self.fork = row.button("Fork", WIDE["fork"], FORK_TIP)
        self.undo_button = row.button("Undo", WIDE["step"], UNDO_TIP)
        self.redo_button = row.button("Redo", WIDE["step"], REDO_TIP)
        self.path: UITextEntryLine = row.entry(path, WIDE["path"])
        self.choose_button = row.button("...", WIDE["choose"], CHOOSE_TIP)
        self.save_button = row.button("Save", WIDE["file"], SAVE_TIP)
        self.load_button = row.button("Load", WIDE["file"], LOAD_TIP)
        self.close_button = row.button("Close", WIDE["step"], CLOSE_TIP)
        return row.lines

    def _compact_tools(self, path: str) -> int:
        """Two rows for a narrow editor; the lines it takes."""
        m = self.manager
        width = self.rect.width - 2 * GAP
        row = Row(m, self.panel, GAP, GAP)
        fixed = 2 * COMPACT_BUTTON + CLOSE_BUTTON + VIEW_BUTTON + 4 * GAP
        self.add_menu = self._menu(row.rect(max(width - fixed, COMPACT_BUTTON)), ADD_NODE)
        self.undo_button = row.button("Undo", COMPACT_BUTTON, UNDO_TIP)
        self.redo_button = row.button("Redo", COMPACT_BUTTON, REDO_TIP)
        self.view_button = row.button(VIEW_MODE_SHORT[self.view_mode], VIEW_BUTTON, VIEW_TIP)
        self.close_button = row.button("X", CLOSE_BUTTON, CLOSE_TIP)
        row = Row(m, self.panel, GAP, 2 * GAP + ROW_HEIGHT)
        fixed = 2 * COMPACT_BUTTON + MORE_BUTTON + 3 * GAP
        self.path = row.entry(path, max(width - fixed, COMPACT_BUTTON))
        self.save_button = row.button("Save", COMPACT_BUTTON, SAVE_TIP)
        self.load_button = row.button("Load", COMPACT_BUTTON, LOAD_TIP)
        self.more_menu = self._menu(row.rect(MORE_BUTTON), MORE)
        return 2

    def _menu(self, rect: pygame.Rect, title: str) -> UIDropDownMenu:
        """A menu of actions that shows its title (not the last pick); its list may open over
        the diagram, down to the editor's bottom."""
        layer = self._menu_layer()
        inner = self.panel.get_container().get_rect()
        room = pygame.Rect(0, 0, self.rect.width, self.rect.bottom - inner.top)
        menu = dropdown(self._menu_options(title), title, rect, self.manager, room, layer)
        self.widgets.append(menu)
        return menu

    def _menu_layer(self) -> UIContainer:
        """The see-through container over the whole editor, above its toolbar, that holds
        the toolbar's menus."""
        if self.menus is None:
            inner = self.panel.get_container().get_rect()  # inside the panel's border
            where = pygame.Rect(inner.topleft, self.rect.size)
            self.menus = PassThrough(where, self.manager, starting_height=MENU_LAYER)
            self.widgets.append(self.menus)
        return self.menus

    def _menu_options(self, title: str) -> list[str]:
        """A menu's entries: its title first (pygame_gui lists the one shown; picking it does
        nothing), then the actions."""
        if title == ADD_NODE:  # the types the level allows, and why not the others
            return [title, *self.types.allowed, *([LOCKED] if self.locked else [])]
        return [title, FORK_OPTION, SCOPE_OPTION[self.scope], CHOOSE_OPTION, FIT_OPTION]

    def _rebuild_menu(self, menu: UIDropDownMenu) -> UIDropDownMenu:
        """The same menu afresh (its title shown again, its options up to date)."""
        title = ADD_NODE if menu is self.add_menu else MORE
        rect = pygame.Rect(menu.relative_rect)
        menu.kill()
        self.widgets.remove(menu)
        return self._menu(rect, title)

    def over_open_list(self, pixel: tuple[int, int]) -> bool:
        """Whether ``pixel`` is over the open list of one of the toolbar's menus."""
        return over_open_list([self.add_menu, self.more_menu], pixel)

    def handle(self, event: pygame.event.Event) -> bool:
        """A button pressed or a menu option picked; True when it was the toolbar's."""
        if event.type == pygame_gui.UI_BUTTON_PRESSED:
            return self._button(event.ui_element)
        if event.type == pygame_gui.UI_DROP_DOWN_MENU_CHANGED and event.ui_element in (
            self.add_menu,
            self.more_menu,
        ):
            self._menu_pick(event.ui_element, event.text)
            return True
        return False

    def _button(self, element: object) -> bool:
        a = self.actions
        if isinstance(element, UIButton) and element in self.palette:
            a.add_node(self.palette[element])
            return True
        if self.locked_button is not None and element is self.locked_button:
            a.say_allowed()
            return True
        if self.scope_button is not None and element is self.scope_button:
            self.scope = a.switch_scope()
            self.scope_button.set_text(SCOPE_TEXT[self.scope])
            return True
        buttons: list[tuple[UIButton | None, Callable[[], None]]] = [
            (self.fork, a.fork),
            (self.undo_button, a.undo),
            (self.redo_button, a.redo),
            (self.save_button, a.save),
            (self.choose_button, a.choose_file),
            (self.load_button, a.load),
            (self.close_button, a.close),
            (self.view_button, a.next_view),
        ]
        for button, action in buttons:
            if button is not None and element is button:
                action()
                return True
        return False

    def _menu_pick(self, menu: UIDropDownMenu, option: str) -> None:
        """An option picked from a compact toolbar's menu."""
        a = self.actions
        if menu is self.add_menu:
            self.add_menu = self._rebuild_menu(menu)
            if option in self.types.allowed:
                a.add_node(option)
            elif option == LOCKED:
                a.say_allowed()
            return
        if option == FORK_OPTION:
            a.fork()
        elif option == SCOPE_OPTION[self.scope]:
            self.scope = a.switch_scope()
            a.say(SCOPE_TEXT[self.scope])
        elif option == CHOOSE_OPTION:
            a.choose_file()
        elif option == FIT_OPTION:
            a.fit()
        self.more_menu = self._rebuild_menu(menu)

    def kill(self) -> None:
        for widget in self.widgets:
            widget.kill()
