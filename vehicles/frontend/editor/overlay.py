"""The network editor overlay: the active vehicle's network, rewired while the world runs.

Sensors stand on the left, effectors on the right, nodes between; wires are drawn with a
thickness and colour from the value they carry (warm for positive, cool for negative). Drag a
box to move it; drag from an output port (right edge) to an input port (left edge) to connect;
click a wire or a box to select it, Delete to remove it. The palette adds nodes; the selection
row edits a node's parameters (entries and sliders within the type's bounds) or a wire's scale
and offset. A transfer function's points are edited on a graph with a live dot at the current
input and output; a scope plots the selected node's first output over the last seconds.

The diagram opens fitted to the editor's area (every box in view, never above zoom 1; Home fits
it again), its text scaled with the zoom. A narrow editor (docked beside the world, or a small
window) gets a two-row toolbar: the node types in a "+ node" menu, short buttons with
tooltips, and the less used actions (fork, whom edits touch, choosing a file, fitting) in a
"More" menu; the menus lie in a see-through container above the toolbar, so an open list is
not cut off at the toolbar's edge.

Every edit is an :class:`~vehicles.commands.EditNetwork` command kept in an
:class:`~vehicles.commands.EditHistory` (Ctrl+Z undo, Ctrl+Shift+Z or Ctrl+Y redo); Ctrl+C and
Ctrl+V copy and paste nodes with the wires among them. Edits apply to the vehicle alone or to
every vehicle sharing its network, as the scope button shows.
"""

from __future__ import annotations

import json
import math
from collections import deque
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pygame
import pygame_gui
from pydantic import BaseModel
from pygame_gui.core import UIContainer
from pygame_gui.elements import (
    UIButton,
    UIDropDownMenu,
    UIHorizontalSlider,
    UIPanel,
    UITextEntryLine,
)
from pygame_gui.windows import UIFileDialog

from vehicles.autosave import data_folder, in_folder
from vehicles.commands import CommandError, EditNetwork, Fork, SetNetwork
from vehicles.commands.networks import Scope
from vehicles.errors import InputError
from vehicles.frontend.editor.diagram import (
    BOX_WIDTH,
    HEADER,
    PORT_RADIUS,
    PORT_SPACING,
    ROW_GAP,
    Box,
    diagram,
)
from vehicles.frontend.editor.transfer_graph import TransferGraph
from vehicles.frontend.widgets import (
    GAP,
    ROW_HEIGHT,
    Flow,
    Row,
    Status,
    dropdown,
    file_dialog,
    parse_number,
)
from vehicles.network.edits import (
    AddNode,
    Connect,
    Disconnect,
    Edit,
    EditError,
    MoveIcon,
    Paste,
    RemoveNode,
    SetParams,
    SetWire,
    Wiring,
    copy_nodes,
)
from vehicles.network.files import load_network, save_network
from vehicles.network.model import Connection, Network, Node, split_port
from vehicles.network.ports import PortMap
from vehicles.play.editing import Editing

if TYPE_CHECKING:
    from vehicles.world.world import World

SHADE = (12, 14, 20, 225)  # the overlay's background over the world
SHADE_TRANSLUCENT = (12, 14, 20, 110)  # ... when the player wants to see the world through it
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
FIT_MARGIN = (24.0, 20.0)  # pixels kept round a fitted diagram, across and down
MAX_FIT_ZOOM = 1.0  # a fitted diagram is never drawn larger than its editor units
MIN_ZOOM, MAX_ZOOM = 0.3, 3.0
MENU_LAYER = 7  # the toolbar's menus lie above the toolbar panel (layer 5) and its widgets
LABEL_FONT_SIZE = 18  # pixels at zoom 1: a box's label
PORT_FONT_SIZE = 15  # pixels at zoom 1: a port's name
MIN_FONT_SIZE = 10  # pixels: the diagram's text is never smaller
LABEL_INSET = 4.0  # editor units from a box's corner to its label
PORT_DOT = 4.0  # editor units: a port's dot's radius
MIN_PORT_DOT = 2.5  # pixels
HOVER_TEXT = (255, 240, 160)
HOVER_BACKGROUND = (20, 20, 28)  # behind a hover label, so it reads over the wires
HOVER_BORDER = (90, 95, 115)
HOVER_PAD = 4  # pixels around a hover label's text
PORT_TEXT = (160, 165, 185)
BOX_COLOURS = {"sensor": (40, 70, 90), "node": (55, 55, 75), "effector": (90, 60, 40)}
SELECTED = (255, 255, 255)
TEXT = (225, 228, 236)
WIRE_POSITIVE = np.array([255, 170, 60])
WIRE_NEGATIVE = np.array([90, 160, 255])
WIRE_IDLE = (110, 112, 125)
WIRE_PICK_PIXELS = 6.0  # how close a click must be to a wire
MAX_WIRE_WIDTH = 6  # pixels, for a strong signal
NETWORKS_FOLDER = "networks"  # in the user's data folder: where network files go
SCOPE_SECONDS = 5.0  # of history in the scope
SCOPE_SIZE = (260, 110)  # pixels, at most
GRAPH_SIZE = (300, 200)  # pixels, at most: the transfer graph
SELECTION_HEIGHT = 3 * ROW_HEIGHT + 4 * GAP  # pixels: a description row, two rows of fields
MAX_PARAM_FIELDS = 6  # parameters shown in the selection row
ARROW_PAN = {  # pixels the diagram scrolls per arrow key press
    pygame.K_LEFT: (-40, 0),
    pygame.K_RIGHT: (40, 0),
    pygame.K_UP: (0, -40),
    pygame.K_DOWN: (0, 40),
}


class NetworkEditor:
    """The overlay for one vehicle.

    Args:
        session: the player's session: its world, and the one edit history.
        vehicle: the vehicle whose network is edited.
        manager: the UI manager for the editor's widgets.
        rect: the screen rectangle the overlay covers.
        on_edit: called after every applied edit (the play screen autosaves).
        refusals: the level's rules: why a network would be refused for a vehicle (empty
            when allowed), asked before every edit is applied; None allows every network.
        view_mode: one of :data:`VIEW_MODES` (the play screen places a docked editor beside
            the world); the View button asks for the next (``wants_mode``).
    """

    def __init__(
        self,
        session: Editing,
        vehicle: str,
        manager: pygame_gui.UIManager,
        rect: pygame.Rect,
        on_edit: Callable[[], None],
        refusals: Callable[[str, Network], list[str]] | None = None,
        view_mode: str = "overlay",
    ) -> None:
        self.session = session
        self.vehicle = vehicle
        self.manager = manager
        self.rect = pygame.Rect(rect)
        self.on_edit = on_edit
        self.refusals = refusals
        # Under a level's rules the player wires the blueprint: every vehicle runs it.
        self.scope: Scope = "blueprint" if refusals is not None else "vehicle"
        self.zoom = 1.0
        self.pan = (-40.0, -20.0)  # editor units at the top-left of the drawing area
        self.selected: set[str] = set()
        self.selected_wire: int | None = None
        self.clipboard: Paste | None = None
        self.dragging: tuple[str, tuple[float, float], tuple[float, float]] | None = None
        self.wiring_from: tuple[Box, int] | None = None
        self.panning = False
        self.pointer = (0, 0)
        self.trace: deque[float] = deque(maxlen=int(SCOPE_SECONDS * 60))
        self.font = pygame.font.Font(None, LABEL_FONT_SIZE)  # hover labels, the scope
        self._fonts: dict[int, pygame.font.Font] = {}  # pixels: the diagram's, by zoom
        self.graph: TransferGraph | None = None
        self.widgets: list[Any] = []
        self.param_fields: dict[str, tuple[UITextEntryLine, UIHorizontalSlider | None]] = {}
        self.wants_close = False
        self.view_mode = view_mode
        self.wants_mode: str | None = None
        self.toolbar_height = 2 * ROW_HEIGHT + 3 * GAP  # pixels; more when the toolbar wraps
        self.file_dialog: UIFileDialog | None = None
        self.selection_panel: UIPanel | None = None
        self.graph_panning = False
        self._build_toolbar()
        self._build_selection()
        self.fit()

    # -- what is being edited --------------------------------------------------------------

    @property
    def world(self) -> World:
        return self.session.world

    def network(self) -> Network:
        return self.world.network_of(self.vehicle)

    def ports(self) -> PortMap:
        obj = self.world.by_name[self.vehicle]
        return PortMap(
            self.network(),
            [s.name for s in obj.sensors],
            [e.name for e in obj.effectors],
            self.world.registry,
            pairs=False,
        )

    def signals(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """This vehicle's output slots, node input slots and effector inputs, now."""
        return self.world.network_signals(self.vehicle)

    def refused(self, network: Network) -> str | None:
        """Why the level's rules refuse ``network`` for this vehicle, or None."""
        if self.refusals is None:
            return None
        reasons = self.refusals(self.vehicle, network)
        return "; ".join(reasons) if reasons else None

    def apply(self, edit: Edit) -> bool:
        if self.refusals is not None and not isinstance(edit, MoveIcon):
            obj = self.world.by_name[self.vehicle]
            wiring = Wiring(
                tuple(s.name for s in obj.sensors),
                tuple(e.name for e in obj.effectors),
                self.world.registry,
            )
            try:
                reason = self.refused(edit.apply(self.network(), wiring))
            except EditError as exc:
                reason = exc.reason
            if reason is not None:
                self.say(f"Refused: {reason}", refused=True)
                return False
        try:
            self.session.do(EditNetwork(self.vehicle, edit, self.scope))
        except CommandError as exc:
            self.say(f"Refused: {exc.reason}", refused=True)
            return False
        self.say("")
        self.on_edit()
        self._build_selection()
        return True

    # -- widgets ---------------------------------------------------------------------------

    def _build_toolbar(self) -> None:
        m = self.manager
        r = self.rect
        self.toolbar = UIPanel(
            pygame.Rect(r.x, r.y, r.width, self.toolbar_height), starting_height=5, manager=m
        )
        self.widgets.append(self.toolbar)
        self.palette: dict[UIButton, str] = {}
        self.locked_button: UIButton | None = None
        self.add_menu: UIDropDownMenu | None = None
        self.more_menu: UIDropDownMenu | None = None
        self.menus: UIContainer | None = None
        self.scope_button: UIButton | None = None
        self.fork: UIButton | None = None
        self.choose_button: UIButton | None = None
        lines = self._compact_tools() if r.width < COMPACT_WIDTH else self._full_tools()
        self.toolbar_height = lines * (ROW_HEIGHT + GAP) + GAP
        self.toolbar.set_dimensions((r.width, self.toolbar_height))
        area = self.area()
        # at the diagram's foot, growing up: a fitted diagram starts at the top, so the
        # messages (and the first-use tip) do not cover the first row of boxes
        self.message = Status(m, area.x + GAP, area.bottom - GAP, area.width - 2 * GAP, grow="up")
        self.widgets.append(self.message)

    def _full_tools(self) -> int:
        """The toolbar with a button for everything (a wide editor); the lines it takes."""
        m = self.manager
        row = Flow(m, self.toolbar, GAP, GAP, self.rect.width - 2 * GAP)
        allowed = self._allowed_types()  # only these have buttons; Others? says why
        for name in allowed:
            self.palette[row.button(f"+ {name}", 78, self._type_tip(name))] = name
        if len(allowed) < len(self.world.registry):
            self.locked_button = row.button(LOCKED, 78, LOCKED_TIP)
        row.new_line()
        self.view_button = row.button(VIEW_MODE_TEXT[self.view_mode], 130, VIEW_TIP)
        self.scope_button = row.button(SCOPE_TEXT[self.scope], 160, SCOPE_TIP)
        self.fork = row.button("Fork", 50, FORK_TIP)
        self.undo_button = row.button("Undo", 56, UNDO_TIP)
        self.redo_button = row.button("Redo", 56, REDO_TIP)
        self.path = row.entry(self._default_path(), 180)
        self.choose_button = row.button("...", 30, CHOOSE_TIP)
        self.save_button = row.button("Save", 50, SAVE_TIP)
        self.load_button = row.button("Load", 50, LOAD_TIP)
        self.close_button = row.button("Close", 56, CLOSE_TIP)
        return row.lines

    def _compact_tools(self) -> int:
        """The toolbar of a narrow (docked) editor in two rows: the node types in a menu, short
        buttons with tooltips, and the less used actions (fork, whom edits touch, choosing a
        file, fitting the diagram) in a "More" menu; the lines it takes."""
        m = self.manager
        width = self.rect.width - 2 * GAP
        row = Row(m, self.toolbar, GAP, GAP)
        fixed = 2 * COMPACT_BUTTON + CLOSE_BUTTON + VIEW_BUTTON + 4 * GAP
        self.add_menu = self._menu(row.rect(max(width - fixed, COMPACT_BUTTON)), ADD_NODE)
        self.undo_button = row.button("Undo", COMPACT_BUTTON, UNDO_TIP)
        self.redo_button = row.button("Redo", COMPACT_BUTTON, REDO_TIP)
        self.view_button = row.button(VIEW_MODE_SHORT[self.view_mode], VIEW_BUTTON, VIEW_TIP)
        self.close_button = row.button("X", CLOSE_BUTTON, CLOSE_TIP)
        row = Row(m, self.toolbar, GAP, 2 * GAP + ROW_HEIGHT)
        fixed = 2 * COMPACT_BUTTON + MORE_BUTTON + 3 * GAP
        self.path = row.entry(self._default_path(), max(width - fixed, COMPACT_BUTTON))
        self.save_button = row.button("Save", COMPACT_BUTTON, SAVE_TIP)
        self.load_button = row.button("Load", COMPACT_BUTTON, LOAD_TIP)
        self.more_menu = self._menu(row.rect(MORE_BUTTON), MORE)
        return 2

    def _menu(self, rect: pygame.Rect, title: str) -> UIDropDownMenu:
        """A menu of actions in the toolbar that shows its title (not the last pick); its
        list may open over the diagram."""
        options = self._menu_options(title)
        layer = self._menu_layer()
        menu = dropdown(options, title, rect, self.manager, self._menu_room(), layer)
        self.widgets.append(menu)
        return menu

    def _menu_layer(self) -> UIContainer:
        """The see-through container over the whole editor, above its toolbar, that holds
        the toolbar's menus: an open list is not cut off at the toolbar's edge."""
        if self.menus is None:
            inner = self.toolbar.get_container().get_rect()  # inside the panel's border
            where = pygame.Rect(inner.topleft, self.rect.size)
            self.menus = PassThrough(where, self.manager, starting_height=MENU_LAYER)
            self.widgets.append(self.menus)
        return self.menus

    def _menu_options(self, title: str) -> list[str]:
        """A menu's entries: its title first (pygame_gui lists the one shown; picking it does
        nothing), then the actions."""
        if title == ADD_NODE:  # the types the level allows, and why not the others
            allowed = self._allowed_types()
            locked = [LOCKED] if len(allowed) < len(self.world.registry) else []
            return [title, *allowed, *locked]
        return [title, FORK_OPTION, SCOPE_OPTION[self.scope], CHOOSE_OPTION, FIT_OPTION]

    def _menu_room(self) -> pygame.Rect:
        """Where a toolbar menu's list may open, in the menus' container's coordinates: down
        to the editor's bottom."""
        inner = self.toolbar.get_container().get_rect()
        return pygame.Rect(0, 0, self.rect.width, self.rect.bottom - inner.top)

    def _rebuild_menu(self, menu: UIDropDownMenu) -> UIDropDownMenu:
        """The same menu afresh (its title shown again, its options up to date)."""
        title = ADD_NODE if menu is self.add_menu else MORE
        rect = pygame.Rect(menu.relative_rect)
        menu.kill()
        self.widgets.remove(menu)
        return self._menu(rect, title)

    def _type_tip(self, name: str) -> str:
        refusal = self._type_refusal(name)
        description = self.world.registry[name].description
        return description + (f" (not allowed here: {refusal})" if refusal else "")

    def _default_path(self) -> str:
        return str(data_folder(NETWORKS_FOLDER) / f"{self.vehicle}.toml")

    def _build_selection(self) -> None:
        """The row that edits the selected node's parameters or wire's scale and offset."""
        for entry, slider in self.param_fields.values():
            entry.kill()
            if slider is not None:
                slider.kill()
        if self.selection_panel is not None:
            self.selection_panel.kill()
        r = self.rect
        m = self.manager
        self.selection_panel = UIPanel(
            pygame.Rect(r.x, r.bottom - SELECTION_HEIGHT, r.width, SELECTION_HEIGHT),
            starting_height=5,
            manager=m,
        )
        self.param_fields = {}
        self.apply_button = None
        row = Row(m, self.selection_panel, GAP, GAP)
        network = self.network()
        node = next((n for n in network.nodes if n.id in self.selected), None)
        if self.selected_wire is not None and self.selected_wire < len(network.connections):
            wire = network.connections[self.selected_wire]
            self.describe = row.label(f"wire {wire.source} -> {wire.target}", 360)
            for name, value in (("scale", wire.scale), ("offset", wire.offset)):
                row.label(name, 44)
                self.param_fields[name] = (row.entry(f"{value:g}", 70), None)
        elif node is not None and len(self.selected) == 1:
            node_type = self.world.registry[node.type]
            self.describe = row.label(
                f"{node.id} ({node.type}): {node_type.description}", r.width - 2 * GAP - 70
            )
            self.apply_button = row.button("Apply", 60, "Apply the values typed")
            params = node_type.parse(node.params).model_dump(mode="json")
            bounds = _bounds(node_type.Params)
            line = 1
            row = Row(m, self.selection_panel, GAP, GAP + line * (GAP + ROW_HEIGHT))
            for name, value in list(params.items())[:MAX_PARAM_FIELDS]:
                wide = isinstance(value, list)
                slider_wanted = name in bounds and isinstance(value, int | float)
                needed = 8 * len(name) + 8 + (150 if wide else 80) + (86 if slider_wanted else 0)
                if row.x + needed > r.width - GAP and line < 2:
                    line += 1
                    row = Row(m, self.selection_panel, GAP, GAP + line * (GAP + ROW_HEIGHT))
                row.label(name, 8 * len(name) + 8)
                entry = row.entry(_text(value), 150 if wide else 80)
                slider = None
                if slider_wanted:
                    low, high = bounds[name]
                    slider = UIHorizontalSlider(
                        row.rect(80), float(value), (low, high), m, container=self.selection_panel
                    )
                self.param_fields[name] = (entry, slider)
            return
        else:
            self.describe = row.label("Select a node or a wire to edit it", 360)
            return
        self.apply_button = row.button("Apply", 60, "Apply the values typed")

    def say(self, text: str, refused: bool = False, hold: float | None = None) -> None:
        """Tell the player what happened, across the top of the diagram (wrapped: it may be
        long, a path for example); ``hold``: seconds it stays (see :class:`Status`)."""
        self.message.say(text, refused, hold)

    def update(self, seconds: float) -> None:
        self.message.update(seconds)

    def close(self) -> None:
        for widget in self.widgets:
            widget.kill()
        if self.file_dialog is not None:
            self.file_dialog.kill()
        if self.selection_panel is not None:
            self.selection_panel.kill()
        if self.graph is not None:
            self.graph = None

    # -- drawing ---------------------------------------------------------------------------

    def area(self) -> pygame.Rect:
        """Where the diagram is drawn: the overlay between the toolbar and the selection row."""
        r = self.rect
        top = self.toolbar_height
        return pygame.Rect(r.x, r.y + top, r.width, r.height - top - SELECTION_HEIGHT)

    def fit(self) -> None:
        """Zoom and pan so every box of the diagram is in view (never larger than editor
        units: a small network stays at zoom 1, in the top-left corner)."""
        boxes = list(self._boxes().values())
        if not boxes:
            return
        left = min(b.x for b in boxes)
        top = min(b.y for b in boxes)
        right = max(b.x + BOX_WIDTH for b in boxes)
        bottom = max(b.y + b.height for b in boxes)
        a = self.area()
        room_x, room_y = a.width - 2 * FIT_MARGIN[0], a.height - 2 * FIT_MARGIN[1]
        wanted = min(MAX_FIT_ZOOM, room_x / (right - left), room_y / max(bottom - top, 1.0))
        self.zoom = float(np.clip(wanted, MIN_ZOOM, MAX_ZOOM))
        self.pan = (left - FIT_MARGIN[0] / self.zoom, top - FIT_MARGIN[1] / self.zoom)

    def to_screen(self, x: float, y: float) -> tuple[float, float]:
        a = self.area()
        return a.x + (x - self.pan[0]) * self.zoom, a.y + (y - self.pan[1]) * self.zoom

    def to_editor(self, pixel: tuple[float, float]) -> tuple[float, float]:
        a = self.area()
        return self.pan[0] + (pixel[0] - a.x) / self.zoom, self.pan[1] + (
            pixel[1] - a.y
        ) / self.zoom

    def draw(self, surface: pygame.Surface) -> None:
        shade = pygame.Surface(self.rect.size, pygame.SRCALPHA)
        shade.fill(SHADE_TRANSLUCENT if self.view_mode == "translucent" else SHADE)
        surface.blit(shade, self.rect.topleft)
        area = self.area()
        surface.set_clip(area)
        ports = self.ports()
        network = self.network()
        boxes = {b.name: b for b in diagram(ports, network)}
        outputs, inputs, effector_inputs = self.signals()
        self._draw_wires(surface, network, ports, boxes, outputs)
        for box in boxes.values():
            self._draw_box(surface, box)
        if self.wiring_from is not None:
            box, k = self.wiring_from
            pygame.draw.line(surface, SELECTED, self.to_screen(*box.output_at(k)), self.pointer, 2)
        self._draw_hover(surface, boxes, network, outputs, inputs, effector_inputs, ports)
        node = self._single_node()
        if node is not None:
            self._draw_scope(surface, node, ports, outputs)
            if node.type == "transfer":
                self._transfer_graph(node, ports, outputs, inputs).draw(surface)
            else:
                self.graph = None
        surface.set_clip(None)

    def _draw_box(self, surface: pygame.Surface, box: Box) -> None:
        x, y = self.to_screen(box.x, box.y)
        z = self.zoom
        rect = pygame.Rect(x, y, BOX_WIDTH * z, box.height * z)
        pygame.draw.rect(surface, BOX_COLOURS[box.kind], rect, border_radius=4)
        border = SELECTED if box.name in self.selected else (90, 95, 115)
        pygame.draw.rect(surface, border, rect, 1, border_radius=4)
        label = self._font(LABEL_FONT_SIZE).render(box.label, True, TEXT)
        surface.blit(label, (x + LABEL_INSET * z, y + LABEL_INSET * z))
        small = self._font(PORT_FONT_SIZE)
        radius = max(PORT_DOT * z, MIN_PORT_DOT)
        for k, name in enumerate(box.inputs):
            px, py = self.to_screen(*box.input_at(k))
            pygame.draw.circle(surface, TEXT, (px, py), radius)
            if name:
                text = small.render(name, True, PORT_TEXT)
                surface.blit(text, (px + radius + 3, py - text.get_height() / 2))
        for k, name in enumerate(box.outputs):
            px, py = self.to_screen(*box.output_at(k))
            pygame.draw.circle(surface, TEXT, (px, py), radius)
            if name:
                text = small.render(name, True, PORT_TEXT)
                surface.blit(text, (px - radius - 3 - text.get_width(), py - text.get_height() / 2))

    def _font(self, size: int) -> pygame.font.Font:
        """The diagram's font of ``size`` pixels at zoom 1, scaled with the zoom (so a label
        stays inside its box in a fitted diagram), never below :data:`MIN_FONT_SIZE`."""
        pixels = max(round(size * self.zoom), MIN_FONT_SIZE)
        if pixels not in self._fonts:
            self._fonts[pixels] = pygame.font.Font(None, pixels)
        return self._fonts[pixels]

    def _wire_ends(
        self, wire: Connection, boxes: dict[str, Box]
    ) -> tuple[tuple[float, float], tuple[float, float]] | None:
        (sn, sp), (tn, tp) = split_port(wire.source), split_port(wire.target)
        source, target = boxes.get(sn), boxes.get(tn)
        if source is None or target is None:
            return None
        try:
            k = source.outputs.index(sp or source.outputs[0])
            j = target.inputs.index(tp or target.inputs[0])
        except (ValueError, IndexError):
            return None
        return source.output_at(k), target.input_at(j)

    def _wire_value(self, wire: Connection, boxes: dict[str, Box], outputs: np.ndarray) -> float:
        (sn, sp) = split_port(wire.source)
        box = boxes.get(sn)
        if box is None or not box.outputs:
            return 0.0
        k = box.outputs.index(sp or box.outputs[0])
        return wire.scale * float(outputs[box.output_slots[k]]) + wire.offset

    def _draw_wires(
        self,
        surface: pygame.Surface,
        network: Network,
        ports: PortMap,
        boxes: dict[str, Box],
        outputs: np.ndarray,
    ) -> None:
        for i, wire in enumerate(network.connections):
            ends = self._wire_ends(wire, boxes)
            if ends is None:
                continue
            value = self._wire_value(wire, boxes, outputs)
            strength = min(abs(value), 1.0)
            base = WIRE_POSITIVE if value >= 0 else WIRE_NEGATIVE
            colour = tuple(int(c) for c in (np.array(WIRE_IDLE) * (1 - strength) + base * strength))
            width = 1 + round((MAX_WIRE_WIDTH - 1) * min(abs(value) / 2.0, 1.0))
            if i == self.selected_wire:
                colour, width = SELECTED, width + 2
            a, b = self.to_screen(*ends[0]), self.to_screen(*ends[1])
            pygame.draw.line(surface, colour, a, b, width)

    def _draw_hover(
        self,
        surface: pygame.Surface,
        boxes: dict[str, Box],
        network: Network,
        outputs: np.ndarray,
        inputs: np.ndarray,
        effector_inputs: np.ndarray,
        ports: PortMap,
    ) -> None:
        text = None
        hit = self._port_at(self.pointer, boxes)
        if hit is not None:
            box, side, k = hit
            if side == "out":
                text = f"{box.reference(box.outputs[k])} = {outputs[box.output_slots[k]]:.3f}"
            else:
                slot = box.input_slots[k]
                n = ports.node_input_count
                value = inputs[slot] if slot < n else effector_inputs[slot - n]
                text = f"{box.reference(box.inputs[k])} = {value:.3f}"
        else:
            wire = self._wire_at(self.pointer, network, boxes)
            if wire is not None:
                w = network.connections[wire]
                text = f"{w.source} -> {w.target}: {self._wire_value(w, boxes, outputs):.3f}"
        if text:
            label = self.font.render(text, True, HOVER_TEXT)
            where = pygame.Rect(self.pointer[0] + 14, self.pointer[1] + 10, *label.get_size())
            back = where.inflate(2 * HOVER_PAD, 2 * HOVER_PAD)
            pygame.draw.rect(surface, HOVER_BACKGROUND, back, border_radius=3)
            pygame.draw.rect(surface, HOVER_BORDER, back, 1, border_radius=3)
            surface.blit(label, where)

    def _single_node(self) -> Node | None:
        if len(self.selected) != 1:
            return None
        (name,) = self.selected
        return next((n for n in self.network().nodes if n.id == name), None)

    def _draw_scope(
        self, surface: pygame.Surface, node: Node, ports: PortMap, outputs: np.ndarray
    ) -> None:
        slots = next((s for s in ports.nodes if s.node_id == node.id), None)
        if slots is None or not slots.outputs:
            return
        self.trace.append(float(outputs[slots.output_start]))
        a = self.area()
        width, height = self._corner_size(SCOPE_SIZE)
        rect = pygame.Rect(a.x + GAP, a.bottom - height - GAP, width, height)
        pygame.draw.rect(surface, (25, 28, 38), rect)
        pygame.draw.rect(surface, (90, 95, 115), rect, 1)
        values = np.array(self.trace)
        low, high = min(values.min(), 0.0), max(values.max(), 1e-9)
        xs = rect.x + np.linspace(0, rect.width, len(values))
        ys = rect.bottom - (values - low) / (high - low) * rect.height
        if len(values) > 1:
            pygame.draw.lines(surface, (120, 220, 255), False, np.stack((xs, ys), 1).tolist(), 1)
        caption = f"{node.id}.{slots.outputs[0]}  {values[-1]:.3f}  (last {SCOPE_SECONDS:g} s)"
        surface.blit(self.font.render(caption, True, TEXT), (rect.x + 4, rect.y + 4))

    def _corner_size(self, size: tuple[int, int]) -> tuple[int, int]:
        """The scope's or the transfer graph's size (pixels) in the diagram's bottom corners:
        as wanted, but each within half the diagram's width and height, so the two stay
        side by side and the diagram above them."""
        a = self.area()
        return (
            min(size[0], (a.width - 3 * GAP) // 2),
            min(size[1], a.height // 2 - GAP),
        )

    def _transfer_graph(
        self, node: Node, ports: PortMap, outputs: np.ndarray, inputs: np.ndarray
    ) -> TransferGraph:
        slots = next(s for s in ports.nodes if s.node_id == node.id)
        a = self.area()
        width, height = self._corner_size(GRAPH_SIZE)
        rect = pygame.Rect(a.right - width - GAP, a.bottom - height - GAP, width, height)
        points = node.params.get("points", [[0, 0], [1, 1]])
        if self.graph is None or self.graph.node_id != node.id:
            self.graph = TransferGraph(node.id, rect, points)
        self.graph.rect = rect
        self.graph.show(points)
        self.graph.live = (float(inputs[slots.input_start]), float(outputs[slots.output_start]))
        return self.graph

    # -- picking ---------------------------------------------------------------------------

    def _boxes(self) -> dict[str, Box]:
        return {b.name: b for b in diagram(self.ports(), self.network())}

    def _port_at(
        self, pixel: tuple[float, float], boxes: dict[str, Box]
    ) -> tuple[Box, str, int] | None:
        for box in boxes.values():
            for k in range(len(box.outputs)):
                if (
                    math.dist(self.to_screen(*box.output_at(k)), pixel)
                    <= PORT_RADIUS * self.zoom + 2
                ):
                    return box, "out", k
            for k in range(len(box.inputs)):
                if (
                    math.dist(self.to_screen(*box.input_at(k)), pixel)
                    <= PORT_RADIUS * self.zoom + 2
                ):
                    return box, "in", k
        return None

    def _box_at(self, pixel: tuple[float, float], boxes: dict[str, Box]) -> Box | None:
        x, y = self.to_editor(pixel)
        for box in reversed(list(boxes.values())):
            if box.contains(x, y):
                return box
        return None

    def _wire_at(
        self, pixel: tuple[float, float], network: Network, boxes: dict[str, Box]
    ) -> int | None:
        best: int | None = None
        best_d = WIRE_PICK_PIXELS
        for i, wire in enumerate(network.connections):
            ends = self._wire_ends(wire, boxes)
            if ends is None:
                continue
            d = _segment_distance(pixel, self.to_screen(*ends[0]), self.to_screen(*ends[1]))
            if d < best_d:
                best, best_d = i, d
        return best

    # -- input -----------------------------------------------------------------------------

    def handle(self, event: pygame.event.Event) -> bool:
        """Use an event; True when it was the editor's."""
        if event.type == pygame_gui.UI_FILE_DIALOG_PATH_PICKED and (
            event.ui_element is self.file_dialog
        ):
            self.path.set_text(event.text)
            self.say(f"Save and Load use {event.text}")
            return True
        if event.type == pygame_gui.UI_BUTTON_PRESSED:
            return self._button(event.ui_element)
        if event.type == pygame_gui.UI_DROP_DOWN_MENU_CHANGED and event.ui_element in (
            self.add_menu,
            self.more_menu,
        ):
            self._menu_pick(event.ui_element, event.text)
            return True
        if event.type == pygame_gui.UI_TEXT_ENTRY_FINISHED and any(
            entry is event.ui_element for entry, _ in self.param_fields.values()
        ):
            self._apply_fields()  # Enter in a value field applies, as the Apply button does
            return True
        if event.type == pygame_gui.UI_HORIZONTAL_SLIDER_MOVED:
            for entry, slider in self.param_fields.values():
                if slider is event.ui_element:
                    entry.set_text(f"{event.value:g}")
                    return True
        if event.type == pygame.KEYDOWN:
            return self._key(event)
        if event.type == pygame.MOUSEMOTION:
            self.pointer = event.pos
            return self._motion(event)
        if event.type == pygame.MOUSEBUTTONDOWN and self.area().collidepoint(event.pos):
            return self._press(event)
        if event.type == pygame.MOUSEBUTTONUP:
            return self._release(event)
        if (
            event.type == pygame.MOUSEWHEEL
            and self.graph is not None
            and (self.graph.rect.collidepoint(pygame.mouse.get_pos()))
        ):
            self.graph.zoom(pygame.mouse.get_pos(), event.y)
            return True
        if event.type == pygame.MOUSEWHEEL and self.area().collidepoint(pygame.mouse.get_pos()):
            before = self.to_editor(pygame.mouse.get_pos())
            self.zoom = float(np.clip(self.zoom * 1.15**event.y, MIN_ZOOM, MAX_ZOOM))
            after = self.to_editor(pygame.mouse.get_pos())
            self.pan = (self.pan[0] + before[0] - after[0], self.pan[1] + before[1] - after[1])
            return True
        return self.area().collidepoint(getattr(event, "pos", (-1, -1)))

    def _button(self, element: object) -> bool:
        if element in self.palette:
            return self._add_node(self.palette[element])
        if element is self.locked_button and element is not None:
            self._say_allowed()
            return True
        if element is self.scope_button and self.scope_button is not None:
            self._switch_scope()
            self.scope_button.set_text(SCOPE_TEXT[self.scope])
            return True
        if element is self.fork:
            self._fork()
            return True
        if element is self.undo_button:
            self.undo()
            return True
        if element is self.redo_button:
            self.redo()
            return True
        if element is self.save_button:
            self._save()
            return True
        if element is self.choose_button:
            self._choose_file()
            return True
        if element is self.load_button:
            self._load()
            return True
        if element is self.apply_button and element is not None:
            self._apply_fields()
            return True
        if element is self.close_button:
            self.wants_close = True
            return True
        if element is self.view_button:
            following = VIEW_MODES[(VIEW_MODES.index(self.view_mode) + 1) % len(VIEW_MODES)]
            self.wants_mode = following
            return True
        return False

    def _menu_pick(self, menu: UIDropDownMenu, option: str) -> None:
        """An option picked from a compact toolbar's menu."""
        if menu is self.add_menu:
            self.add_menu = self._rebuild_menu(menu)
            if option in self.world.registry:
                self._add_node(option)
            elif option == LOCKED:
                self._say_allowed()
            return
        if option == FORK_OPTION:
            self._fork()
        elif option == SCOPE_OPTION[self.scope]:
            self._switch_scope()
            self.say(SCOPE_TEXT[self.scope])
        elif option == CHOOSE_OPTION:
            self._choose_file()
        elif option == FIT_OPTION:
            self.fit()
        self.more_menu = self._rebuild_menu(menu)

    def _say_allowed(self) -> None:
        allowed = ", ".join(self._allowed_types()) or "none"
        self.say(f"This level allows these node types only: {allowed}", refused=True)

    def _add_node(self, node_type: str) -> bool:
        """A new node of that type in the middle of the diagram's view, or below it when a
        box already stands there (so nodes added one after another do not hide each other)."""
        x, y = self.to_editor(self.area().center)
        x -= BOX_WIDTH / 2
        boxes = list(self._boxes().values())
        for _ in range(len(boxes)):
            covering = [
                b
                for b in boxes
                if abs(b.x - x) < BOX_WIDTH
                and b.y - (HEADER + PORT_SPACING) < y < b.y + b.height + ROW_GAP
            ]
            if not covering:
                break
            y = max(b.y + b.height for b in covering) + ROW_GAP
        return self.apply(AddNode(node_type, at=(x, y)))

    def _switch_scope(self) -> None:
        self.scope = "blueprint" if self.scope == "vehicle" else "vehicle"

    def _fork(self) -> None:
        try:
            self.session.do(Fork(self.vehicle))
        except CommandError as exc:
            self.say(f"Refused: {exc.reason}", refused=True)
            return
        self.on_edit()
        self.say("This vehicle now has a network of its own")

    def _choose_file(self) -> None:
        self.file_dialog = file_dialog(
            self.manager, self.manager.window_resolution, "A network file", self._path()
        )

    def _allowed_types(self) -> list[str]:
        """The node types the level's rules allow, in registry order."""
        return [n for n in self.world.registry if self._type_refusal(n) is None]

    def _type_refusal(self, node_type: str) -> str | None:
        """Why the level's rules refuse a node of this type, or None."""
        if self.refusals is None:
            return None
        probe = Network(nodes=(Node(id="__probe", type=node_type),))  # that node alone
        reasons = [r for r in self.refusals(self.vehicle, probe) if "node type" in r]
        return reasons[0] if reasons else None

    def undo(self) -> None:
        self._step_history(self.session.undo, "Undone", "undo")

    def redo(self) -> None:
        self._step_history(self.session.redo, "Redone", "redo")

    def _step_history(self, step: Callable[[], str | None], done: str, verb: str) -> None:
        try:
            what = step()
        except CommandError as exc:
            self.say(f"Refused: {exc.reason}", refused=True)
            return
        if what is None:
            self.say(f"Nothing to {verb}", refused=True)
            return
        self.say(f"{done}: {what}")
        self.on_edit()
        obj = self.world.by_name.get(self.vehicle)
        if obj is None or not obj.has_network:
            self.wants_close = True
            return
        self._build_selection()

    def _key(self, event: pygame.event.Event) -> bool:
        ctrl = event.mod & pygame.KMOD_CTRL
        shift = event.mod & pygame.KMOD_SHIFT
        if ctrl and event.key == pygame.K_z:
            self.redo() if shift else self.undo()
            return True
        if ctrl and event.key == pygame.K_y:
            self.redo()
            return True
        if ctrl and event.key == pygame.K_c and self.selected:
            self.copy()
            return True
        if ctrl and event.key == pygame.K_v and self.clipboard is not None:
            self.paste()
            return True
        if event.key == pygame.K_HOME:
            self.fit()
            return True
        if event.key in ARROW_PAN:
            dx, dy = ARROW_PAN[event.key]
            self.pan = (self.pan[0] + dx / self.zoom, self.pan[1] + dy / self.zoom)
            return True
        if event.key == pygame.K_DELETE:
            if self.selected_wire is not None:
                index, self.selected_wire = self.selected_wire, None
                self.apply(Disconnect(index))
            elif self.graph is not None and self.graph.selected is not None:
                self._graph_edit(self.graph.remove_selected())
            else:
                for name in sorted(self.selected):
                    if any(n.id == name for n in self.network().nodes):
                        self.apply(RemoveNode(name))
                self.selected = set()
                self._build_selection()
            return True
        return False

    def copy(self) -> None:
        """Copy the selected nodes (and the wires among them), each where it is drawn."""
        boxes = self._boxes()
        copied = copy_nodes(self.network(), sorted(self.selected))
        placed = tuple(
            n.model_copy(update={"at": (boxes[n.id].x, boxes[n.id].y)}) for n in copied.nodes
        )
        self.clipboard = Paste(placed, copied.connections)
        noun = "node" if len(placed) == 1 else "nodes"
        self.say(f"Copied {len(placed)} {noun} (Ctrl+V pastes at the pointer)")

    def paste(self) -> None:
        """Paste the copied nodes around the pointer (the diagram's middle when the pointer is
        elsewhere); the copies become the selection and no other box moves."""
        clip = self.clipboard
        if clip is None or not clip.nodes:
            return
        area = self.area()
        pointer = self.pointer if area.collidepoint(self.pointer) else area.center
        target = self.to_editor(pointer)
        corners = [n.at or (0.0, 0.0) for n in clip.nodes]
        left = min(x for x, _ in corners)
        top = min(y for _, y in corners)
        right = max(x for x, _ in corners) + BOX_WIDTH
        offset = (target[0] - (left + right) / 2, target[1] - top)
        before = {n.id for n in self.network().nodes}
        if self.apply(Paste(clip.nodes, clip.connections, offset)):
            self.selected = {n.id for n in self.network().nodes} - before
            self.selected_wire = None
            self._build_selection()
            count = len(self.selected)
            noun = "node" if count == 1 else "nodes"
            self.say(f"Pasted {count} {noun}: {', '.join(sorted(self.selected))}")

    def _press(self, event: pygame.event.Event) -> bool:
        if self.graph is not None and self.graph.rect.collidepoint(event.pos):
            if event.button == 2:
                self.graph_panning = True
            else:
                self._graph_edit(self.graph.press(event.pos, event.button))
            return True
        if event.button in (2, 3):
            self.panning = True
            return True
        if event.button != 1:
            return True
        boxes = self._boxes()
        hit = self._port_at(event.pos, boxes)
        if hit is not None and hit[1] == "out":
            self.wiring_from = (hit[0], hit[2])
            return True
        box = self._box_at(event.pos, boxes)
        if box is not None:
            if event.mod & pygame.KMOD_SHIFT if hasattr(event, "mod") else False:
                self.selected ^= {box.name}
            else:
                self.selected = {box.name}
            self.selected_wire = None
            self.dragging = (box.name, self.to_editor(event.pos), (box.x, box.y))
            self._build_selection()
            return True
        self.selected_wire = self._wire_at(event.pos, self.network(), boxes)
        self.selected = set()
        self._build_selection()
        return True

    def _motion(self, event: pygame.event.Event) -> bool:
        if self.graph is not None and self.graph_panning:
            self.graph.pan(*event.rel)
            return True
        if self.graph is not None and self.graph.dragging is not None:
            self.graph.drag(event.pos)
            return True
        if self.panning:
            self.pan = (
                self.pan[0] - event.rel[0] / self.zoom,
                self.pan[1] - event.rel[1] / self.zoom,
            )
            return True
        return self.dragging is not None or self.wiring_from is not None

    def _release(self, event: pygame.event.Event) -> bool:
        self.graph_panning = False
        if self.graph is not None and self.graph.dragging is not None:
            self._graph_edit(self.graph.release())
            return True
        self.panning = False
        if self.wiring_from is not None:
            source, k = self.wiring_from
            self.wiring_from = None
            hit = self._port_at(event.pos, self._boxes())
            if hit is None:
                box = self._box_at(event.pos, self._boxes())
                if box is not None and box.kind == "sensor":
                    self.say(
                        f"Refused: {box.name!r} is a sensor; sensors have no inputs", refused=True
                    )
                return True
            target, side, j = hit
            if side != "in":
                self.say(
                    f"Refused: {target.reference(target.outputs[j])} is an output;"
                    " wire an output to an input",
                    refused=True,
                )
                return True
            self.apply(
                Connect(source.reference(source.outputs[k]), target.reference(target.inputs[j]))
            )
            return True
        if self.dragging is not None:
            name, start, origin = self.dragging
            self.dragging = None
            end = self.to_editor(event.pos)
            if math.dist(start, end) > 2:
                at = (origin[0] + end[0] - start[0], origin[1] + end[1] - start[1])
                self.apply(MoveIcon(name, at))
            return True
        return False

    def _graph_edit(self, points: list[list[float]] | None) -> None:
        node = self._single_node()
        if points is not None and node is not None:
            self.apply(SetParams(node.id, {"points": points}))

    def _apply_fields(self) -> None:
        try:
            values = {}
            for name, (entry, _) in self.param_fields.items():
                values[name] = _typed(entry.get_text())
        except ValueError as exc:
            self.say(f"Refused: {exc}", refused=True)
            return
        if self.selected_wire is not None:
            scale, offset = values.get("scale"), values.get("offset")
            if not isinstance(scale, int | float) or not isinstance(offset, int | float):
                self.say("Refused: scale and offset are numbers", refused=True)
                return
            if self.apply(SetWire(self.selected_wire, scale, offset)):
                self.say(f"Wire set: scale {scale:g}, offset {offset:g}")
            return
        node = self._single_node()
        if node is not None:
            current = self.world.registry[node.type].parse(node.params)
            changed = {
                k: v
                for k, v in values.items()
                if _text(current.model_dump(mode="json").get(k)) != _text(v)
            }
            if not changed:
                self.say(f"Nothing changed: {node.id} already has these values")
            elif self.apply(SetParams(node.id, changed)):
                self.say(f"{node.id}: {', '.join(sorted(changed))} set")

    def _path(self) -> Path:
        """The network file named; a bare name is in the player's networks folder."""
        return in_folder(data_folder(NETWORKS_FOLDER), self.path.get_text())

    def _save(self) -> None:
        path = self._path()
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            save_network(self.network(), path)
        except OSError as exc:
            self.say(f"Refused: cannot save {path}: {exc.strerror}", refused=True)
            return
        self.path.set_text(str(path))
        self.say(f"Saved the network as {path}")

    def _load(self) -> None:
        path = self._path()
        obj = self.world.by_name[self.vehicle]
        try:
            network = load_network(
                path,
                [s.name for s in obj.sensors],
                [e.name for e in obj.effectors],
                self.world.registry,
            )
        except InputError as exc:
            self.say(f"Refused: {exc.first_line}", refused=True)
            return
        self._replace(network, self.scope)
        self.say(f"Loaded {path}")

    def _replace(self, network: Network, scope: Scope) -> None:
        """Put a whole network in place (a loaded file), as one undoable edit."""
        reason = self.refused(network)
        if reason is not None:
            self.say(f"Refused: {reason}", refused=True)
            return
        try:
            self.session.do(SetNetwork(self.vehicle, network, scope))
        except CommandError as exc:
            self.say(f"Refused: {exc.reason}", refused=True)
            return
        self.on_edit()
        self._build_selection()


class PassThrough(UIContainer):
    """A container that is never hovered itself, so the widgets and the diagram under it
    still get the pointer; only the elements it holds do."""

    def check_hover(self, time_delta: float, hovered_higher_element: bool) -> bool:
        return False


def _segment_distance(
    p: tuple[float, float], a: tuple[float, float], b: tuple[float, float]
) -> float:
    """Pixels from point ``p`` to the segment from ``a`` to ``b`` (screen pixels)."""
    ax, ay = a
    bx, by = b
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / length2))
    return math.hypot(p[0] - ax - t * dx, p[1] - ay - t * dy)


def _bounds(params_model: type[BaseModel]) -> dict[str, tuple[float, float]]:
    """Parameters with both a lower and an upper bound in their schema."""
    bounds: dict[str, tuple[float, float]] = {}
    for name, info in params_model.model_json_schema().get("properties", {}).items():
        low = info.get("minimum", info.get("exclusiveMinimum"))
        high = info.get("maximum", info.get("exclusiveMaximum"))
        if low is not None and high is not None:
            bounds[name] = (float(low), float(high))
    return bounds


def _text(value: Any) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(_text(v) for v in value) + "]"
    if isinstance(value, float):
        return f"{value:g}"
    if value is None:
        return ""
    return str(value)


def _typed(text: str) -> Any:
    """A parameter typed by the player: a number, true/false, a list in brackets, or text."""
    text = text.strip()
    if text.startswith("["):
        try:
            return json.loads(text)
        except json.JSONDecodeError:
            raise ValueError(f"{text!r} is not a list like [[0, 0], [1, 1]]") from None
    if text.lower() in ("true", "false"):
        return text.lower() == "true"
    try:
        number = parse_number(text)
    except ValueError:
        if not text:
            raise ValueError("a value is needed") from None
        return text
    return int(number) if float(number).is_integer() and "." not in text else number
