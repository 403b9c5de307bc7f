"""A level played as a puzzle: its goal and rules, the summary of a run, progress.

The window's side of the campaign, without pygame: what the briefing card, the heads-up line
and the result card say, and the calls into the headless modules that decide them. The goal
is decided by the world (:attr:`World.decided`, the code every run uses), the rules by
:func:`vehicles.level.constraints.check_network`, a run's figures by
:func:`vehicles.run.summary.summarise` and progress is kept by
:class:`vehicles.campaign.progress.ProgressStore`.

A level without a goal is no puzzle (:func:`puzzle_for` gives None) and plays as a sandbox.
"""

from __future__ import annotations

from concurrent.futures import Future
from dataclasses import dataclass, field
from pathlib import Path

from vehicles.campaign.entries import Entry, par
from vehicles.campaign.progress import LevelProgress, Progress, ProgressStore
from vehicles.level.constraints import check_network, count, wired_blueprint
from vehicles.level.schema import LevelSpec
from vehicles.level.solution import parts_of, solution_of
from vehicles.level.wording import count_rule_text, wire_rules_text
from vehicles.network.model import Network
from vehicles.run.summary import Summary, summarise
from vehicles.world.world import World

ALL_NODE_TYPES = "any"  # what the rules line says when every node type is allowed


@dataclass
class Puzzle:
    """One level with a goal, as the window plays it.

    Args:
        level: the level as shipped (its goal and constraints).
        key: where its progress is kept: the campaign entry's key, or the level file's path.
        store: the progress file (None: nothing is recorded).
        campaign: the campaign's entries, when the level is one of them (for Next and par).
        index: its place in ``campaign``.
        par_future: the par being worked out (the app runs the reference solution in the
            background when the level opens, so the result card need not wait for it).
    """

    level: LevelSpec
    key: str
    store: ProgressStore | None = None
    campaign: list[Entry] = field(default_factory=list)
    index: int | None = None
    par_future: Future[Summary] | None = None
    _par: Summary | None = None

    # -- what the cards say ------------------------------------------------------------------

    @property
    def title(self) -> str:
        return self.level.name or Path(self.key).stem

    @property
    def briefing(self) -> str:
        return self.level.briefing or self.level.description or "Reach the goal."

    def goal_line(self) -> str:
        """The goal in a sentence: who must reach where, by when, with how many collisions."""
        goal = self.level.goal
        assert goal is not None
        if goal.vehicles:
            who = ", ".join(goal.vehicles)
        elif goal.blueprint:
            who = f"every {goal.blueprint}"
        elif len(self.level.vehicles) == 1:
            who = "your vehicle"
        else:
            who = "every vehicle"
        if goal.require == "any":
            who = f"one of {who}" if goal.vehicles else who.replace("every", "one")
        line = f"{who} must reach the {spoken(goal.region)}"
        if goal.time_limit is not None:
            line += f" within {goal.time_limit:g} s"
        if not goal.allow_collisions:
            line += ", touching nothing"
        elif goal.max_collisions is not None:
            line += f", with at most {count(goal.max_collisions, 'collision')}"
        return line[0].upper() + line[1:] + "."

    def rules_lines(self) -> list[str]:
        """The constraints, one line each (empty when the level has none)."""
        rules = self.level.constraints
        if rules is None:
            return []
        lines = []
        wired = wired_blueprint(self.level)
        parts: set[str] = set()
        if wired is not None:
            lines.append(f"You wire the network of {wired}.")
            blueprint = self.level.blueprints[wired]
            parts = {s.name for s in blueprint.sensors} | {e.name for e in blueprint.effectors}
        types = ", ".join(rules.node_types) if rules.node_types is not None else ALL_NODE_TYPES
        lines.append(f"Node types allowed: {types or 'none'}.")
        if rules.parts is not None:
            lines.append(f"Parts budget: {rules.parts} (nodes plus connections).")
        if rules.fixed:
            lines.append(f"Fixed nodes: {', '.join(rules.fixed)}.")
        for node_id, aspects in (rules.keep or {}).items():
            kept = " and ".join(aspects)
            if node_id in parts:
                lines.append(f"{node_id} keeps its {kept} as given.")
            else:
                lines.append(f"{node_id} stays" + (f", with its {kept} as given." if kept else "."))
        if rules.counts:
            counts = ", ".join(count_rule_text(t, r) for t, r in rules.counts.items())
            lines.append(f"Nodes of a type: {counts}.")
        if rules.wires is not None and wire_rules_text(rules.wires):
            lines.append(f"Wires you draw or change keep {wire_rules_text(rules.wires)}.")
        if rules.movable:
            lines.append(f"You may move: {', '.join(rules.movable)}.")
        if rules.tunable:
            lines.append(f"You may retune: {', '.join(rules.tunable)}.")
        return lines

    @property
    def time_limit(self) -> float | None:
        return self.level.goal.time_limit if self.level.goal else None

    @property
    def budget(self) -> int | None:
        rules = self.level.constraints
        return rules.parts if rules is not None else None

    # -- the rules, the run and its score ---------------------------------------------------

    def refusals(self, blueprint: str | None, network: Network) -> list[str]:
        """Why the level refuses ``network`` as the network of ``blueprint`` (empty: allowed).

        A vehicle without a blueprint (a prop) is not the player's to wire in a puzzle with
        rules."""
        if self.level.constraints is None:
            return []
        if blueprint is None:
            return ["this object is not yours to wire in this level"]
        return [p.message for p in check_network(self.level, blueprint, network)]

    def solution(self, world: World) -> Network:
        """The player's network: the wired blueprint's network as the world runs it now."""
        return solution_of(world) or Network()

    def parts(self, world: World) -> int:
        return parts_of(world) or 0

    def score(self, world: World) -> Summary | None:
        """The run's summary once the goal is decided (None while it is running)."""
        return summarise(world) if world.decided else None

    def record(self, score: Summary, solution: Network) -> Progress | None:
        """Keep an attempt in the progress file; None when there is no store."""
        if self.store is None:
            return None
        return self.store.record(self.key, score, solution)

    def progress(self) -> LevelProgress:
        if self.store is None:
            return LevelProgress()
        return self.store.load()[0].of(self.key)

    def par(self) -> Summary | None:
        """The level's par: its reference solution's score, run once (campaign levels only)."""
        if self.index is None:
            return None
        if self._par is None:
            if self.par_future is not None:
                self._par = self.par_future.result()
            else:
                self._par = par(self.campaign[self.index])
        return self._par

    def next_entry(self) -> int | None:
        """The next campaign level's index, or None at the end (or outside the campaign)."""
        if self.index is None or self.index + 1 >= len(self.campaign):
            return None
        return self.index + 1


def spoken(text: str) -> str:
    """A level's names as a player reads them in a sentence: ``far_side`` is "far side"."""
    return text.replace("_", " ")


def puzzle_for(
    level: LevelSpec,
    source: str,
    store: ProgressStore | None,
    campaign: list[Entry] | None = None,
    index: int | None = None,
) -> Puzzle | None:
    """The puzzle a level is, or None when it has no goal (a sandbox).

    Args:
        level: the level as loaded.
        source: its file (the progress key outside the campaign).
        store: where progress is kept.
        campaign: the campaign's entries, when the level is ``campaign[index]``.
        index: its place in the campaign.
    """
    if level.goal is None:
        return None
    if campaign is not None and index is not None:
        return Puzzle(level, campaign[index].key, store, campaign, index)
    key = str(Path(source).resolve()) if source else level.name or "level"
    return Puzzle(level, key, store)
