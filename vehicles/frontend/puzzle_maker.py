"""The sandbox's puzzle maker: set a goal region, a time limit, a parts budget and the node
types allowed, and save the world as a level that plays like a shipped one.

Before it saves, the maker audits the puzzle on a thread of its own (a short search of random
networks within its rules, :mod:`vehicles.audit.background`), says how many solve it and the
simplest found, and warns when random wiring solves it often; then it writes the file.

A window over the play screen. What it writes is the level format's own ``[goal]`` and
``[constraints]`` tables (:class:`~vehicles.level.schema.GoalSpec`,
:class:`~vehicles.level.schema.ConstraintSpec`) with a title and briefing, validated by the
level loader before anything is written; the saved file opens as a puzzle (briefing, rules,
result card and progress). The world's own level is not changed: the puzzle is made at save.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pygame
import pygame_gui
from pygame_gui.elements import UICheckBox, UIWindow

from vehicles.audit.background import BackgroundAudit, maker_verdict
from vehicles.errors import InputError
from vehicles.frontend.widgets import (
    GAP,
    ROW_HEIGHT,
    Row,
    Status,
    chosen_option,
    dropdown,
    over_open_list,
)
from vehicles.level.io import level_from_data, save_level
from vehicles.level.schema import LevelSpec

if TYPE_CHECKING:
    from vehicles.frontend.screens.play import PlayScreen

MAKER_SIZE = (620, 510)  # pixels
LABEL_WIDTH = 130  # pixels
FIELD_WIDTH = 440  # pixels
TYPE_COLUMNS = 4  # checkboxes of node types per line
TYPE_WIDTH = 130  # pixels per node type's checkbox and name
DEFAULT_TIME_LIMIT = "30"  # seconds
DEFAULT_PUZZLE = "my-puzzle.toml"
NO_REGION = "(place one first)"


def puzzle_level(
    level: LevelSpec,
    title: str,
    briefing: str,
    region: str,
    time_limit: float,
    parts: int | None,
    blueprint: str | None,
    node_types: list[str],
    source: str,
    empty_start: bool = True,
) -> LevelSpec:
    """The world's level as a puzzle: its objects as they are, with the goal and the rules.

    Args:
        level: the world's level (the start state).
        title: the puzzle's name.
        briefing: what the briefing card says.
        region: the goal region's name.
        time_limit: seconds.
        parts: the parts budget (None: no budget).
        blueprint: the blueprint the player wires (its vehicles must reach the region).
        node_types: the node types the player may add.
        source: the file it will be written to (for messages).
        empty_start: the player starts from an empty network (else from the blueprint's).

    Raises:
        InputError: naming ``source`` and what in the puzzle is wrong (the level loader's
            own checks: a region that is not there, a starting network over the budget...).
    """
    data: dict[str, Any] = level.model_dump(mode="json", by_alias=True, exclude_none=True)
    data["name"] = title.strip() or data.get("name") or Path(source).stem
    data["briefing"] = briefing.strip()
    goal: dict[str, Any] = {"region": region, "time_limit": time_limit}
    if blueprint is not None:
        goal["blueprint"] = blueprint
    data["goal"] = goal
    constraints: dict[str, Any] = {"node_types": node_types}
    if blueprint is not None:
        constraints["blueprint"] = blueprint
    if parts is not None:
        constraints["parts"] = parts
    data["constraints"] = constraints
    if empty_start and blueprint is not None:
        data["blueprints"][blueprint]["network"] = {}
    data["editable"] = False
    return level_from_data(data, source)


@dataclass(frozen=True)
class PuzzleDraft:
    """What the player typed and chose in the maker, kept while it is closed (to place a
    goal region, say) and put back when it opens again."""

    title: str
    briefing: str
    blueprint: str
    time_limit: str
    parts: str
    empty: bool
    types: frozenset[str]
    path: str


class PuzzleMaker:
    """The puzzle maker's window for a sandbox play screen.

    Args:
        screen: the play screen (its world, its level path, ``app.open_level``).
        draft: what the player had typed before it was closed, if anything.
    """

    def __init__(self, screen: PlayScreen, draft: PuzzleDraft | None = None) -> None:
        self.screen = screen
        m = screen.app.manager
        w, h = MAKER_SIZE
        size = screen.app.window.get_size()
        rect = pygame.Rect((size[0] - w) // 2, (size[1] - h) // 2, w, h)
        self.window = UIWindow(rect, m, "Make a puzzle of this world")
        level = screen.world.level
        regions = [r.name for r in level.regions] or [NO_REGION]
        blueprints = sorted(level.blueprints) or ["(none)"]
        # the blueprint of the world's vehicles, the first placed, else the first by name
        placed = [v.blueprint for v in level.vehicles if v.blueprint in level.blueprints]
        wired = placed[0] if placed else blueprints[0]
        if draft is not None and draft.blueprint in blueprints:
            wired = draft.blueprint
        room = pygame.Rect((0, 0), (w, h))  # the window's inside, roughly: menus open in it
        y = GAP

        def line() -> Row:
            nonlocal y
            row = Row(m, self.window, GAP, y)
            y += ROW_HEIGHT + GAP
            return row

        row = line()
        row.label("Title", LABEL_WIDTH)
        self.title = row.entry(level.name or "My puzzle", FIELD_WIDTH)
        row = line()
        row.label("Briefing", LABEL_WIDTH)
        self.briefing = row.entry(level.briefing or "Wire the vehicle to reach the goal.", 440)
        row = line()
        row.label("Goal region", LABEL_WIDTH)
        self.region = dropdown(regions, regions[-1], row.rect(200), m, room, self.window)
        self.place = row.button("Place a goal", 120, "Click in the world to place a goal region")
        row = line()
        row.label("Wired blueprint", LABEL_WIDTH)
        self.blueprint = dropdown(blueprints, wired, row.rect(200), m, room, self.window)
        row = line()
        row.label("Time limit (s)", LABEL_WIDTH)
        self.time_limit = row.entry(DEFAULT_TIME_LIMIT, 80)
        row.label("Parts budget", 100)
        self.parts = row.entry("", 80)
        row.label("(blank: none)", 100)
        row = line()
        row.x += LABEL_WIDTH + GAP
        self.empty = UICheckBox(
            row.rect(18),
            "Empty start",
            m,
            container=self.window,
            initial_state=True,
            tool_tip_text="The player starts from an empty network (else from this one)",
        )
        row = line()
        row.label("Node types allowed:", LABEL_WIDTH + 60)
        self.types: dict[str, UICheckBox] = {}
        for k, name in enumerate(screen.world.registry):
            if k % TYPE_COLUMNS == 0:
                row = line()
            box = UICheckBox(row.rect(18), name, m, container=self.window, initial_state=True)
            row.x += TYPE_WIDTH - 18
            self.types[name] = box
        row = line()
        row.label("File", LABEL_WIDTH)
        self.path = row.entry(str(screen.play.level_path(DEFAULT_PUZZLE)), FIELD_WIDTH)
        row = line()
        self.save = row.button("Save puzzle", 120, "Save the world as a puzzle level")
        self.play = row.button("Save and play", 130, "Save it, then play it as a player would")
        self.close_button = row.button("Close", 80)
        self.message = Status(m, GAP, y, w - 4 * GAP, container=self.window)
        self.menus = [self.region, self.blueprint]
        self.audit: BackgroundAudit | None = None  # the audit before a save, while it runs
        self._pending: tuple[Path, LevelSpec] = (Path(), level)
        self._then_play = False
        self._shown_progress = (-1, 0)
        if draft is not None:
            self._restore(draft)

    def draft(self) -> PuzzleDraft:
        """What the player has typed and chosen."""
        return PuzzleDraft(
            title=self.title.get_text(),
            briefing=self.briefing.get_text(),
            blueprint=chosen_option(self.blueprint),
            time_limit=self.time_limit.get_text(),
            parts=self.parts.get_text(),
            empty=self.empty.is_checked,
            types=frozenset(name for name, box in self.types.items() if box.is_checked),
            path=self.path.get_text(),
        )

    def _restore(self, draft: PuzzleDraft) -> None:
        """Put back what was typed (the goal region stays the newest one placed, the wired
        blueprint was chosen when the menu was made)."""
        for entry, text in (
            (self.title, draft.title),
            (self.briefing, draft.briefing),
            (self.time_limit, draft.time_limit),
            (self.parts, draft.parts),
            (self.path, draft.path),
        ):
            entry.set_text(text)
        self.empty.set_state(draft.empty)
        for name, box in self.types.items():
            box.set_state(name in draft.types)

    def alive(self) -> bool:
        return self.window.alive()

    def kill(self) -> None:
        for menu in self.menus:
            menu.kill()
        self.message.kill()
        self.window.kill()

    def update(self, seconds: float) -> None:
        self.message.update(seconds)
        audit = self.audit
        if audit is None:
            return
        if not audit.done:
            if audit.progress != self._shown_progress:
                self._shown_progress = done, total = audit.progress
                self.message.say(f"Auditing the puzzle: {done} of {total} networks tried...")
            return
        self.audit = None
        path = self._write(self._pending)
        if path is None:
            return
        if audit.report is not None:
            said, often = maker_verdict(audit.report)
            self.message.say(f"Saved the puzzle as {path}. {said}", refused=often)
        else:
            self.message.say(f"Saved the puzzle as {path} (not audited: {audit.error})")
        if self._then_play:
            self.screen.app.open_level(path)

    def handle(self, event: pygame.event.Event) -> bool:
        """The maker's buttons; returns whether it used the event (the wheel over its open
        menu lists too: it is theirs, never the world's)."""
        menus = [self.region, self.blueprint]
        if event.type == pygame.MOUSEWHEEL and over_open_list(menus, pygame.mouse.get_pos()):
            return True
        if event.type != pygame_gui.UI_BUTTON_PRESSED:
            return False
        if event.ui_element is self.save:
            self.save_puzzle()
        elif event.ui_element is self.play:
            self.save_puzzle(then_play=True)
        elif event.ui_element is self.place:
            self.screen.builder.start_placing("region")
            self.screen.close_maker()  # what was typed is kept for when it opens again
        elif event.ui_element is self.close_button:
            self.kill()
        else:
            return False
        return True

    def save_puzzle(self, then_play: bool = False) -> bool:
        """Audit the puzzle, then write it (and play it); whether it was started (else the
        maker says why it was refused)."""
        made = self._puzzle()
        if made is None:
            return False
        path, level = made
        self._pending = (path, level)
        self._then_play = then_play
        self.audit = BackgroundAudit(level, level.name)
        return True

    def _write(self, pending: tuple[Path, LevelSpec]) -> Path | None:
        """Write the puzzle; its path, or None (and says why) when it cannot be written."""
        path, level = pending
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            save_level(level, path)
        except OSError as exc:
            self.message.say(f"Refused: cannot save {path}: {exc.strerror}", refused=True)
            return None
        return path

    def _puzzle(self) -> tuple[Path, LevelSpec] | None:
        """The puzzle as typed and where it goes, or None (and says why) when refused."""
        path = self.screen.play.level_path(self.path.get_text())
        region = chosen_option(self.region)
        if region == NO_REGION:
            self.message.say("Refused: place a goal region first", refused=True)
            return None
        try:
            limit = float(self.time_limit.get_text())
            budget_text = self.parts.get_text().strip()
            budget = int(budget_text) if budget_text else None
        except ValueError:
            self.message.say(
                "Refused: the time limit is a number of seconds and the budget a whole number",
                refused=True,
            )
            return None
        blueprint = chosen_option(self.blueprint)
        types = [name for name, box in self.types.items() if box.is_checked]
        try:
            level = puzzle_level(
                self.screen.world.level,
                self.title.get_text(),
                self.briefing.get_text(),
                region,
                limit,
                budget,
                blueprint if blueprint in self.screen.world.level.blueprints else None,
                types,
                str(path),
                self.empty.is_checked,
            )
        except InputError as exc:
            self.message.say(f"Refused: not saved, {exc.first_line}", refused=True)
            return None
        return path, level
