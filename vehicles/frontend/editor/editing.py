"""What the panel below the diagram shows for the selection, and what its Apply does.

A wire shows its scale and offset (Apply sets both); a node its parameters (Apply sets those
that changed); a sensor or an effector its kind and fields (Apply changes it for every vehicle
of the blueprint, where the level's rules allow); nothing selected, a hint. A node or a wire
is muted or unmuted with the panel's Mute button. What is typed and not applied yet is a
pending change (:meth:`SelectionPanel.typed`: the ghost of the future shows it). The panel
acts through the callbacks it is given.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

from vehicles.commands import Command, CommandError
from vehicles.frontend.editor.fields import FieldsPanel
from vehicles.frontend.editor.parts import Part, PartError, describe_part, part_commands
from vehicles.frontend.editor.selection import Selection
from vehicles.level.schema import LevelSpec
from vehicles.network.edits import Edit, SetParams, SetWire
from vehicles.network.model import Network, Node
from vehicles.network.registry import NodeType
from vehicles.play.params import changes, node_fields, part_fields, wire_fields
from vehicles.play.values import Value

APPLY_TIP = "Apply the values typed (Enter in a field does too)"
NOTHING_SELECTED = "Select a node, a wire, a sensor or an effector to edit it"
MUTED = " (muted: held at 0)"


@dataclass(frozen=True)
class Target:
    """What the panel edits and how it acts.

    Attributes:
        network: the network now.
        registry: the node types.
        parts: the vehicle's sensors and effectors now.
        blueprint: the vehicle's blueprint (a part's change is for all of its vehicles).
        rules: the level whose rules a part's change must keep, or None.
        apply: apply a network edit (True when applied).
        do: apply a command (raises CommandError when refused).
        say: tell the player what happened.
        refuse: tell the player why something was refused.
        edited: a part was changed (the play screen autosaves; the panel shows it again).
    """

    network: Callable[[], Network]
    registry: Mapping[str, NodeType]
    parts: Callable[[], Sequence[Part]]
    blueprint: str
    rules: Callable[[], LevelSpec | None]
    apply: Callable[[Edit], bool]
    do: Callable[[Command], None]
    say: Callable[[str], None]
    refuse: Callable[[str], None]
    edited: Callable[[], None]


class SelectionPanel:
    """Shows the selection in the fields panel and applies what is typed there.

    Args:
        fields: the panel's widgets.
        selection: what is selected.
        target: what is edited and how.
    """

    def __init__(self, fields: FieldsPanel, selection: Selection, target: Target) -> None:
        self.fields = fields
        self.selection = selection
        self.target = target

    def part(self) -> Part | None:
        """The one selected sensor or effector, or None."""
        name = self.selection.single()
        return next((p for p in self.target.parts() if p.name == name), None)

    def shown(self) -> tuple[int | None, Node | None, Part | None]:
        """What the panel is about, the first of: a wire of the network (its index), one node,
        one sensor or effector; the other two None (all three when nothing is selected)."""
        wire = self.selection.wire
        if wire is not None and wire < len(self.target.network().connections):
            return wire, None, None
        node = self.selection.single_node()
        if node is not None:
            return None, node, None
        return None, None, self.part()

    def show(self) -> None:
        """The panel for what is selected: a wire, a node, a sensor or effector, or nothing."""
        t = self.target
        wire, node, part = self.shown()
        if wire is not None:
            w = t.network().connections[wire]
            described = f"wire {w.source} -> {w.target}" + (MUTED if w.muted else "")
            self.fields.show(described, wire_fields(w), APPLY_TIP, w.muted)
        elif node is not None:
            kind = t.registry[node.type]
            described = f"{node.id} ({node.type}): {kind.description}"
            described += MUTED if node.muted else ""
            self.fields.show(described, node_fields(kind, node.params), APPLY_TIP, node.muted)
        elif part is not None:
            described = describe_part(part, t.blueprint, t.rules())
            self.fields.show(described, part_fields(part), APPLY_TIP)
        else:
            self.fields.show(NOTHING_SELECTED, [], None)

    def typed(self) -> Edit | list[Command] | None:
        """The change typed (or slid) in the panel and not applied yet: a network edit (a
        wire's or a node's), or a part's commands; None when nothing differs from what is
        shown, a text does not read, or the part's change is refused."""
        try:
            changed = changes(self.fields.fields, self.fields.texts())
        except ValueError:
            return None
        if not changed:
            return None
        t = self.target
        wire, node, part = self.shown()
        if wire is not None:
            w = t.network().connections[wire]
            return SetWire(wire, changed.get("scale", w.scale), changed.get("offset", w.offset))
        if node is not None:
            return SetParams(node.id, changed)
        if part is None:
            return None
        try:
            return part_commands(t.blueprint, part, changed, t.rules())
        except PartError:
            return None

    def apply(self) -> None:
        """Apply the values typed in the panel to what it shows."""
        t = self.target
        try:
            changed = changes(self.fields.fields, self.fields.texts())
        except ValueError as exc:
            t.refuse(str(exc))
            return
        wire, node, part = self.shown()
        if wire is not None:
            w = t.network().connections[wire]
            scale, offset = changed.get("scale", w.scale), changed.get("offset", w.offset)
            if t.apply(SetWire(wire, scale, offset)):
                t.say(f"Wire set: scale {scale:g}, offset {offset:g}")
        elif node is not None:
            if not changed:
                t.say(f"Nothing changed: {node.id} already has these values")
            elif t.apply(SetParams(node.id, changed)):
                t.say(f"{node.id}: {', '.join(sorted(changed))} set")
        elif part is not None:
            self._apply_part(part, changed)

    def _apply_part(self, part: Part, changed: dict[str, Value]) -> None:
        """Change a sensor or effector, for every vehicle of the blueprint."""
        t = self.target
        if not changed:
            t.say(f"Nothing changed: {part.name} already has these values")
            return
        try:
            commands = part_commands(t.blueprint, part, changed, t.rules())
        except PartError as exc:
            t.refuse(str(exc))
            return
        for done, command in enumerate(commands):
            try:
                t.do(command)
            except CommandError as exc:
                if done:
                    t.edited()
                t.refuse(exc.reason)
                return
        t.edited()
        t.say(f"{part.name}: {', '.join(sorted(changed))} set for every {t.blueprint}")
