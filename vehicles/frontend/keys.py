"""The play screen's keyboard, as data: every shortcut, ``(key, modifiers)`` to an action.

The play screen does an action by its name (:meth:`~vehicles.frontend.screens.play.
PlayScreen.act`), the same names its control panel's buttons use, so a key and its button
always do the same. ``toggle:OPTION`` switches a display option; ``pan:DIRECTION`` pans the
view by :data:`PAN_PIXELS`. Keys never fire while a text field has focus (the app holds them).
"""

from __future__ import annotations

import pygame
import pygame_gui

PLAIN, CTRL, CTRL_SHIFT = "", "ctrl", "ctrl+shift"
PAN_PIXELS = 40  # per arrow key press
PAN_STEPS = {  # pixels the view moves, per direction
    "left": (PAN_PIXELS, 0),
    "right": (-PAN_PIXELS, 0),
    "up": (0, PAN_PIXELS),
    "down": (0, -PAN_PIXELS),
}

PLAY_KEYS: dict[tuple[int, str], str] = {
    (pygame.K_SPACE, PLAIN): "run",
    (pygame.K_PERIOD, PLAIN): "step",
    (pygame.K_r, PLAIN): "reset",
    (pygame.K_PLUS, PLAIN): "faster",
    (pygame.K_EQUALS, PLAIN): "faster",
    (pygame.K_KP_PLUS, PLAIN): "faster",
    (pygame.K_MINUS, PLAIN): "slower",
    (pygame.K_KP_MINUS, PLAIN): "slower",
    (pygame.K_HOME, PLAIN): "fit",
    (pygame.K_F5, PLAIN): "keep_replay",
    (pygame.K_F1, PLAIN): "help",
    (pygame.K_n, PLAIN): "editor",
    (pygame.K_b, PLAIN): "briefing",
    (pygame.K_DELETE, PLAIN): "delete",
    (pygame.K_ESCAPE, PLAIN): "escape",
    (pygame.K_t, PLAIN): "toggle:trails",
    (pygame.K_s, PLAIN): "toggle:sensor_lines",
    (pygame.K_e, PLAIN): "toggle:effector_lines",
    (pygame.K_g, PLAIN): "toggle:ranges",
    (pygame.K_l, PLAIN): "toggle:labels",
    (pygame.K_LEFT, PLAIN): "pan:left",
    (pygame.K_RIGHT, PLAIN): "pan:right",
    (pygame.K_UP, PLAIN): "pan:up",
    (pygame.K_DOWN, PLAIN): "pan:down",
    (pygame.K_z, CTRL): "undo",
    (pygame.K_z, CTRL_SHIFT): "redo",
    (pygame.K_y, CTRL): "redo",
    (pygame.K_y, CTRL_SHIFT): "redo",
    (pygame.K_s, CTRL): "save",
}
#: Events that start something new: the play screen clears older messages.
NEW_ACTIONS = {
    pygame.KEYDOWN,
    pygame.MOUSEBUTTONDOWN,
    pygame_gui.UI_BUTTON_PRESSED,
    pygame_gui.UI_TEXT_ENTRY_FINISHED,
    pygame_gui.UI_DROP_DOWN_MENU_CHANGED,
    pygame_gui.UI_CHECK_BOX_CHECKED,
    pygame_gui.UI_CHECK_BOX_UNCHECKED,
}
#: Keys that close the help (as does "?"); other keys wait while it is open.
HELP_KEYS = (pygame.K_ESCAPE, pygame.K_F1)


def play_action(event: pygame.event.Event) -> str | None:
    """The action of a key press on the play screen, or None. ``?`` is the help; no key has
    a Ctrl form but those listed (Ctrl+T is not T)."""
    mods = event.mod
    if mods & pygame.KMOD_CTRL:
        chord = CTRL_SHIFT if mods & pygame.KMOD_SHIFT else CTRL
    else:
        if event.unicode == "?":
            return "help"
        chord = PLAIN
    return PLAY_KEYS.get((event.key, chord))
