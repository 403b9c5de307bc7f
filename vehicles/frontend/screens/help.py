"""The help window: every keyboard and mouse shortcut of the screen it is opened on."""

from __future__ import annotations

import pygame
import pygame_gui
from pygame_gui.elements import UITextBox, UIWindow

SHORTCUTS = (
    ("Space", "run or stop the world"),
    (".", "one motion step"),
    ("R", "reset the level"),
    ("+ / -", "faster / slower (1/4x to 8x)"),
    ("T, S, E, G, L", "trails, sensor lines, effector lines, ranges, labels"),
    ("Home", "fit the world in the view"),
    ("Arrow keys", "pan"),
    ("Mouse wheel", "zoom around the pointer"),
    ("Right or middle drag", "pan"),
    ("Click", "make an object active"),
    ("Drag", "move a vehicle or prop, also while running"),
    ("Delete", "delete the active object (where editing is allowed)"),
    ("N or double-click", "open the active vehicle's network editor"),
    ("In the editor", "drag boxes; drag output to input to wire; Delete removes"),
    ("Ctrl+Z / Ctrl+Shift+Z", "undo / redo any change, Reset included (also Ctrl+Y)"),
    ("Ctrl+C / Ctrl+V", "copy / paste nodes with their inner wires"),
    ("M or Mute", "in the editor: mute the selected node or wire (held at 0), or unmute it"),
    ("Ghost button", "paused, a change being made shows where everything would go (2, 5, 10 s)"),
    ("Click a trail, paused", "why that vehicle did what it did there (the replay player)"),
    ("Ctrl+S", "save the world as a level (where editing is allowed)"),
    ("F5", "keep this run's replay now (see Replays on the title screen)"),
    ("B", "a puzzle's briefing, goal, rules and hint again"),
    ("On a briefing card", "Space starts (or goes on with) the run, N opens the editor"),
    ("On a result card", "R retries with your network"),
    ("Editor's View button", "cover the world, see it through, or dock beside it"),
    ("F1 or ?", "this help"),
    ("Esc", "close the topmost: this help, a question, the editor; else back to levels"),
)
#: The replay screen's: watching, not changing.
REPLAY_SHORTCUTS = (
    ("Space", "play or pause the replay"),
    (".", "one motion step"),
    ("+ / -", "faster / slower"),
    ("Scrub bar", "click or drag to jump to a moment"),
    ("Home", "fit the world in the view"),
    ("Mouse wheel", "zoom around the pointer"),
    ("N", "show the active vehicle's network (read-only)"),
    ("Scrub, a vehicle active", "the Why panel: why it did what it did in that step"),
    ("Click its trail", "the Why panel for the step it was there"),
    ("Take over", "play on from the moment shown, as a new run you can change"),
    ("F1", "this help"),
    ("Esc", "close this help or the Why panel; otherwise back"),
)
HELP_SIZE = (500, 560)  # pixels


def help_window(
    manager: pygame_gui.UIManager,
    size: tuple[int, int],
    shortcuts: tuple[tuple[str, str], ...] = SHORTCUTS,
) -> UIWindow:
    w, h = HELP_SIZE
    rect = pygame.Rect((size[0] - w) // 2, (size[1] - h) // 2, w, h)
    window = UIWindow(rect, manager, "Keyboard and mouse")
    rows = "".join(f"<b>{key}</b>: {what}<br>" for key, what in shortcuts)
    UITextBox(rows, pygame.Rect(0, 0, w - 32, h - 70), manager, container=window)
    return window


def toggle_help(
    current: UIWindow | None,
    manager: pygame_gui.UIManager,
    size: tuple[int, int],
    shortcuts: tuple[tuple[str, str], ...] = SHORTCUTS,
) -> UIWindow | None:
    """Close the help window if it is open, else open it (listing ``shortcuts``); returns the
    one open now, if any."""
    if current is not None and current.alive():
        current.kill()
        return None
    return help_window(manager, size, shortcuts)
