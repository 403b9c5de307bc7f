"""Driving the game with real pygame events, headless."""

import pygame

from vehicles.frontend.app import App

FRAME = 1 / 60


UI_ROUNDS = 4  # frames at most for the events the UI posts in answer to events it posted


def frame(app: App, *events: pygame.event.Event, seconds: float = FRAME) -> None:
    """One frame with the given events, then frames for the events the UI posts in reply
    (a button press, then a dialog's answer to it)."""
    app.frame(seconds, list(events))
    for _ in range(UI_ROUNDS):
        posted = pygame.event.get()
        if not posted:
            break
        app.frame(0.0, posted)


def key(app: App, code: int, unicode: str = "", mod: int = 0) -> None:
    frame(
        app,
        pygame.event.Event(pygame.KEYDOWN, key=code, mod=mod, unicode=unicode, scancode=0),
        pygame.event.Event(pygame.KEYUP, key=code, mod=mod, unicode=unicode, scancode=0),
    )


def click(app: App, pos, button: int = 1) -> None:
    pos = (int(pos[0]), int(pos[1]))
    pygame.mouse.set_pos(pos)
    frame(app, pygame.event.Event(pygame.MOUSEMOTION, pos=pos, rel=(0, 0), buttons=(0, 0, 0)))
    frame(
        app,
        pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=pos, button=button),
        pygame.event.Event(pygame.MOUSEBUTTONUP, pos=pos, button=button),
    )


def press(app: App, element) -> None:
    """Click a pygame_gui widget in the middle."""
    click(app, element.rect.center)


def drag(app: App, start, end, button: int = 1, steps: int = 5) -> None:
    start = (int(start[0]), int(start[1]))
    frame(app, pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=start, button=button))
    last = start
    for k in range(1, steps + 1):
        p = (
            int(start[0] + (end[0] - start[0]) * k / steps),
            int(start[1] + (end[1] - start[1]) * k / steps),
        )
        held = (1, 0, 0) if button == 1 else (0, 0, 1)
        frame(
            app,
            pygame.event.Event(
                pygame.MOUSEMOTION, pos=p, rel=(p[0] - last[0], p[1] - last[1]), buttons=held
            ),
        )
        last = p
    frame(app, pygame.event.Event(pygame.MOUSEBUTTONUP, pos=last, button=button))


def type_into(app: App, entry, text: str) -> None:
    """Replace a text entry's contents and press Enter in it, as a player would."""
    press(app, entry)
    entry.set_text(text)
    key(app, pygame.K_RETURN, "\r")
