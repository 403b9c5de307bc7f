"""Playing a puzzle headless with a network: the score of one attempt, and a level's par.

A solution is a network file for the level's wired blueprint
(:func:`vehicles.level.constraints.wired_blueprint`); it replaces that blueprint's network, so
every vehicle sharing it (all but those the level gives a private network) runs it. The score
comes from the world's goal monitor, the same code the game window and ``run`` use.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal, TextIO

from vehicles.errors import InputError, Problem
from vehicles.level.constraints import check_solution, parts_used, wired_blueprint
from vehicles.level.schema import LevelSpec
from vehicles.network.files import load_network
from vehicles.network.model import Network
from vehicles.network.nodes import NODE_TYPES
from vehicles.run.runner import run, steps_for
from vehicles.world.goal import GoalStatus
from vehicles.world.world import World

Measure = Literal["time", "parts", "collisions"]
#: The measures of an attempt; lower is better for each.
MEASURES: tuple[Measure, ...] = ("time", "parts", "collisions")


@dataclass(frozen=True)
class Score:
    """One attempt: met or not and why, seconds to the goal's decision (to the goal, when
    met), parts used and the counted vehicles' collisions."""

    met: bool
    reason: str
    time: float
    parts: int
    collisions: int

    @classmethod
    def from_status(cls, status: GoalStatus, time: float, parts: int) -> Score:
        """The score of a world whose goal stands at ``status`` after ``time`` seconds."""
        decided = status.time if status.time is not None else time
        reason = status.reason or "the goal was not decided"
        return cls(status.state == "met", reason, decided, parts, status.collisions)

    def measure(self, name: str) -> float:
        return float(getattr(self, name))

    def line(self) -> str:
        verdict = "goal met" if self.met else "goal not met"
        return (
            f"{verdict} ({self.reason}): {self.time:.2f} s, {self.parts} parts,"
            f" {self.collisions} collisions"
        )


def load_solution(level: LevelSpec, path: str | Path) -> Network:
    """Read a solution file for a level and check it against the level's rules.

    Raises:
        InputError: naming the solution file: unreadable, not a network for the wired
            blueprint, or breaking a named rule of the level (a forbidden node type, too many
            parts, a node type it needs more of).
    """
    blueprint = wired_blueprint(level)
    if blueprint is None:
        known = ", ".join(sorted(level.blueprints)) or "none"
        raise InputError(
            str(path),
            [Problem((), f"the level does not say which blueprint it wires; blueprints: {known}")],
        )
    own = level.blueprints[blueprint]
    network = load_network(
        path, [s.name for s in own.sensors], [e.name for e in own.effectors], NODE_TYPES
    )
    problems = check_solution(level, blueprint, network)
    if problems:
        raise InputError(str(path), problems)
    return network


def apply_solution(level: LevelSpec, network: Network) -> LevelSpec:
    """The level with ``network`` as the wired blueprint's network (the level is unchanged)."""
    blueprint = wired_blueprint(level)
    if blueprint is None:
        raise ValueError("the level wires no single blueprint")
    own = level.blueprints[blueprint].model_copy(update={"network": network})
    return level.model_copy(update={"blueprints": {**level.blueprints, blueprint: own}})


def attempt(level: LevelSpec, network: Network, progress: TextIO | None = None) -> Score:
    """Run the level headless with ``network`` until its goal is decided or time runs out."""
    world = World(apply_solution(level, network))
    run(world, steps_for(world, None), progress=progress)
    status = world.goal_status
    if status is None:
        raise ValueError("the level has no goal")
    return Score.from_status(status, world.time, parts_used(network))


def starting_network(level: LevelSpec) -> Network:
    """The network the player starts from: the wired blueprint's network in the level."""
    blueprint = wired_blueprint(level)
    if blueprint is None:
        raise ValueError("the level wires no single blueprint")
    return level.blueprints[blueprint].network
