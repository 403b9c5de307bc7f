"""The network editor overlay: the active vehicle's network, rewired while the world runs.

Sensors stand on the left, effectors on the right, nodes between; wires are drawn with a
thickness and colour from the value they carry. Drag a box to move it, drag from an output
port to an input port to connect; click a wire, a node, a sensor or an effector to edit it in
the panel below the diagram (Delete removes what is selected; Mute or M mutes a node or a
wire, or lets it through again); hover a port to read what it is and carries. A transfer
function's points are edited on a graph; a scope plots the selected node's first output. What
is typed and not applied yet, or a point being dragged, is the editor's pending change
(:meth:`NetworkEditor.pending`: the play screen draws its ghost).

The editor puts together its parts, each with one job: the toolbar
(:mod:`~vehicles.frontend.editor.toolbar`), the view and what the pointer is over
(:mod:`~vehicles.frontend.editor.geometry`), the selection and its drags
(:mod:`~vehicles.frontend.editor.selection`), drawing (:mod:`~vehicles.frontend.editor.drawing`),
the panel's fields (:mod:`~vehicles.frontend.editor.fields`,
:mod:`~vehicles.play.params`, :mod:`~vehicles.frontend.editor.parts`), the
clipboard and network files. Every edit is a command in the session's one history (Ctrl+Z
undo, Ctrl+Shift+Z or Ctrl+Y redo); edits apply to the vehicle alone or to every vehicle
sharing its network, as the scope button shows.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
import pygame
import pygame_gui

from vehicles.commands import Command, CommandError, EditNetwork, Fork, SetNetwork
from vehicles.commands.networks import Scope
from vehicles.frontend.editor.clipboard import copied, nodes_noun, pasted_at
from vehicles.frontend.editor.describe import Parts
from vehicles.frontend.editor.diagram import BOX_WIDTH, Box, diagram, free_place
from vehicles.frontend.editor.drawing import Painter, ScopePlot, placed_graph
from vehicles.frontend.editor.editing import NOTHING_SELECTED, SelectionPanel, Target
from vehicles.frontend.editor.fields import FieldsPanel
from vehicles.frontend.editor.files import FileTarget, NetworkFiles, default_path
from vehicles.frontend.editor.geometry import DiagramView
from vehicles.frontend.editor.hover import hover_text
from vehicles.frontend.editor.muting import NOTHING_TO_MUTE, heard, mute_said, mute_toggle
from vehicles.frontend.editor.parts import Part
from vehicles.frontend.editor.selection import Diagram, Selection
from vehicles.frontend.editor.toolbar import VIEW_MODES, NodeTypes, Toolbar, ToolbarActions
from vehicles.frontend.editor.transfer_graph import TransferGraph
from vehicles.frontend.widgets import GAP, Status, say_again, saying
from vehicles.level.schema import EffectorSpec, LevelSpec, SensorSpec
from vehicles.network.edits import (
    AddNode,
    Disconnect,
    Edit,
    EditError,
    MoveIcon,
    Paste,
    RemoveNode,
    SetParams,
    Wiring,
)
from vehicles.network.model import Network
from vehicles.network.ports import PortMap
from vehicles.play.editing import Editing

if TYPE_CHECKING:
    from vehicles.world.world import World

HOVER_FONT_SIZE = 18  # pixels: hover labels and the scope's caption
GRAPH_PAN_BUTTON = 2  # the middle button pans the transfer graph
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
            when allowed), asked before every edit is applied; None allows every network
            (and every change of a sensor or effector; else the level's constraints decide).
        view_mode: one of :data:`VIEW_MODES` (the play screen places a docked editor beside
            the world); the View button asks for the next (``wants_mode``).
    """

    def __init__(
        self,
        session: Editing,
        vehicle: str,
        manager: pygame_gui.UIManager,
        rect: pygame.Rect,
        on_edit: Callable[[], object],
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
        self.view_mode = view_mode
        self.wants_close = False
        self.wants_mode: str | None = None
        self.clipboard: Paste | None = None
        self.graph: TransferGraph | None = None
        self.graph_panning = False
        self.hovered: str | None = None  # what the port or wire under the pointer says
        self.view = DiagramView(self.area)
        self.selection = Selection(
            self.view,
            Diagram(self._boxes, self.network, self.apply, self.refuse, self._show_selection),
        )
        self.toolbar = self._toolbar()
        self.files = NetworkFiles(manager, self.toolbar.path, self._file_target())
        r = self.rect
        self.fields = FieldsPanel(manager, r.x, r.bottom, r.width, self._apply_fields, self.mute)
        self.panel = SelectionPanel(self.fields, self.selection, self._target())
        self.fields.show(NOTHING_SELECTED, [], None)
        area = self.area()
        # at the diagram's foot, growing up: a fitted diagram starts at the top, so the
        # messages (and the first-use tip) do not cover the first row of boxes
        foot, width = area.bottom - GAP, area.width - 2 * GAP
        self.message = Status(manager, area.x + GAP, foot, width, grow="up")
        font = pygame.font.Font(None, HOVER_FONT_SIZE)
        self.painter = Painter(self.view, font)
        self.plot = ScopePlot()
        self._plotted = session.world  # the run the scope's trace is of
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

    def _rule_refusal(self, edit: Edit) -> str | None:
        """Why the level's rules refuse ``edit`` of this network (None: allowed, or no
        rules)."""
        if self.refusals is None or isinstance(edit, MoveIcon):
            return None
        obj = self.world.by_name[self.vehicle]
        wiring = Wiring(
            tuple(s.name for s in obj.sensors),
            tuple(e.name for e in obj.effectors),
            self.world.registry,
        )
        try:
            return self.refused(edit.apply(self.network(), wiring))
        except EditError as exc:
            return exc.reason

    def apply(self, edit: Edit) -> bool:
        """Apply one edit to the network, unless the level's rules refuse it."""
        reason = self._rule_refusal(edit)
        if reason is not None:
            self.refuse(reason)
            return False
        before = self._in_view()
        try:
            self.session.do(EditNetwork(self.vehicle, edit, self.scope))
        except CommandError as exc:
            self.refuse(exc.reason)
            return False
        self.say("")
        self.on_edit()
        self._show_selection()
        if not isinstance(edit, MoveIcon):
            self._keep_in_view(before)
        return True

    def _replace(self, network: Network, scope: Scope) -> None:
        """Put a whole network in place (a loaded file), as one undoable edit."""
        reason = self.refused(network)
        if reason is not None:
            self.refuse(reason)
            return
        before = self._in_view()
        try:
            self.session.do(SetNetwork(self.vehicle, network, scope))
        except CommandError as exc:
            self.refuse(exc.reason)
            return
        self.on_edit()
        self._show_selection()
        self._keep_in_view(before)

    # -- the panel below the diagram -------------------------------------------------------

    def _show_selection(self) -> None:
        """The panel for what is selected, the messages kept above it."""
        self.panel.show()
        foot = self.area().bottom - GAP
        if self.message.y != foot:
            self.message.y = foot
            say_again(self.message, saying(self.message))

    def _target(self) -> Target:
        def parts() -> list[Part]:
            obj = self.world.by_name[self.vehicle]  # the world now (a Reset makes another)
            specs = (*obj.sensors, *obj.effectors)
            return [p for p in specs if isinstance(p, SensorSpec | EffectorSpec)]

        def rules() -> LevelSpec | None:
            return self.world.level if self.refusals is not None else None

        return Target(
            network=self.network,
            registry=self.world.registry,
            parts=parts,
            blueprint=self.world.by_name[self.vehicle].blueprint or "",
            rules=rules,
            apply=self.apply,
            do=self.session.do,
            say=self.say,
            refuse=self.refuse,
            edited=self._part_edited,
        )

    def _apply_fields(self) -> None:
        self.panel.apply()

    def mute(self) -> None:
        """Mute the selected node or wire, or let it through again (the Mute button, M)."""
        edit = mute_toggle(self.network(), self.selection.single_node(), self.selection.wire)
        if edit is None:
            self.say(NOTHING_TO_MUTE, refused=True)
        elif self.apply(edit):
            self.say(mute_said(edit, self.network()))

    def pending(self) -> list[Command] | None:
        """The change being made here and not applied yet, as commands: a transfer-function
        point being dragged, or values typed (or slid) in the panel; None when there is none,
        what is typed does not read, or the level's rules refuse it."""
        node = self.selection.single_node()
        graph = self.graph
        typed: Edit | list[Command] | None
        if graph is not None and graph.dragging is not None and node is not None:
            typed = SetParams(node.id, {"points": [list(p) for p in graph.points]})
        else:
            typed = self.panel.typed()
        if typed is None or isinstance(typed, list):
            return typed
        if self._rule_refusal(typed) is not None:
            return None
        return [EditNetwork(self.vehicle, typed, self.scope)]

    def _part_edited(self) -> None:
        self.on_edit()
        self._show_selection()

    # -- the toolbar's actions -------------------------------------------------------------

    def _toolbar(self) -> Toolbar:
        refusals = self.refusals
        vehicle = self.vehicle

        def refused(network: Network) -> list[str]:
            return refusals(vehicle, network) if refusals is not None else []

        types = NodeTypes.of(self.world.registry, refused if refusals is not None else None)
        actions = ToolbarActions(
            add_node=self._add_node,
            say_allowed=self._say_allowed,
            switch_scope=self._switch_scope,
            say=self.say,
            fork=self._fork,
            undo=self.undo,
            redo=self.redo,
            save=lambda: self.files.save(),
            load=lambda: self.files.load(),
            choose_file=lambda: self.files.choose(),
            fit=self.fit,
            close=self._close,
            next_view=self._next_view,
        )
        path = default_path(self.vehicle)
        return Toolbar(self.manager, self.rect, self.view_mode, self.scope, types, path, actions)

    def _file_target(self) -> FileTarget:
        obj = self.world.by_name[self.vehicle]
        return FileTarget(
            network=self.network,
            sensors=[s.name for s in obj.sensors],
            effectors=[e.name for e in obj.effectors],
            registry=self.world.registry,
            replace=lambda network: self._replace(network, self.scope),
            say=self.say,
            refuse=self.refuse,
        )

    def _close(self) -> None:
        self.wants_close = True

    def _next_view(self) -> None:
        self.wants_mode = VIEW_MODES[(VIEW_MODES.index(self.view_mode) + 1) % len(VIEW_MODES)]

    def _switch_scope(self) -> Scope:
        self.scope = "blueprint" if self.scope == "vehicle" else "vehicle"
        return self.scope

    def _add_node(self, node_type: str) -> None:
        """A new node of that type in the middle of the diagram's view (below the boxes that
        stand there)."""
        x, y = self.view.to_editor(self.area().center)
        self.apply(AddNode(node_type, at=free_place(self._boxes().values(), x - BOX_WIDTH / 2, y)))

    def _fork(self) -> None:
        try:
            self.session.do(Fork(self.vehicle))
        except CommandError as exc:
            self.refuse(exc.reason)
            return
        self.on_edit()
        self.say("This vehicle now has a network of its own")

    def _say_allowed(self) -> None:
        allowed = ", ".join(self.toolbar.types.allowed) or "none"
        self.say(f"This level allows these node types only: {allowed}", refused=True)

    # -- history, clipboard, keys ----------------------------------------------------------

    def undo(self) -> None:
        self._step_history(self.session.undo, "Undone", "undo")

    def redo(self) -> None:
        self._step_history(self.session.redo, "Redone", "redo")

    def _step_history(self, step: Callable[[], str | None], done: str, verb: str) -> None:
        before = self._in_view()
        try:
            what = step()
        except CommandError as exc:
            self.refuse(exc.reason)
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
        self._show_selection()
        self._keep_in_view(before)

    def copy(self) -> None:
        """Copy the selected nodes (and the wires among them), each where it is drawn."""
        self.clipboard = copied(self.network(), self.selection.names, self._boxes())
        count = nodes_noun(len(self.clipboard.nodes))
        self.say(f"Copied {count} (Ctrl+V pastes at the pointer)")

    def paste(self) -> None:
        """Paste the copied nodes around the pointer (the diagram's middle when the pointer is
        elsewhere); the copies become the selection and no other box moves."""
        clip = self.clipboard
        if clip is None or not clip.nodes:
            return
        area = self.area()
        pointer = self.selection.pointer
        target = self.view.to_editor(pointer if area.collidepoint(pointer) else area.center)
        before = {n.id for n in self.network().nodes}
        if self.apply(pasted_at(clip, target)):
            self.selection.choose({n.id for n in self.network().nodes} - before)
            names = sorted(self.selection.names)
            self.say(f"Pasted {nodes_noun(len(names))}: {', '.join(names)}")

    def _delete(self) -> None:
        """Remove the selected wire, transfer-graph point, or nodes."""
        if self.selection.wire is not None:
            index, self.selection.wire = self.selection.wire, None
            self.apply(Disconnect(index))
        elif self.graph is not None and self.graph.selected is not None:
            self._graph_edit(self.graph.remove_selected())
        else:
            nodes = {n.id for n in self.network().nodes}
            for name in sorted(self.selection.names & nodes):
                self.apply(RemoveNode(name))
            self.selection.choose()

    def _key(self, event: pygame.event.Event) -> bool:
        ctrl = event.mod & pygame.KMOD_CTRL
        if ctrl and event.key == pygame.K_z:
            self.redo() if event.mod & pygame.KMOD_SHIFT else self.undo()
        elif ctrl and event.key == pygame.K_y:
            self.redo()
        elif ctrl and event.key == pygame.K_c and self.selection.names:
            self.copy()
        elif ctrl and event.key == pygame.K_v and self.clipboard is not None:
            self.paste()
        elif event.key == pygame.K_HOME:
            self.fit()
        elif event.key in ARROW_PAN:
            self.view.scroll(*ARROW_PAN[event.key])
        elif event.key == pygame.K_DELETE:
            self._delete()
        elif event.key == pygame.K_m and not ctrl:
            self.mute()
        else:
            return False
        return True

    # -- the public face: messages, layout, closing ----------------------------------------

    def say(self, text: str, refused: bool = False, hold: float | None = None) -> None:
        """Tell the player what happened, at the diagram's foot (wrapped: it may be long, a
        path for example); ``hold``: seconds it stays (see :class:`Status`)."""
        self.message.say(text, refused, hold)

    def refuse(self, reason: str) -> None:
        """Tell the player why something was refused."""
        self.say(f"Refused: {reason}", refused=True)

    def update(self, seconds: float) -> None:
        self.message.update(seconds)

    def close(self) -> None:
        self.toolbar.kill()
        self.fields.kill()
        self.message.kill()
        self.files.kill()
        self.graph = None

    def area(self) -> pygame.Rect:
        """Where the diagram is drawn: the overlay between the toolbar and the panel."""
        r = self.rect
        top, bottom = self.toolbar.height, self.fields.height
        return pygame.Rect(r.x, r.y + top, r.width, r.height - top - bottom)

    def fit(self) -> None:
        """Zoom and pan so every box of the diagram is in view (Home)."""
        self.view.fit(self._boxes().values())

    def to_screen(self, x: float, y: float) -> tuple[float, float]:
        return self.view.to_screen(x, y)

    def to_editor(self, pixel: tuple[float, float]) -> tuple[float, float]:
        return self.view.to_editor(pixel)

    def _boxes(self) -> dict[str, Box]:
        return {b.name: b for b in diagram(self.ports(), self.network())}

    def _in_view(self) -> tuple[set[str], set[str]]:
        """The boxes wholly in view now, and every box."""
        boxes = self._boxes()
        return {n for n, box in boxes.items() if self.view.shows(box)}, set(boxes)

    def _keep_in_view(self, before: tuple[set[str], set[str]]) -> None:
        """After an edit: fit the diagram again when a box that was in view, or a new one, is
        out of view now (its column moved when a node was added or wires changed)."""
        shown, known = before
        for name, box in self._boxes().items():
            if (name in shown or name not in known) and not self.view.shows(box):
                self.fit()
                return

    # -- drawing ---------------------------------------------------------------------------

    def draw(self, surface: pygame.Surface) -> None:
        self.painter.shade(surface, self.rect, self.view_mode == "translucent")
        area = self.area()
        surface.set_clip(area)
        ports = self.ports()
        network = self.network()
        boxes = {b.name: b for b in diagram(ports, network)}
        outputs, inputs, effector_inputs = self.signals()
        outputs = heard(outputs, ports, network)  # a muted node's at 0
        self.painter.wires(surface, network, boxes, outputs, self.selection.wire)
        self.painter.boxes(surface, boxes.values(), self.selection.names)
        if self.selection.wiring_from is not None:
            box, k = self.selection.wiring_from
            self.painter.wiring(surface, box, k, self.selection.pointer)
        pointer, obj = self.selection.pointer, self.world.by_name[self.vehicle]
        values = (outputs, inputs, effector_inputs)
        parts = Parts(obj.sensors, obj.effectors)
        over = self.area().collidepoint(pointer)
        self.hovered = (
            hover_text(self.view, pointer, boxes, network, ports, values, parts) if over else None
        )
        if self.hovered:
            self.painter.hover(surface, self.selection.pointer, self.hovered)
        node = self.selection.single_node()
        slots = next((s for s in ports.nodes if node is not None and s.node_id == node.id), None)
        if slots is not None:
            if self.session.world is not self._plotted:  # Reset, Retry: a new run
                self.plot.clear()
                self._plotted = self.session.world
            self.plot.draw_node(surface, self.painter.font, area, slots, outputs)
        if node is not None and slots is not None and node.type == "transfer":
            signals = (outputs, inputs)
            self.graph = placed_graph(self.graph, node, slots, signals, area)
            self.graph.draw(surface)
        else:
            self.graph = None
        surface.set_clip(None)

    def _graph_edit(self, points: list[list[float]] | None) -> None:
        node = self.selection.single_node()
        if points is not None and node is not None:
            self.apply(SetParams(node.id, {"points": points}))

    # -- input -----------------------------------------------------------------------------

    def handle(self, event: pygame.event.Event) -> bool:
        """Use an event; True when it was the editor's."""
        if self.files.handle(event) or self.toolbar.handle(event) or self.fields.handle(event):
            return True
        if event.type == pygame.KEYDOWN:
            return self._key(event)
        if event.type == pygame.MOUSEMOTION:
            return self._motion(event)
        if event.type == pygame.MOUSEBUTTONDOWN and self.area().collidepoint(event.pos):
            return self._press(event)
        if event.type == pygame.MOUSEBUTTONUP:
            return self._release(event)
        if event.type == pygame.MOUSEWHEEL:
            return self._wheel(event)
        return self.area().collidepoint(getattr(event, "pos", (-1, -1)))

    def _press(self, event: pygame.event.Event) -> bool:
        if self.graph is not None and self.graph.rect.collidepoint(event.pos):
            if event.button == GRAPH_PAN_BUTTON:
                self.graph_panning = True
            else:
                self._graph_edit(self.graph.press(event.pos, event.button))
            return True
        shift = bool(getattr(event, "mod", 0) & pygame.KMOD_SHIFT)
        return self.selection.press(event.pos, event.button, shift)

    def _motion(self, event: pygame.event.Event) -> bool:
        self.selection.pointer = event.pos
        if self.graph is not None and self.graph_panning:
            self.graph.pan(*event.rel)
            return True
        if self.graph is not None and self.graph.dragging is not None:
            self.graph.drag(event.pos)
            return True
        return self.selection.motion(event.pos, event.rel)

    def _release(self, event: pygame.event.Event) -> bool:
        self.graph_panning = False
        if self.graph is not None and self.graph.dragging is not None:
            self._graph_edit(self.graph.release())
            return True
        return self.selection.release(event.pos)

    def _wheel(self, event: pygame.event.Event) -> bool:
        """The wheel over an open menu list is the list's; over the transfer graph it zooms
        the graph; over the diagram, the diagram."""
        pointer = pygame.mouse.get_pos()
        if self.toolbar.over_open_list(pointer):
            return True
        if self.graph is not None and self.graph.rect.collidepoint(pointer):
            self.graph.zoom(pointer, event.y)
            return True
        if self.area().collidepoint(pointer):
            self.view.zoom_at(pointer, event.y)
            return True
        return False
