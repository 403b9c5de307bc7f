"""The Why panel: one vehicle in one motion step, in words, and a line from each of its sensors
to what it saw.

It shows a :class:`~vehicles.explain.why.Why` (:func:`vehicles.explain.at_step.why_at`): every
sensor's reading and what it saw (the object, its distance in world units and its bearing in
degrees from the sensor's axis, counter-clockwise), every node's outputs (and the inputs they
came from), every wire's value (``source x scale + offset``), every effector's value and the
force (world frame) and torque it gave. The text wraps to the panel and scrolls when it is
longer than the panel (a pygame_gui text box); a close button stands at its top right.
"""

from __future__ import annotations

import html
import math

import numpy as np
import pygame
import pygame_gui
from pygame_gui.elements import UIButton, UILabel, UIPanel, UITextBox

from vehicles.explain.why import NodeWhy, SensorWhy, Why, WireWhy
from vehicles.frontend.view import WorldView
from vehicles.frontend.widgets import GAP, ROW_HEIGHT
from vehicles.sensing.sight import Sighting
from vehicles.world.frames import body_to_world

CLOSE_WIDTH = 30  # pixels: the close button
PANEL_LAYER = 4  # the panel's starting height, under a network editor's toolbar (5)
MAX_SEEN = 6  # objects an average-mode sensor's line lists at most
HEAD = "#f0c040"  # the headings' colour
DIM = "#9aa0b4"  # the second line of an entry, a muted part
INDENT = "\xa0" * 4  # an entry's second line (a no-break space: the text box keeps it)
SIGHT_COLOUR = (120, 220, 255)  # a line from a sensor to the point it reports
SIGHT_SEEN = (70, 130, 160)  # ... to each object an average-mode sensor saw
SIGHT_DOT = 3  # pixels: the point seen
TITLE_THEME = "#info_line"  # left-aligned text on no background (assets/theme.json)


def number(value: float) -> str:
    """A value in three significant figures."""
    return f"{value:.3g}"


def why_html(why: Why) -> str:
    """The panel's text (pygame_gui's HTML): a heading and a section per kind of part."""
    e = html.escape
    out = [
        f"<b>{e(why.object)}</b> in step {why.step} ({why.time:.2f} s), "
        f"heading {why.heading:.1f}\N{DEGREE SIGN}"
    ]
    out.append(_heading("Sensors", "reading; what it saw: distance, bearing"))
    out += [line for name, s in why.sensors.items() for line in _sensor(name, s)]
    out.append(_heading("Nodes", "outputs, from inputs"))
    out += [line for name, n in why.nodes.items() for line in _node(name, n)]
    out.append(_heading("Wires", "source x scale + offset"))
    out += [_wire(name, w) for name, w in why.wires.items()]
    out.append(_heading("Effectors", "value; force, world frame; torque"))
    for name, eff in why.effectors.items():
        out.append(
            f"{e(name)} = {number(eff.value)} <font color={DIM}>(input {number(eff.input)})</font>"
        )
        if eff.kind == "motor":
            fx, fy = eff.force_world
            out.append(f"{INDENT}force {number(fx)}, {number(fy)}; torque {number(eff.torque)}")
    return "<br>".join(out)


def _heading(title: str, what: str) -> str:
    return f"<br><font color={HEAD}><b>{title}</b></font> <font color={DIM}>({what})</font>"


def _sighting(s: Sighting) -> str:
    return f"{html.escape(s.name)} {number(s.distance)} u, {s.bearing:.0f}\N{DEGREE SIGN}"


def _sensor(name: str, s: SensorWhy) -> list[str]:
    first = f"{html.escape(name)} = {number(s.value)} <font color={DIM}>({s.kind})</font>"
    if s.reported is not None:
        saw = f"saw {_sighting(s.reported)}"
    elif s.seen:
        more = len(s.seen) - MAX_SEEN
        listed = "; ".join(_sighting(x) for x in s.seen[:MAX_SEEN])
        saw = f"average of {listed}" + (f"; and {more} more" if more > 0 else "")
    else:
        saw = "saw nothing"
    return [first, f"{INDENT}{saw}"]


def _ports(values: dict[str, float]) -> str:
    return ", ".join(f"{html.escape(p)} {number(v)}" for p, v in values.items())


def _node(name: str, n: NodeWhy) -> list[str]:
    outputs = _ports(n.outputs) or "no outputs"
    muted = f" <font color={DIM}>muted (its law gives {_ports(n.computed)})</font>"
    first = f"{html.escape(name)} <font color={DIM}>({n.type})</font>: {outputs}"
    inputs = _ports(n.inputs)
    lines = [first + (muted if n.muted else "")]
    if inputs:
        lines.append(f"{INDENT}<font color={DIM}>from {inputs}</font>")
    return lines


def _wire(name: str, w: WireWhy) -> str:
    """A wire's line: its value, and the sum that made it unless that is its source's value
    as it is (scale 1, offset 0)."""
    ends = html.escape(name)
    if w.muted:
        return f"{ends}: 0 <font color={DIM}>(muted)</font>"
    held = f" <font color={DIM}>(source muted)</font>" if w.held else ""
    plain = (w.scale, w.offset) == (1.0, 0.0) and not w.held
    sum_ = f" <font color={DIM}>= {number(w.source_value)} x {w.scale:g} + {w.offset:g}</font>"
    return f"{ends}: {number(w.value)}{'' if plain else sum_}{held}"


class WhyPanel:
    """The panel, when shown: the Why of one vehicle in one step.

    Args:
        manager: the UI manager.
    """

    def __init__(self, manager: pygame_gui.UIManager) -> None:
        self.manager = manager
        self.why: Why | None = None  #: what it shows
        self.wanted: str | None = None  #: the vehicle it is to show (at the step shown)
        self.rect = pygame.Rect(0, 0, 0, 0)
        self.panel: UIPanel | None = None
        self.text: UITextBox | None = None
        self.close_button: UIButton | None = None

    @property
    def shown(self) -> bool:
        """Whether the panel is on the screen."""
        return self.panel is not None

    def place(self, rect: pygame.Rect) -> None:
        """Where the panel stands (pixels); shown there again when it is shown."""
        self.rect = pygame.Rect(rect)
        if self.why is not None:
            self.show(self.why)

    def show(self, why: Why) -> None:
        """Show ``why`` (the panel built afresh; scrolled as it was when it showed the same
        vehicle, else at the top)."""
        same = self.why is not None and self.why.object == why.object
        bar = self.text.scroll_bar if self.text is not None else None
        scrolled = bar.start_percentage if same and bar is not None else 0.0
        self.kill()
        self.why, self.wanted = why, why.object
        m, r = self.manager, self.rect
        self.panel = UIPanel(r, starting_height=PANEL_LAYER, manager=m)
        inner = self.panel.get_container().get_rect()
        width, height = inner.width - 2 * GAP, inner.height - 3 * GAP - ROW_HEIGHT
        self.close_button = UIButton(
            pygame.Rect(width + GAP - CLOSE_WIDTH, GAP, CLOSE_WIDTH, ROW_HEIGHT),
            "x",
            m,
            container=self.panel,
            tool_tip_text="Close the Why panel (Esc)",
        )
        title = pygame.Rect(GAP, GAP, width - CLOSE_WIDTH - GAP, ROW_HEIGHT)
        UILabel(title, "Why", m, container=self.panel, object_id=TITLE_THEME)
        place = pygame.Rect(GAP, 2 * GAP + ROW_HEIGHT, width, max(height, ROW_HEIGHT))
        self.text = UITextBox(why_html(why), place, m, container=self.panel)
        if scrolled and self.text.scroll_bar is not None:
            self.text.scroll_bar.set_scroll_from_start_percentage(scrolled)

    def handle(self, event: pygame.event.Event) -> bool:
        """The close button; True when the event was the panel's."""
        pressed = event.type == pygame_gui.UI_BUTTON_PRESSED
        if pressed and self.close_button is not None and event.ui_element is self.close_button:
            self.close()
            return True
        return False

    def close(self) -> None:
        """Close the panel; it shows nothing until shown again."""
        self.kill()
        self.why = self.wanted = None

    def kill(self) -> None:
        """Take the widgets down (what it shows is kept: :meth:`place` shows it again)."""
        if self.panel is not None:
            self.panel.kill()
        self.panel = self.text = self.close_button = None

    def widgets(self) -> list[pygame_gui.core.UIElement]:
        """The panel's widgets inside it (the text box, the close button)."""
        return [w for w in (self.text, self.close_button) if w is not None]


def draw_sight(surface: pygame.Surface, view: WorldView, why: Why) -> None:
    """A line from each sensor of ``why``'s vehicle (where its eye is drawn) to the point it
    reported (a nearest-mode sensor), or to every object it saw (an average-mode one), with a
    dot there; inside the view's viewport."""
    world = view.world
    obj = world.by_name.get(why.object)
    if obj is None or not obj.moves or not obj.sensors:
        return
    now = world.readout()
    i = obj.body_index
    local = np.array([s.position for s in obj.sensors], dtype=np.float64)
    eyes, _ = body_to_world(now.position, now.angle, np.full(len(local), i), local)
    centre = now.position[i]
    eyes = centre + (eyes - centre) * float(view.glyph_scale()[i])  # as the glyph is drawn
    camera = view.camera
    surface.set_clip(pygame.Rect(camera.viewport))
    for spec, eye in zip(obj.sensors, eyes, strict=True):
        sensed = why.sensors.get(spec.name)
        if sensed is None:
            continue
        reported = [sensed.reported] if sensed.reported is not None else []
        seen = [] if reported else list(sensed.seen)
        start = camera.point_to_screen((float(eye[0]), float(eye[1])))
        for colour, targets in ((SIGHT_SEEN, seen), (SIGHT_COLOUR, reported)):
            for target in targets:
                if not all(math.isfinite(c) for c in target.point):
                    continue
                end = camera.point_to_screen(target.point)
                pygame.draw.line(surface, colour, start, end, 1)
                pygame.draw.circle(surface, colour, end, SIGHT_DOT)
    surface.set_clip(None)
